// Minimum jerk (Flash & Hogan 1985): the quintic with zero velocity and acceleration at both
// keyframes, the smoothest point-to-point move.
//
//   s(r) = 10 r^3 - 15 r^4 + 6 r^5,  value = a + (b - a) s(r)
//   peak speed at r = 1/2: 1.875 x the mean speed
//
// Interpolation kernel (see linear.hpp): executor.hpp carries the marked block verbatim.
#pragma once

namespace kme::kernel {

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

}  // namespace kme::kernel
