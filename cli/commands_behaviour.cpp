// kme check FILE.kbeh [--sim]: a behaviour (docs/formats.md "Behaviours"). Without --sim: it reads,
// every motion it names exists, reads and suits the robot, its joint conditions name the robot's
// joints. With --sim: it runs on the simulated robot (analysis::simulate_behaviour) and each node
// that ended is listed with when and how.
#include <iostream>

#include <nlohmann/json.hpp>

#include "commands_behaviour.hpp"
#include "kme/behaviour_file.hpp"
#include "kme/numbers.hpp"

#ifdef KME_HAVE_ANALYSIS
#include "kme/analysis/behaviour_sim.hpp"
#include "kme/body/model.hpp"
#endif

namespace kme::cli {

namespace {

LoadedBehaviour load_or_fail(const std::string& file, const std::string& robot_name) {
  const auto robot = robot_option(robot_name);
  LoadedBehaviour b = load_behaviour(file, robot ? &*robot : nullptr);
  for (const auto& d : b.diagnostics.all())
    if (d.severity == Severity::warning) std::cerr << d.to_string() << "\n";
  if (b.diagnostics.has_errors()) {
    std::string all;
    for (const auto& d : b.diagnostics.all())
      if (d.severity == Severity::error) all += (all.empty() ? "" : "\n") + d.to_string();
    fail(all + "\n" + file + ": " + std::to_string(b.diagnostics.error_count()) + " error" +
         (b.diagnostics.error_count() == 1 ? "" : "s") + "; the behaviour cannot run");
  }
  return b;
}

std::string motion_list(const LoadedBehaviour& b) {
  std::string s;
  for (const auto& f : b.motion_files) s += (s.empty() ? "" : ", ") + f;
  return s;
}

#ifdef KME_HAVE_ANALYSIS
// a behaviour lies where it starts in the robot's rest pose (a robot that fell), unless the start
// names a pose
std::string behaviour_start(const std::string& start) {
  if (start.empty() || start == "standing" || start.find(':') != std::string::npos || start.find('@') != std::string::npos)
    return start;
  return analysis::split_lying(start) ? start + ":rest" : start;
}
#endif

}  // namespace

int run_behaviour_check(const std::string& file, const std::string& robot_name, bool json, bool sim,
                        const SimCheckCmdOptions& so, double rate) {
  const LoadedBehaviour b = load_or_fail(file, robot_name);
  const auto& tree = *b.tree;
  if (!sim) {
    if (json) {
      nlohmann::json doc = {{"file", file}, {"robot", b.robot->name}, {"nodes", tree.nodes.size() - 1},
                            {"motions", b.motion_files}, {"conditions", tree.condition_names},
                            {"buttons", tree.buttons}, {"errors", nlohmann::json::array()}};
      std::cout << doc.dump(2) << "\n";
    } else {
      std::cout << file << " on " << b.robot->name << ": " << tree.nodes.size() - 1 << " nodes, " << b.motions.size()
                << " motion" << (b.motions.size() == 1 ? "" : "s") << " (" << motion_list(b) << "), "
                << tree.condition_names.size() << " named condition" << (tree.condition_names.size() == 1 ? "" : "s")
                << "; it reads and every motion suits the robot\n";
    }
    return exit_ok;
  }
#ifndef KME_HAVE_ANALYSIS
  (void)so;
  (void)rate;
  fail("kme check --sim needs the simulator: this kme was built without MuJoCo");
#else
  if (b.motions.empty()) fail(file + ": the behaviour plays no motion; nothing to simulate");
  if (b.robot->model_file.empty()) fail("robot '" + b.robot->name + "' names no physics model: nothing to simulate");
  // the start and thresholds as for a motion, the behaviour's first motion standing in for "the motion"
  const SimMotion m{b.motions.front(), *b.robot, {}};
  SimCheckCmdOptions opts = so;
  opts.start = behaviour_start(so.start);
  analysis::SimCheckOptions options = sim_check_options(opts, rate, 5.0, m);
  std::string error;
  const auto body = body::BodyModel::load(*b.robot, &error);
  if (!body) fail("robot '" + b.robot->name + "': " + error);
  const auto r = analysis::simulate_behaviour(b, body, options);
  if (!r.error.empty()) fail(file + ": not simulated: " + r.error);
  if (json) {
    nlohmann::json runs = nlohmann::json::array();
    for (const auto& run : r.runs)
      runs.push_back({{"line", run.line}, {"node", run.what}, {"ended", run.ended}, {"ok", run.ok}});
    nlohmann::json doc = {{"file", file},
                          {"robot", b.robot->name},
                          {"start", r.start},
                          {"status", r.status},
                          {"succeeded", r.succeeded},
                          {"ended", r.ended},
                          {"simulated", r.simulated},
                          {"ended_upright", r.ended_upright},
                          {"posture", r.posture},
                          {"torso_height", r.torso_height},
                          {"standing_height", r.standing_height},
                          {"falls", r.falls},
                          {"runs", runs},
                          {"verdict", r.verdict}};
    std::cout << doc.dump(2) << "\n";
  } else {
    std::cout << file << " on " << b.robot->name << " (MuJoCo), starting " << r.start << ": " << r.verdict << "\n\n";
    std::cout << "  ENDED  LINE  NODE\n";
    for (const auto& run : r.runs)
      std::cout << "  " << format_fixed(run.ended, 2) << "  " << run.line << "  " << run.what
                << (run.ok ? "" : "  (failed)") << "\n";
  }
  return r.succeeded ? exit_ok : exit_findings;
#endif
}

}  // namespace kme::cli
