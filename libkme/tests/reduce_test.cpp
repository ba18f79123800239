// Samples to linear keyframes (a recording, a pypot move): within the tolerance, few keyframes.
#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "kme/formats/motion_file.hpp"
#include "kme/interpolation/reduce.hpp"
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
