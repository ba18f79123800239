// kme/executor.hpp - embeddable replay of KME motions (C++17, standard library only).
//
// A robot controller loads its motions once at start-up, then in its control loop calls start()
// with the name of a motion, a time-scaling factor and the pose the robot is in now, and tick()
// once per cycle to get the joint targets. KME itself is not needed (paper, III.E).
//
//   kme::exec::Executor ex(22);                       // joints per pose, in wire order
//   std::string err;
//   if (!ex.load_file("getup", "/motions/getup.kmx", &err)) { log(err); }
//   ...
//   ex.start("getup", 1.0, measured_angles);          // allocation-free
//   while (ex.tick(0.01, targets)) send(targets);     // allocation-free, no I/O
//
// Two file formats (docs/formats.md):
//  - .kmx, written by `kme compile FILE --robot R`: a motion prepared for one robot, every
//    interpolation kind and Bezier handle, partial poses, the robot's limits, velocity limits and
//    shared motors; version 2 (kmx%2) adds each pose's stiffness (stiffness() gives it). The executor plays it exactly as kme-server does: same ease-in from the pose
//    given to start(), same stretching, same values bit for bit (`kme sample` prints them). A file
//    is taken for .kmx when its first line is "kmx%1"; its errors read "<source>:<line>: <reason>"
//    (a wrong number of fields, a value that is not a number or not finite, an unknown kind, a
//    robot of another joint count, a file without poses), and nothing that could not play safely
//    loads (detail::check_playable): a value outside its joint's limits, limits or values beyond
//    +-1e4, an empty value where an earlier pose set the joint (a file cut short), Bezier handles
//    outside their ranges, a joint following a follower, a transition over 3600 s, or a motion
//    that could last over 24 h from some start pose within the limits. So tick() only ever gives
//    finite targets within the limits and ends within duration().
//  - .kme, the original KME format, played linearly and without limits (values within +-1e4,
//    transitions of at most 3600 s, a motion of at most 24 h).
// The .kme format (one pose per line, as written by the original KME):
//   play%v1%v2%...%vN%t
// v1..vN are joint angles in radians in the robot's wire order (N = joint_count), t is the
// transition time in seconds from the previous pose. Every KME reader takes .kme text by one rule,
// kme::exec::kme_text below (libkme's reader calls the same functions; docs/formats.md):
//  - a UTF-8 byte order mark is skipped; lines end at '\n'; ' ', '\t', '\r' and '\0' around a
//    line or a field are blanks; empty lines and lines starting with '#' are skipped;
//  - a line holds one pose, or several glued together: a new pose begins at every "play%" or
//    "pose%" inside the line ("...%1.000play%...");
//  - the text before the first '%' is a prefix: "play" or "pose", or any other word (read as
//    play, as the original loader did); a pose that starts with a number has no prefix;
//  - one trailing '%' is dropped; then N values and the time, or N values alone (time 1 s);
//  - a time under 0.2 s plays as 1 s, as the original KME server played it (kme_text::original_time);
//  - numbers: [+-]digits[.digits][e[+-]digits] (".5" and "5." too), in any locale.
// Rejected with an error "<source>:<line>: <reason>": a line that is not a pose, a pose longer
// than 64 KiB, a wrong number of fields, an empty field, a value that is not a number, NaN or
// infinity, a value beyond the double range (one below the smallest double reads as 0), a
// negative time, and a file without poses.
//
// Interpolation rule: KME's playhead (libkme kme/interpolation/playhead.hpp), copied below verbatim
// between the kernel:copy marks. In short, for poses p_1..p_n with nominal times d_k, time scale s
// and p_0 = the pose given to start(): segment k goes from p_(k-1) to p_k with pose k's kind and
// lasts T_k = max(d_k * s, the time its joints need within their velocity limits at the kind's peak
// speed; the first segment within approach x the limits); c_1 = 0, c_(k+1) = c_k + T_k, summed in
// this order; every tick first does e = e + dt, then takes the segment with c_k <= e < c_(k+1) at
// r = (e - c_k) / T_k, or p_n from c_(n+1) on. For a .kme file (all linear, no limits) that is
// value_j = a_j + (b_j - a_j) * r. Bit-identity needs no floating-point contraction: GCC fuses
// a + (b - a) * r into one FMA under its C++ default -ffp-contract=fast where the target has FMA
// (aarch64, or x86-64 with -march=haswell and later). The CMake target kme::executor adds
// -ffp-contract=off; if you copy this header, add it yourself.
//
// Behaviours (.kbeh: motions in sequences, loops, waits and branches on sensors) are read and run
// by BehaviourPlayer at the end of this file.
//
// Real-time contract: start() and tick() (and stop(), the queries, find()) never allocate, never
// lock and do no I/O; all buffers are sized at construction and load time. start() costs
// O(poses x joints), tick() O(joints). Loading may allocate. An Executor is not thread-safe: load
// and run it from one thread, or guard it yourself.

#ifndef KME_EXECUTOR_HPP
#define KME_EXECUTOR_HPP

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstddef>
#include <exception>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>
#include <locale>
#include <map>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

// use std::from_chars for doubles where the standard library has it (libstdc++ 11+, MSVC)
#ifndef KME_EXEC_USE_FROM_CHARS
#if defined(__has_include)
#if __has_include(<charconv>)
#include <charconv>
#endif
#endif
#if defined(__cpp_lib_to_chars) && __cpp_lib_to_chars >= 201611L
#define KME_EXEC_USE_FROM_CHARS 1
#else
#define KME_EXEC_USE_FROM_CHARS 0
#endif
#elif KME_EXEC_USE_FROM_CHARS
#include <charconv>
#endif

// loading turns std::bad_alloc into an error string where exceptions are enabled
#if defined(__cpp_exceptions) || defined(__EXCEPTIONS) || defined(_CPPUNWIND)
#define KME_EXEC_HAS_EXCEPTIONS 1
#else
#define KME_EXEC_HAS_EXCEPTIONS 0
#endif

namespace kme::exec {

// KME's interpolation kernel, verbatim from libkme (tools/sync_executor_kernel.cmake copies it,
// executor/tests/kernel_copy_test.cpp checks it): edit it there, not here
namespace kernel {
// kernel:copy begin

// kernel:begin linear
struct Linear {
  static constexpr double peak_factor = 1.0;  // peak speed / mean speed
  static double value(double a, double b, double r) { return a + (b - a) * r; }
  // d value / d r, d2 value / d r2
  static double rate(double a, double b, double) { return b - a; }
  static double rate2(double, double, double) { return 0.0; }
};
// kernel:end linear

// kernel:begin cubic
struct Cubic {
  static constexpr double peak_factor = 1.5;
  static double value(double a, double b, double r) { return a + (b - a) * (r * r * (3.0 - 2.0 * r)); }
  static double rate(double a, double b, double r) { return (b - a) * (6.0 * r * (1.0 - r)); }
  static double rate2(double a, double b, double r) { return (b - a) * (6.0 - 12.0 * r); }
};
// kernel:end cubic

// kernel:begin minimum_jerk
struct MinimumJerk {
  static constexpr double peak_factor = 1.875;
  static double value(double a, double b, double r) {
    return a + (b - a) * (r * r * r * (10.0 + r * (-15.0 + 6.0 * r)));
  }
  static double rate(double a, double b, double r) {
    const double w = 1.0 - r;
    return (b - a) * (30.0 * r * r * w * w);
  }
  static double rate2(double a, double b, double r) {
    return (b - a) * (60.0 * r * (1.0 - r) * (1.0 - 2.0 * r));
  }
};
// kernel:end minimum_jerk

// kernel:begin sine
struct Sine {
  static constexpr double pi = 3.14159265358979323846;
  static constexpr double peak_factor = pi / 2.0;
  static double value(double a, double b, double r) { return a + (b - a) * (0.5 - 0.5 * std::cos(pi * r)); }
  static double rate(double a, double b, double r) { return (b - a) * (0.5 * pi * std::sin(pi * r)); }
  static double rate2(double a, double b, double r) { return (b - a) * (0.5 * pi * pi * std::cos(pi * r)); }
};
// kernel:end sine

// kernel:begin spline
struct Spline {
  static constexpr double peak_factor = 2.0;  // a bound, see above
  // velocity at keyframe y between segments of durations h_in and h_out (Steffen)
  static double tangent(double y_prev, double y, double y_next, double h_in, double h_out) {
    if (!(h_in > 0.0) || !(h_out > 0.0)) return 0.0;
    const double s1 = (y - y_prev) / h_in, s2 = (y_next - y) / h_out;
    if (!(s1 * s2 > 0.0)) return 0.0;  // a turning point, a hold (or NaN): at rest
    const double p = (s1 * h_out + s2 * h_in) / (h_in + h_out);
    double m = s1 < 0.0 ? -s1 : s1;
    const double b = s2 < 0.0 ? -s2 : s2, c = 0.5 * (p < 0.0 ? -p : p);
    if (b < m) m = b;
    if (c < m) m = c;
    return s1 > 0.0 ? 2.0 * m : -2.0 * m;
  }
  // Hermite basis: value at r in [0, 1] of a segment of duration T with end velocities ma, mb
  static double value(double a, double b, double ma, double mb, double T, double r) {
    const double w = 1.0 - r;
    return a + (b - a) * (r * r * (3.0 - 2.0 * r)) + T * (ma * (r * w * w) - mb * (r * r * w));
  }
  static double rate(double a, double b, double ma, double mb, double T, double r) {
    const double w = 1.0 - r;
    return (b - a) * (6.0 * r * w) + T * (ma * (w * (1.0 - 3.0 * r)) + mb * (r * (3.0 * r - 2.0)));
  }
  static double rate2(double a, double b, double ma, double mb, double T, double r) {
    return (b - a) * (6.0 - 12.0 * r) + T * (ma * (6.0 * r - 4.0) + mb * (6.0 * r - 2.0));
  }
};
// kernel:end spline

// kernel:begin bezier
struct Bezier {
  // h: xa, xb, dva, dvb for one joint of one segment (normalize() writes them)
  static constexpr int size = 4;

