// check_findings: kme check's kinematic findings, structured (kind, pose, time, joint, by how
// much), short times, jumps between motions, accelerations by each kind's real peak; the torque and
// acceleration ratings of robot descriptions.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "kme/check.hpp"
#include "kme/interpolation/trajectory.hpp"
#include "test_util.hpp"

namespace kme {
namespace {

using ::testing::HasSubstr;

Pose whole(const std::vector<double>& values, double time, Interpolation kind = Interpolation::linear, int line = 0) {
  Pose p;
  p.values = Pose::full(values);
  p.time = time;
  p.interpolation = kind;
  p.source_line = line;
  return p;
}

TEST(CheckFindings, AreStructuredWithKindPoseTimeJointAndExcess) {
  auto rc = test::bundled("nao-rc");
  Motion m = test::empty_motion(rc);
  auto rest = rc.rest_pose();
  auto far = rest;
  far[0] = 3.0;  // HeadYaw beyond 2.08567, and too fast for 0.1 s
  m.poses = {whole(rest, 1, Interpolation::linear, 1), whole(far, 0.1, Interpolation::linear, 2),
             whole(rest, 0.004, Interpolation::linear, 3)};
  auto f = check_findings(m, rc);
  // pose 2: limit, speed; pose 3: time, speed (back in 4 ms)
  ASSERT_EQ(f.size(), 4u);
  EXPECT_EQ(f[3].kind, FindingKind::velocity);
  EXPECT_EQ(f[0].kind, FindingKind::limit);
  EXPECT_EQ(f[0].pose, 1);
  EXPECT_EQ(f[0].line, 2);
  EXPECT_EQ(f[0].subject, "HeadYaw");
  EXPECT_EQ(f[0].joint, 0);
  EXPECT_DOUBLE_EQ(f[0].value, 3.0);
  EXPECT_DOUBLE_EQ(f[0].limit, 2.08567);
  EXPECT_NEAR(f[0].excess(), 3.0 - 2.08567, 1e-12);
  EXPECT_EQ(f[1].kind, FindingKind::velocity);
  EXPECT_NEAR(f[1].value, 8.26797 * f[1].end / 0.1, 1e-9);  // needed over the limit
  EXPECT_DOUBLE_EQ(f[1].limit, 8.26797);
  EXPECT_DOUBLE_EQ(f[1].start, 0.0);
  EXPECT_GT(f[1].end, 0.1);  // stretched
  EXPECT_THAT(f[1].fix, HasSubstr("kme fix --stretch"));
  // 4 ms is less than one control cycle at 100 Hz
  EXPECT_EQ(f[2].kind, FindingKind::time);
  EXPECT_EQ(f[2].pose, 2);
  EXPECT_THAT(f[2].message, HasSubstr("shorter than one control cycle (10 ms at 100 Hz)"));
  EXPECT_NEAR(f[2].excess(), 0.006, 1e-12);
  // at 200 Hz too (5 ms), at 250 Hz not (4 ms)
  CheckOptions fast;
  fast.rate = 200;
  EXPECT_EQ(check_findings(m, rc, fast).size(), 4u);
  fast.rate = 250;
  EXPECT_EQ(check_findings(m, rc, fast).size(), 3u);
  // check_motion keeps its messages and says nothing of short times (kme info lists these)
  auto d = check_motion(m, rc);
  EXPECT_EQ(d.all().size(), 3u) << d.to_string();
  for (FindingKind k : finding_kinds()) EXPECT_EQ(parse_finding_kind(to_string(k)), k);
  EXPECT_FALSE(parse_finding_kind("speed"));
}

TEST(CheckFindings, AJumpFromTheEndOfAnotherMotionIsATimeFinding) {
  auto rc = test::bundled("nao-rc");
  Motion m = test::empty_motion(rc);
  auto rest = rc.rest_pose();
  m.poses = {whole(rest, 0.5), whole(rest, 1)};
  // the motion before ended with the head turned far: 2 rad in 0.5 s needs 4 rad/s, fine; 4 rad: 8.3
  auto before = rest;
  before[0] = 2.0;
  CheckOptions o;
  o.start_pose = &before;
  o.start_name = "the end of wave.kmotion";
  EXPECT_TRUE(check_findings(m, rc, o).empty());
  before[0] = -2.08;
  m.poses[0].values[0] = 2.08;
  auto f = check_findings(m, rc, o);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0].kind, FindingKind::time);
  EXPECT_EQ(f[0].pose, 0);
  EXPECT_THAT(f[0].message, HasSubstr("from the end of wave.kmotion to pose 1"));
  EXPECT_THAT(f[0].message, HasSubstr("a jump between motions"));
  EXPECT_DOUBLE_EQ(f[0].value, 0.5);       // the time given
  EXPECT_NEAR(f[0].limit, 4.16 / 8.26797, 1e-9);  // the time needed: 4.16 rad at the limit
  // without a start the first pose's time does not count
  o.start_pose = nullptr;
  EXPECT_TRUE(check_findings(m, rc, o).empty());
}

