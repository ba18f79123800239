// ControlLoop::start_lock_step / step: the caller runs each cycle (analyses that play a motion on a
// simulator, kme check --sim, kme robust). A command posted before a step takes effect in it, so two
// runs of the same commands are the same cycle for cycle.
#include <gtest/gtest.h>

#include "test_support.hpp"

namespace kme::server::test {
namespace {

Motion nod(const RobotDescription& robot) {
  Motion m;
  m.robot = robot.name;
  m.joints = robot.joint_names();
  auto pose = robot.rest_pose();
  const auto head = static_cast<std::size_t>(robot.index_of("HeadYaw"));
  for (double v : {0.6, -0.3}) {
    pose[head] = v;
    Pose p;
    p.time = 0.5;
    p.values = Pose::full(pose);
    m.poses.push_back(p);
  }
  return m;
}

std::vector<std::vector<double>> play(const RobotDescription& robot, std::uint64_t* id, std::size_t cycles) {
  std::string error;
  auto hw = make_hardware("ideal", &error);
  EXPECT_TRUE(hw) << error;
  ControlLoop loop(robot, std::move(hw), Rig::fast());
  EXPECT_TRUE(loop.start_lock_step(&error)) << error;
  EXPECT_EQ(loop.snapshot().cycle, 0u);  // nothing runs by itself
  *id = loop.run_motion(nod(robot), 1.0, 0);
  std::vector<std::vector<double>> targets;
  for (std::size_t c = 0; c < cycles; ++c) {
    EXPECT_TRUE(loop.step());
    const Snapshot s = loop.snapshot();
    EXPECT_EQ(s.cycle, c + 1);
    if (c == 0) {  // taken in the first cycle
      EXPECT_TRUE(s.moving);
      EXPECT_EQ(s.plan_id, *id);
    }
    targets.push_back(s.target);
  }
  EXPECT_FALSE(loop.snapshot().moving);  // over within the cycles given
  loop.stop();
  EXPECT_FALSE(loop.step());  // stopped
  return targets;
}

TEST(LockStep, TheCallerRunsEachCycleAndTwoRunsAreTheSame) {
  const RobotDescription robot = bundled_robot("nao-rc");
  std::uint64_t a = 0, b = 0;
  const auto first = play(robot, &a, 200);
  const auto second = play(robot, &b, 200);
  ASSERT_EQ(first.size(), second.size());
  for (std::size_t c = 0; c < first.size(); ++c) ASSERT_EQ(first[c], second[c]) << "cycle " << c + 1;
  // the head went to 0.6 and ended at -0.3
  const auto head = static_cast<std::size_t>(robot.index_of("HeadYaw"));
  double highest = -1;
  for (const auto& t : first) highest = std::max(highest, t[head]);
  EXPECT_NEAR(highest, 0.6, 1e-9);
  EXPECT_NEAR(first.back()[head], -0.3, 1e-9);
}

TEST(LockStep, StepRefusesALoopWithItsOwnThread) {
  Rig rig("nao-rc", "ideal");
  ASSERT_TRUE(rig.started);
  EXPECT_FALSE(rig.loop->step());
  std::string error;
  EXPECT_FALSE(rig.loop->start_lock_step(&error));
  EXPECT_NE(error.find("already started"), std::string::npos) << error;
}

}  // namespace
}  // namespace kme::server::test
