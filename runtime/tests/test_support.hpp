// Test helpers: bundled robots, and a hardware decorator that records every command the loop
// writes (preallocated, so it is allocation-free in the loop thread) and can pace the loop in
// lock-step with the test (it then "drives the timing" like LoLA: read() waits for a permit).
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "kme/robot.hpp"
#include "kme/interpolation/joint_limits.hpp"
#include "kme/runtime/control_loop.hpp"
#include "kme/runtime/hardware.hpp"
#include "kme/runtime/hardware_registry.hpp"
#if KME_WITH_MUJOCO
#include "kme/runtime/sim_hardware.hpp"
#endif

namespace kme::server::test {

// the runtime's own backends by name (ideal; sim when built with MuJoCo): the tests of this
// layer never reach up to kme-server's registry of every backend (server/hardware)
inline const HardwareRegistry& runtime_hardware() {
  static const HardwareRegistry registry = [] {
    HardwareRegistry r;
    register_ideal_backend(r);
#if KME_WITH_MUJOCO
    register_sim_backend(r);
#endif
    return r;
  }();
  return registry;
}

inline std::unique_ptr<RobotHardware> make_hardware(const std::string& backend, std::string* error) {
  return runtime_hardware().make(backend, error);
}

inline RobotDescription bundled_robot(const std::string& name) {
  auto result = find_robot(name);
  EXPECT_TRUE(result.robot.has_value()) << name;
  return result.robot ? *result.robot : RobotDescription{};
}

// what the loop wrote: the first `capacity` cycles in full, and statistics over every cycle
// (filled by the loop thread; read after finish())
struct Recording {
  Recording(const RobotDescription& robot, std::size_t capacity)
      : n(robot.size()), cap(capacity), position(n * capacity), stiffness(n * capacity),
        measured(n * capacity), max_step(n, 0.0), max_stiffness_step(n, 0.0), max_step_change(n, 0.0),
        decreases(n, 0), outside_limits(n, 0), last_target(n, 0.0), last_stiffness(n, 0.0), last_step(n, 0.0) {
    for (const Joint& j : robot.joints) {
      min.push_back(j.min);
      max.push_back(j.max);
    }
  }
  std::size_t n, cap;
  std::vector<double> position, stiffness, measured;  // cycle-major, first `cap` cycles
  std::vector<double> max_step, max_stiffness_step;   // per joint, largest change in one cycle
  std::vector<double> max_step_change;  // per joint, largest change of that change (/ period² = acceleration)
  std::vector<std::size_t> decreases, outside_limits; // per joint: target went down / not in limits
  std::vector<double> min, max, last_target, last_stiffness, last_step;
  std::atomic<std::size_t> writes{0}, reads{0};
  std::size_t cycles() const { return writes.load() < cap ? writes.load() : cap; }
  double target(std::size_t cycle, std::size_t j) const { return position[cycle * n + j]; }
  double stiff(std::size_t cycle, std::size_t j) const { return stiffness[cycle * n + j]; }

  void on_write(const HardwareCommand& command) {
    const std::size_t c = writes.load();
    for (std::size_t j = 0; j < n; ++j) {
      const double q = command.position[j], s = command.stiffness[j];
      if (c < cap) {
        position[c * n + j] = q;
        stiffness[c * n + j] = s;
      }
      if (!(q >= min[j] && q <= max[j])) ++outside_limits[j];
      if (c > 0) {
        max_step[j] = std::max(max_step[j], std::fabs(q - last_target[j]));
        max_stiffness_step[j] = std::max(max_stiffness_step[j], std::fabs(s - last_stiffness[j]));
        if (q < last_target[j]) ++decreases[j];
        const double step = q - last_target[j];
        if (c > 1) max_step_change[j] = std::max(max_step_change[j], std::fabs(step - last_step[j]));
        last_step[j] = step;
      }
      last_target[j] = q;
      last_stiffness[j] = s;
    }
    writes.store(c + 1);
  }
};

// lock-step gate: the loop may run as many cycles as the test allows. The loop "arrives" at the
// gate at the start of each cycle; after allowing k cycles the test waits for k more arrivals,
// when the k-th cycle (publication included) is over and the loop waits again.
class Gate {
 public:
  void allow(std::uint64_t cycles) {
    std::lock_guard lock(m_);
    permits_ += cycles;
    cv_.notify_all();
  }
  void open() {
    std::lock_guard lock(m_);
    open_ = true;
    cv_.notify_all();
  }
  void pass() {
    std::unique_lock lock(m_);
    ++arrivals_;
    cv_.notify_all();
    cv_.wait(lock, [&] { return open_ || permits_ > 0; });
    if (!open_) --permits_;
  }
  std::uint64_t arrivals() {
    std::lock_guard lock(m_);
    return arrivals_;
  }
  void wait_arrivals(std::uint64_t count) {
    std::unique_lock lock(m_);
    cv_.wait(lock, [&] { return open_ || arrivals_ >= count; });
  }

