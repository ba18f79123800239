// Reducing sampled joint angles (a recording, a pypot move) to linear keyframes.
//
// The keyframes are samples of the recording, the first and the last always among them, chosen so
// that playing them back linearly stays within `tolerance` of every sample on every joint
// (Douglas-Peucker on the largest deviation over the joints: a segment whose worst sample is
// further than the tolerance is split there). A joint's NaN samples (not recorded then) do not
// count; a joint never recorded is unset in every pose.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "kme/motion.hpp"

namespace kme {

struct JointSamples {
  std::vector<double> times;               // s, increasing
  std::vector<std::vector<double>> rows;   // rows[i][j]: joint j at times[i] (NaN: not recorded)
};

struct ReducedMotion {
  Motion motion;               // linear poses at the kept samples; the first pose's time is times[0]
  std::size_t samples = 0;     // samples in the recording
  double largest_error = 0;    // rad: the furthest a sample is from the linear replay
  int joint = -1;              // where (-1: none)
  double time = 0;             // s
};

// joints: the names of the rows' columns; tolerance > 0 (rad)
ReducedMotion reduce_to_keyframes(const JointSamples& samples, const std::vector<std::string>& joints, double tolerance);

}  // namespace kme
