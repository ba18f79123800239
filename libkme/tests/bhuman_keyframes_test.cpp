// B-Human keyframeMotionEngine.cfg: one motion of the file, its blocks' keyframes in turn, read as
// B-Human's streaming reader and KeyframeMotionEngine take them.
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
using test::bundled;

const MotionFormat keyframes("bhuman-keyframes");
constexpr double deg = std::numbers::pi / 180.0;

std::optional<double> value(const MotionReadResult& r, const Pose& p, const char* joint) {
  const int j = r.robot->index_of(joint);
  EXPECT_GE(j, 0) << joint;
  return j < 0 ? std::nullopt : p.values[static_cast<std::size_t>(j)];
}

MotionReadResult read(const std::string& motion, const RobotDescription* robot = nullptr) {
  MotionReadOptions o;
  o.motion = motion;
  return read_motion_file(kme::testing::fixture("foreign/get-ups.cfg"), robot, std::nullopt, o);
}

TEST(BhumanKeyframes, AMotionIsItsBlocksKeyframesInTurnWithUnitsKindsAndIgnore) {
  auto r = read("back");
  ASSERT_TRUE(r.motion) << r.diagnostics.to_string();
  EXPECT_FALSE(r.diagnostics.has_errors()) << r.diagnostics.to_string();
  EXPECT_EQ(r.robot->name, "nao-academics");  // B-Human's 26 joints
  EXPECT_EQ(r.motions_in_file, (std::vector<std::string>{"back", "rise", "empty"}));
  const auto& p = r.motion->poses;
  ASSERT_EQ(p.size(), 3u);  // block back's two keyframes, then rise's one
  EXPECT_EQ(p[0].name, "back 1");
  EXPECT_EQ(p[2].name, "rise 1");
  // ms to s; Default is the block's kind (SinusMinToMax = sine), SinusZeroToMax played as sine
  EXPECT_DOUBLE_EQ(p[0].time, 0.4);
  EXPECT_DOUBLE_EQ(p[1].time, 0.6);
  EXPECT_DOUBLE_EQ(p[2].time, 1.0);
  EXPECT_EQ(p[0].interpolation, Interpolation::sine);
  EXPECT_EQ(p[1].interpolation, Interpolation::sine);
  EXPECT_EQ(p[2].interpolation, Interpolation::linear);
  // deg, rad, pi and bare radians
  EXPECT_NEAR(*value(r, p[0], "LShoulderPitch"), 90 * deg, 1e-12);
  EXPECT_NEAR(*value(r, p[0], "LElbowRoll"), -0.05, 1e-12);
  EXPECT_NEAR(*value(r, p[0], "LHipPitch"), -0.25 * std::numbers::pi, 1e-12);
  EXPECT_NEAR(*value(r, p[0], "LElbowYaw"), 0.0, 1e-12);
  EXPECT_NEAR(*value(r, p[1], "LHand"), 1.0, 1e-12);  // the hand's opening as B-Human sends it
  // 20000 (ignore) and 10000 (off) leave the joint unset
  EXPECT_FALSE(value(r, p[0], "HeadPitch"));
  EXPECT_FALSE(value(r, p[1], "HeadYaw"));
  EXPECT_FALSE(value(r, p[1], "LElbowYaw"));
  EXPECT_FALSE(value(r, p[1], "LElbowRoll"));
  // one motor for both HipYawPitch: the left one's value, the difference said
  EXPECT_NEAR(*value(r, p[1], "LHipYawPitch"), -10 * deg, 1e-12);
  EXPECT_NEAR(*value(r, p[1], "RHipYawPitch"), -10 * deg, 1e-12);
  const std::string said = r.diagnostics.to_string();
  for (const char* what : {"startAsNextPhaseMotion", "keyframeBranches", "waitConditions", "balanceWithJoints",
                           "SinusZeroToMax", "10000 (off", "rightLeg's HipYawPitch"})
    EXPECT_THAT(said, HasSubstr(what));
  EXPECT_THAT(said, HasSubstr("get-ups.cfg:43: warning: 1 keyframe: keyframe branches"));
  EXPECT_THAT(said, HasSubstr("get-ups.cfg:6: warning: motion 'back' ends balancing out (balanceOut)"));
  EXPECT_THAT(said, HasSubstr("get-ups.cfg:2: warning: maxTryCounter"));
  EXPECT_THAT(said, ::testing::Not(HasSubstr("baseLimbStiffness")));  // kept
  EXPECT_THAT(said, HasSubstr("torsoAngleBreakUpStart"));
}

