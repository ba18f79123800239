// The playhead: a prepared motion played forward in time, allocation-free, one segment ahead.
//
// This is the one rule by which KME turns a motion into joint targets; kme-server's control loop,
// `kme sample`, libkme's Trajectory and the executor all run it:
//  - segment s goes from keyframe s-1 (the start pose for s = 0) to keyframe s with the kind of
//    pose s; keyframes are clamped to the joint limits and joints sharing a motor follow their
//    dominant joint (the preparer does that), and a joint the poses have not set yet holds its
//    start value (NaN in the keyframes);
//  - segment s lasts T_s = max(nominal_s, need_s): need_s is the shortest time in which no joint
//    exceeds its velocity limit with this kind's peak speed (peak_factor x the mean, or the exact
//    peak of a Bezier segment); the first segment's limits are multiplied by first_scale (the
//    ease-in from where the robot is);
//  - segment starts are summed in order: c_0 = 0, c_(s+1) = c_s + T_s; at elapsed time e the
//    segment with c_s <= e < c_(s+1) is evaluated at r = (e - c_s) / T_s, and from c_S on the last
//    keyframe holds;
//  - spline tangents need the next segment's duration: the playhead resolves one segment ahead;
//  - every value is clamped to its joint's limits and followers take their dominant's value.
// Durations that do not depend on the start pose come precomputed (`fixed`), so begin() costs
// O(joints x the segments where a joint is first set + segments) and each step O(joints).
//
// Interpolation kernel (see linear.hpp): executor.hpp carries the marked block verbatim.
#pragma once

#include <cstddef>

#include "kme/interpolation/bezier.hpp"
#include "kme/interpolation/cubic.hpp"
#include "kme/interpolation/linear.hpp"
#include "kme/interpolation/minimum_jerk.hpp"
#include "kme/interpolation/sine.hpp"
#include "kme/interpolation/spline.hpp"

