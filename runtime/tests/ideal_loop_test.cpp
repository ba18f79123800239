// The control loop on the ideal backend (perfect servos): plans, velocity limits, safety,
// stiffness ramps, plan ends, buttons. Free-running (time_factor 0) or lock-step (the test
// allows each cycle), so the results depend on loop time only.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "kme/formats/motion_file.hpp"
#include "kme/interpolation/linear.hpp"  // the kernel formula the loop commands
#include "test_support.hpp"

namespace kme::server::test {
namespace {

constexpr double kPeriod = 0.01;  // 100 Hz

// free-running: waits (in loop cycles) until pred(snapshot) holds
template <class Pred>
Snapshot wait_for(ControlLoop& loop, Pred pred, std::uint64_t max_cycles = 100000) {
  Snapshot s = loop.snapshot();
  for (std::uint64_t waited = 0; !pred(s) && waited < max_cycles; waited += 10) {
    loop.wait_cycles(10);
    s = loop.snapshot();
  }
  return s;
}

bool ended(const Snapshot& s, std::uint64_t id, PlanEnd* how = nullptr) {
  const std::uint64_t first = s.end_count > s.ends.size() ? s.end_count - s.ends.size() : 0;
  for (std::uint64_t i = first; i < s.end_count; ++i) {
    const auto& e = s.ends[i % s.ends.size()];
    if (e.plan_id == id) {
      if (how) *how = e.how;
      return true;
    }
  }
  return false;
}

TEST(IdealLoop, StartsAtRestWithSizedSnapshotAndNoSensors) {
  Rig rig("nao-rc", "ideal");
  ASSERT_TRUE(rig.started);
  rig.loop->wait_cycles(5);
  const Snapshot s = rig.loop->snapshot();
  EXPECT_GE(s.cycle, 5u);
  ASSERT_EQ(s.position.size(), 22u);
  ASSERT_EQ(s.target.size(), 22u);
  ASSERT_EQ(s.stiffness.size(), 22u);
  EXPECT_TRUE(s.sensors.empty());
  EXPECT_TRUE(rig.loop->sensor_names().empty());
  EXPECT_FALSE(rig.loop->supports_hand());
  EXPECT_FALSE(rig.loop->supports_sim_reset());
  EXPECT_FALSE(rig.loop->reset_sim());  // no simulator: nothing to reset
  EXPECT_FALSE(s.moving);
  EXPECT_EQ(s.pose_index, -1);
  const auto rest = rig.robot.rest_pose();
  for (std::size_t j = 0; j < 22; ++j) {
    EXPECT_DOUBLE_EQ(s.target[j], rig.robot.joints[j].clamp(rest[j]));
    EXPECT_DOUBLE_EQ(s.stiffness[j], 1.0);
  }
  EXPECT_NEAR(s.time, (s.cycle - 1) * kPeriod, 1e-9);
}

TEST(IdealLoop, UnknownBackendIsAnError) {
  std::string error;
  EXPECT_EQ(make_hardware("aibo", &error), nullptr);
  EXPECT_NE(error.find("aibo"), std::string::npos);
  EXPECT_NE(error.find("ideal"), std::string::npos) << error;  // the known ones are named
  EXPECT_NE(make_hardware("ideal", &error), nullptr);
}

TEST(IdealLoop, BundledMotionEndsAtItsLastPose) {
  Rig rig("nao-rc", "ideal");
  auto read = read_motion_file(std::string(KME_DATA_DIR) + "/motions/wave.kmotion", &rig.robot);
  ASSERT_TRUE(read.motion);
  const Motion& m = *read.motion;
  double planned = 0;
  const auto id = rig.loop->run_motion(m, 1.0, 0, &planned);
  EXPECT_GE(planned, m.duration() - 1e-9);
  const Snapshot s = wait_for(*rig.loop, [&](const Snapshot& x) { return ended(x, id); });
  PlanEnd how{};
  ASSERT_TRUE(ended(s, id, &how));
  EXPECT_EQ(how, PlanEnd::completed);
  EXPECT_FALSE(s.moving);
  EXPECT_NEAR(s.duration, planned, 1e-9);
  const Pose& last = m.poses.back();
  for (std::size_t j = 0; j < rig.robot.size(); ++j) {
    ASSERT_TRUE(last.values[j]);
    EXPECT_NEAR(s.position[j], *last.values[j], 0.01) << rig.robot.joints[j].name;
    EXPECT_NEAR(s.target[j], *last.values[j], 1e-12) << rig.robot.joints[j].name;
  }
}

TEST(IdealLoop, GoToStartsFromTheCommandedPoseEvenMidTransition) {
  Rig rig("nao-rc", "ideal", Rig::fast(), /*lockstep=*/true);
  const int hy = rig.joint("HeadYaw");
  const std::size_t n = rig.robot.size();
  const double start = rig.loop->snapshot().target[hy];
  ASSERT_DOUBLE_EQ(start, 0.0);
  double planned = 0;
  const auto first = rig.loop->go_to(only(n, {{hy, 1.0}}), 1.0, &planned);
  EXPECT_DOUBLE_EQ(planned, 1.0);
  rig.run(1);
  Snapshot s = rig.loop->snapshot();
  EXPECT_TRUE(s.moving);
  EXPECT_EQ(s.plan_id, first);
  EXPECT_DOUBLE_EQ(s.target[hy], kme::kernel::Linear::value(0.0, 1.0, kPeriod / 1.0));  // one period in
  rig.run(49);
  s = rig.loop->snapshot();
  const double mid = s.target[hy];
  EXPECT_NEAR(mid, 0.5, 1e-9);
  // replace it halfway: the new transition starts where the old one is, not at its goal
  const auto second = rig.loop->go_to(only(n, {{hy, -1.0}}), 1.0, &planned);
  EXPECT_NEAR(planned, 1.0, 1e-12);
  rig.run(1);
  s = rig.loop->snapshot();
  EXPECT_EQ(s.plan_id, second);
  // it turns from +1 to -1 rad/s no faster than the acceleration limit allows: 1 rad/s less per
  // cycle at the default 100 rad/s², so one cycle at rest where it was
  const double dv = LoopOptions{}.default_max_acceleration * kPeriod;
  EXPECT_NEAR(s.target[hy], mid + std::max(-1.0, 1.0 - dv) * kPeriod, 1e-12);
  PlanEnd how{};
  ASSERT_TRUE(ended(s, first, &how));
  EXPECT_EQ(how, PlanEnd::preempted);
  // the other joints never moved
  for (std::size_t j = 0; j < n; ++j) {
    if (static_cast<int>(j) == hy) continue;
    EXPECT_DOUBLE_EQ(s.target[j], rig.robot.joints[j].clamp(rig.robot.joints[j].rest));
  }
}

TEST(IdealLoop, TooShortTransitionIsStretchedToTheVelocityLimit) {
  Rig rig("nao-rc", "ideal", Rig::fast(), /*lockstep=*/true);
  const std::size_t n = rig.robot.size();
  rig.run(2);
  const Snapshot s0 = rig.loop->snapshot();
  PoseValues goal(n);
  double need = 0;
  for (std::size_t j = 0; j < n; ++j) {
    const Joint& jt = rig.robot.joints[j];
    goal[j] = (j % 2) ? jt.max : jt.min;  // as far as it goes
    need = std::max(need, std::fabs(*goal[j] - s0.target[j]) / vmax(rig.robot, j));
  }
  double planned = 0;
  const auto id = rig.loop->go_to(goal, 0.05, &planned);
  EXPECT_GT(need, 0.05);
  EXPECT_NEAR(planned, need, 1e-12);
  // the acceleration limit adds at most vmax / amax (accelerating and braking, each about half of it)
  double lag = 0;
  for (std::size_t j = 0; j < n; ++j) lag = std::max(lag, vmax(rig.robot, j) / LoopOptions{}.default_max_acceleration);
  rig.run(static_cast<std::uint64_t>((need + lag) / kPeriod) + 5);
  const Snapshot s = rig.loop->snapshot();
  EXPECT_TRUE(ended(s, id));
  EXPECT_NEAR(s.duration, need, 1e-12);
  rig.finish();
  const auto& rec = *rig.rec;
  ASSERT_GT(rec.cycles(), 10u);
  ASSERT_LT(rec.cycles(), rec.cap);
  std::size_t moving_cycles = 0;
  for (std::size_t c = 1; c < rec.cycles(); ++c) {
    bool moved = false;
    for (std::size_t j = 0; j < n; ++j) {
      const double step = std::fabs(rec.target(c, j) - rec.target(c - 1, j));
      ASSERT_LE(step, vmax(rig.robot, j) * kPeriod * (1 + 1e-9)) << rig.robot.joints[j].name << " cycle " << c;
      moved = moved || step > 0;
    }
    moving_cycles += moved;
  }
  EXPECT_GE(moving_cycles, static_cast<std::size_t>(std::ceil(need / kPeriod - 1e-9)));
  EXPECT_LE(moving_cycles, static_cast<std::size_t>(std::ceil((need + lag) / kPeriod)) + 2);
  for (std::size_t j = 0; j < n; ++j) EXPECT_DOUBLE_EQ(rec.target(rec.cycles() - 1, j), *goal[j]);
}

TEST(IdealLoop, VelocityScaleSlowsEverything) {
  LoopOptions o = Rig::fast();
  o.velocity_scale = 0.25;
  Rig rig("nao-rc", "ideal", o);
  const int hy = rig.joint("HeadYaw");
  double planned = 0;
  rig.loop->go_to(only(rig.robot.size(), {{hy, 2.0}}), 0.0, &planned);
  EXPECT_NEAR(planned, 2.0 / (rig.robot.joints[hy].max_velocity * 0.25), 1e-12);
  wait_for(*rig.loop, [&](const Snapshot& x) { return x.target[hy] == 2.0; });
  rig.finish();
  EXPECT_LE(rig.rec->max_step[hy], vmax(rig.robot, hy, o) * kPeriod * (1 + 1e-9));
  EXPECT_GT(rig.rec->max_step[hy], vmax(rig.robot, hy, o) * kPeriod * (1 - 1e-9));
}

TEST(IdealLoop, TargetsBeyondLimitsAreClampedAndNonFiniteValuesIgnored) {
  Rig rig("nao-rc", "ideal");
  const std::size_t n = rig.robot.size();
  const int hy = rig.joint("HeadYaw"), hp = rig.joint("HeadPitch"), ler = rig.joint("LElbowRoll");
  PoseValues p = only(n, {{hy, 10.0}, {hp, -10.0}, {ler, std::nan("")}});
  rig.loop->set_target(p);
  const Snapshot s = wait_for(*rig.loop, [&](const Snapshot& x) { return !x.moving && x.target[hy] > 2.0; });
  EXPECT_DOUBLE_EQ(s.target[hy], rig.robot.joints[hy].max);
  EXPECT_DOUBLE_EQ(s.target[hp], rig.robot.joints[hp].min);
  EXPECT_DOUBLE_EQ(s.position[hy], rig.robot.joints[hy].max);
  EXPECT_DOUBLE_EQ(s.target[ler], rig.robot.joints[ler].clamp(rig.robot.joints[ler].rest));
  rig.finish();
  for (std::size_t j = 0; j < n; ++j) EXPECT_EQ(rig.rec->outside_limits[j], 0u) << rig.robot.joints[j].name;
}

TEST(IdealLoop, JointsSharingAMotorFollowTheDominantOne) {
  // nao-rc: one motor for both HipYawPitch joints, LHipYawPitch dominant
  Rig rig("nao-rc", "ideal");
  const std::size_t n = rig.robot.size();
  const int l = rig.joint("LHipYawPitch"), r = rig.joint("RHipYawPitch");
  rig.loop->set_target(only(n, {{l, -0.3}, {r, 0.2}}));
  const Snapshot s = wait_for(*rig.loop, [&](const Snapshot& x) { return !x.moving && x.target[l] < -0.29; });
  EXPECT_DOUBLE_EQ(s.target[l], -0.3);
  EXPECT_DOUBLE_EQ(s.target[r], -0.3);  // what the client asked for the right joint is overridden
  rig.loop->set_target(only(n, {{r, 0.5}}));
  rig.loop->wait_cycles(50);
  EXPECT_DOUBLE_EQ(rig.loop->snapshot().target[r], -0.3);
  rig.finish();
}

TEST(IdealLoop, SetTargetBacklogOnlyTheNewestIsReached) {
  Rig rig("nao-rc", "ideal");
  const std::size_t n = rig.robot.size();
  const int hy = rig.joint("HeadYaw");
  std::uint64_t last = 0;
  for (int k = 1; k <= 1000; ++k) last = rig.loop->set_target(only(n, {{hy, 0.001 * k}}));
  const Snapshot s = wait_for(*rig.loop, [&](const Snapshot& x) { return x.plan_id == last && !x.moving; });
  EXPECT_EQ(s.plan_id, last);
  EXPECT_DOUBLE_EQ(s.target[hy], 1.0);
  EXPECT_EQ(s.end_count, 0u);  // set_target plans do not report ends
  rig.finish();
  // an older target replayed would show as a step back
  EXPECT_EQ(rig.rec->decreases[hy], 0u);
  EXPECT_LE(rig.rec->max_step[hy], vmax(rig.robot, hy) * kPeriod * (1 + 1e-9));
}

TEST(IdealLoop, SetTargetBacklogWhileTheLoopWaitsIsOneCommand) {
  Rig rig("nao-rc", "ideal", Rig::fast(), /*lockstep=*/true);
  const std::size_t n = rig.robot.size();
  const int hy = rig.joint("HeadYaw");
  std::uint64_t last = 0;
  for (int k = 1; k <= 1000; ++k) last = rig.loop->set_target(only(n, {{hy, 0.001 * k}}));
  rig.run(1);
  Snapshot s = rig.loop->snapshot();
  EXPECT_EQ(s.plan_id, last);
  // towards 1.0 as fast as allowed: from rest, the first cycle's step is the acceleration limit's
  EXPECT_NEAR(s.target[hy], LoopOptions{}.default_max_acceleration * kPeriod * kPeriod, 1e-12);
  rig.run(40);
  s = rig.loop->snapshot();
  EXPECT_DOUBLE_EQ(s.target[hy], 1.0);
  EXPECT_FALSE(s.moving);
}

TEST(IdealLoop, StopDeceleratesWithinTheStopTimeAndThePoseStays) {
  Rig rig("nao-rc", "ideal", Rig::fast(), /*lockstep=*/true);
  const int hy = rig.joint("HeadYaw");
  const auto id = rig.loop->go_to(only(rig.robot.size(), {{hy, 1.0}}), 1.0);
  rig.run(30);
  EXPECT_TRUE(rig.loop->snapshot().moving);
  const double at_stop = rig.loop->snapshot().target[hy];
  EXPECT_NEAR(at_stop, 0.30, 1e-9);  // moving at 1 rad/s
  const auto stop = rig.loop->hold();
  rig.run(1);
  const Snapshot first = rig.loop->snapshot();
  EXPECT_TRUE(first.moving);  // decelerating, not frozen
  EXPECT_EQ(first.plan_id, stop);
  PlanEnd how{};
  ASSERT_TRUE(ended(first, id, &how));
  EXPECT_EQ(how, PlanEnd::stopped);
  // constant deceleration from 1 rad/s to rest in stop_time_s (0.2 s): 0.1 rad further
  const double T = LoopOptions{}.stop_time_s;
  EXPECT_NEAR(first.target[hy], at_stop + (kPeriod - kPeriod * kPeriod / (2 * T)), 1e-9);
  double previous = first.target[hy], step = first.target[hy] - at_stop;
  for (int c = 0; c < 19; ++c) {
    rig.run(1);
    const double now = rig.loop->snapshot().target[hy];
    EXPECT_LE(now - previous, step + 1e-12);  // slower every cycle
    EXPECT_GE(now - previous, 0.0);
    step = now - previous;
    previous = now;
  }
  rig.run(1);
  const Snapshot held = rig.loop->snapshot();
  EXPECT_FALSE(held.moving);
  EXPECT_EQ(held.pose_index, -1);
  EXPECT_NEAR(held.target[hy], at_stop + 0.5 * 1.0 * T, 1e-9);
  EXPECT_EQ(held.end_count, 1u);  // the stop itself reports nothing
  rig.run(100);
  const Snapshot later = rig.loop->snapshot();
  EXPECT_DOUBLE_EQ(later.target[hy], held.target[hy]);
  EXPECT_DOUBLE_EQ(later.position[hy], held.target[hy]);
  EXPECT_EQ(later.end_count, 1u);
}

TEST(IdealLoop, StiffnessRampsNeverSteps) {
  LoopOptions o = Rig::fast();
  o.initial_stiffness = 0.5;
  Rig rig("nao-rc", "ideal", o, /*lockstep=*/true);
  const std::size_t n = rig.robot.size();
  rig.run(3);
  rig.loop->set_stiffness(-1, 0.0);
  rig.run(30);
  EXPECT_EQ(rig.loop->snapshot().stiffness[0], 0.0);
  rig.loop->set_stiffness(rig.joint("HeadYaw"), 1.0);
  rig.run(49);
  EXPECT_LT(rig.loop->snapshot().stiffness[0], 1.0);
  rig.run(1);
  EXPECT_NEAR(rig.loop->snapshot().stiffness[0], 1.0, 1e-12);
  rig.loop->set_stiffness(5, 7.0);  // clamped to 1
  rig.loop->set_stiffness(99, 1.0);  // no such joint: ignored
  rig.loop->set_stiffness(4, std::nan(""));  // ignored
  rig.run(60);
  const Snapshot s = rig.loop->snapshot();
  EXPECT_NEAR(s.stiffness[5], 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(s.stiffness[4], 0.0);
  rig.finish();
  const auto& rec = *rig.rec;
  ASSERT_GE(rec.cycles(), 143u);  // finish() lets a few more run
  ASSERT_LT(rec.cycles(), rec.cap);
  EXPECT_DOUBLE_EQ(rec.stiff(0, 0), 0.5);  // initial value applied at once
  const double max_step = kPeriod / o.stiffness_ramp_s;
  std::size_t ramp_down = 0;
  for (std::size_t c = 1; c < rec.cycles(); ++c)
    for (std::size_t j = 0; j < n; ++j) {
      const double d = rec.stiff(c, j) - rec.stiff(c - 1, j);
      ASSERT_LE(std::fabs(d), max_step + 1e-12) << "joint " << j << " cycle " << c;
      if (j == 1 && d < 0) ++ramp_down;
    }
  EXPECT_EQ(ramp_down, 25u);  // 0.5 -> 0 at 2/s
}

TEST(IdealLoop, ALimpJointStaysWhereItIsAndDoesNotJumpWhenStiffenedAgain) {
  Rig rig("nao-rc", "ideal");
  const int hy = rig.joint("HeadYaw");
  rig.loop->set_stiffness(hy, 0.0);
  wait_for(*rig.loop, [&](const Snapshot& x) { return x.stiffness[hy] == 0.0; });
  rig.loop->set_target(only(rig.robot.size(), {{hy, 1.0}}));
  rig.loop->wait_cycles(100);
  Snapshot s = rig.loop->snapshot();
  EXPECT_DOUBLE_EQ(s.position[hy], 0.0);  // no servo, no gravity
  EXPECT_DOUBLE_EQ(s.target[hy], 0.0);    // the target follows the limp joint
  rig.loop->set_stiffness(hy, 1.0);
  s = wait_for(*rig.loop, [&](const Snapshot& x) { return x.stiffness[hy] == 1.0; });
  EXPECT_DOUBLE_EQ(s.position[hy], 0.0);
}

TEST(IdealLoop, PlanEndsAreRecorded) {
  Rig rig("nao-rc", "ideal", Rig::fast(), /*lockstep=*/true);
  const std::size_t n = rig.robot.size();
  const int hy = rig.joint("HeadYaw");
  const auto a = rig.loop->go_to(only(n, {{hy, 0.2}}), 0.2);
  rig.run(30);
  const auto b = rig.loop->go_to(only(n, {{hy, 0.5}}), 1.0);
  rig.run(10);
  const auto c = rig.loop->go_to(only(n, {{hy, 0.0}}), 1.0);
  rig.run(10);
  const auto stop = rig.loop->hold();
  rig.run(1);
  const auto d = rig.loop->go_to(only(n, {{hy, 0.3}}), 1.0);  // replaced before it started
  const auto e = rig.loop->go_to(only(n, {{hy, 0.4}}), 1.0);
  rig.run(1);
  Snapshot s = rig.loop->snapshot();
  ASSERT_EQ(s.end_count, 4u);
  const PlanEndRecord expected[] = {
      {a, PlanEnd::completed}, {b, PlanEnd::preempted}, {c, PlanEnd::stopped}, {d, PlanEnd::preempted}};
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(s.ends[i].plan_id, expected[i].plan_id) << i;
    EXPECT_EQ(s.ends[i].how, expected[i].how) << i;
  }
  EXPECT_EQ(s.plan_id, e);
  EXPECT_NE(stop, 0u);
  // a short motion that completes, many times over: the ring keeps the newest
  std::uint64_t last = 0;
  for (int k = 0; k < 20; ++k) {
    last = rig.loop->go_to(only(n, {{hy, 0.01 * k}}), 0.02);
    rig.run(10);
  }
  s = rig.loop->snapshot();
  EXPECT_EQ(s.end_count, 25u);  // e was preempted by the first of them
  EXPECT_EQ(s.ends[(s.end_count - 1) % s.ends.size()].plan_id, last);
  EXPECT_EQ(s.ends[(s.end_count - 1) % s.ends.size()].how, PlanEnd::completed);
}

TEST(IdealLoop, RunMotionFromAnIndexWithATimeScale) {
  Rig rig("nao-rc", "ideal", Rig::fast(), /*lockstep=*/true);
  const std::size_t n = rig.robot.size();
  const int hy = rig.joint("HeadYaw");
  Motion m;
  for (double v : {0.2, 0.4, 0.6}) {
    Pose p;
    p.time = 0.5;
    p.values = only(n, {{hy, v}});
    m.poses.push_back(p);
  }
  double planned = 0;
  const auto whole = rig.loop->run_motion(m, 1.0, 0, &planned);
  EXPECT_NEAR(planned, 1.5, 1e-12);
  rig.run(1);
  EXPECT_EQ(rig.loop->snapshot().pose_index, 0);
  rig.run(148);
  EXPECT_TRUE(rig.loop->snapshot().moving);
  rig.run(2);
  Snapshot s = rig.loop->snapshot();
  EXPECT_FALSE(s.moving);
  EXPECT_TRUE(ended(s, whole));
  EXPECT_DOUBLE_EQ(s.target[hy], 0.6);

  // poses 1 and 2 only, twice as slow: 2 x 0.5 s x 2
  const auto part = rig.loop->run_motion(m, 2.0, 1, &planned);
  EXPECT_NEAR(planned, 2.0, 1e-12);
  rig.run(1);
  s = rig.loop->snapshot();
  EXPECT_EQ(s.plan_id, part);
  EXPECT_EQ(s.pose_index, 1);
  EXPECT_NEAR(s.duration, 2.0, 1e-12);
  EXPECT_NEAR(s.target[hy], 0.6 - 0.2 * kPeriod / 1.0, 1e-12);  // from 0.6 towards pose 1 (0.4)
  rig.run(100);
  s = rig.loop->snapshot();
  EXPECT_EQ(s.pose_index, 2);
  EXPECT_NEAR(s.elapsed, 1.01, 1e-9);
  rig.run(98);
  EXPECT_TRUE(rig.loop->snapshot().moving);
  rig.run(2);
  s = rig.loop->snapshot();
  EXPECT_FALSE(s.moving);
  EXPECT_TRUE(ended(s, part));
  EXPECT_DOUBLE_EQ(s.target[hy], 0.6);

  // from beyond the end: nothing to play, it completes at once
  const auto none = rig.loop->run_motion(m, 1.0, 3, &planned);
  EXPECT_EQ(planned, 0.0);
  rig.run(1);
  EXPECT_TRUE(ended(rig.loop->snapshot(), none));
}

TEST(IdealLoop, ButtonPressesAreCounted) {
  Rig rig("nao-rc", "ideal", Rig::fast(), /*lockstep=*/true);
  rig.loop->press_button("chest");
  rig.run(3);
  Snapshot s = rig.loop->snapshot();
  EXPECT_EQ(s.button_count, 1u);
  EXPECT_EQ(s.last_button, "chest");
  rig.loop->press_button("lfoot");
  rig.loop->press_button(std::string(100, 'x'));
  rig.run(4);
  s = rig.loop->snapshot();
  EXPECT_EQ(s.button_count, 3u);
  EXPECT_EQ(s.last_button, std::string(63, 'x'));  // long names are cut
}

// paced by the wall clock: 100 Hz at 4x real time runs (at most) 400 cycles per second
TEST(IdealLoop, PacedByTheWallClock) {
  LoopOptions o;
  o.time_factor = 4.0;
  Rig rig("nao-rc", "ideal", o);
  rig.loop->wait_cycles(1);  // (the thread's start is not timed)
  const auto t0 = std::chrono::steady_clock::now();
  const Snapshot s0 = rig.loop->snapshot();
  // 200 cycles (0.5 s when paced): a loop that ignored the pace runs them in a few ms. The test's
  // own thread waking late does not lower the rate: the loop goes on cycling meanwhile
  rig.loop->wait_cycles(200);
  const Snapshot s = rig.loop->snapshot();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_GE(s.cycle - s0.cycle, 200u) << "the loop stopped (wait_cycles returns early then)";
  const double rate = static_cast<double>(s.cycle - s0.cycle) / wall;
  const std::uint64_t late = s.overruns - s0.overruns;
  std::printf("paced 100 Hz x4: %.1f cycles/s, %llu overruns in %llu cycles\n", rate,
              static_cast<unsigned long long>(late), static_cast<unsigned long long>(s.cycle - s0.cycle));
  // never faster than paced; slower only when the machine kept the loop from running, and then
  // the cycles that started late are counted
  EXPECT_LT(rate, 440.0);
  if (late == 0) EXPECT_GT(rate, 300.0) << "slower than paced, and no cycle counted late";
}

// (the cost of a cycle is a benchmark's figure, not a test's: bench_motion measures the loop's cycle
// idle and with a 10,000-pose motion, docs/benchmarks.md)

// a backend that fails after a while
class FailingHardware final : public RobotHardware {
 public:
  std::string name() const override { return "failing"; }
  ReturnType on_configure(const RobotDescription& r, const HardwareInfo*, std::string*) override {
    n_ = r.size();
    return ReturnType::ok;
  }
  ReturnType on_activate(std::string*) override { return ReturnType::ok; }
  ReturnType on_deactivate() override { return ReturnType::ok; }
  ReturnType on_error() override {
    errors_.fetch_add(1);
    return ReturnType::ok;
  }
  const std::vector<std::string>& sensor_names() const override { return names_; }
  ReturnType read(double, double, HardwareState& s) override {
    for (auto& q : s.position) q = 0;
    return ++reads_ > 20 ? ReturnType::error : ReturnType::ok;
  }
  ReturnType write(double, double, const HardwareCommand&) override { return ReturnType::ok; }
  std::atomic<int>& errors() { return errors_; }