TEST(BhumanKeyframes, StiffnessIsTheBlocksPerLimbThenSingleMotorChangesAndOffIsLimp) {
  auto r = read("back");
  ASSERT_TRUE(r.motion) << r.diagnostics.to_string();
  const auto& p = r.motion->poses;
  ASSERT_EQ(p.size(), 3u);
  const auto stiffness = [&](const Pose& pose, const char* joint) {
    const int j = r.robot->index_of(joint);
    return static_cast<std::size_t>(j) < pose.stiffness.size() ? pose.stiffness[static_cast<std::size_t>(j)] : std::nullopt;
  };
  // block back: baseLimbStiffness = [20, 60, 60, 100, 100] (head, lArm, rArm, lLeg, rLeg), 0..100 as 0..1
  EXPECT_EQ(stiffness(p[0], "HeadYaw"), 0.2);
  EXPECT_EQ(stiffness(p[0], "HeadPitch"), 0.2);
  for (const char* arm : {"LShoulderPitch", "LHand", "RElbowRoll", "RWristYaw"}) EXPECT_EQ(stiffness(p[0], arm), 0.6) << arm;
  for (const char* leg : {"LHipYawPitch", "RHipYawPitch", "LKneePitch", "RAnkleRoll"}) EXPECT_EQ(stiffness(p[0], leg), 1.0) << leg;
  // its second keyframe sets the elbows' rolls off (10000): limp there
  EXPECT_EQ(stiffness(p[1], "LElbowRoll"), 0.0);
  EXPECT_EQ(stiffness(p[1], "RElbowRoll"), 0.0);
  EXPECT_FALSE(stiffness(p[1], "LShoulderPitch"));
  // block rise keeps every limb's (-1); its keyframe stiffens the elbows again (their value is back)
  // and changes lKneePitch alone (singleMotorStiffnessChange, B-Human's joint name)
  EXPECT_EQ(stiffness(p[2], "LElbowRoll"), 0.6);
  EXPECT_EQ(stiffness(p[2], "RElbowRoll"), 0.6);
  EXPECT_EQ(stiffness(p[2], "LKneePitch"), 0.3);
  EXPECT_FALSE(stiffness(p[2], "RKneePitch"));
  EXPECT_FALSE(stiffness(p[2], "HeadYaw"));
}

// the lines of b that are not a's (a longest common subsequence of lines is kept)
std::vector<std::string> changed_lines(const std::string& a, const std::string& b) {
  const auto lines = [](const std::string& t) {
    std::vector<std::string> out;
    std::size_t at = 0;
    while (at <= t.size()) {
      const auto nl = t.find('\n', at);
      out.push_back(t.substr(at, nl == std::string::npos ? std::string::npos : nl - at));
      if (nl == std::string::npos) break;
      at = nl + 1;
    }
    return out;
  };
  const auto x = lines(a), y = lines(b);
  // common[i][k]: the longest common run of lines of x[i..] and y[k..]
  std::vector<std::vector<int>> common(x.size() + 1, std::vector<int>(y.size() + 1, 0));
  for (std::size_t i = x.size(); i-- > 0;)
    for (std::size_t k = y.size(); k-- > 0;)
      common[i][k] = x[i] == y[k] ? common[i + 1][k + 1] + 1 : std::max(common[i + 1][k], common[i][k + 1]);
  std::vector<std::string> out;
  std::size_t i = 0, k = 0;
  while (k < y.size()) {
    if (i < x.size() && x[i] == y[k]) ++i, ++k;
    else if (i < x.size() && common[i + 1][k] >= common[i][k + 1]) ++i;
    else out.push_back(y[k++]);
  }
  return out;
}

