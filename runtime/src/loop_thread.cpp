// The loop thread. Per cycle: (a simulator reset, if asked for) -> hardware.read (a fault there:
// the safe state) -> take the inbox (try_lock; the newest plan wins) -> advance the plan -> safety
// -> hardware.write -> publish a Snapshot (try_lock, skipped if busy). Timing: the wall clock
// paces the loop (a late cycle is one late cycle, never a burst), or the hardware does (read()
// blocks until its packet: lock-step); the measured period goes to the hardware. Simulated time
// can change its pace at run time (time_factor) and pause: a paused cycle runs with a zero time
// step, so commands are taken and snapshots published while nothing moves.
// Nothing here allocates, throws or blocks on a lock: every buffer is sized before the thread
// starts and plans arrive fully allocated.
#include <chrono>
#include <cmath>
#include <limits>
#include <thread>

#include "kme/interpolation/follower.hpp"
#include "loop_impl.hpp"

namespace kme::server {

void ControlLoop::Impl::run() noexcept {
  loop_id.store(std::this_thread::get_id());
  using clock = std::chrono::steady_clock;
  // who sets the pace: the hardware (read() blocks until its next packet), the wall clock (scaled
  // by the time factor), or nobody (time factor 0: cycles back to back)
  const bool hardware_paced = timing.pacing == Pacing::hardware;
  // the time factor may change at run time (set_time_factor): read every cycle
  double factor = hardware_paced ? 1.0 : time_factor.load(std::memory_order_acquire);
  auto wall_period_of = [this](double f) {
    return std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(f > 0 ? period / f : 0.0));
  };
  auto wall_period = wall_period_of(factor);
  auto deadline = clock::now();
  auto last_start = deadline;
  bool first = true;
  bool ok = true;
  while (running.load(std::memory_order_acquire)) {
    if (!hardware_paced) {
      const double want = time_factor.load(std::memory_order_acquire);
      if (want != factor) {  // a new pace: the time grid restarts now
        factor = want;
        wall_period = wall_period_of(factor);
        deadline = clock::now();
      }
    }
    const bool paced = !hardware_paced && factor > 0;
    const double scale = paced ? factor : 1.0;
    work.time_factor = factor;
    // the period this cycle covers. Real hardware gets it as measured since the previous cycle
    // began; a simulator (or ideal) gets the nominal period, so its time stays the loop's time
    // whatever the machine's load or the time factor
    const auto started = clock::now();
    double measured = period;
    if (!first) {
      const double wall = std::chrono::duration<double>(started - last_start).count() * scale;
      if (timing.real_time) measured = wall < 10 * period ? wall : 10 * period;  // a stall is not integrated at once
      work.last_period = wall;
      if (wall > work.max_period) work.max_period = wall;
    }
    first = false;
    last_start = started;

    ok = cycle(measured);
    if (!ok) break;
    if (!paced) {
      // paused and running as fast as possible: nothing advances, so do not spin
      if (work.paused && !hardware_paced) std::this_thread::sleep_for(std::chrono::duration<double>(period));
      continue;
    }
    deadline += wall_period;
    const auto now = clock::now();
    if (now > deadline) {
      // late: the next cycle starts at once and the time grid restarts from it. The periods
      // missed are not caught up, since a servo bus cannot take a burst of cycles
      ++work.overruns;
      work.missed += static_cast<std::uint64_t>((now - deadline) / wall_period);
      deadline = now;
    } else {
      std::this_thread::sleep_until(deadline);
    }
  }
  if (!ok) {
    work.hardware_failed = true;
    work.moving = false;
    hw->on_error();
    publish(true);  // the thread ends here: a blocking lock is fine
  }
  alive.store(false, std::memory_order_release);
}