  // handles of nominal segment duration T; a dt that is NaN means "no handle" (the default)
  static void normalize(double T, double out_dt, double out_dv, double in_dt, double in_dv, double* h) {
    double xa = 1.0 / 3.0, xb = 2.0 / 3.0;
    if (T > 0.0 && out_dt == out_dt) xa = out_dt / T;
    if (T > 0.0 && in_dt == in_dt) xb = 1.0 + in_dt / T;
    if (!(xa >= 0.0)) xa = 0.0;
    if (xa > 0.5) xa = 0.5;
    if (!(xb <= 1.0)) xb = 1.0;
    if (xb < 0.5) xb = 0.5;
    h[0] = xa;
    h[1] = xb;
    h[2] = xa > 0.0 && out_dt == out_dt && out_dv == out_dv ? out_dv : 0.0;
    h[3] = xb < 1.0 && in_dt == in_dt && in_dv == in_dv ? in_dv : 0.0;
  }
  // the time curve and its derivative at parameter u
  static double x_at(double xa, double xb, double u) {
    const double w = 1.0 - u;
    return 3.0 * xa * u * w * w + 3.0 * xb * u * u * w + u * u * u;
  }
  static double x_rate(double xa, double xb, double u) {
    const double w = 1.0 - u;
    return 3.0 * (xa * w * w + 2.0 * (xb - xa) * u * w + (1.0 - xb) * u * u);
  }
  // the parameter u where x(u) = r
  static double solve(double xa, double xb, double r) {
    if (!(r > 0.0)) return 0.0;
    if (!(r < 1.0)) return 1.0;
    double lo = 0.0, hi = 1.0, u = r;
    for (int i = 0; i < 64; ++i) {
      const double f = x_at(xa, xb, u) - r;
      if (f == 0.0) return u;
      if (f > 0.0) hi = u;
      else lo = u;
      const double d = x_rate(xa, xb, u);
      double next = d > 0.0 ? u - f / d : lo;
      if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);  // Newton left the bracket: bisect
      const double step = next - u;
      u = next;
      if (step < 1e-14 && step > -1e-14) break;
    }
    return u;
  }
  static double value(double a, double b, const double* h, double r) {
    // relative to a, so that a joint that holds (a == b, no handle values) stays exactly at a
    const double u = solve(h[0], h[1], r), w = 1.0 - u, d = b - a;
    return a + (3.0 * w * u * (w * h[2] + u * (d + h[3])) + u * u * u * d);
  }
  // d value / d r
  static double rate(double a, double b, const double* h, double r) {
    const double u = solve(h[0], h[1], r), w = 1.0 - u;
    const double n0 = h[2], n1 = (b + h[3]) - (a + h[2]), n2 = -h[3];
    const double dy = 3.0 * (n0 * w * w + 2.0 * n1 * u * w + n2 * u * u);
    const double dx = x_rate(h[0], h[1], u);
    if (dx > 0.0) return dy / dx;
    return u < 0.5 ? n1 / h[1] : n1 / (1.0 - h[0]);  // at an end with a handle of no duration
  }
  // d2 value / d r2 (at an end with a handle of no duration: just inside it)
  static double rate2(double a, double b, const double* h, double r) {
    double u = solve(h[0], h[1], r);
    if (x_rate(h[0], h[1], u) <= 0.0) u = u < 0.5 ? 1e-9 : 1.0 - 1e-9;
    const double w = 1.0 - u;
    const double n0 = h[2], n1 = (b + h[3]) - (a + h[2]), n2 = -h[3];
    const double d0 = h[0], d1 = h[1] - h[0], d2 = 1.0 - h[1];
    const double dy = 3.0 * (n0 * w * w + 2.0 * n1 * u * w + n2 * u * u);
    const double dx = 3.0 * (d0 * w * w + 2.0 * d1 * u * w + d2 * u * u);
    const double ddy = 6.0 * (n1 - n0 + u * (n0 - 2.0 * n1 + n2));
    const double ddx = 6.0 * (d1 - d0 + u * (d0 - 2.0 * d1 + d2));
    return (ddy * dx - dy * ddx) / (dx * dx * dx);
  }
  // max |d value / d r| over the segment
  static double peak_rate(double a, double b, const double* h) {
    const double n0 = h[2], n1 = (b + h[3]) - (a + h[2]), n2 = -h[3];
    const double d0 = h[0], d1 = h[1] - h[0], d2 = 1.0 - h[1];
    const auto ratio = [&](double u) {
      const double w = 1.0 - u;
      const double n = n0 * w * w + 2.0 * n1 * u * w + n2 * u * u;
      const double d = d0 * w * w + 2.0 * d1 * u * w + d2 * u * u;
      const double q = n / d;
      return q < 0.0 ? -q : q;
    };
    const auto fabs_ = [](double v) { return v < 0.0 ? -v : v; };
    double peak = d0 > 0.0 ? fabs_(n0) / d0 : fabs_(n1) / d1;  // u = 0
    const double end = d2 > 0.0 ? fabs_(n2) / d2 : fabs_(n1) / (1.0 - h[0]);  // u = 1
    if (end > peak) peak = end;
    // inside: where (N/D)' = 0, i.e. q2 u^2 + q1 u + q0 = 0 (N, D in the power basis)
    const double an = n0 - 2.0 * n1 + n2, bn = 2.0 * (n1 - n0), cn = n0;
    const double ad = d0 - 2.0 * d1 + d2, bd = 2.0 * (d1 - d0), cd = d0;
    const double q2 = an * bd - bn * ad, q1 = 2.0 * (an * cd - cn * ad), q0 = bn * cd - cn * bd;
    double roots[2];
    int count = 0;
    if (q2 == 0.0) {
      if (q1 != 0.0) roots[count++] = -q0 / q1;
    } else {
      const double disc = q1 * q1 - 4.0 * q2 * q0;
      if (disc >= 0.0) {
        const double t = -0.5 * (q1 + (q1 < 0.0 ? -std::sqrt(disc) : std::sqrt(disc)));
        roots[count++] = t / q2;
        if (t != 0.0) roots[count++] = q0 / t;
      }
    }
    for (int i = 0; i < count; ++i) {
      if (!(roots[i] > 0.0 && roots[i] < 1.0)) continue;
      const double v = ratio(roots[i]);
      if (v > peak) peak = v;
    }
    return peak;
  }
};
// kernel:end bezier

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

// kernel:copy end
}  // namespace kernel

namespace detail {

// outcome of reading one number
enum class NumberStatus { ok, not_a_number, not_finite, out_of_range };

inline bool is_blank(char c) noexcept { return c == ' ' || c == '\t' || c == '\r' || c == '\0'; }

inline std::string_view trim(std::string_view s) noexcept {
  while (!s.empty() && is_blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_blank(s.back())) s.remove_suffix(1);
  return s;
}

inline bool equals_lower(std::string_view s, std::string_view lower) noexcept {
  if (s.size() != lower.size()) return false;
  for (std::size_t i = 0; i < s.size(); ++i) {
    char c = s[i];
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
    if (c != lower[i]) return false;
  }
  return true;
}

// true for nan, nan(...), inf and infinity in any case, with an optional sign
inline bool spells_non_finite(std::string_view s) noexcept {
  if (!s.empty() && (s.front() == '+' || s.front() == '-')) s.remove_prefix(1);
  if (s.size() > 4 && equals_lower(s.substr(0, 4), "nan(") && s.back() == ')') return true;
  return equals_lower(s, "nan") || equals_lower(s, "inf") || equals_lower(s, "infinity");
}

// true for [+-] digits [. digits] [(e|E) [+-] digits] with at least one mantissa digit
inline bool is_decimal(std::string_view s) noexcept {
  std::size_t i = 0;
  const auto digits = [&] {
    std::size_t n = 0;
    while (i < s.size() && s[i] >= '0' && s[i] <= '9') ++i, ++n;
    return n;
  };
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
  std::size_t mantissa = digits();
  if (i < s.size() && s[i] == '.') {
    ++i;
    mantissa += digits();
  }
  if (mantissa == 0) return false;
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
    if (digits() == 0) return false;
  }
  return i == s.size();
}

// true when a token already checked by is_decimal is smaller than 1 in magnitude: its first
// nonzero digit lies after the decimal point once the exponent is applied. from_chars reports both
// ends of the double range as out of range; this tells the two apart without converting, however
// long the mantissa or the exponent ("1<400 zeros>e-90" is 1e310, not tiny)
inline bool magnitude_below_one(std::string_view s) noexcept {
  std::size_t i = 0;
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
  // decimal exponent of the first nonzero mantissa digit (d.ddd x 10^lead), before the exponent part
  long long lead = 0;
  bool nonzero = false;
  long long integer_digits = 0;
  for (; i < s.size() && s[i] >= '0' && s[i] <= '9'; ++i) {
    if (nonzero) ++integer_digits;
    else if (s[i] != '0') nonzero = true;
  }
  if (nonzero) lead = integer_digits;
  if (i < s.size() && s[i] == '.') {
    ++i;
    for (long long k = 1; i < s.size() && s[i] >= '0' && s[i] <= '9'; ++i, ++k)
      if (!nonzero && s[i] != '0') {
        nonzero = true;
        lead = -k;
      }
  }
  if (!nonzero) return true;  // zero
  long long exponent = 0;
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    const bool negative = i < s.size() && s[i] == '-';
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
    // saturates: any exponent beyond a trillion decides alone
    for (; i < s.size() && s[i] >= '0' && s[i] <= '9'; ++i)
      if (exponent < 1000000000000LL) exponent = exponent * 10 + (s[i] - '0');
    if (negative) exponent = -exponent;
  }
  return lead + exponent < 0;
}

// converts a token already checked by is_decimal with std::from_chars; a magnitude below the
// smallest double reads as zero with its sign, as the stream converter and strtod read it
#if KME_EXEC_USE_FROM_CHARS
inline bool convert_from_chars(std::string_view s, double* value) noexcept {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);  // from_chars takes no '+'
  const auto result = std::from_chars(s.data(), s.data() + s.size(), *value);
  if (result.ptr != s.data() + s.size()) return false;
  if (result.ec == std::errc::result_out_of_range && magnitude_below_one(s)) {
    *value = s.front() == '-' ? -0.0 : 0.0;
    return true;
  }
  return result.ec == std::errc();
}
#endif

// converts a token already checked by is_decimal with a classic-locale stream (the fallback)
inline bool convert_stream(std::string_view s, double* value) {
  std::istringstream in{std::string(s)};
  in.imbue(std::locale::classic());
  double v = 0.0;
  in >> v;
  if (in.fail()) return false;  // overflow sets failbit
  *value = v;
  return true;
}

// reads one number locale-independently; use_from_chars picks the converter (tests try both).
// This is KME's one rule for numbers in text: libkme's parse_double (files, messages, options)
// calls it too. A magnitude above the largest double is out_of_range; one below the smallest is 0.
inline NumberStatus parse_number(std::string_view s, double* value,
                                 bool use_from_chars = KME_EXEC_USE_FROM_CHARS != 0) {
  if (spells_non_finite(s)) return NumberStatus::not_finite;
  if (!is_decimal(s)) return NumberStatus::not_a_number;
  double v = 0.0;
  bool ok = false;
#if KME_EXEC_USE_FROM_CHARS
  ok = use_from_chars ? convert_from_chars(s, &v) : convert_stream(s, &v);
#else
  (void)use_from_chars;
  ok = convert_stream(s, &v);
#endif
  if (!ok || !std::isfinite(v)) return NumberStatus::out_of_range;
  *value = v;
  return NumberStatus::ok;
}

// a token for an error message, cut to a readable length
inline std::string quote(std::string_view s) {
  constexpr std::size_t kMax = 32;
  std::string q = "'";
  q.append(s.substr(0, kMax));
  if (s.size() > kMax) q += "...";
  q += "'";
  return q;
}

inline bool fail(std::string* error, std::string message) {
  if (error != nullptr) *error = std::move(message);
  return false;
}

}  // namespace detail

// The .kme text rule, shared by every KME reader (libkme's reader calls these functions too).
namespace kme_text {

// a pose longer than this is not a pose
inline constexpr std::size_t max_pose_bytes = std::size_t(64) << 10;

// what comes before a pose's first '%'
enum class Prefix {
  play,        // "play" or "pose"
  other_word,  // any other text: read as play, as the original loader did
  none,        // the pose starts with a number (no prefix): that number is the first field
  not_a_pose   // no '%' and not a number, or control bytes before the first '%' (binary data)
};

// one pose as written
struct Record {
  std::size_t line = 0;    // 1-based line number
  std::string_view text;   // the whole pose, blanks around it trimmed
  Prefix prefix = Prefix::play;
  std::string_view word;   // the prefix as written ("" when prefix is none)
  std::string_view fields; // the '%'-separated fields, one trailing '%' dropped
};

// true for text that is a number to the eye, finite or not
inline bool looks_like_number(std::string_view s) noexcept {
  s = detail::trim(s);
  return detail::is_decimal(s) || detail::spells_non_finite(s);
}

// true for text without control bytes (tab allowed)
inline bool is_text(std::string_view s) noexcept {
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if ((c < 0x20 && c != '\t') || c == 0x7f) return false;
  }
  return true;
}

// classifies one pose's text
inline Record make_record(std::size_t line, std::string_view text) noexcept {
  Record r;
  r.line = line;
  r.text = detail::trim(text);
  const std::size_t percent = r.text.find('%');
  const std::string_view before = r.text.substr(0, percent);
  if (looks_like_number(before)) {
    r.prefix = Prefix::none;
    r.fields = r.text;
  } else if (percent == std::string_view::npos || !is_text(before)) {
    r.prefix = Prefix::not_a_pose;
    r.word = r.text;
  } else {
    r.word = before;
    r.prefix = before == "play" || before == "pose" ? Prefix::play : Prefix::other_word;
    r.fields = r.text.substr(percent + 1);
  }
  if (!r.fields.empty() && r.fields.back() == '%') r.fields.remove_suffix(1);
  return r;
}

