#include "motion_plan.hpp"

#include <cmath>
#include <limits>

#include "kme/interpolation/linear.hpp"

namespace kme::server::detail {

MotionPlan::MotionPlan(std::uint64_t id, Kind kind, std::size_t joints, std::size_t segments,
                       bool reports_end, int first_pose)
    : id_(id),
      kind_(kind),
      joints_(joints),
      reports_end_(reports_end),
      first_pose_(first_pose),
      values_(segments * joints, std::numeric_limits<double>::quiet_NaN()),
      nominal_(segments, 0.0),
      rows_((segments + 1) * joints, 0.0),
      start_(segments, 0.0),
      length_(segments, 0.0) {}

std::unique_ptr<MotionPlan> MotionPlan::hold(std::uint64_t id, std::size_t joints) {
  return std::unique_ptr<MotionPlan>(new MotionPlan(id, Kind::hold, joints, 0, false, 0));
}

std::unique_ptr<MotionPlan> MotionPlan::move(std::uint64_t id, std::size_t joints, std::size_t segments,
                                             bool reports_end, int first_pose) {
  return std::unique_ptr<MotionPlan>(new MotionPlan(id, Kind::move, joints, segments, reports_end, first_pose));
}

void MotionPlan::set_segment(std::size_t s, const PoseValues& values, double nominal) {
  if (s >= nominal_.size()) return;
  nominal_[s] = std::isfinite(nominal) && nominal > 0 ? nominal : 0.0;
  double* row = &values_[s * joints_];
  for (std::size_t j = 0; j < joints_; ++j) {
    const bool set = j < values.size() && values[j].has_value() && std::isfinite(*values[j]);
    row[j] = set ? *values[j] : std::numeric_limits<double>::quiet_NaN();
  }
}

void MotionPlan::resolve(std::span<const double> start, const JointLimits& limits) noexcept {
  const std::size_t n = joints_;
  double* row0 = rows_.data();
  for (std::size_t j = 0; j < n; ++j) {
    const double v = j < start.size() ? start[j] : 0.0;
    row0[j] = limits.clamp(j, std::isfinite(v) ? v : limits.clamp(j, 0.0));
  }
  limits.couple(row0);
  double t = 0;
  for (std::size_t s = 0; s < nominal_.size(); ++s) {
    const double* prev = &rows_[s * n];
    double* next = &rows_[(s + 1) * n];
    const double* want = &values_[s * n];
    for (std::size_t j = 0; j < n; ++j) next[j] = std::isnan(want[j]) ? prev[j] : limits.clamp(j, want[j]);
    limits.couple(next);
    double needed = 0;  // the time the slowest joint needs at its velocity limit
    for (std::size_t j = 0; j < n; ++j) {
      const double vmax = limits.vmax[j];
      if (vmax > 0) {
        const double need = std::fabs(next[j] - prev[j]) / vmax;
        if (need > needed) needed = need;
      }
    }
    start_[s] = t;
    length_[s] = nominal_[s] > needed ? nominal_[s] : needed;
    t += length_[s];
  }
  total_ = t;
  cursor_ = 0;
}

bool MotionPlan::sample(double t, std::span<double> out) noexcept {
  const std::size_t n = joints_ < out.size() ? joints_ : out.size();
  const std::size_t count = nominal_.size();
  while (cursor_ < count && t >= start_[cursor_] + length_[cursor_]) ++cursor_;
  if (cursor_ >= count) {
    const double* last = &rows_[count * joints_];
    for (std::size_t j = 0; j < n; ++j) out[j] = last[j];
    if (count > 0) cursor_ = count - 1;  // pose_index() stays on the last pose
    return true;
  }
  const double* a = &rows_[cursor_ * joints_];
  const double* b = &rows_[(cursor_ + 1) * joints_];
  for (std::size_t j = 0; j < n; ++j) out[j] = kme::lerp_joint(a[j], b[j], t, start_[cursor_], length_[cursor_]);
  return false;
}

}  // namespace kme::server::detail
