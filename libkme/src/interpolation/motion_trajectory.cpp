#include "kme/interpolation/motion_trajectory.hpp"

#include "kme/interpolation/linear.hpp"

namespace kme {

MotionTrajectory::MotionTrajectory(const Motion& motion, std::vector<double> start_pose, double scale,
                                   std::size_t first_pose)
    : start_(std::move(start_pose)) {
  starts_.push_back(0.0);
  std::vector<double> previous = start_;
  for (std::size_t k = first_pose; k < motion.poses.size(); ++k) {
    const auto& pose = motion.poses[k];
    // resolve unset joints to the value reached so far
    std::vector<double> target = previous;
    for (std::size_t j = 0; j < target.size() && j < pose.values.size(); ++j)
      if (pose.values[j]) target[j] = *pose.values[j];
    double duration = pose.time * scale;
    double t0 = starts_.back();
    // one interpolator per pose's interpolation kind (linear is the only one so far)
    segments_.push_back(std::make_unique<LinearSegment>(previous, target, t0, duration));
    starts_.push_back(t0 + duration);
    targets_.push_back(target);
    previous = std::move(target);
  }
}

std::size_t MotionTrajectory::segment_at(double t) const {
  for (std::size_t k = 0; k < segments_.size(); ++k)
    if (t < starts_[k + 1]) return k;
  return segments_.size();
}

void MotionTrajectory::value(double t, std::span<double> out) const {
  std::size_t k = segment_at(t);
  if (k == segments_.size()) {
    const auto& last = targets_.empty() ? start_ : targets_.back();
    for (std::size_t j = 0; j < last.size(); ++j) out[j] = last[j];
    return;
  }
  segments_[k]->value(t, out);
}

}  // namespace kme