// calls visit(const Record&) for every pose of text in order, until visit returns false;
// returns false if visit stopped it
template <class Visit>
bool for_each_record(std::string_view text, Visit&& visit) {
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);  // UTF-8 byte order mark
  std::size_t line_number = 0;
  while (!text.empty()) {
    // cut the next line; skip blank lines and comments
    const std::size_t eol = text.find('\n');
    const std::string_view line = detail::trim(text.substr(0, eol));
    text.remove_prefix(eol == std::string_view::npos ? text.size() : eol + 1);
    ++line_number;
    if (line.empty() || line.front() == '#') continue;

    // one pose, or several glued: a new one begins at every "play%" / "pose%" after the start
    std::size_t from = 0;
    for (std::size_t i = 1; i + 5 <= line.size(); ++i) {
      const std::string_view word = line.substr(i, 5);
      if (word == "play%" || word == "pose%") {
        if (!visit(make_record(line_number, line.substr(from, i - from)))) return false;
        from = i;
      }
    }
    if (!visit(make_record(line_number, line.substr(from)))) return false;
  }
  return true;
}

inline std::size_t field_count(std::string_view fields) noexcept {
  return static_cast<std::size_t>(std::count(fields.begin(), fields.end(), '%')) + 1;
}

// cuts the next field (blanks trimmed) off fields
inline std::string_view next_field(std::string_view* fields) noexcept {
  const std::size_t cut = fields->find('%');
  const std::string_view field = detail::trim(fields->substr(0, cut));
  fields->remove_prefix(cut == std::string_view::npos ? fields->size() : cut + 1);
  return field;
}

// whether a pose of this many fields has its time, for a robot of joint_count joints
enum class Timing { with_time, without_time, wrong_count };
inline Timing timing(std::size_t fields, std::size_t joint_count) noexcept {
  if (fields == joint_count + 1) return Timing::with_time;
  if (fields == joint_count) return Timing::without_time;
  return Timing::wrong_count;
}

// the time of a pose written without one
inline constexpr double default_time = 1.0;

// The original KME server's timing rule: it played a transition time under 0.2 s (the original
// editor's 0 included) as 1 s. Every KME layer plays original-format files by it (libkme's reader
// applies it unless told to keep the times as written; the executor applies it to .kme text).
inline constexpr double original_short_time = 0.2;
inline double original_time(double t) noexcept { return t < original_short_time ? default_time : t; }

}  // namespace kme_text

