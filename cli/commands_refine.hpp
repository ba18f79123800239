// kme refine FILE OUT: a motion improved in simulation (commands_refine.cpp, kme::analysis::refine).
#pragma once

#include <vector>

#include "cli_common.hpp"

namespace kme::cli {

void add_refine_command(CLI::App& app, std::vector<Command>& commands);

}  // namespace kme::cli
