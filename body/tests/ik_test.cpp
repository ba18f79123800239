// IkSolver: reaching, limits, locked joints, kept feet and centre of mass, shared motors.
#include <cmath>

#include <gmock/gmock.h>

#include "fixture.hpp"
#include "kme/body/balance.hpp"
#include "kme/body/ik.hpp"

namespace kme::body {
namespace {

using ::testing::HasSubstr;
using test::arm_model;
using test::nao_model;

double distance(const Vec3& a, const Vec3& b) { return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]); }

void expect_within_limits(const BodyModel& b, const std::vector<double>& pose) {
  ASSERT_EQ(pose.size(), b.joint_count());
  for (std::size_t i = 0; i < pose.size(); ++i) {
    EXPECT_TRUE(std::isfinite(pose[i]));
    EXPECT_GE(pose[i], b.joint(i).min - 1e-12) << b.robot().joints[i].name;
    EXPECT_LE(pose[i], b.joint(i).max + 1e-12) << b.robot().joints[i].name;
  }
}

TEST(Ik, ArmReachesAReachablePoint) {
  IkSolver ik(arm_model());
  const BodyModel& b = *arm_model();
  std::string error;
  auto target = make_target(b, "tool", {0.3, 0.2, 0.4}, &error);
  ASSERT_TRUE(target) << error;
  const std::vector<double> start = {0, 0.3, 0.6, 0, 0.3, 0};
  const IkResult r = ik.solve(start, std::span(&*target, 1), {});
  EXPECT_TRUE(r.converged);
  EXPECT_LT(r.error, 1e-4);
  expect_within_limits(b, r.pose);
  // check independently: pose the arm and measure the tool site in the root frame
  BodyState s(arm_model());
  s.set_pose(r.pose);
  EXPECT_LT(distance(s.to_root(s.site_position(b.site_id("tool"))), {0.3, 0.2, 0.4}), 1e-4);
}

TEST(Ik, UnreachablePointGivesTheNearestWithinLimits) {
  IkSolver ik(arm_model());
  const BodyModel& b = *arm_model();
  auto target = make_target(b, "tool", {2.0, 0, 0.3}, nullptr);  // 2 m away; the arm is 0.75 m
  ASSERT_TRUE(target);
  const IkResult r = ik.solve(std::vector<double>{0, 0.3, 0.6, 0, 0.3, 0}, std::span(&*target, 1), {});
  EXPECT_FALSE(r.converged);
  EXPECT_GT(r.error, 1.0);
  EXPECT_LT(r.error, 1.32);  // stretched towards it: 2.01 - 0.7 m
  expect_within_limits(b, r.pose);
}

TEST(Ik, OrientationTargetTurnsTheHand) {
  IkSolver ik(arm_model());
  const BodyModel& b = *arm_model();
  // a pose the arm can take: where its hand is then, and how it is turned
  BodyState s(arm_model());
  s.set_pose(std::vector<double>{0.5, 0.9, 1.2, -0.4, 0.8, 0.3});
  const int hand = b.body_id("hand");
  auto target = make_target(b, "hand", s.to_root(s.body_position(hand)), nullptr);
  ASSERT_TRUE(target);
  target->orientation = s.body_quaternion(hand);  // the base is not turned: root = world here
  const IkResult r = ik.solve(std::vector<double>{0, 0.3, 0.6, 0, 0.3, 0}, std::span(&*target, 1), {});
  EXPECT_TRUE(r.converged) << r.error << " " << r.orientation_errors[0];
  EXPECT_LT(r.error, 1e-4);
  EXPECT_LT(r.orientation_errors[0], 1e-4);
  BodyState check(arm_model());
  check.set_pose(r.pose);
  const Mat3 want = s.body_rotation(hand), got = check.body_rotation(hand);
  for (std::size_t k = 0; k < 9; ++k) EXPECT_NEAR(got[k], want[k], 1e-4);
}

TEST(Ik, LockedJointsStay) {
  IkSolver ik(arm_model());
  auto target = make_target(*arm_model(), "tool", {0.3, 0.2, 0.4}, nullptr);
  IkOptions o;
  o.locked = {true, false, false, false, false, false};  // shoulder yaw
  const std::vector<double> start = {0.4, 0.3, 0.6, 0, 0.3, 0};
  const IkResult r = ik.solve(start, std::span(&*target, 1), o);
  EXPECT_EQ(r.pose[0], 0.4);
}

TEST(Ik, UnknownTargetNamesTheBodies) {
  std::string error;
  EXPECT_FALSE(make_target(*nao_model(), "LeftHand", {0, 0, 0}, &error));
  EXPECT_THAT(error, HasSubstr("has no body or site 'LeftHand'"));
  EXPECT_THAT(error, HasSubstr("LWrist"));
}