namespace detail {

// parses a whole .kme text into values (pose-major, joint_count per pose) and times
inline bool parse_motion(std::string_view text, const std::string& source, std::size_t joint_count,
                         std::vector<double>* values, std::vector<double>* times,
                         std::string* error, std::vector<std::size_t>* lines = nullptr) {
  using namespace kme_text;
  bool ok = true;
  const auto stop = [&](std::string message) {
    ok = fail(error, std::move(message));
    return false;
  };
  for_each_record(text, [&](const Record& r) {
    const std::string where = source + ":" + std::to_string(r.line) + ": ";
    if (r.prefix == Prefix::not_a_pose) {
      return stop(where + "expected a pose line 'play%v1%...%vN%time', found " + quote(r.text));
    }
    if (r.text.size() > max_pose_bytes) {
      return stop(where + "a pose of " + std::to_string(r.text.size()) + " bytes (limit " +
                  std::to_string(max_pose_bytes) + ")");
    }

    // check the field count: joint_count values and the time, or the values alone
    std::string_view fields = r.fields;
    const std::size_t count = field_count(fields);
    const Timing has = timing(count, joint_count);
    if (has == Timing::wrong_count) {
      return stop(where + "wrong value count: expected " + std::to_string(joint_count) +
                  " joint values and a transition time (" + std::to_string(joint_count + 1) +
                  " fields, or " + std::to_string(joint_count) + " without a time), found " +
                  std::to_string(count) + " fields");
    }

    // read the joint values, then the time
    for (std::size_t i = 0; i < count; ++i) {
      const std::string_view token = next_field(&fields);
      const bool is_time = i == joint_count;
      const auto what = [&] {
        return where + (is_time ? std::string("transition time")
                                : "joint value " + std::to_string(i + 1));
      };
      double v = 0.0;
      switch (parse_number(token, &v)) {
        case NumberStatus::ok:
          break;
        case NumberStatus::not_a_number:
          return stop(what() + " is not a number: " + quote(token));
        case NumberStatus::not_finite:
          return stop(what() + " is not finite (NaN or infinity): " + quote(token));
        case NumberStatus::out_of_range:
          return stop(what() + " is out of range: " + quote(token));
      }
      if (is_time && v < 0.0) return stop(where + "transition time is negative: " + quote(token));
      (is_time ? times : values)->push_back(is_time ? original_time(v) : v);
    }
    if (has == Timing::without_time) times->push_back(default_time);
    if (lines != nullptr) lines->push_back(r.line);
    return true;
  });
  if (!ok) return false;
  if (times->empty()) return fail(error, source + ": no poses (the motion is empty)");
  return true;
}

// a motion as the playhead plays it (a .kme file becomes one: linear, without limits)
struct Prepared {
  std::vector<double> knots;               // pose-major, joint_count per pose; NaN: holds the start value
  std::vector<double> times;               // nominal transition time into each pose (unscaled)
  std::vector<unsigned char> kinds;        // kernel::Kind per pose
  std::vector<std::size_t> handle_at;      // per pose: first of its 4 x joint_count Bezier values
  std::vector<double> handles;
  std::vector<char> depends;               // per pose: its duration depends on the start pose
  std::vector<double> vmax, lo, hi, follow_sign;
  std::vector<int> follows;
  double first_scale = 1.0;
  std::vector<double> nominal, fixed;      // per pose: scaled times and start-independent durations of a run
  std::vector<std::size_t> lines;          // per pose: its line in the file (errors)
  // .kmx version 2: the stiffness each pose sets (pose-major, NaN: not set) and the stiffness in
  // force from each pose on (the last one set, NaN: none yet); both empty when no pose sets one
  std::vector<double> stiffness, stiffness_held;
};

// which segments' durations depend on the start pose: where a joint is first set
inline void mark_dependent(Prepared* m, std::size_t n) {
  const std::size_t count = m->times.size();
  m->depends.assign(count, 0);
  m->nominal.assign(count, 0.0);  // the run-time buffers of start()
  m->fixed.assign(count, 0.0);
  for (std::size_t s = 0; s < count; ++s) {
    const double* row = m->knots.data() + s * n;
    const double* previous = s == 0 ? nullptr : row - n;  // (row[j - n] wrapped j - n around: UB)
    // a joint first set here, or (refused by check_playable, but never a null read) left empty after
    // it was set
    for (std::size_t j = 0; j < n && !m->depends[s]; ++j) {
      const bool set_here = row[j] == row[j], set_before = previous != nullptr && previous[j] == previous[j];
      m->depends[s] = set_here != set_before;
    }
  }
}

// a .kme motion: complete poses, linear, no limits
inline void prepare_linear(Prepared* m, std::size_t n) {
  const double inf = std::numeric_limits<double>::infinity();
  m->kinds.assign(m->times.size(), 0);
  m->handle_at.assign(m->times.size(), 0);
  m->vmax.assign(n, inf);
  m->lo.assign(n, -inf);
  m->hi.assign(n, inf);
  m->follows.assign(n, -1);
  m->follow_sign.assign(n, 1.0);
  mark_dependent(m, n);
}

// What a loaded motion may hold, so that start() and tick() can only give finite targets within
// the limits and always end. The same rule is kme compile's: it loads what it writes with this
// header and writes nothing that fails here.
inline constexpr double max_transition_s = 3600.0;      // one transition: as every KME writer and kme-server
inline constexpr double max_motion_s = 24.0 * 3600.0;   // a whole motion at time scale 1: kme-server's bound
inline constexpr double max_magnitude = 1e4;            // joint values, limits and Bezier offsets (rad or m)

// the longest segment s can last from any start pose within the limits, at time scale 1: where a
// joint is first set its start is unknown, and the peak speed of every kind is largest from one of
// the limits (it is the largest of affine functions of the start value)
inline double worst_segment_time(const Prepared& m, std::size_t n, std::size_t s) {
  const double inf = std::numeric_limits<double>::infinity();
  const double* b = m.knots.data() + s * n;
  const double* a = s == 0 ? nullptr : b - n;
  const unsigned char kind = m.kinds[s];
  const double* h = kind == static_cast<unsigned char>(kernel::Kind::bezier) ? m.handles.data() + m.handle_at[s] : nullptr;
  const double factor = kernel::peak_factor(kind);
  const double scale = s == 0 ? m.first_scale : 1.0;
  const auto peak = [&](double from, double to, std::size_t j) {
    return h != nullptr ? kernel::Bezier::peak_rate(from, to, h + kernel::Bezier::size * j)
                        : factor * (to > from ? to - from : from - to);
  };
  double need = 0.0;
  for (std::size_t j = 0; j < n; ++j) {
    const double vb = b[j];
    if (vb != vb || m.vmax[j] == inf) continue;  // holds, or no velocity limit (.kme)
    const double va = a != nullptr ? a[j] : std::numeric_limits<double>::quiet_NaN();
    const double p = va == va ? peak(va, vb, j) : std::max(peak(m.lo[j], vb, j), peak(m.hi[j], vb, j));
    const double t = p / (m.vmax[j] * scale);
    if (!(t <= need)) need = t;  // NaN stays NaN: refused
  }
  return need != need || need > m.times[s] ? need : m.times[s];
}

// checks a parsed motion against the rule above; "<source>:<line>: <reason>" otherwise
inline bool check_playable(const Prepared& m, std::size_t n, const std::string& source, std::string* error) {
  const auto where = [&](std::size_t s) { return source + ":" + std::to_string(m.lines[s]) + ": "; };
  const auto text = [](double v) {  // the shortest of 15..17 digits that reads back as v
    std::string shortest;
    for (int digits = 15; digits <= 17; ++digits) {
      std::ostringstream o;
      o.imbue(std::locale::classic());
      o.precision(digits);
      o << v;
      shortest = o.str();
      double back = 0.0;
      if (parse_number(shortest, &back) == NumberStatus::ok && back == v) break;
    }
    return shortest;
  };
  const bool limited = n > 0 && std::isfinite(m.lo[0]);  // a .kmx motion (a .kme one has no limits)
  for (std::size_t j = 0; limited && j < n; ++j) {
    const std::string joint = source + ": joint " + std::to_string(j + 1) + " ";
    if (!(std::fabs(m.lo[j]) <= max_magnitude) || !(std::fabs(m.hi[j]) <= max_magnitude))
      return fail(error, joint + "has limits " + text(m.lo[j]) + ".." + text(m.hi[j]) + " beyond +-" +
                             text(max_magnitude) + " (not a joint's)");
    const int d = m.follows[j];
    if (d >= 0 && (d == static_cast<int>(j) || m.follows[static_cast<std::size_t>(d)] >= 0))
      return fail(error, joint + "follows joint " + std::to_string(d + 1) +
                             ", which follows a joint itself: a shared motor has one dominant joint");
  }
  double total = 0.0;
  for (std::size_t s = 0; s < m.times.size(); ++s) {
    if (!(m.times[s] <= max_transition_s))
      return fail(error, where(s) + "a transition time of " + text(m.times[s]) + " s (at most " +
                             text(max_transition_s) + " s)");
    const double* row = m.knots.data() + s * n;
    const double* previous = s > 0 ? row - n : nullptr;  // (row[j - n] would wrap j - n around)
    for (std::size_t j = 0; j < n; ++j) {
      const double v = row[j];
      const auto value = [j] { return "joint value " + std::to_string(j + 1); };
      if (v != v) {
        if (previous != nullptr && previous[j] == previous[j])
          return fail(error, where(s) + value() + " is empty, but an earlier pose set that joint (kme compile "
                                        "writes the value it holds: is the file cut short? compile it again)");
        continue;
      }
      if (!(std::fabs(v) <= max_magnitude))
        return fail(error, where(s) + value() + " is " + text(v) + ", beyond +-" + text(max_magnitude));
      if (limited && !(v >= m.lo[j] && v <= m.hi[j]))
        return fail(error, where(s) + value() + " is " + text(v) + ", outside the joint's limits " + text(m.lo[j]) +
                               ".." + text(m.hi[j]));
    }
    if (m.kinds[s] == static_cast<unsigned char>(kernel::Kind::bezier)) {
      const double* h = m.handles.data() + m.handle_at[s];
      for (std::size_t j = 0; j < n; ++j, h += kernel::Bezier::size)
        if (!(h[0] >= 0.0 && h[0] <= 0.5) || !(h[1] >= 0.5 && h[1] <= 1.0) || !(std::fabs(h[2]) <= max_magnitude) ||
            !(std::fabs(h[3]) <= max_magnitude))
          return fail(error, where(s) + "the Bezier handles of joint " + std::to_string(j + 1) +
                                 " need xa in 0..0.5, xb in 0.5..1 and offsets within +-" + text(max_magnitude));
    }
    total = total + worst_segment_time(m, n, s);
    if (!(total <= max_motion_s))
      return fail(error, where(s) + "the motion could last " + (std::isfinite(total) ? text(total) + " s" : "forever") +
                             " up to this pose (its times, stretched by its velocity limits from a start anywhere "
                             "within the limits), more than " + text(max_motion_s) + " s");
  }
  return true;
}

inline bool is_kmx(std::string_view text) noexcept {
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  const std::string_view first = trim(text.substr(0, text.find('\n')));
  return first == "kmx%1" || first.substr(0, 4) == "kmx%";
}

// parses a .kmx text (kme compile): a prepared motion for joint_count joints
inline bool parse_kmx(std::string_view text, const std::string& source, std::size_t joint_count, Prepared* m,
                      std::string* error) {
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  static const char* const kinds[] = {"linear", "cubic", "minimum-jerk", "sine", "spline", "bezier"};
  std::size_t line_number = 0, joints_seen = 0;
  bool header = false, pending_handles = false;
  std::vector<std::string_view> f;
  // the keyframes' room at once (growing would hold two copies: loading stays within about 8 bytes
  // per byte of the file, the size of a double per empty field)
  std::size_t poses = 0, bezier = 0, stiffened = 0;
  for (std::size_t at = 0; at < text.size();) {
    const std::size_t eol = std::min(text.find('\n', at), text.size());
    const std::string_view line = trim(text.substr(at, eol - at));
    if (line.substr(0, 5) == "pose%") ++poses;
    if (line.substr(0, 11) == "pose%bezier") ++bezier;
    if (line.substr(0, 10) == "stiffness%") ++stiffened;
    at = eol + 1;
  }
  m->knots.reserve(poses * joint_count);
  if (stiffened > 0) m->stiffness.reserve(poses * joint_count);
  bool after_pose = false;  // the line before was a pose (or its handles): its stiffness may follow
  m->handles.reserve(bezier * joint_count * kernel::Bezier::size);
  m->times.reserve(poses);
  m->lines.reserve(poses);
  while (!text.empty()) {
    const std::size_t eol = text.find('\n');
    std::string_view line = trim(text.substr(0, eol));
    text.remove_prefix(eol == std::string_view::npos ? text.size() : eol + 1);
    ++line_number;
    const auto where = [&] { return source + ":" + std::to_string(line_number) + ": "; };
    if (line.empty() || line.front() == '#') continue;
    f.clear();
    for (std::size_t cut = 0;;) {
      const std::size_t next = line.find('%', cut);
      f.push_back(trim(line.substr(cut, next == std::string_view::npos ? std::string_view::npos : next - cut)));
      if (next == std::string_view::npos) break;
      cut = next + 1;
    }
    const std::string_view word = f[0];
    const auto number = [&](std::size_t i, const char* what, double* v) {
      switch (parse_number(f[i], v)) {
        case NumberStatus::ok: return true;
        case NumberStatus::not_a_number: return fail(error, where() + what + " is not a number: " + quote(f[i]));
        case NumberStatus::not_finite: return fail(error, where() + what + " is not finite: " + quote(f[i]));
        case NumberStatus::out_of_range: return fail(error, where() + what + " is out of range: " + quote(f[i]));
      }
      return false;
    };
    if (!header) {
      if (word != "kmx" || f.size() < 2 || (f[1] != "1" && f[1] != "2"))
        return fail(error, where() + "not a KME executor motion of version 1 or 2 ('kmx%1' or 'kmx%2' expected; "
                                     "written by a newer kme? update the executor)");
      header = true;
      continue;
    }
    if (pending_handles && word != "handles")
      return fail(error, where() + "a bezier pose needs a 'handles%...' line right after it");
    const bool follows_pose = after_pose;
    after_pose = word == "pose" || word == "handles";
    if (word == "robot") continue;  // informational
    if (word == "stiffness") {
      // version 2: the stiffness the pose before sets, 0..1 per joint, empty: not set
      if (!follows_pose) return fail(error, where() + "a stiffness line belongs right after its pose (or its handles)");
      if (f.size() != joint_count + 1)
        return fail(error, where() + "expected 'stiffness%s1%...%s" + std::to_string(joint_count) + "' (" +
                               std::to_string(joint_count + 1) + " fields), found " + std::to_string(f.size()));
      for (std::size_t j = 0; j < joint_count; ++j) {
        double v = std::numeric_limits<double>::quiet_NaN();
        if (!f[1 + j].empty() && !number(1 + j, ("stiffness " + std::to_string(j + 1)).c_str(), &v)) return false;
        if (!std::isnan(v) && !(v >= 0.0 && v <= 1.0))
          return fail(error, where() + "stiffness " + std::to_string(j + 1) + " is outside 0..1: " + quote(f[1 + j]));
        // (the count above only reserves: a line the count did not see, " stiffness %...", still fits)
        if (m->stiffness.empty()) m->stiffness.assign(m->times.size() * joint_count, std::numeric_limits<double>::quiet_NaN());
        m->stiffness[(m->times.size() - 1) * joint_count + j] = v;
      }
      after_pose = false;
      continue;
    }
    if (word == "approach") {
      if (f.size() != 2) return fail(error, where() + "expected 'approach%<fraction>'");
      if (!number(1, "the approach fraction", &m->first_scale)) return false;
      if (!(m->first_scale > 0.0)) return fail(error, where() + "the approach fraction must be > 0");
      continue;
    }
    if (word == "joint") {
      if (f.size() != 7) return fail(error, where() + "expected 'joint%<name>%<min>%<max>%<vmax>%<follows>%<sign>'");
      if (joints_seen == joint_count)
        return fail(error, where() + "more joints than the executor's " + std::to_string(joint_count));
      double lo = 0, hi = 0, vmax = 0, follows = 0, sign = 0;
      if (!number(2, "min", &lo) || !number(3, "max", &hi) || !number(4, "vmax", &vmax) ||
          !number(5, "follows", &follows) || !number(6, "sign", &sign))
        return false;
      if (!(lo <= hi) || !(vmax > 0.0) || (sign != 1.0 && sign != -1.0) || follows < -1.0 ||
          follows >= static_cast<double>(joint_count) || follows != static_cast<double>(static_cast<long>(follows)))
        return fail(error, where() + "a joint needs min <= max, vmax > 0, follows -1 or a joint index, sign 1 or -1");
      m->lo.push_back(lo);
      m->hi.push_back(hi);
      m->vmax.push_back(vmax);
      m->follows.push_back(static_cast<int>(follows));
      m->follow_sign.push_back(sign);
      ++joints_seen;
      continue;
    }
    if (word == "pose") {
      if (joints_seen != joint_count)
        return fail(error, where() + "the motion is for a robot of " + std::to_string(joints_seen) +
                               " joints, this executor has " + std::to_string(joint_count));
      if (f.size() != joint_count + 3)
        return fail(error, where() + "wrong value count: expected 'pose%<kind>%<time>%v1%...%v" +
                               std::to_string(joint_count) + "' (" + std::to_string(joint_count + 3) + " fields), found " +
                               std::to_string(f.size()) + " fields");
      unsigned char kind = 255;
      for (unsigned char k = 0; k < 6; ++k)
        if (f[1] == kinds[k]) kind = k;
      if (kind == 255)
        return fail(error, where() + "unknown interpolation " + quote(f[1]) +
                               " (linear, cubic, minimum-jerk, sine, spline, bezier)");
      double t = 0;
      if (!number(2, "transition time", &t)) return false;
      if (t < 0.0) return fail(error, where() + "transition time is negative: " + quote(f[2]));
      for (std::size_t j = 0; j < joint_count; ++j) {
        double v = std::numeric_limits<double>::quiet_NaN();  // empty: holds the start value
        if (!f[3 + j].empty() && !number(3 + j, ("joint value " + std::to_string(j + 1)).c_str(), &v)) return false;
        m->knots.push_back(v);
      }
      m->times.push_back(t);
      if (!m->stiffness.empty()) m->stiffness.insert(m->stiffness.end(), joint_count, std::numeric_limits<double>::quiet_NaN());
      m->lines.push_back(line_number);
      m->kinds.push_back(kind);
      m->handle_at.push_back(m->handles.size());
      pending_handles = kind == 5;
      continue;
    }
    if (word == "handles") {
      if (!pending_handles) return fail(error, where() + "handles belong right after a bezier pose");
      if (f.size() != 4 * joint_count + 1)
        return fail(error, where() + "expected 4 handle values per joint (" + std::to_string(4 * joint_count) + ")");
      for (std::size_t i = 1; i < f.size(); ++i) {
        double v = 0;
        if (!number(i, "handle value", &v)) return false;
        m->handles.push_back(v);
      }
      pending_handles = false;
      continue;
    }
    return fail(error, where() + "unknown line " + quote(line) + " (kmx, robot, approach, joint, pose, handles, stiffness)");
  }
  if (!header) return fail(error, source + ": empty file (not a KME executor motion)");
  if (pending_handles) return fail(error, source + ": the last bezier pose has no 'handles%...' line");
  if (m->times.empty()) return fail(error, source + ": no poses (the motion is empty)");
  if (!check_playable(*m, joint_count, source, error)) return false;
  mark_dependent(m, joint_count);
  // the stiffness in force from each pose on
  if (!m->stiffness.empty()) {
    m->stiffness_held = m->stiffness;
    for (std::size_t k = 1; k < m->times.size(); ++k)
      for (std::size_t j = 0; j < joint_count; ++j)
        if (std::isnan(m->stiffness_held[k * joint_count + j]))
          m->stiffness_held[k * joint_count + j] = m->stiffness_held[(k - 1) * joint_count + j];
  }
  return true;
}

}  // namespace detail

class Executor {
 public:
  // returned by find() for an unknown name
  static constexpr std::size_t npos = static_cast<std::size_t>(-1);

  // joint_count: values per pose, in the robot's wire order
  explicit Executor(std::size_t joint_count) : joint_count_(joint_count), scratch_(3 * joint_count, 0.0) {}