 private:
  std::mutex m_;
  std::condition_variable cv_;
  std::uint64_t permits_ = 0, arrivals_ = 0;
  bool open_ = false;
};

class RecordingHardware final : public RobotHardware {
 public:
  RecordingHardware(std::unique_ptr<RobotHardware> inner, std::shared_ptr<Recording> rec,
                    std::shared_ptr<Gate> gate = nullptr)
      : inner_(std::move(inner)), rec_(std::move(rec)), gate_(std::move(gate)) {}
  std::string name() const override { return inner_->name(); }
  ReturnType on_configure(const RobotDescription& robot, const HardwareInfo* info, std::string* error) override {
    return inner_->on_configure(robot, info, error);
  }
  ReturnType on_activate(std::string* error) override { return inner_->on_activate(error); }
  ReturnType on_deactivate() override { return inner_->on_deactivate(); }
  const std::vector<std::string>& sensor_names() const override { return inner_->sensor_names(); }
  ReturnType read(double time, double period, HardwareState& state) override {
    if (gate_ && started_) gate_->pass();
    started_ = true;  // the first read is start()'s, in the caller's thread
    const ReturnType r = inner_->read(time, period, state);
    const std::size_t c = rec_->reads.load();
    if (c < rec_->cap)
      for (std::size_t j = 0; j < rec_->n; ++j) rec_->measured[c * rec_->n + j] = state.position[j];
    rec_->reads.store(c + 1);
    return r;
  }
  ReturnType write(double time, double period, const HardwareCommand& command) override {
    rec_->on_write(command);
    return inner_->write(time, period, command);
  }
  HardwareTiming timing() const override {
    HardwareTiming t = inner_->timing();
    if (gate_) t.pacing = Pacing::hardware;  // the test paces the loop, like LoLA's packets
    return t;
  }
  SafeState safe_state() const override { return inner_->safe_state(); }
  SimulatorControls* simulator() override { return inner_->simulator(); }

 private:
  std::unique_ptr<RobotHardware> inner_;
  std::shared_ptr<Recording> rec_;
  std::shared_ptr<Gate> gate_;
  bool started_ = false;
};

// a loop on a recorded backend
struct Rig {
  RobotDescription robot;
  std::shared_ptr<Recording> rec;
  std::shared_ptr<Gate> gate;  // lock-step when set
  std::unique_ptr<ControlLoop> loop;

  Rig(const std::string& robot_name, const std::string& backend, LoopOptions options = fast(),
      bool lockstep = false, std::size_t capacity = 20000)
      : Rig(bundled_robot(robot_name), backend, options, lockstep, capacity) {}
  Rig(RobotDescription description, const std::string& backend, LoopOptions options = fast(), bool lockstep = false,
      std::size_t capacity = 20000)
      : robot(std::move(description)) {
    rec = std::make_shared<Recording>(robot, capacity);
    if (lockstep) gate = std::make_shared<Gate>();
    std::string error;
    auto hw = make_hardware(backend, &error);
    EXPECT_TRUE(hw) << error;
    loop = std::make_unique<ControlLoop>(robot, std::make_unique<RecordingHardware>(std::move(hw), rec, gate),
                                         options);
    started = loop->start(&error);
    EXPECT_TRUE(started) << error;
    if (gate && started) gate->wait_arrivals(1);  // the loop waits at its first cycle
  }
  ~Rig() { finish(); }
  // lets the loop end and stops it; the recording is complete after this
  void finish() {
    if (gate) gate->open();
    if (loop) loop->stop();
  }
  // lock-step: run exactly `cycles` cycles and wait until they are published
  // lock-step: run exactly `cycles` cycles (published) and return with the loop waiting;
  // free-running: wait for at least `cycles` more cycles
  void run(std::uint64_t cycles) {
    if (!gate) return loop->wait_cycles(cycles);
    const std::uint64_t goal = gate->arrivals() + cycles;
    gate->allow(cycles);
    gate->wait_arrivals(goal);
  }
  int joint(const std::string& name) const {
    const int j = robot.index_of(name);
    EXPECT_GE(j, 0) << name;
    return j;
  }
  static LoopOptions fast() {
    LoopOptions o;
    o.time_factor = 0;  // free-running
    return o;
  }
  bool started = false;
};

inline double vmax(const RobotDescription& robot, std::size_t j, const LoopOptions& o = {}) {
  return kme::max_velocity(robot.joints[j]) * o.velocity_scale;
}

inline PoseValues only(std::size_t joints, std::initializer_list<std::pair<int, double>> values) {
  PoseValues p(joints);
  for (const auto& [j, v] : values) p[static_cast<std::size_t>(j)] = v;
  return p;
}

}  // namespace kme::server::test
