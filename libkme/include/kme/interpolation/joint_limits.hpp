// What playing a motion needs to know of a robot: each joint's limits, velocity limit and rest
// value, and which joints share a motor.
#pragma once

#include <cstddef>
#include <vector>

#include "kme/robot.hpp"

namespace kme {

// rad/s for a joint whose description gives no velocity rating, everywhere (the server, `kme
// check`, `kme sample`, the executor files `kme compile` writes): slow enough for any servo KME
// knows of (Nao joints are rated 5 to 8 rad/s, hobby servos 5 to 10)
inline constexpr double default_max_velocity = 2.0;
// rad/s² for a joint whose description gives no acceleration limit (kme-server
// --max-acceleration, kme sample --max-acceleration): a joint reaches 5 rad/s in 50 ms
inline constexpr double default_max_acceleration = 100.0;
// fraction of each joint's velocity limit for the ease-in, the transition from where the robot is
// to the first pose played
inline constexpr double default_approach_scale = 0.5;

// the velocity limit playback uses for a joint: its rating, or default_max_velocity
double max_velocity(const Joint& joint);

struct JointLimits {
  std::vector<double> min, max;  // enforced limits
  std::vector<double> vmax;      // rad/s, velocity scale applied
  std::vector<double> amax;      // rad/s², what kme-server's follower allows (follower.hpp)
  std::vector<double> rest;      // rest pose, clamped
  // one motor drives both joints of a mechanical coupling: follows[j] is the dominant joint or -1
  std::vector<int> follows;
  std::vector<double> follow_sign;  // +1 matching, -1 mirrored

  std::size_t size() const { return min.size(); }
  double clamp(std::size_t j, double v) const { return v < min[j] ? min[j] : (v > max[j] ? max[j] : v); }
  // followers take their dominant joint's value, clamped
  void couple(double* row) const;
};

// velocity_scale (> 0) multiplies every velocity limit (kme-server's --velocity-scale);
// acceleration (> 0) is the limit of joints whose description gives none
JointLimits joint_limits(const RobotDescription& robot, double velocity_scale = 1.0,
                         double acceleration = default_max_acceleration);

}  // namespace kme
