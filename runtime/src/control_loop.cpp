// ControlLoop: the callers' side. Commands become plans here (allocation is fine in the caller's
// thread) and are handed to the loop thread through the inbox; see loop_thread.cpp for the cycle.
#include "kme/runtime/control_loop.hpp"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>

#include <pthread.h>
#include <sched.h>

#include "kme/numbers.hpp"
#include "loop_impl.hpp"

namespace kme::server {

using detail::MotionPlan;

ControlLoop::Impl::Impl(const RobotDescription& robot_ref, std::unique_ptr<RobotHardware> hardware,
                        LoopOptions options)
    : robot(robot_ref), hw(std::move(hardware)), opt(options), n(robot_ref.size()) {
  period = opt.rate_hz > 0 && std::isfinite(opt.rate_hz) ? 1.0 / opt.rate_hz : 0.01;
  // limits, velocity limits (the velocity scale applied) and shared motors, as libkme plays them
  limits = joint_limits(robot, opt.velocity_scale > 0 && std::isfinite(opt.velocity_scale) ? opt.velocity_scale : 1.0,
                        opt.default_max_acceleration);
  rest = limits.rest;
  const double s0 = std::isfinite(opt.initial_stiffness) ? std::clamp(opt.initial_stiffness, 0.0, 1.0) : 1.0;
  inbox_stiffness.assign(n, s0);
  inbox_stiffness_set.assign(n, 0);  // start() takes them all
  inbox_hand.assign(n, HandCommand{});
  reset_pose.assign(n, std::numeric_limits<double>::quiet_NaN());
  reset_pose_work = reset_pose;
  time_factor.store(opt.time_factor);
}

ControlLoop::ControlLoop(RobotDescription robot, std::unique_ptr<RobotHardware> hardware, LoopOptions options)
    : robot_(std::move(robot)), impl_(std::make_unique<Impl>(robot_, std::move(hardware), options)) {}

ControlLoop::~ControlLoop() { stop(); }

bool ControlLoop::start(std::string* error) {
  Impl& m = *impl_;
  auto fail = [&](const std::string& message) {
    if (error) *error = message;
    return false;
  };
  if (m.alive.load() || m.thread.joinable() || m.activated) return fail("control loop: already started");
  if (!m.hw) return fail("control loop: no hardware");
  if (!(m.opt.rate_hz > 0) || !std::isfinite(m.opt.rate_hz)) return fail("control loop: rate_hz must be > 0");
  if (!(m.opt.time_factor == 0 || (m.opt.time_factor >= kMinTimeFactor && m.opt.time_factor <= kMaxTimeFactor)))
    return fail("control loop: the time factor must be 0 (as fast as possible) or " + format_double(kMinTimeFactor) + " .. " +
                format_double(kMaxTimeFactor) + " (1 = real time), not " + format_double(m.opt.time_factor));
  if (!(m.opt.velocity_scale > 0) || !std::isfinite(m.opt.velocity_scale))
    return fail("control loop: velocity_scale must be > 0");
  if (!(m.opt.default_max_acceleration > 0) || !std::isfinite(m.opt.default_max_acceleration))
    return fail("control loop: the default acceleration limit must be > 0 rad/s²");
  if (m.n == 0) return fail("control loop: robot '" + robot_.name + "' has no joints");

  std::string why;
  if (m.hw->on_configure(robot_, robot_.hardware_for(m.hw->name()), &why) != ReturnType::ok)
    return fail(why.empty() ? "hardware " + m.hw->name() + ": configure failed" : why);
  m.timing = m.hw->timing();
  m.safe = m.hw->safe_state();
  if (m.timing.real_time && m.opt.time_factor != 1.0)
    return fail("the " + m.hw->name() + " backend moves real motors: the time factor must be 1 (not " +
                std::to_string(m.opt.time_factor) + ")");
  // hardware that sets the pace also sets the period (LoLA: 12 ms)
  if (m.timing.pacing == Pacing::hardware && m.timing.period > 0 && std::isfinite(m.timing.period))
    m.period = m.timing.period;
  if (!m.hw->check_period(m.period, &why)) return fail(why);
  m.sensor_names = m.hw->sensor_names();
  const std::size_t n = m.n, ns = m.sensor_names.size();
  m.state.position.assign(n, 0.0);
  m.state.velocity.assign(n, 0.0);
  m.state.sensors.assign(ns, 0.0);
  m.state.button.reserve(detail::PendingButton::kMax + 1);
  m.command.position.assign(n, 0.0);
  m.command.stiffness.assign(n, 0.0);
  if (m.hw->on_activate(&why) != ReturnType::ok)
    return fail(why.empty() ? "hardware " + m.hw->name() + ": activate failed" : why);
  m.activated = true;
  // the first commanded pose is the measured one, even outside the limits: the follower brings
  // such a joint back within them at its velocity and acceleration limits (never a jump)
  if (m.hw->read(0.0, m.period, m.state) != ReturnType::ok) {
    m.hw->on_deactivate();
    m.activated = false;
    return fail("hardware " + m.hw->name() + ": first read failed");
  }
  m.target.resize(n);
  for (std::size_t j = 0; j < n; ++j) {
    const double q = m.state.position[j];
    m.target[j] = std::isfinite(q) ? q : m.rest[j];
  }
  m.planned = m.target;
  m.planned_before = m.target;
  m.velocity.assign(n, 0.0);
  {
    std::lock_guard lock(m.cmd_mutex);
    m.desired_stiffness = m.inbox_stiffness;  // applied from the start, not ramped from 0
    m.stiffness_dirty = false;
    std::fill(m.inbox_stiffness_set.begin(), m.inbox_stiffness_set.end(), 0);
  }
  m.applied_stiffness = m.desired_stiffness;
  m.hand_work.assign(n, Impl::HandCommand{});
  m.reset_work = false;
  m.button_work.reserve(detail::PendingButton::kMax + 1);
  m.state.button.clear();
  m.time = 0;
  m.advanced = 0;
  m.time_factor.store(m.opt.time_factor);
  {
    const SimulatorControls* sim = m.hw->simulator();
    m.was_fallen = sim && sim->fallen();
  }
  m.safe_active = m.safe_work = m.force_release = false;
  m.release_at = std::numeric_limits<double>::infinity();

  Snapshot& w = m.work;
  w = Snapshot{};
  w.position = m.state.position;
  w.target = m.target;
  w.stiffness = m.applied_stiffness;
  w.sensors = m.state.sensors;
  w.paused = m.paused.load();
  w.time_factor = m.opt.time_factor;
  w.fallen = m.was_fallen;
  w.last_button.reserve(detail::PendingButton::kMax + 1);
  w.last_fault.reserve(HardwareFault::kMax + 1);
  {
    std::lock_guard lock(m.snap_mutex);
    m.published = w;
    m.published.last_button.reserve(detail::PendingButton::kMax + 1);
    m.published.last_fault.reserve(HardwareFault::kMax + 1);
  }
  m.published_cycle.store(0);
  m.history.size(n);

  if (m.lock_step) return true;  // the caller cycles (step)
  m.running.store(true, std::memory_order_release);
  m.alive.store(true, std::memory_order_release);
  m.thread = std::thread([&m] { m.run(); });
  m.scheduling = "normal";
  if (m.opt.realtime_priority > 0) {
    // real-time priority for the loop thread only (the network and clients stay normal)
    sched_param param{};
    const int lo = sched_get_priority_min(SCHED_FIFO), hi = sched_get_priority_max(SCHED_FIFO);
    param.sched_priority = std::clamp(m.opt.realtime_priority, lo, hi);
    const int rc = pthread_setschedparam(m.thread.native_handle(), SCHED_FIFO, &param);
    if (rc == 0)
      m.scheduling = "SCHED_FIFO priority " + std::to_string(param.sched_priority);
    else if (rc == EPERM)
      m.scheduling = "normal: SCHED_FIFO was refused (not permitted: run as root, give the program CAP_SYS_NICE "
                     "with 'sudo setcap cap_sys_nice+ep kme-server', or allow an rtprio in "
                     "/etc/security/limits.conf)";
    else
      m.scheduling = std::string("normal: SCHED_FIFO was refused (") + std::strerror(rc) + ")";
  }
  return true;
}

bool ControlLoop::start_lock_step(std::string* error) {
  impl_->lock_step = true;
  if (start(error)) return true;
  impl_->lock_step = false;
  return false;
}

bool ControlLoop::step() {
  Impl& m = *impl_;
  if (!m.lock_step || !m.activated || m.work.hardware_failed) return false;
  if (m.cycle(m.period)) return true;
  // as the thread ends on a hardware failure
  m.work.hardware_failed = true;
  m.work.moving = false;
  m.hw->on_error();
  m.publish(true);
  return false;
}

void ControlLoop::shutdown(double limit_s) {
  Impl& m = *impl_;
  if (!m.alive.load()) return stop();
  const bool release = m.safe.kind == SafeState::Kind::release || !m.safe.holds_unattended;
  hold();
  if (!release) {
    wait_cycles(2);  // the hold is commanded before the hardware is left alone
    return stop();
  }
  {
    std::lock_guard lock(m.cmd_mutex);
    m.safe_dirty = true;
    m.release_dirty = true;
  }
  // hold for the hold time, then stiffness ramps to 0; the loop keeps running until it is there
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::duration<double>(limit_s);
  while (m.alive.load() && std::chrono::steady_clock::now() < give_up) {
    const Snapshot s = snapshot();
    const bool limp = s.released && std::all_of(s.stiffness.begin(), s.stiffness.end(), [](double v) { return v <= 0; });
    if (limp) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  wait_cycles(1);  // stiffness 0 has been written
  stop();
}

void ControlLoop::enter_safe_state() {
  Impl& m = *impl_;
  hold();
  std::lock_guard lock(m.cmd_mutex);
  m.safe_dirty = true;
}

void ControlLoop::stop() {
  Impl& m = *impl_;
  m.running.store(false, std::memory_order_release);
  if (m.thread.joinable()) m.thread.join();
  m.alive.store(false);
  m.loop_id.store(std::thread::id{});
  if (m.activated) {
    m.hw->on_deactivate();
    m.activated = false;
  }
  m.lock_step = false;
}

const std::vector<std::string>& ControlLoop::sensor_names() const { return impl_->sensor_names; }

bool ControlLoop::supports_hand() const { return impl_->hw && impl_->hw->simulator(); }

bool ControlLoop::supports_sim_reset() const { return impl_->hw && impl_->hw->simulator(); }

bool ControlLoop::supports_sim_time() const { return impl_->hw && !impl_->hw->timing().real_time; }

double ControlLoop::period() const { return impl_->period; }

HardwareTiming ControlLoop::timing() const { return impl_->hw ? impl_->hw->timing() : HardwareTiming{}; }

SafeState ControlLoop::safe_state() const { return impl_->hw ? impl_->hw->safe_state() : SafeState{}; }

const std::string& ControlLoop::scheduling() const { return impl_->scheduling; }

std::thread::id ControlLoop::loop_thread_id() const { return impl_->loop_id.load(); }

// --- commands ---

std::uint64_t ControlLoop::Impl::post(std::unique_ptr<MotionPlan> plan) {
  const std::uint64_t id = plan->id();
  std::unique_ptr<MotionPlan> dropped_plan, old;
  {
    std::lock_guard lock(cmd_mutex);
    dropped_plan = std::move(pending);  // never picked up: superseded before it started
    if (dropped_plan && dropped_plan->reports_end()) {
      if (dropped_count == dropped.size()) {  // keep the newest
        for (std::size_t i = 1; i < dropped.size(); ++i) dropped[i - 1] = dropped[i];
        --dropped_count;
      }
      dropped[dropped_count++] = dropped_plan->id();
    }
    // a move commanded after a safe-state request that the loop has not taken yet supersedes it:
    // else both land in one cycle and the hold would stop the move just accepted (a shutdown's
    // release is never superseded)
    if (plan->kind() == MotionPlan::Kind::move && !release_dirty) safe_dirty = false;
    pending = std::move(plan);
    old = std::move(retired);
  }
  return id;  // dropped_plan and old are freed here, outside the lock
}

std::vector<double> ControlLoop::Impl::estimate_start() const {
  std::lock_guard lock(snap_mutex);
  if (published.target.size() == n) return published.target;
  return rest;
}

namespace {

// a motion of one pose, reached from wherever the robot is (set_target, go_to)
Motion one_pose(const PoseValues& values, double seconds) {
  Motion m;
  Pose p;
  p.values = values;
  p.time = seconds;
  m.poses.push_back(std::move(p));
  return m;
}

}  // namespace

std::unique_ptr<MotionPlan> ControlLoop::Impl::transition(const PoseValues& values, double seconds, bool reports_end) {
  return MotionPlan::move(next_id++, PreparedMotion(one_pose(values, seconds), limits), reports_end);
}

std::uint64_t ControlLoop::set_target(const PoseValues& values) {
  Impl& m = *impl_;
  return m.post(m.transition(values, 0.0, false));  // as fast as the velocity limits allow
}

std::uint64_t ControlLoop::go_to(const PoseValues& values, double seconds, double* planned) {
  Impl& m = *impl_;
  auto plan = m.transition(values, seconds, true);
  if (planned) *planned = plan->estimate_duration(m.estimate_start());
  return m.post(std::move(plan));
}

std::uint64_t ControlLoop::run_motion(const Motion& motion, double scale, std::size_t from, double* planned,
                                      double approach_scale) {
  Impl& m = *impl_;
  if (!(scale > 0) || !std::isfinite(scale)) scale = 1.0;
  if (!(approach_scale > 0) || !std::isfinite(approach_scale) || approach_scale > 1) approach_scale = default_approach_scale;
  PrepareOptions o;
  o.first = from;
  o.time_scale = scale;
  o.first_scale = approach_scale;
  auto plan = MotionPlan::move(m.next_id++, PreparedMotion(motion, m.limits, o), true);
  plan->set_stiffness(motion);  // the poses' stiffness, from the transition into each on
  const double estimate = plan->estimate_duration(m.estimate_start());
  if (planned) *planned = estimate;
  // stretched beyond what any motion may last (or forever): not played at all, not even a cycle
  if (!(estimate <= max_plan_seconds)) return 0;
  return m.post(std::move(plan));
}

std::uint64_t ControlLoop::hold() {
  Impl& m = *impl_;
  return m.post(MotionPlan::stop(m.next_id++, m.n, m.opt.stop_time_s));
}

void ControlLoop::set_stiffness(int joint, double value) {
  Impl& m = *impl_;
  if (!std::isfinite(value)) return;
  value = std::clamp(value, 0.0, 1.0);
  std::lock_guard lock(m.cmd_mutex);
  if (joint == -1) {
    for (double& s : m.inbox_stiffness) s = value;
    for (auto& set : m.inbox_stiffness_set) set = 1;
  } else if (joint >= 0 && static_cast<std::size_t>(joint) < m.n) {
    m.inbox_stiffness[static_cast<std::size_t>(joint)] = value;
    m.inbox_stiffness_set[static_cast<std::size_t>(joint)] = 1;
  } else {
    return;
  }
  m.stiffness_dirty = true;
}

void ControlLoop::hand_hold(int joint, double angle, double strength) {
  Impl& m = *impl_;
  if (joint < 0 || static_cast<std::size_t>(joint) >= m.n || !std::isfinite(angle) || !std::isfinite(strength))
    return;
  std::lock_guard lock(m.cmd_mutex);
  m.inbox_hand[static_cast<std::size_t>(joint)] = Impl::HandCommand{true, true, angle, std::clamp(strength, 0.0, 1.0)};
  m.hand_dirty = true;
}

void ControlLoop::hand_release(int joint) {
  Impl& m = *impl_;
  std::lock_guard lock(m.cmd_mutex);
  if (joint == -1) {
    for (auto& h : m.inbox_hand) h = Impl::HandCommand{true, false, 0, 0};
  } else if (joint >= 0 && static_cast<std::size_t>(joint) < m.n) {
    m.inbox_hand[static_cast<std::size_t>(joint)] = Impl::HandCommand{true, false, 0, 0};
  } else {
    return;
  }
  m.hand_dirty = true;
}

void ControlLoop::press_button(const std::string& name) {
  Impl& m = *impl_;
  std::lock_guard lock(m.cmd_mutex);
  if (m.button_count == m.buttons.size()) return;  // a burst beyond the queue: dropped
  m.buttons[(m.button_head + m.button_count) % m.buttons.size()].press(name);
  ++m.button_count;
}

bool ControlLoop::reset_sim(SimulatorControls::Placement placement, const PoseValues* pose) {
  Impl& m = *impl_;
  if (!supports_sim_reset()) return false;
  if (pose && placement == SimulatorControls::Placement::standing) return false;
  hold();  // ends what runs or waits, like stop
  std::lock_guard lock(m.cmd_mutex);
  m.reset_dirty = true;
  m.reset_placement = placement;
  m.reset_posed = pose != nullptr;
  if (pose)
    for (std::size_t j = 0; j < m.n; ++j)
      m.reset_pose[j] = j < pose->size() && (*pose)[j] && std::isfinite(*(*pose)[j])
                            ? *(*pose)[j]
                            : std::numeric_limits<double>::quiet_NaN();
  return true;
}

bool ControlLoop::set_paused(bool paused) {
  if (!supports_sim_time()) return false;
  impl_->paused.store(paused, std::memory_order_release);
  return true;
}

bool ControlLoop::set_time_factor(double factor) {
  if (!supports_sim_time() || impl_->hw->timing().pacing == Pacing::hardware) return false;
  if (!(factor >= kMinTimeFactor) || !(factor <= kMaxTimeFactor)) return false;
  impl_->time_factor.store(factor, std::memory_order_release);
  return true;
}

// --- observing ---

Snapshot ControlLoop::snapshot() const {
  std::lock_guard lock(impl_->snap_mutex);
  return impl_->published;
}

std::uint64_t ControlLoop::measured_since(std::uint64_t after, std::vector<MeasuredSample>& out, std::uint64_t* lost) const {
  return impl_->history.read(after, out, lost);
}

bool ControlLoop::copy_sim_state(std::vector<double>& qpos, double& time) const {
  const SimulatorControls* sim = impl_->hw ? impl_->hw->simulator() : nullptr;
  return sim && sim->copy_state(qpos, time);
}

void ControlLoop::wait_cycles(std::uint64_t count) const {
  const Impl& m = *impl_;
  const std::uint64_t goal = m.published_cycle.load(std::memory_order_acquire) + count;
  int spins = 0;
  while (m.published_cycle.load(std::memory_order_acquire) < goal) {
    if (!m.alive.load(std::memory_order_acquire)) return;  // stopped or failed: it will not come
    if (++spins < 64)
      std::this_thread::yield();
    else
      std::this_thread::sleep_for(std::chrono::microseconds(50));
  }
}

}  // namespace kme::server
