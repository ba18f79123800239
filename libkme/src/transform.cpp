#include "kme/transform.hpp"

#include <cmath>

#include "kme/numbers.hpp"

namespace kme {

namespace {

// where each joint's value goes in the mirror image, and its sign there: its mirror partner's
// place and mirror sign, except for two joints that share one motor (a mechanical default
// coupling) and are each other's mirror: the motor is its own mirror image, so each of them
// mirrors onto itself; its sign is the mirror sign times the coupling's (a mirrored coupling
// turns the partner's sign back), so a pose whose follower agrees with its leader still does
struct MirrorTarget {
  std::size_t joint;
  double sign;
};

std::vector<MirrorTarget> mirror_targets(const RobotDescription& robot) {
  std::vector<MirrorTarget> target;
  for (std::size_t i = 0; i < robot.size(); ++i)
    target.push_back({static_cast<std::size_t>(robot.mirror_index[i]), static_cast<double>(robot.joints[i].mirror_sign)});
  for (const auto& c : robot.default_couplings)
    if (c.mechanical && c.left >= 0 && c.right >= 0 && robot.mirror_index[c.left] == c.right &&
        robot.mirror_index[c.right] == c.left)
      for (const int j : {c.left, c.right})
        target[j] = {static_cast<std::size_t>(j),
                     robot.joints[j].mirror_sign * (c.kind == CouplingKind::mirrored ? -1.0 : 1.0)};
  return target;
}

}  // namespace

Motion mirror(const Motion& motion, const RobotDescription& robot, std::string* error) {
  if (motion.joints != robot.joint_names()) {
    if (error) *error = "cannot mirror: the motion's joints are not those of robot '" + robot.name + "'";
    return motion;
  }
  const auto target = mirror_targets(robot);
  Motion out = motion;
  for (std::size_t p = 0; p < motion.poses.size(); ++p) {
    const auto& in = motion.poses[p].values;
    auto& values = out.poses[p].values;
    for (std::size_t i = 0; i < in.size(); ++i) {
      // value i moves to its mirror joint, with the sign flipped for rolls and yaws
      const std::size_t m = target[i].joint;
      if (!in[i]) {
        values[m] = std::nullopt;
        continue;
      }
      double v = target[i].sign * *in[i];
      values[m] = v == 0 ? 0.0 : v;  // no "-0" in files
    }
    // Bezier handles go with their values: the same times, the value offsets signed alike
    const auto& hin = motion.poses[p].handles;
    auto& handles = out.poses[p].handles;
    for (std::size_t i = 0; i < hin.size() && i < target.size(); ++i) {
      const std::size_t m = target[i].joint;
      if (m >= handles.size()) continue;
      handles[m] = hin[i];
      if (!handles[m]) continue;
      const double sign = target[i].sign;
      for (double* dv : {&handles[m]->in.dvalue, &handles[m]->out.dvalue}) *dv = *dv * sign == 0 ? 0.0 : *dv * sign;
    }
    // a stiffness goes to the mirror joint too (no sign)
    const auto& sin = motion.poses[p].stiffness;
    auto& stiffness = out.poses[p].stiffness;
    for (std::size_t i = 0; i < sin.size() && i < target.size(); ++i)
      if (target[i].joint < stiffness.size()) stiffness[target[i].joint] = sin[i];
  }
  return out;
}

Motion copy_side(const Motion& motion, const RobotDescription& robot, bool from_left, std::string* error) {
  const char* side = from_left ? "left" : "right";
  if (motion.joints != robot.joint_names()) {
    if (error) *error = "cannot copy a side: the motion's joints are not those of robot '" + robot.name + "'";
    return motion;
  }
  // the joints of that side's chains that mirror onto a partner on the other side (a motor two
  // joints share mirrors onto itself: kept, like the central joints)
  const auto target = mirror_targets(robot);
  std::vector<std::size_t> sources;
  for (std::size_t i = 0; i < robot.size() && i < target.size(); ++i) {
    const int c = robot.chain_index(robot.joints[i].chain);
    const auto m = target[i].joint;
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
      const auto m = target[i].joint;
      const double sign = target[i].sign;
      if (i < in.values.size() && m < to.values.size()) {
        if (in.values[i]) {
          const double v = sign * *in.values[i];
          to.values[m] = v == 0 ? 0.0 : v;
        } else {
          to.values[m] = std::nullopt;
        }
      }
      // a stiffness goes with its joint, as mirror() takes it
      if (!in.stiffness.empty() || !to.stiffness.empty()) {
        if (to.stiffness.size() < robot.size()) to.stiffness.resize(robot.size());
        if (m < to.stiffness.size()) to.stiffness[m] = i < in.stiffness.size() ? in.stiffness[i] : std::nullopt;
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

Motion clamp_to_limits(const Motion& motion, const RobotDescription& robot, Diagnostics* clamped) {
  if (motion.joints != robot.joint_names()) return motion;
  Motion out = motion;
  for (std::size_t p = 0; p < out.poses.size(); ++p)
    for (std::size_t j = 0; j < robot.size() && j < out.poses[p].values.size(); ++j) {
      auto& value = out.poses[p].values[j];
      const auto& joint = robot.joints[j];
      if (!value || !std::isfinite(*value) || joint.within_limits(*value)) continue;
      const double to = joint.clamp(*value);
      if (clamped) {
        const std::string limits = "[" + format_fixed(joint.min, 4) + ", " + format_fixed(joint.max, 4) + "]";
        clamped->warn("", 0,
                      "pose " + std::to_string(p + 1) + ": " + joint.name + " = " + format_fixed(*value, 4) +
                          " clamped to " + format_fixed(to, 4) + ", its limits " + limits,
                      "clamped " + joint.name, joint.name + " clamped to its limits " + limits);
      }
      value = to;
    }
  return out;
}

}  // namespace kme
