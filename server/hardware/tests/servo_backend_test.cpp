// The dynamixel and feetech backends against the servo bus emulator (kme-emu servo on a pty):
// the bytes they send (checked against packets written out by hand from the protocol facts and
// the e-manual's own examples), start-up checks, faults, and a motion reaching the servos.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "emu_process.hpp"
#include "kme/robot.hpp"
#include "kme/runtime/control_loop.hpp"
#include "kme/server/hardware_backends.hpp"
#include "kme/servo/packets.hpp"

namespace kme::hwtest {
namespace {

using kme::server::ControlLoop;
using kme::server::LoopOptions;
using kme::server::Snapshot;

RobotDescription robot_on(const std::string& name, const std::string& backend, const std::string& device) {
  auto loaded = find_robot(name);
  EXPECT_TRUE(loaded.robot) << loaded.diagnostics.to_string();
  RobotDescription r = *loaded.robot;
  // a busy test machine may hold a process back for tens of milliseconds: wait longer for a
  // reply and for a lost servo than a robot would (robots keep the defaults, docs/hardware.md)
  for (auto& h : r.hardware)
    if (h.backend == backend) {
      h.device = device;
      h.parameters["timeout_us"] = "60000";
      h.parameters["fault_after"] = "6";
    }
  return r;
}

HardwareInfo& block(RobotDescription& r, const std::string& backend) {
  for (auto& h : r.hardware)
    if (h.backend == backend) return h;
  ADD_FAILURE() << "no block " << backend;
  return r.hardware.front();
}

// the hex of a 2.0 packet: header, id, length, then `body` (instruction and parameters), then CRC
std::string dxl2(std::uint8_t id, const std::vector<std::uint8_t>& body) {
  std::vector<std::uint8_t> p = {0xFF, 0xFF, 0xFD, 0x00, id, static_cast<std::uint8_t>(body.size() + 2),
                                 static_cast<std::uint8_t>((body.size() + 2) >> 8)};
  p.insert(p.end(), body.begin(), body.end());
  const std::uint16_t crc = kme::servo::crc16(p);  // checked against the e-manual in servo_packets_test
  p.push_back(static_cast<std::uint8_t>(crc));
  p.push_back(static_cast<std::uint8_t>(crc >> 8));
  return hex_bytes(p);
}

// the hex of a 1.0 / Feetech packet: FF FF id len body checksum
std::string dxl1(std::uint8_t id, const std::vector<std::uint8_t>& body) {
  std::vector<std::uint8_t> p = {0xFF, 0xFF, id, static_cast<std::uint8_t>(body.size() + 1)};
  p.insert(p.end(), body.begin(), body.end());
  unsigned sum = 0;
  for (std::size_t i = 2; i < p.size(); ++i) sum += p[i];
  p.push_back(static_cast<std::uint8_t>(~sum));
  return hex_bytes(p);
}

std::vector<std::uint8_t> le32(std::uint32_t v) {
  return {static_cast<std::uint8_t>(v), static_cast<std::uint8_t>(v >> 8), static_cast<std::uint8_t>(v >> 16),
          static_cast<std::uint8_t>(v >> 24)};
}

bool contains(const std::vector<std::string>& all, const std::string& p) {
  return std::find(all.begin(), all.end(), p) != all.end();
}

// "id 3 ... goal 2374 present 2374 ..." of the emulator's state file
struct ServoState {
  int torque = -1, goal = 0, present = 0, temp = 0;
};
ServoState servo_state(const fs::path& file, int id) {
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::string k, model;
    int got = -1;
    ServoState st;
    s >> k >> got >> k >> model >> k >> st.torque >> k >> st.goal >> k >> st.present;
    if (got == id) return st;
  }
  return {};
}

LoopOptions real_time() {
  LoopOptions o;
  o.time_factor = 1;
  return o;
}

std::unique_ptr<ControlLoop> start(const RobotDescription& r, const std::string& backend, std::string* error) {
  std::string e;
  auto hw = kme::server::make_hardware(backend, &e);
  EXPECT_TRUE(hw) << e;
  auto loop = std::make_unique<ControlLoop>(r, std::move(hw), real_time());
  if (!loop->start(error)) return nullptr;
  return loop;
}

TEST(DynamixelBackend, Op3StartsAndRunsWithTheProtocolsPackets) {
  ScratchDir dir;
  EmuProcess emu({"servo", "--protocol", "2", "--robot", "op3", "--log", (dir.path / "bus.log").string()}, dir.path);
  ASSERT_TRUE(emu.ok()) << emu.stop();
  RobotDescription r = robot_on("op3", "dynamixel", emu.device());
  std::string error;
  auto loop = start(r, "dynamixel", &error);
  ASSERT_TRUE(loop) << error;
  loop->wait_cycles(25);
  loop->stop();
  emu.stop();
  const auto rx = packets(dir.path / "bus.log", "rx");
  ASSERT_GT(rx.size(), 60u);
  // start-up: PING of every id, the first exactly the e-manual's example
  EXPECT_EQ(rx[0], "FF FF FD 00 01 03 00 01 19 4E");
  for (int id = 1; id <= 20; ++id) EXPECT_TRUE(contains(rx, dxl2(static_cast<std::uint8_t>(id), {0x01}))) << id;
  // torque off (EEPROM writes need it), then Return Delay Time (9) := 0 for each
  const std::vector<std::uint8_t> all_ids = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20};
  std::vector<std::uint8_t> torque_off = {0x83, 64, 0, 1, 0};
  for (auto id : all_ids) torque_off.insert(torque_off.end(), {id, 0});
  EXPECT_TRUE(contains(rx, dxl2(0xFE, torque_off)));
  EXPECT_TRUE(contains(rx, dxl2(1, {0x03, 9, 0, 0})));
  EXPECT_TRUE(contains(rx, dxl2(20, {0x03, 9, 0, 0})));
  // Present Position (132, 4 bytes) of id 1: the e-manual's READ example
  EXPECT_TRUE(contains(rx, "FF FF FD 00 01 07 00 02 84 00 04 00 1D 15"));
  // every cycle: SYNC READ of Present Load .. Position (126, 10 bytes) and, every 10th, up to
  // the temperature (126 .. 146, 21 bytes)
  std::vector<std::uint8_t> fast = {0x82, 126, 0, 10, 0}, slow = {0x82, 126, 0, 21, 0};
  fast.insert(fast.end(), all_ids.begin(), all_ids.end());
  slow.insert(slow.end(), all_ids.begin(), all_ids.end());
  const auto n_fast = std::count(rx.begin(), rx.end(), dxl2(0xFE, fast));
  const auto n_slow = std::count(rx.begin(), rx.end(), dxl2(0xFE, slow));
  EXPECT_GE(n_fast, 20);
  EXPECT_GE(n_slow, 2);
  // torque on and Goal PWM (100) at 885 (stiffness 1) once, SYNC WRITE of the goals every cycle:
  // every servo at 2048 (joint angle 0, the rest pose)
  std::vector<std::uint8_t> torque_on = {0x83, 64, 0, 1, 0}, pwm = {0x83, 100, 0, 2, 0}, goals = {0x83, 116, 0, 4, 0};
  for (auto id : all_ids) {
    torque_on.insert(torque_on.end(), {id, 1});
    pwm.insert(pwm.end(), {id, 0x75, 0x03});
    goals.push_back(id);
    for (auto b : le32(2048)) goals.push_back(b);
  }
  EXPECT_EQ(std::count(rx.begin(), rx.end(), dxl2(0xFE, torque_on)), 1);
  EXPECT_EQ(std::count(rx.begin(), rx.end(), dxl2(0xFE, pwm)), 1);
  EXPECT_GE(std::count(rx.begin(), rx.end(), dxl2(0xFE, goals)), 25);
}

