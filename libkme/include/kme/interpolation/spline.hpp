// Spline: a C1 cubic through the keyframes of consecutive spline poses, for continuous motions.
//
// Each segment is a cubic Hermite curve between keyframes a and b (duration T) with the velocities
// ma, mb at its ends. A keyframe between two spline segments gets Steffen's (1990) monotone
// tangent from the secants s1 = (y - y_prev) / h_in and s2 = (y_next - y) / h_out:
//   m = (sign s1 + sign s2) min(|s1|, |s2|, |p| / 2),  p = (s1 h_out + s2 h_in) / (h_in + h_out)
// so the curve is monotone between keyframes (no overshoot beyond its neighbours) and a keyframe
// where the motion turns round is passed at rest. Every other keyframe (the ends of a run of
// spline poses, a joint that holds, a segment of no duration) has velocity 0.
//
// Peak speed: |m| <= 2 min(|s1|, |s2|) at both ends of a segment, and a Hermite segment whose end
// velocities lie in [0, 2s] (same sign as its secant s) never moves faster than 2|s|; so a
// segment stretched to T >= 2 |b - a| / vmax stays within vmax whatever its neighbours do.
//
// Interpolation kernel (see linear.hpp): executor.hpp carries the marked block verbatim.
#pragma once

namespace kme::kernel {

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

}  // namespace kme::kernel
