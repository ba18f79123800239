// behaviour_test.cpp - the executor's behaviours: .kbeh text read with file:line errors, the tree
// walked against scripted sensors (choose on the IMU, retry, repeat, loop, wait until with a
// timeout, stop, stiffness, buttons and joints), motions played from where the robot is.
#include "kme/executor.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "fixture.hpp"

namespace kme::exec {
namespace {

using ::testing::HasSubstr;

constexpr std::size_t kJoints = 3;
constexpr double kPi = 3.14159265358979323846;

// sensors of a robot lying on its back, on its front, or standing
Sensors lying_back() {
  Sensors s;
  s.torso_roll = 0;
  s.torso_pitch = -kPi / 2;
  return s;
}
Sensors lying_front() {
  Sensors s = lying_back();
  s.torso_pitch = kPi / 2 - 0.1;
  return s;
}
Sensors standing() {
  Sensors s = lying_back();
  s.torso_pitch = 0.05;
  return s;
}

// two motions of one pose each: "back" ends at 1,1,1 and "front" at 2,2,2, 0.5 s each
struct Rig {
  Executor ex{kJoints};
  BehaviourPlayer player;
  std::vector<double> out = std::vector<double>(kJoints, 0.0);
  Rig() {
    std::string err;
    EXPECT_TRUE(ex.load_text("back", test::pose_line({1, 1, 1}, 0.5), &err)) << err;
    EXPECT_TRUE(ex.load_text("front", test::pose_line({2, 2, 2}, 0.5), &err)) << err;
  }
  bool load(const std::string& text, std::string* err) {
    return player.load_text(text, "t.kbeh", ex, err, {"HeadYaw", "HeadPitch", "LShoulderPitch"});
  }
  // ticks at 100 Hz with the sensors `at(t)` until the behaviour ends (or `limit` seconds)
  template <typename F>
  BehaviourStatus run(F at, double limit = 30) {
    const std::vector<double> zero(kJoints, 0.0);
    player.start(zero.data());
    BehaviourStatus st = BehaviourStatus::running;
    for (double t = 0; t < limit && st == BehaviourStatus::running; t += 0.01) {
      st = player.tick(0.01, at(t), out.data());
      for (double v : out) EXPECT_TRUE(std::isfinite(v));
    }
    return st;
  }
};

const std::string kGetUp =
    "kme-behaviour 1\n"
    "robot nao-rc\n"
    "# pick the stand-up from the IMU, retry once\n"
    "condition on-back: lying face-up within 45deg\n"
    "condition on-front: lying face-down\n"
    "retry 1\n"
    "  choose\n"
    "    when on-back\n"
    "      motion motions/back.kmotion\n"
    "    when on-front\n"
    "      motion front.kmotion speed 2\n"
    "  wait until upright within 20 deg timeout 1\n";

TEST(Behaviour, ReadsTheTreeWithItsLines) {
  behaviour::Tree t;
  std::string err;
  ASSERT_TRUE(behaviour::parse(kGetUp, "get-up.kbeh", &t, &err)) << err;
  EXPECT_EQ(t.version, 1);
  EXPECT_EQ(t.robot, "nao-rc");
  ASSERT_EQ(t.nodes.size(), 8u);  // root, retry, choose, when, motion, when, motion, wait until
  EXPECT_EQ(t.nodes[1].op, behaviour::Op::retry);
  EXPECT_EQ(t.nodes[1].line, 6u);
  EXPECT_EQ(t.nodes[1].number, 1);
  EXPECT_EQ(t.nodes[4].op, behaviour::Op::motion);
  EXPECT_EQ(t.nodes[4].motion, "motions/back.kmotion");
  ASSERT_EQ(t.condition_names.size(), 2u);
  EXPECT_NEAR(t.conditions[0].value, kPi / 4, 1e-12);
  EXPECT_EQ(BehaviourPlayer::motion_name("motions/back.kmotion"), "back");
  EXPECT_EQ(BehaviourPlayer::motion_name("stand-up.v2.kmotion"), "stand-up.v2");
}

TEST(Behaviour, BadTextGetsEveryErrorWithItsLine) {
  behaviour::Tree t;
  std::string err;
  EXPECT_FALSE(behaviour::parse("", "e.kbeh", &t, &err));
  EXPECT_THAT(err, HasSubstr("e.kbeh:1: empty"));
  EXPECT_FALSE(behaviour::parse("kme-motion 1\n", "m.kbeh", &t, &err));
  EXPECT_THAT(err, HasSubstr("m.kbeh:1: not a KME behaviour"));
  EXPECT_FALSE(behaviour::parse("kme-behaviour 2\nstop\n", "v.kbeh", &t, &err));
  EXPECT_THAT(err, HasSubstr("v.kbeh:1: version '2'"));
  const std::string bad =
      "kme-behaviour 1\n"
      "condition x: lying sideways\n"
      "retry\n"
      "  motion a.kmotion\n"  // under a node that did not read: not reported again
      "waitt 3\n"
      "wait until nope\n"
      "choose\n"
      "  motion a.kmotion\n"
      "wait -1\n"
      "\tstop\n"
      "stiffness 2\n"
      "motion a.kmotion speed 0\n"
      "stop\n"
      "  stop\n"
      "joint X above\n";
  EXPECT_FALSE(behaviour::parse(bad, "bad.kbeh", &t, &err));
  for (const char* want : {"bad.kbeh:2: lying 'sideways'", "bad.kbeh:3: expected 'retry N'", "bad.kbeh:5: unknown node 'waitt'",
                           "bad.kbeh:6: no condition named 'nope'", "bad.kbeh:7: 'choose' has no nodes under it",
                           "bad.kbeh:8: under 'choose' every branch", "bad.kbeh:9: a wait lasts 0 to 86400 seconds",
                           "bad.kbeh:10: a tab", "bad.kbeh:11: stiffness is between 0 and 1",
                           "bad.kbeh:12: the speed must be", "bad.kbeh:14: 'stop' (line 13) takes no nodes",
                           "bad.kbeh:15: unknown node 'joint'"})
    EXPECT_THAT(err, HasSubstr(want));
  EXPECT_THAT(err, ::testing::Not(HasSubstr("bad.kbeh:4:")));
  // in line order
  EXPECT_LT(err.find("bad.kbeh:5:"), err.find("bad.kbeh:6:"));
  EXPECT_LT(err.find("bad.kbeh:6:"), err.find("bad.kbeh:7:"));
}

TEST(Behaviour, AMotionTheExecutorDoesNotHaveIsALoadError) {
  Rig rig;
  std::string err;
  EXPECT_FALSE(rig.load("kme-behaviour 1\nmotion back.kmotion\nmotion side.kmotion\n"
                        "wait until joint Knee above 1\n", &err));
  EXPECT_THAT(err, HasSubstr("t.kbeh:3: motion 'side' is not loaded"));
  EXPECT_THAT(err, HasSubstr("t.kbeh:4: no joint named 'Knee'"));
}

TEST(Behaviour, ChoosesTheStandUpFromTheImu) {
  for (int side = 0; side < 2; ++side) {
    Rig rig;
    std::string err;
    ASSERT_TRUE(rig.load(kGetUp, &err)) << err;
    // lying until its stand-up has played, then upright
    const auto st = rig.run([&](double t) { return t < 0.6 ? (side == 0 ? lying_back() : lying_front()) : standing(); });
    EXPECT_EQ(st, BehaviourStatus::succeeded) << side;
    EXPECT_DOUBLE_EQ(rig.out[0], side == 0 ? 1.0 : 2.0) << side;
    // the nodes that ended, innermost first: the motion, its branch, choose, the wait, retry, the root
    const auto& r = rig.player.runner();
    std::vector<int> ended;
    for (std::uint64_t k = 0; k < r.event_count(); ++k) {
      EXPECT_TRUE(r.event(k).ok);
      ended.push_back(r.event(k).node);
    }
    EXPECT_EQ(ended, (std::vector<int>{side == 0 ? 4 : 6, side == 0 ? 3 : 5, 2, 7, 1, 0})) << side;
  }
}

TEST(Behaviour, RetriesOnceThenFails) {
  Rig rig;
  std::string err;
  ASSERT_TRUE(rig.load(kGetUp, &err)) << err;
  int starts = 0;
  const std::vector<double> zero(kJoints, 0.0);
  rig.player.start(zero.data());
  BehaviourStatus st = BehaviourStatus::running;
  double t = 0;
  for (; t < 30 && st == BehaviourStatus::running; t += 0.01) {
    const bool was = rig.ex.running();
    st = rig.player.tick(0.01, lying_back(), rig.out.data());
    if (!was && rig.ex.running()) ++starts;
  }
  EXPECT_EQ(st, BehaviourStatus::failed);
  EXPECT_EQ(starts, 2);  // the first try and one retry
  EXPECT_NEAR(t, 2 * (0.5 + 1.0), 0.1);  // each try: the motion, then the wait's timeout
}

TEST(Behaviour, NoBranchHoldsFailsAndOtherwiseCatchesTheRest) {
  Rig rig;
  std::string err;
  ASSERT_TRUE(rig.load("kme-behaviour 1\nchoose\n  when lying face-up\n    motion back.kmotion\n", &err)) << err;
  EXPECT_EQ(rig.run([](double) { return standing(); }), BehaviourStatus::failed);
  ASSERT_TRUE(rig.load("kme-behaviour 1\nchoose\n  when not upright\n    motion back.kmotion\n  otherwise\n    motion front.kmotion\n",
                       &err)) << err;
  EXPECT_EQ(rig.run([](double) { return standing(); }), BehaviourStatus::succeeded);
  EXPECT_DOUBLE_EQ(rig.out[0], 2.0);
  // a condition on a value the controller does not know is false
  EXPECT_EQ(rig.run([](double) { return Sensors{}; }), BehaviourStatus::succeeded);
  EXPECT_DOUBLE_EQ(rig.out[0], 2.0);
}

TEST(Behaviour, RepeatLoopStopAndWaits) {
  Rig rig;
  std::string err;
  ASSERT_TRUE(rig.load("kme-behaviour 1\nrepeat 3\n  motion back.kmotion\n  motion front.kmotion\nwait 0.25\n", &err)) << err;
  double ended = 0;
  EXPECT_EQ(rig.run([&](double t) { ended = t; return standing(); }), BehaviourStatus::succeeded);
  EXPECT_NEAR(ended, 3 * 1.0 + 0.25, 0.05);
  // a loop ends only by stop (here after the button) or a failure
  ASSERT_TRUE(rig.load("kme-behaviour 1\nloop\n  motion back.kmotion\n  choose\n    when button ChestButton\n      stop\n"
                       "    otherwise\n      wait 0\n",
                       &err)) << err;
  ASSERT_EQ(rig.player.buttons().size(), 1u);
  EXPECT_EQ(rig.player.buttons()[0], "ChestButton");
  EXPECT_EQ(rig.run([&](double t) {
    Sensors s = standing();
    s.buttons = t > 2.2 ? 1 : 0;
    ended = t;
    return s;
  }),
            BehaviourStatus::succeeded);
  EXPECT_NEAR(ended, 2.5, 0.05);  // the button is seen after the motion that runs at 2.2 s
  // a loop of nothing but instant nodes keeps the cycle (and never ends)
  ASSERT_TRUE(rig.load("kme-behaviour 1\nloop\n  wait 0\n", &err)) << err;
  EXPECT_EQ(rig.run([](double) { return standing(); }, 1.0), BehaviourStatus::running);
}

TEST(Behaviour, StiffnessJointAndTimeConditions) {
  Rig rig;
  std::string err;
  ASSERT_TRUE(rig.load("kme-behaviour 1\nstiffness 0.5\nmotion back.kmotion\n"
                       "wait until joint HeadYaw above 0.9 timeout 5\nwait until time above 0.3\n",
                       &err)) << err;
  std::vector<double> measured(kJoints, 0.0);
  const std::vector<double> zero(kJoints, 0.0);
  rig.player.start(zero.data());
  Sensors s = standing();
  s.joints = measured.data();
  BehaviourStatus st = rig.player.tick(0.01, s, rig.out.data());
  EXPECT_DOUBLE_EQ(rig.player.stiffness_request(), 0.5);
  double t = 0.01;
  for (; t < 10 && st == BehaviourStatus::running; t += 0.01) {
    measured = rig.out;  // an ideal robot
    st = rig.player.tick(0.01, s, rig.out.data());
  }
  EXPECT_EQ(st, BehaviourStatus::succeeded);
  EXPECT_NEAR(t, 0.5 + 0.3, 0.05);
}

TEST(Behaviour, ABundleCarriesItsMotions) {
  // what kme compile FILE.kbeh writes: each motion's text, then the behaviour
  const std::string bundle = "kbx%1\n# a comment\nmotion%back\n" + test::pose_line({1, 1, 1}, 0.5) + "end%motion\n" +
                             "motion%front\n" + test::pose_line({2, 2, 2}, 0.5) + "end%motion\nbehaviour\n" + kGetUp +
                             "end%behaviour\n";
  ASSERT_TRUE(BehaviourPlayer::is_bundle(bundle));
  Executor ex(kJoints);
  BehaviourPlayer player;
  std::string err;
  ASSERT_TRUE(player.load_bundle(bundle, "get-up.kbx", ex, &err)) << err;
  EXPECT_TRUE(ex.has_motion("back"));
  EXPECT_TRUE(ex.has_motion("front"));
  const std::vector<double> zero(kJoints, 0.0);
  std::vector<double> out(kJoints, 0.0);
  player.start(zero.data());
  BehaviourStatus st = BehaviourStatus::running;
  for (double t = 0; t < 10 && st == BehaviourStatus::running; t += 0.01)
    st = player.tick(0.01, t < 0.6 ? lying_front() : standing(), out.data());
  EXPECT_EQ(st, BehaviourStatus::succeeded);
  EXPECT_DOUBLE_EQ(out[0], 2.0);
  // cut short, a wrong section, a motion that does not load: each an error with its place
  Executor ex2(kJoints);
  EXPECT_FALSE(player.load_bundle(bundle.substr(0, bundle.size() - 15), "cut.kbx", ex2, &err));
  EXPECT_THAT(err, HasSubstr("this section has no end"));
  EXPECT_FALSE(player.load_bundle("kbx%1\nmotions%x\n", "w.kbx", ex2, &err));
  EXPECT_THAT(err, HasSubstr("w.kbx:2: expected 'motion%NAME' or 'behaviour'"));
  EXPECT_FALSE(player.load_bundle("kbx%1\nmotion%x\nplay%1%2\nend%motion\n", "m.kbx", ex2, &err));
  EXPECT_THAT(err, HasSubstr("m.kbx (motion x from line 3)"));
}

}  // namespace
}  // namespace kme::exec
