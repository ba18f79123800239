// ROBOTIS OP3 / Darwin-OP action files (.bin): read as ROBOTIS's action module plays them. Every
// file here is built byte by byte from the format's facts (docs/formats.md), none is ROBOTIS's.
#include <cmath>
#include <numbers>
#include <random>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "kme/formats/format_registry.hpp"
#include "kme/formats/motion_file.hpp"
#include "test_util.hpp"

namespace kme {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

const MotionFormat robotis("robotis");
constexpr double kCycle = 0.008;  // s, the action module's control cycle

// an action file: 256 pages of 512 bytes, each blank as ROBOTIS's editor makes it (time base,
// repeat 1, speed 32, accel 32, gains 0x55, every position INVALID, no steps); each change seals
// its page (the checksum: the page's 512 bytes sum to 0xFF)
class ActionFile {
 public:
  ActionFile() : bytes_(256 * 512, '\0') {
    for (int p = 0; p < 256; ++p) blank(p);
  }
  const std::string& bytes() const { return bytes_; }
  void set(int page, std::size_t offset, unsigned value) {
    raw(page, offset) = static_cast<char>(value);
    seal(page);
  }
  void name(int page, const std::string& name) {
    for (std::size_t i = 0; i < 14; ++i) raw(page, i) = i < name.size() ? name[i] : '\0';
    seal(page);
  }
  void steps(int page, unsigned n) { set(page, 20, n); }
  void repeat(int page, unsigned n) { set(page, 15, n); }
  void schedule(int page, unsigned s) { set(page, 16, s); }
  void speed(int page, unsigned s) { set(page, 22, s); }
  void accel(int page, unsigned a) { set(page, 24, a); }
  void next(int page, unsigned n) { set(page, 25, n); }
  void position(int page, int step, int id, unsigned value) {
    const std::size_t at = 64 + static_cast<std::size_t>(step) * 64 + 2 * static_cast<std::size_t>(id);
    raw(page, at) = static_cast<char>(value & 0xff);
    raw(page, at + 1) = static_cast<char>(value >> 8);
    seal(page);
  }
  void timing(int page, int step, unsigned time, unsigned pause = 0) {
    raw(page, 64 + static_cast<std::size_t>(step) * 64 + 62) = static_cast<char>(pause);
    set(page, 64 + static_cast<std::size_t>(step) * 64 + 63, time);
  }
  // a page of `n` steps, each of time 30, r_knee (id 13) at 2048 + 100 * (step + 1)
  void motion(int page, const std::string& name, int n = 1) {
    this->name(page, name);
    steps(page, static_cast<unsigned>(n));
    for (int s = 0; s < n; ++s) {
      timing(page, s, 30);
      position(page, s, 13, 2048 + 100 * static_cast<unsigned>(s + 1));
    }
  }
  void break_checksum(int page) { raw(page, 31) = static_cast<char>(raw(page, 31) + 1); }
  char& raw(int page, std::size_t offset) { return bytes_[static_cast<std::size_t>(page) * 512 + offset]; }

