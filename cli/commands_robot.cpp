// kme play, capture, sensors, stiffness: commands that talk to a kme-server (kme::client).
#include "commands_robot.hpp"

#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>

#include "commands_behaviour.hpp"
#include "commands_play.hpp"
#include "commands_sample.hpp"
#include "kme/behaviour_file.hpp"
#include "kme/client/client.hpp"
#include "kme/numbers.hpp"
#include "server_session.hpp"
#ifdef KME_HAVE_DDS
#include "kme/server/dds_discovery.hpp"
#endif

namespace kme::cli {

namespace {

using client::Connection;
using client::Millis;

// ---- kme play -------------------------------------------------------------------------------

}  // namespace

Motion load_for_server(const PlayOptions& o, const Session& s, std::optional<RobotDescription>* known) {
  const MotionFormat format = format_of(o.file, format_option(o.format, "--format"), "--format");
  std::optional<RobotDescription> robot = robot_option(o.robot);
  // the robot the server drives, known by the joint names of its hello: no robot file needed here
  const RobotDescription server_robot = robot_for_joints(s.info.robot, s.info.joints);
  auto read = read_motion_for_robot(o.file, robot ? &*robot : nullptr, &server_robot, format, read_options());
  if (!read.motion) fail(error_line(read.diagnostics, o.file));
  if (read.diagnostics.has_errors()) {
    print_warnings(read.diagnostics, o.file);
    fail(error_line(read.diagnostics, o.file) + "; not played");
  }
  print_warnings(read.diagnostics, o.file);
  Motion motion = std::move(*read.motion);

  // whatever robot the file was read for, its joints must be the server's, by name and order
  if (motion.joints != s.info.joints) {
    std::string detail;
    if (motion.joints.size() != s.info.joints.size()) {
      detail = "the file has " + std::to_string(motion.joints.size()) + " joints, the server's robot " +
               std::to_string(s.info.joints.size());
    } else {
      for (std::size_t i = 0; i < motion.joints.size(); ++i)
        if (motion.joints[i] != s.info.joints[i]) {
          detail = "joint " + std::to_string(i + 1) + " is " + motion.joints[i] + " in the file, " +
                   s.info.joints[i] + " on the server";
          break;
        }
    }
    fail(o.file + ": a motion for robot " + (motion.robot.empty() ? "unknown" : motion.robot) +
         ", whose joints do not match the server's robot " + s.info.robot + " (" + detail + ")");
  }
  if (motion.poses.empty()) fail(o.file + ": the motion has no poses; nothing to play");
  // its description, for the rest pose and the limits: the one given, else the bundled robot with
  // the server's joints (whatever the server calls it)
  if (robot) *known = std::move(robot);
  else if (auto bundled = bundled_robot_for_joints(s.info.joints)) *known = std::move(bundled);
  return motion;
}

namespace {

// the progress line on stderr: a bar redrawn in place on a terminal, a line per pose otherwise
class ProgressBar {
 public:
  ProgressBar(std::size_t poses, bool quiet) : poses_(poses), quiet_(quiet), tty_(::isatty(2) == 1) {}
  // pose: the file's pose (0-based) being played; -1 for the return to the rest pose
  void update(int pose, double elapsed, double duration) {
    last_pose_ = pose;
    if (quiet_) return;
    const int width = 20;
    double fraction = duration > 0 ? std::clamp(elapsed / duration, 0.0, 1.0) : 1.0;
    int filled = static_cast<int>(std::lround(fraction * width));
    const std::size_t shown = pose < 0 ? poses_ + 1 : std::clamp<std::size_t>(static_cast<std::size_t>(pose) + 1, 1, poses_);
    line_ = "[" + std::string(static_cast<std::size_t>(filled), '#') +
            std::string(static_cast<std::size_t>(width - filled), '.') + "] " +
            (pose < 0 ? std::string("rest pose") : "pose " + std::to_string(shown) + "/" + std::to_string(poses_)) + " " +
            format_fixed(elapsed, 1) + "/" + format_fixed(duration, 1) + " s";
    if (tty_) {
      std::cerr << "\r" << line_ << "\033[K" << std::flush;
      open_ = true;
      printed_ = line_;
    } else if (shown != shown_) {
      print_line();
    }
    shown_ = shown;
  }
  // ends the bar (before a message, or at the end); on a pipe the last state is printed once more
  // if it was not, so a log shows where the motion ended
  void finish() {
    if (open_) std::cerr << "\n" << std::flush;
    open_ = false;
    if (!quiet_ && !tty_ && !line_.empty() && line_ != printed_) print_line();
  }
  // 1-based pose last reported (the last pose during the return to rest)
  std::size_t pose() const { return last_pose_ < 0 ? poses_ : static_cast<std::size_t>(last_pose_) + 1; }