TEST(DynamixelBackend, ATargetReachesTheServoInItsSteps) {
  ScratchDir dir;
  const fs::path state = dir.path / "state";
  EmuProcess emu({"servo", "--protocol", "2", "--robot", "op3", "--state", state.string()}, dir.path);
  ASSERT_TRUE(emu.ok()) << emu.stop();
  RobotDescription r = robot_on("op3", "dynamixel", emu.device());
  std::string error;
  auto loop = start(r, "dynamixel", &error);
  ASSERT_TRUE(loop) << error;
  const int roll = r.index_of("r_sho_roll");
  PoseValues p(r.size());
  p[static_cast<std::size_t>(roll)] = 0.5;
  loop->go_to(p, 0.3);
  loop->wait_cycles(80);
  const Snapshot s = loop->snapshot();
  loop->stop();
  emu.stop();
  // 4096 steps per turn, 2048 at 0 rad: 0.5 rad is 2048 + 325.95 -> 2374
  const ServoState st = servo_state(state, 3);
  EXPECT_EQ(st.goal, 2374);
  EXPECT_EQ(st.present, 2374);
  EXPECT_EQ(st.torque, 1);
  EXPECT_NEAR(s.position[static_cast<std::size_t>(roll)], (2374 - 2048) * 2 * M_PI / 4096, 1e-9);
  EXPECT_EQ(s.fault_count, 0u) << s.last_fault;
}

