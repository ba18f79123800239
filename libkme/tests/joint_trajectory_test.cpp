// The one rule that turns a ROS 2 joint trajectory into a KME motion (play_motion2 files, the DDS
// bridge's JointTrajectory messages).
#include "kme/joint_trajectory.hpp"

#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "kme/interpolation/trajectory.hpp"
#include "test_util.hpp"

namespace kme {
namespace {

using ::testing::HasSubstr;

JointTrajectory two_joints() {
  JointTrajectory t;
  t.joint_names = {"HeadPitch", "HeadYaw"};
  t.points = {{{0.1, -0.2}, {}, 0.5}, {{0.3, 0.4}, {}, 2.0}};
  return t;
}

TEST(JointTrajectory, EachPointIsAPoseTimedFromThePointBefore) {
  const auto robot = test::bundled("nao-rc");
  const auto made = motion_from_trajectory(two_joints(), robot.joint_names());
  ASSERT_TRUE(made.motion) << made.error;
  const Motion& m = *made.motion;
  ASSERT_EQ(m.poses.size(), 2u);
  EXPECT_EQ(m.joints, robot.joint_names());
  EXPECT_DOUBLE_EQ(m.poses[0].time, 0.5);  // from where the robot is
  EXPECT_DOUBLE_EQ(m.poses[1].time, 1.5);
  EXPECT_EQ(m.poses[1].name, "pose 2");
  const auto yaw = static_cast<std::size_t>(robot.index_of("HeadYaw"));
  const auto pitch = static_cast<std::size_t>(robot.index_of("HeadPitch"));
  EXPECT_EQ(m.poses[1].values[yaw], 0.4);
  EXPECT_EQ(m.poses[1].values[pitch], 0.3);
  // a joint the trajectory does not name holds
  EXPECT_FALSE(m.poses[0].values[static_cast<std::size_t>(robot.index_of("LKneePitch"))]);
  EXPECT_EQ(m.poses[0].interpolation, Interpolation::linear);
  EXPECT_FALSE(made.velocities);
}

TEST(JointTrajectory, WhatJointTrajectoryControllerRefusesIsRefusedWithTheReason) {
  const auto joints = test::bundled("nao-rc").joint_names();
  const auto refused = [&](JointTrajectory t, const std::string& why, int point) {
    const auto made = motion_from_trajectory(t, joints);
    EXPECT_FALSE(made.motion);
    EXPECT_THAT(made.error, HasSubstr(why));
    EXPECT_EQ(made.point, point) << why;
  };
  JointTrajectory t = two_joints();
  t.joint_names[1] = "Tail";
  refused(t, "the robot has no joint Tail", -1);
  t = two_joints();
  t.joint_names[1] = "HeadPitch";
  refused(t, "joint HeadPitch is named twice", -1);
  t = two_joints();
  t.points[1].time_from_start = 0.5;
  refused(t, "times_from_start[1] = 0.5 is not after the time before it", 1);
  t = two_joints();
  t.points[0].time_from_start = -1;
  refused(t, "times_from_start[0] = -1", 0);
  t = two_joints();
  t.points[1].positions.pop_back();
  refused(t, "point 1 has 1 positions for 2 joint names", 1);
  t = two_joints();
  t.points[0].velocities = {1};
  refused(t, "point 0 has 1 velocities for 2 joint names", 0);
  t = two_joints();
  t.points[1].positions[0] = std::nan("");
  refused(t, "not a finite number", 1);
  t = two_joints();
  t.points[1].velocities = {0, INFINITY};
  refused(t, "not a finite number", 1);
  t = two_joints();
  t.points[1].time_from_start = 25 * 3600.0;
  refused(t, "more than 24 h", -1);
  refused(JointTrajectory{}, "no joint names or no points", -1);
  EXPECT_THAT(motion_from_trajectory(two_joints(), joints, UnknownJoints::refuse, 1).error,
              HasSubstr("2 points, more than the 1"));
}

TEST(JointTrajectory, UnknownJointsAreLeftOutWhenAsked) {
  const auto joints = test::bundled("nao-rc").joint_names();
  JointTrajectory t = two_joints();
  t.joint_names[1] = "Tail";
  const auto made = motion_from_trajectory(t, joints, UnknownJoints::drop);
  ASSERT_TRUE(made.motion) << made.error;
  EXPECT_EQ(made.dropped, std::vector<std::string>{"Tail"});
}

// with velocities, a segment is the cubic Hermite through both ends' positions and velocities, as
// joint_trajectory_controller plays it: checked against the formula at points inside the segment
TEST(JointTrajectory, VelocitiesPlayTheCubicThroughBothEnds) {
  const auto robot = test::bundled("nao-rc");
  JointTrajectory t;
  t.joint_names = {"HeadYaw"};
  t.points = {{{0.0}, {0.0}, 1.0}, {{0.5}, {0.4}, 3.0}, {{0.6}, {0.0}, 4.0}};
  const auto made = motion_from_trajectory(t, robot.joint_names());
  ASSERT_TRUE(made.motion) << made.error;
  EXPECT_TRUE(made.velocities);
  EXPECT_EQ(made.motion->poses[1].interpolation, Interpolation::bezier);
  // played from rest at the first point (no ease-in), wide velocity limits (no stretching)
  RobotDescription wide = robot;
  for (auto& j : wide.joints) j.max_velocity = 100;
  const auto traj = resolve(*made.motion, joint_limits(wide));
  ASSERT_NEAR(traj.duration(), 3.0, 1e-9);  // from the first point on
  const auto yaw = static_cast<std::size_t>(robot.index_of("HeadYaw"));
  std::vector<double> out(robot.size());
  const auto hermite = [](double p0, double v0, double p1, double v1, double T, double s) {
    const double u = s / T;
    const double h00 = 2 * u * u * u - 3 * u * u + 1, h10 = u * u * u - 2 * u * u + u;
    const double h01 = -2 * u * u * u + 3 * u * u, h11 = u * u * u - u * u;
    return h00 * p0 + h10 * T * v0 + h01 * p1 + h11 * T * v1;
  };
  // the plan starts at the first point (t = 1 in the message's time)
  for (double s : {0.25, 0.5, 1.0, 1.5, 1.9}) {
    traj.value(s, out);
    EXPECT_NEAR(out[yaw], hermite(0.0, 0.0, 0.5, 0.4, 2.0, s), 1e-9) << s;
  }
  for (double s : {0.25, 0.5, 0.75}) {
    traj.value(2.0 + s, out);
    EXPECT_NEAR(out[yaw], hermite(0.5, 0.4, 0.6, 0.0, 1.0, s), 1e-9) << s;
  }
  // the velocity at the middle point is the one given
  traj.derivative(2.0, 1, out);
  EXPECT_NEAR(out[yaw], 0.4, 1e-6);
}

}  // namespace
}  // namespace kme
