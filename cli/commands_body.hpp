// kme ik, balance, robot import: commands on the robot's body (kme::body, its MuJoCo model).
#pragma once

#include "cli_common.hpp"

namespace kme::cli {

void add_body_commands(CLI::App& app, std::vector<Command>& commands);  // ik, balance, robot import
#if KME_HAVE_BODY
void add_balance_command(CLI::App& app, std::vector<Command>& commands);  // commands_balance.cpp
#endif

}  // namespace kme::cli