// the robot holds what it has reached; a release policy lets go after the hold time
void ControlLoop::Impl::begin_safe_state() noexcept {
  // hold: every joint brakes to rest as fast as its acceleration limit allows, where that takes it
  // (once: a lasting fault calls this every cycle)
  const bool brake = plan_running || !safe_active;
  if (plan_running) {
    plan_running = false;
    if (active->reports_end()) record_end(active->id(), PlanEnd::stopped);
  }
  for (std::size_t j = 0; brake && j < n; ++j) {
    const double v = velocity[j];
    const double a = limits.amax[j];
    const double travel = v * std::fabs(v) / (2.0 * a) + 0.5 * v * period;  // the braking curve's
    planned[j] = planned_before[j] = limits.clamp(j, target[j] + travel);
  }
  // a lasting fault does not restart the hold time; a shutdown may turn a hold into a release
  if (!safe_active) {
    safe_active = true;
    work.safe_state = true;
    release_at = std::numeric_limits<double>::infinity();
  }
  const bool release = safe.kind == SafeState::Kind::release || force_release;
  if (release && release_at == std::numeric_limits<double>::infinity()) release_at = time + safe.hold_s;
}

void ControlLoop::Impl::record_end(std::uint64_t id, PlanEnd how) noexcept {
  work.ends[work.end_count % work.ends.size()] = PlanEndRecord{id, how};
  ++work.end_count;
}

// true when a new plan was picked up: then `active` is it, not yet resolved
bool ControlLoop::Impl::take_inbox() noexcept {
  if (!cmd_mutex.try_lock()) return false;  // a caller is posting: next cycle
  if (reset_dirty) {
    // taken alone: what came with it waits for the next cycle, after the reset
    reset_dirty = false;
    reset_work = true;
    reset_placement_work = reset_placement;
    reset_posed_work = reset_posed;
    std::copy(reset_pose.begin(), reset_pose.end(), reset_pose_work.begin());  // same sizes: no allocation
    cmd_mutex.unlock();
    return false;
  }
  bool picked = false;
  // the newest plan; the one it replaces goes back through `retired` and is freed by a caller.
  // Each post empties `retired`, so it is free whenever a plan is pending; if not, wait a cycle.
  if (pending && !retired) {
    for (std::size_t i = 0; i < dropped_count; ++i) record_end(dropped[i], PlanEnd::preempted);
    dropped_count = 0;
    if (active && plan_running && active->reports_end())
      record_end(active->id(), pending->kind() == detail::MotionPlan::Kind::stop ? PlanEnd::stopped
                                                                                 : PlanEnd::preempted);
    retired = std::move(active);
    active = std::move(pending);
    picked = true;
    if (active->kind() == detail::MotionPlan::Kind::move) end_safe_state();  // commanded again
  }
  if (stiffness_dirty) {
    // only the joints asked for: the others keep what a motion's pose may have set
    for (std::size_t j = 0; j < n; ++j)
      if (inbox_stiffness_set[j]) desired_stiffness[j] = inbox_stiffness[j], inbox_stiffness_set[j] = 0;
    stiffness_dirty = false;
    end_safe_state();
  }
  if (safe_dirty) {
    safe_dirty = false;
    safe_work = true;  // begun after the plan picked up now is resolved
    if (release_dirty) force_release = true;
    release_dirty = false;
  }
  if (hand_dirty) {
    for (std::size_t j = 0; j < n; ++j) {
      if (!inbox_hand[j].dirty) continue;
      hand_work[j] = inbox_hand[j];
      inbox_hand[j].dirty = false;
    }
    hand_dirty = false;
    hand_work_dirty = true;
  }
  if (button_count > 0) {
    buttons[button_head].take(button_work);
    button_head = (button_head + 1) % buttons.size();
    --button_count;
    button_work_pressed = true;
  }
  cmd_mutex.unlock();
  return picked;
}

void ControlLoop::Impl::end_safe_state() noexcept {
  safe_active = false;
  work.safe_state = false;
  work.released = false;
  force_release = false;
}

bool ControlLoop::Impl::cycle(double measured) noexcept {
  // paused (simulated time only): the cycle runs, but its clock, plans, ramps and physics stand still
  const bool paused_now = paused.load(std::memory_order_acquire);
  work.paused = paused_now;
  SimulatorControls* sim = hw->simulator();
  const bool was_reset = apply_reset(sim);
  if (!measure(measured, sim, was_reset)) return false;
  take_commands(sim);
  const PlanStep step = advance_plan(paused_now);
  enforce_limits(paused_now, step);
  if (hw->write(time, paused_now ? 0.0 : measured, command) != ReturnType::ok) return false;
  publish_cycle(paused_now);
  return true;
}

