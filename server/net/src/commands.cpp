// Request handlers: the dialect switch, poses, motions, control. Each request of the extended
// dialect gets exactly one reply line; original-dialect requests get a line only on error.
#include <cmath>

#include "kme/formats/motion_file.hpp"
#include "kme/motion.hpp"
#include "kme/numbers.hpp"
#include "net_internal.hpp"

namespace kme::server {

using protocol::Error;
using protocol::Message;

namespace {

// bounds (docs/protocol.md, Errors): a transition's time, a motion's time scale, a motion's length
constexpr double max_time_s = kme::max_transition_time;
constexpr double max_scale = 100;
constexpr double max_motion_s = 24 * 3600;

// "v1%…%vN%t": joint values (partial allowed) and a time 0..max_time_s
bool parse_timed_pose(const Message& m, std::size_t joints, PoseValues* values, double* seconds, Error* e) {
  if (m.fields.size() != joints + 1) {
    *e = {protocol::wrong_count, "expected " + std::to_string(joints) + " joint values and a time (" +
                                     std::to_string(joints + 1) + " fields), got " + std::to_string(m.fields.size()) +
                                     " fields"};
    return false;
  }
  std::vector<std::string> value_fields(m.fields.begin(), m.fields.end() - 1);
  auto v = protocol::parse_pose(value_fields, 0, joints, true, e);
  if (!v) return false;
  auto t = protocol::parse_number(m.fields.back(), "time", e);
  if (!t) return false;
  if (*t < 0) {
    *e = {protocol::out_of_range, "time " + format_double(*t) + " s is negative (allowed: 0..3600)"};
    return false;
  }
  if (*t > max_time_s) {
    *e = {protocol::out_of_range, "time " + format_double(*t) + " s is out of range 0..3600"};
    return false;
  }
  *values = std::move(*v);
  *seconds = *t;
  return true;
}

}  // namespace

void Session::reply_error(const Error& e) { reply_error(e.code, e.text); }

void Session::reply_error(int code, const std::string& text) {
  // logged, but a client that sends nothing but junk does not flood the log
  if (++errors_logged_ <= 20)
    server_.log("client " + std::to_string(id) + ": error " + std::to_string(code) + " " + text +
                (errors_logged_ == 20 ? " (further errors of this client are not logged)" : ""));
  send(protocol::error_line(code, text));
}

bool Session::expect_fields(const Message& m, std::size_t min, std::size_t max, const std::string& usage) {
  if (m.fields.size() >= min && m.fields.size() <= max) return true;
  reply_error(protocol::malformed, m.word + ": expected " + usage);
  return false;
}

bool Session::commanding_allowed() {
  if (server_.seen_failure) {
    reply_error(protocol::backend_failed, "the robot backend failed; restart kme-server");
    return false;
  }
  Error e;
  if (!server_.may_command(*this, &e)) {
    reply_error(e);
    return false;
  }
  return true;
}

void Session::track(std::uint64_t plan, bool motion) {
  if (plans.size() >= 32) plans.erase(plans.begin());
  TrackedPlan t;
  t.id = plan;
  t.motion = motion;
  plans.push_back(t);
}

void Session::dispatch(const Message& m) {
  const std::string& w = m.word;
  if (w == "hello") return cmd_hello(m);
  if (w == "disconnect") {
    clear_plays();  // the robot holds once the session has closed (if it was in control)
    return close_after_flush();
  }
  if (!extended) {
    if (w == "play" || w == "pose") return cmd_goto(m, w);
    if (w == "stiffness_on_all" || w == "stiffness_off_all") return cmd_stiffness_all(m, w == "stiffness_on_all");
    return reply_error(protocol::unknown_command,
                       "unknown command '" + excerpt(w) +
                           "' (this session speaks the original dialect: play, pose, stiffness_on_all, "
                           "stiffness_off_all, disconnect; send hello%1 for the extended one)");
  }
  if (w == "ping") return send(protocol::join("pong", m.fields));
  if (w == "heartbeat") {
    if (!expect_fields(m, 0, 0, "no fields")) return;
    if (!heartbeating) server_.log("client " + std::to_string(id) + " sends heartbeats: its silence holds the robot");
    heartbeating = true;
    return send("ok%heartbeat");
  }
  if (w == "set") return cmd_set(m);
  if (w == "goto" || w == "play" || w == "pose") return cmd_goto(m, w);
  if (w == "motion_add") return cmd_motion_add(m);
  if (w == "motion_run") return cmd_motion_run(m);
  if (w == "motion_run_at") return cmd_motion_run_at(m);
  if (w == "clock") return cmd_clock(m);
  if (w == "motion_handles") return cmd_motion_handles(m);
  if (w == "motion_stiffness") return cmd_motion_stiffness(m);
  if (w == "motion_clear") {
    if (!expect_fields(m, 0, 0, "no fields")) return;
    clear_upload();
    return send("ok%motion_clear");
  }
  if (w.rfind("behaviour_", 0) == 0) return cmd_behaviour(m, w);
  if (w == "stop") {
    if (!expect_fields(m, 0, 0, "no fields") || !commanding_allowed()) return;
    if (server_.behaviour) server_.stop_behaviour("stop");
    cancel_start("stop");
    server_.loop.hold();
    return send("ok%stop");
  }
  if (w == "get_pose" || w == "get_target" || w == "get_stiffness" || w == "sensors") {
    if (!expect_fields(m, 0, 0, "no fields")) return;
    auto s = server_.loop.snapshot();
    if (w == "get_pose") return send(protocol::pose_line("pose", s.position));
    if (w == "get_target") return send(protocol::pose_line("target", s.target));
    if (w == "get_stiffness") return send(protocol::pose_line("stiffness", s.stiffness));
    return send(sensors_line("sensors", server_.loop.sensor_names(), s.sensors));
  }
  if (w == "status") return cmd_status(m);
  if (w == "stiffness") return cmd_stiffness(m);
  if (w == "stiffness_on_all" || w == "stiffness_off_all") return cmd_stiffness_all(m, w == "stiffness_on_all");
  if (w == "subscribe") return cmd_subscribe(m);
  if (w == "control" || w == "take_control" || w == "release_control") return cmd_control(m, w);
  if (w == "give_control") return cmd_give_control(m);
  if (w == "button") return cmd_button(m);
  if (w == "sim_hand") return cmd_sim_hand(m);
  if (w == "sim_release") return cmd_sim_release(m);
  if (w == "sim_reset") return cmd_sim_reset(m);
  if (w == "sim_pause" || w == "sim_resume" || w == "sim_time_factor") return cmd_sim_time(m);
  reply_error(protocol::unknown_command, "unknown command '" + excerpt(w) + "'");
}

void Session::cmd_hello(const Message& m) {
  std::optional<double> version;
  if (!m.fields.empty()) version = parse_double(m.fields[0]);
  if (!version || !std::isfinite(*version) || *version < 1 || std::floor(*version) != *version) {
    return reply_error(protocol::malformed, "hello needs a protocol version: hello%1[%client name]");
  }
  // a newer client is answered with the version this server speaks, and may go on with it;
  // the name is every other field, a token=<token> field is the token (never logged or echoed)
  std::string name, token;
  bool has_token = false;
  for (std::size_t i = 1; i < m.fields.size(); ++i) {
    if (m.fields[i].rfind("token=", 0) == 0) {
      token = m.fields[i].substr(6);
      has_token = true;
    } else {
      name += (name.empty() ? "" : "%") + m.fields[i];
    }
  }
  if (!name.empty()) client_name = excerpt(name, 60);
  authorised = server_.options.token.empty() || (has_token && tokens_equal(token, server_.options.token));
  if (has_token && !authorised) server_.log("client " + std::to_string(id) + " gave a wrong token: it only observes");
  if (!authorised && server_.controller == id) server_.release_control(*this);
  if (!extended) clear_plays();  // the extended dialect has no play queue: newest wins
  if (!extended)
    server_.log("client " + std::to_string(id) + " speaks the extended dialect" +
                (client_name.empty() ? std::string() : " (" + client_name + ")"));
  extended = true;
  const auto& robot = server_.loop.robot();
  std::vector<std::string> f{std::to_string(protocol::version), server_.options.version, robot.name,
                             std::to_string(robot.size())};
  for (const auto& j : robot.joints) f.push_back(j.name);
  f.push_back(std::to_string(id));
  send(protocol::join("hello", f));
}

void Session::cmd_set(const Message& m) {
  Error e;
  auto values = protocol::parse_pose(m.fields, 0, server_.loop.robot().size(), true, &e);
  if (!values) return reply_error(e);
  if (!commanding_allowed()) return;
  // merged with the other sets of this read; flush_set() hands the result to the loop
  if (!set_pending_) set_values_.assign(values->size(), std::nullopt);
  for (std::size_t j = 0; j < values->size(); ++j)
    if ((*values)[j]) set_values_[j] = (*values)[j];
  set_pending_ = true;
  send("ok%set");
}

void Session::cmd_goto(const Message& m, const std::string& word) {
  PoseValues values;
  double t = 0;
  Error e;
  if (!parse_timed_pose(m, server_.loop.robot().size(), &values, &t, &e)) return reply_error(e);
  if (word != "goto") t = original_transition_time(t);  // the original server's rule (one rule in libkme)
  if (!commanding_allowed()) return;
  if (!extended) {
    // the original client's Play sends every row at once and the original server played them one
    // after the other: a pose waits for this session's previous one (events.cpp starts it)
    if (play_plan != 0) {
      if (play_queue.size() >= max_queued_plays)
        return reply_error(protocol::conflict, "the play queue holds " + std::to_string(max_queued_plays) +
                                                   " poses, the most a server keeps; this pose is dropped");
      if (server_.queued_plays >= server_.options.max_queued_plays_total)
        return reply_error(protocol::server_full, "the server holds " + std::to_string(server_.queued_plays) +
                                                      " queued poses across all sessions, its limit; this pose is dropped");
      play_queue.push_back(QueuedPlay{std::move(values), t});
      ++server_.queued_plays;
      return;
    }
    play_plan = server_.loop.go_to(values, t);
    play_unseen_ticks = 0;
    return;  // the original server answered nothing
  }
  double planned = t;
  auto plan = server_.loop.go_to(values, t, &planned);
  track(plan, false);
  // `pose` is answered like `play` (docs/protocol.md)
  send(std::string("ok%") + (word == "goto" ? "goto" : "play") + "%" + seconds_text(planned));
}

void Session::cmd_motion_add(const Message& m) {
  PoseValues values;
  double t = 0;
  Error e;
  const auto& robot = server_.loop.robot();
  // version 2: the pose's kind and Bezier handles may follow the values and the time
  Message timed = m;
  if (timed.fields.size() > robot.size() + 1) timed.fields.resize(robot.size() + 1);
  if (!parse_timed_pose(timed, robot.size(), &values, &t, &e)) return reply_error(e);
  Pose p;
  if (!protocol::parse_pose_shape(m.fields, robot.size() + 1, robot.size(), &p, &e)) return reply_error(e);
  if (uploaded.poses.size() >= protocol::max_motion_poses)
    return reply_error(protocol::conflict, "the motion has " + std::to_string(protocol::max_motion_poses) +
                                               " poses, the most a server keeps (send motion_clear)");
  if (server_.uploaded_poses >= server_.options.max_uploaded_poses)
    return reply_error(protocol::server_full, "the server holds " + std::to_string(server_.uploaded_poses) +
                                                  " uploaded poses across all sessions, its limit (send motion_clear, "
                                                  "or try again when other clients have left)");
  if (uploaded.poses.empty()) {
    uploaded.robot = robot.name;
    uploaded.joints = robot.joint_names();
  }
  p.time = t;
  p.values = std::move(values);
  uploaded.poses.push_back(std::move(p));
  ++server_.uploaded_poses;
  send("ok%motion_add%" + std::to_string(uploaded.poses.size() - 1));
}

Pose* Session::uploaded_pose(const Message& m, const char* usage) {
  if (m.fields.empty()) {
    reply_error(protocol::malformed, std::string("expected ") + usage);
    return nullptr;
  }
  Error e;
  auto index = protocol::parse_number(m.fields[0], "index", &e);
  if (!index) {
    reply_error(e);
    return nullptr;
  }
  if (std::floor(*index) != *index || *index < 0 || *index >= static_cast<double>(uploaded.poses.size())) {
    reply_error(protocol::conflict, "index " + excerpt(m.fields[0]) + " is not an uploaded pose" +
                                        (uploaded.poses.empty() ? std::string(" (send motion_add first)")
                                                                : " (0.." + std::to_string(uploaded.poses.size() - 1) + ")"));
    return nullptr;
  }
  return &uploaded.poses[static_cast<std::size_t>(*index)];
}

void Session::cmd_motion_stiffness(const Message& m) {
  Pose* pose = uploaded_pose(m, "motion_stiffness%<index>%<s1>...%<sN> (0..1, empty or - for unchanged)");
  if (!pose) return;
  Error e;
  const auto& robot = server_.loop.robot();
  auto stiffness = protocol::parse_pose(m.fields, 1, robot.size(), true, &e);
  if (!stiffness) return reply_error(e);
  for (std::size_t j = 0; j < stiffness->size(); ++j)
    if ((*stiffness)[j] && !(*(*stiffness)[j] >= 0 && *(*stiffness)[j] <= 1))
      return reply_error(protocol::out_of_range, "stiffness of " + robot.joints[j].name + " " +
                                                     format_double(*(*stiffness)[j]) + " is outside 0..1");
  pose->stiffness = std::move(*stiffness);
  send("ok%motion_stiffness");
}

void Session::cmd_motion_handles(const Message& m) {
  Pose* found = uploaded_pose(m, "motion_handles%<index>%<handle>...");
  if (!found) return;
  Error e;
  Pose& pose = *found;
  Pose added = pose;
  if (!protocol::parse_handle_fields(m.fields, 1, server_.loop.robot().size(), &added, &e)) return reply_error(e);
  pose = std::move(added);
  send("ok%motion_handles");
}

bool Session::parse_run(const Message& m, std::size_t count, RunRequest* run) {
  Error e;
  auto scale = protocol::parse_number(m.fields[0], "scale", &e);
  if (!scale) return reply_error(e), false;
  if (*scale <= 0 || *scale > max_scale)
    return reply_error(protocol::out_of_range, "scale " + format_double(*scale) + " is out of range (must be > 0 and at most 100)"), false;
  auto from = protocol::parse_number(m.fields[1], "from", &e);
  if (!from) return reply_error(e), false;
  if (std::floor(*from) != *from) return reply_error(protocol::malformed, "from " + excerpt(m.fields[1]) + " is not a pose index"), false;
  if (*from < 0) return reply_error(protocol::out_of_range, "from " + excerpt(m.fields[1]) + " is negative"), false;
  if (uploaded.poses.empty()) return reply_error(protocol::conflict, "no motion uploaded (send motion_add first)"), false;
  if (*from >= static_cast<double>(uploaded.poses.size()))
    return reply_error(protocol::conflict, "from " + excerpt(m.fields[1]) + " is beyond the motion's " +
                                               std::to_string(uploaded.poses.size()) + " poses (0.." +
                                               std::to_string(uploaded.poses.size() - 1) + ")"),
           false;
  double total = 0;
  for (std::size_t i = static_cast<std::size_t>(*from); i < uploaded.poses.size(); ++i) total += uploaded.poses[i].time;
  if (total * *scale > max_motion_s)
    return reply_error(protocol::out_of_range, "the motion would take " + seconds_text(total * *scale) + " s (" +
                                                   seconds_text(total) + " s x scale " + format_double(*scale) +
                                                   "), more than 24 h (86400 s)"),
           false;
  run->scale = *scale;
  run->from = static_cast<std::size_t>(*from);
  // version 2: the ease-in's fraction of the velocity limits
  run->approach = kme::default_approach_scale;
  if (count > 2) {
    auto a = protocol::parse_number(m.fields[2], "approach", &e);
    if (!a) return reply_error(e), false;
    // (1e-300 stretched the ease-in forever: a plan of infinite length was accepted)
    if (!(*a >= 0.01) || *a > 1)
      return reply_error(protocol::out_of_range, "approach " + format_double(*a) + " is out of range (0.01 .. 1)"), false;
    run->approach = *a;
  }
  return true;
}

std::uint64_t Session::start_run(const RunRequest& run, double* planned) {
  auto plan = server_.loop.run_motion(uploaded, run.scale, run.from, planned, run.approach);
  // stretched by the robot's velocity limits to twice what any motion may last (or forever): not
  // played (a motion of the longest time with its ease-in stretched is still played)
  if (plan != 0) track(plan, true);
  return plan;
}

std::string Session::too_long(double planned) {
  return "the motion would take " + (std::isfinite(planned) ? seconds_text(planned) + " s" : std::string("forever")) +
         " within the robot's velocity limits, more than 48 h; not played";
}

void Session::cmd_motion_run(const Message& m) {
  if (!expect_fields(m, 2, 3, "motion_run%<scale>%<from>[%<approach>]")) return;
  RunRequest run;
  if (!parse_run(m, m.fields.size(), &run) || !commanding_allowed()) return;
  cancel_start("replaced by motion_run");
  double planned = 0;
  if (start_run(run, &planned) == 0) return reply_error(protocol::out_of_range, too_long(planned));
  send("ok%motion_run%" + seconds_text(planned));
}

void Session::play_ended(bool completed) {
  play_plan = 0;
  play_unseen_ticks = 0;
  // stopped or replaced (stop, another client's command), or nobody to play for any more: the rest
  // is dropped and the robot holds where it is
  if (!completed || closed_ || close_when_flushed_ || server_.controller != id || server_.seen_failure) {
    clear_plays();
    return;
  }
  if (play_queue.empty()) return;
  QueuedPlay next = std::move(play_queue.front());
  play_queue.pop_front();
  --server_.queued_plays;
  // its own 0.2 s rule was applied when it came; velocity limits stretch it from the pose reached
  play_plan = server_.loop.go_to(next.values, next.seconds);
}

void Session::clear_plays() {
  server_.queued_plays -= play_queue.size();
  std::deque<QueuedPlay>().swap(play_queue);
}

void Session::clear_upload() {
  server_.uploaded_poses -= uploaded.poses.size();
  std::vector<Pose>().swap(uploaded.poses);
}

void Session::cmd_control(const Message& m, const std::string& word) {
  if (!expect_fields(m, 0, 0, "no fields")) return;
  if (word == "control") {
    int c = server_.controller;
    return send(std::string("control%") + (c == 0 ? "none" : c == id ? "you" : server_.holder_word(c)));
  }
  if (word == "take_control") {
    if (Error e; !server_.may_control(*this, &e)) return reply_error(e);
    server_.take_control(*this);
    return send("ok%take_control");
  }
  server_.release_control(*this);
  send("ok%release_control");
}

}  // namespace kme::server
