// The executor plays what libkme resolves, bit for bit: every kind, partial poses, Bezier handles,
// shared motors, limits and the ease-in (.kmx from kme compile), and original .kme files.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "kme/executor.hpp"
#include "kme/formats/motion_file.hpp"
#include "kme/interpolation/executor_file.hpp"
#include "kme/interpolation/trajectory.hpp"
#include "test_util.hpp"

namespace kme {
namespace {

// a random motion for the robot, partial poses and handles included
Motion random_motion(const RobotDescription& robot, Interpolation kind, unsigned seed, std::size_t count) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0), handle(-0.4, 0.4);
  Motion m = test::empty_motion(robot);
  for (std::size_t p = 0; p < count; ++p) {
    Pose pose;
    pose.interpolation = kind;
    pose.time = p % 5 == 4 ? 0.0 : 0.05 + unit(rng);  // a zero time now and then: stretched
    pose.values.resize(robot.size());
    pose.handles.resize(robot.size());
    for (std::size_t j = 0; j < robot.size(); ++j) {
      const auto& joint = robot.joints[j];
      if (unit(rng) < 0.8)  // partial poses; a little beyond the limits sometimes
        pose.values[j] = joint.min - 0.1 + unit(rng) * (joint.max - joint.min + 0.2);
      if (unit(rng) < 0.5)
        pose.handles[j] = JointHandles{{-unit(rng) * 0.6 * pose.time, handle(rng)}, {unit(rng) * 0.6, handle(rng)}};
    }
    m.poses.push_back(pose);
  }
  return m;
}

class Agreement : public ::testing::TestWithParam<Interpolation> {};

