// The physics check on the real simulated Nao (data/models/nao.xml through nao-academics): a
// motion that stays standing, motions that fall, a start lying face up, a start at a pose. Each
// run is a few simulated seconds. And the start and goal texts of kme check --sim and kme refine.
#include <gtest/gtest.h>

#include "fixture.hpp"
#include "kme/analysis/sim_check.hpp"
#include "kme/formats/motion_file.hpp"
#include "kme/testing/fixtures.hpp"

namespace kme::analysis {
namespace {

using test::bundled;
using test::load_or_fail;
using test::motion_of;
using test::pose_with;

struct Nao : ::testing::Test {
  RobotDescription robot = bundled("nao-academics");
  body::BodyModelPtr body = load_or_fail(robot);
};

bool has(const SimReport& r, const std::string& kind) {
  for (const auto& f : r.findings)
    if (f.kind == kind) return true;
  return false;
}

const SimJoint& joint(const SimReport& r, const std::string& name) {
  for (const auto& j : r.joints)
    if (j.name == name) return j;
  ADD_FAILURE() << "no joint " << name;
  return r.joints.front();
}

TEST_F(Nao, AGentleArmWaveStaysStanding) {
  const auto rest = robot.rest_pose();
  const Motion wave = motion_of(robot, {{0.5, rest},
                                        {1.0, pose_with(robot, {{"RShoulderPitch", -0.5}, {"RShoulderRoll", -0.6}})},
                                        {0.5, pose_with(robot, {{"RShoulderPitch", -0.5}, {"RShoulderRoll", -0.2}})},
                                        {1.0, rest}});
  SimCheckOptions o;
  o.settle = 0.5;
  const SimReport r = simulate(wave, body, o);
  ASSERT_TRUE(r.error.empty()) << r.error;
  EXPECT_FALSE(r.fell);
  EXPECT_TRUE(r.completed);
  EXPECT_TRUE(r.started_upright);
  EXPECT_TRUE(r.ended_upright);
  EXPECT_TRUE(r.ok()) << (r.findings.empty() ? "" : r.findings.front().message);
  EXPECT_NEAR(r.planned, 3.0, 0.2);  // the server's plan: the motion's own times from the rest pose
  EXPECT_GE(r.simulated, r.planned + 0.5 - 1e-9);
  EXPECT_LT(r.end_error, 0.1);
  // standing on its soles: torso about 30 cm up, level, feet that did not slide
  EXPECT_GT(r.torso_height, 0.25);
  EXPECT_LT(std::fabs(r.roll) + std::fabs(r.pitch), 0.2);
  ASSERT_EQ(r.feet.size(), 2u);
  for (const auto& f : r.feet) {
    EXPECT_GT(f.loaded, 0.9) << f.name;
    EXPECT_LT(f.slip, 0.01) << f.name;
  }
  // the arm moved: the servo worked and lagged a little behind its command; the legs carry the body
  const SimJoint& arm = joint(r, "RShoulderPitch");
  EXPECT_GT(arm.peak_error, 0.001);
  EXPECT_LT(arm.peak_error, o.max_tracking);
  EXPECT_GT(arm.peak_torque, 0.05);
  EXPECT_GT(joint(r, "LKneePitch").peak_torque, 0.3);
  for (const auto& j : r.joints) EXPECT_LE(j.peak_torque, j.effort + 1e-9) << j.name;
}

TEST_F(Nao, AFastDeepBowFalls) {
  const auto bowed = pose_with(robot, {{"LHipPitch", -1.5}, {"RHipPitch", -1.5}, {"LKneePitch", 0},
                                        {"RKneePitch", 0}, {"LAnklePitch", -0.6}, {"RAnklePitch", -0.6}});
  const Motion bow = motion_of(robot, {{0.5, robot.rest_pose()}, {0.3, bowed}, {1.5, bowed}});
  SimCheckOptions o;
  o.settle = 0.5;
  const SimReport r = simulate(bow, body, o);
  ASSERT_TRUE(r.error.empty()) << r.error;
  EXPECT_TRUE(r.fell);
  EXPECT_TRUE(has(r, "fall"));
  EXPECT_GT(r.fall_time, 0.5);  // not before the bow
  EXPECT_FALSE(r.ended_upright);
  EXPECT_LT(r.torso_height, 0.2);
  EXPECT_FALSE(r.ok());
}

TEST_F(Nao, ALegSwingFalls) {
  const Motion swing = motion_of(robot, {{0.5, robot.rest_pose()},
                                         {0.25, pose_with(robot, {{"LHipRoll", 0.7}, {"LHipPitch", -1.2}, {"LKneePitch", 0.2}})},
                                         {1.0, pose_with(robot, {{"LHipRoll", 0.7}, {"LHipPitch", -1.2}, {"LKneePitch", 0.2}})}});
  SimCheckOptions o;
  o.settle = 0.5;
  const SimReport r = simulate(swing, body, o);
  ASSERT_TRUE(r.error.empty()) << r.error;
  EXPECT_TRUE(r.fell);
  ASSERT_TRUE(has(r, "fall"));
  EXPECT_GE(r.fall_pose, 1);
}

// an FC Portugal crouch read onto the Nao keeps it standing; the same crouch with the hip and ankle
// pitch signs not turned into the Nao's convention (hips bent back) falls: the reader's signs are
// what holds it up, not luck
TEST_F(Nao, AnFcPortugalCrouchStaysUpAndWithItsPitchSignsFlippedFalls) {
  auto read = read_motion_file(kme::testing::fixture("foreign/crouch.xml"), &robot);
  ASSERT_TRUE(read.motion) << read.diagnostics.to_string();
  SimCheckOptions o;
  o.settle = 0.5;
  const SimReport crouch = simulate(*read.motion, body, o);
  ASSERT_TRUE(crouch.error.empty()) << crouch.error;
  EXPECT_FALSE(crouch.fell);
  EXPECT_TRUE(crouch.ended_upright);
  Motion flipped = *read.motion;
  for (const char* name : {"LHipPitch", "RHipPitch", "LAnklePitch", "RAnklePitch"}) {
    const auto j = static_cast<std::size_t>(robot.index_of(name));
    for (auto& pose : flipped.poses)
      if (pose.values[j]) pose.values[j] = -*pose.values[j];
  }
  const SimReport wrong = simulate(flipped, body, o);
  ASSERT_TRUE(wrong.error.empty()) << wrong.error;
  EXPECT_TRUE(wrong.fell);
}

TEST_F(Nao, FaceUpStartLiesOnItsBack) {
  const auto rest = robot.rest_pose();
  const Motion arms = motion_of(robot, {{0.5, rest}, {1.0, pose_with(robot, {{"LShoulderPitch", 0.5}, {"RShoulderPitch", 0.5}})}});
  SimCheckOptions o;
  o.start.kind = SimStart::Kind::face_up;
  o.settle = 0.5;
  const SimReport r = simulate(arms, body, o);
  ASSERT_TRUE(r.error.empty()) << r.error;
  EXPECT_EQ(r.start, "face up");
  EXPECT_FALSE(r.started_upright);
  EXPECT_FALSE(r.ended_upright);
  EXPECT_FALSE(r.fell);  // lying from the start is no fall
  EXPECT_TRUE(r.completed);
  EXPECT_LT(r.torso_height, 0.15);
  // on its back: pitched about -90 degrees (the front faces up)
  EXPECT_NEAR(r.pitch, -1.57, 0.35);
  // from lying, the goal is to stand up: not met, said with the posture, and a finding
  EXPECT_EQ(r.goal, SimGoal::stand_up);
  EXPECT_FALSE(r.goal_met);
  EXPECT_EQ(r.posture, "lying on its back");
  EXPECT_NE(r.verdict.find("did not stand up: torso at"), std::string::npos) << r.verdict;
  EXPECT_TRUE(has(r, "goal"));
}

TEST_F(Nao, StandingIsNotAStandUpAndLyingIsNotStayingUp) {
  const auto rest = robot.rest_pose();
  const Motion still = motion_of(robot, {{0.5, rest}});
  SimCheckOptions o;
  o.settle = 1.0;
  o.goal = SimGoal::stand_up;
  SimReport r = simulate(still, body, o);
  ASSERT_TRUE(r.error.empty()) << r.error;
  EXPECT_TRUE(r.goal_met) << r.verdict;  // upright all along
  EXPECT_EQ(r.posture, "upright");
  EXPECT_EQ(r.verdict, "stayed up (it started upright)");
  // face down on the floor, judged as stay-up: never up, a finding
  o.goal = SimGoal::stay_up;
  o.start.kind = SimStart::Kind::face_down;
  r = simulate(still, body, o);
  EXPECT_FALSE(r.goal_met);
  EXPECT_EQ(r.posture, "lying on its front");
  EXPECT_TRUE(has(r, "goal"));
  // and on its right side
  o.start.kind = SimStart::Kind::side_right;
  r = simulate(still, body, o);
  EXPECT_EQ(r.posture, "lying on its right side") << r.verdict;
}

TEST_F(Nao, StartsAtAPose) {
  // standing in a squat, a motion that squats: the server plans no ease-in from the rest pose
  const auto squat = pose_with(robot, {{"LHipPitch", -0.8}, {"RHipPitch", -0.8}, {"LKneePitch", 1.6},
                                       {"RKneePitch", 1.6}, {"LAnklePitch", -0.8}, {"RAnklePitch", -0.8}});
  const Motion hold = motion_of(robot, {{0.5, squat}, {0.5, squat}});
  SimCheckOptions o;
  o.settle = 0.2;
  o.start.pose = squat;
  const SimReport at = simulate(hold, body, o);
  ASSERT_TRUE(at.error.empty()) << at.error;
  EXPECT_EQ(at.start, "standing at a pose");
  EXPECT_FALSE(at.fell);
  // lower than standing at rest (about 0.33 m)
  o.start.pose.clear();
  const SimReport from_rest = simulate(hold, body, o);
  EXPECT_LT(at.torso_height, from_rest.torso_height + 0.005);
  EXPECT_LT(joint(at, "LKneePitch").peak_error, joint(from_rest, "LKneePitch").peak_error);
}

TEST_F(Nao, MotionForAnotherRobotIsAnError) {
  Motion other;
  other.joints = {"a", "b"};
  const SimReport r = simulate(other, body, SimCheckOptions{});
  EXPECT_NE(r.error.find("not those of robot"), std::string::npos) << r.error;
}

TEST_F(Nao, StartAndGoalTextsAsTheCommandLineTakesThem) {
  const auto up = pose_with(robot, {{"LShoulderPitch", 0.2}});
  Motion m = motion_of(robot, {{0.5, robot.rest_pose()}, {0.5, up}});
  std::string error;
  // standing, pose:N, lying in pose 1, @N or the rest pose
  EXPECT_FALSE(parse_start("standing", m, robot, nullptr, &error)->lying());
  EXPECT_EQ(parse_start("pose:2", m, robot, nullptr, &error)->pose, whole_pose(m, robot, 1));
  const auto down = parse_start("face-down", m, robot, nullptr, &error);
  ASSERT_TRUE(down);
  EXPECT_EQ(down->kind, SimStart::Kind::face_down);
  EXPECT_EQ(down->pose, whole_pose(m, robot, 0));
  EXPECT_EQ(parse_start("side-left@2", m, robot, nullptr, &error)->pose, whole_pose(m, robot, 1));
  EXPECT_TRUE(parse_start("face-up:rest", m, robot, nullptr, &error)->pose.empty());
  // a file through the reader, and without one an error
  const auto read = [&](const std::string& path) {
    EXPECT_EQ(path, "lying.json");
    return up;
  };
  EXPECT_EQ(parse_start("face-up:lying.json", m, robot, read, &error)->pose, up);
  EXPECT_FALSE(parse_start("start.json", m, robot, nullptr, &error));
  EXPECT_NE(error.find("pose file"), std::string::npos) << error;
  // what is wrong, without the text (the caller names it)
  EXPECT_FALSE(parse_start("face-down@3", m, robot, nullptr, &error));
  EXPECT_EQ(error, "takes a pose of the motion, 1 to 2");
  EXPECT_FALSE(parse_start("sideways", m, robot, nullptr, &error));
  EXPECT_EQ(error.rfind("not a start (", 0), 0u) << error;
  // the motion's own start and goal are the defaults; a given one wins
  EXPECT_EQ(start_text("", m), "standing");
  m.start = "face-up";
  m.goal = "stand-up";
  EXPECT_EQ(start_text("", m), "face-up");
  EXPECT_EQ(start_text("pose:2", m), "pose:2");
  EXPECT_EQ(goal_for("auto", m), SimGoal::stand_up);
  EXPECT_EQ(goal_for("", m), SimGoal::stand_up);
  EXPECT_EQ(goal_for("stay-up", m), SimGoal::stay_up);
  m.goal.clear();
  EXPECT_EQ(goal_for("auto", m), SimGoal::automatic);
}

}  // namespace
}  // namespace kme::analysis

