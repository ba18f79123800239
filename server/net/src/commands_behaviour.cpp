// The behaviour requests (docs/protocol.md, Behaviours): a client uploads a .kbeh's text line by
// line and its motions by name, then runs it; kme-server steps it at its 100 Hz tick
// (BehaviourHost over the control loop) and tells every extended session the node it is in and
// how it ended. A behaviour run `detached` outlives the session that started it.
#include <algorithm>

#include "kme/numbers.hpp"
#include "net_internal.hpp"

namespace kme::server {

using protocol::Message;

namespace {

constexpr std::size_t max_behaviour_bytes = std::size_t(1) << 20;
constexpr std::size_t max_behaviour_motions = 64;

}  // namespace

void NetServer::Impl::tell_all(const std::string& event) {
  std::vector<std::shared_ptr<Session>> all;
  for (auto& [id, p] : sessions) all.push_back(p);
  for (auto& p : all)
    if (p->extended && !p->closing()) p->send(event);
}

void NetServer::Impl::stop_behaviour(const std::string& why) {
  if (!behaviour) return;
  behaviour->stop();
  log("behaviour stopped (" + why + ")");
  tell_all("event%behaviour%end%stopped");
  behaviour.reset();
  behaviour_owner = 0;
  behaviour_node = -1;
}

void NetServer::Impl::step_behaviour(const Snapshot& s) {
  const BehaviourEnd end = behaviour->step(s);
  // the node it is in, told when it changes: its line and keyword
  const int node = behaviour->current_node();
  if (node != behaviour_node && node > 0) {
    const auto& n = behaviour->tree().nodes[static_cast<std::size_t>(node)];
    tell_all("event%behaviour%node%" + std::to_string(n.line) + "%" + exec::behaviour::op_name(n.op));
  }
  behaviour_node = node;
  if (end == BehaviourEnd::running) return;
  log(std::string("behaviour ") + to_string(end));
  tell_all(std::string("event%behaviour%end%") + to_string(end));
  behaviour.reset();
  behaviour_owner = 0;
  behaviour_node = -1;
}

void Session::cmd_behaviour(const Message& m, const std::string& word) {
  if (word == "behaviour_clear") {
    if (!expect_fields(m, 0, 0, "no fields")) return;
    behaviour_text.clear();
    behaviour_motions.clear();
    return send("ok%behaviour_clear");
  }
  if (word == "behaviour_line") {
    // the rest of the request is one line of the .kbeh (a '%' in it is kept)
    std::string line;
    for (std::size_t i = 0; i < m.fields.size(); ++i) line += (i ? "%" : "") + m.fields[i];
    if (behaviour_text.size() + line.size() + 1 > max_behaviour_bytes)
      return reply_error(protocol::too_long, "the behaviour is longer than 1 MiB (send behaviour_clear)");
    behaviour_text += line + "\n";
    return send("ok%behaviour_line");
  }
  if (word == "behaviour_motion") {
    // the uploaded motion (motion_add) becomes the behaviour's motion of this name
    if (!expect_fields(m, 1, 1, "behaviour_motion%<name>")) return;
    const std::string& name = m.fields[0];
    if (!valid_name(name)) return reply_error(protocol::malformed, "behaviour_motion: " + excerpt(name) + " is not a name ([A-Za-z0-9_.-], at most 63)");
    if (uploaded.poses.empty()) return reply_error(protocol::conflict, "no motion uploaded (send motion_add first)");
    const auto same = std::find_if(behaviour_motions.begin(), behaviour_motions.end(),
                                   [&](const auto& e) { return e.first == name; });
    if (same == behaviour_motions.end() && behaviour_motions.size() >= max_behaviour_motions)
      return reply_error(protocol::server_full, "a behaviour holds at most 64 motions");
    Motion motion = uploaded;
    clear_upload();
    if (same != behaviour_motions.end()) same->second = std::move(motion);
    else behaviour_motions.emplace_back(name, std::move(motion));
    return send("ok%behaviour_motion%" + name);
  }
  if (word == "behaviour_stop") {
    if (!expect_fields(m, 0, 0, "no fields") || !commanding_allowed()) return;
    if (!server_.behaviour) return reply_error(protocol::conflict, "no behaviour runs");
    server_.stop_behaviour("behaviour_stop from client " + std::to_string(id));
    return send("ok%behaviour_stop");
  }
  if (word == "behaviour_run") {
    if (!expect_fields(m, 0, 1, "behaviour_run[%detached]")) return;
    const bool detached = m.fields.size() == 1 && m.fields[0] == "detached";
    if (m.fields.size() == 1 && !detached) return reply_error(protocol::malformed, "behaviour_run: expected 'detached' or nothing");
    if (behaviour_text.empty()) return reply_error(protocol::conflict, "no behaviour uploaded (send behaviour_line first)");
    // the text through the one reader, its motions by their names
    exec::behaviour::Tree tree;
    std::string errors;
    if (!exec::behaviour::parse(behaviour_text, "behaviour", &tree, &errors)) {
      std::replace(errors.begin(), errors.end(), '\n', ';');
      return reply_error(protocol::out_of_range, errors);
    }
    const auto& robot = server_.loop.robot();
    std::vector<Motion> motions;
    std::vector<std::string> names;
    for (auto& n : tree.nodes) {
      if (n.op != exec::behaviour::Op::motion) continue;
      const std::string name = exec::BehaviourPlayer::motion_name(n.motion);
      const auto known = std::find(names.begin(), names.end(), name);
      if (known != names.end()) {
        n.motion_index = static_cast<int>(known - names.begin());
        continue;
      }
      const auto it = std::find_if(behaviour_motions.begin(), behaviour_motions.end(),
                                   [&](const auto& e) { return e.first == name; });
      if (it == behaviour_motions.end())
        return reply_error(protocol::conflict, "behaviour line " + std::to_string(n.line) + ": motion '" + name +
                                                   "' was not uploaded (motion_add, then behaviour_motion%" + name + ")");
      n.motion_index = static_cast<int>(motions.size());
      motions.push_back(it->second);
      names.push_back(name);
    }
    for (auto& c : tree.conditions) {
      if (c.test != exec::behaviour::Test::joint_above && c.test != exec::behaviour::Test::joint_below) continue;
      c.index = robot.index_of(c.subject);
      if (c.index < 0)
        return reply_error(protocol::conflict, "behaviour line " + std::to_string(c.line) + ": robot " + robot.name +
                                                   " has no joint '" + excerpt(c.subject) + "'");
    }
    if (!commanding_allowed()) return;
    if (server_.behaviour) server_.stop_behaviour("a new behaviour from client " + std::to_string(id));
    const std::size_t node_count = tree.nodes.size() - 1;
    server_.behaviour = std::make_unique<BehaviourHost>(server_.loop, std::move(tree), std::move(motions));
    server_.behaviour->start(server_.loop.snapshot());
    server_.behaviour_owner = id;
    server_.behaviour_detached = detached;
    server_.behaviour_node = -1;
    server_.log("client " + std::to_string(id) + " runs a behaviour of " + std::to_string(node_count) + " nodes" +
                (detached ? " (detached)" : ""));
    return send("ok%behaviour_run%" + std::to_string(node_count));
  }
  reply_error(protocol::unknown_command, "unknown command '" + excerpt(word) +
                                             "' (behaviour_clear, behaviour_line, behaviour_motion, behaviour_run, behaviour_stop)");
}

}  // namespace kme::server
