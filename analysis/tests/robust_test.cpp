// Robustness trials on the simulated Nao: the same seed gives the same report whatever the number
// of threads; a gentle motion survives small perturbations; a motion that falls fails every trial.
#include <gtest/gtest.h>

#include "fixture.hpp"
#include "kme/analysis/robust.hpp"

namespace kme::analysis {
namespace {

using test::bundled;
using test::load_or_fail;
using test::motion_of;
using test::pose_with;

struct NaoTrials : ::testing::Test {
  RobotDescription robot = bundled("nao-academics");
  body::BodyModelPtr body = load_or_fail(robot);
  Motion wave() const {
    return motion_of(robot, {{0.5, robot.rest_pose()},
                             {0.6, pose_with(robot, {{"RShoulderPitch", -0.5}, {"RShoulderRoll", -0.5}})},
                             {0.6, robot.rest_pose()}});
  }
  Motion bow() const {
    const auto bowed = pose_with(robot, {{"LHipPitch", -1.5}, {"RHipPitch", -1.5}, {"LKneePitch", 0},
                                         {"RKneePitch", 0}, {"LAnklePitch", -0.6}, {"RAnklePitch", -0.6}});
    return motion_of(robot, {{0.5, robot.rest_pose()}, {0.3, bowed}, {1.5, bowed}});
  }
  RobustOptions options(int trials, int jobs) const {
    RobustOptions o;
    o.trials = trials;
    o.seed = 42;
    o.jobs = jobs;
    o.check.settle = 0.3;
    return o;
  }
};

TEST_F(NaoTrials, DrawsDependOnSeedAndTrialOnly) {
  const RobustRanges g;
  TrialParameters a, b, c;
  const SimPerturbation p = draw_perturbation(*body, g, 100, 42, 3, &a);
  const SimPerturbation q = draw_perturbation(*body, g, 100, 42, 3, &b);
  const SimPerturbation other = draw_perturbation(*body, g, 100, 42, 4, &c);
  EXPECT_EQ(p.body_mass, q.body_mass);
  EXPECT_EQ(p.servo_strength, q.servo_strength);
  EXPECT_EQ(p.start_offset, q.start_offset);
  EXPECT_EQ(p.noise_seed, q.noise_seed);
  EXPECT_NE(p.body_mass, other.body_mass);
  EXPECT_EQ(trial_parameter_values(a), trial_parameter_values(b));
  // within the ranges
  for (std::size_t i = 1; i < p.body_mass.size(); ++i) {
    EXPECT_GE(p.body_mass[i], 1 - g.mass);
    EXPECT_LE(p.body_mass[i], 1 + g.mass);
  }
  for (double s : p.servo_strength) EXPECT_NEAR(s, 1.0, g.strength);
  for (double d : p.start_offset) EXPECT_LE(std::fabs(d), g.jitter);
  EXPECT_NEAR(p.friction, 1.0, g.friction);
  EXPECT_GE(p.latency_cycles, 0);
  EXPECT_LE(p.latency_cycles, 2);  // 0..20 ms at 100 Hz
  EXPECT_NEAR(a.mass, 1.0, g.mass);
}

TEST_F(NaoTrials, SameSeedSameReportWithOneOrTwoThreads) {
  const RobustReport one = run_trials(wave(), body, options(4, 1));
  const RobustReport two = run_trials(wave(), body, options(4, 2));
  ASSERT_TRUE(one.error.empty()) << one.error;
  EXPECT_EQ(one.jobs, 1);
  EXPECT_EQ(two.jobs, 2);
  ASSERT_EQ(one.results.size(), 4u);
  ASSERT_EQ(two.results.size(), 4u);
  EXPECT_EQ(one.successes, two.successes);
  for (std::size_t i = 0; i < 4; ++i) {
    const TrialResult &a = one.results[i], &b = two.results[i];
    EXPECT_EQ(a.trial, static_cast<int>(i));
    EXPECT_EQ(a.success, b.success);
    EXPECT_EQ(a.fell, b.fell);
    EXPECT_EQ(a.end_error, b.end_error) << "trial " << i;  // bit for bit
    EXPECT_EQ(trial_parameter_values(a.parameters), trial_parameter_values(b.parameters));
  }
  // and the trials differ from each other
  EXPECT_NE(one.results[0].end_error, one.results[1].end_error);
}

TEST_F(NaoTrials, AGentleWaveSurvivesSmallPerturbations) {
  RobustOptions o = options(6, 2);
  RobustRanges& g = o.ranges;
  g.mass = 0.05, g.com = 0.02, g.friction = 0.1, g.strength = 0.05, g.damping = 0.1;
  g.latency = 0.01, g.jitter = 0.01;
  const RobustReport r = run_trials(wave(), body, o);
  ASSERT_TRUE(r.error.empty()) << r.error;
  EXPECT_EQ(r.trials, 6);
  EXPECT_EQ(r.successes, 6);
  EXPECT_DOUBLE_EQ(r.success_rate, 1.0);
  EXPECT_TRUE(r.failure_poses.empty());
  for (const auto& e : r.parameters) EXPECT_EQ(e.worst_failure_rate, 0.0) << e.name;
}

TEST_F(NaoTrials, AFallingBowFailsWhereItFalls) {
  const RobustReport r = run_trials(bow(), body, options(3, 2));
  ASSERT_TRUE(r.error.empty()) << r.error;
  EXPECT_EQ(r.successes, 0);
  EXPECT_DOUBLE_EQ(r.success_rate, 0.0);
  ASSERT_FALSE(r.failure_poses.empty());
  EXPECT_EQ(r.failure_poses.front().kind, "fall");
  int fell = 0;
  for (const auto& f : r.failure_poses) fell += f.kind == "fall" ? f.count : 0;
  EXPECT_EQ(fell, 3);
  for (const auto& t : r.results) {
    EXPECT_TRUE(t.fell);
    EXPECT_GT(t.fall_time, 0.5);
  }
}

}  // namespace
}  // namespace kme::analysis
