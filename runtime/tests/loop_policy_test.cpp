// Loop policies for real hardware: a late cycle is one late cycle (no catch-up burst), real
// hardware gets the measured period, hardware that paces the loop sets its period, real motors
// refuse a time factor, faults and disconnects lead to the backend's safe state without a jump,
// and a shutdown of hardware that cannot hold alone ramps stiffness to 0 first.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#include <thread>
#include <vector>

#include "test_support.hpp"

namespace kme::server::test {
namespace {

using clock_type = std::chrono::steady_clock;

// perfect servos like ideal, but "real": it records each cycle's start time and period, can stall
// once, can report a fault from a given cycle on, and carries a chosen safe state
class RealHardware final : public RobotHardware {
 public:
  struct Config {
    SafeState safe{};
    HardwareTiming timing{Pacing::loop, 0, true};
    int stall_at = -1;            // write() of this cycle sleeps stall_ms
    int stall_ms = 0;
    int fault_from = 1 << 30;     // read() reports a fault from this cycle on ...
    int fault_until = 1 << 30;    // ... until this one
    Gate* gate = nullptr;         // lock-step with the test (read() waits for a permit)
  };
  explicit RealHardware(Config c) : c_(c) {
    starts_.reserve(10000);
    periods_.reserve(10000);
    stiffness_.reserve(200000);
  }
  std::string name() const override { return "real-test"; }
  ReturnType on_configure(const RobotDescription& r, const HardwareInfo*, std::string*) override {
    q_.assign(r.size(), 0.0);
    return ReturnType::ok;
  }
  ReturnType on_activate(std::string*) override { return ReturnType::ok; }
  ReturnType on_deactivate() override {
    deactivated_ = true;
    return ReturnType::ok;
  }
  const std::vector<std::string>& sensor_names() const override { return none_; }
  HardwareTiming timing() const override { return c_.timing; }
  SafeState safe_state() const override { return c_.safe; }
  ReturnType read(double, double period, HardwareState& s) override {
    if (c_.gate && reads_ > 0) c_.gate->pass();
    std::lock_guard lock(m_);
    if (reads_ > 0 && starts_.size() < starts_.capacity()) {  // the first read is start()'s
      starts_.push_back(clock_type::now());
      periods_.push_back(period);
    }
    for (std::size_t j = 0; j < q_.size(); ++j) s.position[j] = q_[j];
    if (reads_ >= c_.fault_from && reads_ < c_.fault_until) s.fault.set("servo 3 (r_knee) did not answer");
    ++reads_;
    return ReturnType::ok;
  }
  ReturnType write(double, double, const HardwareCommand& c) override {
    {
      std::lock_guard lock(m_);
      for (std::size_t j = 0; j < q_.size(); ++j) q_[j] = c.position[j];
      if (stiffness_.size() + q_.size() <= stiffness_.capacity())
        stiffness_.insert(stiffness_.end(), c.stiffness.begin(), c.stiffness.end());
      ++writes_;
    }
    if (writes_ == c_.stall_at) std::this_thread::sleep_for(std::chrono::milliseconds(c_.stall_ms));
    return ReturnType::ok;
  }
  std::vector<clock_type::time_point> starts() {
    std::lock_guard lock(m_);
    return starts_;
  }
  std::vector<double> periods() {
    std::lock_guard lock(m_);
    return periods_;
  }
  std::vector<double> stiffness() {
    std::lock_guard lock(m_);
    return stiffness_;
  }
  bool deactivated() const { return deactivated_; }