// 0. a simulator reset, between cycles: the robot stands at rest again, or lies down
bool ControlLoop::Impl::apply_reset(SimulatorControls* sim) noexcept {
  const bool was_reset =
      reset_work && sim &&
      sim->reset(reset_placement_work, reset_posed_work ? std::span<const double>(reset_pose_work) : std::span<const double>());
  reset_work = false;
  return was_reset;
}

// 1. measure; a fault the hardware survives puts the robot in its safe state; a fall is counted;
// after a reset the pose it stands in now is commanded (no ramp back to the fallen one)
bool ControlLoop::Impl::measure(double measured, SimulatorControls* sim, bool was_reset) noexcept {
  state.fault.clear();
  state.button.clear();  // keeps its capacity
  if (hw->read(time, measured, state) != ReturnType::ok) {
    if (state.fault.active) work.last_fault.assign(state.fault.view());  // capacity reserved
    return false;
  }
  if (state.fault.active) {
    ++work.fault_count;
    const std::string_view fault = state.fault.view();
    if (!same_fault(fault, work.last_fault)) work.fault_changes[work.fault_change_count++ % work.fault_changes.size()].set(fault);
    work.last_fault.assign(fault);  // capacity reserved: no allocation
    begin_safe_state();
  }
  // a fall: upright before, fallen now (lying down on request is none)
  if (sim) {
    const bool fallen = sim->fallen();
    if (fallen && !was_fallen && !was_reset) ++work.fall_count;
    was_fallen = fallen;
    work.fallen = fallen;
  }
  if (was_reset) {
    // what ran is over
    for (std::size_t j = 0; j < n; ++j) {
      if (std::isfinite(state.position[j])) target[j] = limits.clamp(j, state.position[j]);
      planned[j] = planned_before[j] = target[j];
      velocity[j] = 0.0;
    }
    if (plan_running) {
      plan_running = false;
      if (active->reports_end()) record_end(active->id(), PlanEnd::stopped);
    }
  }
  return true;
}

// 2. commands: a new plan, the safe state, the simulator's hand, a posted button press, and the
// safe state's release
void ControlLoop::Impl::take_commands(SimulatorControls* sim) noexcept {
  if (take_inbox()) {
    active->begin(target, velocity, limits, limits.amax);  // from the pose commanded now: never a jump
    for (std::size_t j = 0; j < n; ++j) planned_before[j] = target[j];
    plan_cycles = 0;
    plan_running = true;
    work.plan_id = active->id();
    // the wall clock of the cycle that took it (fleets compare starts across machines; no allocation)
    work.plan_started_wall =
        std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
    work.elapsed = 0;
    work.duration = active->duration();
  }
  if (safe_work) {
    safe_work = false;
    begin_safe_state();
  }
  if (hand_work_dirty) {
    for (std::size_t j = 0; j < n; ++j) {
      HandCommand& h = hand_work[j];
      if (!h.dirty) continue;
      if (sim && h.hold)
        sim->hand_hold(static_cast<int>(j), h.angle, h.strength);
      else if (sim)
        sim->hand_release(static_cast<int>(j));
      h.dirty = false;
    }
    hand_work_dirty = false;
  }
  // a press posted by a client counts as the robot's own (unless the robot reported one now)
  if (button_work_pressed) {
    if (state.button.empty()) state.button.assign(button_work);  // capacity reserved
    button_work_pressed = false;
  }
  // the safe state's release: after the hold time, stiffness ramps to 0 (never a jump)
  if (safe_active && !work.released && time >= release_at) {
    for (std::size_t j = 0; j < n; ++j) desired_stiffness[j] = 0.0;
    work.released = true;
  }
}

// 3. advance the plan one period
ControlLoop::Impl::PlanStep ControlLoop::Impl::advance_plan(bool paused_now) noexcept {
  PlanStep step;
  if (plan_running && !paused_now) {
    ++plan_cycles;
    const double t = static_cast<double>(plan_cycles) * period;  // the first step is one period in
    step.over = active->sample(t, planned);
    active->take_stiffness(desired_stiffness);  // a pose's stiffness, from its transition on
    step.commanding = true;
    work.pose_index = active->pose_index();
    work.elapsed = t < active->duration() ? t : active->duration();
  }
  return step;
}

