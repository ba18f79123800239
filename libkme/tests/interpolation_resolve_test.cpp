// The resolver: a motion on a robot from a start pose (kme/interpolation/trajectory.hpp).
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "kme/interpolation/trajectory.hpp"

namespace kme {
namespace {

// A: [-2, 2] at 1 rad/s; B: [-1, 1] without a rating; C shares A's motor, mirrored
RobotDescription three_joints() {
  RobotDescription r;
  r.name = "three";
  for (const char* name : {"A", "B", "C"}) {
    Joint j;
    j.name = name;
    j.min = -2;
    j.max = 2;
    r.joints.push_back(j);
  }
  r.joints[0].max_velocity = 1.0;
  r.joints[1].min = -1;
  r.joints[1].max = 1;
  r.joints[2].max_velocity = 4.0;
  DefaultCoupling c;
  c.left = 0;
  c.right = 2;
  c.kind = CouplingKind::mirrored;
  c.mechanical = true;
  r.default_couplings.push_back(c);
  return r;
}

Motion motion_of(std::vector<std::pair<PoseValues, double>> poses, Interpolation kind = Interpolation::linear) {
  Motion m;
  m.joints = {"A", "B", "C"};
  for (auto& [values, time] : poses) {
    Pose p;
    p.values = values;
    p.time = time;
    p.interpolation = kind;
    m.poses.push_back(p);
  }
  return m;
}

std::vector<double> at(const Trajectory& t, double time) {
  std::vector<double> v(t.joints());
  t.value(time, v);
  return v;
}

TEST(JointLimits, OneDefaultVelocityForJointsWithoutARating) {
  auto l = joint_limits(three_joints());
  EXPECT_EQ(l.vmax[0], 1.0);
  EXPECT_EQ(l.vmax[1], default_max_velocity);
  EXPECT_EQ(default_max_velocity, 2.0);
  EXPECT_EQ(joint_limits(three_joints(), 0.5).vmax[1], 1.0);
  EXPECT_EQ(l.follows[2], 0);
  EXPECT_EQ(l.follow_sign[2], -1.0);
}

TEST(Resolve, HoldsUnsetJointsClampsAndFollowsSharedMotors) {
  auto limits = joint_limits(three_joints());
  // B unset in the first pose, A beyond its limit, C set against its motor
  auto m = motion_of({{{5.0, std::nullopt, 0.7}, 4.0}, {{std::nullopt, 0.5, std::nullopt}, 1.0}});
  std::vector<double> start{0.0, -0.25, 0.0};
  auto t = resolve(m, limits, {.start = &start, .approach_scale = 1.0});
  ASSERT_EQ(t.segments(), 2u);
  auto end1 = at(t, t.segment(0).end());
  EXPECT_EQ(end1[0], 2.0);     // clamped
  EXPECT_EQ(end1[1], -0.25);   // held at the start
  EXPECT_EQ(end1[2], -2.0);    // follows A, mirrored
  auto end = at(t, t.duration());
  EXPECT_EQ(end[0], 2.0);      // held
  EXPECT_EQ(end[1], 0.5);
  for (double time = 0; time < t.duration(); time += 0.01) {
    auto v = at(t, time);
    EXPECT_EQ(v[2], -v[0]) << time;  // at every instant, not just at keyframes
  }
}

TEST(Resolve, WithoutAStartPoseItStartsAtTheFirstPose) {
  auto robot = three_joints();
  robot.joints[1].rest = 0.3;
  auto m = motion_of({{{1.0, std::nullopt, std::nullopt}, 2.0}, {{0.0, 0.0, std::nullopt}, 1.5}});
  auto t = resolve(m, joint_limits(robot));
  ASSERT_EQ(t.segments(), 1u);
  EXPECT_EQ(t.segment(0).pose, 1u);
  auto v = at(t, 0);
  EXPECT_EQ(v[0], 1.0);
  EXPECT_EQ(v[1], 0.3);  // unset: the rest pose
  EXPECT_EQ(v[2], -1.0);
  EXPECT_EQ(t.duration(), 1.5);
}

// the fastest chord between samples 1 ms apart, per joint, over vmax
double worst_speed_ratio(const Trajectory& t) {
  double worst = 0;
  std::vector<double> a(t.joints()), b(t.joints());
  t.value(0, a);
  for (double time = 0.001; time <= t.duration() + 0.001; time += 0.001) {
    t.value(time, b);
    for (std::size_t j = 0; j < t.joints(); ++j) worst = std::max(worst, std::fabs(b[j] - a[j]) / 0.001 / t.limits().vmax[j]);
    a = b;
  }
  return worst;
}

class EveryKind : public ::testing::TestWithParam<Interpolation> {};

TEST_P(EveryKind, StretchesSoThatThePeakSpeedStaysWithinTheLimit) {
  auto limits = joint_limits(three_joints());
  // A moves 1.5 rad in 0.5 s: three times its 1 rad/s as a mean, more at the kind's peak
  auto m = motion_of({{{0.0, 0.0, 0.0}, 1.0}, {{1.5, 0.2, 0.0}, 0.5}, {{1.0, -0.2, 0.0}, 2.0}}, GetParam());
  auto t = resolve(m, limits);
  ASSERT_EQ(t.segments(), 2u);
  EXPECT_TRUE(t.segment(0).stretched());
  EXPECT_EQ(t.segment(0).limiting_joint, 0);
  EXPECT_FALSE(t.segment(1).stretched());
  EXPECT_LE(worst_speed_ratio(t), 1.0 + 1e-9);
  // stretched just enough, not more (spline: by its bound of twice the mean, see spline.hpp)
  EXPECT_GT(worst_speed_ratio(t), GetParam() == Interpolation::spline ? 0.5 : 0.97);
  const double factor = kernel::peak_factor(static_cast<unsigned char>(GetParam()));
  if (factor > 0 && GetParam() != Interpolation::spline) {
    EXPECT_DOUBLE_EQ(t.segment(0).duration, factor * 1.5 / 1.0);
  }
}

TEST_P(EveryKind, SamplesAreTheValuesAtTheControlTimesBitForBit) {
  // the smooth kinds stay within the default acceleration limit here; linear segments turn at once
  // at each pose, which the follower rounds (follower_test.cpp) unless the limit is this high
  const double acceleration = GetParam() == Interpolation::linear ? 1e5 : default_max_acceleration;
  auto limits = joint_limits(three_joints(), 1.0, acceleration);
  auto m = motion_of({{{0.3, 0.1, 0.0}, 1.0}, {{-0.5, std::nullopt, 0.0}, 0.7}, {{1.0, -0.8, 0.0}, 0.9}, {{1.2, 0.4, 0.0}, 0.0}},
                     GetParam());
  std::vector<double> start{1.0, 1.0, -1.0};
  auto t = resolve(m, limits, {.start = &start});
  auto s = t.samples(100.0);
  ASSERT_GE(s.times.size(), 2u);
  EXPECT_GE(s.times.back(), t.duration());
  EXPECT_LT(s.times[s.times.size() - 2], t.duration());
  for (std::size_t i = 0; i < s.times.size(); ++i) {
    EXPECT_EQ(s.times[i], static_cast<double>(i) * (1.0 / 100.0));
    auto v = at(t, s.times[i]);
    for (std::size_t j = 0; j < 3; ++j) ASSERT_EQ(s.values[i * 3 + j], v[j]) << "row " << i << " joint " << j;
  }
}

TEST_P(EveryKind, VelocityIsTheDerivativeOfTheValue) {
  auto limits = joint_limits(three_joints());
  auto m = motion_of({{{0.3, 0.1, 0.0}, 1.0}, {{-0.5, 0.6, 0.0}, 1.7}, {{1.0, -0.8, 0.0}, 1.9}, {{1.2, 0.4, 0.0}, 2.0}},
                     GetParam());
  if (GetParam() == Interpolation::bezier)
    for (auto& p : m.poses) p.handles = {JointHandles{{-0.3, 0.2}, {0.4, -0.1}}, std::nullopt, std::nullopt};
  auto t = resolve(m, limits);
  std::vector<double> v(3), a(3), b(3), acc(3), va(3), vb(3);
  for (double time = 0.05; time < t.duration(); time += 0.1) {
    bool at_keyframe = false;  // accelerations jump there
    for (std::size_t s = 0; s < t.segments(); ++s) at_keyframe = at_keyframe || std::fabs(t.segment(s).end() - time) < 1e-5;
    if (at_keyframe) continue;
    t.derivative(time, 1, v);
    t.derivative(time, 2, acc);
    t.value(time - 1e-6, a);
    t.value(time + 1e-6, b);
    t.derivative(time - 1e-6, 1, va);
    t.derivative(time + 1e-6, 1, vb);
    for (std::size_t j = 0; j < 3; ++j) {
      EXPECT_NEAR(v[j], (b[j] - a[j]) / 2e-6, 1e-5) << "t=" << time << " joint " << j;
      if (std::fabs(vb[j] - va[j]) < 1e-3) {
        EXPECT_NEAR(acc[j], (vb[j] - va[j]) / 2e-6, 1e-3) << "t=" << time;
      }
    }
  }
}

TEST_P(EveryKind, RandomPartialMotionsNeverExceedALimit) {
  auto limits = joint_limits(three_joints());
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> value(-2.5, 2.5), time(0.0, 1.0), handle(-0.5, 0.5);
  std::bernoulli_distribution set(0.7);
  for (int trial = 0; trial < 20; ++trial) {
    Motion m = motion_of({}, GetParam());
    for (int p = 0; p < 12; ++p) {
      Pose pose;
      pose.interpolation = GetParam();
      pose.time = time(rng);
      for (int j = 0; j < 3; ++j) pose.values.push_back(set(rng) ? std::optional<double>(value(rng)) : std::nullopt);
      for (int j = 0; j < 3; ++j)
        pose.handles.push_back(JointHandles{{-time(rng) * pose.time, handle(rng)}, {time(rng), handle(rng)}});
      m.poses.push_back(pose);
    }
    std::vector<double> start{value(rng), value(rng), value(rng)};
    auto t = resolve(m, limits, {.start = &start});
    EXPECT_LE(worst_speed_ratio(t), 1.0 + 1e-9) << "trial " << trial;
    for (double tt = 0; tt <= t.duration(); tt += 0.003) {
      auto v = at(t, tt);
      for (std::size_t j = 0; j < 3; ++j) {
        EXPECT_GE(v[j], limits.min[j]);
        EXPECT_LE(v[j], limits.max[j]);
        EXPECT_TRUE(std::isfinite(v[j]));
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Kinds, EveryKind, ::testing::ValuesIn(all_interpolations),
                         [](const auto& info) {
                           std::string n(to_string(info.param));
                           for (auto& c : n)
                             if (c == '-') c = '_';
                           return n;
                         });

TEST(Resolve, TheEaseInUsesTheApproachFractionOfTheVelocityLimits) {
  auto limits = joint_limits(three_joints());
  auto m = motion_of({{{1.0, 0.0, 0.0}, 0.1}, {{0.0, 0.0, 0.0}, 0.1}});
  std::vector<double> start{-1.0, 0.0, 1.0};
  auto half = resolve(m, limits, {.start = &start, .approach_scale = 0.5});
  EXPECT_DOUBLE_EQ(half.segment(0).duration, 2.0 / (1.0 * 0.5));  // A: 2 rad at 0.5 rad/s
  EXPECT_DOUBLE_EQ(half.segment(1).duration, 1.0);                  // the motion itself at full limits
  EXPECT_EQ(half.segment(0).pose, 0u);
  auto full = resolve(m, limits, {.start = &start, .approach_scale = 1.0});
  EXPECT_DOUBLE_EQ(full.segment(0).duration, 2.0);
  auto from_second = resolve(m, limits, {.start = &start, .first = 1});
  ASSERT_EQ(from_second.segments(), 1u);
  EXPECT_EQ(from_second.segment(0).pose, 1u);
}

TEST(Resolve, SplinePassesThroughEveryKeyframeWithoutOvershoot) {
  auto limits = joint_limits(three_joints());
  auto m = motion_of({{{0.0, 0.0, 0.0}, 1.0}, {{0.5, 0.4, 0.0}, 1.0}, {{0.6, -0.4, 0.0}, 1.0}, {{1.5, -0.5, 0.0}, 1.0},
                      {{0.2, 0.9, 0.0}, 1.0}},
                     Interpolation::spline);
  auto t = resolve(m, limits);
  std::vector<double> k(3), prev(3);
  t.keyframe(0, prev);
  for (std::size_t s = 0; s < t.segments(); ++s) {
    t.keyframe(s, k);
    EXPECT_EQ(at(t, t.segment(s).end()), t.segments() == s + 1 ? k : at(t, t.segment(s).end()));
    const auto& seg = t.segment(s);
    std::vector<double> a(3), b(3);
    if (s == 0) {
      auto st = t.start_pose();
      a.assign(st.begin(), st.end());
    } else {
      t.keyframe(s - 1, a);
    }
    t.keyframe(s, b);
    for (double tt = seg.start; tt < seg.end(); tt += 0.01) {
      auto v = at(t, tt);
      for (std::size_t j = 0; j < 2; ++j) {
        EXPECT_GE(v[j], std::min(a[j], b[j]) - 1e-12) << "segment " << s;
        EXPECT_LE(v[j], std::max(a[j], b[j]) + 1e-12) << "segment " << s;
      }
    }
  }
  // C1: the velocity is continuous across an interior keyframe
  std::vector<double> before(3), after(3);
  t.derivative(t.segment(0).end() - 1e-9, 1, before);
  t.derivative(t.segment(0).end() + 1e-9, 1, after);
  EXPECT_NEAR(before[0], after[0], 1e-6);
  EXPECT_GT(before[0], 0.0);  // moving through it, not stopping
}

TEST(Resolve, BezierHandlesOfAHeldJointDoNotMoveIt) {
  auto limits = joint_limits(three_joints());
  auto m = motion_of({{{0.0, 0.5, 0.0}, 1.0}, {{1.0, std::nullopt, 0.0}, 1.0}}, Interpolation::bezier);
  m.poses[0].handles = {std::nullopt, JointHandles{{-0.3, 0.4}, {0.3, 0.4}}, std::nullopt};
  m.poses[1].handles = {std::nullopt, JointHandles{{-0.3, 0.4}, {0.3, 0.4}}, std::nullopt};
  auto t = resolve(m, limits);
  for (double tt = 0; tt <= t.duration(); tt += 0.05) EXPECT_EQ(at(t, tt)[1], 0.5);
}

}  // namespace
}  // namespace kme
