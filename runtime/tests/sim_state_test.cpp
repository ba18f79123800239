// The viewer's hook: copy_sim_state gives the simulator's whole qpos and time as the loop runs,
// from another thread, and nothing on backends without a simulator.
#include <gtest/gtest.h>

#include <cmath>
#include <thread>

#include "test_support.hpp"

namespace kme::server::test {
namespace {

TEST(SimState, SimBackendPublishesTheWholeQposEachCycle) {
  Rig rig("nao-rc", "sim");
  ASSERT_TRUE(rig.started);
  rig.loop->wait_cycles(5);
  std::vector<double> q;
  double t0 = -1;
  ASSERT_TRUE(rig.loop->copy_sim_state(q, t0));
  // nao.xml: a free root (3 position + 4 quaternion) and 26 hinges
  ASSERT_EQ(q.size(), 7u + 26u);
  EXPECT_GT(q[2], 0.25);  // the torso stands
  EXPECT_NEAR(q[3] * q[3] + q[4] * q[4] + q[5] * q[5] + q[6] * q[6], 1.0, 1e-6);
  EXPECT_GT(t0, 0.0);
  // a reader hammering it from another thread does not stop the loop, and time goes on
  std::atomic<bool> done{false};
  std::atomic<int> copies{0};
  std::thread reader([&] {
    std::vector<double> qq;
    double tt = 0;
    while (!done) copies += rig.loop->copy_sim_state(qq, tt) ? 1 : 0;
  });
  const auto c0 = rig.loop->snapshot().cycle;
  rig.loop->wait_cycles(200);
  done = true;
  reader.join();
  EXPECT_GE(rig.loop->snapshot().cycle, c0 + 200);
  EXPECT_GT(copies.load(), 0);
  // while the reader held the mirror the loop skipped publications (it never waits), so the
  // mirror may be many cycles old here; with nobody reading, the next cycle publishes
  rig.loop->wait_cycles(2);
  double t1 = 0;
  ASSERT_TRUE(rig.loop->copy_sim_state(q, t1));
  EXPECT_GT(t1, t0 + 1.9);  // the 200 cycles of 10 ms waited for (less a timestep of remainder)
  for (double v : q) EXPECT_TRUE(std::isfinite(v));
}

TEST(SimState, IdealBackendHasNone) {
  Rig rig("nao-rc", "ideal");
  ASSERT_TRUE(rig.started);
  std::vector<double> q;
  double t = 0;
  EXPECT_FALSE(rig.loop->copy_sim_state(q, t));
  EXPECT_TRUE(q.empty());
}

}  // namespace
}  // namespace kme::server::test
