#include "kme/interpolation/joint_limits.hpp"

#include <cmath>

namespace kme {

double max_velocity(const Joint& joint) {
  return joint.max_velocity > 0 && std::isfinite(joint.max_velocity) ? joint.max_velocity : default_max_velocity;
}

void JointLimits::couple(double* row) const {
  for (std::size_t j = 0; j < follows.size(); ++j)
    if (follows[j] >= 0) row[j] = clamp(j, follow_sign[j] * row[follows[j]]);
}

JointLimits joint_limits(const RobotDescription& robot, double velocity_scale, double acceleration) {
  if (!(velocity_scale > 0) || !std::isfinite(velocity_scale)) velocity_scale = 1.0;
  if (!(acceleration > 0) || !std::isfinite(acceleration)) acceleration = default_max_acceleration;
  const std::size_t n = robot.size();
  JointLimits l;
  l.min.resize(n);
  l.max.resize(n);
  l.vmax.resize(n);
  l.amax.resize(n);
  l.rest.resize(n);
  l.follows.assign(n, -1);
  l.follow_sign.assign(n, 1.0);
  for (std::size_t j = 0; j < n; ++j) {
    const Joint& joint = robot.joints[j];
    l.min[j] = joint.min;
    l.max[j] = joint.max;
    l.vmax[j] = max_velocity(joint) * velocity_scale;
    const double a = joint.max_acceleration;
    l.amax[j] = a > 0 && std::isfinite(a) ? a : acceleration;
    l.rest[j] = joint.clamp(joint.rest);
  }
  // joints that share one motor follow the dominant one (Nao: RHipYawPitch follows LHipYawPitch)
  for (const auto& c : robot.default_couplings) {
    if (!c.mechanical || c.left < 0 || c.right < 0) continue;
    const int dominant = c.left_dominant ? c.left : c.right;
    const int follower = c.left_dominant ? c.right : c.left;
    l.follows[static_cast<std::size_t>(follower)] = dominant;
    l.follow_sign[static_cast<std::size_t>(follower)] = c.kind == CouplingKind::mirrored ? -1.0 : 1.0;
  }
  return l;
}

}  // namespace kme
