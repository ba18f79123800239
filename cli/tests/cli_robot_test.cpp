// kme play, capture, sensors, stiffness against the real kme-server (ideal backend).
#include <fcntl.h>
#include <netinet/in.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "kme/client/client.hpp"
#include "kme/formats/motion_file.hpp"
#include "kme/interpolation/trajectory.hpp"
#include "kme/robot.hpp"
#include "kme/testing/dds.hpp"
#include "kme/testing/fixtures.hpp"
#include "kme/testing/kme_cli_test.hpp"
#include "kme/testing/server_process.hpp"
#include "kme/testing/server_waits.hpp"

namespace {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

// the observer `c` sees a motion run for `seconds` of the server's clock: a slow start (a loaded
// machine) only makes this wait longer, where a fixed sleep would interrupt before the motion began
bool under_way(kme::client::Connection& c, double seconds) {
  double since = -1;
  return kme::testing::eventually([&] {
    auto st = c.status();
    if (!st || !st->moving) return false;
    if (since < 0) since = st->time;
    return st->time - since >= seconds;
  });
}
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
using kme::testing::ServerProcess;

const std::string data_dir = KME_DATA_DIR;
const std::string wave = data_dir + "/motions/wave.kmotion";
// a file in the original editor's shape (testing/data/legacy)
const std::string getup = kme::testing::legacy_fixture("editor-3-decimals.kme");

std::vector<std::string> ideal(const std::string& time_factor) {
  return {"--robot", "nao-rc", "--backend", "ideal", "--time-factor", time_factor};
}

using kme::testing::free_port;
using kme::testing::slurp;

using KmeRun = kme::testing::ProgramRun;

// the last "ELAPSED/TOTAL s" of kme play's progress output
double total_seconds(const std::string& err) {
  static const std::regex re(R"(([0-9.]+)/([0-9.]+) s)");
  double total = -1;
  for (auto it = std::sregex_iterator(err.begin(), err.end(), re); it != std::sregex_iterator(); ++it)
    total = std::stod((*it)[2]);
  return total;
}

kme::Motion read_motion(const std::string& file) {
  auto robot = kme::find_robot("nao-rc");
  auto r = kme::read_motion_file(file, file.ends_with(".kme") ? &*robot.robot : nullptr);
  EXPECT_TRUE(r.motion) << file;
  return r.motion ? *r.motion : kme::Motion{};
}

// the last value every joint is given in the motion, clamped to the robot's limits
std::vector<double> final_pose(const kme::Motion& m) {
  auto robot = kme::find_robot("nao-rc");
  std::vector<double> v = robot.robot->rest_pose();
  for (const auto& p : m.poses)
    for (std::size_t j = 0; j < p.values.size() && j < v.size(); ++j)
      if (p.values[j]) v[j] = robot.robot->joints[j].clamp(*p.values[j]);
  return v;
}

class CliRobot : public kme::testing::KmeCliTest {
 protected:
  CliRobot() { kme_limit_ = 30s; }

  static std::string server_arg(const ServerProcess& s) { return "127.0.0.1:" + std::to_string(s.port()); }

  json capture(const ServerProcess& s) const {
    auto r = kme({"capture", "--json", "--server", server_arg(s)});
    EXPECT_EQ(r.code, 0) << r.err;
    try {
      return json::parse(r.out);
    } catch (const std::exception& e) {
      ADD_FAILURE() << "not JSON: " << e.what() << "\n" << r.out;
      return json::object();
    }
  }

