// Linear interpolation: constant speed from one keyframe to the next (the original KME's only
// kind, and the default).
//
//   value(r) = a + (b - a) r,  r = (t - t0) / T in [0, 1]
//   peak speed = the mean speed |b - a| / T
//
// Interpolation kernel: dependency-free C++17 that kme/executor.hpp carries verbatim between the
// kernel:begin/end marks (tools/sync_executor_kernel.cmake copies it, a test checks it), so that
// libkme, kme-server and a robot controller compute the same values bit for bit. Build without
// floating-point contraction (-ffp-contract=off).
#pragma once

namespace kme::kernel {

// kernel:begin linear
struct Linear {
  static constexpr double peak_factor = 1.0;  // peak speed / mean speed
  static double value(double a, double b, double r) { return a + (b - a) * r; }
  // d value / d r, d2 value / d r2
  static double rate(double a, double b, double) { return b - a; }
  static double rate2(double, double, double) { return 0.0; }
};
// kernel:end linear

}  // namespace kme::kernel
