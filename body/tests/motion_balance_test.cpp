// The stability margin of a motion: per pose as the robot holds it, and along the trajectory the
// robot is commanded.
#include <cmath>

#include "fixture.hpp"
#include "kme/body/motion_balance.hpp"
#include "kme/interpolation/trajectory.hpp"

namespace kme::body::test {
namespace {

// rest -> the right leg lifted (the CoM outside the left sole) in 1 s -> rest in 1 s
Motion lift_and_back(const RobotDescription& r) {
  Motion m;
  m.joints = r.joint_names();
  Pose rest;
  rest.name = "rest";
  rest.values = Pose::full(r.rest_pose());
  Pose lift = rest;
  lift.name = "lift";
  lift.values[static_cast<std::size_t>(r.index_of("RHipPitch"))] = -0.9;
  lift.values[static_cast<std::size_t>(r.index_of("RKneePitch"))] = 1.8;
  lift.values[static_cast<std::size_t>(r.index_of("RAnklePitch"))] = -0.9;
  Pose back = rest;
  back.name = "back";
  m.poses = {rest, lift, back};
  return m;
}

TEST(MotionBalance, EveryPoseAndThePlaybackBetweenThem) {
  const BodyModelPtr& model = nao_model();
  const RobotDescription& r = model->robot();
  const Trajectory t = resolve(lift_and_back(r), joint_limits(r));
  const MotionBalance b = motion_balance(model, t, 50);
  ASSERT_EQ(b.poses.size(), 3u);
  EXPECT_EQ(b.pose, (std::vector<std::size_t>{0, 1, 2}));
  EXPECT_EQ(b.time[0], 0.0);
  EXPECT_NEAR(b.time[2], t.duration(), 1e-12);
  // standing, on one leg, standing again
  EXPECT_GT(b.poses[0].margin, 0.03);
  EXPECT_LT(b.poses[1].margin, 0.0);
  EXPECT_EQ(b.poses[1].support.feet.size(), 1u);
  EXPECT_NEAR(b.poses[2].margin, b.poses[0].margin, 1e-9);
  // the same numbers as a pose measured alone
  BodyState s(model);
  EXPECT_NEAR(standing_balance(s, r.rest_pose()).margin, b.poses[0].margin, 1e-12);
  // along playback: samples every 20 ms to the end, the lowest one on one leg
  ASSERT_GE(b.times.size(), 2u);
  EXPECT_NEAR(b.times[1], 0.02, 1e-12);
  EXPECT_GE(b.times.back(), t.duration());
  EXPECT_LT(b.times.back() - 0.02, t.duration());
  EXPECT_LE(b.lowest, b.poses[1].margin + 1e-12);
  EXPECT_GT(b.outside_s, 0.02);
  EXPECT_LT(b.outside_s, t.duration());
  for (std::size_t i = 0; i < b.times.size(); ++i) EXPECT_GE(b.margins[i], b.lowest);
}

TEST(MotionBalance, OnePoseIsMeasuredToo) {
  const BodyModelPtr& model = nao_model();
  const RobotDescription& r = model->robot();
  Motion m = lift_and_back(r);
  m.poses.resize(1);
  const MotionBalance b = motion_balance(model, resolve(m, joint_limits(r)), 10);
  ASSERT_EQ(b.poses.size(), 1u);
  EXPECT_GT(b.poses[0].margin, 0.03);
  EXPECT_EQ(b.outside_s, 0.0);
}

}  // namespace
}  // namespace kme::body::test