  // loads (or replaces) a motion from a .kmx or .kme file; on failure nothing changes and *error
  // (if not null) holds "<path>:<line>: <reason>"
  bool load_file(const std::string& motion_name, const std::string& path, std::string* error) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return detail::fail(error, path + ": cannot open file");
    // read in chunks with stream exceptions off: a directory or a read error is a message, never a
    // throw into the controller; a motion file is small, so more than 64 MiB is refused
    constexpr std::size_t limit = std::size_t(64) << 20;
    std::string text;
    in.seekg(0, std::ios::end);
    const std::streamoff size = in.tellg();
    in.seekg(0, std::ios::beg);
    if (size > 0 && static_cast<std::size_t>(size) <= limit) text.reserve(static_cast<std::size_t>(size));
    in.clear();
    char chunk[4096];
    while (in.read(chunk, sizeof chunk) || in.gcount() > 0) {
      text.append(chunk, static_cast<std::size_t>(in.gcount()));
      if (text.size() > limit) return detail::fail(error, path + ": larger than 64 MiB, not a motion file");
    }
    if (in.bad()) return detail::fail(error, path + ": cannot read file (is it a directory?)");
    return load_text(motion_name, text, error, path);
  }

  // loads (or replaces) a motion from .kmx or .kme text; source names it in errors (default: the
  // name). replacing the running motion stops the executor
  bool load_text(const std::string& motion_name, std::string_view text, std::string* error,
                 const std::string& source = std::string()) {
    const std::string& label = source.empty() ? motion_name : source;
    if (motion_name.empty()) return detail::fail(error, label + ": the motion name is empty");
#if KME_EXEC_HAS_EXCEPTIONS
    try {
#endif
      Motion motion;
      motion.name = motion_name;
      if (detail::is_kmx(text)) {
        if (!detail::parse_kmx(text, label, joint_count_, &motion.m, error)) return false;
      } else {
        if (!detail::parse_motion(text, label, joint_count_, &motion.m.knots, &motion.m.times, error,
                                  &motion.m.lines))
          return false;
        detail::prepare_linear(&motion.m, joint_count_);
        if (!detail::check_playable(motion.m, joint_count_, label, error)) return false;
      }
      store(std::move(motion));
      return true;
#if KME_EXEC_HAS_EXCEPTIONS
    } catch (const std::exception& e) {
      return detail::fail(error, label + ": cannot load: " + e.what());
    }
#endif
  }

  // index of a loaded motion, or npos; allocation-free for any string type
  std::size_t find(std::string_view name) const noexcept {
    const auto it = index_.find(name);
    return it == index_.end() ? npos : it->second;
  }
  bool has_motion(std::string_view name) const noexcept { return find(name) != npos; }

  // loaded motions and their poses; indices are stable (a replaced motion keeps its index) and
  // out-of-range indices give "", 0, nullptr and NaN
  std::size_t joint_count() const noexcept { return joint_count_; }
  std::size_t motion_count() const noexcept { return motions_.size(); }
  const std::string& motion_name(std::size_t motion) const noexcept {
    static const std::string none;
    return motion < motions_.size() ? motions_[motion].name : none;
  }
  std::size_t pose_count(std::size_t motion) const noexcept {
    return motion < motions_.size() ? motions_[motion].m.times.size() : 0;
  }
  // the joint_count values of pose k (0-based); in a .kmx motion NaN where a joint still holds
  // the value it had at the start (a partial pose), and values clamped to the robot's limits
  const double* pose(std::size_t motion, std::size_t k) const noexcept {
    if (k >= pose_count(motion)) return nullptr;
    return motions_[motion].m.knots.data() + k * joint_count_;
  }
  // joint j's limits in a motion (a .kme motion has none: -infinity, infinity); NaN when out of range
  double joint_min(std::size_t motion, std::size_t j) const noexcept {
    if (motion >= motions_.size() || j >= joint_count_) return std::numeric_limits<double>::quiet_NaN();
    return motions_[motion].m.lo[j];
  }
  double joint_max(std::size_t motion, std::size_t j) const noexcept {
    if (motion >= motions_.size() || j >= joint_count_) return std::numeric_limits<double>::quiet_NaN();
    return motions_[motion].m.hi[j];
  }
  // the stiffness pose k sets (joint_count values 0..1, NaN where it sets none; a .kmx of version
  // 2, from `kme compile` of a motion whose poses set stiffness); nullptr when the motion sets none
  const double* pose_stiffness(std::size_t motion, std::size_t k) const noexcept {
    if (k >= pose_count(motion) || motions_[motion].m.stiffness.empty()) return nullptr;
    return motions_[motion].m.stiffness.data() + k * joint_count_;
  }
  // the nominal (unscaled) transition time into pose k, seconds
  double pose_time(std::size_t motion, std::size_t k) const noexcept {
    if (k >= pose_count(motion)) return std::numeric_limits<double>::quiet_NaN();
    return motions_[motion].m.times[k];
  }

  // begins a motion from current_pose (joint_count values): the first transition interpolates
  // from it, never jumps. time_scale multiplies every transition time (1.0 nominal, 2.0 twice as
  // slow). returns false (and changes nothing) for an unknown motion, a time_scale that is not
  // finite and > 0, a null or non-finite current_pose, or a scaled duration that overflows.
  // starting while running restarts with the new motion.
  bool start(std::string_view name, double time_scale, const double* current_pose) noexcept {
    return start(find(name), time_scale, current_pose);
  }
  bool start(std::size_t motion_index, double time_scale, const double* current_pose) noexcept {
    // check the arguments
    if (motion_index >= motions_.size()) return false;
    if (!(time_scale > 0.0) || !std::isfinite(time_scale)) return false;
    if (current_pose == nullptr) return false;
    for (std::size_t j = 0; j < joint_count_; ++j) {
      if (!std::isfinite(current_pose[j])) return false;
    }

    // check that the scaled duration stays finite before touching any state
    detail::Prepared& m = motions_[motion_index].m;
    const std::size_t n = m.times.size();
    double end = 0.0;
    for (std::size_t k = 0; k < n; ++k) end = end + m.times[k] * time_scale;
    if (!std::isfinite(end)) return false;

    // the scaled nominal times, and the durations that do not depend on the start pose
    for (std::size_t k = 0; k < n; ++k) {
      const double t = m.times[k] * time_scale;
      m.nominal[k] = std::isfinite(t) && t > 0.0 ? t : 0.0;
    }
    view_ = kernel::MotionView{};
    view_.joints = joint_count_;
    view_.segments = n;
    view_.knots = m.knots.data();
    view_.kinds = m.kinds.data();
    view_.nominal = m.nominal.data();
    view_.fixed = m.fixed.data();
    view_.handle_at = m.handle_at.data();
    view_.handles = m.handles.data();
    view_.vmax = m.vmax.data();
    view_.lo = m.lo.data();
    view_.hi = m.hi.data();
    view_.follows = m.follows.data();
    view_.follow_sign = m.follow_sign.data();
    view_.first_scale = m.first_scale;
    for (std::size_t k = 0; k < n; ++k)
      m.fixed[k] = m.depends[k] ? std::numeric_limits<double>::quiet_NaN()
                               : kernel::segment_time(view_, k, nullptr, nullptr);

    // from the pose the robot is in
    head_.begin(view_, current_pose, scratch_.data());
    active_ = motion_index;
    elapsed_ = 0.0;
    duration_ = head_.duration();
    state_ = State::running;
    return true;
  }

  // advances by dt seconds (negative or NaN counts as 0) and writes joint_count targets to out.
  // returns true while the motion runs; false once it has finished (out then holds the last pose,
  // on this and every later tick) or when nothing was started (out untouched).
  bool tick(double dt, double* out) noexcept {
    if (state_ == State::idle) return false;
    // advance the absolute time first (not after the end), then evaluate
    if (state_ == State::running) {
      if (!(dt >= 0.0)) dt = 0.0;
      elapsed_ = elapsed_ + dt;
    }
    const bool done = head_.sample(elapsed_, out);
    if (done) state_ = State::finished;
    return !done;
  }

  // abandons the motion; tick() returns false and leaves out untouched until the next start()
  void stop() noexcept { state_ = State::idle; }
  bool running() const noexcept { return state_ == State::running; }
  // seconds since start(): the sum of the ticks' dt up to the tick that finished the motion;
  // duration() = c_(n+1) of the last successful start()
  double elapsed() const noexcept { return elapsed_; }
  double duration() const noexcept { return duration_; }
  // index of the last started motion, or npos
  std::size_t current_motion() const noexcept { return active_; }
  // the pose being played (0-based; pose_count when finished)
  std::size_t current_pose() const noexcept { return state_ == State::idle ? 0 : head_.segment(); }
  // the stiffness the motion asks for now, per joint (0..1; NaN where no pose played so far set
  // one): a pose's from the start of the transition into it on, as kme-server plays it
  // (docs/formats.md, "Stiffness per pose"). Ramp a change as your hardware needs (kme-server
  // ramps 0 -> 1 over 0.5 s). false, out untouched, when idle or the motion sets no stiffness.
  // Allocation-free, O(joint_count)
  bool stiffness(double* out) const noexcept {
    if (state_ == State::idle || active_ >= motions_.size() || out == nullptr) return false;
    const detail::Prepared& m = motions_[active_].m;
    if (m.stiffness_held.empty() || m.times.empty()) return false;
    const std::size_t k = head_.segment() < m.times.size() ? head_.segment() : m.times.size() - 1;
    for (std::size_t j = 0; j < joint_count_; ++j) out[j] = m.stiffness_held[k * joint_count_ + j];
    return true;
  }

 private:
  struct Motion {
    std::string name;
    detail::Prepared m;
  };
  enum class State { idle, running, finished };

  // inserts or replaces a parsed motion (its run-time buffers come with it)
  void store(Motion motion) {
    const auto it = index_.find(motion.name);
    if (it != index_.end()) {
      if (it->second == active_) stop();
      motions_[it->second] = std::move(motion);
      return;
    }
    // reserve first so that the index never names a motion that failed to be added
    if (motions_.size() == motions_.capacity()) motions_.reserve(2 * motions_.size() + 4);
    index_.emplace(motion.name, motions_.size());
    motions_.push_back(std::move(motion));
  }

  std::size_t joint_count_;
  std::vector<Motion> motions_;
  std::map<std::string, std::size_t, std::less<>> index_;  // transparent: no temporaries
  std::vector<double> scratch_;  // the playhead's 3 x joint_count
  kernel::MotionView view_;
  kernel::Playhead head_;
  std::size_t active_ = npos;
  double elapsed_ = 0.0;
  double duration_ = 0.0;
  State state_ = State::idle;
};

// ---------------------------------------------------------------------------------------------
// Behaviours: motions composed into a small tree that branches on the robot's sensors (.kbeh,
// docs/formats.md "Behaviours"). This section is KME's one reader and one runner of behaviours:
// libkme, kme-server, `kme check --sim` and a controller embedding this header all use it.
//
//   kme::exec::Executor ex(22);
//   ex.load_file("stand-up-from-front", "stand-up-from-front.kmx", &err);   // every motion it names
//   kme::exec::BehaviourPlayer getup;
//   if (!getup.load_file("get-up.kbeh", ex, &err)) { log(err); }
//   getup.start(measured_angles);                                           // allocation-free
//   kme::exec::Sensors s;  // each cycle: torso roll and pitch from the IMU, joints, buttons
//   while (getup.tick(0.01, s, targets) == kme::exec::BehaviourStatus::running) send(targets);
//
// The text, one node per line, children indented under their parent (spaces; '#' starts a comment):
//   kme-behaviour 1
//   robot nao-rc                                  (optional: the robot it is written for)
//   condition on-back: lying face-up within 45deg (named conditions, before the nodes)
//   retry 1
//     choose
//       when on-back
//         motion stand-up-from-back.kmotion speed 1
//       otherwise
//         motion stand-up-from-front.kmotion
//     wait until upright timeout 2
// Nodes: motion FILE [speed F] | sequence | repeat N | loop | wait S | wait until COND [timeout S]
// | choose (its children: when COND / otherwise) | retry N | stiffness V | stop. A node with
// children runs them in order (a sequence) and fails at the first that fails.
// Conditions: [not] fallen [beyond A] | upright [within A] | lying face-up|face-down|side-left|
// side-right [within A] | com-margin below M | button NAME | joint NAME above|below A |
// time above S | a condition's name. Angles are radians, or degrees with "deg" (45deg).
// Real-time contract: start() and tick() never allocate, lock or do I/O; loading may allocate.

