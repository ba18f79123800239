// The fixed-rate control loop that owns the robot: each cycle it reads the hardware, advances the
// transition or motion in progress, applies the safety rules, and writes targets and stiffness.
//
// Thread model: one loop thread; any other thread (the network) posts commands and reads
// snapshots. Commands take effect at the next cycle, the newest one wins, and the loop never
// blocks on them (try_lock) nor allocates or throws.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "kme/interpolation/joint_limits.hpp"
#include "kme/motion.hpp"
#include "kme/robot.hpp"
#include "kme/runtime/hardware.hpp"

namespace kme::server {

// the longest plan run_motion posts: twice the 24 h any motion's times may add up to (its ease-in
// and velocity limits may stretch it); a Bezier handle of 1e300 made one of 1e299 s
inline constexpr double max_plan_seconds = 48 * 3600;

struct LoopOptions {
  double rate_hz = 100.0;         // control rate
  double time_factor = 1.0;       // 1 = real time, 4 = four times faster, 0 = as fast as possible
  double velocity_scale = 1.0;    // fraction of each joint's max velocity the server allows
                                  // (a joint without a rating: kme::default_max_velocity)
  double stop_time_s = 0.2;       // a stop brings every joint to rest within this time
  // rad/s² for a joint whose description gives no <maxAcceleration>: no command changes a joint's
  // speed faster (kme-server --max-acceleration)
  double default_max_acceleration = kme::default_max_acceleration;
  double stiffness_ramp_s = 0.5;  // seconds for a 0 -> 1 stiffness change
  double initial_stiffness = 1.0;
  // SCHED_FIFO priority of the loop thread (1..99), 0 = normal scheduling (kme-server --rt)
  int realtime_priority = 0;
};

enum class PlanEnd { completed, stopped, preempted };

struct PlanEndRecord {
  std::uint64_t plan_id = 0;
  PlanEnd how = PlanEnd::completed;
};

// what the loop is doing, copied out for other threads (which poll it: the loop itself never
// calls out, so it cannot be slowed down by a handler)
// one cycle's measured angles, as the loop read them (ControlLoop::measured_since)
struct MeasuredSample {
  std::uint64_t cycle = 0;
  double time = 0;                 // loop time when measured, s (simulated time for sim)
  std::vector<double> position;
};

struct Snapshot {
  std::uint64_t cycle = 0;
  double time = 0;                 // loop time, seconds since start (simulated time for sim)
  std::vector<double> position;    // measured
  std::vector<double> target;      // commanded (after safety)
  std::vector<double> stiffness;   // applied (ramping)
  std::vector<double> sensors;
  // motion or transition in progress
  bool moving = false;
  std::uint64_t plan_id = 0;       // id of the plan running or last run
  double plan_started_wall = 0;    // the wall clock (s since the epoch) of the cycle that took plan_id
  int pose_index = -1;             // segment being played, -1 when idle
  double elapsed = 0, duration = 0;
  std::uint64_t overruns = 0;      // cycles that started late (each one late cycle, never a burst)
  std::uint64_t missed = 0;        // periods skipped by late cycles (not caught up)
  double last_period = 0;          // measured time between the last two cycles, s
  double max_period = 0;           // the longest so far, s
  bool hardware_failed = false;
  // the most recent plan ends: ends[(end_count - 1) % size] is the newest
  std::array<PlanEndRecord, 16> ends{};
  std::uint64_t end_count = 0;
  // robot-side button presses so far, and the name of the last one
  std::uint64_t button_count = 0;
  std::string last_button;
  // survivable hardware faults (a servo that did not answer, ...) so far, and the last one's text
  std::uint64_t fault_count = 0;
  std::string last_fault;
  // each fault that is not the same_fault as the one before it (another servo, another problem), the
  // newest fault_changes.size(): fault_changes[(fault_change_count - 1) % size] is the newest. A
  // fault seen once between two polls of the snapshot is not hidden by one that repeats every cycle
  std::array<HardwareFault, 8> fault_changes{};
  std::uint64_t fault_change_count = 0;
  // the robot is in its safe state (after a fault or a controller disconnect) until a new command
  bool safe_state = false;
  bool released = false;           // the safe state's release has begun (stiffness ramps to 0)
  // simulated time: paused (the clock, plans, ramps and physics stand still) and its pace
  bool paused = false;
  double time_factor = 1.0;
  // a simulator: the robot lies fallen now; falls so far (a fall is a change from upright to
  // fallen; lying down on request is none)
  bool fallen = false;
  std::uint64_t fall_count = 0;
};

class ControlLoop {
 public:
  ControlLoop(RobotDescription robot, std::unique_ptr<RobotHardware> hardware, LoopOptions options = {});
  ~ControlLoop();
  ControlLoop(const ControlLoop&) = delete;
  ControlLoop& operator=(const ControlLoop&) = delete;