  void expect_pose(const json& captured, const std::vector<double>& want, double tol = 0.01) const {
    auto robot = kme::find_robot("nao-rc");
    const auto names = robot.robot->joint_names();
    ASSERT_EQ(captured.size(), names.size()) << captured.dump();
    std::size_t i = 0;
    for (auto it = captured.begin(); it != captured.end(); ++it, ++i) {
      EXPECT_EQ(it.key(), names[i]) << "joint order";
      EXPECT_NEAR(it.value().get<double>(), want[i], tol) << names[i];
    }
  }
};

#define START_SERVER(name, factor)                                            \
  ServerProcess name(ideal(factor));                                          \
  ASSERT_TRUE(name.ok()) << "kme-server did not start: " << name.first_line()

TEST_F(CliRobot, PlayBundledMotionThenCapture) {
  START_SERVER(server, "0");
  auto r = kme({"play", wave, "--server", server_arg(server)});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_NE(r.err.find("pose 9/9"), std::string::npos) << r.err;
  expect_pose(capture(server), final_pose(read_motion(wave)));

  // text capture: "JOINT RADIANS" per joint, in wire order
  auto text = kme({"capture", "--server", server_arg(server)});
  ASSERT_EQ(text.code, 0) << text.err;
  std::istringstream in(text.out);
  std::string name;
  double value = 0;
  ASSERT_TRUE(in >> name >> value);
  EXPECT_EQ(name, "HeadYaw");

  // quiet: no progress at all
  auto q = kme({"play", wave, "-q", "--server", server_arg(server)});
  ASSERT_EQ(q.code, 0) << q.err;
  EXPECT_TRUE(q.err.empty()) << q.err;
}

TEST_F(CliRobot, PlayLegacyKmeForTheServersRobot) {
  START_SERVER(server, "0");
  auto r = kme({"play", getup, "--server", server_arg(server)});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("pose 5/5"), std::string::npos) << r.err;
  expect_pose(capture(server), final_pose(read_motion(getup)));
}

// a server driving an original KME config (no bundled robot of that name): clients match motions
// to it by the joint names of its hello, so neither the .kme nor the .kmotion needs the robot file
TEST_F(CliRobot, PlaysOnAServerWhoseRobotIsAnOriginalConfig) {
  ServerProcess server({"--robot", kme::testing::legacy_fixture("naoRC.xml"), "--backend", "ideal", "--time-factor", "0"});
  ASSERT_TRUE(server.ok()) << "kme-server did not start: " << server.first_line();
  auto r = kme({"play", getup, "--server", server_arg(server)});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("pose 5/5"), std::string::npos) << r.err;
  expect_pose(capture(server), final_pose(read_motion(getup)));
  // wave.kmotion names robot nao-rc; its 22 joints are the server's naoRC joints, by name and order
  r = kme({"play", wave, "-q", "--server", server_arg(server)});
  ASSERT_EQ(r.code, 0) << r.err;
  expect_pose(capture(server), final_pose(read_motion(wave)));
  // the rest pose is the bundled robot's with these joints, whatever the server calls its robot
  r = kme({"play", wave, "-q", "--rest", "--server", server_arg(server)});
  ASSERT_EQ(r.code, 0) << r.err;
  expect_pose(capture(server), kme::find_robot("nao-rc").robot->rest_pose());
}

TEST_F(CliRobot, AMotionForOtherJointsIsRefusedByName) {
  START_SERVER(server, "0");
  // a 26-joint .kme is read for nao-academics by its value count: not the server's joints
  std::string line = "play";
  for (int j = 0; j < 26; ++j) line += "%0.0";
  kme::testing::spit(path("academics.kme"), line + "%1.0\n");
  auto r = kme({"play", path("academics.kme"), "--server", server_arg(server)});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("a motion for robot nao-academics, whose joints do not match the server's robot nao-rc "
                       "(the file has 26 joints, the server's robot 22)"),
            std::string::npos)
      << r.err;
}

TEST_F(CliRobot, SpeedTwoHalvesTheDuration) {
  START_SERVER(server, "2");
  // start where the motion ends (its first pose too), so only --speed differs
  ASSERT_EQ(kme({"play", wave, "-q", "--server", server_arg(server)}).code, 0);
  auto t0 = Clock::now();
  auto normal = kme({"play", wave, "--server", server_arg(server)});
  auto normal_wall = std::chrono::duration<double>(Clock::now() - t0).count();
  ASSERT_EQ(normal.code, 0) << normal.err;
  t0 = Clock::now();
  auto fast = kme({"play", wave, "--time-scale", "0.5", "--server", server_arg(server)});
  auto fast_wall = std::chrono::duration<double>(Clock::now() - t0).count();
  ASSERT_EQ(fast.code, 0) << fast.err;
  const double normal_total = total_seconds(normal.err), fast_total = total_seconds(fast.err);
  EXPECT_NEAR(normal_total, read_motion(wave).duration(), 0.15) << normal.err;
  EXPECT_NEAR(fast_total, normal_total / 2, 0.1) << fast.err;
  // and it really takes about half as long (2x real time: ~2.9 s and ~1.45 s, plus starting kme)
  EXPECT_LT(fast_wall, normal_wall * 0.8) << normal_wall << " s vs " << fast_wall << " s";
  EXPECT_GT(fast_wall, normal_wall * 0.3) << normal_wall << " s vs " << fast_wall << " s";

  auto bad = kme({"play", wave, "--time-scale", "0", "--server", server_arg(server)});
  EXPECT_EQ(bad.code, 2) << bad.err;
}