namespace behaviour {

enum class Op : unsigned char { sequence, motion, repeat, loop, wait, wait_until, choose, when, retry, stiffness, stop };
enum class Test : unsigned char { fallen, upright, face_up, face_down, side_left, side_right, com_margin_below,
                                  button, joint_above, joint_below, time_above, named };

struct Condition {
  Test test = Test::fallen;
  bool negate = false;
  double value = 0;         // the threshold (an angle in rad, metres, seconds)
  std::string subject;      // a button, joint or condition name as written
  int index = -1;           // the button (in Tree::buttons), joint (set by the host) or condition
  std::size_t line = 0;
};

struct Node {
  Op op = Op::sequence;
  std::size_t line = 0;
  int depth = 0;
  int parent = -1, first_child = -1, next_sibling = -1;
  double number = 0;        // motion speed, repeat/retry count, wait seconds, stiffness
  double timeout = std::numeric_limits<double>::infinity();
  int condition = -1;       // wait until, when (-1 on otherwise: always)
  std::string motion;       // as written (a file name); motion_index is the host's
  int motion_index = -1;
};

// a behaviour read from its text: nodes[0] is the root (a sequence of the top-level nodes)
struct Tree {
  int version = 0;
  std::string robot;
  std::vector<Node> nodes;
  std::vector<Condition> conditions;         // the named ones first, then those written inline
  std::vector<std::string> condition_names;  // of the named ones, in order
  std::vector<std::string> buttons;          // every button a condition names (bit i of Sensors::buttons)
  int max_depth = 0;
};

inline const char* op_name(Op op) noexcept {
  switch (op) {
    case Op::sequence: return "sequence";
    case Op::motion: return "motion";
    case Op::repeat: return "repeat";
    case Op::loop: return "loop";
    case Op::wait: return "wait";
    case Op::wait_until: return "wait until";
    case Op::choose: return "choose";
    case Op::when: return "when";
    case Op::retry: return "retry";
    case Op::stiffness: return "stiffness";
    case Op::stop: return "stop";
  }
  return "?";
}

// splits a line into words at blanks; a word "NAME:" keeps its colon
inline std::vector<std::string_view> words(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && detail::is_blank(s[i])) ++i;
    std::size_t j = i;
    while (j < s.size() && !detail::is_blank(s[j])) ++j;
    if (j > i) out.push_back(s.substr(i, j - i));
    i = j;
  }
  return out;
}

// a number, optionally in degrees ("45deg"; "45 deg" when the next word is "deg": *used = 2)
inline bool read_value(const std::vector<std::string_view>& w, std::size_t at, bool angle, double* v, std::size_t* used,
                       std::string* why) {
  if (at >= w.size()) return detail::fail(why, "a number is missing");
  std::string_view s = w[at];
  double scale = 1;
  *used = 1;
  if (angle && s.size() > 3 && s.substr(s.size() - 3) == "deg") {
    s.remove_suffix(3);
    scale = 3.14159265358979323846 / 180;
  } else if (angle && s.size() > 3 && s.substr(s.size() - 3) == "rad") {
    s.remove_suffix(3);
  } else if (angle && at + 1 < w.size() && (w[at + 1] == "deg" || w[at + 1] == "rad")) {
    if (w[at + 1] == "deg") scale = 3.14159265358979323846 / 180;
    *used = 2;
  }
  if (detail::parse_number(s, v) != detail::NumberStatus::ok) return detail::fail(why, detail::quote(w[at]) + " is not a number");
  *v *= scale;
  return true;
}

// a condition from words [at, end): its tests and thresholds; *c is filled, false with *why
inline bool read_condition(const std::vector<std::string_view>& w, std::size_t at, std::size_t end, Condition* c,
                           std::string* why) {
  const double pi = 3.14159265358979323846;
  if (at < end && w[at] == "not") c->negate = true, ++at;
  if (at >= end) return detail::fail(why, "a condition is missing");
  const std::string_view k = w[at++];
  std::size_t used = 0;
  auto angle_after = [&](std::string_view word, double fallback) {
    c->value = fallback;
    if (at == end) return true;
    if (w[at] != word) return detail::fail(why, "expected '" + std::string(word) + " ANGLE' after the test, not " + detail::quote(w[at]));
    if (!read_value(w, at + 1, true, &c->value, &used, why)) return false;
    at += 1 + used;
    if (!(c->value > 0 && c->value < pi)) return detail::fail(why, "the angle must be between 0 and 180 degrees");
    return true;
  };
  if (k == "fallen") {
    c->test = Test::fallen;
    if (!angle_after("beyond", pi / 4)) return false;
  } else if (k == "upright") {
    c->test = Test::upright;
    if (!angle_after("within", 20 * pi / 180)) return false;
  } else if (k == "lying") {
    if (at == end) return detail::fail(why, "lying what? face-up, face-down, side-left or side-right");
    const std::string_view side = w[at++];
    if (side == "face-up") c->test = Test::face_up;
    else if (side == "face-down") c->test = Test::face_down;
    else if (side == "side-left") c->test = Test::side_left;
    else if (side == "side-right") c->test = Test::side_right;
    else return detail::fail(why, "lying " + detail::quote(side) + ": expected face-up, face-down, side-left or side-right");
    if (!angle_after("within", pi / 4)) return false;
  } else if (k == "com-margin") {
    c->test = Test::com_margin_below;
    if (at == end || w[at] != "below") return detail::fail(why, "expected 'com-margin below METRES'");
    if (!read_value(w, at + 1, false, &c->value, &used, why)) return false;
    at += 1 + used;
  } else if (k == "button") {
    c->test = Test::button;
    if (at == end) return detail::fail(why, "which button? e.g. 'button ChestButton'");
    c->subject = std::string(w[at++]);
  } else if (k == "joint") {
    if (at + 1 >= end || (w[at + 1] != "above" && w[at + 1] != "below"))
      return detail::fail(why, "expected 'joint NAME above|below ANGLE'");
    c->subject = std::string(w[at]);
    c->test = w[at + 1] == "above" ? Test::joint_above : Test::joint_below;
    if (!read_value(w, at + 2, true, &c->value, &used, why)) return false;
    at += 2 + used;
  } else if (k == "time") {
    c->test = Test::time_above;
    if (at == end || w[at] != "above") return detail::fail(why, "expected 'time above SECONDS'");
    if (!read_value(w, at + 1, false, &c->value, &used, why)) return false;
    at += 1 + used;
  } else {
    c->test = Test::named;
    c->subject = std::string(k);
  }
  if (at != end) return detail::fail(why, "unexpected " + detail::quote(w[at]) + " after the condition");
  return true;
}

// a whole number of times (repeat, retry) from a word
inline bool read_count(std::string_view s, double* n, std::string* why) {
  if (detail::parse_number(s, n) != detail::NumberStatus::ok || *n < 0 || *n > 1e6 || std::floor(*n) != *n)
    return detail::fail(why, detail::quote(s) + " is not a count (a whole number 0..1000000)");
  return true;
}