TEST(BhumanKeyframes, AnEditedMotionIsWrittenBackInPlaceEveryOtherByteKept) {
  const std::string original = test::read_text(kme::testing::fixture("foreign/get-ups.cfg"));
  auto r = read("back");
  ASSERT_TRUE(r.motion) << r.diagnostics.to_string();
  const RobotDescription& robot = *r.robot;
  // unchanged: the same bytes
  auto same = write_motion_into_text(original, "get-ups.cfg", "back", *r.motion, &robot, keyframes);
  ASSERT_FALSE(same.diagnostics.has_errors()) << same.diagnostics.to_string();
  EXPECT_EQ(same.text, original);
  EXPECT_TRUE(same.losses.empty()) << ::testing::PrintToString(same.losses);
  // an arm raised (a deg word), a time (a duration there), a kind (none there: added), a joint set
  // where the file said ignore (20000), and the hip's one motor
  Motion m = *r.motion;
  const auto at = [&](const char* joint) { return static_cast<std::size_t>(robot.index_of(joint)); };
  m.poses[0].values[at("LShoulderPitch")] = 80 * deg;
  m.poses[0].values[at("HeadPitch")] = -0.5 * deg;
  m.poses[1].time = 0.75;
  m.poses[1].values[at("LHipYawPitch")] = -20 * deg;
  m.poses[1].values[at("RHipYawPitch")] = -20 * deg;
  m.poses[2].interpolation = Interpolation::sine;
  m.poses[2].values[at("LElbowRoll")] = 0.125;  // in the word's unit, degrees
  auto w = write_motion_into_text(original, "get-ups.cfg", "back", m, &robot, keyframes);
  ASSERT_FALSE(w.diagnostics.has_errors()) << w.diagnostics.to_string();
  const auto lines = changed_lines(original, w.text);
  EXPECT_EQ(lines, (std::vector<std::string>{"          head = [0deg, -0.5deg];",
                                             "            leftArm = [80deg, 10deg, 0, -0.05rad, -90deg, 0];",
                                             "        duration = 750;",
                                             "            leftLeg = [-20deg, 0deg, -80deg, 120deg, -60deg, 0deg];",
                                             "            rightLeg = [-20deg, 0deg, -80deg, 120deg, -60deg, 0deg];",
                                             "            leftArm = [90deg, 10deg, -90deg, 7.161972deg, 0deg, 0];",
                                             "        interpolationType = SinusMinToMax;"}))
      << w.text;
  // the kind, which the keyframe did not say, is its last entry now (before its '}', never inside a comment)
  EXPECT_NE(w.text.find("        };\n        interpolationType = SinusMinToMax;\n      }\n    ];\n    interpolationType = Linear;"),
            std::string::npos)
      << w.text;
  EXPECT_EQ(changed_lines(w.text, original).size(), 6u);  // the six lines replaced; nothing else went
  // the block rise is motion rise's too: said
  EXPECT_THAT(w.diagnostics.to_string(), HasSubstr("block 'rise' is played by motion 'rise' too"));
  // read back: the edited motion, to the digits written
  MotionReadOptions o;
  o.motion = "back";
  auto back = read_motion_text(w.text, keyframes, "get-ups.cfg", &robot, o);
  ASSERT_TRUE(back.motion) << back.diagnostics.to_string();
  ASSERT_EQ(back.motion->poses.size(), m.poses.size());
  for (std::size_t p = 0; p < m.poses.size(); ++p) {
    EXPECT_DOUBLE_EQ(back.motion->poses[p].time, m.poses[p].time);
    EXPECT_EQ(back.motion->poses[p].interpolation, m.poses[p].interpolation);
    for (std::size_t j = 0; j < robot.size(); ++j) {
      ASSERT_EQ(back.motion->poses[p].values[j].has_value(), m.poses[p].values[j].has_value()) << p << " " << j;
      if (m.poses[p].values[j]) {
        EXPECT_NEAR(*back.motion->poses[p].values[j], *m.poses[p].values[j], 1e-8) << p << " " << j;  // 1e-6 deg
      }
    }
  }
}

