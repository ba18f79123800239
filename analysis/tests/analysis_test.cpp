// kme check's analysis: self-collision, balance, ZMP, torque and acceleration findings on the test
// robots (closed forms) and on the bundled Nao.
#include "kme/analysis/analysis.hpp"

#include <algorithm>

#include "fixture.hpp"
#include "kme/analysis/self_collision.hpp"

namespace kme::analysis {
namespace {

using test::load_or_fail;
using test::motion_of;
using test::pose_with;
using test::testbot;

std::vector<Finding> of_kind(const AnalysisReport& r, FindingKind k) {
  std::vector<Finding> out;
  for (const auto& f : r.findings)
    if (f.kind == k) out.push_back(f);
  return out;
}

std::string all_messages(const AnalysisReport& r) {
  std::string out;
  for (const auto& f : r.findings) out += std::string(to_string(f.kind)) + ": " + f.message + "\n";
  return out;
}

// ---- self-collision --------------------------------------------------------------------------

TEST(SelfCollision, ExcludesAdjacentAndRestTouchingPairsAndListsThem) {
  auto model = load_or_fail(testbot("folding_arm"));
  ASSERT_TRUE(model);
  SelfCollision sc(model);
  auto reason = [&](const char* a, const char* b) -> std::string {
    const int x = model->body_id(a), y = model->body_id(b);
    for (const auto& e : sc.excluded())
      if ((e.body1 == x && e.body2 == y) || (e.body1 == y && e.body2 == x)) return e.reason;
    return "";
  };
  EXPECT_EQ(reason("block", "link1"), "");  // 1 cm apart; the block carries nothing (link1 hangs from the world)
  EXPECT_EQ(reason("link1", "link2"), "adjacent");
  EXPECT_NE(reason("post", "link1").find("touch in the rest pose"), std::string::npos) << reason("post", "link1");
  EXPECT_EQ(reason("block", "link2"), "");  // tested

  body::BodyState state(model);
  std::vector<BodyContact> contacts;
  const double rest[2] = {0, 0};
  state.set_pose(rest);
  sc.find(state, 0, contacts);
  EXPECT_TRUE(contacts.empty());
  // folded back, link2 reaches into the block: the capsule's end (r 0.02) 0.05 m inside its face
  const double folded[2] = {0, 3.0};
  state.set_pose(folded);
  sc.find(state, 0, contacts);
  ASSERT_EQ(contacts.size(), 1u);
  EXPECT_EQ(model->body_name(contacts[0].body1) + "/" + model->body_name(contacts[0].body2), "block/link2");
  EXPECT_LT(contacts[0].distance, -0.015);
  // a clearance reports a near miss
  const double near[2] = {0, 2.2};
  state.set_pose(near);
  sc.find(state, 0, contacts);
  EXPECT_TRUE(contacts.empty());
  sc.find(state, 0.2, contacts);
  EXPECT_FALSE(contacts.empty());
}

TEST(Analysis, CollisionFindingHasBodiesTimePoseAndDepth) {
  auto robot = testbot("folding_arm");
  // fold over 2 s (linear): link2 enters the block part way
  auto m = motion_of(robot, {{1, {0, 0}}, {2, {0, 3}}, {1, {0, 3}}});
  auto r = analyze(m, robot, {});
  auto c = of_kind(r, FindingKind::collision);
  ASSERT_EQ(c.size(), 1u) << all_messages(r);
  EXPECT_EQ(c[0].subject, "block / link2");
  EXPECT_EQ(c[0].pose, 1);          // the transition to pose 2
  EXPECT_GT(c[0].start, 0.5);       // it starts part way through the fold
  EXPECT_LT(c[0].start, 2.0);
  EXPECT_NEAR(c[0].end, 3.0, 1e-9);  // and lasts to the end
  EXPECT_LT(c[0].value, -0.015);     // distance: penetration
  EXPECT_GT(c[0].excess(), 0.015);
  EXPECT_NE(c[0].message.find("deep"), std::string::npos) << c[0].message;
  // the excluded pairs are listed by name
  bool listed = false;
  for (const auto& e : r.excluded) listed = listed || (e.body1 == "link1" && e.body2 == "link2" && e.reason == "adjacent");
  EXPECT_TRUE(listed);
  // no balance or zmp on a fixed base, said in a note
  EXPECT_FALSE(r.ran_check(FindingKind::balance));
  bool said = false;
  for (const auto& n : r.notes) said = said || n.find("fixed to the world") != std::string::npos;
  EXPECT_TRUE(said);
}

TEST(Analysis, AnEndlessMotionIsSampledADayFarNeverAnOverflowingCount) {
  // a transition of 1e300 s: its sample count overflowed (UB) before the checks ran
  auto robot = test::bundled("nao-rc");
  auto m = motion_of(robot, {{1, robot.rest_pose()}, {1e300, robot.rest_pose()}});
  AnalysisOptions o;
  o.kinds = {FindingKind::limit};
  o.check.rate = 1e300;  // and a rate no loop runs at: 10 kHz at most
  const auto r = analyze(m, robot, o);
  EXPECT_EQ(r.rate, 10000.0);
  EXPECT_EQ(r.samples, static_cast<std::size_t>(24 * 3600 * 10000) + 1);
  bool said = false;
  for (const auto& n : r.notes) said = said || n.find("its first 24 h are checked") != std::string::npos;
  EXPECT_TRUE(said) << ::testing::PrintToString(r.notes);
}

TEST(Analysis, NaoArmsCrossingInFrontCollideOnceAsOneChainPair) {
  auto robot = test::bundled("nao-rc");
  auto cross = pose_with(robot, {{"LShoulderPitch", 0}, {"RShoulderPitch", 0}, {"LShoulderRoll", -0.3}, {"RShoulderRoll", 0.3},
                                 {"LElbowYaw", 0}, {"RElbowYaw", 0}, {"LElbowRoll", -1.5}, {"RElbowRoll", 1.5}});
  auto m = motion_of(robot, {{1, robot.rest_pose()}, {2, cross}}, Interpolation::minimum_jerk);
  auto r = analyze(m, robot, {});
  auto c = of_kind(r, FindingKind::collision);
  ASSERT_EQ(c.size(), 1u) << all_messages(r);
  EXPECT_NE(c[0].subject.find("LWrist"), std::string::npos) << c[0].subject;
  EXPECT_NE(c[0].subject.find("RWrist"), std::string::npos) << c[0].subject;
  EXPECT_NE(c[0].message.find("also"), std::string::npos) << c[0].message;
  // the rest pose and a wave are clean
  auto still = motion_of(robot, {{1, robot.rest_pose()}, {1, robot.rest_pose()}});
  EXPECT_TRUE(analyze(still, robot, {}).findings.empty()) << all_messages(analyze(still, robot, {}));
}

// the arms cross and part again 12 times: 12 collision findings of one group; with kept_per_group 3
// the first 3 are kept whole and the other 9 folded (counted, with their places), the same findings
TEST(Analysis, RepeatedFindingsBeyondKeptPerGroupAreFoldedAndCounted) {
  auto robot = test::bundled("nao-rc");
  auto cross = pose_with(robot, {{"LShoulderPitch", 0}, {"RShoulderPitch", 0}, {"LShoulderRoll", -0.3}, {"RShoulderRoll", 0.3},
                                 {"LElbowYaw", 0}, {"RElbowYaw", 0}, {"LElbowRoll", -1.5}, {"RElbowRoll", 1.5}});
  Motion m = motion_of(robot, {{1, robot.rest_pose()}, {2, cross}, {2, robot.rest_pose()}}, Interpolation::minimum_jerk);
  const Pose there = m.poses[1], back = m.poses[2];
  for (int k = 1; k < 12; ++k) {
    m.poses.push_back(there);
    m.poses.push_back(back);
  }
  AnalysisOptions o;
  o.kinds = {FindingKind::collision};
  const auto whole = analyze(m, robot, o);
  ASSERT_EQ(whole.findings.size(), 12u) << all_messages(whole);
  EXPECT_TRUE(whole.folded.empty());
  o.kept_per_group = 3;
  const auto folded = analyze(m, robot, o);
  ASSERT_EQ(folded.findings.size(), 3u);
  ASSERT_EQ(folded.folded.size(), 1u);
  EXPECT_EQ(folded.finding_count(), 12u);
  const FoldedFindings& f = folded.folded[0];
  EXPECT_EQ(f.kind, FindingKind::collision);
  EXPECT_EQ(f.group, whole.findings[0].group);
  EXPECT_EQ(f.count, 9u);
  ASSERT_EQ(f.poses.size(), 9u);
  for (std::size_t k = 0; k < 9; ++k) EXPECT_EQ(f.poses[k], whole.findings[k + 3].pose);
  EXPECT_EQ(f.first.time, whole.findings[3].time);
  for (std::size_t k = 0; k < 3; ++k) EXPECT_EQ(folded.findings[k].message, whole.findings[k].message);
  // told once either way, with the same count
  const auto a = group_findings(whole.findings), b = group_findings(folded.findings, folded.folded);
  ASSERT_EQ(a.size(), 1u);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(a[0].count, 12u);
  EXPECT_EQ(b[0].count, 12u);
  EXPECT_EQ(b[0].folded, 9u);
  EXPECT_EQ(a[0].message, b[0].message);
  EXPECT_NE(b[0].message.find("and 11 more collision findings"), std::string::npos) << b[0].message;
}

// ---- balance and ZMP --------------------------------------------------------------------------

TEST(Analysis, NaoLiftingAFootWithTheComBetweenTheFeetFalls) {
  auto robot = test::bundled("nao-rc");
  auto lift = pose_with(robot, {{"LHipPitch", -1.0}, {"LKneePitch", 2.0}, {"LAnklePitch", -1.0}});
  auto m = motion_of(robot, {{1, robot.rest_pose()}, {1.5, lift}}, Interpolation::minimum_jerk);
  AnalysisOptions o;
  o.keep_series = true;
  auto r = analyze(m, robot, o);
  auto b = of_kind(r, FindingKind::balance);
  ASSERT_EQ(b.size(), 1u) << all_messages(r);
  EXPECT_EQ(b[0].pose, 1);
  EXPECT_LT(b[0].value, 0);             // outside
  EXPECT_NEAR(b[0].end, 1.5, 1e-9);     // and stays outside to the end
  EXPECT_GT(b[0].start, 0.0);           // not while both feet are down
  EXPECT_EQ(of_kind(r, FindingKind::zmp).size(), 1u);
  // the series says the same per sample
  ASSERT_EQ(r.series.time.size(), r.samples);
  EXPECT_GT(r.series.com_margin.front(), 0);
  EXPECT_LT(r.series.com_margin.back(), 0);
  // a margin wider than any stance flags it from the start
  o.margin = 0.2;
  auto early = of_kind(analyze(m, robot, o), FindingKind::balance);
  ASSERT_FALSE(early.empty());
  EXPECT_EQ(early[0].start, 0.0);
}

TEST(Analysis, AFastBowTipsByItsZmpWhileASlowOneDoesNot) {
  auto robot = test::bundled("nao-rc");
  auto bow = pose_with(robot, {{"LHipPitch", -1.2}, {"RHipPitch", -1.2}, {"LShoulderPitch", 0.3}, {"RShoulderPitch", 0.3}});
  AnalysisOptions o;
  o.kinds = {FindingKind::balance, FindingKind::zmp};
  auto slow = analyze(motion_of(robot, {{1, robot.rest_pose()}, {3, bow}, {3, robot.rest_pose()}}, Interpolation::minimum_jerk), robot, o);
  EXPECT_TRUE(slow.findings.empty()) << all_messages(slow);
  auto fast = analyze(motion_of(robot, {{1, robot.rest_pose()}, {0.35, bow}, {0.35, robot.rest_pose()}}, Interpolation::minimum_jerk), robot, o);
  EXPECT_TRUE(of_kind(fast, FindingKind::balance).empty()) << all_messages(fast);  // statically it stands
  auto z = of_kind(fast, FindingKind::zmp);
  ASSERT_FALSE(z.empty()) << all_messages(fast);
  EXPECT_LT(z[0].value, 0);
}

// ---- torque and acceleration -----------------------------------------------------------------

TEST(Analysis, SliderTorquePeaksAgainstStallAndRmsAgainstNominal) {
  auto robot = testbot("slider");
  // cubic strokes of 0.2 m in 0.2 s: peak acceleration 6 x 0.2 / 0.04 = 30 m/s^2, force (1 + 0.5) x 30 =
  // 45 N at the ends of each stroke, over the stall force 30 N; its RMS over 2 s is above the nominal 5 N
  std::initializer_list<test::PoseSpec> strokes = {{1, {-0.1}}, {0.2, {0.1}}, {0.2, {-0.1}}, {0.2, {0.1}}, {0.2, {-0.1}},
                                                   {0.2, {0.1}}, {0.2, {-0.1}}, {0.2, {0.1}}, {0.2, {-0.1}}, {0.2, {0.1}},
                                                   {0.2, {-0.1}}, {0.2, {0.1}}};
  auto m = motion_of(robot, strokes, Interpolation::cubic);
  AnalysisOptions o;
  o.kinds = {FindingKind::torque};
  o.torque_window = 2.0;
  auto r = analyze(m, robot, o);
  auto t = of_kind(r, FindingKind::torque);
  std::size_t peaks = 0, rms = 0;
  double worst = 0;
  for (const auto& f : t) {
    if (f.limit == 30) {
      ++peaks;
      worst = std::max(worst, std::fabs(f.value));
    }
    if (f.limit == 5) ++rms;
  }
  EXPECT_GE(peaks, 11u) << all_messages(r);  // at each stroke's ends
  EXPECT_NEAR(worst, 45, 1.0);
  EXPECT_EQ(rms, 1u) << all_messages(r);
  // stall only: the RMS finding goes
  o.torque = TorqueLimit::stall;
  for (const auto& f : analyze(m, robot, o).findings) EXPECT_EQ(f.limit, 30);
  // slow strokes (1 s: 1.2 m/s^2, 1.8 N) are fine
  auto slow = motion_of(robot, {{1, {-0.1}}, {1, {0.1}}, {1, {-0.1}}}, Interpolation::cubic);
  o.torque = TorqueLimit::nominal;
  EXPECT_TRUE(analyze(slow, robot, o).findings.empty());
}

TEST(Analysis, AccelerationLimitsComeFromStallTorqueOverInertia) {
  auto robot = testbot("slider");
  auto model = load_or_fail(robot);
  ASSERT_TRUE(model);
  const auto a = max_accelerations(model);
  ASSERT_EQ(a.size(), 1u);
  EXPECT_NEAR(a[0], 30.0 / 1.5, 1e-9);  // stall force / (weight + rotor)
  AnalysisOptions o;
  o.kinds = {FindingKind::acceleration};
  // cubic: 30 m/s^2 at the ends of a 0.2 s stroke; 4.8 in 0.5 s
  auto fast = analyze(motion_of(robot, {{1, {-0.1}}, {0.2, {0.1}}}, Interpolation::cubic), robot, o);
  auto f = of_kind(fast, FindingKind::acceleration);
  ASSERT_EQ(f.size(), 1u) << all_messages(fast);
  EXPECT_NEAR(f[0].value, 30, 0.1);
  EXPECT_NEAR(f[0].limit, 20, 1e-9);
  EXPECT_EQ(f[0].subject, "slide");
  EXPECT_TRUE(analyze(motion_of(robot, {{1, {-0.1}}, {0.5, {0.1}}}, Interpolation::cubic), robot, o).findings.empty());
  // linear: the speed jumps at the start; 0.2 m in 0.5 s = 0.4 m/s in one cycle at 100 Hz = 40 m/s^2
  auto linear = analyze(motion_of(robot, {{1, {-0.1}}, {0.5, {0.1}}}), robot, o);
  auto l = of_kind(linear, FindingKind::acceleration);
  ASSERT_EQ(l.size(), 1u) << all_messages(linear);
  EXPECT_NEAR(l[0].value, 40, 1e-6);
  EXPECT_NE(l[0].message.find("within one control cycle"), std::string::npos) << l[0].message;
}

TEST(Analysis, NaoHoldingADeepBowHeatsTheLegMotorsWithinTheWindow) {
  auto robot = test::bundled("nao-rc");
  // straight legs, the torso bent far forward: the legs hold the body's moment
  auto crouch = pose_with(robot, {{"LHipPitch", -1.4}, {"RHipPitch", -1.4}, {"LKneePitch", 0}, {"RKneePitch", 0},
                                  {"LAnklePitch", 0}, {"RAnklePitch", 0}});
  auto m = motion_of(robot, {{1, robot.rest_pose()}, {2, crouch}}, Interpolation::minimum_jerk);
  AnalysisOptions o;
  o.kinds = {FindingKind::torque};
  auto r = analyze(m, robot, o);
  bool knees = false;
  for (const auto& f : r.findings)
    knees = knees || (f.subject == "LKneePitch" && f.limit == robot.joints[static_cast<std::size_t>(robot.index_of("LKneePitch"))].nominal_torque);
  EXPECT_TRUE(knees) << all_messages(r);
  // against the stall torque the same crouch is fine
  o.torque = TorqueLimit::stall;
  EXPECT_TRUE(analyze(m, robot, o).findings.empty()) << all_messages(analyze(m, robot, o));
}

TEST(Analysis, WithoutAModelOnlyTheKinematicChecksRunAndANoteSaysSo) {
  auto robot = test::bundled("so101");  // an arm with no physics model
  auto m = motion_of(robot, {{1, robot.rest_pose()}, {1, robot.rest_pose()}});
  auto r = analyze(m, robot, {});
  EXPECT_TRUE(r.ran_check(FindingKind::limit));
  EXPECT_FALSE(r.ran_check(FindingKind::torque));
  ASSERT_FALSE(r.notes.empty());
  bool said = false;
  for (const auto& n : r.notes) said = said || n.find("no physics model") != std::string::npos;
  EXPECT_TRUE(said);
}

}  // namespace
}  // namespace kme::analysis
