// The typed requests of docs/protocol.md, on top of Connection's plumbing.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>

#include "client_internal.hpp"

namespace kme::client {

using namespace detail;

// ---- Connection: requests -------------------------------------------------------------------

Result<ServerInfo> Connection::hello(const std::string& client_name, Millis timeout) {
  std::string name;
  for (char c : client_name) name += (c == '%' || c == '\n' || c == '\r' || c == '\0') ? '_' : c;
  if (name.size() > 200) name.resize(200);
  std::string line = name.empty() ? "hello%1" : "hello%1%" + name;
  std::string token = token_.value_or("");
  if (!token_)
    if (const char* env = std::getenv("KME_TOKEN")) token = env;
  if (!token.empty()) {
    if (token.find_first_of("%\n\r") != std::string::npos)
      return make_error(Error::Kind::invalid, "a token may not hold '%' or a line break");
    line += "%token=" + token;
  }
  auto reply = request(line, timeout);
  if (!reply) return reply.error();
  const auto& m = *reply;
  if (m.is_error) return server_error(m);
  if (m.word != "hello" || m.fields.size() < 5)
    return make_error(Error::Kind::protocol, "the server did not answer hello as a kme-server does (got '" +
                                                 reply_text(m) + "')");
  ServerInfo info;
  auto version = parse_integer(m.fields[0], 1, 1000000);
  auto count = parse_integer(m.fields[3], 0, 10000);
  if (!version || !count || m.fields.size() != 5 + static_cast<std::size_t>(*count))
    return make_error(Error::Kind::protocol, "malformed hello reply '" + reply_text(m) + "'");
  info.protocol_version = static_cast<int>(*version);
  info.server_version = m.fields[1];
  info.robot = m.fields[2];
  const auto n = static_cast<std::size_t>(*count);
  info.joints.assign(m.fields.begin() + 4, m.fields.begin() + 4 + static_cast<std::ptrdiff_t>(n));
  info.client_id = m.fields[4 + n];
  info_ = info;
  extended_ = true;
  // a server that knows heartbeats watches this session from the first one on: send it now, so a
  // client stopped right after its first command is held too
  if (heartbeats()) {
    last_write_ = {};
    if (auto h = heartbeat(); !h) return h.error();
  }
  return info;
}

Result<protocol::Message> Connection::expect(const std::string& line, std::string_view reply_word, Millis timeout) {
  auto reply = request(line, timeout);
  if (!reply) return reply.error();
  if (reply->is_error) return server_error(*reply);
  if (reply->word != reply_word)
    return make_error(Error::Kind::protocol, "unexpected reply '" + reply_text(*reply) + "' to '" +
                                                 excerpt(line, 40) + "'");
  return reply;
}

Status Connection::expect_ok(const std::string& line, std::string_view word, Millis timeout) {
  auto reply = expect(line, "ok", timeout);
  if (!reply) return reply.error();
  if (reply->fields.empty() || reply->fields[0] != word)
    return make_error(Error::Kind::protocol, "unexpected reply '" + reply_text(*reply) + "' to '" +
                                                 excerpt(line, 40) + "'");
  return Done{};
}

Result<std::vector<double>> Connection::values_reply(const std::string& line, std::string_view reply_word,
                                                     Millis timeout) {
  auto reply = expect(line, reply_word, timeout);
  if (!reply) return reply.error();
  const std::size_t n = joint_count() ? joint_count() : reply->fields.size();
  protocol::Error err;
  auto values = protocol::parse_pose(reply->fields, 0, n, false, &err);
  if (!values) return make_error(Error::Kind::protocol, "bad '" + std::string(reply_word) + "' reply: " + err.text);
  std::vector<double> out;
  out.reserve(n);
  for (const auto& v : *values) out.push_back(*v);
  return out;
}

Status Connection::check_pose(const PoseValues& values) const {
  if (joint_count() && values.size() != joint_count())
    return make_error(Error::Kind::invalid, "expected " + std::to_string(joint_count()) + " joint values for robot " +
                                                info_.robot + ", got " + std::to_string(values.size()));
  for (std::size_t i = 0; i < values.size(); ++i)
    if (values[i] && !std::isfinite(*values[i]))
      return make_error(Error::Kind::invalid, "value " + std::to_string(i + 1) + " is not a finite number");
  return Done{};
}

Result<double> Connection::ping(Millis timeout) {
  const std::string token = std::to_string(++ping_counter_);
  const auto start = Clock::now();
  auto reply = expect("ping%" + token, "pong", timeout);
  if (!reply) return reply.error();
  if (reply->fields.empty() || reply->fields[0] != token)
    return make_error(Error::Kind::protocol, "pong with the wrong token '" + reply_text(*reply) + "'");
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

Result<std::vector<double>> Connection::get_pose(Millis timeout) { return values_reply("get_pose", "pose", timeout); }
Result<std::vector<double>> Connection::get_target(Millis timeout) {
  return values_reply("get_target", "target", timeout);
}
Result<std::vector<double>> Connection::get_stiffness(Millis timeout) {
  return values_reply("get_stiffness", "stiffness", timeout);
}

Status Connection::set_target(const PoseValues& values, Millis timeout) {
  if (auto c = check_pose(values); !c) return c;
  return expect_ok(protocol::pose_line("set", values), "set", timeout);
}

Status Connection::send_target(const PoseValues& values) {
  if (auto c = check_pose(values); !c) return c;
  return send(protocol::pose_line("set", values));
}

Result<double> Connection::go_to(const PoseValues& values, double seconds, Millis timeout) {
  if (auto c = check_pose(values); !c) return c.error();
  if (!std::isfinite(seconds) || seconds < 0)
    return make_error(Error::Kind::invalid, "the time must be a finite number of seconds >= 0");
  auto reply = expect(protocol::pose_line("goto", values) + "%" + number(seconds), "ok", timeout);
  if (!reply) return reply.error();
  if (reply->fields.size() < 2 || reply->fields[0] != "goto" || !parse_double(reply->fields[1]))
    return make_error(Error::Kind::protocol, "unexpected reply '" + reply_text(*reply) + "' to goto");
  return *parse_double(reply->fields[1]);
}

Status Connection::upload_motion(const Motion& motion, Millis timeout) {
  if (!motion.joints.empty() && !info_.joints.empty() && motion.joints != info_.joints)
    return make_error(Error::Kind::invalid, "the motion's joints are not the server robot's (" + info_.robot +
                                                ") in its wire order");
  if (motion.poses.size() > protocol::max_motion_poses)
    return make_error(Error::Kind::invalid, "the motion has " + std::to_string(motion.poses.size()) +
                                                " poses; the server takes at most " +
                                                std::to_string(protocol::max_motion_poses));
  if (!motion.all_linear() && info_.protocol_version < 2)
    return make_error(Error::Kind::invalid, "the server speaks protocol " + std::to_string(info_.protocol_version) +
                                                ", which plays linear poses only; this motion has other kinds or "
                                                "Bezier handles (update kme-server)");
  if (motion.has_stiffness() && info_.protocol_version < 6)
    return make_error(Error::Kind::invalid, "the server speaks protocol " + std::to_string(info_.protocol_version) +
                                                ", which plays no stiffness per pose; this motion sets stiffness "
                                                "(update kme-server)");
  // one motion_add per pose; handles that would make a line too long follow as motion_handles, a
  // pose's stiffness as motion_stiffness
  std::vector<std::string> lines;
  std::vector<std::size_t> pose_of;  // the pose each line is about (after motion_clear)
  lines.reserve(motion.poses.size() + 1);
  lines.push_back("motion_clear");
  pose_of.push_back(0);
  for (std::size_t i = 0; i < motion.poses.size(); ++i) {
    const auto& p = motion.poses[i];
    if (auto c = check_pose(p.values); !c)
      return make_error(Error::Kind::invalid, "pose " + std::to_string(i + 1) + ": " + c.error().text);
    if (!std::isfinite(p.time) || p.time < 0)
      return make_error(Error::Kind::invalid, "pose " + std::to_string(i + 1) + ": the time is not a number >= 0");
    const std::string head = protocol::pose_line("motion_add", p.values) + "%" + number(p.time);
    const auto shape = protocol::pose_shape_fields(p);
    std::string line = protocol::join(head, shape);
    std::vector<std::string> extra;
    if (line.size() + 1 > protocol::max_line_bytes && shape.size() > 1) {
      line = head + "%" + shape[0];  // the kind, then the handles in as many lines as they need
      std::string more = "motion_handles%" + std::to_string(i);
      for (std::size_t k = 1; k < shape.size(); ++k) {
        if (more.size() + 1 + shape[k].size() + 1 > protocol::max_line_bytes) {
          extra.push_back(more);
          more = "motion_handles%" + std::to_string(i);
        }
        more += "%" + shape[k];
      }
      extra.push_back(more);
    }
    if (line.size() + 1 > protocol::max_line_bytes)
      return make_error(Error::Kind::invalid, "pose " + std::to_string(i + 1) + " does not fit in a " +
                                                  std::to_string(protocol::max_line_bytes) + "-byte line");
    lines.push_back(line);
    pose_of.push_back(i + 1);
    if (p.has_stiffness()) {
      PoseValues stiffness(motion.joints.size());
      for (std::size_t j = 0; j < stiffness.size() && j < p.stiffness.size(); ++j) stiffness[j] = p.stiffness[j];
      if (auto c = check_pose(stiffness); !c)
        return make_error(Error::Kind::invalid, "pose " + std::to_string(i + 1) + " stiffness: " + c.error().text);
      extra.push_back(protocol::pose_line("motion_stiffness%" + std::to_string(i), stiffness));
    }
    for (auto& e : extra) {
      lines.push_back(std::move(e));
      pose_of.push_back(i + 1);
    }
  }
  auto replies = request_all(lines, timeout);
  if (!replies) return replies.error();
  for (std::size_t i = 0; i < replies->size(); ++i) {
    const auto& m = (*replies)[i];
    const std::string what = i == 0                                          ? "motion_clear"
                             : lines[i].rfind("motion_handles", 0) == 0     ? "motion_handles"
                             : lines[i].rfind("motion_stiffness", 0) == 0   ? "motion_stiffness"
                                                                            : "motion_add";
    if (m.is_error) {
      auto e = server_error(m);
      if (i > 0) e.text = "pose " + std::to_string(pose_of[i]) + ": " + e.text;
      return e;
    }
    if (m.word != "ok" || m.fields.empty() || m.fields[0] != what)
      return make_error(Error::Kind::protocol, "unexpected reply '" + reply_text(m) + "' to " + what);
  }
  return Done{};
}

Result<double> Connection::run_motion(double scale, std::size_t from, Millis timeout) {
  return run_motion(scale, from, std::nan(""), timeout);
}

Result<double> Connection::run_motion(double scale, std::size_t from, double approach, Millis timeout) {
  if (!std::isfinite(scale) || scale <= 0) return make_error(Error::Kind::invalid, "the time scale must be > 0");
  std::string line = "motion_run%" + number(scale) + "%" + std::to_string(from);
  if (!std::isnan(approach)) {
    if (!(approach > 0) || approach > 1)
      return make_error(Error::Kind::invalid, "the approach fraction must be > 0 and at most 1");
    if (info_.protocol_version < 2)
      return make_error(Error::Kind::invalid, "the server speaks protocol 1, which has no approach speed (update kme-server)");
    line += "%" + number(approach);
  }
  auto reply = expect(line, "ok", timeout);
  if (!reply) return reply.error();
  if (reply->fields.size() < 2 || reply->fields[0] != "motion_run" || !parse_double(reply->fields[1]))
    return make_error(Error::Kind::protocol, "unexpected reply '" + reply_text(*reply) + "' to motion_run");
  return *parse_double(reply->fields[1]);
}

Result<Connection::ClockOffset> Connection::clock_offset(int samples, Millis timeout) {
  if (info_.protocol_version < 7)
    return make_error(Error::Kind::invalid, "the server speaks protocol " + std::to_string(info_.protocol_version) +
                                                ", which has no clock (update kme-server)");
  const auto wall = [] { return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count(); };
  std::optional<ClockOffset> best;
  for (int i = 0; i < std::max(1, samples); ++i) {
    const double sent = wall();
    auto reply = expect("clock", "clock", timeout);
    const double back = wall();
    if (!reply) return reply.error();
    const auto server = reply->fields.empty() ? std::nullopt : parse_double(reply->fields[0]);
    if (!server) return make_error(Error::Kind::protocol, "unexpected reply '" + reply_text(*reply) + "' to clock");
    // the server read its clock somewhere in the round trip: the middle, at most rtt/2 off
    const ClockOffset sample{*server - (sent + back) / 2, back - sent};
    if (!best || sample.rtt < best->rtt) best = sample;
  }
  return *best;
}

Result<double> Connection::run_motion_at(double scale, std::size_t from, double approach, double at, Millis timeout) {
  if (!std::isfinite(scale) || scale <= 0) return make_error(Error::Kind::invalid, "the time scale must be > 0");
  if (!(approach > 0) || approach > 1) return make_error(Error::Kind::invalid, "the approach fraction must be > 0 and at most 1");
  if (!std::isfinite(at)) return make_error(Error::Kind::invalid, "the start time must be a number");
  if (info_.protocol_version < 7)
    return make_error(Error::Kind::invalid, "the server speaks protocol " + std::to_string(info_.protocol_version) +
                                                ", which cannot start at an agreed time (update kme-server)");
  char at_text[32];
  std::snprintf(at_text, sizeof at_text, "%.6f", at);  // microseconds of the epoch's seconds
  auto reply = expect("motion_run_at%" + number(scale) + "%" + std::to_string(from) + "%" + number(approach) + "%" + at_text,
                      "ok", timeout);
  if (!reply) return reply.error();
  if (reply->fields.size() < 2 || reply->fields[0] != "motion_run_at" || !parse_double(reply->fields[1]))
    return make_error(Error::Kind::protocol, "unexpected reply '" + reply_text(*reply) + "' to motion_run_at");
  return *parse_double(reply->fields[1]);
}

Status Connection::stop(Millis timeout) { return expect_ok("stop", "stop", timeout); }

Status Connection::stiffness_all(double s, Millis timeout) {
  if (!std::isfinite(s)) return make_error(Error::Kind::invalid, "stiffness must be a number from 0 to 1");
  return expect_ok("stiffness%all%" + number(s), "stiffness", timeout);
}

Status Connection::stiffness_chain(const std::string& chain, double s, Millis timeout) {
  if (!clean_field(chain)) return make_error(Error::Kind::invalid, "'" + excerpt(chain) + "' is not a chain name");
  if (!std::isfinite(s)) return make_error(Error::Kind::invalid, "stiffness must be a number from 0 to 1");
  return expect_ok("stiffness%chain%" + chain + "%" + number(s), "stiffness", timeout);
}

Status Connection::stiffness_joint(const std::string& joint, double s, Millis timeout) {
  if (!clean_field(joint)) return make_error(Error::Kind::invalid, "'" + excerpt(joint) + "' is not a joint name");
  if (!std::isfinite(s)) return make_error(Error::Kind::invalid, "stiffness must be a number from 0 to 1");
  return expect_ok("stiffness%joint%" + joint + "%" + number(s), "stiffness", timeout);
}

Result<Sensors> Connection::sensors(Millis timeout) {
  auto reply = expect("sensors", "sensors", timeout);
  if (!reply) return reply.error();
  auto values = parse_named_values(reply->fields, 0);
  if (!values) return make_error(Error::Kind::protocol, "malformed sensors reply '" + reply_text(*reply) + "'");
  return *values;
}

Result<ServerStatus> Connection::status(Millis timeout) {
  auto reply = expect("status", "status", timeout);
  if (!reply) return reply.error();
  ServerStatus s;
  for (const auto& f : reply->fields) {
    auto eq = f.find('=');
    if (eq == std::string::npos) continue;
    s.fields[f.substr(0, eq)] = f.substr(eq + 1);
  }
  auto num = [&](const char* key) -> double {
    auto it = s.fields.find(key);
    if (it == s.fields.end()) return 0;
    auto v = parse_double(it->second);
    return v && std::isfinite(*v) ? *v : 0;
  };
  s.time = num("time");
  s.cycle = static_cast<std::uint64_t>(std::max(0.0, num("cycle")));
  s.rate = num("rate");
  s.moving = num("moving") != 0;
  s.overruns = static_cast<std::uint64_t>(std::max(0.0, num("overruns")));
  s.paused = num("paused") != 0;
  s.time_factor = s.fields.count("time_factor") ? num("time_factor") : 1.0;
  s.fallen = num("fallen") != 0;
  s.falls = static_cast<std::uint64_t>(std::max(0.0, num("falls")));
  if (auto it = s.fields.find("backend"); it != s.fields.end()) s.backend = it->second;
  return s;
}

Status Connection::subscribe(std::string_view stream, double hz, Millis timeout) {
  if (!std::isfinite(hz) || hz < 0) return make_error(Error::Kind::invalid, "the rate must be a number >= 0");
  return expect_ok("subscribe%" + std::string(stream) + "%" + number(hz), "subscribe", timeout);
}
Status Connection::subscribe_pose(double hz, Millis timeout) { return subscribe("pose", hz, timeout); }
Status Connection::subscribe_target(double hz, Millis timeout) { return subscribe("target", hz, timeout); }
Status Connection::subscribe_sensors(double hz, Millis timeout) { return subscribe("sensors", hz, timeout); }

Result<std::string> Connection::control(Millis timeout) {
  auto reply = expect("control", "control", timeout);
  if (!reply) return reply.error();
  if (reply->fields.empty()) return make_error(Error::Kind::protocol, "control reply without a holder");
  return reply->fields[0];
}

Status Connection::take_control(Millis timeout) { return expect_ok("take_control", "take_control", timeout); }
Status Connection::release_control(Millis timeout) { return expect_ok("release_control", "release_control", timeout); }

Status Connection::button(const std::string& name, Millis timeout) {
  if (!clean_field(name)) return make_error(Error::Kind::invalid, "'" + excerpt(name) + "' is not a button name");
  return expect_ok("button%" + name, "button", timeout);
}

Status Connection::sim_hand(const std::string& joint, double angle, double strength, Millis timeout) {
  if (!clean_field(joint)) return make_error(Error::Kind::invalid, "'" + excerpt(joint) + "' is not a joint name");
  if (!std::isfinite(angle) || !std::isfinite(strength))
    return make_error(Error::Kind::invalid, "angle and strength must be finite numbers");
  return expect_ok("sim_hand%" + joint + "%" + number(angle) + "%" + number(strength), "sim_hand", timeout);
}

Status Connection::sim_release(const std::string& joint, Millis timeout) {
  if (!clean_field(joint)) return make_error(Error::Kind::invalid, "'" + excerpt(joint) + "' is not a joint name");
  return expect_ok("sim_release%" + joint, "sim_release", timeout);
}

Status Connection::sim_reset(Millis timeout) { return expect_ok("sim_reset", "sim_reset", timeout); }

namespace {
const char* placement_word(SimPlacement placement) {
  return placement == SimPlacement::face_up      ? "face_up"
         : placement == SimPlacement::face_down  ? "face_down"
         : placement == SimPlacement::side_left  ? "side_left"
         : placement == SimPlacement::side_right ? "side_right"
                                                 : "standing";
}
}  // namespace

Status Connection::sim_reset(SimPlacement placement, Millis timeout) {
  return expect_ok(std::string("sim_reset%") + placement_word(placement), "sim_reset", timeout);
}

Status Connection::sim_reset(SimPlacement placement, const PoseValues& pose, Millis timeout) {
  if (placement == SimPlacement::standing)
    return make_error(Error::Kind::invalid, "a pose goes with a lying placement (face up, face down, a side)");
  if (auto c = check_pose(pose); !c) return c;
  return expect_ok(protocol::pose_line(std::string("sim_reset%") + placement_word(placement), pose), "sim_reset",
                   timeout);
}

Status Connection::sim_pause(bool pause, Millis timeout) {
  return pause ? expect_ok("sim_pause", "sim_pause", timeout) : expect_ok("sim_resume", "sim_resume", timeout);
}

Status Connection::sim_time_factor(double factor, Millis timeout) {
  if (!std::isfinite(factor) || !(factor > 0))
    return make_error(Error::Kind::invalid, "the time factor must be a number > 0");
  return expect_ok("sim_time_factor%" + number(factor), "sim_time_factor", timeout);
}

}  // namespace kme::client
