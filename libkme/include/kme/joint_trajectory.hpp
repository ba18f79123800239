// A joint trajectory as ROS 2 says one (trajectory_msgs/JointTrajectory, play_motion2's motions):
// named joints and points, each reached at a time from the start, and the KME motion it plays as.
// One rule for every layer that takes one: the play_motion2 reader and kme-server's DDS bridge.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "kme/motion.hpp"

namespace kme {

struct TrajectoryPoint {
  std::vector<double> positions;   // one per joint name
  std::vector<double> velocities;  // empty, or one per joint name (rad/s at the point)
  double time_from_start = 0;      // seconds, after the point before
};

struct JointTrajectory {
  std::vector<std::string> joint_names;
  std::vector<TrajectoryPoint> points;
};

// what to do with a joint name the robot does not have: refuse the trajectory (as ROS 2's
// joint_trajectory_controller does), or leave that column out (play_motion2 files, said as a warning)
enum class UnknownJoints { refuse, drop };

struct TrajectoryMotion {
  std::optional<Motion> motion;  // nullopt: refused, and `error` says why
  std::string error;
  int point = -1;                // the point the error is about (0-based), -1 for the whole
  std::vector<std::string> dropped;  // joint names left out (UnknownJoints::drop)
  bool velocities = false;       // some point gave velocities (the motion's segments are Bezier)
};

// The motion of `trajectory` for a robot with `joints` (wire order): one pose per point, named
// "pose N", its time the gap since the point before (the first point's: the transition from where
// the robot is). A joint the trajectory does not name is not set (it holds). Positions only:
// linear segments, as joint_trajectory_controller interpolates them; with velocities, each segment
// is the cubic through both ends' positions and velocities (joint_trajectory_controller's cubic),
// written as Bezier handles a third of the segment long. Refused: no joints or points, a name
// twice, positions or velocities of another size than the names, a value that is not finite, a
// time not after the one before (or negative), more than max_poses points, a total over 24 h.
TrajectoryMotion motion_from_trajectory(const JointTrajectory& trajectory, const std::vector<std::string>& joints,
                                        UnknownJoints unknown = UnknownJoints::refuse, std::size_t max_poses = 100000);

}  // namespace kme