// reads a behaviour; errors are "<source>:<line>: <reason>", all of them, one per line of *errors
inline bool parse(std::string_view text, const std::string& source, Tree* tree, std::string* errors) {
  Tree t;
  std::vector<std::pair<std::size_t, std::string>> found;  // the errors, by line
  auto error = [&](std::size_t line, const std::string& why) { found.emplace_back(line, why); };
  Node root;
  root.op = Op::sequence;
  root.depth = -1;
  t.nodes.push_back(root);
  std::vector<int> open = {0};        // the nodes that may take children, by depth
  std::vector<std::size_t> indents = {0};  // their children's indentation
  bool header = false, nodes_begun = false;
  int last_node = 0;
  std::size_t last_indent = 0;
  std::size_t skip_deeper = std::string_view::npos;  // the lines under a node that did not read
  std::size_t line_no = 0, at = 0;
  if (text.substr(0, 3) == "\xEF\xBB\xBF") at = 3;
  while (at <= text.size()) {
    const std::size_t eol = std::min(text.find('\n', at), text.size());
    std::string_view line = text.substr(at, eol - at);
    at = eol + 1;
    ++line_no;
    if (const std::size_t hash = line.find('#'); hash != std::string_view::npos) line = line.substr(0, hash);
    while (!line.empty() && detail::is_blank(line.back())) line.remove_suffix(1);
    std::size_t indent = 0;
    while (indent < line.size() && line[indent] == ' ') ++indent;
    if (indent == line.size()) {
      if (eol == text.size()) break;
      continue;
    }
    if (line[indent] == '\t') {
      error(line_no, "a tab in the indentation: indent with spaces");
      continue;
    }
    const auto w = words(line);
    const std::string_view key = w[0];
    std::string why;
    // the header and the definitions
    if (!header) {
      if (key != "kme-behaviour" || w.size() != 2) {
        error(line_no, "not a KME behaviour: the first line must be 'kme-behaviour 1'");
        break;
      }
      double v = 0;
      if (detail::parse_number(w[1], &v) != detail::NumberStatus::ok || v != 1) {
        error(line_no, "version " + detail::quote(w[1]) + " of the behaviour format is not known (this reader takes 1)");
        break;
      }
      t.version = 1;
      header = true;
      continue;
    }
    if (key == "robot" && !nodes_begun && indent == 0) {
      if (w.size() != 2) error(line_no, "expected 'robot NAME'");
      else t.robot = std::string(w[1]);
      continue;
    }
    if (key == "condition" && indent == 0) {
      if (nodes_begun) {
        error(line_no, "conditions are defined before the first node");
        continue;
      }
      if (w.size() < 3 || w[1].size() < 2 || w[1].back() != ':') {
        error(line_no, "expected 'condition NAME: TEST ...'");
        continue;
      }
      const std::string name(w[1].substr(0, w[1].size() - 1));
      if (std::find(t.condition_names.begin(), t.condition_names.end(), name) != t.condition_names.end()) {
        error(line_no, "condition '" + name + "' is defined twice");
        continue;
      }
      Condition c;
      c.line = line_no;
      if (!read_condition(w, 2, w.size(), &c, &why)) {
        error(line_no, why);
        continue;
      }
      t.condition_names.push_back(name);
      t.conditions.push_back(std::move(c));
      continue;
    }
    // a node: its parent is the open node whose children sit at this indentation
    nodes_begun = true;
    if (skip_deeper != std::string_view::npos && indent > skip_deeper) continue;
    skip_deeper = std::string_view::npos;
    if (indent > last_indent && last_node != open.back()) {
      // the first child of the node above
      const Node& above = t.nodes[static_cast<std::size_t>(last_node)];
      const bool container = above.op == Op::sequence || above.op == Op::repeat || above.op == Op::loop ||
                             above.op == Op::choose || above.op == Op::when || above.op == Op::retry;
      if (!container) {
        error(line_no, "'" + std::string(op_name(above.op)) + "' (line " + std::to_string(above.line) + ") takes no nodes under it");
        continue;
      }
      open.push_back(last_node);
      indents.push_back(indent);
    }
    while (open.size() > 1 && indent < indents.back()) open.pop_back(), indents.pop_back();
    if (indent != indents.back()) {
      error(line_no, "the indentation matches no node above: indent children under their parent, siblings alike");
      continue;
    }
    Node n;
    n.line = line_no;
    n.parent = open.back();
    n.depth = static_cast<int>(open.size()) - 1;
    const Op parent_op = t.nodes[static_cast<std::size_t>(n.parent)].op;
    bool ok = true;
    auto expect_words = [&](std::size_t count, const char* form) {
      if (w.size() == count) return true;
      why = std::string("expected '") + form + "'";
      return false;
    };
    if (key == "motion") {
      n.op = Op::motion;
      n.number = 1;
      if (w.size() == 2 || (w.size() == 4 && w[2] == "speed")) {
        n.motion = std::string(w[1]);
        std::size_t used = 0;
        if (w.size() == 4) ok = read_value(w, 3, false, &n.number, &used, &why);
        if (ok && !(n.number >= 0.01 && n.number <= 100)) ok = false, why = "the speed must be between 0.01 and 100";
      } else {
        ok = false, why = "expected 'motion FILE [speed F]'";
      }
    } else if (key == "sequence" || key == "loop" || key == "choose" || key == "otherwise" || key == "stop") {
      n.op = key == "sequence" ? Op::sequence : key == "loop" ? Op::loop : key == "choose" ? Op::choose
           : key == "otherwise" ? Op::when : Op::stop;
      ok = expect_words(1, std::string(key).c_str());
    } else if (key == "repeat" || key == "retry") {
      n.op = key == "repeat" ? Op::repeat : Op::retry;
      ok = expect_words(2, key == "repeat" ? "repeat N" : "retry N") && read_count(w[1], &n.number, &why);
    } else if (key == "wait" && w.size() >= 2 && w[1] == "until") {
      n.op = Op::wait_until;
      std::size_t end = w.size();
      if (end >= 4 && w[end - 2] == "timeout") {
        std::size_t used = 0;
        ok = read_value(w, end - 1, false, &n.timeout, &used, &why);
        if (ok && !(n.timeout >= 0)) ok = false, why = "the timeout must be 0 or more seconds";
        end -= 2;
      }
      Condition c;
      c.line = line_no;
      if (ok) ok = read_condition(w, 2, end, &c, &why);
      if (ok) n.condition = static_cast<int>(t.conditions.size()), t.conditions.push_back(std::move(c));
    } else if (key == "wait") {
      n.op = Op::wait;
      std::size_t used = 0;
      ok = expect_words(2, "wait SECONDS or wait until CONDITION [timeout SECONDS]") &&
           read_value(w, 1, false, &n.number, &used, &why);
      if (ok && !(n.number >= 0 && n.number <= 86400)) ok = false, why = "a wait lasts 0 to 86400 seconds";
    } else if (key == "when") {
      n.op = Op::when;
      Condition c;
      c.line = line_no;
      ok = read_condition(w, 1, w.size(), &c, &why);
      if (ok) n.condition = static_cast<int>(t.conditions.size()), t.conditions.push_back(std::move(c));
    } else if (key == "stiffness") {
      n.op = Op::stiffness;
      std::size_t used = 0;
      ok = expect_words(2, "stiffness VALUE (0..1)") && read_value(w, 1, false, &n.number, &used, &why);
      if (ok && !(n.number >= 0 && n.number <= 1)) ok = false, why = "stiffness is between 0 and 1";
    } else {
      ok = false;
      why = "unknown node " + detail::quote(key) +
            " (motion, sequence, repeat, loop, wait, wait until, choose, when, otherwise, retry, stiffness, stop)";
    }
    if (ok && (n.op == Op::when) != (parent_op == Op::choose))
      ok = false, why = n.op == Op::when ? "'" + std::string(key) + "' belongs under 'choose'"
                                         : "under 'choose' every branch is 'when CONDITION' or 'otherwise'";
    if (!ok) {
      error(line_no, why);
      skip_deeper = indent;  // its children are not read (nor reported)
      continue;
    }
    // link it as the last child of its parent
    const int id = static_cast<int>(t.nodes.size());
    Node& parent = t.nodes[static_cast<std::size_t>(n.parent)];
    if (parent.first_child < 0) {
      parent.first_child = id;
    } else {
      int c = parent.first_child;
      while (t.nodes[static_cast<std::size_t>(c)].next_sibling >= 0) c = t.nodes[static_cast<std::size_t>(c)].next_sibling;
      t.nodes[static_cast<std::size_t>(c)].next_sibling = id;
    }
    t.max_depth = std::max(t.max_depth, n.depth + 1);
    t.nodes.push_back(std::move(n));
    last_node = id;
    last_indent = indent;
  }
  if (!header && found.empty()) error(line_no, "empty: a behaviour begins with 'kme-behaviour 1'");
  if (header && t.nodes.size() == 1 && found.empty()) error(line_no, "the behaviour has no nodes");
  // what must hold when every line has been read: names resolve, containers are not empty
  for (auto& c : t.conditions) {
    if (c.test == Test::named) {
      const auto it = std::find(t.condition_names.begin(), t.condition_names.end(), c.subject);
      if (it == t.condition_names.end()) {
        error(c.line, "no condition named " + detail::quote(c.subject) + " (define it with 'condition " + c.subject + ": ...')");
        continue;
      }
      c.index = static_cast<int>(it - t.condition_names.begin());
      if (t.conditions[static_cast<std::size_t>(c.index)].test == Test::named)
        error(c.line, "condition " + detail::quote(c.subject) + " names another condition; write its test");
    } else if (c.test == Test::button) {
      auto it = std::find(t.buttons.begin(), t.buttons.end(), c.subject);
      if (it == t.buttons.end()) {
        if (t.buttons.size() == 64) {
          error(c.line, "more than 64 buttons");
          continue;
        }
        t.buttons.push_back(c.subject);
        it = t.buttons.end() - 1;
      }
      c.index = static_cast<int>(it - t.buttons.begin());
    }
  }
  for (const auto& n : t.nodes)
    if (n.first_child < 0 && (n.op == Op::choose || n.op == Op::repeat || n.op == Op::loop || n.op == Op::retry || n.op == Op::when))
      error(n.line, "'" + std::string(op_name(n.op)) + "' has no nodes under it");
  if (!found.empty()) {
    std::stable_sort(found.begin(), found.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    std::string all;
    for (const auto& [line, why] : found) all += (all.empty() ? "" : "\n") + source + ":" + std::to_string(line) + ": " + why;
    if (errors) *errors = all;
    return false;
  }
  *tree = std::move(t);
  return true;
}

}  // namespace behaviour

// what the controller measures, each cycle; NaN (or nullptr) where it does not know: a condition
// on an unknown value is false
struct Sensors {
  double torso_roll = std::numeric_limits<double>::quiet_NaN();   // rad, about the torso's x (forward)
  double torso_pitch = std::numeric_limits<double>::quiet_NaN();  // rad, about its y (left); + leans forward
  double com_margin = std::numeric_limits<double>::quiet_NaN();   // m, the CoM's distance inside the support polygon
  const double* joints = nullptr;                                 // joint_count measured angles, wire order
  unsigned long long buttons = 0;                                 // bit i: BehaviourPlayer::buttons()[i] is pressed
};

enum class BehaviourStatus { idle, running, succeeded, failed };

// what a behaviour asks of its host in one tick (at most one)
struct BehaviourCommand {
  enum Kind { none, start_motion, stop_motion, set_stiffness } kind = none;
  int motion = -1;      // start_motion: Node::motion_index
  double value = 0;     // start_motion: the speed; set_stiffness: the stiffness
};

// a node that ended: its index in Tree::nodes, whether it succeeded, and when (behaviour time)
struct BehaviourEvent {
  int node = -1;
  bool ok = false;
  double time = 0;
};

// the tree walker: allocation-free once loaded; the host plays the motions it asks for
class BehaviourRunner {
 public:
  // the last events_kept nodes that ended: event(k) for max(0, event_count() - events_kept) <= k < event_count()
  static constexpr std::size_t events_kept = 64;
  std::uint64_t event_count() const noexcept { return event_count_; }
  const BehaviourEvent& event(std::uint64_t k) const noexcept { return events_[k % events_kept]; }

  // takes a parsed tree whose motion nodes have motion_index set (and joint conditions' index)
  void load(behaviour::Tree tree) {
    tree_ = std::move(tree);
    stack_.assign(static_cast<std::size_t>(tree_.max_depth) + 2, Frame{});
    depth_ = 0;
    status_ = BehaviourStatus::idle;
  }
  const behaviour::Tree& tree() const noexcept { return tree_; }

  void start() noexcept {
    time_ = 0;
    event_count_ = 0;
    depth_ = 0;
    push(0);
    status_ = BehaviourStatus::running;
    motion_failed_ = false;
  }
  // the host could not play the motion it was asked for: that motion node fails
  void motion_failed() noexcept { motion_failed_ = true; }
  // the node running now (its line: tree().nodes[i].line), -1 when not running
  int current_node() const noexcept { return depth_ > 0 ? stack_[depth_ - 1].node : -1; }
  BehaviourStatus status() const noexcept { return status_; }
  double time() const noexcept { return time_; }

  // one cycle: dt seconds, the sensors, and whether the motion it started still plays
  BehaviourStatus tick(double dt, const Sensors& s, std::size_t joint_count, bool motion_playing,
                       BehaviourCommand* out) noexcept {
    *out = BehaviourCommand{};
    if (status_ != BehaviourStatus::running) return status_;
    if (dt > 0) time_ += dt;
    using behaviour::Op;
    // instant nodes run one after the other; a bound keeps a loop of them from taking the cycle
    for (std::size_t budget = 4 * tree_.nodes.size() + 8; budget > 0 && depth_ > 0; --budget) {
      Frame& f = stack_[depth_ - 1];
      const behaviour::Node& n = tree_.nodes[static_cast<std::size_t>(f.node)];
      switch (n.op) {
        case Op::motion:
          if (!f.entered) {
            f.entered = true;
            motion_failed_ = false;
            *out = {BehaviourCommand::start_motion, n.motion_index, n.number};
            return status_;
          }
          if (motion_failed_) {
            finish(false);
            continue;
          }
          if (motion_playing) return status_;
          finish(true);
          continue;
        case Op::wait:
          if (time_ - f.started + 1e-9 >= n.number) {
            finish(true);
            continue;
          }
          return status_;
        case Op::wait_until:
          if (holds(n.condition, s, joint_count, time_ - f.started)) {
            finish(true);
            continue;
          }
          if (time_ - f.started + 1e-9 >= n.timeout) {
            finish(false);
            continue;
          }
          return status_;
        case Op::stiffness:
          *out = {BehaviourCommand::set_stiffness, -1, n.number};
          finish(true);
          return status_;
        case Op::stop:
          *out = {BehaviourCommand::stop_motion, -1, 0};
          record(f.node, true);
          depth_ = 0;
          status_ = BehaviourStatus::succeeded;
          return status_;
        case Op::choose: {
          if (f.entered) {  // its branch ended (finish() passes the result on)
            finish(f.result);
            continue;
          }
          f.entered = true;
          int branch = n.first_child;
          while (branch >= 0) {
            const behaviour::Node& b = tree_.nodes[static_cast<std::size_t>(branch)];
            if (b.condition < 0 || holds(b.condition, s, joint_count, time_ - f.started)) break;
            branch = b.next_sibling;
          }
          if (branch < 0) {
            finish(false);
            continue;
          }
          push(branch);
          continue;
        }
        default:  // containers: sequence, when, repeat, loop, retry; finish() moves them on
          if (!f.entered) {
            f.entered = true;
            if (n.first_child < 0 || ((n.op == Op::repeat) && n.number < 1)) {
              finish(true);
              continue;
            }
            push(n.first_child);
            continue;
          }
          return status_;  // not reached: a container's child is on top
      }
    }
    return status_;
  }

 private:
  struct Frame {
    int node = 0;
    int child = -1;        // the child running
    double count = 0;      // rounds done (repeat, loop) or tries failed (retry)
    double started = 0;
    bool entered = false;
    bool result = true;    // choose: its branch's result
  };

  void push(int node) noexcept {
    if (depth_ >= stack_.size()) return;  // not reached: the stack is the tree's depth
    Frame& f = stack_[depth_++];
    f = Frame{};
    f.node = node;
    f.started = time_;
    if (depth_ > 1) stack_[depth_ - 2].child = node;
  }