 private:
  std::size_t n_ = 0;
  int reads_ = 0;
  std::atomic<int> errors_{0};
  std::vector<std::string> names_;
};

TEST(IdealLoop, AFailingBackendIsReportedAndWaitingEnds) {
  auto hw = std::make_unique<FailingHardware>();
  auto* raw = hw.get();
  ControlLoop loop(bundled_robot("nao-rc"), std::move(hw), Rig::fast());
  std::string error;
  ASSERT_TRUE(loop.start(&error)) << error;
  loop.wait_cycles(1000000);  // returns when the loop ends
  const Snapshot s = loop.snapshot();
  EXPECT_TRUE(s.hardware_failed);
  EXPECT_EQ(s.cycle, 19u);  // reads 2..20 succeeded (the first is start()'s)
  EXPECT_EQ(raw->errors().load(), 1);
  loop.stop();
}

TEST(IdealLoop, BadOptionsAreRefused) {
  LoopOptions o;
  o.rate_hz = 0;
  std::string error;
  ControlLoop loop(bundled_robot("nao-rc"), make_hardware("ideal", &error), o);
  EXPECT_FALSE(loop.start(&error));
  EXPECT_NE(error.find("rate_hz"), std::string::npos);
}

}  // namespace
}  // namespace kme::server::test
