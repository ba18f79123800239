// What writing a motion changed of how it plays (kme/formats/write_loss.hpp): measured by reading
// the written bytes back and playing both.
#include <cmath>
#include <numbers>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "kme/formats/motion_file.hpp"
#include "kme/formats/write_loss.hpp"
#include "test_util.hpp"

namespace kme {
namespace {

using ::testing::HasSubstr;
using ::testing::IsEmpty;

// three complete poses a second apart, every joint at its rest value, one arm raised a little in
// the middle one
Motion three_poses(const RobotDescription& robot) {
  Motion m = test::empty_motion(robot);
  const auto rest = robot.rest_pose();
  for (int p = 0; p < 3; ++p) {
    Pose pose;
    pose.name = "pose " + std::to_string(p + 1);
    pose.time = 1.0;
    pose.values = Pose::full(rest);
    m.poses.push_back(pose);
  }
  m.poses[1].values[static_cast<std::size_t>(robot.index_of("LShoulderPitch"))] = rest[static_cast<std::size_t>(robot.index_of("LShoulderPitch"))] - 0.2;
  return m;
}

TEST(WriteLoss, TheSameMotionPlaysTheSame) {
  const auto rc = test::bundled("nao-rc");
  const Motion m = three_poses(rc);
  const auto measured = measure_loss(m, m, rc);
  EXPECT_TRUE(measured.measured) << measured.not_measured;
  EXPECT_THAT(measured.joints, IsEmpty());
  EXPECT_THAT(measured.poses, IsEmpty());
  EXPECT_EQ(measured.largest(), 0.0);
}

TEST(WriteLoss, AChangedValueIsFoundAtItsJointPoseAndTime) {
  const auto rc = test::bundled("nao-rc");
  const Motion m = three_poses(rc);
  Motion changed = m;
  const auto elbow = static_cast<std::size_t>(rc.index_of("LElbowRoll"));
  *changed.poses[1].values[elbow] += 0.1;
  const auto measured = measure_loss(m, changed, rc);
  ASSERT_TRUE(measured.measured) << measured.not_measured;
  ASSERT_EQ(measured.joints.size(), 1u);
  EXPECT_EQ(measured.joints[0].joint, "LElbowRoll");
  EXPECT_NEAR(measured.joints[0].largest, 0.1, 1e-12);
  // at the keyframe it was changed in: pose 2, 1 s after the first
  EXPECT_EQ(measured.joints[0].pose, 1u);
  EXPECT_NEAR(measured.joints[0].time, 1.0, 1e-9);
  // pose 2 is off by all of it; the way to pose 3 by less, and pose 1 not at all
  ASSERT_EQ(measured.poses.size(), 2u);
  EXPECT_EQ(measured.poses[0].pose, 1u);
  EXPECT_NEAR(measured.poses[0].largest, 0.1, 1e-12);
  EXPECT_EQ(measured.poses[1].pose, 2u);
  EXPECT_LT(measured.poses[1].largest, 0.1);
  EXPECT_GT(measured.poses[1].largest, 0.09);
  EXPECT_EQ(deviation_line(measured.joints[0], m),
            "LElbowRoll: up to 0.1 rad (5.73 deg), pose 2, 1.000 s after the first pose");
  // a joint left unset plays at the robot's rest pose: no difference unless that differs
  Motion partial = m;
  const auto head = static_cast<std::size_t>(rc.index_of("HeadYaw"));
  for (auto& p : partial.poses) p.values[head].reset();
  EXPECT_THAT(measure_loss(m, partial, rc).joints, IsEmpty());
}

TEST(WriteLoss, ALaterTimeShowsAsTheValuesItDelays) {
  const auto rc = test::bundled("nao-rc");
  const Motion m = three_poses(rc);
  Motion later = m;
  later.poses[1].time = 1.5;
  const auto measured = measure_loss(m, later, rc);
  ASSERT_TRUE(measured.measured);
  ASSERT_EQ(measured.joints.size(), 1u);
  EXPECT_EQ(measured.joints[0].joint, "LShoulderPitch");
  // from 1.5 s to 2 s both go back to rest at the same speed, the later one half a second (0.1 rad) behind
  EXPECT_NEAR(measured.joints[0].largest, 0.1, 1e-9);
  EXPECT_GE(measured.joints[0].time, 1.5 - 1e-9);
  EXPECT_LE(measured.joints[0].time, 2.0 + 1e-9);
  EXPECT_EQ(measured.joints[0].pose, 2u);
}

TEST(WriteLoss, RunswiftPosRoundsDegreesToThousandthsAndSaysSo) {
  const auto v6 = test::bundled("nao-v6");
  Motion m = three_poses(v6);
  const auto pitch = static_cast<std::size_t>(v6.index_of("LShoulderPitch"));
  m.poses[1].values[pitch] = 0.1234567;  // 7.073548... degrees: written as 7.074
  const double degrees = 0.1234567 * 180 / std::numbers::pi;
  const double expected = std::abs(std::round(degrees * 1000) / 1000 - degrees) * std::numbers::pi / 180;
  const auto written = write_motion_text(m, &v6, MotionFormat("pos"));
  ASSERT_FALSE(written.diagnostics.has_errors()) << written.diagnostics.to_string();
  const auto measured = measure_written_loss(m, written.text, MotionFormat("pos"), v6);
  ASSERT_TRUE(measured.measured) << measured.not_measured;
  ASSERT_FALSE(measured.joints.empty());
  EXPECT_EQ(measured.joints[0].joint, "LShoulderPitch");
  EXPECT_NEAR(measured.joints[0].largest, expected, 1e-9);
  EXPECT_EQ(measured.joints[0].pose, 1u);

  // a file written with the loss report asked for says it, in one line
  test::TempDir dir;
  std::vector<std::string> losses;
  ASSERT_EQ(write_motion_file(dir.file("m.pos"), m, &v6, MotionFormat("pos"), nullptr, &losses), "");
  std::string all;
  for (const auto& l : losses) all += l + "\n";
  EXPECT_THAT(all, HasSubstr("the motion exactly as it plays: up to 7.89e-06 rad (0.000452 deg) off"));
  EXPECT_THAT(all, HasSubstr("LShoulderPitch at pose 2"));
  // and the native format holds it exactly: nothing said
  losses.clear();
  ASSERT_EQ(write_motion_file(dir.file("m.kmotion"), m, &v6, MotionFormat::native, nullptr, &losses), "");
  EXPECT_THAT(losses, IsEmpty());
}

TEST(WriteLoss, AMotionOfHoursIsComparedMoreCoarselyNotForHours) {
  // 1000 poses of an hour each: 3.6e6 s, 720 million 5 ms steps; compared at 2 million
  const auto rc = test::bundled("nao-rc");
  Motion m = three_poses(rc);
  m.poses.resize(1000, m.poses[1]);
  for (auto& p : m.poses) p.time = 3600;
  Motion off = m;
  *off.poses[500].values[static_cast<std::size_t>(rc.index_of("HeadYaw"))] += 0.25;
  const auto measured = measure_loss(m, off, rc);
  ASSERT_TRUE(measured.measured);
  ASSERT_EQ(measured.joints.size(), 1u);
  EXPECT_NEAR(measured.joints[0].largest, 0.25, 1e-9);  // (keyframes are always compared)
  EXPECT_EQ(measured.joints[0].pose, 500u);
}

TEST(WriteLoss, BytesThatDoNotReadBackAreNotMeasuredAndSayWhy) {
  const auto op3 = test::bundled("op3");
  Motion m = test::empty_motion(op3);
  Pose p;
  p.values = Pose::full(op3.rest_pose());
  m.poses.push_back(p);
  const auto measured = measure_written_loss(m, std::string(10, '\0'), MotionFormat("robotis"), op3);
  EXPECT_FALSE(measured.measured);
  EXPECT_THAT(measured.not_measured, HasSubstr("the written file does not read back"));
}

}  // namespace
}  // namespace kme
