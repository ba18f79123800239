// Fuzz target: the embedded executor's promise, not only "no crash". Whatever it loads (.kmx or
// .kme text) plays from any start pose and time scale with every target finite and within the
// limits the file states, and ends within duration(); what it refuses leaves nothing loaded.
// The first byte picks the joint count (1-4), the second the time scale; the rest is the file.
#include <cmath>
#include <string>
#include <vector>

#include "fuzz_common.hpp"
#include "kme/executor.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace kme;
  if (size < 2) return 0;
  const std::size_t joints = 1 + data[0] % 4;
  const double scales[] = {1.0, 0.5, 2.0, 0.01, 100.0, 1e-3, 7.3, 0.9};
  const double scale = scales[data[1] % 8];
  const auto text = fuzz::text_of(data + 2, size - 2);

  exec::Executor ex(joints);
  std::string error;
  if (!ex.load_text("m", text, &error, "fuzz.kmx")) {
    fuzz::expect(ex.motion_count() == 0 && !error.empty(), "a refused file says why and loads nothing");
    return 0;
  }
  fuzz::expect(ex.motion_count() == 1, "a loaded motion is there");

  // start poses: inside, on and far beyond the limits
  const double starts[][4] = {{0, 0, 0, 0}, {1e4, -1e4, 3, -3}, {-0.5, 0.25, 1e-300, 2}};
  for (const auto& start : starts) {
    if (!ex.start("m", scale, start)) {
      // only a scaled duration that overflows is refused (finite starts, a finite scale > 0)
      continue;
    }
    const double duration = ex.duration();
    fuzz::expect(std::isfinite(duration) && duration >= 0, "a started motion has a finite duration");
    // a step that keeps the run short, but is never longer than a control cycle where the motion is
    const double dt = duration / 2000 > 0.01 ? duration / 2000 : 0.01;
    std::vector<double> out(joints);
    long ticks = 0;
    for (bool running = true; running;) {
      running = ex.tick(dt, out.data());
      ++ticks;
      for (std::size_t j = 0; j < joints; ++j) {
        fuzz::expect(std::isfinite(out[j]), "every target is finite");
        fuzz::expect(out[j] >= ex.joint_min(0, j) && out[j] <= ex.joint_max(0, j), "every target is within the limits");
      }
      fuzz::expect(static_cast<double>(ticks) * dt <= duration + 3 * dt, "the motion ends within duration()");
      // a stiffness the poses set is one of 0..1, or NaN where none did
      std::vector<double> stiffness(joints);
      if (ex.stiffness(stiffness.data()))
        for (double v : stiffness) fuzz::expect(std::isnan(v) || (v >= 0 && v <= 1), "every stiffness is 0..1 or NaN");
    }
  }
  return 0;
}
