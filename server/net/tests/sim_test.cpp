// The sim backend through the network: standing, collapsing, standing up again after a reset, a
// hand moving a limp arm, lying face up / face down, the fall event, pause / resume, slow motion.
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

TEST(ServerNetSim, AFallIsAnEventForEverySessionAndLyingDownIsNone) {
  ServerProcess server({"--backend", "sim", "--time-factor", "0"});
  ASSERT_TRUE(server.ok()) << server.first_line();
  Ext c(server.port());
  Ext observer(server.port(), "observer");
  EXPECT_EQ(field_value(c.request("status"), "fallen"), 0);
  EXPECT_EQ(field_value(c.request("status"), "falls"), 0);
  // lying down on request: fallen, but no fall
  EXPECT_EQ(c.request("sim_reset%face_up"), "ok%sim_reset");
  EXPECT_TRUE(eventually([&] { return c.sensor("sim.fallen") == 1; }, 5000, 5)) << c.request("sensors");
  ASSERT_TRUE(c.wait_loop_time(1.0, 30000));
  EXPECT_EQ(field_value(c.request("status"), "fallen"), 1);
  EXPECT_EQ(field_value(c.request("status"), "falls"), 0);
  EXPECT_FALSE(observer.event("event%fell", 200));
  // standing again, then limp: one fall, one event each
  EXPECT_EQ(c.request("sim_reset%standing"), "ok%sim_reset");
  EXPECT_TRUE(eventually([&] { return c.sensor("sim.fallen") == 0; }, 5000, 5));
  EXPECT_EQ(c.request("stiffness%all%0"), "ok%stiffness");
  auto fell = observer.event("event%fell%", 30000);
  ASSERT_TRUE(fell) << c.request("status");
  EXPECT_GT(kme::parse_double(fell->substr(11)).value_or(-1), 0) << *fell;
  EXPECT_TRUE(c.event("event%fell%", 5000));
  EXPECT_EQ(field_value(c.request("status"), "falls"), 1);
  EXPECT_EQ(c.request("sim_reset%face_down"), "ok%sim_reset");
  // on either side: lying, and no fall either
  for (const char* side : {"side_left", "side_right"}) {
    EXPECT_EQ(c.request(std::string("sim_reset%") + side), "ok%sim_reset");
    EXPECT_TRUE(eventually([&] { return c.sensor("sim.fallen") == 1; }, 5000, 5)) << side;
  }
  EXPECT_EQ(field_value(c.request("status"), "falls"), 1);
  EXPECT_EQ(c.request("sim_reset%sideways").substr(0, 10), "error 400 ");
  EXPECT_EQ(c.request("sim_reset%face_up%now").substr(0, 10), "error 401 ");  // a pose needs every field
}

TEST(ServerNetSim, LyingDownInAPoseLiesInItWithItAsTheTarget) {
  // a stand-up begins lying in its own first pose: sim_reset%face_up with the pose, in one step
  ServerProcess server({"--backend", "sim", "--time-factor", "0"});
  ASSERT_TRUE(server.ok()) << server.first_line();
  Ext c(server.port());
  const auto& robot = nao();
  const auto ls = static_cast<std::size_t>(robot.index_of("LShoulderPitch"));
  const auto rs = static_cast<std::size_t>(robot.index_of("RShoulderPitch"));
  const auto head = static_cast<std::size_t>(robot.index_of("HeadYaw"));
  const double head_before = c.pose()[head];
  std::string line = "sim_reset%face_up";
  for (std::size_t j = 0; j < robot.size(); ++j) line += j == ls || j == rs ? "%-1.2" : "%";  // the rest as they are
  EXPECT_EQ(c.request(line), "ok%sim_reset");
  EXPECT_TRUE(eventually([&] { return c.sensor("sim.fallen") == 1; }, 5000, 5)) << c.request("sensors");
  ASSERT_TRUE(c.wait_loop_time(0.5, 30000));
  const auto pose = c.pose(), target = c.target();
  EXPECT_NEAR(pose[ls], -1.2, 0.1);
  EXPECT_NEAR(pose[rs], -1.2, 0.1);
  EXPECT_NEAR(target[ls], -1.2, 0.1);  // held there, not driven back to where the arms were
  EXPECT_NEAR(pose[head], head_before, 0.1);
  EXPECT_LT(c.sensor("sim.torso_height"), 0.15);
  // a pose only goes with a lying placement, and needs a field for every joint
  std::string standing = "sim_reset%standing";
  for (std::size_t j = 0; j < robot.size(); ++j) standing += "%";
  EXPECT_EQ(c.request(standing).substr(0, 10), "error 400 ");
  EXPECT_EQ(c.request("sim_reset%face_down%0.1%0.2").substr(0, 10), "error 401 ");
}