TEST(BhumanKeyframes, WhatAKeyframeCannotHoldIsRefusedOrSaid) {
  const std::string original = test::read_text(kme::testing::fixture("foreign/get-ups.cfg"));
  auto r = read("back");
  ASSERT_TRUE(r.motion) << r.diagnostics.to_string();
  const RobotDescription& robot = *r.robot;
  // a pose more or less: refused, nothing written
  Motion more = *r.motion;
  more.poses.push_back(more.poses.back());
  auto refused = write_motion_into_text(original, "get-ups.cfg", "back", more, &robot, keyframes);
  EXPECT_THAT(refused.diagnostics.first_error(), HasSubstr("the motion has 4 poses and motion 'back' in the file 3 keyframes"));
  EXPECT_TRUE(refused.text.empty());
  // a motion the file does not have: B-Human's ids cannot be made up
  refused = write_motion_into_text(original, "get-ups.cfg", "kick", *r.motion, &robot, keyframes);
  EXPECT_THAT(refused.diagnostics.first_error(), HasSubstr("motion 'kick' is not in the file (it holds back, rise, empty)"));
  // a kind B-Human lacks, a time off the ms grid: written as near as it goes, said
  Motion m = *r.motion;
  m.poses[2].interpolation = Interpolation::minimum_jerk;
  m.poses[0].time = 0.4004;
  auto w = write_motion_into_text(original, "get-ups.cfg", "back", m, &robot, keyframes);
  ASSERT_FALSE(w.diagnostics.has_errors()) << w.diagnostics.to_string();
  const std::string lost = ::testing::PrintToString(w.losses);
  EXPECT_THAT(lost, HasSubstr("the interpolation of 1 pose (B-Human has Linear and sines: written as SinusMinToMax"));
  EXPECT_THAT(lost, HasSubstr("exact times (1 pose rounded to whole milliseconds)"));
  EXPECT_NE(w.text.find("interpolationType = SinusMinToMax;"), std::string::npos);
  // a stiffness set in KME goes into the keyframe's singleMotorStiffnessChange (B-Human's names, 0..100):
  // added where the keyframe has none, merged where it has one; a joint off (10000) there stays limp, said
  Motion s = *r.motion;
  const auto at = [&](const char* joint) { return static_cast<std::size_t>(robot.index_of(joint)); };
  s.poses[1].stiffness.assign(robot.size(), std::nullopt);
  s.poses[1].stiffness[at("HeadYaw")] = 0.5;
  s.poses[1].stiffness[at("LElbowRoll")] = 0.5;  // off in that keyframe
  s.poses[2].stiffness[at("LKneePitch")] = 0.6;
  s.poses[2].stiffness[at("RKneePitch")] = 0.404;
  auto ws = write_motion_into_text(original, "get-ups.cfg", "back", s, &robot, keyframes);
  ASSERT_FALSE(ws.diagnostics.has_errors()) << ws.diagnostics.to_string();
  EXPECT_NE(ws.text.find("max = 45deg;};};\n        singleMotorStiffnessChange = [{joint = headYaw; s = 50;}];\n      }"),
            std::string::npos)
      << ws.text;
  EXPECT_NE(ws.text.find("singleMotorStiffnessChange = [{joint = lKneePitch; s = 60;}, {joint = rKneePitch; s = 40;}];"),
            std::string::npos)
      << ws.text;
  const std::string said = ::testing::PrintToString(ws.losses);
  EXPECT_THAT(said, HasSubstr("the stiffness of 1 pose where it was cleared or its joint is off (10000)"));
  EXPECT_THAT(said, HasSubstr("exact stiffness (1 pose rounded to B-Human's whole percents)"));
  MotionReadOptions back_options;
  back_options.motion = "back";
  auto sb = read_motion_text(ws.text, keyframes, "get-ups.cfg", &robot, back_options);
  ASSERT_TRUE(sb.motion) << sb.diagnostics.to_string();
  EXPECT_EQ(sb.motion->poses[1].stiffness[at("HeadYaw")], 0.5);
  EXPECT_EQ(sb.motion->poses[1].stiffness[at("LElbowRoll")], 0.0);  // off
  EXPECT_EQ(sb.motion->poses[2].stiffness[at("LKneePitch")], 0.6);
  EXPECT_EQ(sb.motion->poses[2].stiffness[at("RKneePitch")], 0.4);
  // a block the motion plays twice is one keyframe: both must agree
  const std::string twice =
      "motions = { m = { keyframes = [a, a]; }; };\n"
      "keyframeBlock = { a = { keyframes = [{duration = 100; angles = {head = [0deg, 0deg];};}]; }; };\n";
  MotionReadOptions o;
  o.motion = "m";
  auto t = read_motion_text(twice, keyframes, "twice.cfg", &robot, o);
  ASSERT_TRUE(t.motion) << t.diagnostics.to_string();
  Motion edited = *t.motion;
  edited.poses[1].values[static_cast<std::size_t>(robot.index_of("HeadYaw"))] = 0.3;
  refused = write_motion_into_text(twice, "twice.cfg", "m", edited, &robot, keyframes);
  EXPECT_THAT(refused.diagnostics.first_error(), HasSubstr("poses 1 and 2 are one keyframe of block 'a', which the motion plays twice"));
  Motion stiffer = *t.motion;  // the stiffness of one play alone: refused as well
  stiffer.poses[1].stiffness.assign(robot.size(), std::nullopt);
  stiffer.poses[1].stiffness[static_cast<std::size_t>(robot.index_of("HeadYaw"))] = 0.5;
  refused = write_motion_into_text(twice, "twice.cfg", "m", stiffer, &robot, keyframes);
  EXPECT_THAT(refused.diagnostics.first_error(), HasSubstr("poses 1 and 2 are one keyframe of block 'a'"));
  // a joint off (10000) given a value is driven again: said; a later duplicate entry changes too
  Motion unoff = *r.motion;
  unoff.poses[1].values[at("LElbowRoll")] = -0.1;
  auto wu = write_motion_into_text(original, "get-ups.cfg", "back", unoff, &robot, keyframes);
  ASSERT_FALSE(wu.diagnostics.has_errors()) << wu.diagnostics.to_string();
  EXPECT_THAT(::testing::PrintToString(wu.losses), HasSubstr("the limp joints of 1 pose: a joint off (10000) there was given a value"));
  const std::string dup = "keyframeBlock = { m = { keyframes = [{duration = 5; singleMotorStiffnessChange = "
                          "[{joint = headYaw; s = 30;}, {joint = headYaw; s = 50;}]; angles = {head = [0deg, 0deg];};}]; }; };";
  auto d = read_motion_text(dup, keyframes, "dup.cfg", &robot, o);
  ASSERT_TRUE(d.motion) << d.diagnostics.to_string();
  Motion dm = *d.motion;
  dm.poses[0].stiffness[static_cast<std::size_t>(robot.index_of("HeadYaw"))] = 0.8;
  auto wd = write_motion_into_text(dup, "dup.cfg", "m", dm, &robot, keyframes);
  ASSERT_FALSE(wd.diagnostics.has_errors()) << wd.diagnostics.to_string();
  EXPECT_NE(wd.text.find("[{joint = headYaw; s = 80;}, {joint = headYaw; s = 80;}]"), std::string::npos) << wd.text;
  edited.poses[0] = edited.poses[1];
  auto both = write_motion_into_text(twice, "twice.cfg", "m", edited, &robot, keyframes);
  ASSERT_FALSE(both.diagnostics.has_errors()) << both.diagnostics.to_string();
  EXPECT_NE(both.text.find("head = [17.188734deg, 0deg]"), std::string::npos) << both.text;
}