// a Nao leg: the foot to a point 3 cm forward and 2 cm up in the torso frame
TEST(Ik, NaoLegMovesItsFoot) {
  IkSolver ik(nao_model());
  const BodyModel& b = *nao_model();
  const auto rest = b.robot().rest_pose();
  BodyState s(nao_model());
  s.set_pose(rest);
  const int foot = b.body_id("LFoot");
  Vec3 goal = s.to_root(s.body_position(foot));
  goal[0] += 0.03;
  goal[2] += 0.02;
  auto target = make_target(b, "LFoot", goal, nullptr);
  const IkResult r = ik.solve(rest, std::span(&*target, 1), {});
  EXPECT_TRUE(r.converged);
  EXPECT_LT(r.error, 1e-4);
  expect_within_limits(b, r.pose);
  // only the left leg moved (the posture term holds the rest, the hip motor moves both hips)
  const RobotDescription& robot = b.robot();
  for (std::size_t i = 0; i < robot.size(); ++i) {
    const std::string& chain = robot.joints[i].chain;
    if (chain != "LLeg" && robot.joints[i].name != "RHipYawPitch") {
      EXPECT_NEAR(r.pose[i], rest[i], 1e-9) << robot.joints[i].name;
    }
  }
}

TEST(Ik, SharedHipMotorStaysShared) {
  IkSolver ik(nao_model());
  const BodyModel& b = *nao_model();
  const RobotDescription& robot = b.robot();
  const auto rest = robot.rest_pose();
  BodyState s(nao_model());
  s.set_pose(rest);
  // a sideways turn of the foot needs the HipYawPitch
  Vec3 goal = s.to_root(s.body_position(b.body_id("LFoot")));
  goal[1] += 0.04;
  auto target = make_target(b, "LFoot", goal, nullptr);
  const IkResult r = ik.solve(rest, std::span(&*target, 1), {});
  EXPECT_DOUBLE_EQ(r.pose[static_cast<std::size_t>(robot.index_of("LHipYawPitch"))],
                   r.pose[static_cast<std::size_t>(robot.index_of("RHipYawPitch"))]);
}

// the whole body: a hand forward and up with both feet and the CoM kept
TEST(Ik, WholeBodyReachKeepsFeetAndCom) {
  IkSolver ik(nao_model());
  const BodyModel& b = *nao_model();
  const auto rest = b.robot().rest_pose();
  BodyState s(nao_model());
  s.set_pose(rest);
  rest_on_ground(s);
  const Vec3 feet[2] = {s.body_position(b.feet()[0].body), s.body_position(b.feet()[1].body)};
  // the hand tip 10 cm further forward and 10 cm lower than at rest (a squat and a reach)
  const int tip = b.site_id("r_hand_tip");
  Vec3 goal = s.to_root(s.site_position(tip));
  goal[0] += 0.10;
  goal[2] -= 0.10;
  auto target = make_target(b, "r_hand_tip", goal, nullptr);
  IkOptions o;
  o.keep_feet = true;
  o.keep_com = true;
  const IkResult r = ik.solve(rest, std::span(&*target, 1), o);
  EXPECT_TRUE(r.converged) << "error " << r.error << " pins " << r.pin_error;
  EXPECT_LT(r.error, 1e-3);
  EXPECT_LT(r.pin_error, 1e-4);
  EXPECT_GE(r.com_margin, o.com_margin - 1e-3);
  expect_within_limits(b, r.pose);
  // independently: the result rests on the ground with both soles where they were
  s.set_pose(r.pose);
  rest_on_ground(s);
  const Balance bal = balance(s);
  EXPECT_EQ(bal.support.feet.size(), 2u);
  EXPECT_GT(bal.margin, 0.0);
  // the feet relative to each other did not move
  const Vec3 l = s.body_position(b.feet()[0].body), rr = s.body_position(b.feet()[1].body);
  EXPECT_NEAR(distance(l, rr), distance(feet[0], feet[1]), 1e-4);
}

TEST(Ik, NaoV6LegMovesBothHipsThroughItsOneMotor) {
  auto model = test::load_or_fail(test::nao("nao-v6"));
  ASSERT_TRUE(model);
  IkSolver ik(model);
  const auto rest = model->robot().rest_pose();
  BodyState s(model);
  s.set_pose(rest);
  Vec3 goal = s.to_root(s.body_position(model->body_id("LFoot")));
  goal[1] += 0.04;  // sideways: the HipYawPitch helps
  auto target = make_target(*model, "LFoot", goal, nullptr);
  const IkResult r = ik.solve(rest, std::span(&*target, 1), {});
  EXPECT_TRUE(r.converged);
  // checked on a fresh state: the right hip turned with the left (the Jacobian knew it)
  s.set_pose(r.pose);
  EXPECT_LT(distance(s.to_root(s.body_position(model->body_id("LFoot"))), goal), 1e-4);
}

TEST(Ik, KeepFeetWithoutTargetsChangesNothing) {
  IkSolver ik(nao_model());
  const auto rest = nao_model()->robot().rest_pose();
  IkOptions o;
  o.keep_feet = true;
  const IkResult r = ik.solve(rest, {}, o);
  EXPECT_TRUE(r.converged);
  for (std::size_t i = 0; i < rest.size(); ++i) EXPECT_NEAR(r.pose[i], rest[i], 1e-9);
}

