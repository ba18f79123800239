// kme play FILE --server A --server B ...: one motion on several robots at once (a dance, a demo),
// by kme::client::FleetPlayer; each server gets the motion read for its robot as kme play reads
// it for one. Reported: the offsets, each server's start after the agreed moment, the skew.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "commands_play.hpp"
#include "commands_robot.hpp"
#include "kme/client/fleet.hpp"
#include "kme/numbers.hpp"
#include "kme/protocol/protocol.hpp"

namespace kme::cli {

int run_play_fleet(const PlayOptions& o) {
  client::FleetPlayer fleet;
  for (const std::string& address : o.servers)
    if (auto added = fleet.add(address, "kme play (fleet)", o.server.timeout_ms()); !added) fail(added.error().message());
  // the motion read for each server's robot, as kme play reads it for one
  const auto motion_for = [&](const client::ServerInfo& info, std::string* why) -> std::optional<Motion> {
    Session s;
    s.info = info;
    std::optional<RobotDescription> robot;
    const Motion motion = load_for_server(o, s, &robot);
    const PlaybackMotion played = played_motion(motion, robot ? &*robot : nullptr, o.play, o.file);
    if (played.motion.poses.size() > protocol::max_motion_poses) {
      *why = o.file + ": " + std::to_string(played.motion.poses.size()) + " poses to play, more than a server takes";
      return std::nullopt;
    }
    return played.motion;
  };
  if (auto up = fleet.upload(motion_for, o.take_control); !up) fail(up.error().message());
  SignalGuard guard;
  if (auto started = fleet.start(o.play.time_scale, o.play.approach); !started) fail(started.error().message());
  if (!o.quiet) std::cerr << "kme: " << fleet.schedule() << std::endl;
  while (fleet.running()) {
    if (const int sig = caught_signal()) {
      fleet.stop();
      return error_exit("interrupted: the motion stopped on every server; the robots hold their poses",
                        sig == SIGTERM ? 128 + SIGTERM : exit_interrupted);
    }
    if (auto polled = fleet.poll(client::Millis(10)); !polled)
      return error_exit(polled.error().message(), polled.error().kind == client::Error::Kind::server
                                                      ? static_cast<int>(exit_not_completed)
                                                      : static_cast<int>(exit_failure));
  }
  if (!o.quiet) std::cerr << "kme: " << fleet.report() << std::endl;
  for (const auto& m : fleet.members()) m->connection.disconnect();
  return exit_ok;
}

}  // namespace kme::cli