  // configure + activate the hardware and start the loop thread
  bool start(std::string* error);
  // lock-step, for analyses that play a motion on a simulator faster than real time (kme check
  // --sim, kme robust): configure + activate as start() does, but no thread; the caller runs each
  // cycle with step(), and commands posted before a step() take effect in that cycle, so a run is
  // deterministic. The time factor, pausing and wait_cycles do not apply.
  bool start_lock_step(std::string* error);
  // one cycle on the caller's thread (after start_lock_step); false when the hardware failed (the
  // loop is then stopped, as after a hardware failure in the thread) or the loop is not lock-step
  bool step();
  // stops the loop thread at once and deactivates the hardware (which keeps its safe state)
  void stop();
  // ends as a robot should: what runs stops, the robot holds; where the backend's safe state is to
  // release, or the hardware cannot hold without the loop (LoLA), it holds for the hold time and
  // ramps stiffness to 0 first (at most `limit_s` seconds); then stop()
  void shutdown(double limit_s = 10.0);
  // the safe state after a controller disconnect: hold() and, per the backend's policy, release
  // after the hold time; a new command (plan or stiffness) ends it
  void enter_safe_state();

  const RobotDescription& robot() const { return robot_; }
  const std::vector<std::string>& sensor_names() const;
  bool supports_hand() const;       // a simulator: hand_hold / hand_release work
  bool supports_sim_reset() const;  // a simulator: reset_sim works
  // simulated time (a simulator or ideal, not real motors): set_paused and, unless the hardware
  // sets the pace, set_time_factor work
  bool supports_sim_time() const;
  double period() const;            // the loop's period in s (the hardware's own when it paces the loop)
  HardwareTiming timing() const;
  SafeState safe_state() const;
  // after start: how the loop thread is scheduled ("normal", "SCHED_FIFO priority 80", or why the
  // priority asked for was refused)
  const std::string& scheduling() const;

  // commands; each returns the id of the plan it created (for plan_ended events).
  // values are partial poses in wire order; non-finite values must be refused by the caller.
  // set_target: go to values as fast as the velocity limits allow
  std::uint64_t set_target(const PoseValues& values);
  // go_to: reach values in `seconds` (stretched by velocity limits); *planned gets the duration
  // estimated from the latest snapshot
  std::uint64_t go_to(const PoseValues& values, double seconds, double* planned = nullptr);
  // play poses [from, end) of a motion (its kinds and handles) with a time scale, from the pose
  // reached now: an ease-in to pose `from` within approach_scale x the velocity limits, then on
  // returns the plan's id, or 0 (nothing posted, *planned says how long) when the robot's velocity
  // limits stretch it beyond max_plan_seconds
  std::uint64_t run_motion(const Motion& motion, double scale, std::size_t from, double* planned = nullptr,
                           double approach_scale = kme::default_approach_scale);
  // stop whatever runs: every joint decelerates to rest within stop_time_s, then holds
  std::uint64_t hold();
  // stiffness targets (ramped): joint index, or -1 for all
  void set_stiffness(int joint, double value);
  // simulator hand (applied by the loop thread at the next cycle)
  void hand_hold(int joint, double angle, double strength);
  void hand_release(int joint);  // -1: all
  void press_button(const std::string& name);
  // simulator: stand the robot up at its rest pose again, or lay it face up / face down / on a
  // side with its joints as they are, or in `pose` (a lying placement only; unset joints as they
  // are) (between cycles, soon); what runs stops as with hold(), the targets become the measured
  // pose, stiffness stays. false (nothing done) when the backend has no simulator, or for a pose
  // with `standing`
  bool reset_sim(SimulatorControls::Placement placement = SimulatorControls::Placement::standing,
                 const PoseValues* pose = nullptr);
  // simulated time: paused, the loop keeps cycling (commands are taken, snapshots published) but
  // its clock, the plans, the stiffness ramps and the physics stand still until resumed. false
  // (nothing done) where !supports_sim_time()
  bool set_paused(bool paused);
  // simulated time: the pace at run time, 1 = real time, 0.25 = four times slower; 0 < factor <=
  // 100. false (nothing done) where !supports_sim_time(), the hardware sets the pace, or the
  // factor is outside that range
  bool set_time_factor(double factor);
  static constexpr double kMaxTimeFactor = 100.0;
  // the slowest pace: a thousand times slower than real time (a 100 Hz cycle every 10 s). Slower
  // ones overflowed the loop's period (1e-12: the chrono cast; 1e-11: a sleep of 31 years that
  // SIGTERM could not end)
  static constexpr double kMinTimeFactor = 1e-3;

  Snapshot snapshot() const;
  // every cycle's measured angles after cycle `after` that the loop still holds (the last 512
  // cycles), oldest first, appended to out; returns the newest cycle looked at. *lost (if given)
  // grows by the cycles overwritten before this read. Thread-safe; never slows the loop
  std::uint64_t measured_since(std::uint64_t after, std::vector<MeasuredSample>& out, std::uint64_t* lost = nullptr) const;
  // the simulator's whole state for a viewer (RobotHardware::copy_sim_state); thread-safe, never
  // slows the loop; false on backends without a simulator
  bool copy_sim_state(std::vector<double>& qpos, double& time) const;
  // lock-step for tests: when time_factor == 0 the loop runs freely; wait_cycles blocks the caller
  // until n more cycles have run (and been published); returns at once when the loop is not
  // running or has stopped on a hardware failure
  void wait_cycles(std::uint64_t n) const;
  // the loop thread's id (default-constructed when not running), e.g. for allocation checks
  std::thread::id loop_thread_id() const;

 private:
  struct Impl;
  RobotDescription robot_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace kme::server
