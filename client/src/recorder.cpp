// recorder.cpp - recording by demonstration: limp joints, stamped samples, stiffness back safely.
#include "kme/client/recorder.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <thread>

#include "client_internal.hpp"
#include "kme/transform.hpp"

namespace kme::client {

using detail::make_error;
using detail::number;
using detail::server_error;

std::optional<StampedPose> as_stamped_pose(const protocol::Message& m) {
  auto v = as_joint_values(m, "pose_at");
  if (!v || v->empty()) return std::nullopt;
  StampedPose p;
  p.time = v->front();
  p.values.assign(v->begin() + 1, v->end());
  return p;
}

Result<RecordStart> start_recording(Connection& c, const std::vector<int>& recorded, double rate) {
  if (!(rate > 0 && rate <= 100)) return make_error(Error::Kind::invalid, "the rate must be more than 0 and at most 100 Hz");
  if (recorded.empty()) return make_error(Error::Kind::invalid, "no joint to record");
  const std::size_t joints = c.info().joints.size();
  for (int j : recorded)
    if (j < 0 || static_cast<std::size_t>(j) >= joints)
      return make_error(Error::Kind::invalid, "joint index " + std::to_string(j) + " is not one of the robot's");
  if (auto s = c.take_control(); !s) return s.error();
  auto stiffness = c.get_stiffness();
  if (!stiffness) return stiffness.error();
  if (stiffness->size() != joints)
    return make_error(Error::Kind::protocol, "get_stiffness gave " + std::to_string(stiffness->size()) + " values for " +
                                                 std::to_string(joints) + " joints");
  RecordStart out;
  out.stiffness_before = *stiffness;
  if (auto st = c.status(); st && st->rate > 0) out.loop_period = 1.0 / st->rate;
  // the server's own clock on every sample, from now on
  auto sub = c.request("subscribe%pose%" + number(rate) + "%stamped");
  if (!sub) return sub.error();
  if (sub->is_error) return server_error(*sub);
  return out;
}

Status make_limp(Connection& c, const std::vector<int>& recorded) {
  const auto& names = c.info().joints;
  for (int j : recorded)
    if (auto s = c.stiffness_joint(names.at(static_cast<std::size_t>(j)), 0.0); !s) return s;
  return Done{};
}

Status stop_samples(Connection& c, double resume_hz) {
  auto r = c.request("subscribe%pose%" + number(resume_hz > 0 ? resume_hz : 0.0));
  if (!r) return r.error();
  if (r->is_error) return server_error(*r);
  return Done{};
}

Result<std::optional<HoldGap>> check_hold(Connection& c, const std::vector<int>& recorded, double tolerance) {
  auto pose = c.get_pose();
  if (!pose) return pose.error();
  auto target = c.get_target();
  if (!target) return target.error();
  return hold_gap(*pose, *target, recorded, tolerance);
}

Status restore_stiffness(Connection& c, const std::vector<int>& recorded, const std::vector<double>& before) {
  const auto& names = c.info().joints;
  for (int j : recorded) {
    const auto k = static_cast<std::size_t>(j);
    if (k >= before.size() || k >= names.size()) continue;
    if (auto s = c.stiffness_joint(names[k], before[k]); !s) return s;
  }
  return Done{};
}

namespace {
std::string rad_text(double v) { return number(std::round(v * 1000) / 1000); }
}  // namespace

std::string hold_wait_text(const std::string& joint, double off_by) {
  return "waiting for " + joint + " (" + rad_text(off_by) + " rad from its hold) before it is made stiff again";
}

std::string stays_limp_text(const std::string& joint, double off_by) {
  return joint + " is " + rad_text(off_by) +
         " rad from where the robot would hold it; it stays limp (hold it still, or let it rest, and make it stiff again)";
}

bool append_sample(JointSamples& samples, const StampedPose& pose, const std::vector<int>& recorded,
                   std::size_t joints) {
  if (pose.values.size() != joints) return false;
  if (!samples.times.empty() && pose.time <= samples.times.back()) return false;
  std::vector<double> row(joints, std::numeric_limits<double>::quiet_NaN());
  for (int j : recorded)
    if (j >= 0 && static_cast<std::size_t>(j) < joints) row[static_cast<std::size_t>(j)] = pose.values[static_cast<std::size_t>(j)];
  samples.times.push_back(pose.time);
  samples.rows.push_back(std::move(row));
  return true;
}

ReducedMotion recorded_motion(const JointSamples& samples, const RobotDescription& robot, double tolerance,
                              Diagnostics* clamped, double first_pose_time) {
  if (samples.times.size() < 2) {
    ReducedMotion none;
    none.samples = samples.times.size();
    none.motion.robot = robot.name;
    none.motion.joints = robot.joint_names();
    return none;
  }
  JointSamples shifted = samples;
  const double first = shifted.times.front();
  for (double& t : shifted.times) t = t - first + first_pose_time;
  ReducedMotion reduced = reduce_to_keyframes(shifted, robot.joint_names(), tolerance, ReduceOptions{});  // spline where fewer
  reduced.motion.robot = robot.name;
  reduced.motion = clamp_to_limits(reduced.motion, robot, clamped);
  return reduced;
}

Recorder::Recorder(Connection& connection, std::vector<std::string> joints)
    : c_(connection), joints_(std::move(joints)) {}

Status Recorder::start(const std::vector<int>& recorded, double rate) {
  if (started_) return make_error(Error::Kind::invalid, "this recorder has already recorded; make a new one");
  auto begun = start_recording(c_, recorded, rate);
  if (!begun) return begun.error();
  recorded_ = recorded;
  rate_ = rate;
  stiffness_before_ = begun->stiffness_before;
  loop_period_ = begun->loop_period;
  started_ = true;
  return make_limp(c_, recorded_);
}

void Recorder::take(const protocol::Message& m) {
  if (event_kind(m) == "button") {
    button_ = true;
    return;
  }
  if (finished_) return;
  if (auto p = as_stamped_pose(m)) append_sample(samples_, *p, recorded_, joints_.size());
}

Status Recorder::poll(Millis timeout) {
  if (!recording()) return make_error(Error::Kind::invalid, "not recording");
  auto events = c_.poll_events(timeout);
  if (!events) return events.error();
  for (const auto& m : *events) take(m);
  return Done{};
}

Status Recorder::finish(Millis hold_timeout, const std::function<void(const std::string&)>& say) {
  if (!recording()) return make_error(Error::Kind::invalid, "not recording");
  // the samples stop (those already on their way are kept)
  const Status off = stop_samples(c_);
  if (auto events = c_.poll_events(Millis(0)); events)
    for (const auto& m : *events) take(m);
  finished_ = true;
  if (!off) return off;
  // stiffness comes back only where the server holds each joint where it is
  const auto deadline = std::chrono::steady_clock::now() + hold_timeout;
  auto last_said = std::chrono::steady_clock::now() - std::chrono::seconds(2);
  for (;;) {
    auto gap = check_hold(c_, recorded_, hold_tolerance);
    if (!gap) return gap.error();
    if (!*gap) break;
    const std::string& waiting = joints_[static_cast<std::size_t>((*gap)->joint)];
    const auto now = std::chrono::steady_clock::now();
    if (now >= deadline) return make_error(Error::Kind::timeout, stays_limp_text(waiting, (*gap)->off_by));
    if (say && now - last_said >= std::chrono::seconds(1)) {
      say(hold_wait_text(waiting, (*gap)->off_by));
      last_said = now;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return restore_stiffness(c_, recorded_, stiffness_before_);
}

RecordTiming record_timing(const std::vector<double>& times, double period) {
  RecordTiming t;
  t.samples = times.size();
  t.period = period;
  if (times.size() < 2) return t;
  t.duration = times.back() - times.front();
  double sum = 0;
  std::size_t even = 0;
  for (std::size_t i = 1; i < times.size(); ++i) {
    const double gap = times[i] - times[i - 1];
    t.largest_gap = std::max(t.largest_gap, gap);
    if (gap > 1.5 * period) {
      t.dropped += static_cast<std::size_t>(std::lround(gap / period)) - 1;
      continue;
    }
    sum += (gap - period) * (gap - period);
    ++even;
  }
  t.jitter_rms = even ? std::sqrt(sum / static_cast<double>(even)) : 0;
  return t;
}

std::optional<HoldGap> hold_gap(const std::vector<double>& measured, const std::vector<double>& target,
                                const std::vector<int>& recorded, double tolerance) {
  std::optional<HoldGap> worst;
  for (int j : recorded) {
    const auto k = static_cast<std::size_t>(j);
    if (j < 0 || k >= measured.size() || k >= target.size()) continue;
    const double d = std::fabs(measured[k] - target[k]);
    if (d > tolerance && (!worst || d > worst->off_by)) worst = HoldGap{j, d};
  }
  return worst;
}

RecordTiming Recorder::timing() const { return record_timing(samples_.times, std::max(1.0 / rate_, loop_period_)); }

}  // namespace kme::client
