// kme check FILE.kbeh [--sim] (commands_behaviour.cpp)
#pragma once

#include <string>

#include "commands_sim_check.hpp"
#ifdef KME_HAVE_ANALYSIS
#include "kme/analysis/robust.hpp"
#endif
#include "server_session.hpp"

namespace kme::cli {

// exit 0: it reads (and with sim: it succeeded), 3: it failed or still ran at the limit
int run_behaviour_check(const std::string& file, const std::string& robot, bool json, bool sim,
                        const SimCheckCmdOptions& sim_options, double rate);

// kme play FILE.kbeh --server ADDR: uploads the behaviour and its motions and runs it on kme-server;
// exit 0 succeeded, 3 failed, 4 stopped (or at once with detach: it runs on without this client)
int run_play_behaviour(const ServerOptions& server, const std::string& file, const std::string& robot, bool detach,
                       bool take_control, bool quiet);

// kme compile FILE.kbeh [-o OUT.kbx]: the behaviour with its motions compiled (.kmx) in one file
// that kme::exec::BehaviourPlayer::load_file loads
int run_compile_behaviour(const std::string& file, const std::string& robot, const std::string& out,
                          double velocity_scale, double approach);

#ifdef KME_HAVE_ANALYSIS
// kme robust FILE.kbeh: the behaviour on ro.trials randomized robots (ro.check is set here from
// `sim` as kme check --sim sets it for a behaviour); exit 3 below min_success
int run_robust_behaviour(const std::string& file, const std::string& robot, const SimCheckCmdOptions& sim, double rate,
                         analysis::RobustOptions ro, double min_success, bool json);
#endif

}  // namespace kme::cli
