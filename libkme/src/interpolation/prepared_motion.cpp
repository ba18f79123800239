#include "kme/interpolation/prepared_motion.hpp"

#include <cmath>

namespace kme {

static_assert(static_cast<int>(Interpolation::bezier) == static_cast<int>(kernel::Kind::bezier) &&
                  static_cast<int>(Interpolation::spline) == static_cast<int>(kernel::Kind::spline) &&
                  static_cast<int>(Interpolation::sine) == static_cast<int>(kernel::Kind::sine) &&
                  static_cast<int>(Interpolation::minimum_jerk) == static_cast<int>(kernel::Kind::minimum_jerk) &&
                  static_cast<int>(Interpolation::cubic) == static_cast<int>(kernel::Kind::cubic) &&
                  static_cast<int>(Interpolation::linear) == static_cast<int>(kernel::Kind::linear),
              "kme::Interpolation and kme::kernel::Kind number the kinds alike");

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

// the value a pose sets for joint j, if it sets one
bool sets(const Pose& pose, std::size_t j, double* v) {
  if (j >= pose.values.size() || !pose.values[j] || !std::isfinite(*pose.values[j])) return false;
  *v = *pose.values[j];
  return true;
}

const JointHandles* handles_of(const Pose& pose, std::size_t j) {
  return j < pose.handles.size() && pose.handles[j] ? &*pose.handles[j] : nullptr;
}

}  // namespace

PreparedMotion::PreparedMotion(const Motion& motion, const JointLimits& limits, const PrepareOptions& options) {
  const std::size_t n = limits.size();
  const std::size_t count = motion.poses.size();
  first_ = options.first < count ? options.first : count;
  const std::size_t end = options.end < count ? options.end : count;
  const std::size_t segments = end > first_ ? end - first_ : 0;
  const double scale = options.time_scale > 0 && std::isfinite(options.time_scale) ? options.time_scale : 1.0;

  vmax_ = limits.vmax;
  lo_ = limits.min;
  hi_ = limits.max;
  const bool coupled = limits.follows.size() == n && limits.follow_sign.size() == n;
  follows_ = coupled ? limits.follows : std::vector<int>(n, -1);
  follow_sign_ = coupled ? limits.follow_sign : std::vector<double>(n, 1.0);
  knots_.assign(segments * n, nan);
  kinds_.assign(segments, 0);
  nominal_.assign(segments, 0.0);
  fixed_.assign(segments, nan);
  handle_at_.assign(segments, 0);
  std::size_t bezier_segments = 0;
  for (std::size_t s = 0; s < segments; ++s)
    if (motion.poses[first_ + s].interpolation == Interpolation::bezier) ++bezier_segments;
  handles_.reserve(bezier_segments * n * kernel::Bezier::size);

  // a follower is set where its dominant joint is
  auto source = [&](std::size_t j) { return follows_[j] >= 0 ? static_cast<std::size_t>(follows_[j]) : j; };
  std::vector<char> set_now(n, 0);
  for (std::size_t s = 0; s < segments; ++s) {
    const std::size_t p = first_ + s;
    const Pose& pose = motion.poses[p];
    double* row = &knots_[s * n];
    const double* prev = s == 0 ? nullptr : row - n;
    // keyframe: set values clamped, the others hold; then shared motors
    for (std::size_t j = 0; j < n; ++j) {
      double v = 0;
      set_now[j] = sets(pose, j, &v);
      row[j] = set_now[j] ? limits.clamp(j, v) : (prev ? prev[j] : nan);
    }
    for (std::size_t j = 0; j < n; ++j) {
      const int d = follows_[j];
      if (d < 0) continue;
      const double dv = row[d];
      row[j] = std::isnan(dv) ? nan : limits.clamp(j, follow_sign_[j] * dv);
    }
    kinds_[s] = static_cast<unsigned char>(pose.interpolation);
    const double nominal = pose.time * scale;
    nominal_[s] = std::isfinite(nominal) && nominal > 0 ? nominal : 0.0;

    // Bezier: the out handle of the keyframe before (if the joint was set there) and this one's in handle
    if (pose.interpolation == Interpolation::bezier) {
      handle_at_[s] = handles_.size();
      const bool previous_key = s > 0 || options.continues;
      const Pose* before = previous_key && p > 0 ? &motion.poses[p - 1] : nullptr;
      for (std::size_t j = 0; j < n; ++j) {
        const std::size_t k = source(j);
        double h[kernel::Bezier::size];
        double unused = 0;
        const bool moves = set_now[k];
        const JointHandles* in = moves ? handles_of(pose, k) : nullptr;
        const JointHandles* out = moves && before && sets(*before, k, &unused) ? handles_of(*before, k) : nullptr;
        const double t = std::isfinite(pose.time) && pose.time > 0 ? pose.time : 0.0;
        kernel::Bezier::normalize(t, out ? out->out.dt : nan, out ? out->out.dvalue : 0.0, in ? in->in.dt : nan,
                                  in ? in->in.dvalue : 0.0, h);
        // a joint that holds does not move; a follower moves with its dominant
        if (!moves) h[2] = h[3] = 0.0;
        if (k != j) {
          h[2] *= follow_sign_[j];
          h[3] *= follow_sign_[j];
        }
        handles_.insert(handles_.end(), h, h + kernel::Bezier::size);
      }
    }
    // the segment depends on the start pose where a joint is first set
    bool depends = false;
    for (std::size_t j = 0; j < n && !depends; ++j) depends = !std::isnan(row[j]) && (s == 0 || std::isnan(prev[j]));
    fixed_[s] = depends ? nan : -1.0;  // computed below, once the view is complete
  }
  point_view();
  view_.first_scale = options.first_scale > 0 && std::isfinite(options.first_scale) ? options.first_scale : 1.0;
  for (std::size_t s = 0; s < segments; ++s)
    if (!std::isnan(fixed_[s])) fixed_[s] = kernel::segment_time(view_, s, nullptr, nullptr);
}

void PreparedMotion::point_view() {
  view_.joints = vmax_.size();
  view_.segments = kinds_.size();
  view_.knots = knots_.data();
  view_.kinds = kinds_.data();
  view_.nominal = nominal_.data();
  view_.fixed = fixed_.data();
  view_.handle_at = handle_at_.data();
  view_.handles = handles_.data();
  view_.vmax = vmax_.data();
  view_.lo = lo_.data();
  view_.hi = hi_.data();
  view_.follows = follows_.data();
  view_.follow_sign = follow_sign_.data();
}

std::size_t PreparedMotion::memory_bytes() const {
  return knots_.capacity() * sizeof(double) + kinds_.capacity() + (nominal_.capacity() + fixed_.capacity()) * sizeof(double) +
         handle_at_.capacity() * sizeof(std::size_t) + handles_.capacity() * sizeof(double) +
         (vmax_.capacity() + lo_.capacity() + hi_.capacity() + follow_sign_.capacity()) * sizeof(double) +
         follows_.capacity() * sizeof(int);
}

}  // namespace kme
