// The loop thread. Per cycle: (a simulator reset, if asked for) -> hardware.read -> take the inbox
// (try_lock; the newest plan wins) -> advance the plan -> safety -> hardware.write -> publish a
// Snapshot (try_lock, skipped if busy).
// Nothing here allocates, throws or blocks on a lock: every buffer is sized before the thread
// starts and plans arrive fully allocated.
#include <chrono>
#include <cmath>
#include <thread>

#include "loop_impl.hpp"

namespace kme::server {

void ControlLoop::Impl::run() noexcept {
  loop_id.store(std::this_thread::get_id());
  using clock = std::chrono::steady_clock;
  const bool paced = !hw->drives_timing() && opt.time_factor > 0;
  const auto wall_period = std::chrono::duration_cast<clock::duration>(
      std::chrono::duration<double>(paced ? period / opt.time_factor : 0.0));
  constexpr int kMaxCatchUp = 3;  // cycles run back to back after an overrun, at most
  auto deadline = clock::now();
  bool ok = true;
  while (running.load(std::memory_order_acquire)) {
    ok = cycle();
    if (!ok) break;
    if (!paced) continue;
    deadline += wall_period;
    const auto now = clock::now();
    if (now > deadline) {
      ++work.overruns;  // the next cycle starts late
      if (now - deadline > kMaxCatchUp * wall_period) deadline = now;  // give up catching up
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
      record_end(active->id(), pending->kind() == detail::MotionPlan::Kind::hold ? PlanEnd::stopped
                                                                                 : PlanEnd::preempted);
    retired = std::move(active);
    active = std::move(pending);
    picked = true;
  }
  if (stiffness_dirty) {
    for (std::size_t j = 0; j < n; ++j) desired_stiffness[j] = inbox_stiffness[j];
    stiffness_dirty = false;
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

bool ControlLoop::Impl::cycle() noexcept {
  // 0. a simulator reset, between cycles: the robot stands at rest again
  const bool was_reset = reset_work && hw->reset_sim();
  reset_work = false;

  // 1. measure
  if (hw->read(time, period, state) != ReturnType::ok) return false;
  if (was_reset) {
    // command the pose it stands in now (no ramp back to the fallen one); what ran is over
    for (std::size_t j = 0; j < n; ++j)
      if (std::isfinite(state.position[j])) target[j] = limits.clamp(j, state.position[j]);
    if (plan_running) {
      plan_running = false;
      if (active->reports_end()) record_end(active->id(), PlanEnd::stopped);
    }
  }

  // 2. commands
  if (take_inbox()) {
    active->resolve(target, limits);  // from the pose commanded now: never a jump
    plan_cycles = 0;
    plan_running = active->kind() == detail::MotionPlan::Kind::move;
    work.plan_id = active->id();
    work.elapsed = 0;
    work.duration = active->duration();
  }
  if (hand_work_dirty) {
    for (std::size_t j = 0; j < n; ++j) {
      HandCommand& h = hand_work[j];
      if (!h.dirty) continue;
      if (h.hold)
        hw->hand_hold(static_cast<int>(j), h.angle, h.strength);
      else
        hw->hand_release(static_cast<int>(j));
      h.dirty = false;
    }
    hand_work_dirty = false;
  }
  if (button_work_pressed) {
    hw->press_button(button_work);
    button_work_pressed = false;
  }

  // 3. advance the plan
  bool commanding = false;
  if (plan_running) {
    ++plan_cycles;
    const double t = static_cast<double>(plan_cycles) * period;  // the first step is one period in
    const bool done = active->sample(t, planned);
    commanding = true;
    work.pose_index = active->pose_index();
    work.elapsed = t < active->duration() ? t : active->duration();
    if (done) {
      plan_running = false;
      if (active->reports_end()) record_end(active->id(), PlanEnd::completed);
    }
  }
  if (!plan_running) work.pose_index = -1;
  work.moving = plan_running;

  // 4. safety, whatever the plan says
  const double ramp_step = opt.stiffness_ramp_s > 0 ? period / opt.stiffness_ramp_s : 1.0;
  for (std::size_t j = 0; j < n; ++j) {
    // stiffness ramps towards the desired value
    double s = applied_stiffness[j];
    const double want = desired_stiffness[j];
    s = want > s + ramp_step ? s + ramp_step : (want < s - ramp_step ? s - ramp_step : want);
    applied_stiffness[j] = s;

    const double previous = target[j];
    double v = commanding ? planned[j] : previous;
    // a limp joint's target follows the measured angle, so stiffening it again holds it where it
    // is (a hand or gravity moved it) instead of snapping back
    if (s <= 0 && std::isfinite(state.position[j])) v = state.position[j];
    if (!std::isfinite(v)) v = previous;
    v = limits.clamp(j, v);
    const double step = limits.vmax[j] * period * (1 + 1e-9);  // last defence
    if (v > previous + step) v = previous + step;
    if (v < previous - step) v = previous - step;
    target[j] = v;
    command.position[j] = v;
    command.stiffness[j] = s;
  }

  // 5. command
  if (hw->write(time, period, command) != ReturnType::ok) return false;

  // 6. publish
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
  time = static_cast<double>(work.cycle) * period;  // no drift from summing periods
  publish(false);
  return true;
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
