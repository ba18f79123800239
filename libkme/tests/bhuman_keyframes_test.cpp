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
                           "SinusZeroToMax", "10000 (off", "baseLimbStiffness", "rightLeg's HipYawPitch"})
    EXPECT_THAT(said, HasSubstr(what));
  EXPECT_THAT(said, HasSubstr("get-ups.cfg:43: warning: 1 keyframe: keyframe branches"));
  EXPECT_THAT(said, HasSubstr("get-ups.cfg:6: warning: motion 'back' ends balancing out (balanceOut)"));
  EXPECT_THAT(said, HasSubstr("get-ups.cfg:2: warning: maxTryCounter"));
  EXPECT_THAT(said, HasSubstr("get-ups.cfg:23: warning: stiffness (baseLimbStiffness"));  // the block's, first
  EXPECT_THAT(said, HasSubstr("torsoAngleBreakUpStart"));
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
