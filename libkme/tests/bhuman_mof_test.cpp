// B-Human .mof motion nets: read as B-Human's MofCompiler and SpecialActions take them.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "kme/formats/motion_file.hpp"
#include "kme/testing/fixtures.hpp"
#include "test_util.hpp"

namespace kme {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using test::bundled;

const MotionFormat mof("mof");
constexpr double deg = std::numbers::pi / 180.0;

std::optional<double> value(const MotionReadResult& r, const Pose& p, const char* joint) {
  const int j = r.robot->index_of(joint);
  EXPECT_GE(j, 0) << joint;
  return j < 0 ? std::nullopt : p.values[static_cast<std::size_t>(j)];
}

// a data line of 26 joint cells, Int and Dur
std::string data_line(const std::string& cell, int mode, const std::string& dur) {
  std::string line;
  for (int c = 0; c < 26; ++c) line += cell + " ";
  return line + std::to_string(mode) + " " + dur + "\n";
}

TEST(BhumanMof, ReadsDegreesLabelsJumpsAndSaysWhatItCannotKeep) {
  const std::string file = kme::testing::fixture("foreign/sit-down.mof");
  auto r = read_motion_file(file, nullptr);
  ASSERT_TRUE(r.motion) << r.diagnostics.to_string();
  EXPECT_FALSE(r.diagnostics.has_errors()) << r.diagnostics.to_string();
  // the Nao with the file's 26 joints
  ASSERT_TRUE(r.robot);
  EXPECT_EQ(r.robot->name, "nao-academics");
  EXPECT_EQ(r.motion->robot, "nao-academics");
  EXPECT_EQ(r.choice, RobotChoice::value_count);
  EXPECT_THAT(r.robot_note, HasSubstr("nao-academics"));
  // three data lines: interpolate 1500 ms, a jump held 400 ms (two poses), interpolate + deShake 250 ms
  const auto& p = r.motion->poses;
  ASSERT_EQ(p.size(), 4u);
  EXPECT_EQ(p[0].name, "start");
  EXPECT_EQ(p[0].source_line, 9);
  EXPECT_DOUBLE_EQ(p[0].time, 1.5);
  EXPECT_DOUBLE_EQ(p[1].time, 0.0);
  EXPECT_EQ(p[1].source_line, 10);
  EXPECT_DOUBLE_EQ(p[2].time, 0.4);
  EXPECT_EQ(p[2].source_line, 10);
  EXPECT_EQ(p[2].values, p[1].values);  // the hold
  EXPECT_DOUBLE_EQ(p[3].time, 0.25);
  for (const auto& pose : p) EXPECT_EQ(pose.interpolation, Interpolation::linear);
  // degrees to radians, the hands too: 0 closed, 57.2957 (1 rad) open
  EXPECT_NEAR(*value(r, p[0], "HeadPitch"), 10 * deg, 1e-12);
  EXPECT_NEAR(*value(r, p[0], "LElbowYaw"), -30 * deg, 1e-12);
  EXPECT_NEAR(*value(r, p[0], "RWristYaw"), 45 * deg, 1e-12);
  EXPECT_NEAR(*value(r, p[0], "LKneePitch"), 60 * deg, 1e-12);
  EXPECT_EQ(*value(r, p[0], "LHand"), 0.0);
  EXPECT_NEAR(*value(r, p[0], "RHand"), 1.0, 1e-5);
  EXPECT_LE(*value(r, p[0], "RHand"), 1.0);
  // '*' and '-' are unset joints
  EXPECT_FALSE(value(r, p[1], "HeadYaw"));
  EXPECT_FALSE(value(r, p[1], "LShoulderRoll"));
  EXPECT_NEAR(*value(r, p[1], "LShoulderPitch"), 45 * deg, 1e-12);
  EXPECT_FALSE(value(r, p[3], "LKneePitch"));
  // RHipYawPitch is LHipYawPitch's motor: the file's -12 gives way to LHipYawPitch's -10
  EXPECT_NEAR(*value(r, p[1], "RHipYawPitch"), -10 * deg, 1e-12);
  // comment lines are the motion's comment, less the column header
  EXPECT_THAT(r.motion->comment, HasSubstr("Written for KME's tests"));
  EXPECT_THAT(r.motion->comment, HasSubstr("a comment of the other kind"));
  EXPECT_THAT(r.motion->comment, Not(HasSubstr("LHYP")));
  const std::string said = r.diagnostics.to_string();
  EXPECT_THAT(said, HasSubstr("sit-down.mof:8: warning: 1 stiffness line kept as the stiffness of the pose after each, "
                              "but not their ramp times"));
  EXPECT_THAT(said, HasSubstr("sit-down.mof:10: warning: 16 joint values '-' (off): the joint is limp (stiffness 0)"));
  EXPECT_THAT(said, HasSubstr("sit-down.mof:10: warning: 1 jump line (Int bit 0 clear): each is a 0 s pose"));
  EXPECT_THAT(said, HasSubstr("sit-down.mof:11: warning: 1 line with deShake (Int bit 1) not kept"));
  EXPECT_THAT(said, HasSubstr("sit-down.mof:10: warning: 1 line gives RHipYawPitch (RHYP) another value than LHipYawPitch"));
  EXPECT_THAT(said, HasSubstr("sit-down.mof:14: warning: 2 transitions not kept: a .mof is a motion net"));
  EXPECT_THAT(said, HasSubstr("sit-down.mof:14: warning: 'transition sitDown sitDown repeat' loops back to label repeat "
                              "(line 13): B-Human holds the pose reached there while sitDown is requested; KME ends the motion there"));
  EXPECT_THAT(said, Not(HasSubstr("those columns are not kept")));  // every column has its joint
  EXPECT_THAT(said, Not(HasSubstr("never plays")));
}

TEST(BhumanMof, AStiffnessLineIsTheNextPosesStiffnessAndOffIsLimpUntilTheNextValue) {
  auto r = read_motion_file(kme::testing::fixture("foreign/sit-down.mof"), nullptr);
  ASSERT_TRUE(r.motion) << r.diagnostics.to_string();
  const auto& p = r.motion->poses;
  ASSERT_EQ(p.size(), 4u);
  const auto stiffness = [&](const Pose& pose, const char* joint) {
    const int j = r.robot->index_of(joint);
    return static_cast<std::size_t>(j) < pose.stiffness.size() ? pose.stiffness[static_cast<std::size_t>(j)] : std::nullopt;
  };
  // `stiffness * * 50 x 12 * ...`: the arms and hands at 0.5 from the first pose on; '*' unchanged
  for (const char* arm : {"LShoulderPitch", "LElbowRoll", "LHand", "RWristYaw", "RHand"}) EXPECT_EQ(stiffness(p[0], arm), 0.5) << arm;
  for (const char* other : {"HeadYaw", "HeadPitch", "LKneePitch", "RAnkleRoll"}) EXPECT_FALSE(stiffness(p[0], other)) << other;
  // the jump line's '-' joints are limp, its hold changes nothing
  for (const char* off : {"LShoulderRoll", "LElbowRoll", "RShoulderRoll", "RElbowRoll"}) EXPECT_EQ(stiffness(p[1], off), 0.0) << off;
  EXPECT_FALSE(stiffness(p[1], "LShoulderPitch"));
  EXPECT_FALSE(p[2].has_stiffness());
  // the last line lets the legs go ('*' arms stay as they were: the off ones limp)
  for (const char* leg : {"LHipYawPitch", "RHipYawPitch", "LKneePitch", "RAnkleRoll"}) EXPECT_EQ(stiffness(p[3], leg), 0.0) << leg;
  EXPECT_FALSE(stiffness(p[3], "LElbowRoll"));
  // a value after '-' stiffens the joint again, to what the stiffness line said (else 1)
  std::string text = "label start\nstiffness";
  for (int c = 0; c < 26; ++c) text += c == 2 ? " 70" : " *";
  text += " 10\n";
  std::string off_line, back_line;
  for (int c = 0; c < 26; ++c) {
    off_line += c == 2 || c == 3 ? "- " : "0 ";
    back_line += "0 ";
  }
  text += off_line + "1 100\n" + back_line + "1 100\n";
  auto again = read_motion_text(text, mof, "again.mof", nullptr);
  ASSERT_TRUE(again.motion) << again.diagnostics.to_string();
  ASSERT_EQ(again.motion->poses.size(), 2u);
  const auto& q = again.motion->poses;
  const int lsp = again.robot->index_of("LShoulderPitch"), lsr = again.robot->index_of("LShoulderRoll");
  EXPECT_EQ(q[0].stiffness[static_cast<std::size_t>(lsp)], 0.0);  // off wins over the stiffness line's 0.7
  EXPECT_EQ(q[0].stiffness[static_cast<std::size_t>(lsr)], 0.0);
  EXPECT_EQ(q[1].stiffness[static_cast<std::size_t>(lsp)], 0.7);
  EXPECT_EQ(q[1].stiffness[static_cast<std::size_t>(lsr)], 1.0);
  EXPECT_FALSE(q[1].stiffness[static_cast<std::size_t>(again.robot->index_of("HeadYaw"))]);
}

TEST(BhumanMof, ARepeatIsSaidAndLinesBHumanNeverReachesAreReadInFileOrder) {
  auto r = read_motion_file(kme::testing::fixture("foreign/wave.mof"), nullptr);
  ASSERT_TRUE(r.motion) << r.diagnostics.to_string();
  EXPECT_FALSE(r.diagnostics.has_errors()) << r.diagnostics.to_string();
  const auto& p = r.motion->poses;
  ASSERT_EQ(p.size(), 4u);
  EXPECT_EQ(p[0].name, "start");
  EXPECT_EQ(p[1].name, "again");
  EXPECT_EQ(p[2].name, "");
  EXPECT_EQ(p[3].source_line, 11);
  EXPECT_NEAR(*value(r, p[2], "RShoulderRoll"), 0.0, 1e-12);
  EXPECT_FALSE(value(r, p[2], "LShoulderPitch"));
  const std::string said = r.diagnostics.to_string();
  // without motion_id the motion is named by its file, as B-Human names it
  EXPECT_THAT(said, HasSubstr("wave.mof:9: warning: 'transition wave wave again' loops back to label again (line 6): "
                              "B-Human repeats the 2 data lines after it while wave is requested; KME plays them once"));
  EXPECT_THAT(said, HasSubstr("wave.mof:11: warning: 1 line that B-Human never plays (the first follows the "
                              "'transition allMotions' on line 10 with no label between); KME reads them in file order"));
  // a data line before the first label: B-Human's compiler refuses the file; KME reads it
  auto early = read_motion_text(data_line("0", 1, "100"), mof, "early.mof", nullptr);
  ASSERT_TRUE(early.motion);
  EXPECT_EQ(early.motion->poses.size(), 1u);
  EXPECT_THAT(early.diagnostics.to_string(), HasSubstr("early.mof:1: warning: 1 line that B-Human never plays (the "
                                                       "first comes before the first label"));
}

TEST(BhumanMof, EachBadLineIsSaidWithItsLineAndTheRestIsRead) {
  auto r = read_motion_file(kme::testing::fixture("foreign/broken.mof"), nullptr);
  ASSERT_TRUE(r.motion);
  ASSERT_EQ(r.motion->poses.size(), 1u) << r.diagnostics.to_string();
  EXPECT_EQ(r.motion->poses[0].source_line, 11);
  EXPECT_DOUBLE_EQ(r.motion->poses[0].time, 0.7);
  EXPECT_NEAR(*value(r, r.motion->poses[0], "HeadPitch"), 20 * deg, 1e-12);
  const std::string said = r.diagnostics.to_string();
  EXPECT_THAT(said, HasSubstr("broken.mof:3: error: 27 values; a data line has 28"));
  EXPECT_THAT(said, HasSubstr("broken.mof:4: error: LShoulderPitch (LSP): '250' is outside -210..210 degrees"));
  EXPECT_THAT(said, HasSubstr("broken.mof:5: error: Dur 0: a data line lasts at least 1 ms"));
  EXPECT_THAT(said, HasSubstr("broken.mof:6: error: HeadPitch (HP): 'abc' is not a number of degrees, '*' (ignore) or '-' (off)"));
  EXPECT_THAT(said, HasSubstr("broken.mof:7: error: Int 'x' is not a whole number"));
  EXPECT_THAT(said, HasSubstr("broken.mof:8: error: stiffness of LShoulderPitch (LSP): '101' is not 0..100 or '*'"));
  EXPECT_THAT(said, HasSubstr("broken.mof:9: error: expected 'motion_id = NAME'"));
  EXPECT_THAT(said, HasSubstr("broken.mof:10: error: expected 'label NAME' (one word)"));
  EXPECT_THAT(said, HasSubstr("broken.mof:12: error: expected 'transition REQUEST MOTION LABEL'"));
  EXPECT_EQ(r.diagnostics.error_count(), 9u) << said;
}

TEST(BhumanMof, TheRobotIsTheOneGivenElseTheNaoWithWristsAndHands) {
  const std::string file = kme::testing::fixture("foreign/sit-down.mof");
  // nao-rc: no wrists or hands (said once); RHipYawPitch follows LHipYawPitch
  const auto rc = bundled("nao-rc");
  auto r = read_motion_file(file, &rc);
  ASSERT_TRUE(r.motion);
  EXPECT_EQ(r.choice, RobotChoice::given);
  EXPECT_EQ(r.motion->joints, rc.joint_names());
  ASSERT_EQ(r.motion->poses.size(), 4u);
  EXPECT_NEAR(*value(r, r.motion->poses[0], "HeadPitch"), 10 * deg, 1e-12);
  EXPECT_NEAR(*value(r, r.motion->poses[1], "RHipYawPitch"), -10 * deg, 1e-12);
  EXPECT_THAT(r.diagnostics.to_string(), HasSubstr("robot nao-rc has no LWristYaw, LHand, RWristYaw, RHand: those columns are not kept"));
  // nao-v6: one HipYawPitch motor; the RHYP column is not a loss
  const auto v6 = bundled("nao-v6");
  auto s = read_motion_file(file, &v6);
  ASSERT_TRUE(s.motion);
  EXPECT_FALSE(s.diagnostics.has_errors()) << s.diagnostics.to_string();
  EXPECT_EQ(s.motion->joints.size(), 25u);
  EXPECT_NEAR(*value(s, s.motion->poses[1], "LHipYawPitch"), -10 * deg, 1e-12);
  EXPECT_NEAR(*value(s, s.motion->poses[0], "RHand"), 1.0, 1e-5);
  EXPECT_THAT(s.diagnostics.to_string(), Not(HasSubstr("those columns are not kept")));
  // the robot in use wins over the default when the file reads for it
  auto u = read_motion_for_robot(file, nullptr, &v6);
  ASSERT_TRUE(u.motion);
  EXPECT_EQ(u.motion->robot, "nao-v6");
  EXPECT_EQ(u.choice, RobotChoice::in_use);
  // a robot without any Nao joint is refused, saying which to name
  const auto op3 = bundled("op3");
  auto o = read_motion_file(file, &op3);
  EXPECT_THAT(o.diagnostics.first_error(), HasSubstr("robot op3 has none of the Nao joints a .mof drives; say --robot"));
}

TEST(BhumanMof, AJumpIsAZeroSecondPoseThenAHoldAndTheCompiledValuesAreOffAndIgnore) {
  const std::string text = "label start\n" + data_line("5", 0, "300") + data_line("10000", 1, "200.9") +
                           data_line("20000", 1, "100");
  auto r = read_motion_text(text, mof, "jump.mof", nullptr);
  ASSERT_TRUE(r.motion) << r.diagnostics.to_string();
  EXPECT_FALSE(r.diagnostics.has_errors()) << r.diagnostics.to_string();
  const auto& p = r.motion->poses;
  ASSERT_EQ(p.size(), 4u);
  EXPECT_EQ(p[0].name, "start");  // the jump itself, not the hold, carries the label
  EXPECT_EQ(p[1].name, "");
  EXPECT_DOUBLE_EQ(p[0].time, 0.0);
  EXPECT_DOUBLE_EQ(p[1].time, 0.3);
  EXPECT_NEAR(*value(r, p[1], "HeadYaw"), 5 * deg, 1e-12);
  EXPECT_DOUBLE_EQ(p[2].time, 0.2);  // whole ms, as B-Human counts them
  EXPECT_FALSE(value(r, p[2], "HeadYaw"));  // 10000: off
  EXPECT_FALSE(value(r, p[3], "HeadYaw"));  // 20000: ignore
  EXPECT_THAT(r.diagnostics.to_string(), HasSubstr("26 joint values '-' (off"));
  EXPECT_DOUBLE_EQ(r.motion->duration(), 0.6);
}

TEST(BhumanMof, HostileInputIsRefusedLineByLineNeverWithNaN) {
  // nothing to read
  for (const std::string text : {"", "\" only a comment\n", "label start\ntransition allMotions extern start\n"}) {
    auto r = read_motion_text(text, mof, "empty.mof", nullptr);
    EXPECT_THAT(r.diagnostics.first_error(), HasSubstr("no poses")) << text;
  }
  // binary and overlong lines, numbers no double holds, NaN
  std::string text = "label start\n";
  text += std::string("\x01\x02\x7f", 3) + "\n";
  text += std::string(max_motion_line_bytes + 1, '0') + "\n";
  text += data_line("1e999", 1, "100") + data_line("nan", 1, "100") + data_line("0", 1, "inf") +
          data_line("0", 1, "-5") + data_line("-210.5", 1, "1e300");
  auto r = read_motion_text(text, mof, "hostile.mof", nullptr);
  ASSERT_TRUE(r.motion);
  const std::string said = r.diagnostics.to_string();
  EXPECT_THAT(said, HasSubstr("hostile.mof:2: error: not a text line; skipped"));
  EXPECT_THAT(said, HasSubstr("hostile.mof:3: error: not a text line; skipped"));
  EXPECT_THAT(said, HasSubstr("hostile.mof:4: error: HeadYaw (HY): '1e999' is not a number"));
  EXPECT_THAT(said, HasSubstr("hostile.mof:5: error: HeadYaw (HY): 'nan' is not a number"));
  EXPECT_THAT(said, HasSubstr("hostile.mof:6: error: Dur 'inf' is not a number of ms"));
  EXPECT_THAT(said, HasSubstr("hostile.mof:7: error: Dur -5: a data line lasts at least 1 ms"));
  // -210.5 is -210 whole degrees, which B-Human takes; a huge Dur is kept and warned of
  ASSERT_EQ(r.motion->poses.size(), 1u);
  EXPECT_NEAR(*r.motion->poses[0].values[0], -210.5 * deg, 1e-12);
  EXPECT_THAT(said, HasSubstr("longer than 3600 s"));
  for (const auto& v : r.motion->poses[0].values) EXPECT_TRUE(!v || std::isfinite(*v));
  // a flood of bad lines costs a hundred messages and a count
  std::string flood = "label start\n";
  for (int i = 0; i < 5000; ++i) flood += "1 2 3\n";
  auto f = read_motion_text(flood, mof, "flood.mof", nullptr);
  EXPECT_LE(f.diagnostics.all().size(), 110u);
  EXPECT_THAT(f.diagnostics.to_string(), HasSubstr("4900 more lines could not be read (not shown)"));
}

TEST(BhumanMof, IsRegisteredByNameAliasAndExtensionAndReadOnly) {
  EXPECT_EQ(format_from_path("Config/mof/sitDown.MOF"), mof);
  EXPECT_EQ(format_from_name("bhuman-mof"), mof);
  EXPECT_EQ(format_info(mof).title, "B-Human motion net (.mof)");
  EXPECT_FALSE(format_info(mof).writes);
  const auto robot = bundled("nao-academics");
  auto r = read_motion_file(kme::testing::fixture("foreign/sit-down.mof"), &robot);
  ASSERT_TRUE(r.motion);
  auto w = write_motion_text(*r.motion, &robot, mof);
  ASSERT_TRUE(w.diagnostics.has_errors());
  EXPECT_THAT(w.diagnostics.first_error(), HasSubstr("KME reads B-Human motion net (.mof) files but does not write them"));
}

}  // namespace
}  // namespace kme
