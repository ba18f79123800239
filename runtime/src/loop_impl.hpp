// Private: the state of a ControlLoop, shared by control_loop.cpp (the callers' side) and
// loop_thread.cpp (the loop thread).
//
// Three kinds of data, by who touches them:
//  - inbox (cmd_mutex): commands posted by callers, picked up by the loop with try_lock;
//  - loop-only: everything the cycle works on, sized before the thread starts;
//  - published (snap_mutex): the Snapshot copy callers read; the loop fills it with try_lock and
//    skips a cycle's publication when a reader holds it.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "backends.hpp"
#include "kme/runtime/control_loop.hpp"
#include "measured_ring.hpp"
#include "motion_plan.hpp"

namespace kme::server {

struct ControlLoop::Impl {
  Impl(const RobotDescription& robot, std::unique_ptr<RobotHardware> hardware, LoopOptions options);

  // --- fixed at construction ---
  const RobotDescription& robot;  // the ControlLoop's copy
  std::unique_ptr<RobotHardware> hw;
  LoopOptions opt;
  std::size_t n = 0;
  double period = 0.01;
  JointLimits limits;
  std::vector<std::string> sensor_names;  // fixed by start()
  std::vector<double> rest;               // clamped rest pose (estimates before start)
  HardwareTiming timing;                  // fixed by start()
  SafeState safe;                         // fixed by start()
  std::string scheduling = "normal";      // fixed by start()

  // --- inbox: callers write, the loop takes (try_lock) ---
  struct HandCommand {
    bool dirty = false;
    bool hold = false;
    double angle = 0, strength = 0;
  };
  static constexpr std::size_t kButtonQueue = 8;
  static constexpr std::size_t kDropped = 16;
  std::mutex cmd_mutex;
  std::unique_ptr<detail::MotionPlan> pending;  // the newest plan not yet picked up
  std::unique_ptr<detail::MotionPlan> retired;  // handed back by the loop; freed by callers
  std::array<std::uint64_t, kDropped> dropped{};  // reported plans replaced before the loop saw them
  std::size_t dropped_count = 0;
  std::vector<double> inbox_stiffness;       // desired stiffness per joint
  std::vector<unsigned char> inbox_stiffness_set;  // the joints a request set since the last pick-up
  bool stiffness_dirty = false;
  std::vector<HandCommand> inbox_hand;
  bool hand_dirty = false;
  bool reset_dirty = false;  // a simulator reset asked for
  SimulatorControls::Placement reset_placement = SimulatorControls::Placement::standing;
  std::vector<double> reset_pose;  // per joint, lying in it (NaN = as it is); sized once
  bool reset_posed = false;
  bool safe_dirty = false;   // the safe state asked for (controller disconnect, shutdown)
  bool release_dirty = false;  // ... and released even where the policy is to hold (shutdown)
  std::array<detail::PendingButton, kButtonQueue> buttons;
  std::size_t button_head = 0, button_count = 0;
  std::atomic<std::uint64_t> next_id{1};
  // simulated time's controls, read by the loop every cycle
  std::atomic<bool> paused{false};
  std::atomic<double> time_factor{1.0};

  // --- loop thread only ---
  HardwareState state;
  HardwareCommand command;
  std::unique_ptr<detail::MotionPlan> active;  // the plan running or last run
  bool plan_running = false;
  std::uint64_t plan_cycles = 0;
  std::vector<double> target;      // commanded, after safety (= the previous target in safety)
  std::vector<double> velocity;    // of the commanded target, over the last cycle (a stop decelerates it)
  std::vector<double> planned;     // what the plan asks for this cycle (the last plan's end after it)
  std::vector<double> planned_before;  // what it asked for a cycle earlier (its velocity)
  std::vector<double> desired_stiffness, applied_stiffness;
  std::vector<HandCommand> hand_work;
  bool hand_work_dirty = false;
  bool reset_work = false;         // reset the simulator before the next read
  SimulatorControls::Placement reset_placement_work = SimulatorControls::Placement::standing;
  std::vector<double> reset_pose_work;  // sized once
  bool reset_posed_work = false;
  std::uint64_t advanced = 0;      // cycles that advanced the clock (not paused)
  bool was_fallen = false;
  std::string button_work;         // capacity reserved
  bool button_work_pressed = false;
  double time = 0;
  // the safe state: entered on a fault or when asked; a new command ends it. release_at is the
  // loop time when stiffness starts ramping to 0 (infinity: hold)
  bool safe_active = false;
  bool safe_work = false;      // taken from the inbox, begun this cycle
  bool force_release = false;  // shutdown of hardware that cannot hold on its own: release anyway
  double release_at = 0;
  Snapshot work;

  // --- published ---
  mutable std::mutex snap_mutex;
  Snapshot published;
  std::atomic<std::uint64_t> published_cycle{0};
  detail::MeasuredRing history;  // every cycle's measured angles, lock-free (measured_since)

  // --- thread ---
  std::thread thread;
  std::atomic<bool> running{false};  // asked to run
  std::atomic<bool> alive{false};    // the loop thread is cycling
  std::atomic<std::thread::id> loop_id{};
  bool activated = false;
  bool lock_step = false;  // start_lock_step: the caller runs the cycles (step), no thread

  // loop thread (loop_thread.cpp)
  void run() noexcept;
  bool cycle(double measured_period) noexcept;  // false: the hardware failed
  // the cycle's steps, in order (5. is the hardware's write)
  struct PlanStep {
    bool commanding = false;  // a plan gave this cycle's targets
    bool over = false;        // and reached its end
  };
  bool apply_reset(SimulatorControls* sim) noexcept;                          // 0.
  bool measure(double measured, SimulatorControls* sim, bool was_reset) noexcept;  // 1. false: failed
  void take_commands(SimulatorControls* sim) noexcept;                        // 2.
  PlanStep advance_plan(bool paused_now) noexcept;                            // 3.
  void enforce_limits(bool paused_now, const PlanStep& step) noexcept;        // 4.
  void publish_cycle(bool paused_now) noexcept;                               // 6.
  void begin_safe_state() noexcept;
  void end_safe_state() noexcept;
  bool take_inbox() noexcept;  // true: a new plan was picked up
  void record_end(std::uint64_t id, PlanEnd how) noexcept;
  void publish(bool block) noexcept;

  // callers (control_loop.cpp)
  std::uint64_t post(std::unique_ptr<detail::MotionPlan> plan);
  std::unique_ptr<detail::MotionPlan> transition(const PoseValues& values, double seconds, bool reports_end);
  std::vector<double> estimate_start() const;
};

}  // namespace kme::server
