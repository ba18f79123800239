// MotionPlan on its own: resolution from the commanded pose, clamping, stretching, sampling.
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
  return l;
}

TEST(MotionPlan, UnsetJointsHoldTheValueReachedAndTargetsAreClamped) {
  auto plan = MotionPlan::move(7, 3, 3, true, 0);
  plan->set_segment(0, {0.5, std::nullopt, std::nullopt}, 1.0);
  plan->set_segment(1, {std::nullopt, 5.0, std::nullopt}, 1.0);  // beyond the limit
  plan->set_segment(2, {std::nan(""), std::nullopt}, 1.0);        // NaN = unset; short pose
  const std::vector<double> start = {0.0, 0.25, -3.0};             // -3 is clamped too
  plan->resolve(start, limits3());
  EXPECT_EQ(plan->resolved(0)[2], -1.0);
  EXPECT_EQ(plan->resolved(1)[0], 0.5);
  EXPECT_EQ(plan->resolved(1)[1], 0.25);
  EXPECT_EQ(plan->resolved(2)[1], 1.0);
  EXPECT_EQ(plan->resolved(3)[0], 0.5);
  EXPECT_EQ(plan->resolved(3)[1], 1.0);
  EXPECT_EQ(plan->resolved(3)[2], -1.0);
  EXPECT_DOUBLE_EQ(plan->duration(), 3.0);
}

TEST(MotionPlan, SegmentsAreStretchedToTheSlowestJoint) {
  auto plan = MotionPlan::move(1, 3, 2, true, 4);
  plan->set_segment(0, {1.0, 1.0, 1.0}, 0.1);                     // joint 0 needs 1 s at 1 rad/s
  plan->set_segment(1, {std::nullopt, -1.0, std::nullopt}, 0.0);  // 2 rad at 2 rad/s
  plan->resolve(std::vector<double>{0, 0, 0}, limits3());
  EXPECT_DOUBLE_EQ(plan->segment_duration(0), 1.0);
  EXPECT_DOUBLE_EQ(plan->segment_start(1), 1.0);
  EXPECT_DOUBLE_EQ(plan->segment_duration(1), 1.0);
  std::vector<double> out(3);
  EXPECT_FALSE(plan->sample(0.5, out));
  EXPECT_EQ(plan->pose_index(), 4);
  EXPECT_DOUBLE_EQ(out[0], kme::lerp_joint(0, 1, 0.5, 0, 1.0));
  EXPECT_FALSE(plan->sample(1.25, out));
  EXPECT_EQ(plan->pose_index(), 5);
  EXPECT_DOUBLE_EQ(out[1], kme::lerp_joint(1, -1, 1.25, 1.0, 1.0));
  EXPECT_DOUBLE_EQ(out[0], 1.0);
  EXPECT_TRUE(plan->sample(2.0, out));
  EXPECT_EQ(out[1], -1.0);
  EXPECT_EQ(plan->pose_index(), 5);
}

TEST(MotionPlan, ResolvingAgainStartsOver) {
  auto plan = MotionPlan::move(1, 3, 1, false, 0);
  plan->set_segment(0, {0.5, std::nullopt, std::nullopt}, 0.0);
  plan->resolve(std::vector<double>{0, 0, 0}, limits3());  // the caller's estimate
  std::vector<double> out(3);
  EXPECT_TRUE(plan->sample(1.0, out));
  plan->resolve(std::vector<double>{-0.5, 0.1, 0.2}, limits3());  // the loop's pick-up
  EXPECT_DOUBLE_EQ(plan->duration(), 1.0);
  EXPECT_FALSE(plan->sample(0.5, out));
  EXPECT_DOUBLE_EQ(out[0], 0.0);
  EXPECT_DOUBLE_EQ(out[1], 0.1);
}

TEST(MotionPlan, HoldKeepsTheStart) {
  auto hold = MotionPlan::hold(3, 3);
  EXPECT_EQ(hold->kind(), MotionPlan::Kind::hold);
  hold->resolve(std::vector<double>{0.1, 0.2, 0.3}, limits3());
  std::vector<double> out(3);
  EXPECT_TRUE(hold->sample(0.01, out));
  EXPECT_EQ(out[2], 0.3);
  EXPECT_EQ(hold->duration(), 0.0);
}

// the loop resolves a plan when it picks it up: what that costs for the largest motion the
// protocol allows (10000 poses) on a 26-joint robot
TEST(MotionPlan, ResolvingTheLargestMotionIsCheap) {
  const std::size_t n = 26, poses = 10000;
  JointLimits l;
  l.min.assign(n, -2);
  l.max.assign(n, 2);
  l.vmax.assign(n, 5);
  auto plan = MotionPlan::move(1, n, poses, true, 0);
  for (std::size_t s = 0; s < poses; ++s) {
    PoseValues p(n);
    for (std::size_t j = 0; j < n; ++j)
      if ((s + j) % 3) p[j] = std::sin(0.01 * static_cast<double>(s * n + j));
    plan->set_segment(s, p, 0.02);
  }
  const std::vector<double> start(n, 0.0);
  const auto t0 = std::chrono::steady_clock::now();
  plan->resolve(start, l);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  std::printf("resolve 10000 poses x 26 joints: %.3f ms\n", ms);
  EXPECT_GT(plan->duration(), 0.02 * poses - 1e-6);
  EXPECT_LT(ms, 500.0);  // about 1 ms optimised; generous for sanitizer builds
}

}  // namespace
}  // namespace kme::server::detail