// the goals of one servo in every SYNC WRITE of Goal Position (116, 4 bytes) the bus carried
std::vector<int> goals_of(const std::vector<std::string>& rx, int id) {
  std::vector<int> out;
  const std::string head = "FF FF FD 00 FE ";
  for (const auto& p : rx) {
    if (p.rfind(head, 0) != 0) continue;
    std::vector<int> b;
    std::istringstream in(p);
    for (std::string x; in >> x;) b.push_back(std::stoi(x, nullptr, 16));
    // header(4) id(1) length(2) instruction 0x83, address 116, size 4, then id + 4 bytes each
    if (b.size() < 12 || b[7] != 0x83 || b[8] != 116 || b[9] != 0 || b[10] != 4) continue;
    for (std::size_t i = 12; i + 5 <= b.size(); i += 5)
      if (b[i] == id) out.push_back(b[i + 1] | b[i + 2] << 8 | b[i + 3] << 16 | b[i + 4] << 24);
  }
  return out;
}

TEST(DynamixelBackend, AServoStartingBeyondItsLimitsIsBroughtBackNeverJumped) {
  // r_hip_yaw (id 7, limits -0.785..1.571 rad) found at -1.50 rad: torque on moves nothing, then
  // the goals come back to -0.785 within the joint's velocity limit per cycle
  ScratchDir dir;
  EmuProcess emu({"servo", "--protocol", "2", "--robot", "op3", "--at", "r_hip_yaw=-1.5", "--log",
                  (dir.path / "bus.log").string()},
                 dir.path);
  ASSERT_TRUE(emu.ok()) << emu.stop();
  RobotDescription r = robot_on("op3", "dynamixel", emu.device());
  std::string error;
  auto loop = start(r, "dynamixel", &error);
  ASSERT_TRUE(loop) << error;
  loop->wait_cycles(80);
  loop->stop();
  emu.stop();
  const auto goals = goals_of(packets(dir.path / "bus.log", "rx"), 7);
  ASSERT_GT(goals.size(), 40u);
  const double per_rad = 4096 / (2 * M_PI);
  const int found = static_cast<int>(std::lround(2048 - 1.5 * per_rad)), limit = static_cast<int>(std::lround(2048 - 0.785398 * per_rad));
  // the first goal is the measured position (activation's goal := present, before torque on)
  EXPECT_NEAR(goals[0], found, 1);
  // then each cycle at most the velocity limit (4.817 rad/s x 10 ms) further, towards the limit
  // only; the first cycle's only its acceleration limit's (100 rad/s^2 x 10 ms x 10 ms)
  const double most = 4.817 * 0.01 * per_rad + 1;
  EXPECT_LE(goals[1] - goals[0], 100 * 0.01 * 0.01 * per_rad + 1);
  for (std::size_t i = 1; i < goals.size(); ++i) {
    EXPECT_GE(goals[i], goals[i - 1]) << "cycle " << i;
    EXPECT_LE(goals[i] - goals[i - 1], most) << "cycle " << i;
  }
  EXPECT_EQ(goals.back(), limit);
}