TEST(CheckFindings, AccelerationByEachKindsRealPeakAndTheLinearVelocityStep) {
  auto rc = test::bundled("nao-rc");
  const std::size_t j = static_cast<std::size_t>(rc.index_of("HeadYaw"));
  Motion m = test::empty_motion(rc);
  auto a = rc.rest_pose(), b = a;
  b[j] = 1.0;
  CheckOptions o;
  o.check_acceleration = true;
  o.max_acceleration.assign(rc.size(), 0.0);
  o.max_acceleration[j] = 10;
  // peak |acceleration| of a 1 rad, 1 s transition: cubic 6, minimum jerk 10/sqrt(3), sine pi^2/2
  for (auto [kind, peak] : {std::pair{Interpolation::cubic, 6.0}, std::pair{Interpolation::minimum_jerk, 5.773502691896258},
                            std::pair{Interpolation::sine, 4.934802200544679}}) {
    m.poses = {whole(a, 1, kind), whole(b, 1, kind)};
    o.max_acceleration[j] = peak * 0.999;
    auto f = check_findings(m, rc, o);
    ASSERT_EQ(f.size(), 1u) << to_string(kind);
    EXPECT_EQ(f[0].kind, FindingKind::acceleration);
    EXPECT_NEAR(f[0].value, peak, peak * 2e-3) << to_string(kind);
    EXPECT_THAT(f[0].message, HasSubstr("inside its"));
    o.max_acceleration[j] = peak * 1.001;
    EXPECT_TRUE(check_findings(m, rc, o).empty()) << to_string(kind);
  }
  // linear: 1 rad/s from rest within one cycle: 100 rad/s^2 at 100 Hz, 50 at 50 Hz
  m.poses = {whole(a, 1), whole(b, 1)};
  o.max_acceleration[j] = 60;
  auto f = check_findings(m, rc, o);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_NEAR(f[0].value, 100, 1e-6);
  EXPECT_THAT(f[0].message, HasSubstr("changes by 1.00 rad/s within one control cycle (100 Hz)"));
  EXPECT_THAT(f[0].fix, HasSubstr("minimum-jerk"));
  o.rate = 50;
  EXPECT_TRUE(check_findings(m, rc, o).empty());
  // the description's own rating wins
  rc.joints[j].max_acceleration = 40;
  o.rate = 100;
  f = check_findings(m, rc, o);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_DOUBLE_EQ(f[0].limit, 40);
}

TEST(RobotDescription, TorqueAndAccelerationRatingsReadAndWriteBack) {
  auto v6 = test::bundled("nao-v6");
  const auto& knee = v6.joints[static_cast<std::size_t>(v6.index_of("LKneePitch"))];
  EXPECT_DOUBLE_EQ(knee.nominal_torque, 1.61);
  EXPECT_DOUBLE_EQ(knee.stall_torque, 7.78);
  const auto& hip = v6.joints[static_cast<std::size_t>(v6.index_of("LHipRoll"))];
  EXPECT_DOUBLE_EQ(hip.stall_torque, 11.97);
  const auto& wrist = v6.joints[static_cast<std::size_t>(v6.index_of("LWristYaw"))];
  EXPECT_EQ(wrist.stall_torque, 0);  // not documented
  EXPECT_EQ(test::bundled("op3").joints[0].stall_torque, 4.1);
  v6.joints[0].max_acceleration = 123;
  auto back = load_robot_text(write_robot_text(v6), "v6");
  ASSERT_TRUE(back.robot) << back.diagnostics.to_string();
  EXPECT_DOUBLE_EQ(back.robot->joints[0].max_acceleration, 123);
  EXPECT_DOUBLE_EQ(back.robot->joints[static_cast<std::size_t>(v6.index_of("LKneePitch"))].nominal_torque, 1.61);
  // a nominal torque above the stall torque is an error that says why
  auto text = write_robot_text(v6);
  const auto at = text.find("<nominalTorque>1.61</nominalTorque>");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 35, "<nominalTorque>9</nominalTorque>");
  auto bad = load_robot_text(text, "bad");
  EXPECT_THAT(bad.diagnostics.to_string(), HasSubstr("above stallTorque"));
}

}  // namespace
}  // namespace kme