TEST_F(CliRobot, FromStartsAtThatPose) {
  START_SERVER(server, "0");
  ASSERT_EQ(kme({"play", wave, "-q", "--server", server_arg(server)}).code, 0);
  auto r = kme({"play", wave, "--from", "8", "--server", server_arg(server)});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("pose 8/9"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("pose 7/9"), std::string::npos) << r.err;
  // poses 8 and 9 only: the ease-in from pose 9 (where the first play ended) to pose 8 at half the
  // velocity limits (RShoulderPitch: 2.6 rad; longer than pose 8's 0.4 s), then 1.2 s
  const auto motion = read_motion(wave);
  const auto at_end = final_pose(motion);
  const auto robot = kme::find_robot("nao-rc");
  const auto model = kme::resolve(motion, kme::joint_limits(*robot.robot), {.start = &at_end, .first = 7});
  EXPECT_GT(model.duration(), 1.6 + 0.1);
  EXPECT_NEAR(total_seconds(r.err), model.duration(), 0.15) << r.err;
  expect_pose(capture(server), final_pose(read_motion(wave)));

  for (const char* n : {"0", "10", "-1"}) {
    auto bad = kme({"play", wave, "--from", n, "--server", server_arg(server)});
    EXPECT_EQ(bad.code, 2) << n << ": " << bad.err;
    EXPECT_NE(bad.err.find("--from"), std::string::npos) << bad.err;
  }
}

// what the ideal backend commands during `kme play`, watched through the protocol, is what `kme
// sample` prints for the same start pose: every kind, Bezier handles, a partial pose, the ease-in
TEST_F(CliRobot, PlayCommandsWhatSampleSays) {
  START_SERVER(server, "1");
  auto robot = *kme::find_robot("nao-rc").robot;
  // the wave with every kind, handles on the right elbow, the head left alone by one pose
  auto motion = read_motion(wave);
  for (std::size_t p = 0; p < motion.poses.size(); ++p) motion.poses[p].interpolation = kme::all_interpolations[p % 6];
  const int elbow = robot.index_of("RElbowRoll");
  for (auto& p : motion.poses) {
    p.handles.resize(robot.size());
    p.handles[static_cast<std::size_t>(elbow)] = kme::JointHandles{{-0.1, 0.1}, {0.12, -0.05}};
  }
  motion.poses[3].values[static_cast<std::size_t>(robot.index_of("HeadYaw"))] = std::nullopt;
  motion.poses[2].values[static_cast<std::size_t>(robot.index_of("HeadYaw"))] = 0.6;
  const std::string file = path("kinds.kmotion");
  ASSERT_EQ(kme::write_motion_file(file, motion, &robot, kme::MotionFormat::native), "");

  // the robot somewhere else first, so that the ease-in has work to do
  kme::client::Connection c;
  ASSERT_TRUE(c.connect("127.0.0.1", server.port(), 5s));
  ASSERT_TRUE(c.hello("observer"));
  kme::PoseValues away(robot.size());
  away[static_cast<std::size_t>(robot.index_of("RShoulderPitch"))] = 0.4;
  away[static_cast<std::size_t>(robot.index_of("HeadPitch"))] = -0.3;
  auto moved = c.go_to(away, 0.5);
  ASSERT_TRUE(moved) << moved.error().message();
  // there, however long a loaded machine takes
  const auto rsp = static_cast<std::size_t>(robot.index_of("RShoulderPitch"));
  ASSERT_TRUE(kme::testing::eventually([&] {
    auto st = c.status();
    auto t = c.get_target();
    return st && !st->moving && t && std::abs((*t)[rsp] - 0.4) < 1e-6;
  }));
  ASSERT_TRUE(c.release_control());
  auto start = c.get_target();
  ASSERT_TRUE(start) << start.error().message();
  json pose = json::object();
  for (std::size_t j = 0; j < robot.size(); ++j) pose[robot.joints[j].name] = (*start)[j];
  std::ofstream(path("start.json")) << pose.dump();

  auto sampled = kme({"sample", file, "--start-pose", path("start.json"), "--json"});
  ASSERT_EQ(sampled.code, 0) << sampled.err;
  const auto rows = json::parse(sampled.out)["samples"];
  ASSERT_GT(rows.size(), 300u);

  // watch the commanded pose while kme play runs
  auto pid = spawn({"play", file, "-q", "--server", server_arg(server)}, "play");
  const double duration = rows.back()[0].get<double>();
  std::vector<std::vector<double>> seen;
  const auto until = Clock::now() + std::chrono::milliseconds(static_cast<int>(duration * 1000) + 2500);
  while (Clock::now() < until) {
    auto t = c.get_target();
    ASSERT_TRUE(t) << t.error().message();
    if (seen.empty() || *t != seen.back()) seen.push_back(*t);
  }
  auto played = finish(pid, "play");
  ASSERT_EQ(played.code, 0) << played.err;

  // every commanded pose is a row of the sample, in the sample's order
  std::size_t row = 0, matched = 0;
  for (const auto& t : seen) {
    std::size_t r = row;
    const auto equal = [&](std::size_t i) {
      for (std::size_t j = 0; j < t.size(); ++j)
        if (rows[i][j + 1].get<double>() != t[j]) return false;
      return true;
    };
    while (r < rows.size() && !equal(r)) ++r;
    ASSERT_LT(r, rows.size()) << "a commanded pose that is not in kme sample's trajectory (after row " << row << ")";
    row = r;
    ++matched;
  }
  EXPECT_EQ(row, rows.size() - 1) << "it ends at the sample's last row";
  // the server commands a new pose each cycle: most rows were seen (the others between two polls)
  EXPECT_GT(matched, rows.size() / 2) << matched << " of " << rows.size();
}

