// kme/body/motion_balance.hpp - the static stability margin of a motion: of each pose, and along
// its playback (what `kme balance`, the editor's pose table and its 3D view show).
//
// A pose's margin is the body's standing on its stance foot (stand(), the rule `kme check` uses:
// the foot the pose before stood on while the CoM stays over it, rocking onto the other foot's
// edge when the CoM is beside it), the CoM projected on the ground against the support polygon of the soles touching it
// (balance.hpp). It says whether the pose, held still, would stand; a lying pose (a stand-up's
// start) has no such meaning and gets whatever its feet give.
#pragma once

#include <span>
#include <vector>

#include "kme/body/balance.hpp"
#include "kme/interpolation/trajectory.hpp"

namespace kme::body {

// the pose's balance standing on its soles: set_pose + stand + balance; `stance` (if given) is the
// foot the pose before stood on (-1: none), and is set to this one's
Balance standing_balance(BodyState& state, std::span<const double> pose, int* stance = nullptr);

struct MotionBalance {
  // per pose reached: the one the trajectory starts at, then the one each segment ends at: its
  // index in the motion, when it is reached (s), its balance (margin in m)
  std::vector<std::size_t> pose;
  std::vector<double> time;
  std::vector<Balance> poses;
  // along playback, at `rate` Hz from 0 to the end (the last sample at or after it)
  double rate = 0;
  std::vector<double> times, margins;  // s, m
  double lowest = 0;        // the lowest margin along playback, m
  double lowest_time = 0;   // when, s
  double outside_s = 0;     // time with the CoM outside the support polygon (margin < 0), s
};

// the margins of a resolved trajectory (kme/interpolation/trajectory.hpp: what the robot is
// commanded); rate > 0
MotionBalance motion_balance(const BodyModelPtr& model, const Trajectory& trajectory, double rate);

}  // namespace kme::body