 private:
  void print_line() {
    std::cerr << line_ << "\n" << std::flush;
    printed_ = line_;
  }
  std::size_t poses_;
  bool quiet_, tty_, open_ = false;
  int last_pose_ = 0;
  std::size_t shown_ = 0;
  std::string line_, printed_;
};

int run_play(PlayOptions o) {
  // a missing file is reported before anything else
  if (!std::ifstream(o.file)) fail(o.file + ": cannot open for reading (does it exist? is it readable?)");
  if (o.dds_domain >= 0) {  // the servers announced on a DDS domain join the ones named
#ifdef KME_HAVE_DDS
    std::string error;
    const auto found = server::discover_servers(o.dds_domain, o.discover_s, &error);
    if (!error.empty()) fail("--dds-domain: " + error, exit_usage);
    if (found.empty())
      fail("--dds-domain " + std::to_string(o.dds_domain) + ": no kme-server announced itself within " +
           format_double(o.discover_s) + " s (were they started with --dds --domain " + std::to_string(o.dds_domain) +
           "? on one network, with the same CYCLONEDDS_URI? docs/ros2.md)");
    for (const auto& a : found)
      if (std::find(o.servers.begin(), o.servers.end(), a) == o.servers.end()) o.servers.push_back(a);
    if (!o.quiet) std::cerr << "kme: found on DDS domain " << o.dds_domain << ": " << joined(found) << std::endl;
#else
    fail("--dds-domain: this kme was built without DDS (Cyclone DDS not found at build time; apt install "
         "cyclonedds-dev cyclonedds-tools and rebuild): name each server with --server",
         exit_usage);
#endif
  }
  if (o.servers.size() > 1) {
    if (is_behaviour_path(o.file)) fail("a behaviour (.kbeh) plays on one server; give one --server", exit_usage);
    return run_play_fleet(o);
  }
  if (o.servers.size() == 1) o.server.server = o.servers[0];
  if (is_behaviour_path(o.file))  // a .kbeh: kme-server runs it (commands_behaviour.cpp)
    return run_play_behaviour(o.server, o.file, o.robot, o.detach, o.take_control, o.quiet);
  if (o.detach) fail("--detach is for behaviours (.kbeh); a motion stops when kme play ends", exit_usage);
  (void)format_of(o.file, format_option(o.format, "--format"), "--format");
  auto s = open_session(o.server, "kme play");
  std::optional<RobotDescription> robot;
  Motion motion = load_for_server(o, *s, &robot);
  // what is played: the range, reversed, looped, back to rest (the same motion `kme sample` resolves)
  const PlaybackMotion played = played_motion(motion, robot ? &*robot : nullptr, o.play, o.file);
  if (played.motion.poses.size() > protocol::max_motion_poses)
    fail(o.file + ": " + std::to_string(played.motion.poses.size()) + " poses to play (with --loop), more than the " +
             std::to_string(protocol::max_motion_poses) + " a server takes",
         exit_usage);
  // the file's pose number of each played pose (-1: the rest pose)
  const auto file_pose = [&](int played_index) {
    if (played_index < 0 || static_cast<std::size_t>(played_index) >= played.source.size()) return 0;
    const std::size_t src = played.source[static_cast<std::size_t>(played_index)];
    return src == static_cast<std::size_t>(-1) ? -1 : static_cast<int>(src);
  };

  SignalGuard guard;
  auto& c = s->connection;
  take_control_if(*s, o.take_control);
  if (auto up = c.upload_motion(played.motion, s->timeout); !up) s->fail_with(up.error(), "uploading the motion");
  // whatever ended before this run must not be taken for its end
  if (auto drained = c.poll_events(Millis(0)); !drained) s->fail_with(drained.error());
  if (caught_signal()) return error_exit("interrupted before the motion started", exit_interrupted);

  // a server of protocol 1 has no approach field: its own ease-in applies
  auto planned = s->info.protocol_version >= 2 ? c.run_motion(o.play.time_scale, 0, o.play.approach, s->timeout)
                                               : c.run_motion(o.play.time_scale, 0, s->timeout);
  if (!planned) s->fail_with(planned.error(), "motion_run");

  ProgressBar bar(motion.poses.size(), o.quiet);
  bar.update(file_pose(0), 0, *planned);
  double duration = *planned;
  auto quiet_since = std::chrono::steady_clock::now();
  int idle_checks = 0;
  std::string held_for;  // why the server held the robot (event%held%<why>), if it did
  while (true) {
    if (caught_signal()) {
      const int sig = caught_signal();
      bar.finish();
      auto stopped = c.stop(Millis(2000));
      if (!stopped) return error_exit("interrupted; stopping the motion failed: " + stopped.error().message());
      return error_exit("interrupted: motion stopped at pose " + std::to_string(bar.pose()) + "/" +
                            std::to_string(motion.poses.size()) + "; the robot holds its pose",
                        sig == SIGTERM ? 128 + SIGTERM : exit_interrupted);
    }
    auto events = c.poll_events(Millis(100));
    if (!events) {
      bar.finish();
      s->fail_with(events.error(), "while playing");
    }
    if (!events->empty()) {
      quiet_since = std::chrono::steady_clock::now();
      idle_checks = 0;
    }
    for (const auto& e : *events) {
      if (auto p = client::as_progress(e)) {
        if (p->duration > 0) duration = p->duration;
        bar.update(file_pose(p->pose), p->elapsed, duration);
      } else if (auto how = client::as_done(e)) {
        const std::string where = "at pose " + std::to_string(bar.pose()) + "/" + std::to_string(motion.poses.size());
        if (*how == "completed") {
          bar.update(file_pose(static_cast<int>(played.motion.poses.size()) - 1), duration, duration);
          bar.finish();
          if (o.release) {
            // limp at the end, on request (ramped by the server)
            if (auto off = c.stiffness_all(0.0, s->timeout); !off) s->fail_with(off.error(), "releasing stiffness");
            std::cerr << "kme: stiffness released: the robot is limp (it falls unless it lies or is held)\n";
          }
          return exit_ok;
        }
        bar.finish();
        if (*how == "stopped" && held_for == "heartbeat")
          return error_exit("the motion was stopped " + where + ": this client sent no heartbeat in time (was it "
                            "stopped or too busy?); the robot holds its pose", exit_not_completed);
        if (*how == "stopped") return error_exit("the motion was stopped " + where + " (by a stop or a disconnect)",
                                                 exit_not_completed);
        if (*how == "preempted")
          return error_exit("the motion was replaced by a newer command " + where + " (another client?)",
                            exit_not_completed);
        return error_exit("the motion ended " + where + ": " + *how, exit_not_completed);
      } else if (client::event_kind(e) == "fault") {
        bar.finish();
        return error_exit("a hardware fault stopped the motion at pose " + std::to_string(bar.pose()) + "/" +
                          std::to_string(motion.poses.size()) + ": " + (e.fields.size() > 1 ? e.fields[1] : std::string("?")) +
                          " (the robot is in its safe state)");
      } else if (client::event_kind(e) == "held") {
        held_for = e.fields.size() > 1 ? e.fields[1] : std::string("?");
      } else if (client::event_kind(e) == "control" && e.fields.size() >= 2 && e.fields[1] == "lost") {
        bar.finish();
        return error_exit("another client (" + (e.fields.size() > 2 ? e.fields[2] : std::string("?")) +
                              ") took control of the robot at pose " + std::to_string(bar.pose()) + "/" +
                              std::to_string(motion.poses.size()) + ", before the motion completed",
                          exit_not_completed);
      }
    }
    // no event for a while: make sure the server is there and still moving
    if (std::chrono::steady_clock::now() - quiet_since > std::chrono::seconds(2)) {
      quiet_since = std::chrono::steady_clock::now();
      auto st = c.status(s->timeout);
      if (!st) {
        bar.finish();
        s->fail_with(st.error(), "while playing");
      }
      if (!st->moving && ++idle_checks >= 2) {
        bar.finish();
        fail(s->where() + ": the robot stopped moving but the server never said the motion ended");
      }
    }
  }
}

// ---- kme capture / sensors ------------------------------------------------------------------

struct ReadOptions {
  ServerOptions server;
  bool json = false;
};

int run_capture(const ReadOptions& o) {
  auto s = open_session(o.server, "kme capture");
  auto pose = s->connection.get_pose(s->timeout);
  if (!pose) s->fail_with(pose.error(), "get_pose");
  if (o.json) {
    nlohmann::ordered_json doc = nlohmann::ordered_json::object();
    for (std::size_t i = 0; i < pose->size(); ++i) doc[s->info.joints[i]] = (*pose)[i];
    std::cout << doc.dump(2) << "\n";
  } else {
    // a table a person reads: names aligned, 4 decimals (--json keeps every digit)
    for (std::size_t i = 0; i < pose->size(); ++i)
      std::cout << pad(s->info.joints[i], 16) << " " << pad_left(format_fixed((*pose)[i], 4), 8) << "\n";
  }
  s->connection.disconnect();
  return exit_ok;
}

int run_sensors(const ReadOptions& o) {
  auto s = open_session(o.server, "kme sensors");
  auto values = s->connection.sensors(s->timeout);
  if (!values) s->fail_with(values.error(), "sensors");
  if (o.json) {
    nlohmann::ordered_json doc = nlohmann::ordered_json::object();
    for (const auto& [name, v] : *values) doc[name] = v;
    std::cout << doc.dump(2) << "\n";
  } else {
    for (const auto& [name, v] : *values) std::cout << pad(name, 16) << " " << pad_left(format_fixed(v, 4), 10) << "\n";
    if (values->empty()) {
      auto st = s->connection.status(s->timeout);
      std::cerr << "kme: note: the server reports no sensors"
                << (st && !st->backend.empty() ? " (backend " + st->backend + ")" : std::string()) << "\n";
    }
  }
  s->connection.disconnect();
  return exit_ok;
}

// ---- kme stiffness --------------------------------------------------------------------------

struct StiffnessOptions {
  ServerOptions server;
  std::string value, chain, joint;
  bool take_control = false;
};

std::optional<double> stiffness_value(const std::string& text) {
  if (text == "on") return 1.0;
  if (text == "off") return 0.0;
  auto v = parse_double(text);
  if (v && std::isfinite(*v) && *v >= 0 && *v <= 1) return v;
  return std::nullopt;
}

int run_stiffness(const StiffnessOptions& o) {
  auto value = stiffness_value(o.value);
  if (!value) fail("stiffness must be on, off or a number from 0 to 1, not '" + excerpt(o.value) + "'", exit_usage);
  auto s = open_session(o.server, "kme stiffness");
  auto& c = s->connection;
  if (!o.joint.empty()) {
    bool known = false;
    for (const auto& j : s->info.joints) known = known || j == o.joint;
    if (!known)
      fail("--joint: robot " + s->info.robot + " has no joint '" + excerpt(o.joint) + "' (its joints: " +
           joined(s->info.joints) + ")");
  }
  take_control_if(*s, o.take_control);
  client::Status done = !o.joint.empty()   ? c.stiffness_joint(o.joint, *value, s->timeout)
                        : !o.chain.empty() ? c.stiffness_chain(o.chain, *value, s->timeout)
                                           : c.stiffness_all(*value, s->timeout);
  if (!done) s->fail_with(done.error(), "stiffness");
  c.disconnect();
  return exit_ok;
}

}  // namespace

void add_server_commands(CLI::App& app, std::vector<Command>& commands) {
  {
    auto o = std::make_shared<PlayOptions>();
    auto* sub = app.add_subcommand("play", "play a motion file on the robot of a kme-server");
    sub->add_option("FILE", o->file, "motion file (" + motion_file_types() + ") or behaviour (.kbeh)")->required();
    add_server_options(sub, o->server, &o->servers);
    sub->add_option("--dds-domain", o->dds_domain,
                    "add every kme-server announced on this DDS domain (kme-server --dds; docs/ros2.md) to the --server "
                    "list: a fleet found without naming it")
        ->check(CLI::Range(0, 232))
        ->option_text("N");
    sub->add_option("--discover", o->discover_s, "with --dds-domain: seconds to listen for the servers' announcements")
        ->check(CLI::Range(0.1, 60.0))
        ->capture_default_str()
        ->option_text("S");
    sub->add_option("--robot", o->robot,
                    "read FILE for this robot (a bundled name or a description file); default: an original .kme "
                    "file is read for the server's robot, other files name their own")
        ->option_text("NAME|FILE");
    add_format_option(sub, &o->format, false);
    add_playback_options(sub, o->play);
    sub->add_flag("--release", o->release, "release the stiffness at the end (the robot goes limp: it falls unless held)");
    sub->add_flag("--take-control", o->take_control, take_control_help);
    sub->add_flag("-q,--quiet", o->quiet, "no progress bar on stderr");
    sub->add_flag("--detach", o->detach,
                  "a behaviour (.kbeh): start it and return; kme-server runs it on without this client");
    sub->footer(
        "A behaviour (.kbeh, docs/formats.md) is uploaded with its motions and run by kme-server; the node it is in\n"
        "is shown on stderr; exit 0 it succeeded, 3 it failed, 4 it was stopped.\n"
        "The robot goes from its current pose to pose N by an ease-in (each joint at most at --approach-speed x its\n"
        "velocity limit), then plays on to the end (--to); joints a pose leaves unset stay where they are. 'kme sample'\n"
        "with the same options and --start-pose prints exactly what the server commands. A progress line\n"
        "'[#####.....] pose K/M ELAPSED/TOTAL s' is shown on stderr. Ctrl-C stops the motion (the robot\n"
        "holds the pose it has reached). The file's joints must be the server robot's, in its order.\n"
        "Exit status: 0 the motion completed, 1 the file could not be read or does not fit the server's\n"
        "robot, the connection failed or broke, or the server refused a request, 2 usage error, 4 the\n"
        "motion was stopped or replaced before it completed (another client), 130 Ctrl-C (143 SIGTERM).\n"
        "Several --server: the motion is uploaded to each, their clocks are measured against this machine's, and it\n"
        "starts on all at one agreed time; the offsets and each server's start are reported (docs/protocol.md, Fleets).");
    commands.push_back({sub, [o] { return run_play(*o); }});
  }
  {
    auto o = std::make_shared<ReadOptions>();
    auto* sub = app.add_subcommand("capture", "print the robot's current joint angles (a pose to store)");
    add_server_options(sub, o->server);
    sub->add_flag("--json", o->json, "print a JSON object: joint name -> radians, in the robot's joint order");
    sub->footer("Prints 'JOINT RADIANS' lines in the robot's joint order (hands: 0..1).\n"
                "Exit status: 0 ok, 1 the server could not be reached or refused, 2 usage error.");
    commands.push_back({sub, [o] { return run_capture(*o); }});
  }
  {
    auto o = std::make_shared<ReadOptions>();
    auto* sub = app.add_subcommand("sensors", "print the robot's sensor values (IMU, foot pressure, ...)");
    add_server_options(sub, o->server);
    sub->add_flag("--json", o->json, "print a JSON object: sensor name -> value");
    sub->footer("Prints 'NAME VALUE' lines (docs/protocol.md lists names and units); the ideal backend has none.\n"
                "Exit status: 0 ok, 1 the server could not be reached or refused, 2 usage error.");
    commands.push_back({sub, [o] { return run_sensors(*o); }});
  }
  {
    auto o = std::make_shared<StiffnessOptions>();
    auto* sub = app.add_subcommand("stiffness", "switch the robot's joints stiff or limp (ramped over 0.5 s)");
    sub->add_option("VALUE", o->value, "on, off, or a stiffness from 0 to 1")->required()->option_text("on|off|S");
    auto* chain = sub->add_option("--chain", o->chain, "only this chain (Head, LArm, RArm, LLeg, RLeg, ...)");
    auto* joint = sub->add_option("--joint", o->joint, "only this joint (e.g. HeadYaw)");
    chain->excludes(joint);
    add_server_options(sub, o->server);
    sub->add_flag("--take-control", o->take_control, take_control_help);
    sub->footer("Without --chain or --joint, every joint. A limp robot falls unless someone holds it!\n"
                "Exit status: 0 ok, 1 the server could not be reached or refused, 2 usage error.");
    commands.push_back({sub, [o] { return run_stiffness(*o); }});
  }
}

}  // namespace kme::cli