TEST_F(CliRobot, CtrlCStopsAndTheRobotHolds) {
  START_SERVER(server, "1");
  // the rest pose is the wave's first: 3 s in at half speed, the right arm is rising (pose 2)
  kme::client::Connection w;
  ASSERT_TRUE(w.connect("127.0.0.1", server.port(), 5s));
  ASSERT_TRUE(w.hello("watcher"));
  auto pid = spawn({"play", wave, "--time-scale", "2", "--server", server_arg(server)}, "play");
  ASSERT_TRUE(under_way(w, 2.0));
  kill(pid, SIGINT);
  auto t0 = Clock::now();
  auto r = finish(pid, "play", 10s);
  EXPECT_LT(Clock::now() - t0, 3s);
  EXPECT_EQ(r.code, 130) << r.err;
  EXPECT_NE(r.err.find("kme: interrupted"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("holds"), std::string::npos) << r.err;

  // once the robot has decelerated (within 0.2 s), the target does not change any more, and
  // nothing is moving
  kme::client::Connection c;
  ASSERT_TRUE(c.connect("127.0.0.1", server.port(), 5s));
  ASSERT_TRUE(c.hello("cli_robot_test"));
  // (and the server has seen kme play go: its disconnect holds the robot once more, which is
  // another stop plan; the test read the target between the two before)
  ASSERT_TRUE(kme::testing::eventually([&] {
    auto st = c.status();
    auto holder = c.control();
    return st && !st->moving && holder && *holder == "none";
  }));
  ASSERT_TRUE(kme::testing::eventually([&] {
    auto st = c.status();
    return st && !st->moving;
  }));
  auto a = c.get_target();
  ASSERT_TRUE(a) << a.error().message();
  // a target that holds is no event to wait for: a window it must not change in, counted in the
  // server's loop time (0.4 s, 40 cycles), so a loaded machine cannot shrink it to a few cycles
  ASSERT_TRUE(kme::testing::loop_time_passes(c, 0.4));
  auto b = c.get_target();
  ASSERT_TRUE(b) << b.error().message();
  EXPECT_EQ(*a, *b);
  auto st = c.status();
  ASSERT_TRUE(st);
  EXPECT_FALSE(st->moving);
  // and it stopped part way: not at the motion's end
  auto end = final_pose(read_motion(wave));
  double far = 0;
  for (std::size_t i = 0; i < end.size(); ++i) far = std::max(far, std::abs((*b)[i] - end[i]));
  EXPECT_GT(far, 0.05);
}

TEST_F(CliRobot, AnotherClientTakingOverEndsPlay) {
  START_SERVER(server, "1");
  kme::client::Connection c;
  ASSERT_TRUE(c.connect("127.0.0.1", server.port(), 5s));
  ASSERT_TRUE(c.hello("intruder"));
  auto pid = spawn({"play", wave, "--server", server_arg(server)}, "play");
  ASSERT_TRUE(under_way(c, 0.3));
  ASSERT_TRUE(c.take_control());
  ASSERT_TRUE(c.stop());
  auto r = finish(pid, "play", 10s);
  EXPECT_EQ(r.code, 4) << r.err;
  EXPECT_NE(r.err.find("kme: "), std::string::npos) << r.err;
}

TEST_F(CliRobot, ServerGoingAwayDuringPlay) {
  auto server = std::make_unique<ServerProcess>(ideal("1"));
  ASSERT_TRUE(server->ok());
  pid_t played = -1;
  {
    kme::client::Connection w;
    ASSERT_TRUE(w.connect("127.0.0.1", server->port(), 5s));
    ASSERT_TRUE(w.hello("watcher"));
    const pid_t pid = spawn({"play", wave, "--server", server_arg(*server)}, "play");
    ASSERT_TRUE(under_way(w, 0.3));
    played = pid;
  }
  const pid_t pid = played;
  server.reset();
  auto t0 = Clock::now();
  auto r = finish(pid, "play", 10s);
  EXPECT_LT(Clock::now() - t0, 3s);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("connection lost"), std::string::npos) << r.err;
}

