// The follower (kme/interpolation/follower.hpp) on its own: references that jump, reverse, stop
// dead or run into a joint limit, and one that stays within the limits; and Trajectory::samples(),
// which applies it as kme-server does.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "kme/interpolation/follower.hpp"
#include "kme/interpolation/trajectory.hpp"
#include "test_util.hpp"

namespace kme {
namespace {

constexpr double dt = 0.01;

struct Trace {
  double min = 1e300, max = -1e300, max_accel = 0, max_speed = 0, max_error = 0;
  double x = 0, v = 0;
};

// follows reference(k) (k = 1, 2, ... cycles) from x0 at velocity v0 for `cycles` cycles
Trace run(double x0, double v0, const std::function<double(int)>& reference, const std::function<double(int)>& stop,
          const FollowLimits& l, int cycles) {
  Trace t;
  t.x = x0;
  t.v = v0;
  double before = x0;
  for (int k = 1; k <= cycles; ++k) {
    const double r = reference(k);
    const Followed f = follow(t.x, t.v, r, before, stop(k), l, dt);
    t.max_accel = std::max(t.max_accel, std::fabs(f.velocity - t.v) / dt);
    t.max_speed = std::max(t.max_speed, std::fabs(f.velocity));
    t.max_error = std::max(t.max_error, std::fabs(f.position - r));
    t.x = f.position;
    t.v = f.velocity;
    t.min = std::min(t.min, t.x);
    t.max = std::max(t.max, t.x);
    before = r;
  }
  return t;
}

const auto no_stop = [](int) { return std::nan(""); };
const FollowLimits nao{-2.0, 2.0, 5.0, 100.0};

TEST(AccelerationLimit, AReversedSliderDoesNotSwingWithinOneCycle) {
  // moving at +5 rad/s, the new target is behind: the reference turns at -4 rad/s at once
  const Trace t = run(0.0, 5.0, [](int k) { return std::max(-1.0, -4.0 * k * dt); }, [](int) { return -1.0; }, nao, 300);
  EXPECT_LE(t.max_accel, nao.amax * (1 + 1e-9));  // 9 rad/s in one cycle would be 900 rad/s²
  EXPECT_NEAR(t.max, 5.0 * 5.0 / (2 * nao.amax), 0.03);  // it brakes: v² / 2a further on, then turns
  EXPECT_NEAR(t.x, -1.0, 1e-12);
  EXPECT_GE(t.min, -1.0 - 1e-12);  // and arrives at the new target without passing it
  EXPECT_NEAR(t.v, 0.0, 1e-9);
}

TEST(AccelerationLimit, RoundingNeverPassesTheTarget) {
  // closing on a target at rest from below, for many targets: no command is above it, not even by
  // an ulp (0.99 + 0.01 is 1.0000000000000002; kme-server's recorder saw it as a step back)
  for (int k = 1; k <= 2000; ++k) {
    const double target = 0.001 * k;
    const Trace t = run(0.0, 0.0, [&](int c) { return std::min(target, 5.0 * c * dt); }, [&](int) { return target; }, nao, 400);
    ASSERT_LE(t.max, target) << "target " << target;
    ASSERT_EQ(t.x, target) << "target " << target;
  }
}

TEST(AccelerationLimit, AFastTransitionArrivesWithoutOvershoot) {
  // a slider target 1 rad away at full speed, stopping dead at the end of its linear segment
  const Trace t = run(0.0, 0.0, [](int k) { return std::min(1.0, 5.0 * k * dt); }, [](int) { return 1.0; }, nao, 200);
  EXPECT_LE(t.max_accel, nao.amax * (1 + 1e-9));
  EXPECT_LE(t.max, 1.0 + 1e-12);
  EXPECT_NEAR(t.x, 1.0, 1e-12);
  EXPECT_NEAR(t.v, 0.0, 1e-9);
}

TEST(AccelerationLimit, AReferenceThatStopsDeadIsNotPassedEvenWithoutAStopPoint) {
  const Trace t = run(0.0, 0.0, [](int k) { return std::min(1.0, 5.0 * k * dt); }, no_stop, nao, 200);
  EXPECT_LE(t.max_accel, nao.amax * (1 + 1e-9));
  EXPECT_LE(t.max, 1.0 + 1e-12);  // it never caught up at full speed, so it brakes in time
  EXPECT_NEAR(t.x, 1.0, 1e-12);
}

TEST(AccelerationLimit, TheJointLimitIsNeverPassedAndReachedAtRest) {
  const FollowLimits l{-2.0, 1.5, 5.0, 100.0};
  const Trace t = run(0.0, 0.0, [](int k) { return std::min(1.5, 5.0 * k * dt); }, no_stop, l, 200);
  EXPECT_LE(t.max, 1.5);
  EXPECT_LE(t.max_accel, l.amax * (1 + 1e-9));
  EXPECT_DOUBLE_EQ(t.x, 1.5);
  // already at full speed near the limit with a reference beyond it: brakes harder, still stops there
  const Trace late = run(1.4, 5.0, [](int) { return 1.5; }, no_stop, l, 100);
  EXPECT_LE(late.max, 1.5);
  EXPECT_DOUBLE_EQ(late.x, 1.5);
}

TEST(AccelerationLimit, AMotionWithinTheLimitsIsFollowedExactly) {
  // 0.5 sin(2t): at most 1 rad/s and 2 rad/s²
  const Trace t = run(0.0, 1.0, [](int k) { return 0.5 * std::sin(2.0 * k * dt); }, no_stop, nao, 1000);
  EXPECT_LT(t.max_error, 1e-12);
  // and a constant speed, caught up with
  const Trace c = run(0.0, 0.0, [](int k) { return 0.3 * k * dt; }, no_stop, nao, 300);
  EXPECT_LT(std::fabs(c.x - 0.3 * 300 * dt), 1e-9);
  EXPECT_NEAR(c.v, 0.3, 1e-9);
}

TEST(AccelerationLimit, SpeedStaysWithinTheVelocityLimit) {
  const Trace t = run(-2.0, 0.0, [](int) { return 2.0; }, no_stop, nao, 300);
  EXPECT_LE(t.max_speed, nao.vmax * (1 + 1e-12));
  EXPECT_LE(t.max_accel, nao.amax * (1 + 1e-9));
  EXPECT_NEAR(t.x, 2.0, 1e-12);
}

TEST(AccelerationLimit, FromTheBrakingSpeedTheGapIsClosedAtRest) {
  // moving at braking_speed(d) towards a point d ahead: it stops there, braking within the limit
  const FollowLimits wide{-100.0, 100.0, 1000.0, 100.0};
  for (double d : {0.001, 0.05, 0.3, 1.0, 7.0}) {
    const double v = braking_speed(d, wide.amax, dt);
    EXPECT_GT(v, 0.0);
    const Trace t = run(0.0, v, [d](int) { return d; }, [d](int) { return d; }, wide, 1000);
    EXPECT_LE(t.max, d * (1 + 1e-12)) << d;
    EXPECT_DOUBLE_EQ(t.x, d) << d;
    EXPECT_LE(t.max_accel, wide.amax * (1 + 1e-9)) << d;
    // any faster and it could not have stopped in time
    const Trace fast = run(0.0, v * 1.05 + wide.amax * dt, [d](int) { return d; }, [d](int) { return d; }, wide, 1000);
    EXPECT_GT(fast.max, d) << d;
  }
  EXPECT_LT(braking_speed(-0.3, 100.0, dt), 0.0);
  EXPECT_EQ(braking_speed(0.0, 100.0, dt), 0.0);
}

// a motion of HeadYaw only: `values` one after the other, each `seconds` after the previous one
Motion head_motion(const RobotDescription& robot, std::initializer_list<double> values, double seconds,
                   Interpolation kind = Interpolation::linear) {
  Motion m;
  m.joints = robot.joint_names();
  const int hy = robot.index_of("HeadYaw");
  for (double v : values) {
    Pose p;
    p.values.assign(robot.size(), std::nullopt);
    p.values[static_cast<std::size_t>(hy)] = v;
    p.time = seconds;
    p.interpolation = kind;
    m.poses.push_back(p);
  }
  return m;
}

TEST(FollowerSamples, ALinearMotionThatTurnsAtSpeedIsRoundedWithinTheLimitAndEndsAtItsLastPose) {
  const auto robot = test::bundled("nao-rc");
  const std::size_t n = robot.size(), hy = static_cast<std::size_t>(robot.index_of("HeadYaw"));
  // 1.5 rad in 0.3 s each way: 5 rad/s, turning at once at each pose
  std::vector<double> start(n, 0.0);
  const auto t = resolve(head_motion(robot, {1.5, 0.0, 1.5, 0.0}, 0.3), joint_limits(robot), {.start = &start, .approach_scale = 1.0});
  const Samples s = t.samples(100);
  const std::size_t rows = s.times.size();
  ASSERT_GT(rows, 3u);
  double peak = 0, highest = -1e9, lowest = 1e9;
  for (std::size_t i = 2; i < rows; ++i) {
    const double a = s.values[i * n + hy] - 2 * s.values[(i - 1) * n + hy] + s.values[(i - 2) * n + hy];
    peak = std::max(peak, std::fabs(a) / 1e-4);
    highest = std::max(highest, s.values[i * n + hy]);
    lowest = std::min(lowest, s.values[i * n + hy]);
  }
  EXPECT_LE(peak, default_max_acceleration * (1 + 1e-6));
  EXPECT_LE(highest, 1.5 + 1e-12);  // it turns before the pose, never beyond it
  EXPECT_GE(lowest, -1e-12);
  EXPECT_EQ(s.values[(rows - 1) * n + hy], 0.0);
  // the last row once the joints have arrived: a little after the plan's end, not before
  EXPECT_GE(s.times.back(), t.duration());
  EXPECT_LT(s.times.back(), t.duration() + 0.2);
}

TEST(FollowerSamples, AMotionWithinTheLimitsIsThePlanExactly) {
  const auto robot = test::bundled("nao-rc");
  const std::size_t n = robot.size();
  // minimum-jerk, 0.5 rad in 1 s: at most 5.8 rad/s² (10 / sqrt(3) x 0.5)
  const auto t = resolve(head_motion(robot, {0.5, -0.5, 0.0}, 1.0, Interpolation::minimum_jerk), joint_limits(robot));
  const Samples s = t.samples(100);
  std::vector<double> plan(n);
  for (std::size_t i = 0; i < s.times.size(); ++i) {
    t.value(s.times[i], plan);
    for (std::size_t j = 0; j < n; ++j) ASSERT_EQ(s.values[i * n + j], plan[j]) << "t=" << s.times[i] << " joint " << j;
  }
  EXPECT_EQ(s.times.size(), static_cast<std::size_t>(std::ceil(t.duration() / 0.01 - 1e-9)) + 1);
}

TEST(FollowerSamples, TheDescriptionsAccelerationAndTheDefaultAreTheLimits) {
  auto robot = test::bundled("nao-rc");
  const std::size_t hy = static_cast<std::size_t>(robot.index_of("HeadYaw"));
  robot.joints[hy].max_acceleration = 7.0;
  const auto l = joint_limits(robot, 1.0, 300.0);
  EXPECT_EQ(l.amax[hy], 7.0);
  EXPECT_EQ(l.amax[hy + 1], 300.0);
  EXPECT_EQ(joint_limits(robot).amax[hy + 1], default_max_acceleration);
  EXPECT_EQ(joint_limits(robot, 1.0, -1.0).amax[hy + 1], default_max_acceleration);  // not a limit
}

}  // namespace
}  // namespace kme
