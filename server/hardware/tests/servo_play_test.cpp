// End to end on an emulated OP3: kme-emu's servo bus, kme-server --backend dynamixel --device,
// and `kme play` of a bundled motion; the servos end at the motion's last pose, in their steps.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "emu_process.hpp"
#include "kme/client/client.hpp"
#include "kme/formats/motion_file.hpp"
#include "kme/robot.hpp"
#include "kme/testing/server_process.hpp"

namespace kme::hwtest {
namespace {

int goal_of(const fs::path& state, int id) {
  std::ifstream in(state);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::string k, model;
    int got = -1, torque = 0, goal = 0;
    s >> k >> got >> k >> model >> k >> torque >> k >> goal;
    if (got == id) return goal;
  }
  return -1;
}

// a copy of op3's description with more <param>s: a busy test machine may hold the emulator back
// for tens of milliseconds, so replies may take longer and servos count as lost later than on a robot
fs::path op3_copy(const fs::path& dir, const std::string& params = "") {
  std::string xml = kme::testing::slurp(std::string(KME_DATA_DIR) + "/robots/op3.robot.xml");
  const std::string anchor = "<param name=\"return_delay_us\">0</param>";
  xml.replace(xml.find(anchor), anchor.size(),
              anchor + "<param name=\"timeout_us\">60000</param><param name=\"fault_after\">10</param>" + params);
  const fs::path file = dir / "op3.robot.xml";
  kme::testing::spit(file, xml);
  return file;
}

int torque_of(const fs::path& state, int id) {
  std::ifstream in(state);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::string k, model;
    int got = -1, torque = -1;
    s >> k >> got >> k >> model >> k >> torque;
    if (got == id) return torque;
  }
  return -1;
}

TEST(ServoPlay, KmePlayOnAnEmulatedOp3EndsAtTheLastPose) {
  ScratchDir dir;
  const fs::path state = dir.path / "state";
  EmuProcess emu({"servo", "--protocol", "2", "--robot", "op3", "--state", state.string()}, dir.path);
  ASSERT_TRUE(emu.ok()) << emu.stop();
  kme::testing::ServerProcess server(
      {"--robot", op3_copy(dir.path).string(), "--backend", "dynamixel", "--device", emu.device()});
  ASSERT_TRUE(server.ok()) << server.first_line();
  const std::string motion = std::string(KME_DATA_DIR) + "/motions/op3-wave.kmotion";
  const pid_t pid = kme::testing::spawn_program(
      KME_CLI_BINARY, {"play", motion, "-q", "--server", "127.0.0.1:" + std::to_string(server.port())}, dir.path,
      "play", nullptr);
  const auto run = kme::testing::finish_program(pid, dir.path, "play", std::chrono::seconds(60));
  ASSERT_EQ(run.code, 0) << run.err;
  // each servo's goal: 2048 + the last pose's angle at 4096 steps per turn (OP3: ids in wire
  // order), once the emulator has rewritten its state file (every 50 ms)
  auto robot = find_robot("op3").robot.value();
  auto read = read_motion_file(motion, &robot);
  ASSERT_TRUE(read.motion) << read.diagnostics.to_string();
  const auto& last = read.motion->poses.back().values;
  const auto expected = [&](std::size_t j) {
    return 2048 + static_cast<int>(std::lround(last[j].value_or(0.0) * 4096 / (2 * M_PI)));
  };
  kme::testing::eventually([&] {
    for (std::size_t j = 0; j < robot.size(); ++j)
      if (goal_of(state, static_cast<int>(j) + 1) != expected(j)) return false;
    return true;
  });
  EXPECT_EQ(server.stop(), 0);
  emu.stop();
  for (std::size_t j = 0; j < robot.size(); ++j)
    EXPECT_EQ(goal_of(state, static_cast<int>(j) + 1), expected(j)) << robot.joints[j].name;
}