TEST_F(CliRobot, StiffnessThenSensorsAndCapture) {
  START_SERVER(server, "0");
  const auto s = server_arg(server);
  auto off = kme({"stiffness", "off", "--server", s});
  ASSERT_EQ(off.code, 0) << off.err;
  kme::client::Connection c;
  ASSERT_TRUE(c.connect("127.0.0.1", server.port(), 5s));
  ASSERT_TRUE(c.hello("cli_robot_test"));
  auto wait_stiffness = [&](auto&& ok) {
    auto end = Clock::now() + 5s;
    while (Clock::now() < end) {
      auto st = c.get_stiffness();
      if (st && ok(*st)) return true;
      std::this_thread::sleep_for(20ms);
    }
    return false;
  };
  EXPECT_TRUE(wait_stiffness([](const std::vector<double>& v) {
    for (double x : v)
      if (x > 1e-6) return false;
    return true;
  }));

  auto sensors = kme({"sensors", "--server", s});
  EXPECT_EQ(sensors.code, 0) << sensors.err;
  auto sensors_json = kme({"sensors", "--json", "--server", s});
  ASSERT_EQ(sensors_json.code, 0) << sensors_json.err;
  EXPECT_TRUE(json::parse(sensors_json.out).is_object()) << sensors_json.out;
  auto pose = capture(server);
  EXPECT_EQ(pose.size(), 22u);

  auto robot = kme::find_robot("nao-rc");
  const int head = robot.robot->chain_index("Head");
  ASSERT_GE(head, 0);
  auto on = kme({"stiffness", "on", "--chain", "Head", "--server", s});
  ASSERT_EQ(on.code, 0) << on.err;
  EXPECT_TRUE(wait_stiffness([&](const std::vector<double>& v) {
    for (std::size_t j = 0; j < v.size(); ++j) {
      bool in_head = robot.robot->joints[j].chain == "Head";
      if (std::abs(v[j] - (in_head ? 1.0 : 0.0)) > 1e-6) return false;
    }
    return true;
  }));
  auto half = kme({"stiffness", "0.5", "--joint", "LShoulderPitch", "--server", s});
  ASSERT_EQ(half.code, 0) << half.err;
  const int ls = robot.robot->index_of("LShoulderPitch");
  EXPECT_TRUE(wait_stiffness([&](const std::vector<double>& v) { return std::abs(v[ls] - 0.5) < 1e-6; }));

  auto bad_chain = kme({"stiffness", "on", "--chain", "Tail", "--server", s});
  EXPECT_EQ(bad_chain.code, 1);
  EXPECT_NE(bad_chain.err.find("Tail"), std::string::npos) << bad_chain.err;
  auto bad_joint = kme({"stiffness", "on", "--joint", "Tail", "--server", s});
  EXPECT_EQ(bad_joint.code, 1);
  EXPECT_NE(bad_joint.err.find("Tail"), std::string::npos) << bad_joint.err;
  EXPECT_EQ(kme({"stiffness", "on", "--chain", "Head", "--joint", "HeadYaw", "--server", s}).code, 2);
  EXPECT_EQ(kme({"stiffness", "1.5", "--server", s}).code, 2);
  EXPECT_EQ(kme({"stiffness", "--server", s}).code, 2);
}