namespace kme::kernel {

// kernel:begin playhead
enum class Kind : unsigned char { linear = 0, cubic = 1, minimum_jerk = 2, sine = 3, spline = 4, bezier = 5 };
inline constexpr int kind_count = 6;

// a prepared motion; the arrays belong to whoever prepared it and outlive the playhead
struct MotionView {
  std::size_t joints = 0, segments = 0;
  const double* knots = nullptr;          // segments x joints: keyframe s; NaN = the start value
  const unsigned char* kinds = nullptr;   // per segment, a Kind
  const double* nominal = nullptr;        // per segment: seconds (time scale applied), >= 0
  const double* fixed = nullptr;          // per segment: T_s if it does not depend on the start, else NaN
  const std::size_t* handle_at = nullptr; // per segment: first of its joints x 4 handle values (bezier)
  const double* handles = nullptr;
  const double* vmax = nullptr;           // per joint: rad/s > 0 (infinity: no limit)
  const double* lo = nullptr;             // per joint: limits
  const double* hi = nullptr;
  const int* follows = nullptr;           // per joint: dominant joint or -1 (null: none)
  const double* follow_sign = nullptr;    // +1 or -1
  double first_scale = 1.0;               // factor on the first segment's velocity limits
};

inline double clamp_joint(const MotionView& m, std::size_t j, double v) {
  return v < m.lo[j] ? m.lo[j] : (v > m.hi[j] ? m.hi[j] : v);
}

// followers take their dominant joint's value (and velocity), clamped
inline void couple_joints(const MotionView& m, double* row, double* velocity) {
  if (m.follows == nullptr) return;
  for (std::size_t j = 0; j < m.joints; ++j) {
    const int d = m.follows[j];
    if (d < 0) continue;
    row[j] = clamp_joint(m, j, m.follow_sign[j] * row[d]);
    if (velocity != nullptr) velocity[j] = m.follow_sign[j] * velocity[d];
  }
}

// the start pose as the playhead uses it: clamped (a non-finite value becomes 0, clamped) and coupled
inline void prepare_start(const MotionView& m, const double* in, double* out) {
  for (std::size_t j = 0; j < m.joints; ++j) {
    const double v = in[j];
    out[j] = clamp_joint(m, j, v - v == 0.0 ? v : 0.0);
  }
  couple_joints(m, out, nullptr);
}

inline double peak_factor(unsigned char kind) {
  switch (static_cast<Kind>(kind)) {
    case Kind::linear: return Linear::peak_factor;
    case Kind::cubic: return Cubic::peak_factor;
    case Kind::minimum_jerk: return MinimumJerk::peak_factor;
    case Kind::sine: return Sine::peak_factor;
    case Kind::spline: return Spline::peak_factor;
    case Kind::bezier: return 0.0;  // per joint: Bezier::peak_rate
  }
  return 1.0;
}

// the shortest time segment s may last (no joint above its limit), and the joint that needs it
// (-1: none). start is read only where a joint is first set (or with s = 0)
inline double segment_need(const MotionView& m, std::size_t s, const double* start, int* limiting) {
  const std::size_t n = m.joints;
  const double* b = m.knots + s * n;
  const double* a = s == 0 ? nullptr : b - n;
  const unsigned char kind = m.kinds[s];
  const double factor = peak_factor(kind);
  const double* h = kind == static_cast<unsigned char>(Kind::bezier) ? m.handles + m.handle_at[s] : nullptr;
  const double scale = s == 0 ? m.first_scale : 1.0;
  double need = 0.0;
  int who = -1;
  for (std::size_t j = 0; j < n; ++j) {
    double vb = b[j];
    // a joint not set in the first pose holds: start is not read (it may be null then)
    if (a == nullptr && vb != vb) continue;
    double va = a == nullptr ? start[j] : a[j];
    if (vb != vb) {
      if (va != va) continue;  // holds its start value
      vb = start[j];
    } else if (va != va) {
      va = start[j];
    }
    const double d = vb > va ? vb - va : va - vb;
    const double peak = h != nullptr ? Bezier::peak_rate(va, vb, h + Bezier::size * j) : factor * d;
    if (!(peak > 0.0)) continue;
    const double t = peak / (m.vmax[j] * scale);
    if (t > need) {
      need = t;
      who = static_cast<int>(j);
    }
  }
  if (limiting != nullptr) *limiting = who;
  return need;
}

inline double segment_time(const MotionView& m, std::size_t s, const double* start, int* limiting) {
  const double need = segment_need(m, s, start, limiting);
  return m.nominal[s] > need ? m.nominal[s] : need;
}

// value (order 0) or its derivative d/dr, d2/dr2 (order 1, 2) of one joint of one segment
inline double segment_value(unsigned char kind, double a, double b, double ma, double mb, double T,
                            const double* h, double r, int order) {
  switch (static_cast<Kind>(kind)) {
    case Kind::linear:
      return order == 0 ? Linear::value(a, b, r) : order == 1 ? Linear::rate(a, b, r) : Linear::rate2(a, b, r);
    case Kind::cubic:
      return order == 0 ? Cubic::value(a, b, r) : order == 1 ? Cubic::rate(a, b, r) : Cubic::rate2(a, b, r);
    case Kind::minimum_jerk:
      return order == 0 ? MinimumJerk::value(a, b, r)
                        : order == 1 ? MinimumJerk::rate(a, b, r) : MinimumJerk::rate2(a, b, r);
    case Kind::sine:
      return order == 0 ? Sine::value(a, b, r) : order == 1 ? Sine::rate(a, b, r) : Sine::rate2(a, b, r);
    case Kind::spline:
      return order == 0 ? Spline::value(a, b, ma, mb, T, r)
                        : order == 1 ? Spline::rate(a, b, ma, mb, T, r) : Spline::rate2(a, b, ma, mb, T, r);
    case Kind::bezier:
      return order == 0 ? Bezier::value(a, b, h, r) : order == 1 ? Bezier::rate(a, b, h, r) : Bezier::rate2(a, b, h, r);
  }
  return b;
}

// spline velocities at the keyframe ending segment s, given its duration and the next one's
inline void keyframe_tangents(const MotionView& m, std::size_t s, const double* start, double t_in, double t_out,
                              double* out) {
  const std::size_t n = m.joints;
  const unsigned char spline = static_cast<unsigned char>(Kind::spline);
  if (s + 1 >= m.segments || m.kinds[s] != spline || m.kinds[s + 1] != spline) {
    for (std::size_t j = 0; j < n; ++j) out[j] = 0.0;
    return;
  }
  const double* y = m.knots + s * n;
  const double* previous = s == 0 ? start : y - n;  // (y[j - n] would wrap j - n around: UB)
  const double* next = y + n;
  for (std::size_t j = 0; j < n; ++j) {
    const double yp = previous[j];
    const double v = y[j], vn = next[j];
    out[j] = Spline::tangent(yp == yp ? yp : start[j], v == v ? v : start[j], vn == vn ? vn : start[j], t_in, t_out);
  }
}

class Playhead {
 public:
  // scratch: 3 x joints doubles the caller keeps while the playhead runs; start: the pose it
  // starts from (copied, clamped and coupled). The arrays of the view must outlive the playhead.
  void begin(const MotionView& m, const double* start, double* scratch) {
    m_ = m;
    const std::size_t n = m.joints;
    start_ = scratch;
    lo_ = scratch + n;
    hi_ = scratch + 2 * n;
    prepare_start(m, start, start_);
    s_ = 0;
    c_ = 0.0;
    t_ = m.segments > 0 ? duration_of(0) : 0.0;
    c_next_ = c_ + t_;
    t_next_ = m.segments > 1 ? duration_of(1) : 0.0;
    for (std::size_t j = 0; j < n; ++j) lo_[j] = 0.0;
    if (m.segments > 0) keyframe_tangents(m, 0, start_, t_, t_next_, hi_);
    // the whole duration, summed in the order the segments will be
    double c = 0.0;
    for (std::size_t s = 0; s < m.segments; ++s) c = c + (s == 0 ? t_ : s == 1 ? t_next_ : duration_of(s));
    total_ = c;
  }

