// kme ik, balance, robot import: commands on the robot's body (kme::body, its MuJoCo model).
#pragma once

#include "cli_common.hpp"

namespace kme::cli {

void add_body_commands(CLI::App& app, std::vector<Command>& commands);  // ik, balance, robot import

}  // namespace kme::cli
