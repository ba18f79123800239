// stretch and clamp: the fixed motion passes the analysis, and only as much was changed as needed.
#include <cmath>

#include <gtest/gtest.h>

#include "fixture.hpp"
#include "kme/analysis/fix.hpp"

namespace kme::analysis {
namespace {

using test::load_or_fail;
using test::motion_of;
using test::testbot;

AnalysisOptions only(std::initializer_list<FindingKind> kinds) {
  AnalysisOptions o;
  o.kinds = kinds;
  o.torque = TorqueLimit::stall;
  return o;
}

bool has_finding_on(const Motion& m, const body::BodyModelPtr& model, const AnalysisOptions& o, int pose) {
  for (const Finding& f : analyze(m, model, o).findings)
    if (f.pose == pose) return true;
  return false;
}

// the pendulum held horizontal (0.98 N m against gravity, its stall torque 1.5) swings up by 1 rad
// in 0.4 s: minimum-jerk's peak acceleration 5.77 / T^2 rad/s^2 needs 0.03 N m s^2 x that on top
// of gravity, more than the stall torque; about 0.57 s is enough
TEST(Stretch, APendulumSwingIsLengthenedJustEnoughForItsStallTorque) {
  auto model = load_or_fail(testbot("pendulum"));
  const Motion m = motion_of(model->robot(), {{1, {0.0}}, {0.4, {1.0}}, {2, {0.0}}}, Interpolation::minimum_jerk);
  const AnalysisOptions torque = only({FindingKind::torque});
  ASSERT_TRUE(has_finding_on(m, model, torque, 1));
  StretchOptions so;
  so.kinds = {FindingKind::torque};
  const FixResult fixed = stretch(m, model, torque, so);
  ASSERT_EQ(fixed.changes.size(), 1u);
  const FixChange& c = fixed.changes[0];
  EXPECT_EQ(c.pose, 1);
  EXPECT_EQ(c.joint, -1);
  EXPECT_EQ(c.reason, FindingKind::torque);
  EXPECT_DOUBLE_EQ(c.before, 0.4);
  EXPECT_GT(c.after, 0.5);
  EXPECT_LT(c.after, 0.65);
  EXPECT_DOUBLE_EQ(fixed.motion.poses[1].time, c.after);
  EXPECT_TRUE(fixed.unfixed.empty());
  EXPECT_FALSE(has_finding_on(fixed.motion, model, torque, 1));
  // as little as needed: 1 % and a millisecond shorter breaks the limit again
  Motion shorter = fixed.motion;
  shorter.poses[1].time = c.after * 0.99 - 0.001;
  EXPECT_TRUE(has_finding_on(shorter, model, torque, 1));
  // the other poses are as they were
  EXPECT_EQ(fixed.motion.poses[0], m.poses[0]);
  EXPECT_EQ(fixed.motion.poses[2], m.poses[2]);
}

// a linear pose's speed step at its start: the acceleration over one control cycle is speed x rate,
// so the time needed is exactly time x (step / limit), to the tolerance
TEST(Stretch, ALinearSpeedStepIsStretchedToTheClosedForm) {
  auto model = load_or_fail(testbot("pendulum"));
  AnalysisOptions acc = only({FindingKind::acceleration});
  const Motion m = motion_of(model->robot(), {{1, {-1.5707963}}, {1.0, {-0.5707963}}, {1, {-0.5707963}}});
  const auto report = analyze(m, model, acc);
  ASSERT_FALSE(report.findings.empty());
  const double limit = report.max_acceleration[0];  // stall torque / inertia
  ASSERT_GT(limit, 0);
  // 1 rad in 1 s: 1 rad/s in one cycle at 100 Hz = 100 rad/s^2
  const double needed = 1.0 * 100 / limit;
  ASSERT_GT(needed, 1.0);
  StretchOptions so;
  so.kinds = {FindingKind::acceleration};
  const FixResult fixed = stretch(m, model, acc, so);
  ASSERT_FALSE(fixed.changes.empty());
  EXPECT_EQ(fixed.changes[0].pose, 1);
  EXPECT_GE(fixed.motion.poses[1].time, needed);
  EXPECT_LE(fixed.motion.poses[1].time, needed * 1.006 + 0.001);
  EXPECT_TRUE(fixed.unfixed.empty()) << fixed.unfixed[0].message;
}

// stretch_pose touches only the pose it is given, even when others break limits too
TEST(Stretch, OnePoseOnly) {
  auto model = load_or_fail(testbot("pendulum"));
  const Motion m = motion_of(model->robot(), {{1, {0.0}}, {0.4, {1.0}}, {0.4, {0.0}}}, Interpolation::minimum_jerk);
  StretchOptions so;
  so.kinds = {FindingKind::torque};
  const FixResult fixed = stretch_pose(m, model, only({FindingKind::torque}), 2, so);
  ASSERT_EQ(fixed.changes.size(), 1u);
  EXPECT_EQ(fixed.changes[0].pose, 2);
  EXPECT_DOUBLE_EQ(fixed.motion.poses[1].time, 0.4);
}

TEST(Clamp, ValuesGoInsideTheLimitsByTheMarginAndASharedMotorFollowsItsJoint) {
  const RobotDescription nao = test::bundled("nao-rc");
  const int yaw = nao.index_of("HeadYaw"), roll = nao.index_of("LShoulderRoll"), hip_l = nao.index_of("LHipYawPitch"),
            hip_r = nao.index_of("RHipYawPitch");
  auto a = nao.rest_pose(), b = nao.rest_pose();
  a[static_cast<std::size_t>(yaw)] = 9.0;                                              // far outside
  b[static_cast<std::size_t>(roll)] = nao.joints[static_cast<std::size_t>(roll)].max - 0.01;  // near
  b[static_cast<std::size_t>(hip_l)] = -0.3;
  b[static_cast<std::size_t>(hip_r)] = -0.1;  // the robot follows LHipYawPitch
  const Motion m = motion_of(nao, {{1, nao.rest_pose()}, {1, a}, {1, b}});
  const FixResult fixed = clamp(m, nao, 0.05);
  ASSERT_EQ(fixed.changes.size(), 3u);
  const Joint& yj = nao.joints[static_cast<std::size_t>(yaw)];
  EXPECT_DOUBLE_EQ(*fixed.motion.poses[1].values[static_cast<std::size_t>(yaw)], yj.max - 0.05);
  EXPECT_DOUBLE_EQ(*fixed.motion.poses[2].values[static_cast<std::size_t>(roll)],
                   nao.joints[static_cast<std::size_t>(roll)].max - 0.05);
  EXPECT_DOUBLE_EQ(*fixed.motion.poses[2].values[static_cast<std::size_t>(hip_r)], -0.3);
  EXPECT_EQ(fixed.changes[0].pose, 1);
  EXPECT_EQ(fixed.changes[0].joint, yaw);
  EXPECT_DOUBLE_EQ(fixed.changes[0].before, 9.0);
  EXPECT_EQ(describe(fixed.changes[0], m, nao).rfind("pose 2: HeadYaw 9.0000 -> ", 0), 0u) << describe(fixed.changes[0], m, nao);
  // one pose only
  const FixResult one = clamp(m, nao, 0.05, 2);
  EXPECT_EQ(one.changes.size(), 2u);
  EXPECT_EQ(*one.motion.poses[1].values[static_cast<std::size_t>(yaw)], 9.0);
  // without a margin, a value within the limits is left alone
  EXPECT_EQ(clamp(m, nao, 0.0, 2).changes.size(), 1u);
}

}  // namespace
}  // namespace kme::analysis