  // targets (and velocities, if asked) at elapsed time e, which never goes back; true once e
  // reached the end (out: the last keyframe, velocity 0)
  bool sample(double e, double* out, double* velocity = nullptr) {
    const MotionView& m = m_;
    const std::size_t n = m.joints;
    while (s_ < m.segments && e >= c_next_) next_segment();
    if (s_ >= m.segments) {
      const double* last = m.segments > 0 ? m.knots + (m.segments - 1) * n : start_;
      for (std::size_t j = 0; j < n; ++j) {
        const double v = last[j];
        out[j] = clamp_joint(m, j, v == v ? v : start_[j]);  // within the limits at the end too
        if (velocity != nullptr) velocity[j] = 0.0;
      }
      return true;
    }
    const bool timed = t_ > 0.0;  // false only before the start of a first segment of no duration
    double r = timed ? (e - c_) / t_ : 1.0;
    if (!(r > 0.0)) r = 0.0;
    if (r > 1.0) r = 1.0;
    const unsigned char kind = m.kinds[s_];
    const double* b = m.knots + s_ * n;
    const double* a = s_ == 0 ? start_ : b - n;
    const double* h = kind == static_cast<unsigned char>(Kind::bezier) ? m.handles + m.handle_at[s_] : nullptr;
    // the kind chosen once per sample, not once per joint (a switch per joint tripled a tick's cost)
    switch (static_cast<Kind>(kind)) {
      case Kind::linear: fill<Kind::linear>(a, b, h, r, timed, out, velocity); break;
      case Kind::cubic: fill<Kind::cubic>(a, b, h, r, timed, out, velocity); break;
      case Kind::minimum_jerk: fill<Kind::minimum_jerk>(a, b, h, r, timed, out, velocity); break;
      case Kind::sine: fill<Kind::sine>(a, b, h, r, timed, out, velocity); break;
      case Kind::spline: fill<Kind::spline>(a, b, h, r, timed, out, velocity); break;
      case Kind::bezier: fill<Kind::bezier>(a, b, h, r, timed, out, velocity); break;
      default: fill<static_cast<Kind>(kind_count)>(a, b, h, r, timed, out, velocity); break;
    }
    couple_joints(m, out, velocity);
    return false;
  }

  // moves on to the next segment (sample() does it by itself)
  void next_segment() {
    const MotionView& m = m_;
    ++s_;
    c_ = c_next_;
    t_ = t_next_;
    c_next_ = c_ + t_;
    t_next_ = s_ + 1 < m.segments ? duration_of(s_ + 1) : 0.0;
    double* swap = lo_;
    lo_ = hi_;
    hi_ = swap;
    if (s_ < m.segments) keyframe_tangents(m, s_, start_, t_, t_next_, hi_);
  }

  std::size_t segment() const { return s_; }          // being played; segments when finished
  double segment_start() const { return c_; }         // c_s
  double segment_duration() const { return t_; }      // T_s
  double duration() const { return total_; }         // c_S
  const double* start() const { return start_; }      // the start pose as used
  const double* tangents_in() const { return lo_; }   // spline velocities at keyframe s - 1
  const double* tangents_out() const { return hi_; }  // and at keyframe s

 private:
  double duration_of(std::size_t s) const {
    if (m_.fixed != nullptr && m_.fixed[s] == m_.fixed[s]) return m_.fixed[s];
    return segment_time(m_, s, start_, nullptr);
  }

  // one segment's targets at phase r (and velocities, if asked) for every joint, of kind K
  template <Kind K>
  void fill(const double* a, const double* b, const double* h, double r, bool timed, double* out,
            double* velocity) const {
    const MotionView& m = m_;
    const unsigned char kind = static_cast<unsigned char>(K);
    for (std::size_t j = 0; j < m.joints; ++j) {
      const double va = a[j] == a[j] ? a[j] : start_[j];
      const double vb = b[j] == b[j] ? b[j] : start_[j];
      const double* hj = h != nullptr ? h + Bezier::size * j : nullptr;
      out[j] = clamp_joint(m, j, segment_value(kind, va, vb, lo_[j], hi_[j], t_, hj, r, 0));
    }
    if (velocity == nullptr) return;
    for (std::size_t j = 0; j < m.joints; ++j) {
      const double va = a[j] == a[j] ? a[j] : start_[j];
      const double vb = b[j] == b[j] ? b[j] : start_[j];
      const double* hj = h != nullptr ? h + Bezier::size * j : nullptr;
      velocity[j] = timed ? segment_value(kind, va, vb, lo_[j], hi_[j], t_, hj, r, 1) / t_ : 0.0;
    }
  }

  MotionView m_;
  double* start_ = nullptr;
  double* lo_ = nullptr;
  double* hi_ = nullptr;
  std::size_t s_ = 0;
  double c_ = 0.0, t_ = 0.0, c_next_ = 0.0, t_next_ = 0.0, total_ = 0.0;
};
// kernel:end playhead

}  // namespace kme::kernel