TEST(DynamixelBackend, AnImpossiblePositionRefusesStartUpAndMovesNothing) {
  // Present Position (132) kept at INT32_MIN: it overflowed the angle (signed) and would have been
  // the first target; start-up is refused naming the servo, and no goal is written
  ScratchDir dir;
  EmuProcess emu({"servo", "--protocol", "2", "--robot", "op3", "--register", "7:132=00000080", "--log",
                  (dir.path / "bus.log").string()},
                 dir.path);
  ASSERT_TRUE(emu.ok()) << emu.stop();
  RobotDescription r = robot_on("op3", "dynamixel", emu.device());
  std::string error;
  auto loop = start(r, "dynamixel", &error);
  EXPECT_FALSE(loop);
  EXPECT_NE(error.find("servo 7 (r_hip_yaw) reports an impossible position -2147483648 (its range is 0..4095)"),
            std::string::npos)
      << error;
  emu.stop();
  EXPECT_TRUE(goals_of(packets(dir.path / "bus.log", "rx"), 7).empty());
}

TEST(DynamixelBackend, ByteStuffedStatusPacketsAreUnstuffed) {
  ScratchDir dir;
  // id 7's Present Current -1 and Present Velocity -3: bytes FF FF FD FF FF FF, which a 2.0 servo
  // must send as FF FF FD FD FF FF FF
  EmuProcess emu({"servo", "--protocol", "2", "--robot", "op3", "--register", "7:126=FFFFFDFFFFFF", "--log",
                  (dir.path / "bus.log").string()},
                 dir.path);
  ASSERT_TRUE(emu.ok()) << emu.stop();
  RobotDescription r = robot_on("op3", "dynamixel", emu.device());
  std::string error;
  auto loop = start(r, "dynamixel", &error);
  ASSERT_TRUE(loop) << error;
  loop->wait_cycles(15);
  const Snapshot s = loop->snapshot();
  loop->stop();
  emu.stop();
  const auto tx = packets(dir.path / "bus.log", "tx");
  const auto stuffed = std::count_if(tx.begin(), tx.end(), [](const std::string& p) {
    return p.rfind("FF FF FD 00 07 ", 0) == 0 && p.find("55 00 FF FF FD FD FF FF FF") != std::string::npos;
  });
  EXPECT_GE(stuffed, 10);
  const int yaw = r.index_of("r_hip_yaw");
  EXPECT_DOUBLE_EQ(s.position[static_cast<std::size_t>(yaw)], 0.0);  // the bytes after them are read right
  EXPECT_NEAR(sensor(*loop, s, "current.r_hip_yaw"), -0.00269, 1e-12);
  EXPECT_EQ(s.fault_count, 0u) << s.last_fault;
}

TEST(DynamixelBackend, RefusesToStartNamingTheServosMissing) {
  ScratchDir dir;
  EmuProcess emu({"servo", "--protocol", "2", "--robot", "op3", "--fault", "4:missing", "--fault", "17:missing"},
                 dir.path);
  ASSERT_TRUE(emu.ok()) << emu.stop();
  RobotDescription r = robot_on("op3", "dynamixel", emu.device());
  std::string error;
  EXPECT_FALSE(start(r, "dynamixel", &error));
  EXPECT_NE(error.find("no answer from servo id(s) 4 (l_sho_roll), 17 (r_ank_roll)"), std::string::npos) << error;
  EXPECT_NE(error.find("kme servo scan"), std::string::npos) << error;
}

TEST(DynamixelBackend, RefusesAnotherModelThanTheDescriptionSays) {
  ScratchDir dir;
  EmuProcess emu({"servo", "--protocol", "2", "--robot", "op3"}, dir.path);
  ASSERT_TRUE(emu.ok()) << emu.stop();
  RobotDescription r = robot_on("op3", "dynamixel", emu.device());
  for (auto& j : block(r, "dynamixel").joints)
    if (j.name == "head_tilt") j.model = "XL430-W250";
  std::string error;
  EXPECT_FALSE(start(r, "dynamixel", &error));
  EXPECT_NE(error.find("id 20 (head_tilt) is XM430-W350 model 1020, the description says XL430-W250 (1060)"),
            std::string::npos)
      << error;
}