TEST_P(Agreement, TheExecutorPlaysTheResolvedTrajectoryBitForBit) {
  const auto robot = test::bundled("nao-rc");
  for (unsigned seed : {1u, 2u, 3u}) {
    const Motion motion = random_motion(robot, GetParam(), seed, 30);
    for (double velocity_scale : {1.0, 0.3}) {
      ExecutorFileOptions file_options;
      file_options.velocity_scale = velocity_scale;
      file_options.approach_scale = 0.4;
      exec::Executor ex(robot.size());
      std::string error;
      ASSERT_TRUE(ex.load_text("m", executor_file_text(motion, robot, file_options), &error)) << error;
      for (double scale : {1.0, 0.7, 2.5}) {
        std::mt19937 rng(seed * 7 + static_cast<unsigned>(scale * 10));
        std::uniform_real_distribution<double> offset(-0.5, 0.5);
        auto start = robot.rest_pose();
        for (auto& v : start) v += offset(rng);
        const auto trajectory = resolve(motion, joint_limits(robot, velocity_scale),
                                        {.start = &start, .time_scale = scale, .approach_scale = 0.4});
        ASSERT_TRUE(ex.start("m", scale, start.data()));
        ASSERT_EQ(ex.duration(), trajectory.duration());
        std::vector<double> a(robot.size()), b(robot.size());
        bool running = true;
        int ticks = 0;
        while (running) {
          running = ex.tick(0.01, a.data());
          trajectory.value(ex.elapsed(), b);
          ASSERT_EQ(a, b) << to_string(GetParam()) << " seed " << seed << " scale " << scale << " t=" << ex.elapsed();
          ASSERT_LT(++ticks, 1000000);
        }
        EXPECT_GE(ex.elapsed(), trajectory.duration());
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Kinds, Agreement, ::testing::ValuesIn(all_interpolations), [](const auto& info) {
  std::string n(to_string(info.param));
  for (auto& c : n)
    if (c == '-') c = '_';
  return n;
});

// an original .kme file has no limits: libkme plays it alike without them
TEST(Agreement, OriginalKmeFilesPlayAsLibkmeWithoutLimits) {
  auto rc = test::bundled("nao-rc");
  JointLimits free;
  const double inf = std::numeric_limits<double>::infinity();
  free.min.assign(rc.size(), -inf);
  free.max.assign(rc.size(), inf);
  free.vmax.assign(rc.size(), inf);
  free.rest = rc.rest_pose();
  for (const auto& name : test::readable_kme_fixtures()) {
    auto motion = *read_motion_file(test::legacy(name), &rc).motion;
    exec::Executor ex(rc.size());
    std::string error;
    ASSERT_TRUE(ex.load_file(name, test::legacy(name), &error)) << error;
    for (double scale : {1.0, 0.8, 1.7}) {
      auto start = rc.rest_pose();
      auto trajectory = resolve(motion, free, {.start = &start, .time_scale = scale, .approach_scale = 1.0});
      ASSERT_TRUE(ex.start(name, scale, start.data()));
      EXPECT_EQ(ex.duration(), trajectory.duration());
      std::vector<double> a(rc.size()), b(rc.size());
      for (bool running = true; running;) {
        running = ex.tick(0.01, a.data());
        trajectory.value(ex.elapsed(), b);
        ASSERT_EQ(a, b) << name << " scale " << scale << " t=" << ex.elapsed();
      }
    }
  }
}

// kme compile carries each pose's stiffness (.kmx version 2); the executor gives, at every tick, the
// stiffness the poses played so far set, the rule kme-server plays (docs/formats.md)
TEST(Agreement, CompiledStiffnessIsWhatThePosesPlayedSoFarSet) {
  auto rc = test::bundled("nao-rc");
  Motion motion = random_motion(rc, Interpolation::cubic, 5, 7);
  ASSERT_GE(motion.poses.size(), 4u);
  motion.poses[1].stiffness.assign(rc.size(), std::nullopt);
  motion.poses[1].stiffness[2] = 0.0;
  motion.poses[3].stiffness.assign(rc.size(), std::nullopt);
  motion.poses[3].stiffness[2] = 0.75;
  motion.poses[3].stiffness[5] = 0.25;
  const auto text = executor_file_text(motion, rc);
  EXPECT_EQ(text.rfind("kmx%2\n", 0), 0u);
  exec::Executor ex(rc.size());
  std::string error;
  ASSERT_TRUE(ex.load_text("m", text, &error, "m.kmx")) << error;
  ASSERT_TRUE(ex.start("m", 1.0, rc.rest_pose().data()));
  std::vector<double> out(rc.size()), s(rc.size());
  for (bool running = true; running;) {
    running = ex.tick(0.01, out.data());
    ASSERT_TRUE(ex.stiffness(s.data()));
    const std::size_t k = std::min(ex.current_pose(), motion.poses.size() - 1);
    std::vector<double> want(rc.size(), std::nan(""));
    for (std::size_t p = 0; p <= k; ++p)
      for (std::size_t j = 0; j < motion.poses[p].stiffness.size(); ++j)
        if (motion.poses[p].stiffness[j]) want[j] = *motion.poses[p].stiffness[j];
    for (std::size_t j = 0; j < rc.size(); ++j)
      ASSERT_TRUE(std::isnan(want[j]) ? std::isnan(s[j]) : s[j] == want[j]) << "pose " << k << " joint " << j;
  }
  // a motion without stiffness stays version 1, which every executor reads
  Motion plain = motion;
  for (auto& p : plain.poses) p.stiffness.clear();
  EXPECT_EQ(executor_file_text(plain, rc).rfind("kmx%1\n", 0), 0u);
}

TEST(Agreement, ExecutorFilesAreCheckedOnLoad) {
  auto rc = test::bundled("nao-rc");
  const auto text = executor_file_text(random_motion(rc, Interpolation::bezier, 5, 3), rc);
  std::string error;
  exec::Executor wrong(rc.size() - 1);
  EXPECT_FALSE(wrong.load_text("m", text, &error, "m.kmx"));
  EXPECT_NE(error.find("m.kmx:"), std::string::npos) << error;
  EXPECT_NE(error.find("joints"), std::string::npos) << error;
  exec::Executor ex(rc.size());
  std::string broken = text;
  broken.replace(broken.find("pose%bezier"), 11, "pose%wobbly");
  EXPECT_FALSE(ex.load_text("m", broken, &error, "m.kmx"));
  EXPECT_NE(error.find("unknown interpolation 'wobbly'"), std::string::npos) << error;
  std::string no_handles = text.substr(0, text.rfind("handles%"));
  EXPECT_FALSE(ex.load_text("m", no_handles, &error, "m.kmx"));
  EXPECT_NE(error.find("handles"), std::string::npos) << error;
  EXPECT_FALSE(ex.load_text("m", "kmx%7\n", &error, "m.kmx"));
  EXPECT_NE(error.find("update the executor"), std::string::npos) << error;
  EXPECT_TRUE(ex.load_text("m", text, &error, "m.kmx")) << error;
}

}  // namespace
}  // namespace kme
