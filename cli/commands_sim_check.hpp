// kme check --sim (commands_sim_check.cpp) and kme robust (commands_robust.cpp): a motion played on
// the robot's MuJoCo model as kme-server plays it. What both share: the motion and its robot, the
// start (--start), the thresholds.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "cli_common.hpp"
#include "kme/motion.hpp"

#ifdef KME_HAVE_ANALYSIS
#include "kme/analysis/rollout_runner.hpp"
#include "kme/analysis/sim_check.hpp"
#endif

namespace kme::cli {

// the options of `kme check --sim` (also kme robust's)
struct SimCheckCmdOptions {
  bool sim = false;
  // standing | pose:N | FILE.json, or lying: face-up | face-down | side-left | side-right, in the
  // motion's first pose, or LYING:rest | LYING@N | LYING:FILE.json
  std::string start;           // "": the motion's own (a .kmotion's "start"), else standing
  std::string goal = "auto";  // auto (the motion's own "goal", else by the start) | stand-up | stay-up | end-pose
  double settle = 1.0, scale = 1.0;
  double max_tracking = 0.25, max_slip = 0.05, end_tolerance = 0.1;
};

// adds --sim, --start, --settle, --scale, --max-tracking, --max-slip, --end-tolerance to `check`;
// `with_flag` false (kme robust): all but --sim
void add_sim_check_options(CLI::App* sub, SimCheckCmdOptions& o, bool with_flag);

// what kme check passes on when --sim is given
struct SimCheckInput {
  std::string file, robot, from;
  bool json = false;
  double rate = 100, torque_window = 5.0;
  std::string start_pose;  // kme check --start-pose: standing at it (as --start FILE)
};
int run_sim_check(const SimCheckCmdOptions& o, const SimCheckInput& in);

// kme robust (commands_robust.cpp)
void add_robust_command(CLI::App& app, std::vector<Command>& commands);

#ifdef KME_HAVE_ANALYSIS
// the motion and its robot, or a failure naming the file
struct SimMotion {
  Motion motion;
  RobotDescription robot;
  Diagnostics warnings;
};
SimMotion load_sim_motion(const std::string& file, const std::string& robot, const std::string& from);
// --start for this motion: standing, pose:N (1-based), a pose file, or a lying start (face-up,
// face-down, side-left, side-right) in the motion's first pose, the rest pose (:rest), pose N (@N)
// or a pose file (:FILE)
analysis::SimStart parse_sim_start(const std::string& text, const SimMotion& m);
analysis::SimCheckOptions sim_check_options(const SimCheckCmdOptions& o, double rate, double torque_window,
                                            const SimMotion& m);
// --start as given, else the motion's own start, else standing
std::string effective_start(const SimCheckCmdOptions& o, const SimMotion& m);
// kme robust and kme refine: `run` on this process's threads (no runner), or, started by mpirun
// or srun, as one rank of the job, where a failure ends every rank naming the rank. `each_would`
// says what every process would repeat in a kme built without Open MPI ("run every trial")
int on_rollout_runner(int jobs, double mpi_timeout, const std::string& each_would,
                      const std::function<int(analysis::RolloutRunner*)>& run);
#endif

}  // namespace kme::cli