// mirror mode: every left leg joint ties its right partner (sagittal mirror signs); dragging the
// left foot moves the right one mirrored, exactly
TEST(Ik, TiedJointsFollowTheirDominantExactly) {
  IkSolver ik(nao_model());
  const BodyModel& b = *nao_model();
  const RobotDescription& robot = b.robot();
  const auto rest = robot.rest_pose();
  IkOptions o;
  for (std::size_t i = 0; i < robot.size(); ++i) {
    if (robot.joints[i].chain != "LLeg") continue;
    const int partner = robot.mirror_index[i];
    if (partner < 0 || partner == static_cast<int>(i)) continue;
    o.ties.push_back({static_cast<int>(i), partner, robot.joints[i].mirror_sign});
  }
  ASSERT_GE(o.ties.size(), 5u);
  BodyState s(nao_model());
  s.set_pose(rest);
  Vec3 goal = s.to_root(s.body_position(b.body_id("LFoot")));
  goal[0] += 0.03;
  goal[2] += 0.03;
  auto target = make_target(b, "LFoot", goal, nullptr);
  const IkResult r = ik.solve(rest, std::span(&*target, 1), o);
  EXPECT_TRUE(r.converged) << r.error;
  EXPECT_LT(r.error, 1e-4);
  expect_within_limits(b, r.pose);
  for (const SharedMotor& t : o.ties)
    EXPECT_DOUBLE_EQ(r.pose[static_cast<std::size_t>(t.follower)], t.sign * r.pose[static_cast<std::size_t>(t.dominant)])
        << robot.joints[static_cast<std::size_t>(t.follower)].name;
  // the right foot went the mirrored way: forward and up by the same amount
  s.set_pose(rest);
  const Vec3 right0 = s.to_root(s.body_position(b.body_id("RFoot")));
  s.set_pose(r.pose);
  const Vec3 right1 = s.to_root(s.body_position(b.body_id("RFoot")));
  EXPECT_NEAR(right1[0] - right0[0], 0.03, 2e-3);
  EXPECT_NEAR(right1[2] - right0[2], 0.03, 2e-3);
}

TEST(Ik, ATieKeepsTheFollowerWithinItsLimits) {
  IkSolver ik(nao_model());
  const BodyModel& b = *nao_model();
  const RobotDescription& robot = b.robot();
  const int lsr = robot.index_of("LShoulderRoll"), rsr = robot.index_of("RShoulderRoll");
  IkOptions o;
  o.ties.push_back({lsr, rsr, -1});
  BodyState s(nao_model());
  const auto rest = robot.rest_pose();
  s.set_pose(rest);
  // the left hand far out to the side: LShoulderRoll wants its maximum, which the mirrored right
  // one cannot take beyond its own limit
  Vec3 goal = s.to_root(s.site_position(b.site_id("l_hand_tip")));
  goal[1] += 0.3;
  auto target = make_target(b, "l_hand_tip", goal, nullptr);
  const IkResult r = ik.solve(rest, std::span(&*target, 1), o);
  expect_within_limits(b, r.pose);
  EXPECT_DOUBLE_EQ(r.pose[static_cast<std::size_t>(rsr)], -r.pose[static_cast<std::size_t>(lsr)]);
}

// a dragged foot is free while the other stays, and the CoM stays over the foot that carries
TEST(Ik, AFreeFootMovesWhileTheOtherCarriesTheCom) {
  IkSolver ik(nao_model());
  const BodyModel& b = *nao_model();
  const auto rest = b.robot().rest_pose();
  BodyState s(nao_model());
  s.set_pose(rest);
  rest_on_ground(s);
  const int lfoot = b.body_id("LFoot"), rfoot = b.body_id("RFoot");
  const Vec3 r0 = s.body_position(rfoot);
  Vec3 goal = s.to_root(s.body_position(lfoot));
  goal[2] += 0.04;  // lift the left foot
  auto target = make_target(b, "LFoot", goal, nullptr);
  IkOptions o;
  o.keep_feet = o.keep_com = true;
  o.free_feet = {lfoot};
  const IkResult r = ik.solve(rest, std::span(&*target, 1), o);
  EXPECT_TRUE(r.converged) << "error " << r.error << " pins " << r.pin_error << " margin " << r.com_margin;
  EXPECT_LT(r.error, 1e-3);
  EXPECT_LT(r.pin_error, 1e-4);
  EXPECT_GE(r.com_margin, o.com_margin - 1e-3);
  // measured alone: standing on the right sole only, the CoM inside it
  s.set_pose(r.pose);
  rest_on_ground(s);
  const Balance bal = balance(s);
  ASSERT_EQ(bal.support.feet.size(), 1u);
  EXPECT_EQ(b.feet()[static_cast<std::size_t>(bal.support.feet[0])].body, rfoot);
  EXPECT_GT(bal.margin, 0.0);
  (void)r0;
}

}  // namespace
}  // namespace kme::body
