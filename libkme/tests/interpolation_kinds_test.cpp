// Each interpolation kind on its own: ends, derivatives, peak speed (kme/interpolation/<kind>.hpp).
#include <cmath>
#include <functional>
#include <random>

#include <gtest/gtest.h>

#include "kme/interpolation/playhead.hpp"

namespace kme::kernel {
namespace {

using Fn = std::function<double(double)>;

// central differences of f over [0, 1]
double numeric_rate(const Fn& f, double r) {
  const double h = 1e-6;
  const double lo = r - h < 0 ? 0 : r - h, hi = r + h > 1 ? 1 : r + h;
  return (f(hi) - f(lo)) / (hi - lo);
}

// the largest |f'| on a fine grid
double sampled_peak(const Fn& rate) {
  double peak = 0;
  for (int i = 0; i <= 20000; ++i) peak = std::max(peak, std::fabs(rate(i / 20000.0)));
  return peak;
}

struct ShapeCase {
  const char* name;
  double (*value)(double, double, double);
  double (*rate)(double, double, double);
  double (*rate2)(double, double, double);
  double peak_factor;
};

class Shapes : public ::testing::TestWithParam<ShapeCase> {};

TEST_P(Shapes, EndsDerivativesAndPeakSpeed) {
  const auto& k = GetParam();
  const double a = -0.4, b = 1.1;
  EXPECT_EQ(k.value(a, b, 0.0), a);
  EXPECT_NEAR(k.value(a, b, 1.0), b, 1e-15);
  for (double r : {0.05, 0.3, 0.5, 0.77, 0.95}) {
    EXPECT_NEAR(k.rate(a, b, r), numeric_rate([&](double x) { return k.value(a, b, x); }, r), 1e-6) << k.name << " r=" << r;
    EXPECT_NEAR(k.rate2(a, b, r), numeric_rate([&](double x) { return k.rate(a, b, x); }, r), 1e-5) << k.name;
  }
  // the peak speed is peak_factor x the mean, and it is never exceeded
  const double peak = sampled_peak([&](double r) { return k.rate(a, b, r); });
  EXPECT_NEAR(peak, k.peak_factor * (b - a), 1e-9) << k.name;
  EXPECT_LE(peak, k.peak_factor * (b - a) * (1 + 1e-12)) << k.name;
  // monotone between the keyframes: never beyond them
  for (int i = 0; i <= 1000; ++i) {
    const double v = k.value(a, b, i / 1000.0);
    EXPECT_GE(v, a - 1e-15);
    EXPECT_LE(v, b + 1e-15);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Kinds, Shapes,
    ::testing::Values(ShapeCase{"linear", Linear::value, Linear::rate, Linear::rate2, 1.0},
                      ShapeCase{"cubic", Cubic::value, Cubic::rate, Cubic::rate2, 1.5},
                      ShapeCase{"minimum_jerk", MinimumJerk::value, MinimumJerk::rate, MinimumJerk::rate2, 1.875},
                      ShapeCase{"sine", Sine::value, Sine::rate, Sine::rate2, 3.14159265358979323846 / 2}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(Shapes, EaseKindsStartAndEndAtRest) {
  for (auto rate : {Cubic::rate, MinimumJerk::rate, Sine::rate}) {
    EXPECT_NEAR(rate(0, 1, 0.0), 0.0, 1e-15);
    EXPECT_NEAR(rate(0, 1, 1.0), 0.0, 1e-15);
  }
  EXPECT_EQ(MinimumJerk::rate2(0, 1, 0.0), 0.0);  // and minimum jerk without acceleration
  EXPECT_EQ(MinimumJerk::rate2(0, 1, 1.0), 0.0);
}

TEST(Spline, HermiteEndsAndDerivatives) {
  const double a = 0.2, b = -0.5, ma = 0.3, mb = -1.2, T = 0.8;
  EXPECT_EQ(Spline::value(a, b, ma, mb, T, 0.0), a);
  EXPECT_NEAR(Spline::value(a, b, ma, mb, T, 1.0), b, 1e-15);
  EXPECT_NEAR(Spline::rate(a, b, ma, mb, T, 0.0), ma * T, 1e-15);  // d/dr = velocity x T
  EXPECT_NEAR(Spline::rate(a, b, ma, mb, T, 1.0), mb * T, 1e-15);
  for (double r : {0.1, 0.5, 0.9}) {
    EXPECT_NEAR(Spline::rate(a, b, ma, mb, T, r), numeric_rate([&](double x) { return Spline::value(a, b, ma, mb, T, x); }, r), 1e-6);
    EXPECT_NEAR(Spline::rate2(a, b, ma, mb, T, r), numeric_rate([&](double x) { return Spline::rate(a, b, ma, mb, T, x); }, r), 1e-5);
  }
}

TEST(Spline, SteffenTangentsAreMonotoneAndAtRestWhereTheMotionTurns) {
  EXPECT_EQ(Spline::tangent(0, 1, 0, 1, 1), 0.0);     // a peak
  EXPECT_EQ(Spline::tangent(0, 1, 1, 1, 1), 0.0);     // then a hold
  EXPECT_EQ(Spline::tangent(0, 1, 2, 0, 1), 0.0);     // a segment of no duration
  EXPECT_DOUBLE_EQ(Spline::tangent(0, 1, 2, 1, 1), 1.0);  // even steps: the secant
  EXPECT_LT(Spline::tangent(2, 1, 0, 1, 1), 0.0);
  // |m| <= 2 min(|s1|, |s2|), and the segment never overshoots its keyframes nor exceeds 2x its secant
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> y(-1.5, 1.5), h(0.05, 2.0);
  for (int i = 0; i < 2000; ++i) {
    const double y0 = y(rng), y1 = y(rng), y2 = y(rng), y3 = y(rng);
    const double h0 = h(rng), h1 = h(rng), h2 = h(rng);
    const double m1 = Spline::tangent(y0, y1, y2, h0, h1), m2 = Spline::tangent(y1, y2, y3, h1, h2);
    const double s0 = (y1 - y0) / h0, s1 = (y2 - y1) / h1;
    EXPECT_LE(std::fabs(m1), 2 * std::min(std::fabs(s0), std::fabs(s1)) * (1 + 1e-12));
    const double lo = std::min(y1, y2), hi = std::max(y1, y2);
    double peak = 0;
    for (int k = 0; k <= 400; ++k) {
      const double r = k / 400.0;
      const double v = Spline::value(y1, y2, m1, m2, h1, r);
      EXPECT_GE(v, lo - 1e-12);
      EXPECT_LE(v, hi + 1e-12);
      peak = std::max(peak, std::fabs(Spline::rate(y1, y2, m1, m2, h1, r)));
    }
    EXPECT_LE(peak, Spline::peak_factor * std::fabs(y2 - y1) * (1 + 1e-12));
  }
}

// Choregraphe's key [angle, [3, dt_in, da_in], [3, dt_out, da_out]], by the textbook formula
double bezier_reference(double a, double b, double T, double out_dt, double out_dv, double in_dt, double in_dv, double t) {
  // solve x(u) = t by bisection on the (monotone) time curve
  const double x1 = out_dt, x2 = T + in_dt;
  auto x = [&](double u) { return 3 * (1 - u) * (1 - u) * u * x1 + 3 * (1 - u) * u * u * x2 + u * u * u * T; };
  double lo = 0, hi = 1;
  for (int i = 0; i < 200; ++i) (x(0.5 * (lo + hi)) < t ? lo : hi) = 0.5 * (lo + hi);
  const double u = 0.5 * (lo + hi);
  const double y1 = a + out_dv, y2 = b + in_dv;
  return (1 - u) * (1 - u) * (1 - u) * a + 3 * (1 - u) * (1 - u) * u * y1 + 3 * (1 - u) * u * u * y2 + u * u * u * b;
}

TEST(Bezier, HoldsChoregraphesKeysExactly) {
  const double T = 1.2, a = 0.3, b = -0.6;
  struct Key { double out_dt, out_dv, in_dt, in_dv; };
  for (Key k : {Key{0.4, 0.0, -0.4, 0.0}, Key{0.4, 0.25, -0.4, -0.1}, Key{0.1, 0.3, -0.55, 0.2}, Key{0.0, 0.0, -0.4, 0.4}}) {
    double h[Bezier::size];
    Bezier::normalize(T, k.out_dt, k.out_dv, k.in_dt, k.in_dv, h);
    for (double t : {0.0, 0.05, 0.3, 0.6, 0.9, 1.15, 1.2}) {
      EXPECT_NEAR(Bezier::value(a, b, h, t / T), bezier_reference(a, b, T, k.out_dt, k.out_dv, k.in_dt, k.in_dv, t), 1e-12)
          << "t=" << t;
    }
  }
}

TEST(Bezier, DefaultHandlesAreTheCubicEase) {
  double h[Bezier::size];
  Bezier::normalize(2.0, std::nan(""), 0, std::nan(""), 0, h);
  for (double r : {0.0, 0.1, 0.25, 0.5, 0.8, 1.0}) EXPECT_NEAR(Bezier::value(-1, 2, h, r), Cubic::value(-1, 2, r), 1e-14);
}

TEST(Bezier, HandlesAreShortenedForPlaybackAndOfNoDurationChangeNoValue) {
  double h[Bezier::size];
  Bezier::normalize(1.0, 0.9, 0.5, -0.8, 0.5, h);  // longer than half the segment
  EXPECT_EQ(h[0], 0.5);
  EXPECT_EQ(h[1], 0.5);
  Bezier::normalize(1.0, 0.0, 0.5, 0.0, 0.5, h);  // no duration: a vertical tangent otherwise
  EXPECT_EQ(h[2], 0.0);
  EXPECT_EQ(h[3], 0.0);
  Bezier::normalize(1.0, -0.2, 0.5, 0.3, 0.5, h);  // on the wrong side of its key
  EXPECT_EQ(h[0], 0.0);
  EXPECT_EQ(h[1], 1.0);
}

TEST(Bezier, SolvesTheTimeCurveAndItsPeakSpeedIsExact) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> frac(-0.1, 0.7), dv(-1.0, 1.0), y(-1.0, 1.0);
  for (int i = 0; i < 500; ++i) {
    double h[Bezier::size];
    Bezier::normalize(1.0, frac(rng), dv(rng), -frac(rng), dv(rng), h);
    const double a = y(rng), b = y(rng);
    for (int k = 0; k <= 50; ++k) {
      const double r = k / 50.0;
      EXPECT_NEAR(Bezier::x_at(h[0], h[1], Bezier::solve(h[0], h[1], r)), r, 1e-12);
    }
    for (double r : {0.1, 0.4, 0.6, 0.9})
      EXPECT_NEAR(Bezier::rate(a, b, h, r), numeric_rate([&](double x) { return Bezier::value(a, b, h, x); }, r),
                  1e-4 * (1 + std::fabs(Bezier::rate(a, b, h, r))));
    const double sampled = sampled_peak([&](double r) { return Bezier::rate(a, b, h, r); });
    const double exact = Bezier::peak_rate(a, b, h);
    EXPECT_GE(exact * (1 + 1e-9), sampled) << "peak_rate must bound every speed on the segment";
    EXPECT_NEAR(exact, sampled, 1e-3 * (1 + exact)) << "and be the peak, not a loose bound";
  }
}

TEST(Bezier, SecondDerivative) {
  double h[Bezier::size];
  Bezier::normalize(1.0, 0.2, 0.4, -0.3, -0.2, h);
  for (double r : {0.2, 0.5, 0.8})
    EXPECT_NEAR(Bezier::rate2(0.1, 0.9, h, r), numeric_rate([&](double x) { return Bezier::rate(0.1, 0.9, h, x); }, r), 1e-4);
}

}  // namespace
}  // namespace kme::kernel
