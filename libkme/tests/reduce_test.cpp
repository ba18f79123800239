// Samples to linear keyframes (a recording, a pypot move): within the tolerance, few keyframes.
#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "kme/formats/motion_file.hpp"
#include "kme/interpolation/reduce.hpp"
#include "kme/interpolation/trajectory.hpp"
#include "kme/testing/fixtures.hpp"

namespace kme {
namespace {

using ::testing::HasSubstr;

// the linear replay of a motion of complete poses at time t, joint j (from its first pose)
double replay(const Motion& m, double t, std::size_t j) {
  double t0 = m.poses.front().time;
  if (t <= t0) return *m.poses.front().values[j];
  for (std::size_t p = 1; p < m.poses.size(); ++p) {
    const double t1 = t0 + m.poses[p].time;
    if (t <= t1) {
      const double a = *m.poses[p - 1].values[j], b = *m.poses[p].values[j];
      return a + (t - t0) / (t1 - t0) * (b - a);
    }
    t0 = t1;
  }
  return *m.poses.back().values[j];
}

TEST(Reduce, AStraightLineIsTwoKeyframesAndACornerIsKept) {
  JointSamples s;
  for (int i = 0; i <= 100; ++i) {
    s.times.push_back(0.01 * i);
    s.rows.push_back({0.5 * 0.01 * i, i <= 50 ? 0.01 * i : 1.0 - 0.01 * i});
  }
  auto r = reduce_to_keyframes(s, {"a", "b"}, 1e-6);
  ASSERT_EQ(r.motion.poses.size(), 3u);  // the start, the corner of b, the end
  EXPECT_NEAR(r.motion.poses[1].time, 0.5, 1e-12);
  EXPECT_NEAR(r.largest_error, 0.0, 1e-9);
  EXPECT_EQ(r.samples, 101u);
}

TEST(Reduce, EverySampleIsWithinTheToleranceOfTheReplay) {
  JointSamples s;
  for (int i = 0; i < 500; ++i) {
    const double t = 0.02 * i;
    s.times.push_back(t);
    s.rows.push_back({std::sin(t), 0.3 * std::cos(3 * t), std::sin(0.5 * t) * std::sin(7 * t)});
  }
  for (double tol : {0.1, 0.01, 0.001}) {
    auto r = reduce_to_keyframes(s, {"a", "b", "c"}, tol);
    EXPECT_LE(r.largest_error, tol);
    EXPECT_LT(r.motion.poses.size(), s.times.size());
    for (std::size_t i = 0; i < s.times.size(); ++i)
      for (std::size_t j = 0; j < 3; ++j) EXPECT_LE(std::abs(replay(r.motion, s.times[i], j) - s.rows[i][j]), tol + 1e-12);
  }
  // a finer tolerance keeps more
  EXPECT_LT(reduce_to_keyframes(s, {"a", "b", "c"}, 0.1).motion.poses.size(),
            reduce_to_keyframes(s, {"a", "b", "c"}, 0.001).motion.poses.size());
}

TEST(Reduce, AJointNeverRecordedIsUnsetAndGapsHold) {
  JointSamples s;
  const double nan = std::nan("");
  s.times = {0, 1, 2};
  s.rows = {{0.0, nan}, {nan, nan}, {1.0, nan}};
  auto r = reduce_to_keyframes(s, {"a", "b"}, 0.01);
  ASSERT_FALSE(r.motion.poses.empty());
  for (const auto& p : r.motion.poses) EXPECT_FALSE(p.values[1]);
  EXPECT_DOUBLE_EQ(*r.motion.poses.back().values[0], 1.0);
}

// limits that never stretch a segment: the replay is the motion's own timing
JointLimits free_limits(std::size_t n) {
  JointLimits l;
  l.min.assign(n, -10);
  l.max.assign(n, 10);
  l.vmax.assign(n, 1e6);
  l.amax.assign(n, 1e9);
  l.rest.assign(n, 0);
  l.follows.assign(n, -1);
  l.follow_sign.assign(n, 1);
  return l;
}

TEST(Reduce, ASmoothMovementTakesFewerSplineKeyframesWithinTheToleranceAsPlayed) {
  // an arm waved by hand: two joints, 10 s at 100 Hz
  JointSamples s;
  for (int i = 0; i < 1000; ++i) {
    const double t = 0.01 * i;
    s.times.push_back(t);
    s.rows.push_back({0.6 + 0.6 * std::sin(2 * M_PI * 0.5 * t), -0.8 + 0.5 * std::sin(2 * M_PI * 0.8 * t + 0.3)});
  }
  const std::vector<std::string> names{"a", "b"};
  for (double tol : {0.005, 0.01, 0.02}) {
    const auto linear = reduce_to_keyframes(s, names, tol);
    const auto smooth = reduce_to_keyframes(s, names, tol, ReduceOptions{});
    EXPECT_EQ(linear.kind, Interpolation::linear);
    ASSERT_EQ(smooth.kind, Interpolation::spline) << tol;
    EXPECT_LT(smooth.motion.poses.size() * 3, linear.motion.poses.size() * 2) << tol << ": " << smooth.motion.poses.size() << " vs " << linear.motion.poses.size();  // a third fewer at least
    EXPECT_LE(smooth.largest_error, tol);
    EXPECT_EQ(smooth.motion.poses.front().interpolation, Interpolation::linear);
    for (std::size_t p = 1; p < smooth.motion.poses.size(); ++p)
      EXPECT_EQ(smooth.motion.poses[p].interpolation, Interpolation::spline);
    // played by KME's one trajectory model, from the first pose: every sample within the tolerance
    std::vector<double> start{*smooth.motion.poses.front().values[0], *smooth.motion.poses.front().values[1]};
    const Trajectory traj = resolve(smooth.motion, free_limits(2), {.start = &start});
    const double offset = traj.segment(0).end();  // the ease-in to pose 1
    double worst = 0;
    std::vector<double> v(2);
    for (std::size_t i = 0; i < s.times.size(); ++i) {
      traj.value(offset + s.times[i], v);
      for (std::size_t j = 0; j < 2; ++j) worst = std::max(worst, std::abs(v[j] - s.rows[i][j]));
    }
    EXPECT_LE(worst, tol + 1e-9) << tol;
  }
}

TEST(Reduce, ACornerStaysLinearWhenTheSplineNeedsMore) {
  // a zigzag: linear needs its corners only, a spline would need more
  JointSamples s;
  for (int i = 0; i <= 400; ++i) {
    const double t = 0.01 * i, u = std::fmod(t, 1.0);
    s.times.push_back(t);
    s.rows.push_back({u < 0.5 ? u : 1.0 - u});
  }
  const auto r = reduce_to_keyframes(s, {"a"}, 0.001, ReduceOptions{});
  EXPECT_EQ(r.kind, Interpolation::linear);
  EXPECT_EQ(r.motion.poses.size(), 9u);
  EXPECT_LE(r.largest_error, 0.001);
}

TEST(PypotMove, AMoveIsReducedToKeyframesAndSaysSo) {
  auto r = read_motion_file(kme::testing::fixture("foreign/head-nod.move"), nullptr);
  ASSERT_TRUE(r.motion) << r.diagnostics.to_string();
  EXPECT_FALSE(r.diagnostics.has_errors()) << r.diagnostics.to_string();
  EXPECT_THAT(r.motion->joints, ::testing::ElementsAre("head_y", "head_z"));  // no bundled robot: their names
  // a turn, a nod that starts before the turn ends, then a 0.2-degree wobble under the tolerance:
  // 5 keyframes (start, the nod starts, the turn ends, the nod ends, end) from 10 samples
  ASSERT_EQ(r.motion->poses.size(), 5u);
  EXPECT_NEAR(r.motion->poses[1].time, 0.3, 1e-12);
  EXPECT_NEAR(*r.motion->poses[2].values[1], 20.0 * M_PI / 180, 1e-12);
  EXPECT_NEAR(r.motion->duration(), 0.8, 1e-12);
  EXPECT_THAT(r.diagnostics.to_string(), HasSubstr("10 samples reduced to 5 linear keyframes within 0.01 rad"));
  MotionReadOptions fine;
  fine.tolerance = 1e-4;
  auto all = read_motion_file(kme::testing::fixture("foreign/head-nod.move"), nullptr, std::nullopt, fine);
  ASSERT_TRUE(all.motion);
  EXPECT_EQ(all.motion->poses.size(), 6u);  // the wobble kept too
  auto broken = read_motion_text("{\"positions\": 3}", MotionFormat("pypot"), "x.move", nullptr);
  EXPECT_THAT(broken.diagnostics.first_error(), HasSubstr("no \"positions\" object"));
  auto not_json = read_motion_text("{\"positions\": {", MotionFormat("pypot"), "x.move", nullptr);
  EXPECT_THAT(not_json.diagnostics.first_error(), HasSubstr("not valid JSON"));
}

}  // namespace
}  // namespace kme