TEST(DynamixelBackend, AnotherBaudRateFindsNobody) {
  ScratchDir dir;
  EmuProcess emu({"servo", "--protocol", "2", "--robot", "op3", "--baud", "57600"}, dir.path);
  ASSERT_TRUE(emu.ok()) << emu.stop();
  RobotDescription r = robot_on("op3", "dynamixel", emu.device());  // 1 Mbaud
  block(r, "dynamixel").parameters["timeout_us"] = "3000";
  std::string error;
  EXPECT_FALSE(start(r, "dynamixel", &error));
  EXPECT_NE(error.find("no answer from servo id(s) 1 (r_sho_pitch), 2 (l_sho_pitch)"), std::string::npos) << error;
}

TEST(DynamixelBackend, TooSlowABusForThePeriodIsRefused) {
  ScratchDir dir;
  EmuProcess emu({"servo", "--protocol", "2", "--robot", "op3", "--baud", "57600"}, dir.path);
  ASSERT_TRUE(emu.ok()) << emu.stop();
  RobotDescription r = robot_on("op3", "dynamixel", emu.device());
  block(r, "dynamixel").baud = 57600;
  std::string error;
  EXPECT_FALSE(start(r, "dynamixel", &error));
  EXPECT_NE(error.find("20 servos at 57600 baud need"), std::string::npos) << error;
  EXPECT_NE(error.find("lower --rate to"), std::string::npos) << error;
}

// a fault begins while a motion runs: counted, named, the motion stops, the robot holds
void expect_fault(const std::string& fault, const std::string& text, const std::string& counter = "") {
  ScratchDir dir;
  const fs::path state = dir.path / "state";
  EmuProcess emu({"servo", "--protocol", "2", "--robot", "op3", "--fault", fault, "--state", state.string()}, dir.path);
  ASSERT_TRUE(emu.ok()) << emu.stop();
  RobotDescription r = robot_on("op3", "dynamixel", emu.device());
  block(r, "dynamixel").parameters["status_every"] = "2";
  std::string error;
  auto loop = start(r, "dynamixel", &error);
  ASSERT_TRUE(loop) << error;
  PoseValues p(r.size());
  p[static_cast<std::size_t>(r.index_of("head_pan"))] = 1.0;
  const auto id = loop->go_to(p, 4.0);
  Snapshot s;
  for (int i = 0; i < 300 && loop->snapshot().fault_count == 0; ++i) loop->wait_cycles(1);
  loop->wait_cycles(5);
  s = loop->snapshot();
  EXPECT_GE(s.fault_count, 1u);
  EXPECT_NE(s.last_fault.find(text), std::string::npos) << s.last_fault;
  EXPECT_TRUE(s.safe_state);
  EXPECT_FALSE(s.moving);
  ASSERT_GE(s.end_count, 1u);
  EXPECT_EQ(s.ends[0].plan_id, id);
  EXPECT_EQ(s.ends[0].how, kme::server::PlanEnd::stopped);
  if (!counter.empty()) {
    EXPECT_GT(sensor(*loop, s, counter), 0.0);
  }
  // the others hold with torque, at the pose reached
  const double held = s.target[static_cast<std::size_t>(r.index_of("head_pan"))];
  EXPECT_GT(held, 0.0);
  EXPECT_LT(held, 1.0);
  loop->wait_cycles(20);
  EXPECT_DOUBLE_EQ(loop->snapshot().target[static_cast<std::size_t>(r.index_of("head_pan"))], held);
  loop->stop();
  emu.stop();
  EXPECT_EQ(servo_state(state, 19).torque, 1);
}

TEST(DynamixelBackend, AServoThatStopsAnsweringIsAFault) {
  expect_fault("3:missing@1", "servo 3 (r_sho_roll) stopped answering (no reply", "bus.timeouts");
}

TEST(DynamixelBackend, AnOverheatingServoIsAFault) {
  expect_fault("5:overheat@1", "servo 5 (r_el) reports overheating (torque is off until a reboot)");
}

TEST(DynamixelBackend, CorruptRepliesAreCountedAndAFault) {
  expect_fault("9:corrupt@1", "servo 9 (r_hip_roll) stopped answering (bad checksums", "bus.checksum_errors");
}

