// The simulator's controls through the control loop: lying the robot face up or face down (to
// design a stand-up), counting falls (a lying robot laid down on request is none), pausing the
// physics.
#include <gtest/gtest.h>

#include <cmath>

#include "test_support.hpp"

namespace kme::server::test {
namespace {

using Placement = SimulatorControls::Placement;

double sensor(const ControlLoop& loop, const Snapshot& s, const std::string& name) {
  const auto& names = loop.sensor_names();
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return s.sensors.at(i);
  ADD_FAILURE() << "no sensor " << name;
  return std::nan("");
}

TEST(SimControls, LaysTheRobotFaceUpAndFaceDownWithoutCountingAFall) {
  Rig rig("nao-rc", "sim", Rig::fast(), /*lockstep=*/true);
  ASSERT_TRUE(rig.started);
  const std::size_t n = rig.robot.size();
  const int hy = rig.joint("HeadYaw");
  rig.run(5);
  const Snapshot s0 = rig.loop->snapshot();
  ASSERT_FALSE(s0.fallen);
  const auto id = rig.loop->go_to(only(n, {{hy, 1.0}}), 10.0);
  rig.run(5);
  ASSERT_TRUE(rig.loop->snapshot().moving);
  double pitch[2] = {0, 0};
  int k = 0;
  for (Placement how : {Placement::face_up, Placement::face_down}) {
    ASSERT_TRUE(rig.loop->reset_sim(how));
    rig.run(3);
    Snapshot s = rig.loop->snapshot();
    EXPECT_FALSE(s.moving);  // what ran is over
    EXPECT_TRUE(s.fallen);
    EXPECT_EQ(s.fall_count, 0u);  // lying down on request is no fall
    EXPECT_LT(sensor(*rig.loop, s, "sim.torso_height"), 0.15);
    for (std::size_t j = 0; j < n; ++j) EXPECT_NEAR(s.target[j], s.position[j], 0.02) << rig.robot.joints[j].name;
    rig.run(150);  // lies still, stiff, in the pose it was given
    s = rig.loop->snapshot();
    EXPECT_TRUE(s.fallen);
    EXPECT_EQ(s.fall_count, 0u);
    EXPECT_LT(sensor(*rig.loop, s, "sim.torso_height"), 0.15);
    pitch[k++] = sensor(*rig.loop, s, "angle.y");
  }
  // on its back and on its front: pitched about 90 degrees one way and the other
  EXPECT_GT(std::fabs(pitch[0]), 1.2);
  EXPECT_GT(std::fabs(pitch[1]), 1.2);
  EXPECT_LT(pitch[0] * pitch[1], 0);
  const Snapshot s = rig.loop->snapshot();
  bool stopped = false;
  for (const auto& e : s.ends) stopped = stopped || (e.plan_id == id && e.how == PlanEnd::stopped);
  EXPECT_TRUE(stopped);
  // and stands again
  rig.loop->reset_sim(Placement::standing);
  rig.run(3);
  EXPECT_FALSE(rig.loop->snapshot().fallen);
}

TEST(SimControls, EveryFallIsCountedOnce) {
  Rig rig("nao-rc", "sim", Rig::fast(), /*lockstep=*/true);
  ASSERT_TRUE(rig.started);
  for (std::uint64_t fall = 1; fall <= 2; ++fall) {
    rig.loop->set_stiffness(-1, 0.0);
    rig.run(250);
    Snapshot s = rig.loop->snapshot();
    ASSERT_TRUE(s.fallen) << "height " << sensor(*rig.loop, s, "sim.torso_height");
    EXPECT_EQ(s.fall_count, fall);
    rig.run(50);  // lying on: still one fall
    EXPECT_EQ(rig.loop->snapshot().fall_count, fall);
    rig.loop->set_stiffness(-1, 1.0);
    rig.loop->reset_sim();
    rig.run(60);
    s = rig.loop->snapshot();
    EXPECT_FALSE(s.fallen);
    EXPECT_EQ(s.fall_count, fall);
  }
}

TEST(SimControls, PausedPhysicsStandsStillEvenForALimpRobot) {
  Rig rig("nao-rc", "sim", Rig::fast(), /*lockstep=*/true);
  ASSERT_TRUE(rig.started);
  rig.loop->set_stiffness(-1, 0.0);
  rig.run(60);  // limp (ramped in 0.5 s), starting to sag
  const Snapshot a = rig.loop->snapshot();
  ASSERT_TRUE(rig.loop->set_paused(true));
  rig.run(2);
  const Snapshot b = rig.loop->snapshot();
  rig.run(200);  // 2 s of cycles: gravity would have laid it down
  const Snapshot c = rig.loop->snapshot();
  EXPECT_TRUE(c.paused);
  EXPECT_FALSE(c.fallen);
  EXPECT_EQ(c.time, b.time);
  EXPECT_EQ(sensor(*rig.loop, c, "sim.torso_height"), sensor(*rig.loop, b, "sim.torso_height"));
  for (std::size_t j = 0; j < rig.robot.size(); ++j) EXPECT_EQ(c.position[j], b.position[j]);
  EXPECT_LE(b.time - a.time, 0.02 + 1e-9);
  rig.loop->set_paused(false);
  rig.run(250);
  EXPECT_TRUE(rig.loop->snapshot().fallen);
  EXPECT_EQ(rig.loop->snapshot().fall_count, 1u);
}

}  // namespace
}  // namespace kme::server::test
