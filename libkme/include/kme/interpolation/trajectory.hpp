// The resolved trajectory of a motion on a robot: what the robot will be commanded at time t.
//
//   auto limits = kme::joint_limits(robot);
//   auto traj = kme::resolve(motion, limits, {.start = &current_pose});
//   traj.value(1.25, values);          // targets 1.25 s after the start
//   traj.derivative(1.25, 1, speeds);  // their velocities (2: accelerations)
//   traj.segment(3).stretched()        // was segment 3 slowed down by a velocity limit?
//
// resolve() is the one resolver of KME (playhead.hpp states its rule): without a start pose the
// trajectory starts at rest at the first pose played (unset joints at the robot's rest pose);
// with one, it starts there and reaches the first pose played by an ease-in whose joints stay
// within approach_scale x their velocity limits. value() is the plan: bit for bit what the executor
// commands at that time, and kme-server too wherever the motion stays within the acceleration
// limits; samples() is exactly what kme-server commands at a control rate (the plan through the
// follower, follower.hpp).
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "kme/interpolation/joint_limits.hpp"
#include "kme/interpolation/prepared_motion.hpp"
#include "kme/motion.hpp"

namespace kme {

struct ResolveOptions {
  const std::vector<double>* start = nullptr;  // where the robot is (wire order); null: at the first pose
  std::size_t first = 0;                       // first pose played
  double time_scale = 1.0;                     // 2: twice as slow
  double approach_scale = default_approach_scale;  // the ease-in's fraction of the velocity limits
};

struct SegmentInfo {
  std::size_t pose = 0;  // index in the motion of the pose it ends at
  Interpolation kind = Interpolation::linear;
  double start = 0;     // s since the trajectory's start
  double duration = 0;  // s, after stretching
  double nominal = 0;   // s, the pose's time (time scale applied)
  int limiting_joint = -1;  // the joint whose velocity limit sets the duration, -1 if none does
  bool stretched() const { return duration > nominal; }
  double end() const { return start + duration; }
};

struct Samples {
  std::vector<double> times;   // s: i x period
  std::vector<double> values;  // one row of joints() values per time
};

class Trajectory {
 public:
  Trajectory() = default;
  std::size_t joints() const { return start_.size(); }
  std::size_t segments() const { return info_.size(); }
  double duration() const { return info_.empty() ? 0.0 : info_.back().end(); }
  const SegmentInfo& segment(std::size_t s) const { return info_[s]; }
  // the segment played at t: c_s <= t < c_(s+1); segments() at or past the end
  std::size_t segment_at(double t) const;
  // the pose it starts from (clamped, coupled) and the keyframe ending segment s
  std::span<const double> start_pose() const { return start_; }
  void keyframe(std::size_t s, std::span<double> out) const;

  // targets at time t (before 0: the start pose, from the end on: the last keyframe); out holds
  // joints() values (a shorter span is left as it is). Allocation-free
  void value(double t, std::span<double> out) const;
  // order 1: velocities (rad/s), 2: accelerations (rad/s^2); 0 = value()
  void derivative(double t, int order, std::span<double> out) const;
  // what kme-server commands at rate_hz, from rest: the plan through the follower (follower.hpp:
  // the acceleration limits), rows at t = i x (1 / rate_hz), i = 0, 1, ..., the last once the plan
  // is over and every joint has arrived (its values are the last keyframe)
  Samples samples(double rate_hz) const;

  const JointLimits& limits() const { return limits_; }
  const PreparedMotion& prepared() const { return prepared_; }

 private:
  friend Trajectory resolve(const Motion& motion, const JointLimits& limits, const ResolveOptions& options);
  void evaluate(double t, int order, std::span<double> out) const;

  JointLimits limits_;
  PreparedMotion prepared_;
  std::vector<double> start_;
  std::vector<SegmentInfo> info_;
  std::vector<double> ends_;      // c_(s+1)
  std::vector<double> tangents_;  // spline velocities at keyframe s (segments x joints), empty if no spline
};

// motion.joints must be the limits' joints (same order); see above
Trajectory resolve(const Motion& motion, const JointLimits& limits, const ResolveOptions& options = {});

}  // namespace kme
