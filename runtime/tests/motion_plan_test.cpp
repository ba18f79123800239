// MotionPlan on its own: beginning from the commanded pose, clamping, stretching, sampling, stopping.
#include "motion_plan.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>

#include "kme/interpolation/linear.hpp"

namespace kme::server::detail {
namespace {

JointLimits limits3() {
  JointLimits l;
  l.min = {-1, -1, -1};
  l.max = {1, 1, 1};
  l.vmax = {1, 2, 4};
  l.rest = {0, 0, 0};
  l.follows = {-1, -1, -1};
  l.follow_sign = {1, 1, 1};
  return l;
}

Motion poses(std::vector<std::pair<PoseValues, double>> list) {
  Motion m;
  for (auto& [values, time] : list) {
    Pose p;
    p.values = values;
    p.time = time;
    m.poses.push_back(p);
  }
  return m;
}

std::unique_ptr<MotionPlan> plan_of(const Motion& m, const JointLimits& l, std::size_t first = 0) {
  PrepareOptions o;
  o.first = first;
  return MotionPlan::move(7, PreparedMotion(m, l, o), true);
}

TEST(MotionPlan, UnsetJointsHoldTheValueReachedAndTargetsAreClamped) {
  const auto l = limits3();
  auto plan = plan_of(poses({{{0.5, std::nullopt, std::nullopt}, 1.0},
                             {{std::nullopt, 5.0, std::nullopt}, 1.0},  // beyond the limit
                             {{std::nan(""), std::nullopt}, 1.0}}),      // NaN = unset; short pose
                      l);
  const std::vector<double> start = {0.0, 0.25, -3.0}, still(3, 0.0);  // -3 is clamped too
  plan->begin(start, still, l);
  EXPECT_DOUBLE_EQ(plan->duration(), 3.0);
  std::vector<double> out(3);
  plan->sample(0.0, out);
  EXPECT_EQ(out[2], -1.0);
  plan->sample(1.0, out);
  EXPECT_EQ(out[0], 0.5);
  EXPECT_EQ(out[1], 0.25);
  plan->sample(2.0, out);
  EXPECT_EQ(out[1], 1.0);
  EXPECT_TRUE(plan->sample(3.0, out));
  EXPECT_EQ(out[0], 0.5);
  EXPECT_EQ(out[1], 1.0);
  EXPECT_EQ(out[2], -1.0);
}

TEST(MotionPlan, SegmentsAreStretchedToTheSlowestJoint) {
  const auto l = limits3();
  auto plan = plan_of(poses({{{0, 0, 0}, 0}, {{0, 0, 0}, 0}, {{0, 0, 0}, 0}, {{0, 0, 0}, 0},
                             {{1.0, 1.0, 1.0}, 0.1},                      // joint 0 needs 1 s at 1 rad/s
                             {{std::nullopt, -1.0, std::nullopt}, 0.0}}),  // 2 rad at 2 rad/s
                      l, 4);
  plan->begin(std::vector<double>{0, 0, 0}, std::vector<double>(3, 0.0), l);
  EXPECT_DOUBLE_EQ(plan->duration(), 2.0);
  std::vector<double> out(3);
  EXPECT_FALSE(plan->sample(0.5, out));
  EXPECT_EQ(plan->pose_index(), 4);
  EXPECT_DOUBLE_EQ(out[0], kernel::Linear::value(0, 1, 0.5));
  EXPECT_FALSE(plan->sample(1.25, out));
  EXPECT_EQ(plan->pose_index(), 5);
  EXPECT_DOUBLE_EQ(out[1], kernel::Linear::value(1, -1, 0.25));
  EXPECT_DOUBLE_EQ(out[0], 1.0);
  EXPECT_TRUE(plan->sample(2.0, out));
  EXPECT_EQ(out[1], -1.0);
  EXPECT_EQ(plan->pose_index(), 5);
}

TEST(MotionPlan, TheEstimateIsWhatBeginGivesFromThatPose) {
  const auto l = limits3();
  auto plan = plan_of(poses({{{0.5, std::nullopt, std::nullopt}, 0.0}}), l);
  EXPECT_DOUBLE_EQ(plan->estimate_duration(std::vector<double>{0, 0, 0}), 0.5);  // the caller's estimate
  plan->begin(std::vector<double>{-0.5, 0.1, 0.2}, std::vector<double>(3, 0.0), l);  // the loop's pick-up
  EXPECT_DOUBLE_EQ(plan->duration(), 1.0);
  std::vector<double> out(3);
  EXPECT_FALSE(plan->sample(0.5, out));
  EXPECT_DOUBLE_EQ(out[0], 0.0);
  EXPECT_DOUBLE_EQ(out[1], 0.1);
}

TEST(MotionPlan, StopDeceleratesToRestAndHolds) {
  const auto l = limits3();
  auto stop = MotionPlan::stop(3, 3, 0.2);
  EXPECT_EQ(stop->kind(), MotionPlan::Kind::stop);
  stop->begin(std::vector<double>{0.1, 0.2, 0.3}, std::vector<double>{1.0, 0.0, -9.0}, l);  // -9: over the limit
  EXPECT_DOUBLE_EQ(stop->duration(), 0.2);
  std::vector<double> out(3);
  EXPECT_FALSE(stop->sample(0.1, out));
  EXPECT_DOUBLE_EQ(out[0], 0.1 + 1.0 * (0.1 - 0.01 / 0.4));
  EXPECT_EQ(out[1], 0.2);
  EXPECT_TRUE(stop->sample(0.2, out));
  EXPECT_DOUBLE_EQ(out[0], 0.1 + 0.1);
  EXPECT_DOUBLE_EQ(out[2], 0.3 - 4.0 * 0.1);  // from at most its velocity limit
  EXPECT_TRUE(stop->sample(5.0, out));
  EXPECT_DOUBLE_EQ(out[0], 0.2);
  // at rest already: nothing to decelerate
  auto still = MotionPlan::stop(4, 3, 0.2);
  still->begin(std::vector<double>{0.1, 0.2, 0.3}, std::vector<double>(3, 0.0), l);
  EXPECT_EQ(still->duration(), 0.0);
  EXPECT_TRUE(still->sample(0.01, out));
  EXPECT_EQ(out[2], 0.3);
}

// the loop begins a plan when it picks it up: what that costs for the largest motion the protocol
// allows (10000 poses) on a 26-joint robot, of the slowest kind to begin (spline: tangents)
TEST(MotionPlan, BeginningTheLargestMotionIsCheap) {
  const std::size_t n = 26, count = 10000;
  JointLimits l;
  l.min.assign(n, -2);
  l.max.assign(n, 2);
  l.vmax.assign(n, 5);
  l.rest.assign(n, 0);
  Motion m;
  for (std::size_t s = 0; s < count; ++s) {
    Pose p;
    p.values.resize(n);
    p.time = 0.02;
    p.interpolation = Interpolation::spline;
    for (std::size_t j = 0; j < n; ++j)
      if ((s + j) % 3) p.values[j] = std::sin(0.01 * static_cast<double>(s * n + j));
    m.poses.push_back(p);
  }
  auto plan = plan_of(m, l);
  const std::vector<double> start(n, 0.0);
  const auto t0 = std::chrono::steady_clock::now();
  plan->begin(start, start, l);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  std::printf("begin 10000 poses x 26 joints: %.3f ms\n", ms);
  EXPECT_GT(plan->duration(), 0.02 * count - 1e-6);
  EXPECT_LT(ms, 50.0);  // tens of microseconds optimised; generous for sanitizer builds
}

}  // namespace
}  // namespace kme::server::detail
