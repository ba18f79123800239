// Request handlers: stiffness, subscriptions, buttons, the simulator's hand, reset, pause and pace,
// status.
#include "kme/numbers.hpp"
#include "net_internal.hpp"

namespace kme::server {

using protocol::Error;
using protocol::Message;

namespace {

std::string known_list(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

// a stiffness 0..1 or an error
std::optional<double> parse_stiffness(const std::string& field, Error* e) {
  auto v = protocol::parse_number(field, "stiffness", e);
  if (!v) return std::nullopt;
  if (*v < 0 || *v > 1) {
    *e = {protocol::out_of_range, "stiffness " + excerpt(field) + " is outside 0..1"};
    return std::nullopt;
  }
  return v;
}

}  // namespace

void Session::cmd_stiffness_all(const Message& m, double value) {
  if (!expect_fields(m, 0, 0, "no fields") || !commanding_allowed()) return;
  if (value == 0 && play_plan != 0) {
    // the original client's Play sequence ends here: nothing more is played, the robot holds
    clear_plays();
    play_plan = 0;
    server_.loop.hold();
  }
  server_.loop.set_stiffness(-1, value);
  if (extended) send("ok%" + m.word);
}

void Session::cmd_stiffness(const Message& m) {
  const auto& robot = server_.loop.robot();
  const char* usage = "stiffness%all%<s>, stiffness%chain%<chain>%<s> or stiffness%joint%<joint>%<s>";
  if (m.fields.empty()) return reply_error(protocol::malformed, std::string("stiffness: expected ") + usage);
  const std::string& scope = m.fields[0];
  Error e;
  std::vector<int> joints;
  if (scope == "all") {
    if (!expect_fields(m, 2, 2, usage)) return;
  } else if (scope == "chain" || scope == "joint") {
    if (!expect_fields(m, 3, 3, usage)) return;
    const std::string& name = m.fields[1];
    if (scope == "chain") {
      int c = robot.chain_index(name);
      if (c < 0) {
        std::vector<std::string> names;
        for (const auto& ch : robot.chains) names.push_back(ch.name);
        return reply_error(protocol::malformed,
                           "unknown chain '" + excerpt(name) + "' (" + robot.name + " has " + known_list(names) + ")");
      }
      joints = robot.chains[c].joints;
    } else {
      int j = robot.index_of(name);
      if (j < 0)
        return reply_error(protocol::malformed, "unknown joint '" + excerpt(name) + "' (" + robot.name + " has " +
                                                    known_list(robot.joint_names()) + ")");
      joints.push_back(j);
    }
  } else {
    return reply_error(protocol::malformed, "unknown stiffness scope '" + excerpt(scope) + "' (all, chain, joint)");
  }
  auto value = parse_stiffness(m.fields.back(), &e);
  if (!value) return reply_error(e);
  if (!commanding_allowed()) return;
  if (scope == "all") {
    server_.loop.set_stiffness(-1, *value);
  } else {
    for (int j : joints) server_.loop.set_stiffness(j, *value);
  }
  send("ok%stiffness");
}

void Session::cmd_subscribe(const Message& m) {
  if (!expect_fields(m, 2, 3, "subscribe%pose%<hz>[%stamped], subscribe%target%<hz> or subscribe%sensors%<hz>")) return;
  Subscription* sub = nullptr;
  if (m.fields[0] == "pose") sub = &pose_sub;
  if (m.fields[0] == "target") sub = &target_sub;
  if (m.fields[0] == "sensors") sub = &sensors_sub;
  if (!sub)
    return reply_error(protocol::malformed, "unknown subscription '" + excerpt(m.fields[0]) + "' (pose, target, sensors)");
  Error e;
  auto hz = protocol::parse_number(m.fields[1], "rate", &e);
  if (!hz) return reply_error(e);
  if (*hz < 0 || *hz > 100) return reply_error(protocol::out_of_range, "rate " + excerpt(m.fields[1]) + " is outside 0..100 Hz");
  const bool stamped = m.fields.size() == 3;
  if (stamped && (sub != &pose_sub || m.fields[2] != "stamped"))
    return reply_error(protocol::malformed, "'" + excerpt(m.fields[2]) + "': only subscribe%pose%<hz>%stamped takes a third field");
  if (sub == &pose_sub) {
    // stamped: from the newest cycle on, on the loop's own clock
    pose_stamped = stamped;
    stamped_after = server_.loop.snapshot().cycle;
    stamped_next = 0;
    stamped_last = -1;
  }
  sub->hz = *hz;
  sub->next = Clock::now();
  if (sub == &target_sub) last_target.clear();  // the first event comes whatever the target is
  send("ok%subscribe");
}

void Session::cmd_button(const Message& m) {
  if (!expect_fields(m, 1, 1, "button%<name>")) return;
  if (!valid_name(m.fields[0]))
    return reply_error(protocol::malformed, "button name '" + excerpt(m.fields[0]) +
                                                "' must be 1 to 63 letters, digits, '_', '.' or '-'");
  // a press reaches the controlling client's editor (it stores a pose there): the token's, when one is set
  Error e;
  if (!server_.may_control(*this, &e)) return reply_error(e);
  server_.loop.press_button(m.fields[0]);
  server_.log("client " + std::to_string(id) + " pressed button " + m.fields[0]);
  send("ok%button");
}

void Session::cmd_sim_hand(const Message& m) {
  if (!server_.loop.supports_hand())
    return reply_error(protocol::not_supported,
                       "sim_hand needs the sim backend (this server runs " + server_.options.backend + ")");
  if (!expect_fields(m, 2, 3, "sim_hand%<joint>%<angle>[%<strength>]")) return;
  const auto& robot = server_.loop.robot();
  int j = robot.index_of(m.fields[0]);
  if (j < 0)
    return reply_error(protocol::malformed, "unknown joint '" + excerpt(m.fields[0]) + "' (" + robot.name + " has " +
                                                known_list(robot.joint_names()) + ")");
  Error e;
  auto angle = protocol::parse_number(m.fields[1], "angle", &e);
  if (!angle) return reply_error(e);
  double strength = 1;
  if (m.fields.size() == 3) {
    auto s = protocol::parse_number(m.fields[2], "strength", &e);
    if (!s) return reply_error(e);
    if (*s < 0 || *s > 1) return reply_error(protocol::out_of_range, "strength " + excerpt(m.fields[2]) + " is outside 0..1");
    strength = *s;
  }
  if (!commanding_allowed()) return;
  server_.loop.hand_hold(j, *angle, strength);
  send("ok%sim_hand");
}

void Session::cmd_sim_release(const Message& m) {
  if (!server_.loop.supports_hand())
    return reply_error(protocol::not_supported,
                       "sim_release needs the sim backend (this server runs " + server_.options.backend + ")");
  if (!expect_fields(m, 1, 1, "sim_release%<joint> or sim_release%all")) return;
  const auto& robot = server_.loop.robot();
  int j = -1;
  if (m.fields[0] != "all") {
    j = robot.index_of(m.fields[0]);
    if (j < 0)
      return reply_error(protocol::malformed, "unknown joint '" + excerpt(m.fields[0]) + "' (" + robot.name +
                                                  " has all, " + known_list(robot.joint_names()) + ")");
  }
  if (!commanding_allowed()) return;
  server_.loop.hand_release(j);
  send("ok%sim_release");
}

void Session::cmd_sim_reset(const Message& m) {
  using Placement = SimulatorControls::Placement;
  if (!server_.loop.supports_sim_reset())
    return reply_error(protocol::not_supported,
                       "sim_reset needs the sim backend (this server runs " + server_.options.backend + ")");
  const std::size_t joints = server_.loop.robot().size();
  if (!expect_fields(m, 0, 1 + joints, "sim_reset[%standing|face_up|face_down|side_left|side_right[%v1%...%vN]]"))
    return;
  Placement placement = Placement::standing;
  const std::string how = m.fields.empty() ? "standing" : m.fields[0];
  if (how == "face_up") {
    placement = Placement::face_up;
  } else if (how == "face_down") {
    placement = Placement::face_down;
  } else if (how == "side_left") {
    placement = Placement::side_left;
  } else if (how == "side_right") {
    placement = Placement::side_right;
  } else if (how != "standing") {
    return reply_error(protocol::malformed,
                       "unknown placement '" + excerpt(how) + "' (standing, face_up, face_down, side_left, side_right)");
  }
  // a lying placement may bring the pose to lie in (a stand-up's first pose); "" leaves a joint as it is
  std::optional<PoseValues> pose;
  if (m.fields.size() > 1) {
    if (placement == Placement::standing)
      return reply_error(protocol::malformed, "sim_reset%standing takes no pose (the robot stands at its rest pose); "
                                              "a pose goes with face_up, face_down, side_left or side_right");
    if (m.fields.size() != 1 + joints)
      return reply_error(protocol::wrong_count, "sim_reset%" + how + " with a pose needs " + std::to_string(joints) +
                                                    " joint values, got " + std::to_string(m.fields.size() - 1));
    Error e;
    pose = protocol::parse_pose(m.fields, 1, joints, true, &e);
    if (!pose) return reply_error(e);
  }
  if (!commanding_allowed()) return;
  server_.loop.reset_sim(placement, pose ? &*pose : nullptr);
  server_.log("client " + std::to_string(id) +
              (placement == Placement::standing ? std::string(" reset the simulator (standing)")
                                                : " laid the simulated robot " + how + (pose ? " in a pose" : "")));
  send("ok%sim_reset");
}

void Session::cmd_sim_time(const Message& m) {
  const std::string& w = m.word;
  if (!server_.loop.supports_sim_time())
    return reply_error(protocol::not_supported, w + " needs simulated time (the sim or ideal backend; this server runs " +
                                                    server_.options.backend + ", which moves in real time)");
  if (w == "sim_time_factor") {
    if (!expect_fields(m, 1, 1, "sim_time_factor%<factor> (1 = real time, 0.25 = four times slower)")) return;
    Error e;
    auto f = protocol::parse_number(m.fields[0], "time factor", &e);
    if (!f) return reply_error(e);
    if (!(*f >= ControlLoop::kMinTimeFactor) || *f > ControlLoop::kMaxTimeFactor)
      return reply_error(protocol::out_of_range, "time factor " + excerpt(m.fields[0]) + " is outside 0.001 .. 100");
    if (!commanding_allowed()) return;
    if (!server_.loop.set_time_factor(*f))
      return reply_error(protocol::not_supported, "sim_time_factor: the " + server_.options.backend +
                                                      " backend sets the loop's pace itself");
    server_.log("client " + std::to_string(id) + " set the time factor to " + format_double(*f));
    return send("ok%sim_time_factor%" + format_double(*f));
  }
  if (!expect_fields(m, 0, 0, "no fields") || !commanding_allowed()) return;
  const bool pause = w == "sim_pause";
  server_.loop.set_paused(pause);
  server_.log("client " + std::to_string(id) + (pause ? " paused" : " resumed") + " the simulation");
  send("ok%" + w);
}

void Session::cmd_status(const Message& m) {
  if (!expect_fields(m, 0, 0, "no fields")) return;
  auto s = server_.loop.snapshot();
  send("status%time=" + seconds_text(s.time) + "%cycle=" + std::to_string(s.cycle) +
       "%rate=" + format_double(server_.options.rate_hz) + "%backend=" + server_.options.backend +
       "%moving=" + (s.moving ? "1" : "0") + "%overruns=" + std::to_string(s.overruns) +
       "%paused=" + (s.paused ? "1" : "0") + "%time_factor=" + format_double(s.time_factor) +
       (server_.loop.supports_sim_reset()
            ? "%fallen=" + std::string(s.fallen ? "1" : "0") + "%falls=" + std::to_string(s.fall_count)
            : std::string()));
}

}  // namespace kme::server
