// The lola backend against kme-emu lola (a LoLA socket with the Nao's packet layout, the MuJoCo Nao
// or a kinematic body behind it): lock-step at 83 Hz, targets, limp joints at their measured
// angle, the chest button, sensors, LoLA going away, a shutdown that goes limp without a jump, and
// `kme play` through kme-server.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "emu_process.hpp"
#include "kme/lola/lola.hpp"
#include "kme/robot.hpp"
#include "kme/runtime/control_loop.hpp"
#include "kme/server/hardware_backends.hpp"
#include "kme/testing/server_process.hpp"

namespace kme::hwtest {
namespace {

using kme::server::ControlLoop;
using kme::server::Snapshot;

// a line of the emulator's log: "sensor K T p0..p24" or "answer K LATENCY p0..p24 s0..s24"
struct LogLine {
  std::string kind;
  long k = 0;
  double t = 0;
  std::vector<double> v;
};
std::vector<LogLine> read_log(const fs::path& file) {
  std::vector<LogLine> out;
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    LogLine l;
    s >> l.kind >> l.k >> l.t;
    double x;
    while (s >> x) l.v.push_back(x);
    out.push_back(std::move(l));
  }
  return out;
}

// the MuJoCo Nao where this build has it (a limp arm falls), else the kinematic body
const char* physics() { return KME_WITH_MUJOCO ? "mujoco" : "kinematic"; }

struct Lola {
  ScratchDir dir;
  fs::path log = dir.path / "lola.log", stats = dir.path / "stats";
  std::unique_ptr<EmuProcess> emu;
  explicit Lola(const std::string& physics, std::vector<std::string> more = {}) {
    std::vector<std::string> args = {"lola", "--socket", (dir.path / "robocup").string(), "--physics", physics,
                                     "--log", log.string(), "--stats", stats.string()};
    args.insert(args.end(), more.begin(), more.end());
    emu = std::make_unique<EmuProcess>(args, dir.path);
  }
  RobotDescription robot(const std::string& name = "nao-v6") const {
    RobotDescription r = find_robot(name).robot.value();
    bool found = false;
    for (auto& h : r.hardware)
      if (h.backend == "lola") h.device = emu->device(), found = true;
    if (!found) {
      HardwareInfo h;
      h.backend = "lola";
      h.device = emu->device();
      r.hardware.push_back(h);
    }
    return r;
  }
};

std::unique_ptr<ControlLoop> start(const RobotDescription& r, std::string* error) {
  std::string e;
  auto loop = std::make_unique<ControlLoop>(r, kme::server::make_hardware("lola", &e), kme::server::LoopOptions{});
  if (!loop->start(error)) return nullptr;
  return loop;
}

TEST(LolaBackend, AnswersEveryPacketInLockStepAt83Hz) {
  Lola lola("kinematic");
  ASSERT_TRUE(lola.emu->ok()) << lola.emu->stop();
  std::string error;
  auto loop = start(lola.robot(), &error);
  ASSERT_TRUE(loop) << error;
  EXPECT_DOUBLE_EQ(loop->period(), 0.012);
  EXPECT_EQ(loop->timing().pacing, kme::server::Pacing::hardware);
  // 100 packets (1.2 s of LoLA's clock), counted, not timed: a loaded machine only makes them
  // slower (the rate is a figure for bench_hardware)
  const auto c0 = loop->snapshot().cycle;
  loop->wait_cycles(100);
  const Snapshot s = loop->snapshot();
  loop->stop();
  const std::string err = lola.emu->stop();
  EXPECT_GE(s.cycle - c0, 100u) << err;
  const auto log = read_log(lola.log);
  long sensors = 0, answers = 0;
  for (const auto& l : log) (l.kind == "sensor" ? sensors : answers) += 1;
  EXPECT_GE(sensors, 100) << err;
  EXPECT_GE(answers, sensors - 3) << err;  // each answered; the first (configure) and the last may not be
}

TEST(LolaBackend, TargetsReachLolaInItsJointOrder) {
  Lola lola("kinematic");
  ASSERT_TRUE(lola.emu->ok()) << lola.emu->stop();
  RobotDescription r = lola.robot();
  std::string error;
  auto loop = start(r, &error);
  ASSERT_TRUE(loop) << error;
  PoseValues p(r.size());
  p[static_cast<std::size_t>(r.index_of("HeadYaw"))] = 0.5;
  p[static_cast<std::size_t>(r.index_of("RElbowRoll"))] = 1.0;
  loop->go_to(p, 0.3);
  loop->wait_cycles(60);  // 0.72 s of LoLA's packets: the 0.3 s transition and its arrival
  const Snapshot s = loop->snapshot();
  loop->stop();
  lola.emu->stop();
  EXPECT_NEAR(s.position[static_cast<std::size_t>(r.index_of("HeadYaw"))], 0.5, 1e-6);
  const auto log = read_log(lola.log);
  const LogLine* last = nullptr;
  for (const auto& l : log)
    if (l.kind == "answer") last = &l;
  ASSERT_NE(last, nullptr);
  ASSERT_EQ(last->v.size(), 50u);
  EXPECT_FLOAT_EQ(static_cast<float>(last->v[0]), 0.5f);   // HeadYaw is LoLA's 0
  EXPECT_FLOAT_EQ(static_cast<float>(last->v[21]), 1.0f);  // RElbowRoll is LoLA's 21
  for (std::size_t k = 0; k < 25; ++k) EXPECT_EQ(last->v[25 + k], 1.0) << k;  // stiffness
}

TEST(LolaBackend, ALimpJointIsSentItsMeasuredAngle) {
  Lola lola(physics());
  ASSERT_TRUE(lola.emu->ok()) << lola.emu->stop();
  RobotDescription r = lola.robot();
  std::string error;
  auto loop = start(r, &error);
  ASSERT_TRUE(loop) << error;
  // the left arm limp: it falls, and each answer carries the angle of the packet it answers
  for (int j : r.chains[static_cast<std::size_t>(r.chain_index("LArm"))].joints) loop->set_stiffness(j, 0.0);
  loop->wait_cycles(125);  // 1.5 s of packets
  loop->stop();
  lola.emu->stop();
  const auto log = read_log(lola.log);
  int limp = 0;
  for (std::size_t i = 1; i < log.size(); ++i) {
    if (log[i].kind != "answer" || log[i - 1].kind != "sensor" || log[i].k != log[i - 1].k) continue;
    if (log[i].v[25 + 2] != 0.0) continue;  // LShoulderPitch (LoLA 2) not limp yet
    ++limp;
    EXPECT_FLOAT_EQ(static_cast<float>(log[i].v[2]), static_cast<float>(log[i - 1].v[2])) << "packet " << log[i].k;
  }
  EXPECT_GT(limp, 50);
}

TEST(LolaBackend, TheChestButtonIsTheRobotsButtonAndSensorsAreNamed) {
  Lola lola(physics(), {"--press", "chest@1.0"});
  ASSERT_TRUE(lola.emu->ok()) << lola.emu->stop();
  std::string error;
  auto loop = start(lola.robot(), &error);
  ASSERT_TRUE(loop) << error;
  loop->wait_cycles(125);  // 1.5 s of packets: the press at 1.0 s of the emulator's clock, and its release
  const Snapshot s = loop->snapshot();
  EXPECT_EQ(s.button_count, 1u);
  EXPECT_EQ(s.last_button, "chest");
  EXPECT_NEAR(sensor(*loop, s, "accel.z"), 9.81, 0.5);  // upright, in the sim's sign
  EXPECT_GT(sensor(*loop, s, "fsr.l.fl") + sensor(*loop, s, "fsr.r.rr"), 0.0);
  EXPECT_EQ(sensor(*loop, s, "touch.ChestBoard"), 0.0);  // released again
  EXPECT_NEAR(sensor(*loop, s, "battery.charge"), 0.95, 1e-6);
  EXPECT_GT(sensor(*loop, s, "temp.HeadYaw"), 30.0);
  loop->stop();
}

TEST(LolaBackend, LolaGoingAwayIsAHardwareFailure) {
  Lola lola("kinematic");
  ASSERT_TRUE(lola.emu->ok()) << lola.emu->stop();
  std::string error;
  auto loop = start(lola.robot(), &error);
  ASSERT_TRUE(loop) << error;
  loop->wait_cycles(10);
  lola.emu->stop();
  loop->wait_cycles(1000);  // returns when the loop has stopped
  const Snapshot s = loop->snapshot();
  EXPECT_TRUE(s.hardware_failed);
  EXPECT_NE(s.last_fault.find("lola:"), std::string::npos) << s.last_fault;
  loop->stop();
}

TEST(LolaBackend, AShutdownHoldsThenGoesLimpWithoutAJump) {
  Lola lola("kinematic");
  ASSERT_TRUE(lola.emu->ok()) << lola.emu->stop();
  std::string error;
  auto loop = start(lola.robot(), &error);
  ASSERT_TRUE(loop) << error;
  EXPECT_FALSE(loop->safe_state().holds_unattended);
  loop->wait_cycles(20);
  const auto t0 = std::chrono::steady_clock::now();
  loop->shutdown();
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  lola.emu->stop();
  EXPECT_GT(took, 0.5 + 0.5 - 0.1);  // the description's hold_time 0.5 s, then the 0.5 s ramp
  const auto log = read_log(lola.log);
  std::vector<const LogLine*> answers;
  for (const auto& l : log)
    if (l.kind == "answer") answers.push_back(&l);
  ASSERT_GT(answers.size(), 100u);
  for (std::size_t k = 0; k < 25; ++k) EXPECT_EQ(answers.back()->v[25 + k], 0.0) << k;
  double largest = 0;
  for (std::size_t i = 1; i < answers.size(); ++i)
    for (std::size_t k = 0; k < 25; ++k) largest = std::max(largest, std::fabs(answers[i]->v[25 + k] - answers[i - 1]->v[25 + k]));
  EXPECT_LE(largest, 0.012 / 0.5 + 1e-6);
}

TEST(LolaBackend, NoLolaNoStartAndForeignJointsAreNamed) {
  ScratchDir dir;
  RobotDescription r = find_robot("nao-v6").robot.value();
  for (auto& h : r.hardware)
    if (h.backend == "lola") {
      h.device = (dir.path / "nobody").string();
      h.parameters["connect_timeout"] = "0.2";
    }
  std::string error;
  EXPECT_FALSE(start(r, &error));
  EXPECT_NE(error.find("cannot connect to LoLA at " + (dir.path / "nobody").string()), std::string::npos) << error;
  EXPECT_NE(error.find("kme-emu lola"), std::string::npos) << error;
  RobotDescription op3 = find_robot("op3").robot.value();
  EXPECT_FALSE(start(op3, &error));
  EXPECT_NE(error.find("joint 'r_sho_pitch' of robot 'op3' is not a LoLA joint"), std::string::npos) << error;
}

TEST(LolaBackend, NaoRcOnAV6LeavesWristsAndHandsLimpAndReadsRHipYawPitch) {
  Lola lola("kinematic");
  ASSERT_TRUE(lola.emu->ok()) << lola.emu->stop();
  RobotDescription r = lola.robot("nao-rc");
  std::string error;
  auto loop = start(r, &error);
  ASSERT_TRUE(loop) << error;
  PoseValues p(r.size());
  p[static_cast<std::size_t>(r.index_of("LHipYawPitch"))] = -0.3;
  loop->go_to(p, 0.3);
  loop->wait_cycles(67);  // 0.8 s of packets
  const Snapshot s = loop->snapshot();
  loop->stop();
  lola.emu->stop();
  EXPECT_NEAR(s.position[static_cast<std::size_t>(r.index_of("RHipYawPitch"))], -0.3, 1e-6);
  const auto log = read_log(lola.log);
  const LogLine* last = nullptr;
  for (const auto& l : log)
    if (l.kind == "answer") last = &l;
  ASSERT_NE(last, nullptr);
  for (std::size_t k : {6u, 22u, 23u, 24u}) EXPECT_EQ(last->v[25 + k], 0.0) << kme::lola::kJointNames[k];
}

TEST(LolaPlay, KmePlayOnAnEmulatedV6) {
  Lola lola(physics());
  ASSERT_TRUE(lola.emu->ok()) << lola.emu->stop();
  kme::testing::ServerProcess server({"--robot", "nao-v6", "--backend", "lola", "--device", lola.emu->device()});
  ASSERT_TRUE(server.ok()) << server.first_line();
  // a two-pose motion for nao-v6: the head turns, then back
  const RobotDescription r = find_robot("nao-v6").robot.value();
  std::string header = "time", turn = "1.0", stay = "1.3", back = "2.0";
  for (const auto& j : r.joints) {
    header += "," + j.name;
    const double rest = j.clamp(j.rest);
    turn += "," + std::to_string(j.name == "HeadYaw" ? 0.6 : rest);
    stay += "," + std::to_string(j.name == "HeadYaw" ? 0.6 : rest);
    back += "," + std::to_string(j.name == "HeadYaw" ? -0.2 : rest);
  }
  const fs::path motion = lola.dir.path / "head.csv";
  kme::testing::spit(motion, header + "\n" + turn + "\n" + stay + "\n" + back + "\n");
  const pid_t pid = kme::testing::spawn_program(
      KME_CLI_BINARY, {"play", motion.string(), "-q", "--server", "127.0.0.1:" + std::to_string(server.port())},
      lola.dir.path, "play", nullptr);
  const auto run = kme::testing::finish_program(pid, lola.dir.path, "play", std::chrono::seconds(60));
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_EQ(server.stop(), 0);
  lola.emu->stop();
  const auto log = read_log(lola.log);
  double turned = 0;
  const LogLine* last = nullptr;
  for (const auto& l : log)
    if (l.kind == "answer") {
      turned = std::max(turned, l.v[0]);
      last = &l;
    }
  EXPECT_NEAR(turned, 0.6, 1e-5);
  ASSERT_NE(last, nullptr);
  EXPECT_NEAR(last->v[0], -0.2, 0.02);  // at the end: the last pose, then the shutdown's limp hold
}

}  // namespace
}  // namespace kme::hwtest
