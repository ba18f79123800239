// fixture.hpp - shared helpers for the executor tests.
#ifndef KME_EXECUTOR_TESTS_FIXTURE_HPP
#define KME_EXECUTOR_TESTS_FIXTURE_HPP

#include <cstddef>
#include <fstream>
#include <locale>
#include <sstream>
#include <string>
#include <vector>

#ifndef KME_LEGACY_DIR
#define KME_LEGACY_DIR ""
#endif

namespace kme::exec::test {

// the original KME sample motions, all with 22 joints
inline constexpr std::size_t kLegacyJoints = 22;
inline const char* const kLegacyFiles[] = {"getup.kme", "KickForwardLeft.kme",
                                           "zeroPoseToSitPose.kme"};

inline std::string legacy_path(const std::string& file) {
  return std::string(KME_LEGACY_DIR) + "/" + file;
}

inline bool legacy_available() {
  return std::ifstream(legacy_path("getup.kme")).good();
}

// one "play%v1%...%vN%t" line, numbers written exactly (17 digits, classic locale)
inline std::string pose_line(const std::vector<double>& values, double time,
                             const char* prefix = "play") {
  std::ostringstream out;
  out.imbue(std::locale::classic());
  out.precision(17);
  out << prefix;
  for (double v : values) out << '%' << v;
  out << '%' << time << '\n';
  return out.str();
}

// a motion of pose_count poses with joint_count joints and varied values and times
inline std::string synthetic_motion(std::size_t joint_count, std::size_t pose_count) {
  std::string text = "# synthetic motion\n";
  for (std::size_t k = 0; k < pose_count; ++k) {
    std::vector<double> values(joint_count);
    for (std::size_t j = 0; j < joint_count; ++j) {
      values[j] = 0.1 * static_cast<double>((j * 7 + k * 3) % 11) - 0.5;
    }
    const double time = k == 3 ? 0.0 : 0.1 * static_cast<double>(1 + k % 4);
    text += pose_line(values, time);
  }
  return text;
}

}  // namespace kme::exec::test

#endif  // KME_EXECUTOR_TESTS_FIXTURE_HPP
