// kme check FILE.kbeh [--sim] (commands_behaviour.cpp)
#pragma once

#include <string>

#include "commands_sim_check.hpp"

namespace kme::cli {

// exit 0: it reads (and with sim: it succeeded), 3: it failed or still ran at the limit
int run_behaviour_check(const std::string& file, const std::string& robot, bool json, bool sim,
                        const SimCheckCmdOptions& sim_options, double rate);

}  // namespace kme::cli
