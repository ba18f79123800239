// kme play's options and the motion it reads for a server, shared by the one-server player
// (commands_robot.cpp) and the fleet player (commands_fleet.cpp: several --server at once).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "commands_sample.hpp"
#include "kme/motion.hpp"
#include "kme/robot.hpp"
#include "server_session.hpp"

namespace kme::cli {

struct PlayOptions {
  ServerOptions server;
  std::vector<std::string> servers;  // every --server given (two or more: a fleet)
  int dds_domain = -1;               // --dds-domain: the servers announced there join the fleet
  double discover_s = 1.5;           // how long to listen for them
  std::string file, robot, format;
  PlaybackCli play;
  bool quiet = false, take_control = false, release = false, detach = false;
};

// the motion read for the server's robot (its joints checked by name and order against the
// server's), and that robot's description when it is known here; fails (exit 1) saying why
Motion load_for_server(const PlayOptions& o, const Session& s, std::optional<RobotDescription>* known);

// kme play FILE --server A --server B ...: the motion starts on every server at one agreed time
int run_play_fleet(const PlayOptions& o);

}  // namespace kme::cli