TEST(ServerNetSim, PauseStopsTheSimulatedClockAndResumeGoesOn) {
  ServerProcess server({"--backend", "sim"});  // real time
  ASSERT_TRUE(server.ok()) << server.first_line();
  Ext c(server.port());
  auto status = c.request("status");
  EXPECT_EQ(field_value(status, "paused"), 0) << status;
  EXPECT_EQ(field_value(status, "time_factor"), 1) << status;
  EXPECT_EQ(c.request("sim_pause"), "ok%sim_pause");
  ASSERT_TRUE(eventually([&] { return field_value(c.request("status"), "paused") == 1; }, 2000, 5));
  status = c.request("status");
  const double t0 = field_value(status, "time"), c0 = field_value(status, "cycle");
  // a clock that stands still is no event to wait for: a window it must not move in, counted in
  // the loop's cycles (they run on while paused), so a loaded machine cannot make it empty
  ASSERT_TRUE(eventually([&] { return field_value(c.request("status"), "cycle") >= c0 + 30; }, 15000, 10))
      << c.request("status");
  EXPECT_EQ(c.time(), t0);
  EXPECT_EQ(c.request("sim_pause"), "ok%sim_pause");  // again: still paused
  EXPECT_EQ(c.request("sim_resume"), "ok%sim_resume");
  EXPECT_TRUE(c.wait_loop_time(0.2, 5000));
  EXPECT_EQ(c.request("sim_pause%now").substr(0, 10), "error 400 ");
}

TEST(ServerNetSim, TheTimeFactorChangesAtRunTime) {
  ServerProcess server({"--backend", "sim"});  // real time
  ASSERT_TRUE(server.ok()) << server.first_line();
  Ext c(server.port());
  EXPECT_EQ(c.request("sim_time_factor%0.25"), "ok%sim_time_factor%0.25");
  ASSERT_TRUE(eventually([&] { return field_value(c.request("status"), "time_factor") == 0.25; }, 2000, 5));
  // the wall clock runs from before the first reading is asked for to after the last one came,
  // so it spans the server's two readings however long a reply takes on a loaded machine
  const auto w0 = std::chrono::steady_clock::now();
  const double t0 = c.time();
  // 0.2 s simulated: 0.8 s of wall time at a quarter of real time, only 0.2 s if the factor were ignored
  double sim_s = 0;
  ASSERT_TRUE(eventually([&] { return (sim_s = c.time() - t0) >= 0.2; }, 15000, 10)) << c.request("status");
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
  EXPECT_LE(sim_s, 0.25 * wall + 0.03) << sim_s << " s simulated in " << wall << " s";
  for (const char* bad : {"0", "-1", "101", "nan", "fast"})
    EXPECT_EQ(c.request(std::string("sim_time_factor%") + bad).substr(0, 6), "error ") << bad;
  EXPECT_EQ(c.request("sim_time_factor%101").substr(0, 10), "error 422 ");
  EXPECT_EQ(c.request("sim_time_factor").substr(0, 10), "error 400 ");
  EXPECT_EQ(c.request("sim_time_factor%1"), "ok%sim_time_factor%1");
}

TEST(ServerNetSim, ObserversCannotPauseTheSimulator) {
  ServerProcess server({"--backend", "sim", "--time-factor", "0"});
  ASSERT_TRUE(server.ok()) << server.first_line();
  Ext holder(server.port(), "holder");
  Ext other(server.port(), "other");
  EXPECT_EQ(holder.request("take_control"), "ok%take_control");
  for (const char* line : {"sim_pause", "sim_resume", "sim_time_factor%0.5", "sim_reset%face_up"})
    EXPECT_EQ(other.request(line).substr(0, 10), "error 403 ") << line;
}

}  // namespace