  void record(int node, bool ok) noexcept {
    events_[event_count_ % events_kept] = BehaviourEvent{node, ok, time_};
    ++event_count_;
  }

  // the node on top ended with `ok`: its parent decides what runs next
  void finish(bool ok) noexcept {
    using behaviour::Op;
    record(stack_[depth_ - 1].node, ok);
    --depth_;
    while (depth_ > 0) {
      Frame& p = stack_[depth_ - 1];
      const behaviour::Node& n = tree_.nodes[static_cast<std::size_t>(p.node)];
      const int next = tree_.nodes[static_cast<std::size_t>(p.child)].next_sibling;
      if (n.op == Op::choose) {
        p.result = ok;
        return;  // tick() passes it on
      }
      if (n.op == Op::retry && !ok) {
        p.count += 1;
        if (p.count <= n.number) {
          push(n.first_child);
          return;
        }
        record(p.node, false);
        --depth_;
        continue;  // out of tries: the retry fails
      }
      if (!ok) {
        record(p.node, false);
        --depth_;
        continue;  // a sequence fails at its first failing child
      }
      if (next >= 0) {
        push(next);
        return;
      }
      // its last child succeeded
      p.count += 1;
      if (n.op == Op::loop || (n.op == Op::repeat && p.count < n.number)) {
        push(n.first_child);
        return;
      }
      record(p.node, true);
      --depth_;
      ok = true;
    }
    status_ = ok ? BehaviourStatus::succeeded : BehaviourStatus::failed;
  }

  // the torso's axes: the world-up components of its x (chest), y (left) and z (head)
  static void up_components(const Sensors& s, double* x, double* y, double* z) noexcept {
    const double r = s.torso_roll, p = s.torso_pitch;
    *x = -std::sin(p);
    *y = std::cos(p) * std::sin(r);
    *z = std::cos(p) * std::cos(r);
  }

  bool holds(int index, const Sensors& s, std::size_t joint_count, double in_node) const noexcept {
    using behaviour::Test;
    if (index < 0 || static_cast<std::size_t>(index) >= tree_.conditions.size()) return false;
    const behaviour::Condition& c = tree_.conditions[static_cast<std::size_t>(index)];
    if (c.test == Test::named) {
      const bool inner = holds(c.index, s, joint_count, in_node);
      return c.negate ? !inner : inner;
    }
    bool known = true, v = false;
    double x = 0, y = 0, z = 0;
    const bool imu = std::isfinite(s.torso_roll) && std::isfinite(s.torso_pitch);
    if (imu) up_components(s, &x, &y, &z);
    switch (c.test) {
      case Test::fallen: known = imu, v = z < std::cos(c.value); break;
      case Test::upright: known = imu, v = z >= std::cos(c.value); break;
      case Test::face_up: known = imu, v = x >= std::cos(c.value); break;
      case Test::face_down: known = imu, v = -x >= std::cos(c.value); break;
      case Test::side_left: known = imu, v = -y >= std::cos(c.value); break;
      case Test::side_right: known = imu, v = y >= std::cos(c.value); break;
      case Test::com_margin_below: known = std::isfinite(s.com_margin), v = s.com_margin < c.value; break;
      case Test::button: v = c.index >= 0 && c.index < 64 && ((s.buttons >> c.index) & 1ULL) != 0; break;
      case Test::joint_above:
      case Test::joint_below: {
        known = s.joints != nullptr && c.index >= 0 && static_cast<std::size_t>(c.index) < joint_count &&
                std::isfinite(s.joints[c.index]);
        if (known) v = c.test == Test::joint_above ? s.joints[c.index] > c.value : s.joints[c.index] < c.value;
        break;
      }
      case Test::time_above: v = in_node > c.value; break;
      case Test::named: break;
    }
    if (!known) return false;
    return c.negate ? !v : v;
  }

  behaviour::Tree tree_;
  std::array<BehaviourEvent, events_kept> events_{};
  std::uint64_t event_count_ = 0;
  std::vector<Frame> stack_;
  std::size_t depth_ = 0;
  double time_ = 0;
  bool motion_failed_ = false;
  BehaviourStatus status_ = BehaviourStatus::idle;
};

// a behaviour played with an Executor's motions: what a controller embeds
class BehaviourPlayer {
 public:
  // reads a .kbeh and finds each motion it names among ex's loaded motions, by the file's name
  // without folder and extension ("motions/stand-up-from-back.kmotion": "stand-up-from-back");
  // joint conditions name joints of `joint_names` (wire order; may be empty when none is used)
  bool load_text(std::string_view text, const std::string& source, Executor& ex, std::string* error,
                 const std::vector<std::string>& joint_names = {}) {
#if KME_EXEC_HAS_EXCEPTIONS
    try {
#endif
      behaviour::Tree tree;
      if (!behaviour::parse(text, source, &tree, error)) return false;
      std::string missing;
      for (auto& n : tree.nodes) {
        if (n.op != behaviour::Op::motion) continue;
        const std::string name = motion_name(n.motion);
        const std::size_t m = ex.find(name);
        if (m == Executor::npos)
          missing += source + ":" + std::to_string(n.line) + ": motion '" + name + "' is not loaded in the executor\n";
        n.motion_index = static_cast<int>(m);
      }
      for (auto& c : tree.conditions) {
        if (c.test != behaviour::Test::joint_above && c.test != behaviour::Test::joint_below) continue;
        const auto it = std::find(joint_names.begin(), joint_names.end(), c.subject);
        if (it == joint_names.end())
          missing += source + ":" + std::to_string(c.line) + ": no joint named '" + c.subject + "'\n";
        c.index = static_cast<int>(it - joint_names.begin());
      }
      if (!missing.empty()) return detail::fail(error, missing.substr(0, missing.size() - 1));
      ex_ = &ex;
      runner_.load(std::move(tree));
      last_.assign(ex.joint_count(), 0.0);
      stiffness_ = std::numeric_limits<double>::quiet_NaN();
      return true;
#if KME_EXEC_HAS_EXCEPTIONS
    } catch (const std::exception& e) {
      return detail::fail(error, source + ": cannot load: " + e.what());
    }
#endif
  }
  // a .kbeh (its motions already in ex), or a .kbx bundle written by `kme compile FILE.kbeh`: the
  // behaviour with every motion it plays, which this loads into ex first
  bool load_file(const std::string& path, Executor& ex, std::string* error, const std::vector<std::string>& joint_names = {}) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return detail::fail(error, path + ": cannot open file");
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (text.size() > (std::size_t(64) << 20)) return detail::fail(error, path + ": larger than 64 MiB, not a behaviour");
    if (is_bundle(text)) return load_bundle(text, path, ex, error);
    return load_text(text, path, ex, error, joint_names);
  }

  // the bundle: "kbx%1", then "motion%NAME" ... "end%motion" around each motion's .kmx text, then
  // "behaviour" ... "end%behaviour" around the .kbeh text; errors name the bundle's own lines
  static bool is_bundle(std::string_view text) noexcept { return text.substr(0, 6) == "kbx%1\n" || text.substr(0, 7) == "kbx%1\r\n"; }
  bool load_bundle(std::string_view text, const std::string& source, Executor& ex, std::string* error) {
#if KME_EXEC_HAS_EXCEPTIONS
    try {
#endif
      std::string section, name, behaviour;
      std::vector<std::string> joints;
      std::size_t line_no = 0, section_line = 0;
      enum { none, motion, tree } in = none;
      bool have_behaviour = false;
      for (std::size_t at = 0; at < text.size();) {
        const std::size_t eol = std::min(text.find('\n', at), text.size());
        std::string_view line = text.substr(at, eol - at);
        at = eol + 1;
        ++line_no;
        if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
        if (line_no == 1) continue;  // kbx%1
        if (in == none) {
          if (line.empty() || line[0] == '#') continue;
          if (line.substr(0, 7) == "motion%" && line.size() > 7) {
            in = motion, name = std::string(line.substr(7)), section.clear(), section_line = line_no;
          } else if (line == "behaviour") {
            in = tree, behaviour.clear(), section_line = line_no;
          } else {
            return detail::fail(error, source + ":" + std::to_string(line_no) + ": expected 'motion%NAME' or 'behaviour'");
          }
          continue;
        }
        if (in == motion && line == "end%motion") {
          // its joints' names (the behaviour's joint conditions name them), from the first motion
          if (joints.empty())
            for (std::size_t k = 0; k < section.size();) {
              const std::size_t e = std::min(section.find('\n', k), section.size());
              const std::string_view l = std::string_view(section).substr(k, e - k);
              if (l.substr(0, 6) == "joint%") joints.emplace_back(l.substr(6, l.find('%', 6) - 6));
              k = e + 1;
            }
          if (!ex.load_text(name, section, error, source + " (motion " + name + " from line " + std::to_string(section_line + 1) + ")"))
            return false;
          in = none;
          continue;
        }
        if (in == tree && line == "end%behaviour") {
          in = none;
          have_behaviour = true;
          continue;
        }
        (in == motion ? section : behaviour).append(line.data(), line.size()).push_back('\n');
      }
      if (in != none)
        return detail::fail(error, source + ":" + std::to_string(section_line) + ": this section has no end (a file cut short?)");
      if (!have_behaviour) return detail::fail(error, source + ": no behaviour in the bundle");
      return load_text(behaviour, source + " (behaviour from line " + std::to_string(section_line + 1) + ")", ex, error, joints);
#if KME_EXEC_HAS_EXCEPTIONS
    } catch (const std::exception& e) {
      return detail::fail(error, source + ": cannot load: " + e.what());
    }
#endif
  }

  // the motion a node's file name means: its name without folder and extension
  static std::string motion_name(const std::string& file) {
    std::string name = file.substr(file.find_last_of("/\\") == std::string::npos ? 0 : file.find_last_of("/\\") + 1);
    const std::size_t dot = name.rfind('.');
    if (dot != std::string::npos && dot > 0) name.resize(dot);
    return name;
  }

  // begins at current_pose (joint_count values); false when nothing is loaded or the pose is null
  bool start(const double* current_pose) noexcept {
    if (ex_ == nullptr || current_pose == nullptr) return false;
    for (std::size_t j = 0; j < last_.size(); ++j) last_[j] = current_pose[j];
    ex_->stop();
    runner_.start();
    return true;
  }

  // one cycle: writes joint_count targets to out (the pose held while no motion plays)
  BehaviourStatus tick(double dt, const Sensors& s, double* out) noexcept {
    bool playing = false;
    if (ex_ == nullptr) return BehaviourStatus::idle;
    if (ex_->running()) {
      playing = ex_->tick(dt, last_.data());
    }
    BehaviourCommand c;
    const BehaviourStatus st = runner_.tick(dt, s, last_.size(), playing, &c);
    if (c.kind == BehaviourCommand::start_motion) {
      if (!ex_->start(static_cast<std::size_t>(c.motion), 1.0 / c.value, last_.data())) runner_.motion_failed();
      else ex_->tick(0.0, last_.data());
    } else if (c.kind == BehaviourCommand::stop_motion) {
      ex_->stop();
    } else if (c.kind == BehaviourCommand::set_stiffness) {
      stiffness_ = c.value;
    }
    for (std::size_t j = 0; j < last_.size(); ++j) out[j] = last_[j];
    return st;
  }

  // the stiffness the behaviour asked for in the last tick (NaN: none); the host applies it
  double stiffness_request() const noexcept { return stiffness_; }
  void clear_stiffness_request() noexcept { stiffness_ = std::numeric_limits<double>::quiet_NaN(); }
  const BehaviourRunner& runner() const noexcept { return runner_; }
  const std::vector<std::string>& buttons() const noexcept { return runner_.tree().buttons; }

 private:
  Executor* ex_ = nullptr;
  BehaviourRunner runner_;
  std::vector<double> last_;
  double stiffness_ = std::numeric_limits<double>::quiet_NaN();
};

}  // namespace kme::exec

#endif  // KME_EXECUTOR_HPP
