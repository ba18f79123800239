#include "kme/transform.hpp"

namespace kme {

Motion mirror(const Motion& motion, const RobotDescription& robot, std::string* error) {
  if (motion.joints != robot.joint_names()) {
    if (error) *error = "cannot mirror: the motion's joints are not those of robot '" + robot.name + "'";
    return motion;
  }
  Motion out = motion;
  for (std::size_t p = 0; p < motion.poses.size(); ++p) {
    const auto& in = motion.poses[p].values;
    auto& values = out.poses[p].values;
    for (std::size_t i = 0; i < in.size(); ++i) {
      // value i moves to its mirror joint, with the sign flipped for rolls and yaws
      std::size_t m = static_cast<std::size_t>(robot.mirror_index[i]);
      if (!in[i]) {
        values[m] = std::nullopt;
        continue;
      }
      double v = robot.joints[i].mirror_sign * *in[i];
      values[m] = v == 0 ? 0.0 : v;  // no "-0" in files
    }
    // Bezier handles go with their values: the same times, the value offsets signed alike
    const auto& hin = motion.poses[p].handles;
    auto& handles = out.poses[p].handles;
    for (std::size_t i = 0; i < hin.size() && i < robot.mirror_index.size(); ++i) {
      const std::size_t m = static_cast<std::size_t>(robot.mirror_index[i]);
      if (m >= handles.size()) continue;
      handles[m] = hin[i];
      if (!handles[m]) continue;
      const double sign = robot.joints[i].mirror_sign;
      for (double* dv : {&handles[m]->in.dvalue, &handles[m]->out.dvalue}) *dv = *dv * sign == 0 ? 0.0 : *dv * sign;
    }
  }
  return out;
}

Motion scale_time(const Motion& motion, double factor) {
  Motion out = motion;
  for (auto& pose : out.poses) {
    pose.time *= factor;
    // Bezier handle times are seconds too: scaled alike, the curve keeps its shape
    for (auto& h : pose.handles)
      if (h) {
        h->in.dt *= factor;
        h->out.dt *= factor;
      }
  }
  return out;
}

}  // namespace kme
