// Fuzz target: robot descriptions (the original config and kmeFormat 1). A description that loads
// keeps every promise the layers above rely on.
#include <algorithm>
#include <vector>

#include "fuzz_common.hpp"
#include "kme/coupling.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace kme;
  auto loaded = load_robot_text(fuzz::text_of(data, size), "fuzz.robot.xml");
  if (!loaded.robot) {
    fuzz::expect(loaded.diagnostics.has_errors(), "a description that does not load says why");
    return 0;
  }
  const auto& r = *loaded.robot;
  const std::size_t n = r.size();
  fuzz::expect(n > 0, "a robot has joints");
  for (const auto& j : r.joints) {
    fuzz::expect(std::isfinite(j.min) && std::isfinite(j.max) && j.min <= j.max, "limits are finite and ordered");
    fuzz::expect(std::abs(j.min) <= 1000 && std::abs(j.max) <= 1000, "limits are plausible");
    fuzz::expect(j.max_velocity == 0 || (j.max_velocity >= 0.01 && j.max_velocity <= 1000), "speeds are plausible");
    fuzz::expect(j.max_acceleration == 0 || (j.max_acceleration >= 0.1 && j.max_acceleration <= 1e5),
                 "accelerations are plausible");
    fuzz::expect(r.chain_index(j.chain) >= 0, "every joint's chain exists");
  }
  fuzz::expect(r.mirror_index.size() == n, "a mirror partner per joint");
  for (std::size_t i = 0; i < n; ++i) {
    const int p = r.mirror_index[i];
    fuzz::expect(p >= 0 && static_cast<std::size_t>(p) < n, "mirror partners are joints");
    fuzz::expect(r.mirror_index[static_cast<std::size_t>(p)] == static_cast<int>(i), "the mirror is an involution");
  }
  std::vector<int> layout = r.layout;
  std::sort(layout.begin(), layout.end());
  for (std::size_t i = 0; i < layout.size(); ++i) fuzz::expect(layout[i] == static_cast<int>(i), "layout is a permutation");
  fuzz::expect(layout.size() == n, "layout covers every joint");
  std::size_t in_chains = 0;
  for (const auto& c : r.chains)
    for (int j : c.joints) {
      fuzz::expect(j >= 0 && static_cast<std::size_t>(j) < n, "chains hold joints");
      ++in_chains;
    }
  fuzz::expect(in_chains == n, "every joint is in one chain");
  for (const auto& d : r.default_couplings)
    fuzz::expect(d.left >= 0 && d.right >= 0 && static_cast<std::size_t>(d.left) < n &&
                     static_cast<std::size_t>(d.right) < n && d.left != d.right,
                 "default couplings pair two joints");
  Couplings couplings(r);  // builds from any robot that loaded
  (void)couplings;
  return 0;
}
