// The hardware backends (servo buses, LoLA) never allocate in the loop thread: reads, writes, stiffness changes, faults
// and the hardware-error read of an overheating servo included. Global operator new/delete are
// replaced (kme/testing/counting_allocator.hpp) and count the calls of the thread being watched (the loop thread).
#include <gtest/gtest.h>

#include <thread>

#include "emu_process.hpp"
#include "kme/robot.hpp"
#include "kme/runtime/control_loop.hpp"
#include "kme/server/hardware_backends.hpp"
#include "kme/testing/counting_allocator.hpp"

namespace kme::hwtest {
namespace {

void expect_allocation_free(const std::vector<std::string>& emu_args, const std::string& robot_name,
                            const std::string& backend, bool fault = true) {
#if defined(__SANITIZE_THREAD__)
  GTEST_SKIP() << "ThreadSanitizer replaces operator new";
#endif
  ScratchDir dir;
  EmuProcess emu(emu_args, dir.path);
  ASSERT_TRUE(emu.ok()) << emu.stop();
  RobotDescription r = find_robot(robot_name).robot.value();
  for (auto& h : r.hardware)
    if (h.backend == backend) {
      h.device = emu.device();
      if (backend != "lola") {
        h.parameters["timeout_us"] = "30000";
        h.parameters["status_every"] = "3";
      }
    }
  std::string error;
  kme::server::LoopOptions o;
  o.time_factor = 1;
  kme::server::ControlLoop loop(r, kme::server::make_hardware(backend, &error), o);
  ASSERT_TRUE(loop.start(&error)) << error;
  loop.wait_cycles(3);
  auto& counter = kme::testing::allocations;
  counter.watch(loop.loop_thread_id());
  const std::size_t n = r.size();
  for (int round = 0; round < 3; ++round) {
    PoseValues p(n);
    for (std::size_t j = 0; j < n; ++j) p[j] = r.joints[j].clamp(0.2 * (round % 2 ? 1 : -1));
    loop.go_to(p, 0.3);
    loop.wait_cycles(20);
    loop.set_stiffness(0, 0.3);  // torque limit writes while it ramps
    loop.set_target(PoseValues(n));
    loop.wait_cycles(20);
    loop.set_stiffness(-1, 1.0);
    loop.hold();
    loop.wait_cycles(20);
  }
  const kme::server::Snapshot s = loop.snapshot();
  counter.stop();
  loop.stop();
  if (fault) {
    EXPECT_GE(s.fault_count, 1u) << "the emulator's fault was not seen";
  } else {
    EXPECT_GE(s.button_count, 1u) << "the emulator's button press was not seen";
  }
  EXPECT_EQ(counter.news.load(), 0) << backend << ": allocations in the loop thread";
  EXPECT_EQ(counter.deletes.load(), 0) << backend << ": frees in the loop thread";
}

TEST(HardwareAllocation, DynamixelLoopThreadNeverAllocates) {
  expect_allocation_free({"servo", "--protocol", "2", "--robot", "op3", "--fault", "9:drop=0.5@0.5", "--fault",
                          "5:overheat@1", "--fault", "12:corrupt=0.3@0.7"},
                         "op3", "dynamixel");
}

TEST(HardwareAllocation, FeetechLoopThreadNeverAllocates) {
  expect_allocation_free({"servo", "--protocol", "feetech", "--robot", "so101", "--fault", "3:overheat@1"}, "so101",
                         "feetech");
}

TEST(HardwareAllocation, Protocol1LoopThreadNeverAllocates) {
  expect_allocation_free({"servo", "--protocol", "1", "--robot", "bioloid-a", "--fault", "2:missing@1"}, "bioloid-a",
                         "dynamixel");
}

TEST(HardwareAllocation, LolaLoopThreadNeverAllocates) {
  ScratchDir socket_dir;
  expect_allocation_free({"lola", "--socket", (socket_dir.path / "robocup").string(), "--physics", "kinematic",
                          "--press", "chest@0.4"},
                         "nao-v6", "lola", /*fault=*/false);
}

}  // namespace
}  // namespace kme::hwtest