 private:
  void blank(int page) {
    for (std::size_t i = 0; i < 512; ++i) raw(page, i) = 0;
    raw(page, 15) = 1;
    raw(page, 16) = 0x0a;
    raw(page, 22) = 32;
    raw(page, 24) = 32;
    for (std::size_t g = 0; g < 31; ++g) raw(page, 32 + g) = 0x55;
    for (int s = 0; s < 7; ++s)
      for (int id = 0; id < 31; ++id) raw(page, 64 + s * 64 + 2 * id + 1) = 0x40;
    seal(page);
  }
  void seal(int page) {
    raw(page, 31) = 0;
    unsigned sum = 0;
    for (std::size_t i = 0; i < 512; ++i) sum += static_cast<unsigned char>(raw(page, i));
    raw(page, 31) = static_cast<char>((0xff - (sum & 0xff)) & 0xff);
  }
  std::string bytes_;
};

MotionReadResult read(const ActionFile& f, const std::string& motion = "", const RobotDescription* robot = nullptr) {
  MotionReadOptions options;
  options.motion = motion;
  return read_motion_text(f.bytes(), robotis, "motion_4095.bin", robot, options);
}

std::optional<double> at(const MotionReadResult& r, const Pose& p, const char* joint) {
  const int j = r.robot->index_of(joint);
  EXPECT_GE(j, 0) << joint;
  return p.values[static_cast<std::size_t>(j)];
}

double rad(unsigned tick) { return (static_cast<double>(tick) - 2048.0) * std::numbers::pi / 2048.0; }

TEST(RobotisAction, IsRegisteredAsAContainer) {
  const auto& info = format_info(robotis);
  EXPECT_EQ(info.name, "robotis");
  EXPECT_EQ(format_from_name("op3-action"), robotis);
  EXPECT_EQ(format_from_path("data/motion_4095.bin"), robotis);
  EXPECT_TRUE(info.holds_many);
  EXPECT_TRUE(info.writes);
  EXPECT_EQ(info.title, "ROBOTIS action file");
}

TEST(RobotisAction, ReadsAPageAsTheActionModulePlaysIt) {
  ActionFile f;
  f.name(81, "f_get_up");
  f.steps(81, 3);
  f.speed(81, 48);
  // step 0: time 30 at speed 48 is 45 cycles, plus the 3 the player spends between its sections;
  // pause 10 is (10 << 5) / 48 = 6 cycles, plus the one leaving it
  f.timing(81, 0, 30, 10);
  f.position(81, 0, 1, 3081);
  f.position(81, 0, 2, 1015);
  f.position(81, 0, 19, 2048);
  f.position(81, 0, 20, 0);
  // step 1: only r_sho_pitch, at the top of the range; no pause
  f.timing(81, 1, 120);
  f.position(81, 1, 1, 4095);
  // step 2: 1 tick at speed 48 has no room for the ramps: the player skips the move (3 cycles)
  f.timing(81, 2, 1);
  f.position(81, 2, 1, 2048);
  auto r = read(f);
  ASSERT_TRUE(r.motion) << r.diagnostics.to_string();
  EXPECT_FALSE(r.diagnostics.has_errors()) << r.diagnostics.to_string();
  EXPECT_THAT(r.motions_in_file, ElementsAre("f_get_up"));
  ASSERT_TRUE(r.robot);
  EXPECT_EQ(r.robot->name, "op3");
  EXPECT_EQ(r.choice, RobotChoice::named_by_file);
  const auto& p = r.motion->poses;
  ASSERT_EQ(p.size(), 4u);
  EXPECT_EQ(p[0].name, "f_get_up step 0");
  EXPECT_EQ(p[1].name, "f_get_up step 0 pause");
  EXPECT_EQ(p[3].name, "f_get_up step 2");
  EXPECT_NEAR(p[0].time, 48 * kCycle, 1e-12);
  EXPECT_NEAR(p[1].time, 7 * kCycle, 1e-12);
  EXPECT_NEAR(p[2].time, ((120 * 48 >> 5) + 3) * kCycle, 1e-12);
  EXPECT_NEAR(p[3].time, 3 * kCycle, 1e-12);
  for (const auto& pose : p) EXPECT_EQ(pose.interpolation, Interpolation::linear);
  // tick 2048 is 0 rad, pi/2048 rad a tick, in the op3's own direction
  EXPECT_DOUBLE_EQ(*at(r, p[0], "r_sho_pitch"), rad(3081));
  EXPECT_DOUBLE_EQ(*at(r, p[0], "l_sho_pitch"), rad(1015));
  EXPECT_DOUBLE_EQ(*at(r, p[0], "head_pan"), 0.0);
  EXPECT_DOUBLE_EQ(*at(r, p[0], "head_tilt"), -std::numbers::pi);
  EXPECT_DOUBLE_EQ(*at(r, p[2], "r_sho_pitch"), 2047 * std::numbers::pi / 2048);
  // INVALID joints are unset; the pause holds the step's values
  EXPECT_FALSE(at(r, p[0], "r_knee"));
  EXPECT_FALSE(at(r, p[2], "l_sho_pitch"));
  EXPECT_EQ(p[1].values, p[0].values);
  // the gains are said once
  EXPECT_THAT(r.diagnostics.to_string(), HasSubstr("P gains (pgain"));
}

TEST(RobotisAction, WithoutRampsAStepMovesForItsTime) {
  ActionFile f;
  f.motion(3, "plain", 2);
  f.accel(3, 0);
  f.timing(3, 0, 1);  // 1 cycle: with no ramps it still moves
  f.timing(3, 1, 0);  // time 0 is 1 cycle too
  auto r = read(f);
  ASSERT_TRUE(r.motion) << r.diagnostics.to_string();
  ASSERT_EQ(r.motion->poses.size(), 2u);
  EXPECT_NEAR(r.motion->poses[0].time, 4 * kCycle, 1e-12);
  EXPECT_NEAR(r.motion->poses[1].time, 4 * kCycle, 1e-12);
}

TEST(RobotisAction, ASpeedBaseStepLastsAsLongAsItsLargestMove) {
  ActionFile f;
  f.motion(7, "slow", 2);
  f.schedule(7, 0);
  // from the rest pose (2048) to 2148: 100 * 40 / (30 * 3) = 44 cycles; then 100 more: 44 again
  auto r = read(f);
  ASSERT_TRUE(r.motion) << r.diagnostics.to_string();
  ASSERT_EQ(r.motion->poses.size(), 2u);
  EXPECT_NEAR(r.motion->poses[0].time, (44 + 3) * kCycle, 1e-12);
  EXPECT_NEAR(r.motion->poses[1].time, (44 + 3) * kCycle, 1e-12);
  EXPECT_THAT(r.diagnostics.to_string(), HasSubstr("page 7 (slow) is speed base"));
  EXPECT_THAT(r.diagnostics.to_string(), HasSubstr("measured it from the rest pose"));
  // a joint that stays where it is takes no time but the player's own cycles
  f.position(7, 1, 13, 2148);
  auto still = read(f);
  ASSERT_TRUE(still.motion);
  EXPECT_NEAR(still.motion->poses[1].time, 3 * kCycle, 1e-12);
}

TEST(RobotisAction, RepeatAndNextPlayAsTheModulePlaysThem) {
  ActionFile f;
  f.motion(10, "wave", 2);
  f.repeat(10, 2);
  f.next(10, 11);
  f.motion(11, "wave_end", 1);
  f.position(11, 0, 5, 1000);
  auto r = read(f, "wave");
  ASSERT_TRUE(r.motion) << r.diagnostics.to_string();
  EXPECT_FALSE(r.diagnostics.has_errors()) << r.diagnostics.to_string();
  std::vector<std::string> names;
  for (const auto& p : r.motion->poses) names.push_back(p.name);
  EXPECT_THAT(names, ElementsAre("wave step 0", "wave step 1", "wave step 0 (repeat 2)", "wave step 1 (repeat 2)",
                                 "wave_end step 0"));
  EXPECT_DOUBLE_EQ(*at(r, r.motion->poses[4], "r_el"), rad(1000));
  // a chain into an empty page, or one failing its checksum, ends there, said
  f.next(11, 12);
  auto empty = read(f, "wave");
  EXPECT_EQ(empty.motion->poses.size(), 5u);
  EXPECT_THAT(empty.diagnostics.to_string(), HasSubstr("page 11 (wave_end): its next page 12 is empty, so the motion ends there"));
  f.motion(12, "broken");
  f.break_checksum(12);
  auto broken = read(f, "wave");
  EXPECT_EQ(broken.motion->poses.size(), 5u);
  EXPECT_THAT(broken.diagnostics.to_string(), HasSubstr("its next page 12 fails its checksum"));
}

TEST(RobotisAction, AChainThatLoopsIsAnErrorNamingIt) {
  ActionFile f;
  f.motion(20, "a", 1);
  f.next(20, 21);
  f.motion(21, "b", 1);
  f.next(21, 20);
  auto r = read(f, "a");
  ASSERT_TRUE(r.motion);
  EXPECT_EQ(r.motion->poses.size(), 2u);  // each page once
  EXPECT_THAT(r.diagnostics.first_error(),
              HasSubstr("page 21 (b): its next page is 20, so the chain 20 -> 21 -> 20 loops: ROBOTIS's player plays it "
                        "until stopped"));
  f.next(21, 21);
  auto self = read(f, "b");
  EXPECT_THAT(self.diagnostics.first_error(), HasSubstr("page 21 (b): its next page is itself, so the chain 21 -> 21 loops"));
  for (const auto& d : self.diagnostics.all()) EXPECT_EQ(d.line, 0);
}

TEST(RobotisAction, AMotionIsChosenByNameOrPageNumber) {
  ActionFile f;
  f.motion(5, "sit");
  f.motion(7, "");
  f.motion(9, "sit");  // a name taken before: ROBOTIS plays the first; this one is "page 9"
  f.motion(11, "12");  // a name that reads as a number is not used as one
  f.motion(13, "get_up\n");  // ROBOTIS's editor keeps the line end (its own motion_4095.bin does)
  f.position(7, 0, 13, 1111);
  auto any = read(f);
  EXPECT_FALSE(any.motion);
  EXPECT_THAT(any.motions_in_file, ElementsAre("sit", "page 7", "page 9", "page 11", "get_up"));
  EXPECT_THAT(any.diagnostics.first_error(),
              HasSubstr("this file holds 5 motions: sit, page 7, page 9, page 11, get_up; say which with --motion NAME"));
  EXPECT_TRUE(read(f, "get_up").motion);
  EXPECT_EQ(read(f, "sit").motion->poses[0].name, "sit step 0");
  auto seven = read(f, "7");
  ASSERT_TRUE(seven.motion);
  EXPECT_EQ(seven.motion->poses[0].name, "page 7 step 0");
  EXPECT_DOUBLE_EQ(*at(seven, seven.motion->poses[0], "r_knee"), rad(1111));
  EXPECT_TRUE(read(f, "page 9").motion);
  EXPECT_TRUE(read(f, "page 11").motion);
  EXPECT_THAT(read(f, "stand").diagnostics.first_error(),
              HasSubstr("no motion 'stand' in this file; it holds sit, page 7, page 9, page 11, get_up; say which with --motion"));
  EXPECT_THAT(read(f, "0").diagnostics.first_error(), HasSubstr("no page 0 to play"));
  EXPECT_THAT(read(f, "256").diagnostics.first_error(), HasSubstr("no page 256 to play: pages 1..255"));
  EXPECT_THAT(read(f, "12").diagnostics.first_error(), HasSubstr("page 12 is empty (no steps)"));
  // one motion in the file needs no name; none is an error
  ActionFile one;
  one.motion(200, "only");
  EXPECT_TRUE(read(one).motion);
  EXPECT_THAT(read(ActionFile()).diagnostics.first_error(), HasSubstr("no motions: every page 1..255 is empty"));
  // many: the first 20, then the count
  ActionFile many;
  for (int p = 1; p <= 25; ++p) many.motion(p, "m" + std::to_string(p));
  auto listed = read(many);
  EXPECT_EQ(listed.motions_in_file.size(), 25u);
  EXPECT_THAT(listed.diagnostics.first_error(), HasSubstr("m19, m20, ... (25 in all); say which with --motion NAME"));
}

TEST(RobotisAction, BadPagesAreErrorsNamingPageAndStep) {
  const auto first_error = [](const ActionFile& f, const std::string& motion) {
    auto r = read(f, motion);
    for (const auto& d : r.diagnostics.all()) EXPECT_EQ(d.line, 0) << d.to_string();
    return r.diagnostics.first_error();
  };
  ActionFile f;
  f.motion(4, "kick", 2);
  f.position(4, 1, 13, 5000);
  f.position(4, 1, 14, 0x8000);
  EXPECT_THAT(first_error(f, "kick"), HasSubstr("motion_4095.bin: error: page 4 (kick) step 1: r_knee (id 13) is 5000 "
                                                "(and 1 more), outside the servo's 0..4095; left unset"));
  f.steps(4, 8);
  EXPECT_THAT(first_error(f, "4"), HasSubstr("page 4 (kick): stepnum 8, more than the 7 steps a page holds"));
  f.steps(4, 1);
  f.speed(4, 0);
  EXPECT_THAT(first_error(f, "kick"), HasSubstr("page 4 (kick): speed 0 (the player divides by it)"));
  f.speed(4, 32);
  f.schedule(4, 3);
  EXPECT_THAT(first_error(f, "kick"), HasSubstr("page 4 (kick): schedule 3 is neither speed base (0) nor time base (10)"));
  f.schedule(4, 0x0a);
  // a page failing its checksum is no motion of the file; asked for by number, it is read with an error
  f.break_checksum(4);
  auto r = read(f, "4");
  EXPECT_TRUE(r.motions_in_file.empty());
  ASSERT_TRUE(r.motion);
  EXPECT_EQ(r.motion->poses.size(), 1u);
  EXPECT_THAT(r.diagnostics.first_error(), HasSubstr("page 4 (kick): its 512 bytes sum to 0, not 255"));
  EXPECT_THAT(r.diagnostics.first_error(), HasSubstr("takes such a page for empty and does not play it"));
}

TEST(RobotisAction, TheFixtureReadsFromDiskByNameAndNumber) {
  // testing/data/foreign/op3-actions.bin: stand (1), wave (2, 3 times, then 3), wave_end (3),
  // sit_slow (10, speed base), and page 20 failing its checksum
  const std::string file = kme::testing::fixture("foreign/op3-actions.bin");
  MotionReadOptions wave;
  wave.motion = "wave";
  auto r = read_motion_file(file, nullptr, std::nullopt, wave);
  ASSERT_TRUE(r.motion) << r.diagnostics.to_string();
  EXPECT_FALSE(r.diagnostics.has_errors()) << r.diagnostics.to_string();
  EXPECT_THAT(r.motions_in_file, ElementsAre("stand", "wave", "wave_end", "sit_slow"));
  const auto& p = r.motion->poses;
  ASSERT_EQ(p.size(), 8u);  // 3 x 2 steps, wave_end's step and its pause
  EXPECT_EQ(p[5].name, "wave step 1 (repeat 3)");
  EXPECT_NEAR(p[0].time, 43 * kCycle, 1e-12);
  EXPECT_NEAR(p[6].time, 63 * kCycle, 1e-12);
  EXPECT_NEAR(p[7].time, 21 * kCycle, 1e-12);
  EXPECT_DOUBLE_EQ(*at(r, p[0], "r_sho_roll"), rad(1348));
  EXPECT_DOUBLE_EQ(*at(r, p[6], "r_el"), 0.0);
  // speed base at speed 24: 600 ticks at (30 * 24) >> 5 = 22 is 363 cycles, then 300 ticks 181
  MotionReadOptions sit;
  sit.motion = "10";
  auto slow = read_motion_file(file, nullptr, std::nullopt, sit);
  ASSERT_TRUE(slow.motion) << slow.diagnostics.to_string();
  ASSERT_EQ(slow.motion->poses.size(), 3u);
  EXPECT_NEAR(slow.motion->poses[0].time, 366 * kCycle, 1e-12);
  EXPECT_NEAR(slow.motion->poses[1].time, 184 * kCycle, 1e-12);
  EXPECT_NEAR(slow.motion->poses[2].time, 14 * kCycle, 1e-12);  // pause (10 << 5) / 24 = 13, and one
  MotionReadOptions broken;
  broken.motion = "page 20";
  EXPECT_THAT(read_motion_file(file, nullptr, std::nullopt, broken).diagnostics.first_error(),
              HasSubstr("op3-actions.bin: error: page 20 (broken): its 512 bytes sum to 0, not 255"));
}

TEST(RobotisAction, AFileOfAnotherSizeIsRefused) {
  for (std::size_t size : {0u, 1u, 131071u, 131073u, 262144u}) {
    auto r = read_motion_text(std::string(size, '\0'), robotis, "x.bin", nullptr);
    EXPECT_FALSE(r.motion);
    EXPECT_THAT(r.diagnostics.first_error(), HasSubstr("must be exactly 131,072 bytes: 256 pages of 512; is this a ROBOTIS "
                                                       "action file?"));
  }
  EXPECT_THAT(read_motion_text("abc", robotis, "x.bin", nullptr).diagnostics.first_error(), HasSubstr("x.bin: error: is 3 bytes"));
}

TEST(RobotisAction, TorqueOffAndUnknownIdsAreUnsetAndSaidOnce) {
  ActionFile f;
  f.motion(30, "limp", 2);
  f.position(30, 0, 3, 0x2000 | 2100);
  f.position(30, 1, 3, 0x2000);
  f.position(30, 0, 25, 2048);
  f.position(30, 1, 0, 2048);
  auto r = read(f);
  ASSERT_TRUE(r.motion);
  EXPECT_FALSE(r.diagnostics.has_errors()) << r.diagnostics.to_string();
  EXPECT_FALSE(at(r, r.motion->poses[0], "r_sho_roll"));
  const std::string said = r.diagnostics.to_string();
  EXPECT_THAT(said, HasSubstr("page 30 (limp) step 0: r_sho_roll (id 3) is marked torque off"));
  EXPECT_THAT(said, HasSubstr("page 30 (limp) step 0: id 25 holds 2048, but robot op3 has no joint for that id"));
  EXPECT_EQ(r.diagnostics.warning_count(), 3u) << said;  // and the gains
}

TEST(RobotisAction, TheGivenRobotIsReadForByJointNames) {
  ActionFile f;
  f.motion(1, "m");
  const auto op3 = test::bundled("op3");
  auto given = read(f, "", &op3);
  ASSERT_TRUE(given.motion);
  EXPECT_EQ(given.choice, RobotChoice::given);
  // a robot with some of the joints: the others are dropped, said
  RobotDescription legs = op3;
  legs.name = "op3-legs";
  std::erase_if(legs.joints, [](const Joint& j) { return j.name.find("sho") != std::string::npos || j.name == "r_el"; });
  auto part = read(f, "", &legs);
  ASSERT_TRUE(part.motion) << part.diagnostics.to_string();
  EXPECT_EQ(part.motion->joints, legs.joint_names());
  EXPECT_DOUBLE_EQ(*at(part, part.motion->poses[0], "r_knee"), rad(2148));
  EXPECT_THAT(part.diagnostics.to_string(), HasSubstr("robot op3-legs has no r_sho_pitch, l_sho_pitch, r_sho_roll, "
                                                      "l_sho_roll, r_el: those servo ids are not kept"));
  // a robot with none of them is an error
  const auto nao = test::bundled("nao-rc");
  EXPECT_THAT(read(f, "", &nao).diagnostics.first_error(), HasSubstr("robot nao-rc has none of the OP3's joints"));
}

// an op3 motion of poses (time, value of every joint or of one)
Pose pose_of(const RobotDescription& robot, double time, std::optional<double> all, const char* joint = nullptr,
             double value = 0) {
  Pose p;
  p.time = time;
  p.values.assign(robot.size(), all);
  if (joint) p.values[static_cast<std::size_t>(robot.index_of(joint))] = value;
  return p;
}

TEST(RobotisAction, AWrittenMotionIsPageOneOfAFreshFileAndReadsBack) {
  const auto op3 = test::bundled("op3");
  Motion m = test::empty_motion(op3);
  m.poses = {pose_of(op3, 0.504, 0.1), pose_of(op3, 0.2, 0.1), pose_of(op3, 4.0, std::nullopt, "r_knee", 1.0)};
  m.poses[0].name = "crouch";
  auto w = write_motion_text(m, &op3, robotis);
  ASSERT_FALSE(w.diagnostics.has_errors()) << w.diagnostics.to_string();
  ASSERT_EQ(w.text.size(), 131072u);
  // page 1: accel 0 (constant speed), 3 steps, no next; the hold is step 0's pause (24 cycles and one leaving it)
  const auto byte = [&](std::size_t at) { return static_cast<unsigned char>(w.text[at]); };
  EXPECT_EQ(byte(512 + 20), 3u);
  EXPECT_EQ(byte(512 + 24), 0u);
  EXPECT_EQ(byte(512 + 25), 0u);
  EXPECT_EQ(byte(512 + 64 + 62), 24u);
  EXPECT_EQ(byte(512 + 64 + 63), 60u);  // 63 cycles: time 60 and the player's 3
  auto back = read_motion_text(w.text, robotis, "back.bin", &op3);
  ASSERT_TRUE(back.motion) << back.diagnostics.to_string();
  EXPECT_FALSE(back.diagnostics.has_errors()) << back.diagnostics.to_string();
  EXPECT_THAT(back.motions_in_file, ElementsAre("page 1"));
  const auto& p = back.motion->poses;
  ASSERT_EQ(p.size(), 4u);  // the 4 s transition is two steps of 2 s
  EXPECT_NEAR(p[0].time, 0.504, 1e-12);
  EXPECT_NEAR(p[1].time, 0.2, 1e-12);
  EXPECT_NEAR(p[2].time, 2.0, 1e-12);
  EXPECT_NEAR(p[3].time, 2.0, 1e-12);
  EXPECT_NEAR(*at(back, p[0], "l_el"), 0.1, std::numbers::pi / 4096);
  EXPECT_NEAR(*at(back, p[2], "r_knee"), 0.55, std::numbers::pi / 2048);  // half way, linear
  EXPECT_NEAR(*at(back, p[3], "r_knee"), 1.0, std::numbers::pi / 4096);
  EXPECT_FALSE(at(back, p[3], "l_el"));  // unset stays unset (INVALID)
  EXPECT_THAT(w.losses, ::testing::Contains(HasSubstr("the names of 1 pose")));
  EXPECT_THAT(w.losses, ::testing::Contains(HasSubstr("rounded to the servo's ticks")));
  EXPECT_THAT(w.losses, ::testing::Contains(HasSubstr("1 transition longer than 2.064 s (split into linear steps")));
}

TEST(RobotisAction, WritingChainsPagesAndSaysWhatItCannotHold) {
  const auto op3 = test::bundled("op3");
  Motion m = test::empty_motion(op3);
  for (int i = 0; i < 10; ++i) m.poses.push_back(pose_of(op3, 0.1, std::nullopt, "head_pan", 0.01 * i));
  m.poses[3].time = 0;  // shorter than a step
  m.poses[4].values[0] = 9.0;  // beyond the servo's range
  auto w = write_motion_text(m, &op3, robotis);
  ASSERT_FALSE(w.diagnostics.has_errors()) << w.diagnostics.to_string();
  EXPECT_EQ(static_cast<unsigned char>(w.text[512 + 25]), 2u);  // page 1's next is page 2
  EXPECT_EQ(static_cast<unsigned char>(w.text[1024 + 20]), 3u);
  auto back = read_motion_text(w.text, robotis, "back.bin", &op3, MotionReadOptions{.motion = "1"});
  ASSERT_TRUE(back.motion) << back.diagnostics.to_string();
  EXPECT_EQ(back.motion->poses.size(), 10u);
  EXPECT_DOUBLE_EQ(*at(back, back.motion->poses[4], "r_sho_pitch"), rad(4095));
  EXPECT_THAT(w.losses, ::testing::Contains(HasSubstr("1 value outside the servo's 0..4095 ticks (clamped)")));
  EXPECT_THAT(w.losses, ::testing::Contains(HasSubstr("exact times (9 times rounded to 8 ms control cycles)")));
  EXPECT_THAT(w.losses, ::testing::Contains(HasSubstr("1 transition shorter than 32 ms (written 32 ms long")));
  // more steps than a file holds, joints of another robot, kinds without a robot: nothing written
  for (int i = 0; i < 1800; ++i) m.poses.push_back(pose_of(op3, 0.1, std::nullopt, "head_pan", 0.001 * (i % 2)));
  EXPECT_THAT(write_motion_text(m, &op3, robotis).diagnostics.first_error(), HasSubstr("more than the 1,785 steps"));
  const auto nao = test::bundled("nao-rc");
  Motion other = test::empty_motion(nao);
  other.poses = {pose_of(nao, 1.0, 0.0)};
  EXPECT_THAT(write_motion_text(other, &nao, robotis).diagnostics.first_error(), HasSubstr("none of the OP3's joints"));
  Motion smooth = test::empty_motion(op3);
  smooth.poses = {pose_of(op3, 1.0, 0.0), pose_of(op3, 1.0, 0.5)};
  smooth.poses[1].interpolation = Interpolation::cubic;
  EXPECT_THAT(write_motion_text(smooth, nullptr, robotis).diagnostics.first_error(), HasSubstr("say --robot"));
  auto resampled = write_motion_text(smooth, &op3, robotis);
  ASSERT_FALSE(resampled.diagnostics.has_errors()) << resampled.diagnostics.to_string();
  EXPECT_THAT(resampled.diagnostics.to_string(), HasSubstr("resampled"));
}

// the pages whose bytes differ between two files
std::vector<int> changed_pages(const std::string& a, const std::string& b) {
  std::vector<int> out;
  for (int p = 0; p < 256; ++p)
    if (a.compare(static_cast<std::size_t>(p) * 512, 512, b, static_cast<std::size_t>(p) * 512, 512) != 0) out.push_back(p);
  return out;
}

WriteResult write_into(const std::string& bytes, const std::string& name, const Motion& m, const RobotDescription& robot) {
  return motion_format_registry().find(robotis)->write_into(bytes, "motion_4095.bin", name, m, &robot);
}

TEST(RobotisAction, WritingIntoAFileReplacesOnePageAndKeepsEveryOther) {
  const auto op3 = test::bundled("op3");
  ActionFile f;
  f.motion(1, "stand", 2);
  f.motion(2, "wave", 3);
  f.next(2, 3);
  f.motion(3, "wave_end", 1);
  f.set(2, 26, 9);  // its exit page
  f.motion(9, "wave_stop", 1);
  f.set(2, 32, 0x20);  // its first P gain
  auto wave = read(f, "wave", &op3);
  ASSERT_TRUE(wave.motion) << wave.diagnostics.to_string();
  ASSERT_EQ(wave.motion->poses.size(), 4u);  // its three steps and wave_end's
  Motion slower = *wave.motion;
  for (auto& p : slower.poses) p.time = std::round(p.time * 2 / kCycle) * kCycle;
  auto w = write_into(f.bytes(), "wave", slower, op3);
  ASSERT_FALSE(w.diagnostics.has_errors()) << w.diagnostics.to_string();
  // page 2 alone changes: 4 steps fit in it; its name, exit and gains are kept, its next now 0
  EXPECT_EQ(changed_pages(f.bytes(), w.text), (std::vector<int>{2}));
  EXPECT_EQ(w.text.substr(1024, 4), "wave");
  EXPECT_EQ(static_cast<unsigned char>(w.text[1024 + 26]), 9u);
  EXPECT_EQ(static_cast<unsigned char>(w.text[1024 + 32]), 0x20u);
  EXPECT_EQ(static_cast<unsigned char>(w.text[1024 + 25]), 0u);
  EXPECT_THAT(w.diagnostics.to_string(), HasSubstr("motion 'wave' written into page 2; the file's other 3 motions"));
  EXPECT_THAT(w.diagnostics.to_string(), HasSubstr("the pages its next chain played before (from page 3) are kept"));
  // it reads back as written; wave_end is as it was
  auto back = read_motion_text(w.text, robotis, "back.bin", &op3, MotionReadOptions{.motion = "wave"});
  ASSERT_TRUE(back.motion) << back.diagnostics.to_string();
  ASSERT_EQ(back.motion->poses.size(), slower.poses.size());
  for (std::size_t i = 0; i < slower.poses.size(); ++i) {
    EXPECT_NEAR(back.motion->poses[i].time, slower.poses[i].time, 1e-9) << i;
    EXPECT_EQ(back.motion->poses[i].values, slower.poses[i].values) << i;  // ticks in, ticks out
  }
  EXPECT_EQ(read(f, "wave_end", &op3).motion->poses, read_motion_text(w.text, robotis, "b", &op3,
                                                                       MotionReadOptions{.motion = "wave_end"}).motion->poses);
}

TEST(RobotisAction, WritingIntoAFileAddsAMotionAndChainsFreePages) {
  const auto op3 = test::bundled("op3");
  ActionFile f;
  f.motion(1, "stand", 1);
  f.motion(2, "walk", 1);
  f.next(2, 4);   // page 4 is played after walk: not free
  f.set(5, 26, 6);  // page 6 is page 5's exit: not free
  Motion m = test::empty_motion(op3);
  for (int i = 0; i < 9; ++i) m.poses.push_back(pose_of(op3, 0.2, std::nullopt, "head_pan", 0.05 * i));
  auto w = write_into(f.bytes(), "nod", m, op3);
  ASSERT_FALSE(w.diagnostics.has_errors()) << w.diagnostics.to_string();
  // 9 steps: the first free page (3) named nod, chained to the next free one (5)
  EXPECT_EQ(changed_pages(f.bytes(), w.text), (std::vector<int>{3, 5}));
  EXPECT_EQ(w.text.substr(3 * 512, 4), std::string("nod\0", 4));
  EXPECT_EQ(static_cast<unsigned char>(w.text[3 * 512 + 25]), 5u);
  EXPECT_THAT(w.diagnostics.to_string(), HasSubstr("motion 'nod' added as page 3 (then 5, free pages chained by next)"));
  auto back = read_motion_text(w.text, robotis, "back.bin", &op3, MotionReadOptions{.motion = "nod"});
  ASSERT_TRUE(back.motion) << back.diagnostics.to_string();
  EXPECT_EQ(back.motion->poses.size(), 9u);
  // what cannot be written is said and nothing is
  EXPECT_THAT(write_into(f.bytes(), "a_name_too_long", m, op3).diagnostics.first_error(), HasSubstr("cannot name a new page"));
  EXPECT_THAT(write_into(f.bytes().substr(0, 1000), "nod", m, op3).diagnostics.first_error(),
              HasSubstr("not 131,072"));
}

TEST(RobotisAction, TheLongestChainStopsAtTheValueLimit) {
  // 255 pages of 7 steps with pauses, each played 255 times, chained: 910,350 poses of 20 joints
  ActionFile f;
  for (int p = 1; p <= 255; ++p) {
    f.steps(p, 7);
    f.repeat(p, 255);
    f.next(p, p < 255 ? static_cast<unsigned>(p + 1) : 0);
    for (int s = 0; s < 7; ++s) f.timing(p, s, 255, 255);
  }
  auto r = read(f, "1");
  ASSERT_TRUE(r.motion);
  EXPECT_THAT(r.diagnostics.first_error(), HasSubstr("joint values"));
  EXPECT_EQ(r.motion->poses.size(), max_motion_values / 20);
}

TEST(RobotisAction, HostileBytesNeverCrashOrMakeNaN) {
  std::mt19937 random(20240611);
  const auto check = [](const MotionReadResult& r) {
    if (!r.motion) return;
    for (const auto& p : r.motion->poses) {
      ASSERT_TRUE(std::isfinite(p.time) && p.time >= 0) << p.name;
      for (const auto& v : p.values) {
        if (v) {
          ASSERT_TRUE(std::isfinite(*v)) << p.name;
        }
      }
    }
  };
  for (int round = 0; round < 40; ++round) {
    ActionFile f;
    // random bytes, then some pages sealed so that they are read
    for (int p = 0; p < 256; ++p)
      for (std::size_t i = 0; i < 512; ++i) f.raw(p, i) = static_cast<char>(random());
    for (int p = 1; p < 256; p += 1 + static_cast<int>(random() % 4)) {
      f.steps(p, random() % 9);
      f.next(p, random() % 256);
    }
    auto r = read(f);
    check(r);
    for (std::size_t m = 0; m < r.motions_in_file.size() && m < 8; ++m) check(read(f, r.motions_in_file[m]));
    for (const char* name : {"1", "page 255", "255", "\xff\xfe", ""}) check(read(f, name));
  }
}

}  // namespace
}  // namespace kme
