// kme play, capture, sensors, stiffness: commands that talk to a kme-server.
#pragma once

#include "cli_common.hpp"

namespace kme::cli {

// exit codes of these commands besides exit_ok, exit_failure and exit_usage
enum RobotExit : int {
  exit_not_completed = 4,  // `kme play`: the motion was stopped or replaced before it completed
  exit_interrupted = 130,  // `kme play`: Ctrl-C (SIGINT); the motion was stopped, the robot holds
};

void add_server_commands(CLI::App& app, std::vector<Command>& commands);  // play, capture, sensors, stiffness
void add_record_command(CLI::App& app, std::vector<Command>& commands);   // record (commands_record.cpp)

}  // namespace kme::cli