#include "kme/analysis/behaviour_sim.hpp"
#include "kme/behaviour_file.hpp"

namespace kme::analysis {
namespace {

// a behaviour's trial is perturbed as a motion's is: the model too (masses, friction, servos), not
// only latency, noise and the start (the behaviour check had a set-up of its own that skipped it)
TEST(BehaviourSim, ATrialsPerturbedModelIsTheOneTheBehaviourPlaysOn) {
  const auto robot = test::bundled("nao-rc");
  const auto body = test::load_or_fail(robot);
  ASSERT_TRUE(body);
  const auto b = load_behaviour_text("kme-behaviour 1\nrobot nao-rc\nwait 1.5\n", test::kTestData + "/stand.kbeh", &robot);
  ASSERT_TRUE(b.tree) << b.diagnostics.to_string();
  SimCheckOptions o;
  const auto steady = simulate_behaviour(b, body, o, 10);
  ASSERT_TRUE(steady.error.empty()) << steady.error;
  EXPECT_TRUE(steady.ended_upright) << steady.verdict;
  // servos at 2 % of their strength cannot hold the robot up
  SimPerturbation weak;
  weak.servo_strength.assign(robot.size(), 0.02);
  const auto collapsed = simulate_behaviour(b, body, o, 10, &weak);
  ASSERT_TRUE(collapsed.error.empty()) << collapsed.error;
  EXPECT_FALSE(collapsed.ended_upright) << collapsed.verdict;
}

}  // namespace
}  // namespace kme::analysis
