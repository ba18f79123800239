#include "kme/check.hpp"

#include <cmath>

#include "kme/interpolation/trajectory.hpp"
#include "kme/numbers.hpp"

namespace kme {

Diagnostics check_motion(const Motion& motion, const RobotDescription& robot, const CheckOptions& options) {
  Diagnostics d;
  if (motion.joints != robot.joint_names()) {
    d.error(options.file, 0, "the motion's joints are not those of robot '" + robot.name + "'");
    return d;
  }
  std::vector<double> reached = options.start_pose ? *options.start_pose : robot.rest_pose();
  // speeds as the robot will play the motion (the one resolver): each kind's peak speed against
  // each joint's velocity limit (the default one for a joint without a rating)
  std::vector<const SegmentInfo*> segment_of(motion.poses.size(), nullptr);
  Trajectory played;
  if (options.check_speed) {
    ResolveOptions ro;
    ro.start = options.start_pose;
    ro.approach_scale = 1.0;  // the pose's own time is checked, not the player's ease-in
    played = resolve(motion, joint_limits(robot), ro);
    for (std::size_t s = 0; s < played.segments(); ++s) segment_of[played.segment(s).pose] = &played.segment(s);
  }
  for (std::size_t p = 0; p < motion.poses.size(); ++p) {
    const auto& pose = motion.poses[p];
    const int line = pose.source_line;
    // readers name unnamed poses "pose N": say that only once
    const std::string number = "pose " + std::to_string(p + 1);
    const std::string where = number + (pose.name.empty() || pose.name == number ? "" : " '" + pose.name + "'");
    if (!std::isfinite(pose.time) || pose.time < 0)
      d.warn(options.file, line, where + ": transition time " + format_double(pose.time) + " is not a time", "time",
             "the transition time is not a time");
    else if (pose.time == 0)
      d.warn(options.file, line, where + ": transition time is 0 (the robot is asked to jump)", "zero time",
             "transition time 0 (the robot is asked to jump)");

    for (std::size_t j = 0; j < robot.size(); ++j) {
      if (!pose.values[j]) continue;
      const double v = *pose.values[j];
      const auto& joint = robot.joints[j];
      if (!std::isfinite(v)) {
        d.warn(options.file, line, where + ": " + joint.name + " is not a number", "nan " + joint.name,
               joint.name + " is not a number");
        continue;
      }
      if (!joint.within_limits(v)) {
        const std::string limits = "[" + format_fixed(joint.min, 4) + ", " + format_fixed(joint.max, 4) + "]";
        d.warn(options.file, line,
               where + ": " + joint.name + " = " + format_fixed(v, 4) + " is outside its limits " + limits +
                   "; it will be clamped on the robot",
               "limits " + joint.name, joint.name + " is outside its limits " + limits + "; it will be clamped on the robot");
      }
    }
    // a transition too fast for a joint's velocity limit at its kind's peak speed
    if (const SegmentInfo* seg = segment_of[p]; seg && seg->stretched() && seg->limiting_joint >= 0 && seg->nominal > 0) {
      const auto j = static_cast<std::size_t>(seg->limiting_joint);
      const double vmax = max_velocity(robot.joints[j]);
      d.warn(options.file, line,
             where + ": " + robot.joints[j].name + " would need " + format_fixed(vmax * seg->duration / seg->nominal, 2) +
                 " rad/s (max " + format_fixed(vmax, 2) + ") at the peak of its " + std::string(to_string(seg->kind)) +
                 " transition; the transition will be stretched from " + format_fixed(seg->nominal, 2) + " to " +
                 format_fixed(seg->duration, 2) + " s",
             "speed " + robot.joints[j].name,
             robot.joints[j].name + " would need more than its " + format_fixed(vmax, 2) +
                 " rad/s; the transitions will be stretched");
    }
    for (std::size_t j = 0; j < robot.size(); ++j)
      if (pose.values[j] && std::isfinite(*pose.values[j])) reached[j] = *pose.values[j];
    // joints sharing one motor cannot take different values: the robot follows the dominant one
    for (const auto& c : robot.default_couplings) {
      if (!c.mechanical) continue;
      const int dom = c.left_dominant ? c.left : c.right, fol = c.left_dominant ? c.right : c.left;
      const double want = c.kind == CouplingKind::mirrored ? -reached[dom] : reached[dom];
      const auto& follower = robot.joints[fol].name;
      const auto& leader = robot.joints[dom].name;
      if (pose.values[fol] && std::fabs(reached[fol] - want) > 0.01)  // more than sensor noise
        d.warn(options.file, line,
               where + ": " + follower + " = " + format_fixed(reached[fol], 4) + " but it shares a motor with " + leader +
                   " (" + format_fixed(reached[dom], 4) + "); the robot follows " + leader,
               "motor " + follower,
               follower + " differs from " + leader + ", with which it shares one motor; the robot follows " + leader);
    }
  }
  return d;
}

std::vector<double> robot_targets(const PoseValues& values, const RobotDescription& robot,
                                  const std::vector<double>& fallback) {
  std::vector<double> out(robot.size());
  for (std::size_t j = 0; j < robot.size(); ++j) {
    double v = j < values.size() && values[j] ? *values[j] : (j < fallback.size() ? fallback[j] : robot.joints[j].rest);
    if (!std::isfinite(v)) v = robot.joints[j].rest;
    out[j] = robot.joints[j].clamp(v);
  }
  return out;
}

}  // namespace kme
