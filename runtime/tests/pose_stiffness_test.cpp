// A pose's stiffness (Pose::stiffness, rUNSWift's '$' lines, B-Human's per-limb stiffness): the loop
// takes it from the start of the transition into the pose, ramps it as a `stiffness` request, keeps
// it after the motion, and a later request for one joint leaves the others as the motion set them.
// Played in lock-step: every cycle is checked, none is timed.
#include <gtest/gtest.h>

#include "test_support.hpp"

namespace kme::server::test {
namespace {

struct Stiffness {
  std::size_t head, shoulder;
  Motion motion;
};

// three poses of 0.5 s; pose 2 lets the head go (0) and softens LShoulderPitch (0.4), pose 3
// stiffens the head again
Stiffness three_poses(const RobotDescription& robot) {
  Stiffness s{static_cast<std::size_t>(robot.index_of("HeadYaw")), static_cast<std::size_t>(robot.index_of("LShoulderPitch")), {}};
  s.motion.robot = robot.name;
  s.motion.joints = robot.joint_names();
  for (int p = 0; p < 3; ++p) {
    Pose pose;
    pose.time = 0.5;
    pose.values = Pose::full(robot.rest_pose());
    s.motion.poses.push_back(pose);
  }
  s.motion.poses[1].stiffness.assign(robot.size(), std::nullopt);
  s.motion.poses[1].stiffness[s.head] = 0.0;
  s.motion.poses[1].stiffness[s.shoulder] = 0.4;
  s.motion.poses[2].stiffness.assign(robot.size(), std::nullopt);
  s.motion.poses[2].stiffness[s.head] = 1.0;
  return s;
}

std::unique_ptr<ControlLoop> lock_step(const RobotDescription& robot, LoopOptions options) {
  std::string error;
  auto hw = make_hardware("ideal", &error);
  EXPECT_TRUE(hw) << error;
  auto loop = std::make_unique<ControlLoop>(robot, std::move(hw), options);
  EXPECT_TRUE(loop->start_lock_step(&error)) << error;
  return loop;
}

TEST(PoseStiffness, TakenFromTheTransitionIntoItsPoseRampedAndKeptAfterTheMotion) {
  const RobotDescription robot = bundled_robot("nao-rc");
  const Stiffness s = three_poses(robot);
  LoopOptions o = Rig::fast();
  o.stiffness_ramp_s = 0.2;  // 0 -> 1 in 0.2 s, well within a pose
  auto loop = lock_step(robot, o);
  loop->run_motion(s.motion, 1.0, 0);
  const std::size_t other = static_cast<std::size_t>(robot.index_of("RKneePitch"));
  int seen[3] = {0, 0, 0};
  double last_head = 1.0;
  for (int c = 0; c < 400; ++c) {
    ASSERT_TRUE(loop->step());
    const Snapshot snap = loop->snapshot();
    if (!snap.moving) break;
    ASSERT_GE(snap.pose_index, 0);
    ASSERT_LE(snap.pose_index, 2);
    const int p = snap.pose_index;
    ++seen[p];
    const double head = snap.stiffness[s.head];
    // a joint no pose sets keeps its stiffness
    EXPECT_EQ(snap.stiffness[other], 1.0) << "cycle " << c;
    if (p == 0) {
      EXPECT_EQ(head, 1.0) << "cycle " << c;
    }
    // never a jump: at most one ramp step per cycle (10 ms of 0.2 s)
    EXPECT_LE(std::abs(head - last_head), 0.01 / 0.2 + 1e-9) << "cycle " << c;
    last_head = head;
    // by the end of a pose its stiffness is reached
    if (p == 1 && seen[1] == 45) {
      EXPECT_EQ(head, 0.0);
      EXPECT_NEAR(snap.stiffness[s.shoulder], 0.4, 1e-12);
    }
    if (p == 2 && seen[2] == 45) {
      EXPECT_EQ(head, 1.0);
    }
  }
  EXPECT_GE(seen[1], 45);
  EXPECT_GE(seen[2], 45);
  // after the motion: what its poses set stays
  for (int c = 0; c < 30; ++c) ASSERT_TRUE(loop->step());
  Snapshot after = loop->snapshot();
  EXPECT_FALSE(after.moving);
  EXPECT_EQ(after.stiffness[s.head], 1.0);
  EXPECT_NEAR(after.stiffness[s.shoulder], 0.4, 1e-12);
  // a request for one joint changes that one only: LShoulderPitch keeps the motion's 0.4
  loop->set_stiffness(static_cast<int>(other), 0.5);
  for (int c = 0; c < 30; ++c) ASSERT_TRUE(loop->step());
  after = loop->snapshot();
  EXPECT_NEAR(after.stiffness[other], 0.5, 1e-12);
  EXPECT_NEAR(after.stiffness[s.shoulder], 0.4, 1e-12);
  EXPECT_EQ(after.stiffness[s.head], 1.0);
  loop->stop();
}

TEST(PoseStiffness, PlayedFromALaterPoseTheEaseInTakesTheStiffnessOfThePosesBefore) {
  const RobotDescription robot = bundled_robot("nao-rc");
  const Stiffness s = three_poses(robot);
  LoopOptions o = Rig::fast();
  o.stiffness_ramp_s = 0;  // at once: what is desired is applied
  auto loop = lock_step(robot, o);
  loop->run_motion(s.motion, 1.0, 2);
  ASSERT_TRUE(loop->step());
  const Snapshot first = loop->snapshot();
  ASSERT_TRUE(first.moving);
  EXPECT_EQ(first.stiffness[s.head], 1.0);                  // pose 3's own
  EXPECT_NEAR(first.stiffness[s.shoulder], 0.4, 1e-12);     // pose 2's, which played before it
  loop->stop();
}

TEST(PoseStiffness, AMotionThatSetsNoneLeavesTheStiffnessAsItIs) {
  const RobotDescription robot = bundled_robot("nao-rc");
  Stiffness s = three_poses(robot);
  for (Pose& p : s.motion.poses) p.stiffness.clear();
  LoopOptions o = Rig::fast();
  o.stiffness_ramp_s = 0;
  auto loop = lock_step(robot, o);
  loop->set_stiffness(static_cast<int>(s.head), 0.3);
  loop->run_motion(s.motion, 1.0, 0);
  for (int c = 0; c < 200; ++c) {
    ASSERT_TRUE(loop->step());
    ASSERT_NEAR(loop->snapshot().stiffness[s.head], 0.3, 1e-12) << "cycle " << c;
  }
  loop->stop();
}

}  // namespace
}  // namespace kme::server::test
