// recorder.cpp - recording by demonstration: limp joints, stamped samples, stiffness back safely.
#include "kme/client/recorder.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <thread>

#include "client_internal.hpp"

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

Recorder::Recorder(Connection& connection, std::vector<std::string> joints)
    : c_(connection), joints_(std::move(joints)) {}

Status Recorder::start(const std::vector<int>& recorded, double rate) {
  if (started_) return make_error(Error::Kind::invalid, "this recorder has already recorded; make a new one");
  if (!(rate > 0 && rate <= 100)) return make_error(Error::Kind::invalid, "the rate must be more than 0 and at most 100 Hz");
  if (recorded.empty()) return make_error(Error::Kind::invalid, "no joint to record");
  for (int j : recorded)
    if (j < 0 || static_cast<std::size_t>(j) >= joints_.size())
      return make_error(Error::Kind::invalid, "joint index " + std::to_string(j) + " is not one of the robot's");
  recorded_ = recorded;
  rate_ = rate;
  if (auto s = c_.take_control(); !s) return s;
  auto stiffness = c_.get_stiffness();
  if (!stiffness) return stiffness.error();
  if (stiffness->size() != joints_.size())
    return make_error(Error::Kind::protocol, "get_stiffness gave " + std::to_string(stiffness->size()) + " values for " +
                                                 std::to_string(joints_.size()) + " joints");
  stiffness_before_ = *stiffness;
  if (auto st = c_.status(); st && st->rate > 0) loop_period_ = 1.0 / st->rate;
  // the server's own clock on every sample, from now on
  auto sub = c_.request("subscribe%pose%" + number(rate) + "%stamped");
  if (!sub) return sub.error();
  if (sub->is_error) return server_error(*sub);
  started_ = true;
  // the chosen joints limp (the server ramps them); a hand moves them from now on
  for (int j : recorded_)
    if (auto s = c_.stiffness_joint(joints_[static_cast<std::size_t>(j)], 0.0); !s) return s;
  return Done{};
}

void Recorder::take(const protocol::Message& m) {
  if (event_kind(m) == "button") {
    button_ = true;
    return;
  }
  auto p = as_stamped_pose(m);
  if (!p || p->values.size() != joints_.size() || finished_) return;
  if (!samples_.times.empty() && p->time <= samples_.times.back()) return;
  std::vector<double> row(joints_.size(), std::numeric_limits<double>::quiet_NaN());
  for (int j : recorded_) row[static_cast<std::size_t>(j)] = p->values[static_cast<std::size_t>(j)];
  samples_.times.push_back(p->time);
  samples_.rows.push_back(std::move(row));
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
  auto off = c_.request("subscribe%pose%0");
  if (auto events = c_.poll_events(Millis(0)); events)
    for (const auto& m : *events) take(m);
  finished_ = true;
  if (!off) return off.error();
  // stiffness comes back only where the server holds each joint where it is
  const auto deadline = std::chrono::steady_clock::now() + hold_timeout;
  auto last_said = std::chrono::steady_clock::now() - std::chrono::seconds(2);
  std::string waiting;
  for (;;) {
    auto pose = c_.get_pose();
    if (!pose) return pose.error();
    auto target = c_.get_target();
    if (!target) return target.error();
    const auto gap = hold_gap(*pose, *target, recorded_, hold_tolerance);
    if (!gap) break;
    waiting = joints_[static_cast<std::size_t>(gap->joint)];
    const double off_by = gap->off_by;
    const auto now = std::chrono::steady_clock::now();
    if (now >= deadline)
      return make_error(Error::Kind::timeout, waiting + " is " + number(std::round(off_by * 1000) / 1000) +
                                                  " rad from where the robot would hold it; it stays limp "
                                                  "(hold it still, or let it rest, and make it stiff again)");
    if (say && now - last_said >= std::chrono::seconds(1)) {
      say("waiting for " + waiting + " (" + number(std::round(off_by * 1000) / 1000) +
          " rad from its hold) before it is made stiff again");
      last_said = now;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  for (int j : recorded_) {
    const auto k = static_cast<std::size_t>(j);
    if (auto s = c_.stiffness_joint(joints_[k], stiffness_before_[k]); !s) return s;
  }
  return Done{};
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