TEST(BhumanKeyframes, TheFileHoldsManyMotionsChosenByNameOrNumber) {
  auto all = read("");
  EXPECT_FALSE(all.motion);
  EXPECT_THAT(all.diagnostics.to_string(),
              HasSubstr("the file holds 3 motions (back, rise, empty); choose one with --motion NAME or a number"));
  auto second = read("2");
  ASSERT_TRUE(second.motion) << second.diagnostics.to_string();
  EXPECT_EQ(second.motion->poses.size(), 1u);
  auto none = read("front");
  EXPECT_THAT(none.diagnostics.to_string(), HasSubstr("no motion 'front' in the file (it holds back, rise, empty)"));
  auto empty = read("empty");
  EXPECT_FALSE(empty.motion);
  EXPECT_THAT(empty.diagnostics.to_string(), HasSubstr("motion 'empty' has no keyframes"));
}

TEST(BhumanKeyframes, ANaoWithoutWristsOrHandsDropsThoseAndSaysSo) {
  const RobotDescription nao = bundled("nao-rc");
  auto r = read("rise", &nao);
  ASSERT_TRUE(r.motion) << r.diagnostics.to_string();
  EXPECT_EQ(r.motion->joints, nao.joint_names());
  EXPECT_THAT(r.diagnostics.to_string(), HasSubstr("robot nao-rc has no LWristYaw, LHand"));
}