TEST(DynamixelBackend, RareDroppedRepliesAreCountedNotFaults) {
  ScratchDir dir;
  EmuProcess emu({"servo", "--protocol", "2", "--robot", "op3", "--fault", "11:drop=0.2"}, dir.path);
  ASSERT_TRUE(emu.ok()) << emu.stop();
  RobotDescription r = robot_on("op3", "dynamixel", emu.device());
  block(r, "dynamixel").parameters["fault_after"] = "20";
  std::string error;
  auto loop = start(r, "dynamixel", &error);
  ASSERT_TRUE(loop) << error;
  loop->wait_cycles(100);
  const Snapshot s = loop->snapshot();
  loop->stop();
  EXPECT_GT(sensor(*loop, s, "bus.timeouts"), 3.0);
  EXPECT_EQ(s.fault_count, 0u) << s.last_fault;
}

TEST(DynamixelBackend, Protocol1BioloidWithAReadPerServo) {
  ScratchDir dir;
  const fs::path state = dir.path / "state";
  EmuProcess emu({"servo", "--protocol", "1", "--robot", "bioloid-a", "--log", (dir.path / "bus.log").string(),
                  "--state", state.string()},
                 dir.path);
  ASSERT_TRUE(emu.ok()) << emu.stop();
  RobotDescription r = robot_on("bioloid-a", "dynamixel", emu.device());
  std::string error;
  auto loop = start(r, "dynamixel", &error);
  ASSERT_TRUE(loop) << error;
  PoseValues p(r.size());
  p[static_cast<std::size_t>(r.index_of("l_el"))] = -0.5;
  loop->go_to(p, 0.3);
  loop->wait_cycles(80);
  const Snapshot s = loop->snapshot();
  loop->stop();
  emu.stop();
  EXPECT_EQ(s.fault_count, 0u) << s.last_fault;
  const auto rx = packets(dir.path / "bus.log", "rx");
  ASSERT_GT(rx.size(), 50u);
  EXPECT_EQ(rx[0], "FF FF 01 02 01 FB");            // PING id 1, the e-manual's example
  EXPECT_TRUE(contains(rx, "FF FF 01 04 02 00 02 F6"));  // its model number (0, 2 bytes)
  EXPECT_TRUE(contains(rx, dxl1(18, {0x03, 5, 0})));   // Return Delay Time := 0
  // per servo each cycle: READ of Present Position .. Temperature (36, 8 bytes)
  EXPECT_GE(std::count(rx.begin(), rx.end(), "FF FF 01 04 02 24 08 CC"), 50);
  EXPECT_GE(std::count(rx.begin(), rx.end(), dxl1(18, {0x02, 36, 8})), 50);
  // AX-12A: 1023 steps over 300 degrees, 512 at 0: -0.5 rad is 512 - 97.7 -> 414
  EXPECT_EQ(servo_state(state, 6).goal, 414);
  std::vector<std::uint8_t> goals = {0x83, 30, 2};
  for (int id = 1; id <= 18; ++id) {
    const int g = id == 6 ? 414 : 512;
    goals.insert(goals.end(), {static_cast<std::uint8_t>(id), static_cast<std::uint8_t>(g), static_cast<std::uint8_t>(g >> 8)});
  }
  EXPECT_TRUE(contains(rx, dxl1(0xFE, goals)));
}

TEST(FeetechBackend, So101WithSyncReadAndSyncWrite) {
  ScratchDir dir;
  const fs::path state = dir.path / "state";
  EmuProcess emu({"servo", "--protocol", "feetech", "--robot", "so101", "--log", (dir.path / "bus.log").string(),
                  "--state", state.string()},
                 dir.path);
  ASSERT_TRUE(emu.ok()) << emu.stop();
  RobotDescription r = robot_on("so101", "feetech", emu.device());
  std::string error;
  auto loop = start(r, "feetech", &error);
  ASSERT_TRUE(loop) << error;
  PoseValues p(r.size());
  p[static_cast<std::size_t>(r.index_of("wrist_flex"))] = -0.4;
  loop->go_to(p, 0.3);
  loop->wait_cycles(80);
  const Snapshot s = loop->snapshot();
  loop->stop();
  emu.stop();
  EXPECT_EQ(s.fault_count, 0u) << s.last_fault;
  const auto rx = packets(dir.path / "bus.log", "rx");
  ASSERT_GT(rx.size(), 20u);
  EXPECT_EQ(rx[0], dxl1(1, {0x01}));            // PING
  EXPECT_TRUE(contains(rx, dxl1(1, {0x02, 3, 2})));  // its model number (3, 2 bytes)
  // every cycle: SYNC READ of Present Position .. Temperature (56, 8 bytes) from ids 1..6
  EXPECT_GE(std::count(rx.begin(), rx.end(), dxl1(0xFE, {0x82, 56, 8, 1, 2, 3, 4, 5, 6})), 50);
  // -0.4 rad: 2048 - 260.8 -> 1787, little-endian
  EXPECT_EQ(servo_state(state, 4).goal, 1787);
  std::vector<std::uint8_t> goals = {0x83, 42, 2};
  for (int id = 1; id <= 6; ++id) {
    const int g = id == 4 ? 1787 : 2048;
    goals.insert(goals.end(), {static_cast<std::uint8_t>(id), static_cast<std::uint8_t>(g), static_cast<std::uint8_t>(g >> 8)});
  }
  EXPECT_TRUE(contains(rx, dxl1(0xFE, goals)));
  EXPECT_NEAR(s.position[static_cast<std::size_t>(r.index_of("wrist_flex"))], (1787 - 2048) * 2 * M_PI / 4096, 1e-9);
}

