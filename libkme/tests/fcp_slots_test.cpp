// FC Portugal slot behaviors: each slot one linear pose, each FCPCodebase joint id onto its Nao
// joint in the Nao's sign convention, and every fault said with its line.
#include <cmath>
#include <numbers>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "kme/formats/motion_file.hpp"
#include "kme/testing/fixtures.hpp"
#include "test_util.hpp"

namespace kme {
namespace {

using ::testing::HasSubstr;
using test::bundled;

constexpr double kDeg = std::numbers::pi / 180.0;

std::optional<double> value(const MotionReadResult& r, const Pose& p, const char* joint) {
  const int j = r.robot->index_of(joint);
  EXPECT_GE(j, 0) << joint;
  return j < 0 ? std::nullopt : p.values[static_cast<std::size_t>(j)];
}

TEST(FcpSlots, ReadsEachSlotAsOneLinearPoseInTheNaosConvention) {
  auto r = read_motion_file(kme::testing::fixture("foreign/crouch.xml"), nullptr);
  ASSERT_TRUE(r.motion) << r.diagnostics.to_string();
  EXPECT_FALSE(r.diagnostics.has_errors()) << r.diagnostics.to_string();
  ASSERT_TRUE(r.robot);
  EXPECT_EQ(r.robot->name, "nao-academics");  // both HipYawPitch, as SimSpark's NAO has them
  EXPECT_EQ(r.choice, RobotChoice::joint_names);
  const Motion& m = *r.motion;
  EXPECT_EQ(m.comment, "Crouch and rise, arms out");
  ASSERT_EQ(m.poses.size(), 3u);
  // delta is each slot's time; the comment first in a slot names it
  EXPECT_DOUBLE_EQ(m.poses[0].time, 0.8);
  EXPECT_DOUBLE_EQ(m.poses[1].time, 0.4);
  EXPECT_DOUBLE_EQ(m.poses[2].time, 1.2);
  EXPECT_EQ(m.poses[0].name, "crouch");
  EXPECT_EQ(m.poses[1].name, "");
  EXPECT_EQ(m.poses[2].name, "rise");
  EXPECT_EQ(m.poses[0].source_line, 4);
  for (const auto& p : m.poses) EXPECT_EQ(p.interpolation, Interpolation::linear);
  // FCPCodebase's hips flexed +45, knees -90, feet +45: the Nao's hip pitch and ankle pitch are
  // negative forward, its knee positive bent
  const Pose& crouch = m.poses[0];
  EXPECT_NEAR(*value(r, crouch, "LHipPitch"), -45 * kDeg, 1e-12);
  EXPECT_NEAR(*value(r, crouch, "RHipPitch"), -45 * kDeg, 1e-12);
  EXPECT_NEAR(*value(r, crouch, "LKneePitch"), 90 * kDeg, 1e-12);
  EXPECT_NEAR(*value(r, crouch, "LAnklePitch"), -45 * kDeg, 1e-12);
  // one value on both sides is a mirrored pose: the left arm out is positive, the right negative
  EXPECT_NEAR(*value(r, crouch, "LShoulderRoll"), 25 * kDeg, 1e-12);
  EXPECT_NEAR(*value(r, crouch, "RShoulderRoll"), -25 * kDeg, 1e-12);
  // a joint a slot does not list is not moved: unset
  EXPECT_FALSE(value(r, crouch, "HeadYaw"));
  for (const auto& v : m.poses[1].values) EXPECT_FALSE(v);
  // an id twice in a slot: the later one, said
  EXPECT_NEAR(*value(r, m.poses[2], "LKneePitch"), 0, 1e-12);
  EXPECT_THAT(r.diagnostics.to_string(), HasSubstr("crouch.xml:20: warning: 1 id given twice in one slot"));
}

TEST(FcpSlots, EveryIdGoesToItsNaoJointWithItsSign) {
  // every-joint.xml moves id N to N + 1 degrees
  auto r = read_motion_file(kme::testing::fixture("foreign/every-joint.xml"), nullptr);
  ASSERT_TRUE(r.motion) << r.diagnostics.to_string();
  ASSERT_EQ(r.motion->poses.size(), 1u);
  const Pose& p = r.motion->poses[0];
  EXPECT_DOUBLE_EQ(p.time, 0.02);
  const struct {
    const char* joint;
    double degrees;
  } expected[] = {
      {"HeadYaw", 1},          {"HeadPitch", -2},       {"LHipYawPitch", 3},  {"RHipYawPitch", 4},
      {"LHipRoll", 5},         {"RHipRoll", -6},        {"LHipPitch", -7},    {"RHipPitch", -8},
      {"LKneePitch", -9},      {"RKneePitch", -10},     {"LAnklePitch", -11}, {"RAnklePitch", -12},
      {"LAnkleRoll", -13},     {"RAnkleRoll", 14},      {"LShoulderPitch", -15}, {"RShoulderPitch", -16},
      {"LShoulderRoll", 17},   {"RShoulderRoll", -18},  {"LElbowYaw", -19},   {"RElbowYaw", 20},
      {"LElbowRoll", -21},     {"RElbowRoll", 22},
  };
  for (const auto& e : expected) {
    const auto v = value(r, p, e.joint);
    ASSERT_TRUE(v) << e.joint;
    EXPECT_NEAR(*v, e.degrees * kDeg, 1e-12) << e.joint;
  }
  // the wrists and hands, which SimSpark's NAO has not, stay unset
  EXPECT_FALSE(value(r, p, "LWristYaw"));
  EXPECT_FALSE(value(r, p, "RHand"));
  const std::string said = r.diagnostics.to_string();
  EXPECT_THAT(said, HasSubstr("every-joint.xml:10: warning: 2 moves of the toes (ids 22, 23"));
  EXPECT_THAT(said, HasSubstr("every-joint.xml:3: warning: auto_head=\"1\""));
}

TEST(FcpSlots, OnANaoWithOneHipYawPitchTheRightOneIsTheLeftOnes) {
  const auto v6 = bundled("nao-v6");
  auto r = read_motion_file(kme::testing::fixture("foreign/every-joint.xml"), &v6);
  ASSERT_TRUE(r.motion) << r.diagnostics.to_string();
  EXPECT_EQ(r.choice, RobotChoice::given);
  EXPECT_NEAR(*value(r, r.motion->poses[0], "LHipYawPitch"), 3 * kDeg, 1e-12);
  EXPECT_THAT(r.diagnostics.to_string(), HasSubstr("the right HipYawPitch (id 3) differs from the left (id 2)"));
}

TEST(FcpSlots, EachFaultIsSaidWithItsLineAndTheRestIsRead) {
  auto r = read_motion_file(kme::testing::fixture("foreign/broken-slots.xml"), nullptr);
  ASSERT_TRUE(r.motion);
  ASSERT_EQ(r.motion->poses.size(), 1u) << r.diagnostics.to_string();
  const Pose& p = r.motion->poses[0];
  // <target id="8"> is read as a move (FCPCodebase reads any element), and "9.0" as id 9
  EXPECT_NEAR(*value(r, p, "LKneePitch"), 20 * kDeg, 1e-12);
  EXPECT_NEAR(*value(r, p, "RKneePitch"), 20 * kDeg, 1e-12);
  EXPECT_NEAR(*value(r, p, "LAnklePitch"), -1000 * kDeg, 1e-9);  // read as written; kme check says the limit
  EXPECT_FALSE(value(r, p, "RHipPitch"));                         // its angle was nan
  const std::string said = r.diagnostics.to_string();
  for (const char* line : {"broken-slots.xml:3: warning: <behavior> has no auto_head attribute",
                           "broken-slots.xml:4: error: delta '0' is not a time in seconds above 0; slot skipped",
                           "broken-slots.xml:7: error: <slot> without delta",
                           "broken-slots.xml:10: error: <pose> in a <behavior>: only <slot> elements are read",
                           "broken-slots.xml:12: error: id '24' is not a joint index 0..23",
                           "broken-slots.xml:13: error: id 'six' is not a joint index 0..23",
                           "broken-slots.xml:14: error: angle 'nan' is not a number of degrees",
                           "broken-slots.xml:15: error: <move> without id",
                           "broken-slots.xml:16: warning: 1 element in a slot not named <move>",
                           "broken-slots.xml:17: warning: 1 id not written as a whole number"})
    EXPECT_THAT(said, HasSubstr(line));
}

TEST(FcpSlots, ARobotDescriptionOrOtherXmlIsNotTakenForOne) {
  auto robot = read_motion_file(kme::testing::legacy_fixture("naoRC.xml"), nullptr);
  EXPECT_FALSE(robot.motion);
  EXPECT_THAT(robot.diagnostics.to_string(), HasSubstr("naoRC.xml:3: error: a robot description (<Robot>), not a motion; give it with --robot"));
  const MotionFormat fcp("fcp");
  auto other = read_motion_text("<?xml version=\"1.0\"?>\n<ChoregrapheProject/>\n", fcp, "x.xml", nullptr);
  EXPECT_FALSE(other.motion);
  EXPECT_THAT(other.diagnostics.to_string(), HasSubstr("x.xml:2: error: root element <ChoregrapheProject>"));
  auto broken = read_motion_text("<behavior><slot delta=\"1\">\n<move id=\"1\"", fcp, "x.xml", nullptr);
  EXPECT_FALSE(broken.motion);
  EXPECT_THAT(broken.diagnostics.to_string(), HasSubstr("x.xml:2: error: not well-formed XML"));
  auto empty = read_motion_text("<behavior auto_head=\"0\"/>", fcp, "x.xml", nullptr);
  EXPECT_THAT(empty.diagnostics.to_string(), HasSubstr("no slots"));
}

}  // namespace
}  // namespace kme
