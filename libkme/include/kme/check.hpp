// Checks of a motion against a robot: limits, times, speeds.
#pragma once

#include <string>

#include "kme/diagnostics.hpp"
#include "kme/motion.hpp"
#include "kme/robot.hpp"

namespace kme {

struct CheckOptions {
  std::string file;          // for the messages
  bool check_speed = true;   // warn where a transition needs more than the joint's max velocity
  const std::vector<double>* start_pose = nullptr;  // speed of the first transition (default: skip)
};

// every finding is a warning: the data stays as it is, limits are enforced at the robot
Diagnostics check_motion(const Motion& motion, const RobotDescription& robot, const CheckOptions& options = {});

// values clamped to the robot's limits, unset joints taken from `fallback`; NaN never leaves here
std::vector<double> robot_targets(const PoseValues& values, const RobotDescription& robot,
                                  const std::vector<double>& fallback);

}  // namespace kme
