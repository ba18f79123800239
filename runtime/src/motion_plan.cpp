#include "motion_plan.hpp"

#include "kme/interpolation/follower.hpp"

#include <cmath>
#include <limits>

namespace kme::server::detail {

std::unique_ptr<MotionPlan> MotionPlan::stop(std::uint64_t id, std::size_t joints, double stop_time) {
  std::unique_ptr<MotionPlan> plan(new MotionPlan(id, Kind::stop, false));
  plan->from_.assign(joints, 0.0);
  plan->speed_.assign(joints, 0.0);
  plan->stop_time_ = std::isfinite(stop_time) && stop_time > 0 ? stop_time : 0.0;
  return plan;
}

std::unique_ptr<MotionPlan> MotionPlan::move(std::uint64_t id, PreparedMotion prepared, bool reports_end) {
  std::unique_ptr<MotionPlan> plan(new MotionPlan(id, Kind::move, reports_end));
  plan->scratch_.assign(3 * prepared.joints(), 0.0);
  plan->prepared_ = std::move(prepared);
  return plan;
}

void MotionPlan::set_stiffness(const Motion& motion) {
  stiffness_.clear();
  if (kind_ != Kind::move || !motion.has_stiffness() || prepared_.segments() == 0) return;
  const std::size_t n = prepared_.joints(), first = prepared_.first_pose();
  stiffness_.assign(prepared_.segments() * n, std::numeric_limits<double>::quiet_NaN());
  for (std::size_t s = 0; s < prepared_.segments(); ++s) {
    // segment 0 (the ease-in into pose `first`) takes the stiffness of every pose up to it
    const std::size_t lo = s == 0 ? 0 : first + s, hi = first + s;
    for (std::size_t p = lo; p <= hi && p < motion.poses.size(); ++p) {
      const auto& stiffness = motion.poses[p].stiffness;
      for (std::size_t j = 0; j < n && j < stiffness.size(); ++j)
        if (stiffness[j] && std::isfinite(*stiffness[j]))
          stiffness_[s * n + j] = *stiffness[j] < 0 ? 0.0 : *stiffness[j] > 1 ? 1.0 : *stiffness[j];
    }
  }
}

double MotionPlan::estimate_duration(std::span<const double> start) const {
  if (kind_ == Kind::stop) return stop_time_;
  std::vector<double> scratch(3 * prepared_.joints()), pose(prepared_.joints(), 0.0);
  for (std::size_t j = 0; j < pose.size() && j < start.size(); ++j) pose[j] = start[j];
  kernel::Playhead head;
  head.begin(prepared_.view(), pose.data(), scratch.data());
  return head.duration();
}

void MotionPlan::begin(std::span<const double> start, std::span<const double> velocity, const JointLimits& limits,
                       std::span<const double> amax) noexcept {
  if (kind_ == Kind::move) {
    // the start pose has one value per joint (the loop's commanded pose)
    head_.begin(prepared_.view(), start.data(), scratch_.data());
    duration_ = head_.duration();
    stiffness_next_ = 0;
    return;
  }
  limits_ = &limits;
  bool moving = false;
  double needed = stop_time_;  // the time the hardest-braking joint needs at its acceleration limit
  for (std::size_t j = 0; j < from_.size(); ++j) {
    const double p = j < start.size() && std::isfinite(start[j]) ? start[j] : 0.0;
    double v = j < velocity.size() && std::isfinite(velocity[j]) ? velocity[j] : 0.0;
    const double vmax = limits.vmax[j];
    v = v > vmax ? vmax : (v < -vmax ? -vmax : v);
    from_[j] = limits.clamp(j, p);
    speed_[j] = v;
    moving = moving || v != 0.0;
    if (j < amax.size() && amax[j] > 0 && std::fabs(v) / amax[j] > needed) needed = std::fabs(v) / amax[j];
  }
  duration_ = moving ? needed : 0.0;
}

bool MotionPlan::sample(double t, std::span<double> out) noexcept {
  if (kind_ == Kind::move) return head_.sample(t, out.data());
  // constant deceleration: p(t) = p0 + v0 (t - t^2 / 2T) up to T, then p0 + v0 T / 2
  const double T = duration_;
  const double tau = t < T ? t : T;
  const double travelled = T > 0 ? tau - tau * tau / (2.0 * T) : 0.0;
  for (std::size_t j = 0; j < from_.size() && j < out.size(); ++j)
    out[j] = limits_->clamp(j, from_[j] + speed_[j] * travelled);
  limits_->couple(out.data());
  return t >= T;
}

void MotionPlan::take_stiffness(std::span<double> desired) noexcept {
  if (stiffness_.empty()) return;
  const std::size_t n = prepared_.joints(), segments = prepared_.segments();
  const std::size_t now = head_.segment() < segments ? head_.segment() : segments - 1;
  for (; stiffness_next_ <= now; ++stiffness_next_)
    for (std::size_t j = 0; j < n && j < desired.size(); ++j)
      if (const double v = stiffness_[stiffness_next_ * n + j]; !std::isnan(v)) desired[j] = v;
}

double MotionPlan::stop_point(std::size_t j, double velocity) const noexcept {
  if (kind_ != Kind::move) return std::numeric_limits<double>::quiet_NaN();
  return kme::stop_point(prepared_, head_, j, velocity);
}

int MotionPlan::pose_index() const {
  if (kind_ != Kind::move || prepared_.segments() == 0) return static_cast<int>(prepared_.first_pose());
  const std::size_t s = head_.segment() < prepared_.segments() ? head_.segment() : prepared_.segments() - 1;
  return static_cast<int>(prepared_.first_pose() + s);
}

}  // namespace kme::server::detail
