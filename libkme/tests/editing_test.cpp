// Editing commands, undo/redo, couplings, mirror, time scaling, checks.
#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "kme/check.hpp"
#include "kme/coupling.hpp"
#include "kme/motion_edit.hpp"
#include "kme/transform.hpp"
#include "kme/formats/motion_file.hpp"
#include "test_util.hpp"

namespace kme {
namespace {

using ::testing::HasSubstr;
using test::bundled;

Pose pose(const std::string& name, double v, std::size_t n = 3, double time = 1.0) {
  Pose p;
  p.name = name;
  p.time = time;
  p.values.assign(n, v);
  return p;
}

Motion three_joint_motion() {
  Motion m;
  m.joints = {"A", "B", "C"};
  return m;
}

std::vector<std::string> names(const Motion& m) {
  std::vector<std::string> out;
  for (const auto& p : m.poses) out.push_back(p.name);
  return out;
}

TEST(Editing, StoreInsertUpdateDeleteSwapMoveRenameRetime) {
  Motion m = three_joint_motion();
  UndoStack s;
  EXPECT_EQ(s.push(store_pose(pose("a", 0.1)), m), "");
  EXPECT_EQ(s.push(store_pose(pose("c", 0.3)), m), "");
  EXPECT_EQ(s.push(insert_pose(0, pose("b", 0.2)), m), "");  // after the first
  EXPECT_EQ(names(m), (std::vector<std::string>{"a", "b", "c"}));
  EXPECT_EQ(s.push(insert_pose(-1, pose("front", 0)), m), "");
  EXPECT_EQ(names(m).front(), "front");
  EXPECT_EQ(s.push(delete_pose(0), m), "");
  EXPECT_EQ(s.push(update_pose(1, PoseValues{1.0, std::nullopt, 2.0}), m), "");
  EXPECT_EQ(m.poses[1].name, "b");  // update keeps name and time
  EXPECT_EQ(m.poses[1].values[0], 1.0);
  EXPECT_FALSE(m.poses[1].values[1]);
  EXPECT_EQ(s.push(swap_poses(0, 2), m), "");
  EXPECT_EQ(names(m), (std::vector<std::string>{"c", "b", "a"}));
  EXPECT_EQ(s.push(move_pose_up(2), m), "");
  EXPECT_EQ(names(m), (std::vector<std::string>{"c", "a", "b"}));
  EXPECT_EQ(s.push(move_pose_down(0), m), "");
  EXPECT_EQ(names(m), (std::vector<std::string>{"a", "c", "b"}));
  EXPECT_EQ(s.push(rename_pose(0, "start"), m), "");
  EXPECT_EQ(s.push(retime_pose(0, 2.5), m), "");
  EXPECT_EQ(m.poses[0].name, "start");
  EXPECT_EQ(m.poses[0].time, 2.5);

  // undo everything, redo everything
  Motion final_state = m;
  while (s.undo(m)) {
  }
  EXPECT_TRUE(m.poses.empty());
  while (s.redo(m)) {
  }
  EXPECT_EQ(m, final_state);
}

TEST(Editing, BadCommandsAreRefusedWithAReasonAndChangeNothing) {
  Motion m = three_joint_motion();
  UndoStack s;
  s.push(store_pose(pose("a", 0.1)), m);
  Motion before = m;
  EXPECT_EQ(s.push(delete_pose(3), m), "delete pose: there is no pose 4 (the motion has 1)");
  EXPECT_EQ(s.push(move_pose_up(0), m), "swap poses: there is no pose 0 (the motion has 1)");
  EXPECT_EQ(s.push(move_pose_down(0), m), "swap poses: there is no pose 2 (the motion has 1)");
  EXPECT_EQ(s.push(store_pose(pose("x", 0.1, 2)), m), "store pose: the pose has 2 values, the motion has 3 joints");
  EXPECT_EQ(s.push(update_pose(0, PoseValues{NAN, 0.0, 0.0}), m), "update pose: joint 'A' is not a finite number");
  EXPECT_EQ(s.push(retime_pose(0, -1), m), "retime pose: the transition time must be a number >= 0");
  EXPECT_EQ(s.push(insert_pose(5, pose("x", 0.1)), m), "insert pose: cannot insert after pose 6");
  EXPECT_EQ(m, before);
  EXPECT_EQ(s.size(), 1u);
}

TEST(Editing, SeparateRetimesAreSeparateUndoSteps) {
  Motion m = three_joint_motion();
  UndoStack s;
  s.push(store_pose(pose("a", 0.1)), m);
  s.push(retime_pose(0, 2.0), m);
  s.push(retime_pose(0, 3.0), m);
  EXPECT_EQ(s.size(), 3u);
  s.undo(m);
  EXPECT_EQ(m.poses[0].time, 2.0);
}

TEST(Editing, SuccessiveRetimesOfOnePoseAreOneUndoStep) {
  Motion m = three_joint_motion();
  UndoStack s;
  s.push(store_pose(pose("a", 0.1)), m);
  for (double t : {1.1, 1.2, 1.3}) s.push(retime_pose(0, t, true), m);
  EXPECT_EQ(m.poses[0].time, 1.3);
  EXPECT_EQ(s.size(), 2u);
  s.undo(m);
  EXPECT_EQ(m.poses[0].time, 1.0);
  EXPECT_EQ(s.undo_text(), "Store pose");
}

TEST(Editing, CleanStateTracksSaves) {
  Motion m = three_joint_motion();
  UndoStack s;
  EXPECT_TRUE(s.is_clean());
  s.push(store_pose(pose("a", 0.1)), m);
  EXPECT_FALSE(s.is_clean());
  s.set_clean();
  s.push(rename_pose(0, "b"), m);
  EXPECT_FALSE(s.is_clean());
  s.undo(m);
  EXPECT_TRUE(s.is_clean());
  s.undo(m);
  s.push(store_pose(pose("z", 0)), m);  // the saved state is gone from history
  EXPECT_FALSE(s.is_clean());
}

TEST(Editing, ReplacePosesIsOneStepAndADragFoldsIntoIt) {
  Motion m = three_joint_motion();
  UndoStack undo;
  ASSERT_EQ(undo.push(store_pose(pose("a", 0.0)), m), "");
  ASSERT_EQ(undo.push(store_pose(pose("b", 0.5)), m), "");
  const Motion before = m;
  // two poses at once (a mirror of both, say)
  Pose a2 = m.poses[0], b2 = m.poses[1];
  a2.values[1] = 0.25;
  a2.interpolation = Interpolation::cubic;
  b2.time = 2.0;
  b2.handles.assign(3, std::nullopt);
  b2.handles[2] = JointHandles{{-0.3, 0.1}, {0.3, -0.1}};
  ASSERT_EQ(undo.push(replace_poses({{0, a2}, {1, b2}}, "Mirror 2 poses"), m), "");
  EXPECT_EQ(m.poses[0], a2);
  EXPECT_EQ(m.poses[1], b2);
  EXPECT_EQ(undo.undo_text(), "Mirror 2 poses");
  undo.undo(m);
  EXPECT_EQ(m, before);
  undo.redo(m);
  EXPECT_EQ(m.poses[1], b2);
  // a drag (merge key 7): every move folds into the first; another key or index is a new step
  const Motion dragStart = m;
  for (double v : {0.1, 0.2, 0.3}) {
    Pose p = m.poses[1];
    p.values[0] = v;
    ASSERT_EQ(undo.push(replace_poses({{1, p}}, "Drag", 7), m), "");
  }
  EXPECT_EQ(*m.poses[1].values[0], 0.3);
  const auto steps = undo.size();
  Pose other = m.poses[1];
  other.values[0] = 0.4;
  ASSERT_EQ(undo.push(replace_poses({{1, other}}, "Drag", 8), m), "");
  EXPECT_EQ(undo.size(), steps + 1);
  undo.undo(m);
  EXPECT_EQ(*m.poses[1].values[0], 0.3);
  undo.undo(m);
  EXPECT_EQ(m, dragStart);
  undo.redo(m);
  EXPECT_EQ(*m.poses[1].values[0], 0.3);
}

TEST(Editing, ReplaceAndInsertPosesRefuseBadPosesAndChangeNothing) {
  Motion m = three_joint_motion();
  m.poses = {pose("a", 0.0), pose("b", 0.5)};
  const Motion before = m;
  EXPECT_THAT(replace_poses({{2, pose("x", 0)}}, "Mirror")->check(m), HasSubstr("there is no pose 3"));
  EXPECT_THAT(replace_poses({{0, pose("x", 0)}, {0, pose("y", 0)}}, "Mirror")->check(m), HasSubstr("given twice"));
  EXPECT_THAT(replace_poses({{0, pose("x", 0, 2)}}, "Mirror")->check(m), HasSubstr("has 2 values"));
  Pose nan = pose("x", 0);
  nan.values[1] = std::nan("");
  EXPECT_THAT(replace_poses({{0, nan}}, "Mirror")->check(m), HasSubstr("'B' is not a finite number"));
  Pose handles = pose("x", 0);
  handles.handles.resize(2);
  EXPECT_THAT(replace_poses({{0, handles}}, "Mirror")->check(m), HasSubstr("handles for 2 joints"));
  EXPECT_THAT(replace_poses({}, "Mirror")->check(m), HasSubstr("no pose"));
  EXPECT_THAT(insert_poses(5, {pose("x", 0)})->check(m), HasSubstr("cannot insert after pose 6"));
  EXPECT_THAT(insert_poses(0, {pose("x", 0, 4)})->check(m), HasSubstr("has 4 values"));
  UndoStack undo;
  EXPECT_NE(undo.push(insert_poses(0, {pose("x", 0, 4)}), m), "");
  EXPECT_EQ(m, before);
}

TEST(Editing, InsertPosesPastesInOrderAsOneStep) {
  Motion m = three_joint_motion();
  m.poses = {pose("a", 0.0), pose("b", 0.5)};
  UndoStack undo;
  ASSERT_EQ(undo.push(insert_poses(0, {pose("x", 0.1), pose("y", 0.2)}), m), "");
  EXPECT_EQ(names(m), (std::vector<std::string>{"a", "x", "y", "b"}));
  EXPECT_EQ(undo.undo_text(), "Paste 2 poses");
  ASSERT_EQ(undo.push(insert_poses(-1, {pose("z", 0.3)}), m), "");
  EXPECT_EQ(names(m), (std::vector<std::string>{"z", "a", "x", "y", "b"}));
  undo.undo(m);
  undo.undo(m);
  EXPECT_EQ(names(m), (std::vector<std::string>{"a", "b"}));
}

TEST(Couplings, HipYawPitchIsCoupledByDefaultOnNao) {
  auto rc = bundled("nao-rc");
  Couplings c(rc);
  int l = rc.index_of("LHipYawPitch"), r = rc.index_of("RHipYawPitch");
  int k = c.pair_of(l);
  ASSERT_GE(k, 0);
  EXPECT_EQ(c.state(k).kind, CouplingKind::matching);
  EXPECT_TRUE(c.is_follower(r));
  auto values = rc.rest_pose();
  EXPECT_EQ(c.set_joint(rc, values, l, -0.5), std::vector<int>{r});
  EXPECT_EQ(values[r], -0.5);
  // 11 symmetric pairs offered on the 22-joint Nao; all but HipYawPitch off
  EXPECT_EQ(c.pairs().size(), 10u);
}

TEST(Couplings, DefaultCouplingFindsItsOwnPairAmongOthers) {
  // LHip is offered with RHip by the description, and coupled by default with C
  std::string joints;
  auto joint = [](const std::string& name, int index, const std::string& partner) {
    return "<Joint><name>" + name + "</name><minBound>-1</minBound><maxBound>1</maxBound><coupledWith>" + partner +
           "</coupledWith><couplingType>" + (partner == "None" ? "None" : "coupled") + "</couplingType><indexOrder>" +
           std::to_string(index) + "</indexOrder></Joint>";
  };
  std::string xml = "<Robot><JointNumber>3</JointNumber>" + joint("LHip", 0, "RHip") + joint("RHip", 1, "LHip") +
                    joint("C", 2, "None") + "<DefaultCoupling left=\"LHip\" right=\"C\" type=\"mirrored\"/></Robot>";
  auto loaded = load_robot_text(xml, "r.xml");
  ASSERT_TRUE(loaded.robot) << loaded.diagnostics.to_string();
  Couplings c(*loaded.robot);
  ASSERT_EQ(c.pairs().size(), 2u);
  EXPECT_EQ(c.state(0).kind, CouplingKind::none);      // LHip-RHip stays off
  EXPECT_EQ(c.state(1).kind, CouplingKind::mirrored);  // LHip-C is on
}

TEST(Couplings, MatchingMirroredDominantRightAndClamping) {
  auto rc = bundled("nao-rc");
  Couplings c(rc);
  int l = rc.index_of("LShoulderRoll"), r = rc.index_of("RShoulderRoll");
  int k = c.pair_of(l);
  EXPECT_EQ(c.pairs()[k].left, l);
  EXPECT_EQ(c.pairs()[k].offered, CouplingKind::mirrored);
  auto values = rc.rest_pose();

  c.set_state(k, {CouplingKind::mirrored, true});
  c.set_joint(rc, values, l, 1.0);
  EXPECT_EQ(values[r], -1.0);
  // the follower is clamped to its own limits: RShoulderRoll max is 0.314159
  c.set_joint(rc, values, l, -0.3);
  EXPECT_DOUBLE_EQ(values[r], 0.3);
  c.set_state(k, {CouplingKind::matching, true});
  c.set_joint(rc, values, l, 1.2);
  EXPECT_DOUBLE_EQ(values[r], 0.314159);
  // dominant right: moving the left joint no longer moves the right one
  c.set_state(k, {CouplingKind::mirrored, false});
  EXPECT_TRUE(c.set_joint(rc, values, l, 0.5).empty());
  EXPECT_EQ(c.set_joint(rc, values, r, -0.7), std::vector<int>{l});
  EXPECT_DOUBLE_EQ(values[l], 0.7);
  c.set_state(k, {CouplingKind::none, true});
  EXPECT_TRUE(c.set_joint(rc, values, r, -0.2).empty());
}

TEST(Mirror, ExchangesSidesAndNegatesRollsAndYaws) {
  auto rc = bundled("nao-rc");
  Motion m = test::empty_motion(rc);
  Pose p;
  for (std::size_t j = 0; j < rc.size(); ++j) p.values.push_back(0.01 * static_cast<double>(j + 1));
  p.values[rc.index_of("HeadPitch")] = std::nullopt;
  p.values[rc.index_of("RHipYawPitch")] = p.values[rc.index_of("LHipYawPitch")];  // one motor: they agree
  m.poses = {p};
  auto mm = mirror(m, rc);
  auto v = [&](const Motion& x, const char* n) { return x.poses[0].values[rc.index_of(n)]; };
  EXPECT_EQ(v(mm, "HeadYaw"), -*v(m, "HeadYaw"));
  EXPECT_FALSE(v(mm, "HeadPitch"));
  EXPECT_EQ(v(mm, "RShoulderPitch"), *v(m, "LShoulderPitch"));
  EXPECT_EQ(v(mm, "RShoulderRoll"), -*v(m, "LShoulderRoll"));
  EXPECT_EQ(v(mm, "LHipYawPitch"), *v(m, "LHipYawPitch"));
  EXPECT_EQ(v(mm, "LAnkleRoll"), -*v(m, "RAnkleRoll"));
  EXPECT_EQ(mirror(mm, rc), m);
}

// the shared HipYawPitch motor mirrors onto itself: the leading LHipYawPitch keeps its value, and
// RHipYawPitch, which the robot ignores, keeps its own (a recorded kick leaves it at 0)
TEST(Mirror, KeepsTheSharedHipMotorOfARecordedKick) {
  auto rc = bundled("nao-rc");
  auto kick = *read_motion_file(test::legacy("recorded-10hz.kme"), &rc).motion;
  auto mirrored = mirror(kick, rc);
  const int l = rc.index_of("LHipYawPitch"), r = rc.index_of("RHipYawPitch");
  double deepest = 0;
  for (std::size_t p = 0; p < kick.poses.size(); ++p) {
    const auto& in = kick.poses[p].values;
    const auto& out = mirrored.poses[p].values;
    EXPECT_EQ(*in[r], 0.0);
    EXPECT_EQ(out[l], in[l]) << "pose " << p + 1;
    EXPECT_EQ(out[r], in[r]) << "pose " << p + 1;
    EXPECT_EQ(out[rc.index_of("RKneePitch")], in[rc.index_of("LKneePitch")]);
    EXPECT_EQ(*out[rc.index_of("RHipRoll")], -*in[rc.index_of("LHipRoll")]);
    deepest = std::min(deepest, *out[l]);
  }
  EXPECT_LT(deepest, -0.2);  // the kick's hip yaw-pitch survives the mirror
  EXPECT_EQ(mirror(mirrored, rc), kick);

  // the robot plays the mirrored hip as the kick's: the same disagreements, no new ones
  auto motor_findings = [&](const Motion& m) {
    std::size_t n = 0;
    const auto findings = check_motion(m, rc);
    for (const auto& d : findings.all()) n += d.group == "motor RHipYawPitch";
    return n;
  };
  EXPECT_EQ(motor_findings(kick), 48u);
  EXPECT_EQ(motor_findings(mirrored), 48u);

  // where the follower agrees with its leader, it still does after the mirror
  Motion followed = kick;
  for (auto& pose : followed.poses) pose.values[r] = pose.values[l];
  EXPECT_EQ(motor_findings(mirror(followed, rc)), 0u);
  EXPECT_EQ(mirror(mirror(followed, rc), rc), followed);
}

// the original configs do not say that the two HipYawPitch joints are one motor; KME knows it
TEST(Mirror, TheOriginalConfigsKnowTheSharedHipMotor) {
  for (const char* config : {"naoRC.xml", "naoAcademics.xml"}) {
    SCOPED_TRACE(config);
    auto loaded = find_robot(test::legacy(config));
    ASSERT_TRUE(loaded.robot) << loaded.diagnostics.to_string();
    const auto& robot = *loaded.robot;
    ASSERT_EQ(robot.default_couplings.size(), 1u);
    const auto& c = robot.default_couplings[0];
    EXPECT_EQ(c.left, robot.index_of("LHipYawPitch"));
    EXPECT_EQ(c.right, robot.index_of("RHipYawPitch"));
    EXPECT_TRUE(c.mechanical && c.left_dominant && c.kind == CouplingKind::matching);
  }
  auto rc = *find_robot(test::legacy("naoRC.xml")).robot;
  auto kick = *read_motion_file(test::legacy("recorded-10hz.kme"), &rc).motion;
  auto mirrored = mirror(kick, rc);
  const int l = rc.index_of("LHipYawPitch");
  for (std::size_t p = 0; p < kick.poses.size(); ++p) EXPECT_EQ(mirrored.poses[p].values[l], kick.poses[p].values[l]);
  EXPECT_EQ(mirror(mirrored, rc), kick);
}

TEST(Diagnostics, RepeatedFindingsAreToldOnceWithTheirCountAndLines) {
  auto rc = bundled("nao-rc");
  auto kick = *read_motion_file(test::legacy("recorded-10hz.kme"), &rc).motion;
  auto grouped = check_motion(kick, rc, {.file = "kick.kme"}).grouped();
  ASSERT_EQ(grouped.all().size(), 1u) << grouped.to_string();
  EXPECT_EQ(grouped.all()[0].to_string(),
            "kick.kme:7: warning: 48 poses (lines 7-54): RHipYawPitch differs from LHipYawPitch, with which it shares "
            "one motor; the robot follows LHipYawPitch");
  EXPECT_EQ(grouped.all()[0].lines.size(), 48u);

  // two of a kind stay as they are; findings of their own too
  Diagnostics d;
  d.warn("f", 3, "pose 3: A", "a", "A somewhere");
  d.warn("f", 5, "pose 5: A", "a", "A somewhere");
  d.warn("f", 1, "alone");
  d.warn("f", 9, "pose 9: B", "b", "B");
  d.warn("f", 10, "pose 10: B", "b", "B");
  d.warn("f", 12, "pose 12: B", "b", "B");
  auto g = d.grouped();
  ASSERT_EQ(g.all().size(), 4u) << g.to_string();
  EXPECT_EQ(g.all()[3].message, "3 poses (lines 9-10, 12): B");
}

TEST(Diagnostics, AMillionFindingsOfOneKindKeepTheirLinesNotTheirMessages) {
  // beyond the first kept_per_group of a kind only the line is kept: a huge messy file's findings
  // cost 4 bytes each, and the counts and the grouped line still tell every one
  Diagnostics d;
  const int n = 1000000;
  for (int line = 1; line <= n; ++line)
    d.warn("f.csv", line, "pose " + std::to_string(line) + ": A is off", "a", "A is off");
  d.warn("f.csv", 7, "alone");
  EXPECT_EQ(d.all().size(), Diagnostics::kept_per_group + 1);
  EXPECT_EQ(d.count(), static_cast<std::size_t>(n) + 1);
  EXPECT_EQ(d.warning_count(), static_cast<std::size_t>(n) + 1);
  EXPECT_EQ(d.folded(), n - Diagnostics::kept_per_group);
  auto g = d.grouped();
  ASSERT_EQ(g.all().size(), 2u) << g.to_string();
  EXPECT_EQ(g.all()[0].message, "1000000 poses (lines 1-1000000): A is off");
  EXPECT_EQ(g.all()[0].lines.size(), static_cast<std::size_t>(n));
  // appended, sorted: the same kind stays one
  Diagnostics more;
  more.warn("f.csv", n + 1, "pose: A is off", "a", "A is off");
  more.append(d);
  more.sort_by_line();
  EXPECT_EQ(more.count(), static_cast<std::size_t>(n) + 2);
  EXPECT_EQ(more.grouped().all()[0].message, "1000001 poses (lines 1-1000001): A is off");
}

TEST(Mirror, DoesNotClampAndRefusesAnotherRobotsMotion) {
  auto rc = bundled("nao-rc");
  Motion m = test::empty_motion(rc);
  m.poses = {Pose{}};
  m.poses[0].values.assign(rc.size(), 0.0);
  m.poses[0].values[rc.index_of("LShoulderRoll")] = 1.6;  // beyond RShoulderRoll's range once mirrored
  auto mm = mirror(m, rc);
  EXPECT_EQ(mm.poses[0].values[rc.index_of("RShoulderRoll")], -1.6);
  std::string error;
  mirror(m, bundled("nao-v6"), &error);
  EXPECT_EQ(error, "cannot mirror: the motion's joints are not those of robot 'nao-v6'");
}

TEST(CopySide, LeftOntoRightSignedAsMirrorAndBack) {
  auto rc = bundled("nao-rc");
  Motion m = test::empty_motion(rc);
  Pose p;
  for (std::size_t j = 0; j < rc.size(); ++j) p.values.push_back(0.01 * static_cast<double>(j + 1));
  p.values[rc.index_of("LElbowYaw")] = std::nullopt;
  p.handles.assign(rc.size(), std::nullopt);
  p.handles[rc.index_of("LShoulderRoll")] = JointHandles{{-0.2, 0.05}, {0.3, -0.1}};
  m.poses = {p};
  auto v = [&](const Motion& x, const char* n) { return x.poses[0].values[rc.index_of(n)]; };
  auto lr = copy_side(m, rc, true);
  EXPECT_EQ(v(lr, "RShoulderPitch"), *v(m, "LShoulderPitch"));
  EXPECT_EQ(v(lr, "RShoulderRoll"), -*v(m, "LShoulderRoll"));
  EXPECT_EQ(v(lr, "RAnkleRoll"), -*v(m, "LAnkleRoll"));
  EXPECT_FALSE(v(lr, "RElbowYaw"));  // unset goes across as unset
  EXPECT_EQ(v(lr, "LShoulderPitch"), v(m, "LShoulderPitch"));  // the source side is kept
  EXPECT_EQ(v(lr, "HeadYaw"), v(m, "HeadYaw"));                // and the centre
  // and the motor both HipYawPitch joints share, which is its own mirror image
  EXPECT_EQ(v(lr, "RHipYawPitch"), v(m, "RHipYawPitch"));
  EXPECT_EQ(v(copy_side(m, rc, false), "LHipYawPitch"), v(m, "LHipYawPitch"));
  const auto& h = lr.poses[0].handles[rc.index_of("RShoulderRoll")];
  ASSERT_TRUE(h);
  EXPECT_EQ(h->in, (Handle{-0.2, -0.05}));
  EXPECT_EQ(h->out, (Handle{0.3, 0.1}));
  // left onto right is mirror's right half: the same values as mirroring and keeping the left
  auto mirrored = mirror(m, rc);
  for (std::size_t j = 0; j < rc.size(); ++j) {
    if (rc.chains[rc.chain_index(rc.joints[j].chain)].side == "right") {
      EXPECT_EQ(lr.poses[0].values[j], mirrored.poses[0].values[j]) << rc.joints[j].name;
    }
  }
  auto rl = copy_side(lr, rc, false);
  EXPECT_EQ(v(rl, "LShoulderRoll"), v(m, "LShoulderRoll"));
  std::string error;
  copy_side(m, bundled("nao-v6"), true, &error);
  EXPECT_THAT(error, HasSubstr("not those of robot 'nao-v6'"));
}

TEST(ScaleTime, MultipliesEveryTransition) {
  Motion m = three_joint_motion();
  m.poses = {pose("a", 0, 3, 1.0), pose("b", 0, 3, 0.3)};
  auto s = scale_time(m, 2.0);
  EXPECT_EQ(s.poses[0].time, 2.0);
  EXPECT_EQ(s.poses[1].time, 0.6);
  EXPECT_DOUBLE_EQ(s.duration(), 2.6);
}

TEST(Checks, LimitsTimesAndSpeedsAreWarnings) {
  auto rc = bundled("nao-rc");
  Motion m = test::empty_motion(rc);
  Pose a;
  a.values = Pose::full(rc.rest_pose());
  a.source_line = 1;
  Pose b = a;
  b.source_line = 2;
  b.values[0] = 3.0;  // HeadYaw beyond 2.08567, and 3 rad in 0.1 s is too fast
  b.time = 0.1;
  Pose c = a;
  c.source_line = 3;
  c.time = 0;
  m.poses = {a, b, c};
  auto d = check_motion(m, rc, {.file = "m.kme"});
  EXPECT_FALSE(d.has_errors());
  auto text = d.to_string();
  EXPECT_THAT(text, HasSubstr("m.kme:2: warning: pose 2: HeadYaw = 3.0000 is outside its limits [-2.0857, 2.0857]; it will be clamped on the robot"));
  EXPECT_THAT(text, HasSubstr("m.kme:2: warning: pose 2: HeadYaw would need 20.86 rad/s (max 8.27) at the peak of its linear transition; the transition will be stretched from 0.10 to 0.25 s"));
  EXPECT_THAT(text, HasSubstr("m.kme:3: warning: pose 3: transition time is 0"));
}

TEST(Checks, JointsSharingAMotorMustAgree) {
  auto rc = bundled("nao-rc");
  Motion m = test::empty_motion(rc);
  Pose p;
  p.values = Pose::full(rc.rest_pose());
  p.values[rc.index_of("RHipYawPitch")] = -0.6;
  m.poses = {p};
  EXPECT_THAT(check_motion(m, rc).to_string(),
              HasSubstr("pose 1: RHipYawPitch = -0.6000 but it shares a motor with LHipYawPitch (0.0000); the robot follows LHipYawPitch"));
}

TEST(Checks, RobotTargetsAreClampedAndNeverNaN) {
  auto rc = bundled("nao-rc");
  PoseValues v(rc.size(), std::nullopt);
  v[0] = 10.0;
  v[1] = NAN;
  auto t = robot_targets(v, rc, rc.rest_pose());
  EXPECT_DOUBLE_EQ(t[0], 2.08567);
  EXPECT_EQ(t[1], rc.joints[1].rest);
  for (std::size_t j = 0; j < t.size(); ++j) {
    EXPECT_TRUE(std::isfinite(t[j]));
    EXPECT_TRUE(rc.joints[j].within_limits(t[j]));
  }
}

}  // namespace
}  // namespace kme