TEST(ServoBackends, ConfigurationMistakesAreNamedWithTheirLine) {
  RobotDescription r = robot_on("op3", "dynamixel", "/nonexistent/ttyUSB9");
  std::string error;
  EXPECT_FALSE(start(r, "dynamixel", &error));
  EXPECT_NE(error.find("cannot open serial port /nonexistent/ttyUSB9"), std::string::npos) << error;
  block(r, "dynamixel").protocol = "3.0";
  EXPECT_FALSE(start(r, "dynamixel", &error));
  EXPECT_NE(error.find("op3.robot.xml:"), std::string::npos) << error;
  EXPECT_NE(error.find("protocol \"3.0\""), std::string::npos) << error;
  r = robot_on("op3", "dynamixel", "/dev/null");
  block(r, "dynamixel").joints.front().model = "AX-12A";  // a 1.0 servo on a 2.0 bus
  EXPECT_FALSE(start(r, "dynamixel", &error));
  EXPECT_NE(error.find("a AX-12A speaks Dynamixel 1.0"), std::string::npos) << error;
  r = robot_on("op3", "dynamixel", "/dev/null");
  block(r, "dynamixel").joints.pop_back();
  EXPECT_FALSE(start(r, "dynamixel", &error));
  EXPECT_NE(error.find("no servo for joint(s) head_tilt"), std::string::npos) << error;
  r = robot_on("op3", "dynamixel", "/dev/null");
  block(r, "dynamixel").parameters["speed"] = "9";
  EXPECT_FALSE(start(r, "dynamixel", &error));
  EXPECT_NE(error.find("unknown <param name=\"speed\">"), std::string::npos) << error;
  // no block at all
  RobotDescription nao = find_robot("nao-rc").robot.value();
  EXPECT_FALSE(start(nao, "dynamixel", &error));
  EXPECT_NE(error.find("has no <hardware backend=\"dynamixel\"> block"), std::string::npos) << error;
}

TEST(FeetechBackend, ThroughAnEchoingAdapterItRunsAsWithout) {
  ScratchDir dir;
  EmuProcess emu({"servo", "--protocol", "feetech", "--robot", "so101", "--echo"}, dir.path);
  ASSERT_TRUE(emu.ok()) << emu.stop();
  RobotDescription r = robot_on("so101", "feetech", emu.device());
  std::string error;
  auto loop = start(r, "feetech", &error);
  ASSERT_TRUE(loop) << error;
  PoseValues p(r.size());
  p[static_cast<std::size_t>(r.index_of("wrist_flex"))] = -0.4;
  loop->go_to(p, 0.3);
  loop->wait_cycles(80);
  const Snapshot s = loop->snapshot();
  loop->stop();
  emu.stop();
  EXPECT_EQ(s.fault_count, 0u) << s.last_fault;
  EXPECT_NEAR(s.position[static_cast<std::size_t>(r.index_of("wrist_flex"))], (1787 - 2048) * 2 * M_PI / 4096, 1e-9);
}

}  // namespace
}  // namespace kme::hwtest
