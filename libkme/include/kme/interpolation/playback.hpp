// What `kme play` and `kme sample` play of a motion: a range of its poses, reversed, repeated, and
// back to the rest pose at the end. The result is an ordinary motion: the resolver and kme-server
// play it like any other, so `kme sample` with the same options predicts `kme play` exactly.
#pragma once

#include <cstddef>
#include <limits>
#include <optional>
#include <vector>

#include "kme/motion.hpp"

namespace kme {

struct PlaybackOptions {
  std::size_t first = 0;                                      // first pose played (0-based)
  std::size_t last = std::numeric_limits<std::size_t>::max();  // last pose played, inclusive
  bool reverse = false;  // backwards: each transition played the other way, with its kind and time
  int loops = 1;         // the range this many times (each loop starts with the transition into its first pose)
  // after the last pose, a minimum-jerk transition of rest_time seconds to this pose (the rest pose)
  std::optional<std::vector<double>> rest;
  double rest_time = 2.0;
};

struct PlaybackMotion {
  Motion motion;
  std::vector<std::size_t> source;  // per pose: its index in the original motion (the rest pose: npos)
};

// the motion as played; an empty range gives no poses
PlaybackMotion playback_motion(const Motion& motion, const PlaybackOptions& options);

}  // namespace kme
