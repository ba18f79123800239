// The loop thread never allocates: global operator new/delete are replaced
// (kme/testing/counting_allocator.hpp) and count the calls made by the thread whose id the test
// watches (the loop thread, once it runs steadily).
#include <gtest/gtest.h>

#include <thread>

#include "kme/testing/counting_allocator.hpp"
#include "test_support.hpp"

namespace kme::server::test {
namespace {

// every kind of command, while the loop runs and others read snapshots
void exercise(Rig& rig) {
  const std::size_t n = rig.robot.size();
  const int hy = rig.joint("HeadYaw"), lsp = rig.joint("LShoulderPitch");
  Motion m;
  for (double v : {0.3, -0.3, 0.1}) {
    Pose p;
    p.time = 0.2;
    p.values = only(n, {{hy, v}, {lsp, 1.0 + v}});
    m.poses.push_back(p);
  }
  double planned = 0;
  for (int round = 0; round < 5; ++round) {
    for (int k = 0; k < 50; ++k) rig.loop->set_target(only(n, {{hy, 0.01 * k}}));
    rig.loop->wait_cycles(5);
    rig.loop->go_to(only(n, {{hy, -0.5}, {lsp, 0.5}}), 0.3, &planned);
    rig.loop->wait_cycles(10);
    rig.loop->run_motion(m, 1.5, 0, &planned);
    std::vector<double> qpos;  // what a viewer copies, while the loop publishes it
    double sim_time = 0;
    for (int k = 0; k < 20; ++k) {
      (void)rig.loop->snapshot();
      (void)rig.loop->copy_sim_state(qpos, sim_time);
      rig.loop->wait_cycles(1);
    }
    rig.loop->hold();
    rig.loop->set_stiffness(lsp, 0.0);
    rig.loop->hand_hold(lsp, 0.5, 1.0);
    rig.loop->press_button("chest");
    rig.loop->press_button("a rather long button name that does not fit in SSO");
    rig.loop->wait_cycles(30);
    rig.loop->hand_release(-1);
    rig.loop->set_stiffness(-1, 1.0);
    rig.loop->run_motion(m, 0.5, 1, &planned);
    rig.loop->wait_cycles(60);  // completes
    rig.loop->reset_sim();  // sim: stands up again between cycles
    rig.loop->wait_cycles(3);
  }
}

// whether the replacement (kme/testing/counting_allocator.hpp) is the operator new in use (ThreadSanitizer brings its own)
bool counting_works() {
  auto& counter = kme::testing::allocations;
  counter.watch(std::this_thread::get_id());
  auto* p = new int(3);
  delete p;
  counter.stop();
  return counter.news.load() == 1 && counter.deletes.load() == 1;
}

void expect_allocation_free(const std::string& backend, double time_factor = 0) {
  if (!counting_works()) GTEST_SKIP() << "operator new is not replaceable in this build (sanitizer)";
  LoopOptions options = Rig::fast();
  options.time_factor = time_factor;
  Rig rig("nao-rc", backend, options);
  ASSERT_TRUE(rig.started);
  rig.loop->wait_cycles(3);
  const auto id = rig.loop->loop_thread_id();
  ASSERT_NE(id, std::thread::id{});
  ASSERT_NE(id, std::this_thread::get_id());
  auto& counter = kme::testing::allocations;
  counter.watch(id);
  const auto c0 = rig.loop->snapshot().cycle;
  exercise(rig);
  const Snapshot s = rig.loop->snapshot();
  counter.stop();
  EXPECT_GT(s.cycle - c0, 500u);
  EXPECT_GE(s.end_count, 10u);
  EXPECT_EQ(s.button_count, 10u);
  EXPECT_EQ(counter.news.load(), 0) << backend << ": allocations in the loop thread";
  EXPECT_EQ(counter.deletes.load(), 0) << backend << ": frees in the loop thread";
}

TEST(LoopAllocation, CountingWorks) {
#if defined(__SANITIZE_THREAD__)
  GTEST_SKIP() << "ThreadSanitizer replaces operator new";
#endif
  EXPECT_TRUE(counting_works());
}

TEST(LoopAllocation, IdealLoopThreadNeverAllocates) { expect_allocation_free("ideal"); }
#if KME_WITH_MUJOCO
TEST(LoopAllocation, SimLoopThreadNeverAllocates) { expect_allocation_free("sim"); }
#endif
// paced by the wall clock (sleep_until between cycles), 20x real time
TEST(LoopAllocation, PacedLoopThreadNeverAllocates) { expect_allocation_free("ideal", 20.0); }

}  // namespace
}  // namespace kme::server::test
