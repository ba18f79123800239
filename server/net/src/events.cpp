// Every 10 ms: what changed in the control loop becomes events for the sessions.
#include <algorithm>

#include "kme/numbers.hpp"
#include "net_internal.hpp"

namespace kme::server {

namespace {

const char* end_word(PlanEnd how) {
  switch (how) {
    case PlanEnd::completed: return "completed";
    case PlanEnd::stopped: return "stopped";
    case PlanEnd::preempted: return "preempted";
  }
  return "completed";
}

// the time between two events of a stream at `hz` (> 0); a rate so low that the period would not
// fit (subscribe%pose%1e-300) waits a century, which is never
std::chrono::nanoseconds period(double hz) {
  constexpr double century_ns = 100.0 * 365.25 * 24 * 3600 * 1e9;
  const double ns = 1e9 / hz;
  return std::chrono::nanoseconds(static_cast<long long>(ns < century_ns ? ns : century_ns));
}

// subscribe%pose%<hz>%stamped: the cycles measured since the last tick, one every 1/hz s of the
// loop's clock, each with the time it was measured at (a recording's samples, none missed)
void send_stamped_poses(Session& p, const ControlLoop& loop) {
  std::vector<MeasuredSample> samples;
  p.stamped_after = loop.measured_since(p.stamped_after, samples);
  const double step = 1.0 / p.pose_sub.hz;
  for (const MeasuredSample& m : samples) {
    if (m.time <= p.stamped_last || m.time + 1e-9 < p.stamped_next) continue;
    // the first sample sets the phase; one a step or more behind it sets it again
    const bool rephase = p.stamped_last < 0 || p.stamped_next + step <= m.time + 1e-9;
    p.stamped_next = rephase ? m.time + step : p.stamped_next + step;
    p.stamped_last = m.time;
    p.send_stream(protocol::pose_line("event%pose_at%" + seconds_text(m.time), m.position));
  }
}

}  // namespace

void NetServer::Impl::tick() {
  const Snapshot s = loop.snapshot();
  const auto now = Clock::now();
  close_idle(now);
  watch_heartbeat(s, now);
  if (behaviour) step_behaviour(s);
  poll_peer(s);
  // copy: a send may close a session, which erases it from `sessions`
  std::vector<std::shared_ptr<Session>> all;
  all.reserve(sessions.size());
  for (auto& [id, p] : sessions) all.push_back(p);

  const bool failed_now = s.hardware_failed && !seen_failure;
  if (failed_now)
    log("the robot backend failed" + (s.last_fault.empty() ? std::string() : " (" + s.last_fault + ")") +
        ": commands are refused (503)");
  seen_failure = s.hardware_failed;
  // hardware faults the robot survives (a lost servo, overheating): the loop is in its safe state.
  // A fault not told in the last 5 s is logged and told at once, also while another one repeats
  // every cycle; one that lasts (reported every cycle), every 5 s with its count
  std::vector<std::string> tell;
  if (failed_now) tell.push_back(s.last_fault.empty() ? std::string("the robot backend failed") : s.last_fault);
  if (!s.hardware_failed) {
    const auto told_lately = [&](const std::string& text) {
      for (const auto& [told, when] : faults_told)
        if (same_fault(told, text) && now - when < std::chrono::seconds(5)) return true;
      return false;
    };
    // the distinct faults since the last tick (the loop keeps the newest few)
    const std::uint64_t ring = s.fault_changes.size();
    std::uint64_t k = s.fault_change_count > ring && s.fault_change_count - ring > seen_fault_changes
                          ? s.fault_change_count - ring
                          : seen_fault_changes;
    for (; k < s.fault_change_count; ++k) {
      std::string text(s.fault_changes[k % ring].view());
      const bool listed = std::any_of(tell.begin(), tell.end(), [&](const std::string& t) { return same_fault(t, text); });
      if (!told_lately(text) && !listed) tell.push_back(text);
    }
    // the same fault again after a quiet second, or still there 5 s after the last word on faults
    if (s.fault_count != seen_faults && tell.empty()) {
      const bool fresh = now - fault_seen_at > std::chrono::seconds(1);
      if (fresh || now - fault_logged_at > std::chrono::seconds(5)) tell.push_back(s.last_fault);
    }
    if (s.fault_count != seen_faults) fault_seen_at = now;
    seen_faults = s.fault_count;
  }
  seen_fault_changes = s.fault_change_count;
  for (const auto& text : tell) {
    if (!s.hardware_failed)
      log("hardware fault: " + text + " (" + std::to_string(s.fault_count) + " so far); " +
          loop.safe_state().describe());
    fault_logged_at = now;
    const auto it = std::find_if(faults_told.begin(), faults_told.end(),
                                 [&](const auto& told) { return same_fault(told.first, text); });
    if (it != faults_told.end())
      *it = {text, now};
    else
      faults_told.emplace_back(text, now);
    // every extended session learns it before the end of the plan it stopped; a failed backend
    // ends every plan a session waits for
    std::string why = excerpt(text, 200);
    for (auto& c : why)
      if (c == '%') c = ' ';
    for (auto& p : all) {
      if (!p->extended) continue;
      p->send("event%fault%" + why);
      if (!s.hardware_failed) continue;
      for (std::size_t i = 0; i < p->plans.size(); ++i) p->send("event%done%stopped");
      p->plans.clear();
    }
  }
  // (faults told long ago are forgotten: the list stays short however many faults come)
  faults_told.erase(std::remove_if(faults_told.begin(), faults_told.end(),
                                   [&](const auto& told) { return now - told.second >= std::chrono::seconds(5); }),
                    faults_told.end());

  // a robot-side button: original clients store their pose, extended ones get an event
  if (s.button_count != seen_buttons) {
    std::uint64_t presses = s.button_count > seen_buttons ? s.button_count - seen_buttons : 1;
    if (presses > 10) presses = 10;
    seen_buttons = s.button_count;
    for (std::uint64_t i = 0; i < presses; ++i)
      for (auto& p : all) p->send(p->extended ? "event%button%" + s.last_button : std::string("store%"));
  }

  // a fall in the simulator: every extended session is told (once per fall), and the log
  if (s.fall_count != seen_falls) {
    seen_falls = s.fall_count;
    log("the simulated robot fell (time " + seconds_text(s.time) + " s); sim_reset stands it up again");
    for (auto& p : all)
      if (p->extended) p->send("event%fell%" + seconds_text(s.time));
  }

  // plan ends, oldest first; ends[k % size] is the k-th end (0-based)
  // a scheduled start (motion_run_at) the loop took: the wall clock of that cycle and the plan's
  // length, told before its end
  for (auto& p : all)
    if (p->start_plan != 0 && !p->closed() && s.plan_id >= p->start_plan) {
      if (s.plan_id == p->start_plan)
        p->send("event%started%" + seconds_text(s.plan_started_wall) + "%" + seconds_text(s.duration));
      p->start_plan = 0;
    }
  const std::uint64_t ring = s.ends.size();
  bool lost = s.end_count - seen_ends > ring;  // more ended than the ring keeps since the last tick
  std::uint64_t first = lost ? s.end_count - ring : seen_ends;
  for (std::uint64_t k = first; k < s.end_count; ++k) {
    const auto& rec = s.ends[k % ring];
    for (auto& p : all) {
      // an original-dialect play ended: the next queued one starts (commands.cpp, play_ended)
      if (p->play_plan == rec.plan_id) p->play_ended(rec.how == PlanEnd::completed);
      for (auto it = p->plans.begin(); it != p->plans.end(); ++it) {
        if (it->id != rec.plan_id) continue;
        p->send(std::string("event%done%") + end_word(rec.how));
        p->plans.erase(it);
        break;
      }
    }
  }
  seen_ends = s.end_count;

  for (auto& p : all) {
    if (p->closed()) continue;
    // a play whose end record was not seen (the ring overflowed): it has ended, how is unknown
    if (p->play_plan != 0 && p->play_plan < s.plan_id && (lost || ++p->play_unseen_ticks > 5)) p->play_ended(false);
    // a tracked plan older than the one running has ended; when its record was not seen (the ring
    // overflowed, or it was replaced before it began), report it as preempted after a few ticks
    for (auto it = p->plans.begin(); it != p->plans.end();) {
      if (it->id < s.plan_id && (lost || ++it->unseen_ticks > 5)) {
        p->send("event%done%preempted");
        it = p->plans.erase(it);
      } else {
        ++it;
      }
    }
    // progress of a motion this session started: at each new pose and at most 10 times a second
    if (s.moving) {
      for (auto& t : p->plans) {
        if (!t.motion || t.id != s.plan_id) continue;
        if (t.last_index != s.pose_index || now - t.last_progress >= std::chrono::milliseconds(100)) {
          t.last_index = s.pose_index;
          t.last_progress = now;
          p->send("event%progress%" + std::to_string(s.pose_index) + "%" + seconds_text(s.elapsed) + "%" +
                  seconds_text(s.duration));
        }
      }
    }
    if (!p->extended) {
      // the original client's idle pose: after 1 s of quiet, and every second while it lasts
      if (now - p->quiet_since >= std::chrono::seconds(1)) {
        p->quiet_since = now;
        p->send_stream(legacy_pose_line(s.position));
      }
      continue;
    }
    if (p->pose_stamped && p->pose_sub.hz > 0) send_stamped_poses(*p, loop);
    for (Subscription* sub : {&p->pose_sub, &p->target_sub, &p->sensors_sub}) {
      if (sub->hz <= 0 || now < sub->next) continue;
      if (sub == &p->pose_sub && p->pose_stamped) continue;
      sub->next += period(sub->hz);
      if (sub->next < now) sub->next = now + period(sub->hz);  // fell behind: no burst to catch up
      if (sub == &p->pose_sub) {
        p->send_stream(protocol::pose_line("event%pose", s.position));
      } else if (sub == &p->target_sub) {
        // the commanded pose only when it changed: an idle robot costs nothing
        if (s.target != p->last_target && p->send_stream(protocol::pose_line("event%target", s.target)))
          p->last_target = s.target;
      } else {
        p->send_stream(sensors_line("event%sensors", loop.sensor_names(), s.sensors));
      }
    }
  }
}

}  // namespace kme::server
