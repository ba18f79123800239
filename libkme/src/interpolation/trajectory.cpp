#include "kme/interpolation/trajectory.hpp"

#include "kme/interpolation/follower.hpp"

#include <algorithm>
#include <cmath>

namespace kme {

Trajectory resolve(const Motion& motion, const JointLimits& limits, const ResolveOptions& options) {
  Trajectory t;
  const std::size_t n = limits.size();
  t.limits_ = limits;
  const std::size_t first = std::min(options.first, motion.poses.size());
  std::vector<double> start(n);
  PrepareOptions prepare;
  prepare.time_scale = options.time_scale;
  if (options.start) {
    // from where the robot is: an ease-in to the first pose, then the motion
    for (std::size_t j = 0; j < n; ++j) start[j] = j < options.start->size() ? (*options.start)[j] : limits.rest[j];
    prepare.first = first;
    prepare.first_scale = options.approach_scale;
  } else {
    // at rest at the first pose (unset joints at the rest pose), then on from it as designed
    for (std::size_t j = 0; j < n; ++j) {
      const Pose* pose = first < motion.poses.size() ? &motion.poses[first] : nullptr;
      const bool set = pose && j < pose->values.size() && pose->values[j] && std::isfinite(*pose->values[j]);
      start[j] = set ? *pose->values[j] : limits.rest[j];
    }
    prepare.first = first + 1;
    prepare.continues = true;
  }
  t.prepared_ = PreparedMotion(motion, limits, prepare);
  const kernel::MotionView& view = t.prepared_.view();
  const std::size_t segments = view.segments;

  // play it through once: the playhead's durations, starts and spline velocities
  std::vector<double> scratch(3 * n);
  kernel::Playhead head;
  head.begin(view, start.data(), scratch.data());
  t.start_.assign(head.start(), head.start() + n);
  bool spline = false;
  for (std::size_t s = 0; s < segments; ++s) spline = spline || view.kinds[s] == static_cast<unsigned char>(kernel::Kind::spline);
  if (spline) t.tangents_.resize(segments * n);
  t.info_.resize(segments);
  t.ends_.resize(segments);
  for (std::size_t s = 0; s < segments; ++s) {
    SegmentInfo& info = t.info_[s];
    info.pose = t.prepared_.first_pose() + s;
    info.kind = t.prepared_.kind(s);
    info.start = head.segment_start();
    info.duration = head.segment_duration();
    info.nominal = view.nominal[s];
    int who = -1;
    const double need = kernel::segment_need(view, s, t.start_.data(), &who);
    info.limiting_joint = need >= info.nominal && need > 0 ? who : -1;
    t.ends_[s] = info.start + info.duration;
    if (spline) std::copy(head.tangents_out(), head.tangents_out() + n, &t.tangents_[s * n]);
    head.next_segment();
  }
  return t;
}

std::size_t Trajectory::segment_at(double t) const {
  // the first segment that ends after t (segments of no duration are passed over)
  return static_cast<std::size_t>(std::upper_bound(ends_.begin(), ends_.end(), t) - ends_.begin());
}

void Trajectory::keyframe(std::size_t s, std::span<double> out) const {
  const std::size_t n = joints();
  for (std::size_t j = 0; j < n && j < out.size(); ++j) {
    const double v = s < segments() ? prepared_.knot(s, j) : start_[j];
    out[j] = std::isnan(v) ? start_[j] : v;
  }
}

void Trajectory::value(double t, std::span<double> out) const { evaluate(t, 0, out); }

void Trajectory::derivative(double t, int order, std::span<double> out) const { evaluate(t, order, out); }

void Trajectory::evaluate(double t, int order, std::span<double> out) const {
  const std::size_t n = joints();
  const kernel::MotionView& m = prepared_.view();
  const std::size_t s = segment_at(t);
  if (s >= segments()) {
    keyframe(segments() > 0 ? segments() - 1 : 0, out);
    if (order != 0)
      for (std::size_t j = 0; j < n && j < out.size(); ++j) out[j] = 0.0;
    return;
  }
  // as kernel::Playhead::sample does it
  const double c = info_[s].start, T = info_[s].duration;
  const bool timed = T > 0.0;
  double r = timed ? (t - c) / T : 1.0;
  if (!(r > 0.0)) r = 0.0;
  if (r > 1.0) r = 1.0;
  const unsigned char kind = m.kinds[s];
  const double* b = m.knots + s * n;
  const double* a = s == 0 ? start_.data() : b - n;
  const double* h = kind == static_cast<unsigned char>(kernel::Kind::bezier) ? m.handles + m.handle_at[s] : nullptr;
  const double* lo = !tangents_.empty() && s > 0 ? &tangents_[(s - 1) * n] : nullptr;
  const double* hi = !tangents_.empty() ? &tangents_[s * n] : nullptr;
  if (out.size() < n) return;  // the caller's buffer holds a value per joint
  double* row = out.data();
  for (std::size_t j = 0; j < n; ++j) {
    const double va = std::isnan(a[j]) ? start_[j] : a[j];
    const double vb = std::isnan(b[j]) ? start_[j] : b[j];
    const double* hj = h ? h + kernel::Bezier::size * j : nullptr;
    const double ma = lo ? lo[j] : 0.0, mb = hi ? hi[j] : 0.0;
    if (order == 0) {
      row[j] = kernel::clamp_joint(m, j, kernel::segment_value(kind, va, vb, ma, mb, T, hj, r, 0));
    } else {
      const double d = timed ? kernel::segment_value(kind, va, vb, ma, mb, T, hj, r, order) : 0.0;
      row[j] = order == 1 ? (timed ? d / T : 0.0) : (timed ? d / (T * T) : 0.0);
    }
  }
  if (order == 0) {
    kernel::couple_joints(m, row, nullptr);
  } else {
    for (std::size_t j = 0; j < n; ++j)
      if (m.follows && m.follows[j] >= 0) row[j] = m.follow_sign[j] * row[static_cast<std::size_t>(m.follows[j])];
  }
}

Samples Trajectory::samples(double rate_hz) const {
  Samples out;
  const std::size_t n = joints();
  const double period = rate_hz > 0 && std::isfinite(rate_hz) ? 1.0 / rate_hz : 0.01;
  std::vector<double> scratch(3 * n), row(n);
  kernel::Playhead head;
  head.begin(prepared_.view(), start_.data(), scratch.data());
  const std::size_t rows = static_cast<std::size_t>(std::ceil(duration() / period)) + 2;
  out.times.reserve(rows);
  out.values.reserve(rows * n);
  // the start pose, then one row per control cycle as kme-server's loop computes it: the plan's
  // target through the follower (follower.hpp), from rest, until the plan is over and every joint
  // has arrived
  std::vector<double> x(start_), v(n, 0.0), before(start_);
  out.times.push_back(0.0);
  out.values.insert(out.values.end(), start_.begin(), start_.end());
  const JointLimits& l = limits_;
  for (std::size_t cycle = 1;; ++cycle) {
    const double t = static_cast<double>(cycle) * period;
    const bool done = head.sample(t, row.data());
    bool settled = true;
    for (std::size_t j = 0; j < n; ++j) {
      const double r = l.clamp(j, row[j]);
      const double amax = j < l.amax.size() ? l.amax[j] : default_max_acceleration;
      const FollowLimits fl{l.min[j], l.max[j], l.vmax[j], amax};
      const Followed f = follow(x[j], v[j], r, before[j], stop_point(prepared_, head, j, v[j]), fl, period);
      settled = settled && arrived(f.position, f.velocity, r, amax, period);
      x[j] = f.position;
      v[j] = f.velocity;
      before[j] = r;
    }
    out.times.push_back(t);
    out.values.insert(out.values.end(), x.begin(), x.end());
    if (done && settled) break;
  }
  return out;
}

}  // namespace kme
