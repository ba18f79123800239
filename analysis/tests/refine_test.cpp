// kme refine on the simulated Nao, with small budgets: the same seed gives the same motion with one
// or two threads; the result is never worse than the seed on its trials; every change is within its
// bounds; mirrored joints move together; a motion that falls for its timing is made to stay up;
// a search cancelled between generations returns the best so far.
#include <gtest/gtest.h>

#include <cmath>

#include "fixture.hpp"
#include "kme/analysis/refine.hpp"

namespace kme::analysis {
namespace {

using test::bundled;
using test::load_or_fail;
using test::motion_of;
using test::pose_with;

struct NaoRefine : ::testing::Test {
  RobotDescription robot = bundled("nao-academics");
  body::BodyModelPtr body = load_or_fail(robot);
  // symmetric arms out and back: stays up
  Motion arms() const {
    const auto out = pose_with(robot, {{"LShoulderPitch", 0.6}, {"RShoulderPitch", 0.6}, {"LShoulderRoll", 0.6},
                                       {"RShoulderRoll", -0.6}});
    return motion_of(robot, {{0.3, robot.rest_pose()}, {0.5, out}, {0.5, robot.rest_pose()}});
  }
  RefineOptions options(long budget, int jobs) const {
    RefineOptions o;
    o.trials.trials = 3;
    o.trials.seed = 42;
    o.trials.jobs = jobs;
    o.trials.check.settle = 0.2;
    o.trials.check.goal = SimGoal::end_pose;
    o.budget = budget;
    o.seed = 7;
    o.check_collisions = false;
    o.lambda = 4;
    return o;
  }
};

TEST_F(NaoRefine, SameSeedSameMotionWithOneOrTwoThreads) {
  const RefineReport one = refine(arms(), body, options(30, 1));
  const RefineReport two = refine(arms(), body, options(30, 2));
  ASSERT_TRUE(one.error.empty()) << one.error;
  ASSERT_TRUE(two.error.empty()) << two.error;
  EXPECT_EQ(one.motion, two.motion);  // bit for bit
  EXPECT_EQ(one.after.score, two.after.score);
  EXPECT_EQ(one.rollouts, two.rollouts);
  EXPECT_EQ(one.candidates, two.candidates);
  EXPECT_LE(one.rollouts, 30);
  EXPECT_EQ(one.generations, 2);  // 3 + 2 x 4 x 3 rollouts
  EXPECT_GT(one.generations, 0);
  // another seed searches elsewhere
  RefineOptions other = options(30, 2);
  other.seed = 8;
  const RefineReport three = refine(arms(), body, other);
  ASSERT_TRUE(three.error.empty()) << three.error;
  EXPECT_TRUE(three.motion != one.motion || !one.improved);
}

TEST_F(NaoRefine, NeverWorseThanTheSeedAndWithinBounds) {
  const Motion seed = arms();
  RefineOptions o = options(30, 2);
  o.max_offset = 0.1;
  const RefineReport r = refine(seed, body, o);
  ASSERT_TRUE(r.error.empty()) << r.error;
  EXPECT_LE(r.after.score, r.before.score);
  EXPECT_GE(r.after.success_rate, r.before.success_rate);
  // per pose: its time, and 26 joints: HeadPitch and 12 mirrored pairs (HeadYaw, its own mirror with
  // the sign turned, stays: an offset would turn the motion to one side)
  EXPECT_EQ(r.variables, 3 + 3 * 13);
  ASSERT_EQ(r.motion.poses.size(), seed.poses.size());
  for (std::size_t p = 0; p < seed.poses.size(); ++p) {
    const auto &a = seed.poses[p], &b = r.motion.poses[p];
    EXPECT_GE(b.time, 0.5 * a.time - 1e-9) << "pose " << p;
    EXPECT_LE(b.time, 2.0 * a.time + 1e-3) << "pose " << p;
    for (std::size_t j = 0; j < a.values.size(); ++j) {
      ASSERT_TRUE(b.values[j].has_value());
      EXPECT_LE(std::fabs(*b.values[j] - *a.values[j]), 0.1 + 1e-12) << robot.joints[j].name;
      EXPECT_TRUE(robot.joints[j].within_limits(*b.values[j])) << robot.joints[j].name;
    }
  }
  EXPECT_EQ(r.pose_changes.size(), seed.poses.size());
}

TEST_F(NaoRefine, MirroredJointsMoveTogetherUnlessAsymmetric) {
  const Motion seed = arms();
  RefineOptions o = options(30, 2);
  o.vary_time = false;
  o.joints = {"LShoulderRoll", "RShoulderRoll", "LElbowYaw", "RElbowYaw"};
  const RefineReport r = refine(seed, body, o);
  ASSERT_TRUE(r.error.empty()) << r.error;
  EXPECT_EQ(r.variables, 3 * 2);
  const int l = robot.index_of("LShoulderRoll"), rr = robot.index_of("RShoulderRoll");
  const double sign = robot.joints[static_cast<std::size_t>(l)].mirror_sign;
  for (std::size_t p = 0; p < seed.poses.size(); ++p) {
    const auto& a = seed.poses[p].values;
    const auto& b = r.motion.poses[p].values;
    const double dl = *b[static_cast<std::size_t>(l)] - *a[static_cast<std::size_t>(l)];
    const double dr = *b[static_cast<std::size_t>(rr)] - *a[static_cast<std::size_t>(rr)];
    EXPECT_NEAR(dr, sign * dl, 1e-12) << "pose " << p;  // unless a limit clamped one (not here: 0.3 rad inside)
    EXPECT_EQ(seed.poses[p].time, r.motion.poses[p].time);
  }
  o.asymmetric = true;
  EXPECT_EQ(refine(seed, body, o).variables, 3 * 4);
}

TEST_F(NaoRefine, ALeanThatFallsIsMadeToStayUp) {
  // straight legs tilted forward at the ankles: it falls on every trial; an ankle offset holds it
  const auto leaning = pose_with(robot, {{"LKneePitch", 0}, {"RKneePitch", 0}, {"LAnklePitch", -0.2}, {"RAnklePitch", -0.2}});
  const Motion seed = motion_of(robot, {{0.5, robot.rest_pose()}, {0.5, leaning}, {1.0, leaning}});
  RefineOptions o = options(60, 2);
  o.trials.trials = 2;
  o.trials.check.goal = SimGoal::stay_up;
  o.lambda = 0;
  o.vary_time = false;
  o.joints = {"LAnklePitch", "RAnklePitch"};
  const RefineReport r = refine(seed, body, o);
  ASSERT_TRUE(r.error.empty()) << r.error;
  EXPECT_EQ(r.variables, 3);
  EXPECT_EQ(r.before.success_rate, 0.0);
  EXPECT_EQ(r.after.success_rate, 1.0) << "score " << r.after.score << " after " << r.rollouts << " rollouts";
  EXPECT_TRUE(r.improved);
  ASSERT_FALSE(r.joint_changes.empty());
  EXPECT_EQ(r.joint_changes.front().joint.substr(1), "AnklePitch");
  EXPECT_GT(r.joint_changes.front().after, r.joint_changes.front().before);  // leaning less
}

TEST_F(NaoRefine, CancelledAfterTheFirstGenerationIsTheBestSoFar) {
  // cancelled once generation 1 has been reported: the result is what that one generation found
  RefineOptions o = options(60, 2);
  int reported = 0, asked = 0;
  o.progress = [&](const RefineProgress& p) { reported = p.generation; };
  o.cancelled = [&] {
    ++asked;
    return reported >= 1;
  };
  const RefineReport r = refine(arms(), body, o);
  ASSERT_TRUE(r.error.empty()) << r.error;
  EXPECT_TRUE(r.cancelled);
  EXPECT_EQ(r.generations, 1);
  EXPECT_EQ(asked, 2);  // before generation 1 and before generation 2
  EXPECT_EQ(r.rollouts, 3 + 4 * 3);
  EXPECT_LE(r.after.score, r.before.score);
  // the same as a search whose budget ends after one generation (cancelled only between them)
  RefineOptions one = options(3 + 4 * 3, 2);
  const RefineReport full = refine(arms(), body, one);
  EXPECT_FALSE(full.cancelled);
  EXPECT_EQ(full.generations, 1);
  EXPECT_EQ(r.motion, full.motion);
  EXPECT_EQ(r.after.score, full.after.score);
  // never asked to stop: not cancelled
  EXPECT_FALSE(refine(arms(), body, options(30, 2)).cancelled);
}

TEST_F(NaoRefine, SaysWhatIsWrong) {
  RefineOptions o = options(5, 1);
  EXPECT_NE(refine(arms(), body, o).error.find("less than two candidates"), std::string::npos);
  o = options(30, 1);
  o.joints = {"Tail"};
  EXPECT_NE(refine(arms(), body, o).error.find("'Tail' is not a joint"), std::string::npos);
  o = options(30, 1);
  o.vary_time = o.vary_joints = false;
  EXPECT_NE(refine(arms(), body, o).error.find("nothing to vary"), std::string::npos);
  EXPECT_EQ(refine(arms(), nullptr, o).error, "no physics model");
}

}  // namespace
}  // namespace kme::analysis
