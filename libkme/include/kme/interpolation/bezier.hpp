// Bezier: a cubic Bezier curve in (time, value) per joint, from its keyframe handles, as
// Choregraphe's angleInterpolationBezier plays its keys.
//
// The segment from keyframe a to keyframe b (nominal duration T) has the control points
//   (0, a), (xa, a + dva), (xb, b + dvb), (1, b)       time as a fraction of the segment
// from a's out handle (dt >= 0, dva) and b's in handle (dt <= 0, dvb): xa = dt_out / T,
// xb = 1 + dt_in / T. A joint without handles gets a third of the gap, flat (dv = 0): the
// segment is then the cubic ease. For playback a handle is at most half its segment long
// (xa in [0, 1/2], xb in [1/2, 1]; longer ones are shortened, the file keeps them), and a handle
// of no duration changes no value (it would need infinite speed). Then the time curve x(u) rises
// strictly inside the segment, value(r) is a function of time, and its peak speed is finite.
//
// Evaluation solves x(u) = r by safeguarded Newton steps, then takes the value curve at u. The
// peak speed |dvalue/dr| is exact: the extremes of the ratio of the two quadratic derivatives
// are at the ends or at the roots of one quadratic. Stretching a segment scales its handles'
// times with it (they are fractions), so the shape is kept and the speed divides.
//
// Interpolation kernel (see linear.hpp): executor.hpp carries the marked block verbatim.
#pragma once

#include <cmath>

namespace kme::kernel {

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

}  // namespace kme::kernel