 private:
  Config c_;
  std::mutex m_;
  std::vector<double> q_;
  std::vector<clock_type::time_point> starts_;
  std::vector<double> periods_, stiffness_;
  std::vector<std::string> none_;
  int reads_ = 0, writes_ = 0;
  std::atomic<bool> deactivated_{false};
};

LoopOptions real_time() {
  LoopOptions o;
  o.time_factor = 1.0;
  o.rate_hz = 100;
  return o;
}

TEST(LoopPolicy, ALateCycleIsOneLateCycleNotABurst) {
  RealHardware::Config c;
  c.stall_at = 20;  // cycle 20 takes 45 ms: 4 periods and a half
  c.stall_ms = 45;
  auto hw = std::make_unique<RealHardware>(c);
  RealHardware* raw = hw.get();
  ControlLoop loop(bundled_robot("nao-rc"), std::move(hw), real_time());
  std::string error;
  ASSERT_TRUE(loop.start(&error)) << error;
  loop.wait_cycles(60);  // the stall at cycle 20 and 40 cycles after it, however long they take
  const Snapshot s = loop.snapshot();
  loop.stop();
  const auto starts = raw->starts();
  ASSERT_GT(starts.size(), 40u);
  // after the stall: the next cycle starts at once (late), then every period again. A catch-up
  // burst would run 4 cycles back to back; a loaded machine may make any single cycle late (and
  // the one after it early), but never two short gaps in a row
  int run = 0, longest = 0;
  for (std::size_t k = 21; k + 1 < starts.size(); ++k) {
    const double gap = std::chrono::duration<double>(starts[k + 1] - starts[k]).count();
    run = gap < 0.004 ? run + 1 : 0;
    longest = std::max(longest, run);
  }
  EXPECT_LE(longest, 1) << "cycles run back to back after the overrun";
  EXPECT_GE(s.overruns, 1u);
  EXPECT_GE(s.missed, 3u);
  EXPECT_GE(s.max_period, 0.044);
}

TEST(LoopPolicy, RealHardwareGetsTheMeasuredPeriod) {
  RealHardware::Config c;
  c.stall_at = 10;
  c.stall_ms = 30;
  auto hw = std::make_unique<RealHardware>(c);
  RealHardware* raw = hw.get();
  ControlLoop loop(bundled_robot("nao-rc"), std::move(hw), real_time());
  std::string error;
  ASSERT_TRUE(loop.start(&error)) << error;
  loop.wait_cycles(30);  // the stall at cycle 10 and 20 after it
  loop.stop();
  const auto periods = raw->periods();
  ASSERT_GT(periods.size(), 15u);
  // the cycle after the stalled one covers the stall: about 30 ms, not the nominal 10
  const double after = periods[10];
  EXPECT_GT(after, 0.028);
  EXPECT_LT(after, 0.2);
  // the others about the period (a loaded machine adds a little)
  std::vector<double> rest(periods.begin() + 12, periods.end());
  std::sort(rest.begin(), rest.end());
  EXPECT_NEAR(rest[rest.size() / 2], 0.010, 0.002);
}

TEST(LoopPolicy, RealMotorsRefuseATimeFactor) {
  LoopOptions o = real_time();
  o.time_factor = 4;
  ControlLoop loop(bundled_robot("nao-rc"), std::make_unique<RealHardware>(RealHardware::Config{}), o);
  std::string error;
  EXPECT_FALSE(loop.start(&error));
  EXPECT_NE(error.find("time factor must be 1"), std::string::npos) << error;
}

TEST(LoopPolicy, RealMotorsCannotBePausedNorSlowedAtRunTime) {
  ControlLoop loop(bundled_robot("nao-rc"), std::make_unique<RealHardware>(RealHardware::Config{}), real_time());
  std::string error;
  ASSERT_TRUE(loop.start(&error)) << error;
  EXPECT_FALSE(loop.supports_sim_time());
  EXPECT_FALSE(loop.set_paused(true));
  EXPECT_FALSE(loop.set_time_factor(0.5));
  loop.wait_cycles(3);
  const Snapshot s = loop.snapshot();
  EXPECT_FALSE(s.paused);
  EXPECT_EQ(s.time_factor, 1.0);
  loop.stop();
}

TEST(LoopPolicy, HardwareThatPacesTheLoopSetsItsPeriod) {
  RealHardware::Config c;
  c.timing = {Pacing::hardware, 0.012, true};
  ControlLoop loop(bundled_robot("nao-rc"), std::make_unique<RealHardware>(c), real_time());
  std::string error;
  ASSERT_TRUE(loop.start(&error)) << error;
  EXPECT_DOUBLE_EQ(loop.period(), 0.012);
  loop.stop();
}

TEST(LoopPolicy, AFaultStopsTheMotionAndHolds) {
  Gate gate;
  RealHardware::Config c;
  c.timing = {Pacing::hardware, 0, false};
  c.fault_from = 30;
  c.fault_until = 32;
  c.gate = &gate;
  const RobotDescription robot = bundled_robot("nao-rc");
  ControlLoop loop(robot, std::make_unique<RealHardware>(c), Rig::fast());
  std::string error;
  ASSERT_TRUE(loop.start(&error)) << error;
  auto run = [&](std::uint64_t cycles) {
    const std::uint64_t goal = gate.arrivals() + cycles;
    gate.allow(cycles);
    gate.wait_arrivals(goal);
  };
  gate.wait_arrivals(1);
  const int hy = robot.index_of("HeadYaw");
  const auto id = loop.go_to(only(robot.size(), {{hy, 1.0}}), 2.0);
  run(60);
  Snapshot s = loop.snapshot();
  EXPECT_TRUE(s.safe_state);
  EXPECT_FALSE(s.released);
  EXPECT_FALSE(s.moving);
  EXPECT_EQ(s.fault_count, 2u);
  EXPECT_EQ(s.last_fault, "servo 3 (r_knee) did not answer");
  ASSERT_GE(s.end_count, 1u);
  EXPECT_EQ(s.ends[0].plan_id, id);
  EXPECT_EQ(s.ends[0].how, PlanEnd::stopped);
  const double held = s.target[hy];
  EXPECT_GT(held, 0.0);
  EXPECT_LT(held, 1.0);
  run(50);
  EXPECT_DOUBLE_EQ(loop.snapshot().target[hy], held);  // holds, with stiffness
  EXPECT_DOUBLE_EQ(loop.snapshot().stiffness[hy], 1.0);
  // commanding again ends the safe state
  loop.go_to(only(robot.size(), {{hy, 0.0}}), 0.5);
  run(5);
  EXPECT_FALSE(loop.snapshot().safe_state);
  gate.open();
  loop.stop();
}

TEST(LoopPolicy, AReleasePolicyLetsGoAfterTheHoldTimeWithoutAJump) {
  Gate gate;
  RealHardware::Config c;
  c.timing = {Pacing::hardware, 0, false};
  c.safe = {SafeState::Kind::release, 0.2, true};
  c.gate = &gate;
  auto hw = std::make_unique<RealHardware>(c);
  RealHardware* raw = hw.get();
  LoopOptions o = Rig::fast();
  o.stiffness_ramp_s = 0.5;
  const RobotDescription robot = bundled_robot("nao-rc");
  ControlLoop loop(robot, std::move(hw), o);
  std::string error;
  ASSERT_TRUE(loop.start(&error)) << error;
  auto run = [&](std::uint64_t cycles) {
    const std::uint64_t goal = gate.arrivals() + cycles;
    gate.allow(cycles);
    gate.wait_arrivals(goal);
  };
  gate.wait_arrivals(1);
  run(10);
  loop.enter_safe_state();  // as when the controlling client disconnects
  run(2);
  Snapshot s = loop.snapshot();
  EXPECT_TRUE(s.safe_state);
  const double began = s.time;
  while (!s.released && s.time < began + 1) {  // holding with stiffness until the release
    EXPECT_DOUBLE_EQ(s.stiffness[0], 1.0);
    run(1);
    s = loop.snapshot();
  }
  EXPECT_TRUE(s.released);
  EXPECT_NEAR(s.time - began, 0.2, 0.021);  // 0.2 s after it began (within two cycles)
  run(60);  // the 0.5 s ramp
  s = loop.snapshot();
  EXPECT_TRUE(s.safe_state);
  EXPECT_TRUE(s.released);
  for (double v : s.stiffness) EXPECT_EQ(v, 0.0);
  gate.open();
  loop.stop();
  // every step of the written stiffness is within one cycle's ramp step
  const auto st = raw->stiffness();
  const std::size_t n = robot.size();
  double largest = 0;
  for (std::size_t k = n; k < st.size(); ++k) largest = std::max(largest, std::fabs(st[k] - st[k - n]));
  EXPECT_LE(largest, 0.01 / 0.5 + 1e-12);
}

// issue 12: a client in control leaves (safe state) and the next one's goto comes before the loop's
// next cycle: the goto, accepted after the safe state was asked for, runs; it was stopped at once
TEST(LoopPolicy, AMoveCommandedAfterTheSafeStateInTheSameCycleRuns) {
  Gate gate;
  RealHardware::Config c;
  c.timing = {Pacing::hardware, 0, false};
  c.safe = {SafeState::Kind::hold, 0.2, true};
  c.gate = &gate;
  const RobotDescription robot = bundled_robot("nao-rc");
  ControlLoop loop(robot, std::make_unique<RealHardware>(c), Rig::fast());
  std::string error;
  ASSERT_TRUE(loop.start(&error)) << error;
  auto run = [&](std::uint64_t cycles) {
    const std::uint64_t goal = gate.arrivals() + cycles;
    gate.allow(cycles);
    gate.wait_arrivals(goal);
  };
  gate.wait_arrivals(1);
  run(5);
  // both between two cycles, as the network thread posts them
  loop.enter_safe_state();
  PoseValues p(robot.size());
  p[0] = 0.5;
  const auto id = loop.go_to(p, 0.1);
  run(40);
  const Snapshot s = loop.snapshot();
  ASSERT_GE(s.end_count, 1u);
  const auto& last = s.ends[(s.end_count - 1) % s.ends.size()];
  EXPECT_EQ(last.plan_id, id);
  EXPECT_EQ(last.how, kme::server::PlanEnd::completed);
  EXPECT_DOUBLE_EQ(s.target[0], 0.5);
  EXPECT_FALSE(s.safe_state);
  gate.open();
  loop.stop();
}

TEST(LoopPolicy, ShutdownOfHardwareThatCannotHoldAloneReleasesFirst) {
  RealHardware::Config c;
  c.timing.real_time = false;
  c.safe = {SafeState::Kind::hold, 0.05, /*holds_unattended=*/false};  // like LoLA
  auto hw = std::make_unique<RealHardware>(c);
  RealHardware* raw = hw.get();
  LoopOptions o = Rig::fast();
  o.time_factor = 4;  // 400 cycles/s: 0.05 s hold + 0.5 s ramp in ~0.14 s of wall time
  const RobotDescription robot = bundled_robot("nao-rc");
  ControlLoop loop(robot, std::move(hw), o);
  std::string error;
  ASSERT_TRUE(loop.start(&error)) << error;
  loop.wait_cycles(5);
  loop.shutdown();
  EXPECT_TRUE(raw->deactivated());
  const auto st = raw->stiffness();
  const std::size_t n = robot.size();
  ASSERT_GE(st.size(), n * 50);
  for (std::size_t j = 0; j < n; ++j) EXPECT_EQ(st[st.size() - n + j], 0.0) << robot.joints[j].name;
  double largest = 0;
  for (std::size_t k = n; k < st.size(); ++k) largest = std::max(largest, std::fabs(st[k] - st[k - n]));
  EXPECT_LE(largest, 0.01 / 0.5 + 1e-12);
}

TEST(LoopPolicy, ShutdownOfHardwareThatHoldsAloneKeepsStiffness) {
  RealHardware::Config c;
  c.timing.real_time = false;
  auto hw = std::make_unique<RealHardware>(c);
  RealHardware* raw = hw.get();
  const RobotDescription robot = bundled_robot("nao-rc");
  ControlLoop loop(robot, std::move(hw), Rig::fast());
  std::string error;
  ASSERT_TRUE(loop.start(&error)) << error;
  loop.wait_cycles(5);
  loop.shutdown();
  const auto st = raw->stiffness();
  ASSERT_FALSE(st.empty());
  EXPECT_EQ(st.back(), 1.0);
}

TEST(LoopPolicy, RealTimePrioritySaysWhatItGot) {
  LoopOptions o = Rig::fast();
  o.realtime_priority = 10;
  std::string error;
  ControlLoop loop(bundled_robot("nao-rc"), make_hardware("ideal", &error), o);
  ASSERT_TRUE(loop.start(&error)) << error;
  const std::string& how = loop.scheduling();
  // either granted, or refused with a reason (depends on the machine's privileges)
  EXPECT_TRUE(how == "SCHED_FIFO priority 10" || how.find("refused") != std::string::npos) << how;
  loop.stop();
}

}  // namespace
}  // namespace kme::server::test
