// Shared by the fuzz targets: the robot they read motions for, and checks that abort (so that
// libFuzzer, or the replay test, reports the input) when a parser's promise is broken.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

#include "kme/motion.hpp"
#include "kme/robot.hpp"

namespace kme::fuzz {

inline std::string_view text_of(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// a broken promise: say which, then abort (libFuzzer saves the input as a crash)
[[noreturn]] inline void broken(const char* what) {
  std::fprintf(stderr, "fuzz: broken promise: %s\n", what);
  std::abort();
}
inline void expect(bool ok, const char* what) {
  if (!ok) broken(what);
}

// the bundled robot motions are read for (loaded once)
inline const RobotDescription& nao() {
  static const RobotDescription robot = [] {
    auto r = find_robot("nao-rc");
    if (!r.robot) broken("the bundled nao-rc robot does not load");
    return *r.robot;
  }();
  return robot;
}

// what every motion a reader returns must hold: one value slot per joint, finite values and times
inline void check_motion(const Motion& m) {
  for (const auto& p : m.poses) {
    expect(p.values.size() == m.joints.size(), "a pose has as many values as the motion has joints");
    expect(std::isfinite(p.time) && p.time >= 0, "a transition time is finite and not negative");
    for (const auto& v : p.values) expect(!v || std::isfinite(*v), "every value read is finite");
  }
}

// false when a pose's time is one no kme-server plays: the readers keep it and warn, the writers
// refuse it (so such a motion does not round-trip, by design)
inline bool playable_times(const Motion& m) {
  for (const auto& p : m.poses)
    if (p.time > max_transition_time) return false;
  return true;
}

}  // namespace kme::fuzz
