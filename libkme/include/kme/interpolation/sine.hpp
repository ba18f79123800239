// Sine ease: B-Human's SinusMinToMax, half a cosine wave from one keyframe to the next.
//
//   s(r) = 0.5 - 0.5 cos(pi r),  value = a + (b - a) s(r)
//   peak speed at r = 1/2: pi/2 x the mean speed
//
// Interpolation kernel (see linear.hpp): executor.hpp carries the marked block verbatim.
#pragma once

#include <cmath>

namespace kme::kernel {

// kernel:begin sine
struct Sine {
  static constexpr double pi = 3.14159265358979323846;
  static constexpr double peak_factor = pi / 2.0;
  static double value(double a, double b, double r) { return a + (b - a) * (0.5 - 0.5 * std::cos(pi * r)); }
  static double rate(double a, double b, double r) { return (b - a) * (0.5 * pi * std::sin(pi * r)); }
  static double rate2(double a, double b, double r) { return (b - a) * (0.5 * pi * pi * std::cos(pi * r)); }
};
// kernel:end sine

}  // namespace kme::kernel
