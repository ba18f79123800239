// motion_balance.cpp - stability margins of poses and of a trajectory.
#include "kme/body/motion_balance.hpp"

#include <cmath>

namespace kme::body {

Balance standing_balance(BodyState& state, std::span<const double> pose, int* stance) {
  state.set_pose(pose);
  Stance st = stand(state, stance ? *stance : -1);
  if (stance) *stance = st.foot;
  return std::move(st.balance);
}

MotionBalance motion_balance(const BodyModelPtr& model, const Trajectory& trajectory, double rate) {
  MotionBalance out;
  out.rate = rate;
  BodyState state(model);
  std::vector<double> values(trajectory.joints());
  // each pose as the robot holds it (unset joints held, limits, shared motors): the one it starts
  // at, then the one each segment ends at
  const auto start = trajectory.start_pose();
  out.pose.push_back(trajectory.segments() > 0 && trajectory.segment(0).pose > 0 ? trajectory.segment(0).pose - 1 : 0);
  int stance = -1;  // the foot the pose before stood on (stand(): kme check's rule)
  out.poses.push_back(standing_balance(state, start, &stance));
  out.time.push_back(0);
  for (std::size_t s = 0; s < trajectory.segments(); ++s) {
    trajectory.keyframe(s, values);
    out.pose.push_back(trajectory.segment(s).pose);
    out.poses.push_back(standing_balance(state, values, &stance));
    out.time.push_back(trajectory.segment(s).end());
  }
  // along playback: sample i at i / rate, up to the first at or after the end
  if (!(rate > 0) || !std::isfinite(rate)) return out;
  const double period = 1.0 / rate;
  const double end = trajectory.duration();
  out.lowest = INFINITY;
  stance = -1;
  for (std::size_t i = 0;; ++i) {
    const double t = static_cast<double>(i) * period;
    trajectory.value(t, values);
    const double margin = standing_balance(state, values, &stance).margin;
    out.times.push_back(t);
    out.margins.push_back(margin);
    if (margin < out.lowest) {
      out.lowest = margin;
      out.lowest_time = t;
    }
    if (margin < 0 && t < end) out.outside_s += std::min(period, end - t);
    if (t >= end) break;
  }
  return out;
}

}  // namespace kme::body
