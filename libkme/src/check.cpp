#include "kme/check.hpp"

#include <cmath>

#include "kme/numbers.hpp"

namespace kme {

Diagnostics check_motion(const Motion& motion, const RobotDescription& robot, const CheckOptions& options) {
  Diagnostics d;
  if (motion.joints != robot.joint_names()) {
    d.error(options.file, 0, "the motion's joints are not those of robot '" + robot.name + "'");
    return d;
  }
  std::vector<double> reached = options.start_pose ? *options.start_pose : robot.rest_pose();
  for (std::size_t p = 0; p < motion.poses.size(); ++p) {
    const auto& pose = motion.poses[p];
    const int line = pose.source_line;
    // readers name unnamed poses "pose N": say that only once
    const std::string number = "pose " + std::to_string(p + 1);
    const std::string where = number + (pose.name.empty() || pose.name == number ? "" : " '" + pose.name + "'");
    if (!std::isfinite(pose.time) || pose.time < 0)
      d.warn(options.file, line, where + ": transition time " + format_double(pose.time) + " is not a time");
    else if (pose.time == 0)
      d.warn(options.file, line, where + ": transition time is 0 (the robot is asked to jump)");

    double worst_ratio = 0;
    int worst_joint = -1;
    for (std::size_t j = 0; j < robot.size(); ++j) {
      if (!pose.values[j]) continue;
      const double v = *pose.values[j];
      const auto& joint = robot.joints[j];
      if (!std::isfinite(v)) {
        d.warn(options.file, line, where + ": " + joint.name + " is not a number");
        continue;
      }
      if (!joint.within_limits(v))
        d.warn(options.file, line,
               where + ": " + joint.name + " = " + format_fixed(v, 4) + " is outside its limits [" +
                   format_fixed(joint.min, 4) + ", " + format_fixed(joint.max, 4) + "]; it will be clamped on the robot");
      // speed needed for this transition, against the joint's rating
      if (options.check_speed && joint.max_velocity > 0 && pose.time > 0 && (p > 0 || options.start_pose)) {
        double speed = std::fabs(v - reached[j]) / pose.time;
        double ratio = speed / joint.max_velocity;
        if (ratio > worst_ratio) {
          worst_ratio = ratio;
          worst_joint = static_cast<int>(j);
        }
      }
    }
    if (worst_ratio > 1)
      d.warn(options.file, line,
             where + ": " + robot.joints[worst_joint].name + " would need " +
                 format_fixed(worst_ratio * robot.joints[worst_joint].max_velocity, 2) + " rad/s (max " +
                 format_fixed(robot.joints[worst_joint].max_velocity, 2) + "); the transition will be stretched");
    for (std::size_t j = 0; j < robot.size(); ++j)
      if (pose.values[j] && std::isfinite(*pose.values[j])) reached[j] = *pose.values[j];
    // joints sharing one motor cannot take different values: the robot follows the dominant one
    for (const auto& c : robot.default_couplings) {
      if (!c.mechanical) continue;
      const int dom = c.left_dominant ? c.left : c.right, fol = c.left_dominant ? c.right : c.left;
      const double want = c.kind == CouplingKind::mirrored ? -reached[dom] : reached[dom];
      if (pose.values[fol] && std::fabs(reached[fol] - want) > 0.01)  // more than sensor noise
        d.warn(options.file, line,
               where + ": " + robot.joints[fol].name + " = " + format_fixed(reached[fol], 4) + " but it shares a motor with " +
                   robot.joints[dom].name + " (" + format_fixed(reached[dom], 4) + "); the robot follows " +
                   robot.joints[dom].name);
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