TEST_F(CliRobot, ConnectionRefused) {
  const int port = free_port();
  const std::string addr = "127.0.0.1:" + std::to_string(port);
  const std::string expected = "kme: cannot connect to " + addr + ": connection refused (is kme-server running?)\n";
  for (const auto& args : std::vector<std::vector<std::string>>{{"play", wave, "--server", addr},
                                                                {"capture", "--server", addr},
                                                                {"capture", "--json", "--server", addr},
                                                                {"sensors", "--server", addr},
                                                                {"stiffness", "off", "--server", addr}}) {
    auto r = kme(args);
    EXPECT_EQ(r.code, 1) << args[0];
    EXPECT_EQ(r.err, expected) << args[0];
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
  // the default server is documented
  auto help = kme({"play", "--help"});
  EXPECT_EQ(help.code, 0);
  EXPECT_NE(help.out.find("127.0.0.1:50000"), std::string::npos);
  EXPECT_NE(help.out.find("130"), std::string::npos);
  // a bad address is a usage error
  auto bad = kme({"capture", "--server", "localhost:99999"});
  EXPECT_EQ(bad.code, 2) << bad.err;
  EXPECT_NE(bad.err.find("--server"), std::string::npos) << bad.err;
}

TEST_F(CliRobot, WrongRobotIsRefused) {
  START_SERVER(server, "0");
  // a CSV motion with nao-v6's joints
  auto v6 = kme::find_robot("nao-v6");
  ASSERT_TRUE(v6.robot);
  std::string csv = "time";
  for (const auto& n : v6.robot->joint_names()) csv += "," + n;
  csv += "\n1";
  for (double v : v6.robot->rest_pose()) csv += "," + std::to_string(v);
  csv += "\n";
  std::ofstream(path("v6.csv")) << csv;
  auto r = kme({"play", path("v6.csv"), "--server", server_arg(server)});
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("nao-v6"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("nao-rc"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;

  // a native file naming another robot
  std::ofstream(path("v6.kmotion")) << json{{"format", "kme-motion"},
                                            {"version", 1},
                                            {"robot", "nao-v6"},
                                            {"joints", v6.robot->joint_names()},
                                            {"poses", json::array({json{{"time", 1}, {"values", v6.robot->rest_pose()}}})}}
                                           .dump();
  auto native = kme({"play", path("v6.kmotion"), "--server", server_arg(server)});
  EXPECT_EQ(native.code, 1) << native.err;
  EXPECT_NE(native.err.find("nao-v6"), std::string::npos) << native.err;

  // a missing file
  auto missing = kme({"play", path("nope.kmotion"), "--server", server_arg(server)});
  EXPECT_EQ(missing.code, 1) << missing.err;
  EXPECT_NE(missing.err.find("nope.kmotion"), std::string::npos) << missing.err;
}

}  // namespace

namespace {

// a fleet: one motion on three servers at one agreed moment (docs/protocol.md, Fleets). Each
// server's loop must take it at that moment, not when its upload or request arrived: a server
// reports the wall clock of the cycle that took it, kme play each start after the moment.
TEST_F(CliRobot, PlayOnSeveralServersStartsThemAllAtTheAgreedMoment) {
  START_SERVER(a, "1");
  START_SERVER(b, "1");
  START_SERVER(c, "1");
  auto r = kme({"play", wave, "--time-scale", "0.25", "--server", server_arg(a), "--server", server_arg(b), "--server",
                server_arg(c)});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("3 servers start in"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("clock offsets: " + server_arg(a)), std::string::npos) << r.err;
  // each start after the agreed moment: never before it (beyond the clocks' error, under 0.1 ms on
  // one machine) and within a few loop cycles of it (the request itself arrived 0.5 s earlier)
  static const std::regex start(R"(127\.0\.0\.1:([0-9]+) ([+-][0-9.]+) ms)");
  const auto line = r.err.substr(r.err.find("started after the agreed moment:"));
  std::vector<double> starts;
  for (auto it = std::sregex_iterator(line.begin(), line.end(), start); it != std::sregex_iterator(); ++it)
    starts.push_back(std::stod((*it)[2]));
  ASSERT_EQ(starts.size(), 3u) << r.err;
  for (double s : starts) {
    EXPECT_GE(s, -1.0) << r.err;
    EXPECT_LT(s, 400.0) << r.err;
  }
  std::smatch skew;
  ASSERT_TRUE(std::regex_search(r.err, skew, std::regex(R"(start skew ([0-9.]+) ms)"))) << r.err;
  std::cout << "measured: " << skew[0] << " over three kme-servers on this machine\n";
  // every robot ended where the motion does
  for (const ServerProcess* s : {&a, &b, &c}) expect_pose(capture(*s), final_pose(read_motion(wave)));
}

TEST_F(CliRobot, AFleetStartThatCannotBeKeptIsRefusedAndAStopCancelsOne) {
  START_SERVER(server, "1");
  kme::client::Connection c;
  ASSERT_TRUE(c.connect("127.0.0.1", server.port()));
  ASSERT_TRUE(c.hello("fleet test"));
  ASSERT_TRUE(c.upload_motion(read_motion(wave)));
  auto clock = c.clock_offset();
  ASSERT_TRUE(clock) << clock.error().message();
  const double now = std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  auto past = c.run_motion_at(1, 0, 0.5, now - 1);
  ASSERT_FALSE(past);
  EXPECT_EQ(past.error().code, 409);
  EXPECT_NE(past.error().message().find("has passed"), std::string::npos) << past.error().message();
  auto far = c.run_motion_at(1, 0, 0.5, now + 120);
  ASSERT_FALSE(far);
  EXPECT_NE(far.error().message().find("more than the 60 s a server waits"), std::string::npos);
  // scheduled, then stopped before its time: it never starts
  auto wait = c.run_motion_at(1, 0, 0.5, now + 1);
  ASSERT_TRUE(wait) << wait.error().message();
  EXPECT_GT(*wait, 0.5);
  ASSERT_TRUE(c.stop());
  bool stopped = false;
  kme::testing::eventually([&] {
    auto events = c.poll_events(50ms);
    if (events)
      for (const auto& e : *events) stopped = stopped || kme::client::as_done(e) == std::optional<std::string>("stopped");
    return stopped;
  }, 5s);
  EXPECT_TRUE(stopped);
  // past the moment it was to start: nothing moves
  std::this_thread::sleep_until(std::chrono::system_clock::time_point(
      std::chrono::duration_cast<std::chrono::system_clock::duration>(std::chrono::duration<double>(now + 1.3))));
  auto st = c.status();
  ASSERT_TRUE(st);
  EXPECT_FALSE(st->moving);
}

}  // namespace

#ifdef KME_TEST_DDS
namespace {

// a fleet found on a DDS domain: every kme-server --dds announces itself there (docs/ros2.md)
TEST_F(CliRobot, PlayOnEveryServerAnnouncedOnADdsDomain) {
  kme::testing::dds_on_loopback_only();
  const std::string domain = std::to_string(kme::testing::private_dds_domain());
  std::vector<std::unique_ptr<ServerProcess>> fleet;
  for (int i = 0; i < 3; ++i) {
    auto args = ideal("1");
    args.insert(args.end(), {"--dds", "--domain", domain});
    fleet.push_back(std::make_unique<ServerProcess>(args));
    ASSERT_TRUE(fleet.back()->ok()) << fleet.back()->first_line();
  }
  auto r = kme({"play", wave, "--time-scale", "0.25", "--dds-domain", domain, "--discover", "3"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("found on DDS domain " + domain + ": "), std::string::npos) << r.err;
  for (const auto& s : fleet) EXPECT_NE(r.err.find(server_arg(*s)), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("completed on 3 servers"), std::string::npos) << r.err;
  // nobody on another domain: said, with what to check
  auto none = kme({"play", wave, "--dds-domain", "231", "--discover", "0.5"});
  EXPECT_EQ(none.code, 1) << none.err;
  EXPECT_NE(none.err.find("no kme-server announced itself within 0.5 s"), std::string::npos) << none.err;
}

}  // namespace
#endif  // KME_TEST_DDS
