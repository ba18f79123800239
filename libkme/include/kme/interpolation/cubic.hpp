// Cubic ease: the cubic Hermite curve with zero velocity at both keyframes ("ease in and out").
//
//   s(r) = 3 r^2 - 2 r^3,  value = a + (b - a) s(r)
//   peak speed at r = 1/2: 1.5 x the mean speed
//
// Interpolation kernel (see linear.hpp): executor.hpp carries the marked block verbatim.
#pragma once

namespace kme::kernel {

// kernel:begin cubic
struct Cubic {
  static constexpr double peak_factor = 1.5;
  static double value(double a, double b, double r) { return a + (b - a) * (r * r * (3.0 - 2.0 * r)); }
  static double rate(double a, double b, double r) { return (b - a) * (6.0 * r * (1.0 - r)); }
  static double rate2(double a, double b, double r) { return (b - a) * (6.0 - 12.0 * r); }
};
// kernel:end cubic

}  // namespace kme::kernel