TEST(ServoPlay, TheControllerGoneTheServosReleaseAfterTheirHoldTime) {
  ScratchDir dir;
  const fs::path state = dir.path / "state";
  EmuProcess emu({"servo", "--protocol", "2", "--robot", "op3", "--state", state.string()}, dir.path);
  ASSERT_TRUE(emu.ok()) << emu.stop();
  kme::testing::ServerProcess server(
      {"--robot", op3_copy(dir.path, "<param name=\"safe_state\">release</param><param name=\"hold_time\">0.2</param>").string(),
       "--backend", "dynamixel", "--device", emu.device()});
  ASSERT_TRUE(server.ok()) << server.first_line();
  EXPECT_TRUE(kme::testing::eventually([&] { return torque_of(state, 7) == 1; }));
  // a client takes control (stiffness on) and leaves: hold 0.2 s, the 0.5 s ramp, torque off
  const pid_t pid = kme::testing::spawn_program(
      KME_CLI_BINARY, {"stiffness", "on", "--server", "127.0.0.1:" + std::to_string(server.port())}, dir.path, "kme",
      nullptr);
  ASSERT_EQ(kme::testing::finish_program(pid, dir.path, "kme").code, 0);
  const auto left = std::chrono::steady_clock::now();
  const auto all_off = [&] {
    for (int id = 1; id <= 20; ++id)
      if (torque_of(state, id) != 0) return false;
    return true;
  };
  EXPECT_TRUE(kme::testing::eventually(all_off));
  // it held first: a loaded machine makes the release later, never earlier
  const double held = std::chrono::duration<double>(std::chrono::steady_clock::now() - left).count();
  EXPECT_GE(held, 0.2);
  for (int id = 1; id <= 20; ++id) EXPECT_EQ(torque_of(state, id), 0) << id;
  server.stop();
}

TEST(ServoPlay, AnotherServosFaultIsToldAtOnceWhileOneKeepsFailing) {
  // servo 3 stops answering and stays lost (a fault every cycle); servo 5 overheats later: its
  // event comes when it happens, not at the lost servo's next 5-s reminder (or never)
  ScratchDir dir;
  EmuProcess emu({"servo", "--protocol", "2", "--robot", "op3", "--fault", "3:missing@0.5", "--fault", "5:overheat@2"},
                 dir.path);
  ASSERT_TRUE(emu.ok()) << emu.stop();
  kme::testing::ServerProcess server(
      {"--robot", op3_copy(dir.path).string(), "--backend", "dynamixel", "--device", emu.device()});
  ASSERT_TRUE(server.ok()) << server.first_line();
  kme::client::Connection c;
  ASSERT_TRUE(c.connect("127.0.0.1", server.port()));
  ASSERT_TRUE(c.hello("watcher"));
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  double lost_at = -1, hot_at = -1;
  std::string seen;
  while (Clock::now() - t0 < std::chrono::seconds(8) && (lost_at < 0 || hot_at < 0)) {
    auto events = c.poll_events(std::chrono::milliseconds(50));
    ASSERT_TRUE(events) << events.error().message();
    for (const auto& e : *events) {
      if (e.word != "event" || e.fields.size() < 2 || e.fields[0] != "fault") continue;
      const double t = std::chrono::duration<double>(Clock::now() - t0).count();
      seen += e.fields[1] + "\n";
      if (lost_at < 0 && e.fields[1].find("servo 3 ") != std::string::npos) lost_at = t;
      if (hot_at < 0 && e.fields[1].find("servo 5 ") != std::string::npos) hot_at = t;
    }
  }
  ASSERT_GE(lost_at, 0.0) << seen;
  ASSERT_GE(hot_at, 0.0) << "the second servo's fault was never told:\n" << seen;
  EXPECT_LT(hot_at - lost_at, 3.0) << seen;  // 5 s and more before
  server.stop();
}

TEST(ServoPlay, RtSaysWhatPriorityTheLoopGot) {
  ScratchDir dir;
  EmuProcess emu({"servo", "--protocol", "2", "--robot", "op3"}, dir.path);
  ASSERT_TRUE(emu.ok()) << emu.stop();
  const int port = kme::testing::free_port();
  const pid_t pid = kme::testing::spawn_program(
      KME_SERVER_BINARY,
      {"--robot", op3_copy(dir.path).string(), "--backend", "dynamixel", "--device", emu.device(), "--rt", "--port",
       std::to_string(port)},
      dir.path, "server", nullptr);
  // the scheduling is said before "listening on" (stdout): wait for that, not a fixed time
  EXPECT_TRUE(kme::testing::eventually([&] {
    return kme::testing::slurp(dir.path / "server.out").find("listening on") != std::string::npos;
  })) << "the server did not start listening within 20 s";
  kill(pid, SIGTERM);
  const auto run = kme::testing::finish_program(pid, dir.path, "server");
  EXPECT_EQ(run.code, 0) << run.err;
  // either it got SCHED_FIFO, or it says why not and runs on
  const bool granted = run.err.find("SCHED_FIFO priority 80") != std::string::npos;
  const bool refused =
      run.err.find("warning: --rt: the control loop runs at normal: SCHED_FIFO was refused") != std::string::npos;
  EXPECT_TRUE(granted || refused) << run.err;
}

}  // namespace
}  // namespace kme::hwtest
