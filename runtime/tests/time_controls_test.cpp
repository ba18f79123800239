// Simulated time's controls on the ideal backend: pausing stops the loop's clock, plans and ramps
// while commands are still taken; the time factor sets the pace at run time.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "test_support.hpp"

namespace kme::server::test {
namespace {

TEST(TimeControls, PauseFreezesClockPlanAndRampsAndResumeGoesOn) {
  Rig rig("nao-rc", "ideal", Rig::fast(), /*lockstep=*/true);
  ASSERT_TRUE(rig.started);
  ASSERT_TRUE(rig.loop->supports_sim_time());
  const std::size_t n = rig.robot.size();
  const int hy = rig.joint("HeadYaw");
  rig.loop->go_to(only(n, {{hy, 1.0}}), 1.0);
  rig.run(30);
  ASSERT_TRUE(rig.loop->set_paused(true));
  rig.run(1);  // the cycle the loop had begun (lock-step: it waits in read) ends unpaused
  const Snapshot a = rig.loop->snapshot();
  ASSERT_FALSE(a.paused);
  ASSERT_TRUE(a.moving);
  ASSERT_GT(a.position[hy], 0.05);
  ASSERT_LT(a.position[hy], 0.95);

  rig.loop->set_stiffness(-1, 0.5);  // taken, but the ramp stands still
  rig.run(50);
  Snapshot b = rig.loop->snapshot();
  EXPECT_TRUE(b.paused);
  EXPECT_EQ(b.cycle, a.cycle + 50);  // the loop cycles on
  EXPECT_NEAR(b.time, a.time + 0.01, 1e-9);  // measured at the time a's cycle advanced to
  EXPECT_TRUE(b.moving);
  const double held = b.position[hy];
  EXPECT_NEAR(held, a.position[hy], 0.05);
  for (double s : b.stiffness) EXPECT_DOUBLE_EQ(s, 1.0);
  rig.run(50);
  b = rig.loop->snapshot();
  EXPECT_DOUBLE_EQ(b.position[hy], held);
  EXPECT_DOUBLE_EQ(b.target[hy], held);

  ASSERT_TRUE(rig.loop->set_paused(false));
  rig.run(120);
  const Snapshot c = rig.loop->snapshot();
  EXPECT_FALSE(c.paused);
  EXPECT_FALSE(c.moving);
  EXPECT_NEAR(c.position[hy], 1.0, 1e-9);
  for (double s : c.stiffness) EXPECT_NEAR(s, 0.5, 1e-9);
  // the first of the 120 had begun paused, and a time is when its cycle measured
  EXPECT_NEAR(c.time, b.time + 1.18, 1e-9);
}

TEST(TimeControls, ACommandWhilePausedStartsOnResume) {
  Rig rig("nao-rc", "ideal", Rig::fast(), /*lockstep=*/true);
  ASSERT_TRUE(rig.started);
  const std::size_t n = rig.robot.size();
  const int hy = rig.joint("HeadYaw");
  const double start = rig.loop->snapshot().position[hy];
  rig.loop->set_paused(true);
  rig.run(2);
  rig.loop->go_to(only(n, {{hy, 0.5}}), 0.5);
  rig.run(40);
  EXPECT_DOUBLE_EQ(rig.loop->snapshot().position[hy], start);
  rig.loop->set_paused(false);
  rig.run(60);
  EXPECT_NEAR(rig.loop->snapshot().position[hy], 0.5, 1e-9);
}

TEST(TimeControls, AStartingTimeFactorOutsideItsRangeIsRefused) {
  for (double bad : {1e-11, 1e-12, 5e-4, 101.0, -1.0}) {
    LoopOptions o;
    o.time_factor = bad;
    std::string error;
    ControlLoop loop(bundled_robot("nao-rc"), make_hardware("ideal", &error), o);
    EXPECT_FALSE(loop.start(&error)) << bad;
    EXPECT_NE(error.find("the time factor must be 0 (as fast as possible) or 0.001 .. 100"), std::string::npos) << error;
  }
}

TEST(TimeControls, TheTimeFactorSetsThePaceAtRunTime) {
  LoopOptions o;
  o.time_factor = 1.0;
  Rig rig("nao-rc", "ideal", o);
  ASSERT_TRUE(rig.started);
  // out of range: refused, nothing changes
  // (below a thousandth the period overflowed: the chrono cast at 1e-12, a 31-year sleep at 1e-11)
  for (double bad : {0.0, -1.0, 101.0, std::nan(""), double(INFINITY), 1e-11, 1e-12, 9e-4})
    EXPECT_FALSE(rig.loop->set_time_factor(bad)) << bad;
  rig.loop->wait_cycles(2);
  EXPECT_EQ(rig.loop->snapshot().time_factor, 1.0);

  using clock = std::chrono::steady_clock;
  auto ratio = [&](double wall_s) {  // simulated seconds per wall second over wall_s
    const Snapshot s0 = rig.loop->snapshot();
    const auto t0 = clock::now();
    std::this_thread::sleep_for(std::chrono::duration<double>(wall_s));
    const Snapshot s1 = rig.loop->snapshot();
    const double wall = std::chrono::duration<double>(clock::now() - t0).count();
    return (s1.time - s0.time) / wall;
  };
  // slow motion: never faster than a quarter of real time (one period of slack for the edges)
  ASSERT_TRUE(rig.loop->set_time_factor(0.25));
  rig.loop->wait_cycles(2);
  EXPECT_EQ(rig.loop->snapshot().time_factor, 0.25);
  const double slow = ratio(0.8);
  EXPECT_LE(slow, 0.25 + 0.02 / 0.8);
  EXPECT_GT(slow, 0.1);  // a loaded machine makes cycles late, never early
  // four times faster than real time
  ASSERT_TRUE(rig.loop->set_time_factor(4));
  rig.loop->wait_cycles(2);
  const double fast = ratio(0.5);
  EXPECT_LE(fast, 4 + 0.02 / 0.5);
  EXPECT_GT(fast, 1.0);
}

TEST(TimeControls, ALoopPacedByItsHardwareCanPauseButNotChangeItsPace) {
  Rig rig("nao-rc", "ideal", Rig::fast(), /*lockstep=*/true);
  ASSERT_TRUE(rig.started);
  EXPECT_FALSE(rig.loop->set_time_factor(0.5));
  EXPECT_TRUE(rig.loop->set_paused(true));
}

}  // namespace
}  // namespace kme::server::test
