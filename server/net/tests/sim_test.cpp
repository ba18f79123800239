// The sim backend through the network: standing, collapsing, standing up again after a reset, and
// a hand moving a limp arm.
#include "net_test_util.hpp"

using namespace kme::testing;

namespace {

TEST(ServerNetSim, StandsWithStiffnessAndCollapsesWithout) {
  ServerProcess server({"--backend", "sim", "--time-factor", "0"});
  ASSERT_TRUE(server.ok()) << server.first_line();
  Ext c(server.port());
  auto sensors = c.request("sensors");
  ASSERT_FALSE(std::isnan(field_value(sensors, "sim.fallen"))) << sensors;
  EXPECT_FALSE(std::isnan(field_value(sensors, "accel.z"))) << sensors;
  EXPECT_FALSE(std::isnan(field_value(sensors, "fsr.l.fl"))) << sensors;
  double t0 = c.time();
  ASSERT_TRUE(eventually([&] { return c.time() >= t0 + 10; }, 30000, 20)) << c.request("status");
  sensors = c.request("sensors");
  EXPECT_EQ(field_value(sensors, "sim.fallen"), 0) << sensors;
  double height = field_value(sensors, "sim.torso_height");
  EXPECT_GT(height, 0.2) << sensors;

  EXPECT_EQ(c.request("stiffness%all%0"), "ok%stiffness");
  double t1 = c.time();
  ASSERT_TRUE(eventually([&] { return c.time() >= t1 + 3; }, 30000, 20)) << c.request("status");
  sensors = c.request("sensors");
  double after = field_value(sensors, "sim.torso_height");
  EXPECT_TRUE(field_value(sensors, "sim.fallen") == 1 || after < 0.7 * height)
      << "height " << height << " -> " << after << ": " << sensors;
}

TEST(ServerNetSim, ResetStandsTheFallenRobotUp) {
  ServerProcess server({"--backend", "sim", "--time-factor", "0"});
  ASSERT_TRUE(server.ok()) << server.first_line();
  Ext c(server.port());
  const double height = c.sensor("sim.torso_height");
  EXPECT_EQ(c.request("stiffness%all%0"), "ok%stiffness");
  ASSERT_TRUE(c.wait_loop_time(3.0, 30000));
  ASSERT_EQ(c.sensor("sim.fallen"), 1) << c.request("sensors");
  // stiff again, then up: it stays up
  EXPECT_EQ(c.request("stiffness%all%1"), "ok%stiffness");
  ASSERT_TRUE(c.wait_loop_time(1.0, 30000));
  EXPECT_EQ(c.request("sim_reset"), "ok%sim_reset");
  EXPECT_TRUE(eventually([&] { return c.sensor("sim.fallen") == 0; }, 5000, 5)) << c.request("sensors");
  ASSERT_TRUE(c.wait_loop_time(1.0, 30000));
  auto sensors = c.request("sensors");
  EXPECT_EQ(field_value(sensors, "sim.fallen"), 0) << sensors;
  EXPECT_NEAR(field_value(sensors, "sim.torso_height"), height, 0.03) << sensors;
  EXPECT_EQ(c.request("sim_reset%now").substr(0, 10), "error 400 ");
}

TEST(ServerNetSim, HandMovesALimpArmAndTheCaptureShowsIt) {
  ServerProcess server({"--backend", "sim", "--time-factor", "0"});
  ASSERT_TRUE(server.ok()) << server.first_line();
  Ext c(server.port());
  const int joint = nao().index_of("LShoulderRoll");
  ASSERT_GE(joint, 0);
  EXPECT_EQ(c.request("stiffness%chain%LArm%0"), "ok%stiffness");
  ASSERT_TRUE(c.wait_loop_time(1.0, 20000));
  double before = c.pose()[joint];
  const double goal = 1.0;  // arm out to the side
  EXPECT_EQ(c.request("sim_hand%LShoulderRoll%" + format_double(goal) + "%1"), "ok%sim_hand");
  ASSERT_TRUE(c.wait_loop_time(2.0, 20000));
  double moved = c.pose()[joint];
  EXPECT_GT(std::abs(moved - before), 0.3) << before << " -> " << moved;
  EXPECT_LT(std::abs(moved - goal), 0.25) << before << " -> " << moved;
  EXPECT_EQ(c.request("sim_release%all"), "ok%sim_release");
  EXPECT_EQ(c.request("sensors").substr(0, 8), "sensors%");
}

}  // namespace
