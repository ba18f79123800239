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

Motion copy_side(const Motion& motion, const RobotDescription& robot, bool from_left, std::string* error) {
  const char* side = from_left ? "left" : "right";
  if (motion.joints != robot.joint_names()) {
    if (error) *error = "cannot copy a side: the motion's joints are not those of robot '" + robot.name + "'";
    return motion;
  }
  // the joints of that side's chains that have a partner on the other side
  std::vector<std::size_t> sources;
  for (std::size_t i = 0; i < robot.size() && i < robot.mirror_index.size(); ++i) {
    const int c = robot.chain_index(robot.joints[i].chain);
    const auto m = static_cast<std::size_t>(robot.mirror_index[i]);
    if (c >= 0 && robot.chains[c].side == side && m != i && m < robot.size()) sources.push_back(i);
  }
  if (sources.empty()) {
    if (error) *error = "cannot copy a side: robot '" + robot.name + "' has no " + side + " joint with a mirror partner";
    return motion;
  }
  Motion out = motion;
  for (std::size_t p = 0; p < motion.poses.size(); ++p) {
    const Pose& in = motion.poses[p];
    Pose& to = out.poses[p];
    for (std::size_t i : sources) {
      const auto m = static_cast<std::size_t>(robot.mirror_index[i]);
      const double sign = robot.joints[i].mirror_sign;
      if (i < in.values.size() && m < to.values.size()) {
        if (in.values[i]) {
          const double v = sign * *in.values[i];
          to.values[m] = v == 0 ? 0.0 : v;
        } else {
          to.values[m] = std::nullopt;
        }
      }
      // handles go with their values, as mirror() takes them
      if (in.handles.empty()) {
        if (!to.handles.empty()) to.handles[m] = std::nullopt;
        continue;
      }
      if (to.handles.size() < in.handles.size()) to.handles.resize(in.handles.size());
      to.handles[m] = in.handles[i];
      if (!to.handles[m]) continue;
      for (double* dv : {&to.handles[m]->in.dvalue, &to.handles[m]->out.dvalue}) *dv = *dv * sign == 0 ? 0.0 : *dv * sign;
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
