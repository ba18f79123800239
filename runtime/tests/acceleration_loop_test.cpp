// The loop's acceleration limits (kme/interpolation/follower.hpp, applied in runtime/src/
// loop_thread.cpp): a reversed slider, a description's limit, a hold mid-motion.
#include <gtest/gtest.h>

#include <cmath>

#include "test_support.hpp"

namespace kme::server::test {
namespace {

constexpr double kPeriod = 0.01;

double peak_acceleration(const Rig& rig, int j) { return rig.rec->max_step_change[j] / (kPeriod * kPeriod); }

TEST(AccelerationLoop, AReversedSetBrakesAndTurnsWithinTheLimit) {
  Rig rig("nao-rc", "ideal", Rig::fast(), /*lockstep=*/true);
  const std::size_t n = rig.robot.size();
  const int hy = rig.joint("HeadYaw");
  rig.loop->go_to(only(n, {{hy, -2.0}}), 0.0);
  rig.run(300);
  rig.loop->set_target(only(n, {{hy, 2.0}}));
  rig.run(20);  // at full speed by now, half way
  const Snapshot moving = rig.loop->snapshot();
  ASSERT_GT(moving.target[hy], -1.5);
  ASSERT_LT(moving.target[hy], 1.0);
  rig.loop->set_target(only(n, {{hy, -2.0}}));  // the slider turned back
  rig.run(300);
  const Snapshot s = rig.loop->snapshot();
  EXPECT_DOUBLE_EQ(s.target[hy], -2.0);
  EXPECT_LE(peak_acceleration(rig, hy), LoopOptions{}.default_max_acceleration * (1 + 1e-6));
  EXPECT_LE(rig.rec->max_step[hy], vmax(rig.robot, hy) * kPeriod * (1 + 1e-9));
  EXPECT_EQ(rig.rec->outside_limits[hy], 0u);
  // without the limit the target had gone from +v to -v within one cycle: here it took many
  std::size_t turning = 0;
  for (std::size_t c = 2; c < rig.rec->cycles(); ++c) {
    const double before = rig.rec->target(c - 1, hy) - rig.rec->target(c - 2, hy);
    const double now = rig.rec->target(c, hy) - rig.rec->target(c - 1, hy);
    if (before > 1e-12 && now < -1e-12) ++turning;
    EXPECT_FALSE(before > 0.5 * vmax(rig.robot, hy) * kPeriod && now < 0) << "cycle " << c;
  }
  EXPECT_EQ(turning, 1u);
}

TEST(AccelerationLoop, TheDescriptionsLimitWinsOverTheDefault) {
  RobotDescription robot = bundled_robot("nao-rc");
  const int hy = robot.index_of("HeadYaw");
  robot.joints[static_cast<std::size_t>(hy)].max_acceleration = 20.0;
  LoopOptions o = Rig::fast();
  o.default_max_acceleration = 1000.0;
  Rig rig(robot, "ideal", o, /*lockstep=*/true);
  const std::size_t n = rig.robot.size();
  const int hp = rig.joint("HeadPitch");
  rig.loop->go_to(only(n, {{hy, 1.0}, {hp, 0.4}}), 0.0);
  rig.run(300);
  const Snapshot s = rig.loop->snapshot();
  EXPECT_DOUBLE_EQ(s.target[hy], 1.0);
  EXPECT_DOUBLE_EQ(s.target[hp], 0.4);
  EXPECT_LE(peak_acceleration(rig, hy), 20.0 * (1 + 1e-6));
  EXPECT_GT(peak_acceleration(rig, hp), 100.0);  // the default of this loop: 1000
  EXPECT_LE(peak_acceleration(rig, hp), 1000.0 * (1 + 1e-6));
}

TEST(AccelerationLoop, AHoldMidMotionBrakesAtTheLimitAndStays) {
  LoopOptions o = Rig::fast();
  o.stop_time_s = 0.0;  // an immediate stop plan: only the acceleration limit brakes
  Rig rig("nao-rc", "ideal", o, /*lockstep=*/true);
  const std::size_t n = rig.robot.size();
  const int hy = rig.joint("HeadYaw");
  rig.loop->go_to(only(n, {{hy, -2.0}}), 0.0);
  rig.run(300);
  rig.loop->go_to(only(n, {{hy, 2.0}}), 0.0);
  rig.run(20);  // at full speed
  rig.loop->hold();
  rig.run(100);
  const double held = rig.loop->snapshot().target[hy];
  rig.run(20);
  EXPECT_EQ(rig.loop->snapshot().target[hy], held);
  EXPECT_LT(held, 0.0);
  EXPECT_LE(peak_acceleration(rig, hy), LoopOptions{}.default_max_acceleration * (1 + 1e-6));
}

TEST(AccelerationLoop, ANonPositiveDefaultIsRefused) {
  LoopOptions o = Rig::fast();
  o.default_max_acceleration = 0;
  ControlLoop loop(bundled_robot("nao-rc"), make_hardware("ideal", nullptr), o);
  std::string error;
  EXPECT_FALSE(loop.start(&error));
  EXPECT_NE(error.find("acceleration"), std::string::npos) << error;
}

}  // namespace
}  // namespace kme::server::test
