// ControlLoop::measured_since: every cycle's measured angles with its loop time, none missed by a
// reader that keeps up, and the cycles a slow reader lost counted (the stamped pose events of a
// recording are made from it).
#include <gtest/gtest.h>

#include "test_support.hpp"

namespace kme::server::test {
namespace {

TEST(MeasuredHistory, EveryCycleWithItsTimeAndTheLostOnesCounted) {
  const RobotDescription robot = bundled_robot("nao-rc");
  std::string error;
  auto hw = make_hardware("ideal", &error);
  ASSERT_TRUE(hw) << error;
  ControlLoop loop(robot, std::move(hw), Rig::fast());
  ASSERT_TRUE(loop.start_lock_step(&error)) << error;
  std::vector<MeasuredSample> got;
  EXPECT_EQ(loop.measured_since(0, got), 0u);  // nothing measured yet
  EXPECT_TRUE(got.empty());
  const auto head = static_cast<std::size_t>(robot.index_of("HeadYaw"));
  auto pose = robot.rest_pose();
  pose[head] = 0.5;
  loop.go_to(Pose::full(pose), 0.3);
  // a reader that keeps up: each cycle once, in order, at the loop's period
  std::uint64_t seen = 0, lost = 0;
  for (int c = 0; c < 50; ++c) {
    ASSERT_TRUE(loop.step());
    if (c % 3 == 2) seen = loop.measured_since(seen, got, &lost);
  }
  seen = loop.measured_since(seen, got, &lost);
  EXPECT_EQ(seen, 50u);
  EXPECT_EQ(lost, 0u);
  ASSERT_EQ(got.size(), 50u);
  const double period = 1.0 / Rig::fast().rate_hz;
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].cycle, i + 1);
    EXPECT_NEAR(got[i].time, static_cast<double>(i) * period, 1e-12);
    ASSERT_EQ(got[i].position.size(), robot.size());
  }
  EXPECT_GT(got.back().position[head], got.front().position[head] + 0.1);  // the head turned, as measured
  EXPECT_EQ(got.back().position, loop.snapshot().position);
  // a reader 600 cycles behind gets the newest it can and is told how many it lost
  for (int c = 0; c < 600; ++c) ASSERT_TRUE(loop.step());
  std::vector<MeasuredSample> late;
  lost = 0;
  EXPECT_EQ(loop.measured_since(seen, late, &lost), 650u);
  EXPECT_EQ(lost + late.size(), 600u);
  EXPECT_GE(late.size(), 500u);
  EXPECT_EQ(late.back().cycle, 650u);
  loop.stop();
}

}  // namespace
}  // namespace kme::server::test