TEST(BhumanKeyframes, BadFilesSayWhatAndWhere) {
  const auto error = [](const std::string& text, const std::string& motion = "m") {
    MotionReadOptions o;
    o.motion = motion;
    auto r = read_motion_text(text, keyframes, "bad.cfg", nullptr, o);
    EXPECT_TRUE(r.diagnostics.has_errors()) << text;
    return r.diagnostics.to_string();
  };
  EXPECT_THAT(error("a = 1;\n"), HasSubstr("bad.cfg: error: no keyframeBlock record: not a B-Human keyframeMotionEngine.cfg"));
  EXPECT_THAT(error("keyframeBlock = {\n  m = {keyframes = [{duration = 100; angles = {head = [1, 2, ; }}];};\n};\n"),
              HasSubstr("bad.cfg:2: error: unexpected ';'"));
  EXPECT_THAT(error("keyframeBlock = {\n m = {\n keyframes = [{duration = fast;}];};};\n"),
              HasSubstr("bad.cfg:3: error: duration 'fast' is not a time in ms"));
  EXPECT_THAT(error("keyframeBlock = { m = { keyframes = [{angles = {head = [abc, 0];};}]; }; };"),
              HasSubstr("'abc' is not an angle"));
  EXPECT_THAT(error("keyframeBlock = { m = { keyframes = [{angles = {positions = {leftArm = [0, 0];};};}]; }; };"),
              HasSubstr("leftArm has 2 values; B-Human's limbs have 6"));
  EXPECT_THAT(error("motions = { m = { keyframes = [nope]; }; };\nkeyframeBlock = { };"),
              HasSubstr("no keyframe block 'nope' in keyframeBlock"));
  EXPECT_THAT(error("keyframeBlock = { m = { keyframes = [{interpolationType = Cubic;}]; }; };"),
              HasSubstr("interpolationType 'Cubic'"));
  EXPECT_THAT(error("keyframeBlock = { m = {"), HasSubstr("the file ends inside a record"));
  EXPECT_THAT(error("keyframeBlock = { m = { baseLimbStiffness = [20, 60]; keyframes = [{duration = 5;}]; }; };"),
              HasSubstr("baseLimbStiffness has 2 values; B-Human's has 5"));
  EXPECT_THAT(error("keyframeBlock = { m = { baseLimbStiffness = [20, 60, 60, 101, 0]; keyframes = [{duration = 5;}]; }; };"),
              HasSubstr("stiffness '101' is not a whole number 0..100 or -1 (keep)"));
  EXPECT_THAT(error("keyframeBlock = { m = { keyframes = [{singleMotorStiffnessChange = [{joint = lKneePitch;}];}]; }; };"),
              HasSubstr("a singleMotorStiffnessChange entry is not { joint = NAME; s = 0..100; }"));
  // a comma before an array's closing bracket, as B-Human's grammar allows
  {
    MotionReadOptions o;
    auto r = read_motion_text("keyframeBlock = { m = { keyframes = [{duration = 5; angles = {head = [1, 2,];};},]; }; };",
                              keyframes, "comma.cfg", nullptr, o);
    ASSERT_TRUE(r.motion) << r.diagnostics.to_string();
    EXPECT_EQ(r.motion->poses.size(), 1u);
  }
  // nested beyond any real file: refused, no stack to spare
  EXPECT_THAT(error("keyframeBlock = " + std::string(200, '[')), HasSubstr("nested more than 64 deep"));
}

}  // namespace
}  // namespace kme
