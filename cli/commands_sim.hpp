// kme sim: the simulator's controls on a kme-server running the sim backend.
#pragma once

#include "cli_common.hpp"

namespace kme::cli {

// kme sim status | reset | lay | pause | resume | time-factor | hand | release
void add_sim_commands(CLI::App& app, std::vector<Command>& commands);

}  // namespace kme::cli
