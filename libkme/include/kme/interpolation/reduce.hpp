// Reducing sampled joint angles (a recording, a pypot move) to keyframes.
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
  Motion motion;               // poses at the kept samples; the first pose's time is times[0]
  Interpolation kind = Interpolation::linear;  // of the poses after the first (which is linear)
  std::size_t samples = 0;     // samples in the recording
  double largest_error = 0;    // rad: the furthest a sample is from the linear replay
  int joint = -1;              // where (-1: none)
  double time = 0;             // s
};

// joints: the names of the rows' columns; tolerance > 0 (rad)
ReducedMotion reduce_to_keyframes(const JointSamples& samples, const std::vector<std::string>& joints, double tolerance);

// The same, or with `spline` poses when they need fewer keyframes (a smooth movement: a recording
// by hand). Spline keyframes are samples too, chosen so that KME's spline (kme/interpolation/
// spline.hpp: Steffen's monotone tangents from the neighbouring keyframes, at rest at the first and
// the last) stays within `tolerance` of every sample: keyframes are added at the worst sample of
// each segment that is too far until none is, then each one whose removal keeps its neighbourhood
// within the tolerance is removed. The first pose is linear, so the spline leaves it at rest
// wherever the robot came from.
struct ReduceOptions {
  bool try_spline = true;
};
ReducedMotion reduce_to_keyframes(const JointSamples& samples, const std::vector<std::string>& joints, double tolerance,
                                  const ReduceOptions& options);

}  // namespace kme
