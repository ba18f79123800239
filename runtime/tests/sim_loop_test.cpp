// The control loop on the MuJoCo backend with the bundled Nao robots: standing, collapsing,
// sensors, standing up again after a reset, a person's hand moving a limp arm, configuration errors,
// cycle cost.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>

#include "test_support.hpp"

namespace kme::server::test {
namespace {

double sensor(const ControlLoop& loop, const Snapshot& s, const std::string& name) {
  const auto& names = loop.sensor_names();
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return s.sensors.at(i);
  ADD_FAILURE() << "no sensor " << name;
  return std::nan("");
}

TEST(SimLoop, SensorsAreNamedInTheDocumentedOrder) {
  Rig rig("nao-rc", "sim");
  ASSERT_TRUE(rig.started);
  const std::vector<std::string> expected = {
      "accel.x",  "accel.y",  "accel.z",  "gyro.x",   "gyro.y",   "gyro.z",           "angle.x",
      "angle.y",  "fsr.l.fl", "fsr.l.fr", "fsr.l.rl", "fsr.l.rr", "fsr.r.fl",         "fsr.r.fr",
      "fsr.r.rl", "fsr.r.rr", "sim.torso_height",     "sim.fallen"};
  EXPECT_EQ(rig.loop->sensor_names(), expected);
  EXPECT_TRUE(rig.loop->supports_hand());
  rig.loop->wait_cycles(50);
  const Snapshot s = rig.loop->snapshot();
  ASSERT_EQ(s.sensors.size(), expected.size());
  EXPECT_NEAR(sensor(*rig.loop, s, "accel.z"), 9.81, 0.5);
  double feet = 0;
  for (std::size_t i = 8; i < 16; ++i) feet += s.sensors[i];
  EXPECT_GT(feet, 30.0);  // about 5.3 kg on the soles
}

TEST(SimLoop, StandsTenSecondsWithStiffness) {
  Rig rig("nao-rc", "sim");
  ASSERT_TRUE(rig.started);
  const Snapshot s0 = rig.loop->snapshot();
  const double h0 = sensor(*rig.loop, s0, "sim.torso_height");
  EXPECT_GT(h0, 0.25);
  const auto t0 = std::chrono::steady_clock::now();
  rig.loop->wait_cycles(1000);  // 10 s simulated at 100 Hz
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const Snapshot s = rig.loop->snapshot();
  std::printf("sim nao-rc: %llu cycles in %.3f s wall, %.1f us per cycle (5 MuJoCo steps each)\n",
              static_cast<unsigned long long>(s.cycle), wall, 1e6 * wall / static_cast<double>(s.cycle));
  EXPECT_GE(s.cycle, 1000u);
  EXPECT_NEAR(s.time, (s.cycle - 1) * 0.01, 1e-9);  // when `position` was measured
  EXPECT_EQ(sensor(*rig.loop, s, "sim.fallen"), 0.0);
  EXPECT_NEAR(sensor(*rig.loop, s, "sim.torso_height"), h0, 0.03);
  EXPECT_LT(std::fabs(sensor(*rig.loop, s, "angle.x")), 0.1);
  EXPECT_LT(std::fabs(sensor(*rig.loop, s, "angle.y")), 0.2);
  // the servos hold the commanded pose
  for (std::size_t j = 0; j < rig.robot.size(); ++j)
    EXPECT_NEAR(s.position[j], s.target[j], 0.05) << rig.robot.joints[j].name;
}

TEST(SimLoop, CollapsesWithoutStiffness) {
  LoopOptions o = Rig::fast();
  o.initial_stiffness = 0.0;
  Rig rig("nao-rc", "sim", o);
  ASSERT_TRUE(rig.started);
  const double h0 = sensor(*rig.loop, rig.loop->snapshot(), "sim.torso_height");
  rig.loop->wait_cycles(300);  // 3 s
  const Snapshot s = rig.loop->snapshot();
  const double h = sensor(*rig.loop, s, "sim.torso_height");
  EXPECT_TRUE(sensor(*rig.loop, s, "sim.fallen") == 1.0 || h0 - h > 0.10) << "height " << h << " from " << h0;
}

TEST(SimLoop, CollapsesWhenStiffnessIsSwitchedOff) {
  Rig rig("nao-rc", "sim");
  ASSERT_TRUE(rig.started);
  const double h0 = sensor(*rig.loop, rig.loop->snapshot(), "sim.torso_height");
  rig.loop->wait_cycles(20);
  rig.loop->set_stiffness(-1, 0.0);  // ramps down in 0.5 s
  rig.loop->wait_cycles(300);
  const Snapshot s = rig.loop->snapshot();
  const double h = sensor(*rig.loop, s, "sim.torso_height");
  EXPECT_TRUE(sensor(*rig.loop, s, "sim.fallen") == 1.0 || h0 - h > 0.10) << "height " << h << " from " << h0;
}

TEST(SimLoop, ResetStandsAFallenRobotUpAgain) {
  Rig rig("nao-rc", "sim", Rig::fast(), /*lockstep=*/true);
  ASSERT_TRUE(rig.started);
  EXPECT_TRUE(rig.loop->supports_sim_reset());
  const std::size_t n = rig.robot.size();
  const int hy = rig.joint("HeadYaw");
  const Snapshot s0 = rig.loop->snapshot();
  const double h0 = sensor(*rig.loop, s0, "sim.torso_height");
  rig.loop->set_stiffness(-1, 0.0);
  rig.run(200);  // limp for 2 s
  Snapshot s = rig.loop->snapshot();
  ASSERT_EQ(sensor(*rig.loop, s, "sim.fallen"), 1.0) << "height " << sensor(*rig.loop, s, "sim.torso_height");
  // stiff again while lying, a long transition running
  rig.loop->set_stiffness(-1, 1.0);
  rig.run(60);
  const auto id = rig.loop->go_to(only(n, {{hy, 1.0}}), 10.0);
  rig.run(5);
  ASSERT_TRUE(rig.loop->snapshot().moving);
  const auto ends = rig.loop->snapshot().end_count;

  EXPECT_TRUE(rig.loop->reset_sim());
  rig.run(3);
  s = rig.loop->snapshot();
  EXPECT_EQ(sensor(*rig.loop, s, "sim.fallen"), 0.0);
  EXPECT_NEAR(sensor(*rig.loop, s, "sim.torso_height"), h0, 0.01);
  EXPECT_FALSE(s.moving);
  ASSERT_EQ(s.end_count, ends + 1);
  EXPECT_EQ(s.ends[ends % s.ends.size()].plan_id, id);
  EXPECT_EQ(s.ends[ends % s.ends.size()].how, PlanEnd::stopped);
  for (std::size_t j = 0; j < n; ++j) {
    // the targets are the rest pose it stands in, stiffness as it was
    EXPECT_NEAR(s.target[j], s0.position[j], 0.02) << rig.robot.joints[j].name;
    EXPECT_NEAR(s.position[j], s0.position[j], 0.02) << rig.robot.joints[j].name;
    EXPECT_DOUBLE_EQ(s.stiffness[j], 1.0);
  }
  rig.run(300);  // stays up
  s = rig.loop->snapshot();
  EXPECT_EQ(sensor(*rig.loop, s, "sim.fallen"), 0.0);
  EXPECT_NEAR(sensor(*rig.loop, s, "sim.torso_height"), h0, 0.03);
  for (std::size_t j = 0; j < n; ++j) EXPECT_NEAR(s.position[j], s.target[j], 0.05) << rig.robot.joints[j].name;
  // and the next command starts from there
  rig.loop->go_to(only(n, {{hy, 0.5}}), 0.5);
  rig.run(80);
  EXPECT_NEAR(rig.loop->snapshot().position[hy], 0.5, 0.05);
}

TEST(SimLoop, ResetKeepsALimpRobotLimp) {
  Rig rig("nao-rc", "sim", Rig::fast(), /*lockstep=*/true);
  ASSERT_TRUE(rig.started);
  const double h0 = sensor(*rig.loop, rig.loop->snapshot(), "sim.torso_height");
  rig.loop->set_stiffness(-1, 0.0);
  rig.run(200);
  rig.loop->reset_sim();
  rig.run(3);
  Snapshot s = rig.loop->snapshot();
  EXPECT_EQ(sensor(*rig.loop, s, "sim.fallen"), 0.0);
  EXPECT_NEAR(sensor(*rig.loop, s, "sim.torso_height"), h0, 0.02);
  for (double v : s.stiffness) EXPECT_EQ(v, 0.0);
  rig.run(200);  // nothing holds it
  s = rig.loop->snapshot();
  const double h = sensor(*rig.loop, s, "sim.torso_height");
  EXPECT_TRUE(sensor(*rig.loop, s, "sim.fallen") == 1.0 || h0 - h > 0.10) << "height " << h << " from " << h0;
}

TEST(SimLoop, AHandMovesALimpArmAndTheLoopCapturesIt) {
  Rig rig("nao-rc", "sim", Rig::fast(), /*lockstep=*/true);
  ASSERT_TRUE(rig.started);
  const int lsp = rig.joint("LShoulderPitch");
  const double rest = rig.loop->snapshot().position[lsp];
  const double goal = 0.4;
  for (int j : rig.robot.chains[rig.robot.chain_index("LArm")].joints) rig.loop->set_stiffness(j, 0.0);
  rig.loop->hand_hold(lsp, goal, 1.0);
  rig.run(250);  // 0.5 s ramp, then 2 s
  Snapshot s = rig.loop->snapshot();
  EXPECT_NEAR(s.position[lsp], goal, 0.1) << "rest " << rest;
  EXPECT_EQ(sensor(*rig.loop, s, "sim.fallen"), 0.0);
  // the target of the limp joint followed it: stiffening holds the arm where the hand left it
  EXPECT_NEAR(s.target[lsp], s.position[lsp], 0.05);
  for (int j : rig.robot.chains[rig.robot.chain_index("LArm")].joints) rig.loop->set_stiffness(j, 1.0);
  rig.run(60);
  rig.loop->hand_release(-1);
  rig.run(100);
  s = rig.loop->snapshot();
  EXPECT_NEAR(s.position[lsp], goal, 0.12);
  EXPECT_EQ(sensor(*rig.loop, s, "sim.fallen"), 0.0);
  // limp again without the hand: the arm falls back down
  rig.loop->set_stiffness(lsp, 0.0);
  rig.run(250);
  EXPECT_GT(rig.loop->snapshot().position[lsp], goal + 0.5);
}

TEST(SimLoop, AStiffArmResistsTheHand) {
  Rig rig("nao-rc", "sim");
  const int lsp = rig.joint("LShoulderPitch");
  const double rest = rig.loop->snapshot().position[lsp];
  rig.loop->hand_hold(lsp, 0.4, 1.0);
  rig.loop->wait_cycles(200);
  EXPECT_NEAR(rig.loop->snapshot().position[lsp], rest, 0.1);
}

TEST(SimLoop, GoToMovesTheSimulatedRobot) {
  Rig rig("nao-rc", "sim");
  const std::size_t n = rig.robot.size();
  const int hy = rig.joint("HeadYaw"), rsp = rig.joint("RShoulderPitch");
  double planned = 0;
  const auto id = rig.loop->go_to(only(n, {{hy, 1.0}, {rsp, 0.3}}), 1.0, &planned);
  EXPECT_NEAR(planned, 1.0, 1e-9);
  rig.loop->wait_cycles(200);
  const Snapshot s = rig.loop->snapshot();
  EXPECT_EQ(s.end_count, 1u);
  EXPECT_EQ(s.ends[0].plan_id, id);
  EXPECT_NEAR(s.position[hy], 1.0, 0.05);
  EXPECT_NEAR(s.position[rsp], 0.3, 0.05);
  EXPECT_EQ(sensor(*rig.loop, s, "sim.fallen"), 0.0);
}

TEST(SimLoop, ButtonPressIsReported) {
  Rig rig("nao-rc", "sim");
  rig.loop->press_button("chest");
  rig.loop->wait_cycles(5);
  const Snapshot s = rig.loop->snapshot();
  EXPECT_EQ(s.button_count, 1u);
  EXPECT_EQ(s.last_button, "chest");
}

TEST(SimLoop, NaoV6WithOneHipYawPitchStands) {
  Rig rig("nao-v6", "sim");
  ASSERT_TRUE(rig.started);
  EXPECT_EQ(rig.robot.size(), 25u);
  EXPECT_LT(rig.robot.index_of("RHipYawPitch"), 0);
  const double h0 = sensor(*rig.loop, rig.loop->snapshot(), "sim.torso_height");
  rig.loop->wait_cycles(300);
  const Snapshot s = rig.loop->snapshot();
  EXPECT_EQ(sensor(*rig.loop, s, "sim.fallen"), 0.0);
  EXPECT_NEAR(sensor(*rig.loop, s, "sim.torso_height"), h0, 0.03);
}

TEST(SimBackend, ConfigurationErrorsNameWhatIsWrong) {
  std::string error;
  RobotDescription robot = bundled_robot("nao-rc");
  {
    auto hw = make_hardware("sim", &error);
    RobotDescription r = robot;
    r.model_file.clear();
    EXPECT_EQ(hw->on_configure(r, nullptr, &error), ReturnType::error);
    EXPECT_NE(error.find("model"), std::string::npos) << error;
  }
  {
    auto hw = make_hardware("sim", &error);
    RobotDescription r = robot;
    r.model_file = "/nonexistent/dir/nao.xml";
    EXPECT_EQ(hw->on_configure(r, nullptr, &error), ReturnType::error);
    EXPECT_NE(error.find("/nonexistent/dir/nao.xml"), std::string::npos) << error;
  }
  {
    auto hw = make_hardware("sim", &error);
    RobotDescription r = robot;
    r.joints[3].name = "LTentacle";
    EXPECT_EQ(hw->on_configure(r, nullptr, &error), ReturnType::error);
    EXPECT_NE(error.find("LTentacle"), std::string::npos) << error;
  }
  {
    RobotDescription r = robot;
    r.model_file.clear();
    ControlLoop loop(r, make_hardware("sim", &error), Rig::fast());
    EXPECT_FALSE(loop.start(&error));
    EXPECT_NE(error.find("model"), std::string::npos) << error;
  }
}

}  // namespace
}  // namespace kme::server::test