// 4. safety, whatever the plan says: stiffness ramps, limp joints follow the measured angle, stiff
// ones the plan within the position, velocity and acceleration limits; the command is filled
void ControlLoop::Impl::enforce_limits(bool paused_now, const PlanStep& step) noexcept {
  const double dt = paused_now ? 0.0 : period;
  const double ramp_step = paused_now ? 0.0 : opt.stiffness_ramp_s > 0 ? dt / opt.stiffness_ramp_s : 1.0;
  bool settled = true;  // every joint at its target, at rest
  for (std::size_t j = 0; j < n; ++j) {
    // stiffness ramps towards the desired value
    double s = applied_stiffness[j];
    const double want = desired_stiffness[j];
    s = want > s + ramp_step ? s + ramp_step : (want < s - ramp_step ? s - ramp_step : want);
    applied_stiffness[j] = s;

    const double previous = target[j];
    double v;
    if (paused_now) {
      v = previous;  // paused: none moves, and each keeps its velocity for when time goes on
      settled = false;
    } else if (s <= 0 && std::isfinite(state.position[j])) {
      // a limp joint's target follows the measured angle, so stiffening it again holds it where
      // it is (a hand or gravity moved it) instead of snapping back; beyond the limits too, where
      // the follower brings it back when it is stiff again
      v = state.position[j];
      const double limit = limits.vmax[j] * dt;
      if (v > previous + limit) v = previous + limit;
      if (v < previous - limit) v = previous - limit;
      planned[j] = planned_before[j] = v;
      velocity[j] = 0.0;
    } else {
      // the plan's target (or, after it, its end) within the limits, the velocity limit and the
      // acceleration limit (kme/interpolation/follower.hpp)
      double r = planned[j];
      if (!std::isfinite(r)) r = planned[j] = previous;
      r = limits.clamp(j, r);
      const double r_before = std::isfinite(planned_before[j]) ? limits.clamp(j, planned_before[j]) : r;
      const double stop = step.commanding ? active->stop_point(j, velocity[j]) : r;
      const FollowLimits fl{limits.min[j], limits.max[j], limits.vmax[j], limits.amax[j]};
      const Followed f = follow(previous, velocity[j], r, r_before, stop, fl, period);
      settled = settled && arrived(f.position, f.velocity, r, fl.amax, period);
      v = f.position;
      velocity[j] = f.velocity;
      planned_before[j] = r;
    }
    target[j] = v;
    command.position[j] = v;
    command.stiffness[j] = s;
  }
  // a plan is over when the joints have arrived (a little after its time where the acceleration
  // limit made them lag)
  if (step.over && settled) {
    plan_running = false;
    for (std::size_t j = 0; j < n; ++j) velocity[j] = 0.0;  // arrived: at rest
    if (active->reports_end()) record_end(active->id(), PlanEnd::completed);
  }
  if (!plan_running) work.pose_index = -1;
  // moving: a plan runs, or the safe state's brake still takes a joint to rest (it ends the plan
  // at once, while the joints slow down over a few cycles)
  work.moving = plan_running || (safe_active && !settled && !paused_now);
}

// 6. publish what this cycle measured and commanded; the clock advances (unless paused)
void ControlLoop::Impl::publish_cycle(bool paused_now) noexcept {
  ++work.cycle;
  work.time = time;  // when `position` was measured
  for (std::size_t j = 0; j < n; ++j) {
    work.position[j] = state.position[j];
    work.target[j] = target[j];
    work.stiffness[j] = applied_stiffness[j];
  }
  for (std::size_t i = 0; i < work.sensors.size() && i < state.sensors.size(); ++i)
    work.sensors[i] = state.sensors[i];
  if (!state.button.empty()) {
    ++work.button_count;
    work.last_button.assign(state.button);  // capacity reserved: no allocation
  }
  history.write(work.cycle, work.time, work.position);
  if (!paused_now) ++advanced;
  time = static_cast<double>(advanced) * period;  // no drift from summing periods
  publish(false);
}

void ControlLoop::Impl::publish(bool block) noexcept {
  if (block)
    snap_mutex.lock();
  else if (!snap_mutex.try_lock())
    return;  // a reader copies the previous one: skip this cycle
  // same sizes: every vector and string assignment reuses the published storage, so this does not
  // allocate, and a field added to Snapshot is never forgotten
  published = work;
  snap_mutex.unlock();
  published_cycle.store(work.cycle, std::memory_order_release);
}

}  // namespace kme::server
