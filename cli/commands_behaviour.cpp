// kme check FILE.kbeh [--sim]: a behaviour (docs/formats.md "Behaviours"). Without --sim: it reads,
// every motion it names exists, reads and suits the robot, its joint conditions name the robot's
// joints. With --sim: it runs on the simulated robot (analysis::simulate_behaviour) and each node
// that ended is listed with when and how.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "commands_behaviour.hpp"
#include "commands_robot.hpp"
#include "kme/client/client.hpp"
#include "server_session.hpp"
#include "kme/behaviour_file.hpp"
#include "kme/formats/motion_file.hpp"
#include "kme/interpolation/executor_file.hpp"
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

int run_play_behaviour(const ServerOptions& server, const std::string& file, const std::string& robot_name,
                       bool detach, bool take_control, bool quiet) {
  auto s = open_session(server, "kme play");
  // read for the server's robot, known by its hello, unless --robot says otherwise
  const RobotDescription server_robot = robot_for_joints(s->info.robot, s->info.joints);
  const std::string robot = robot_name.empty() ? std::string() : robot_name;
  LoadedBehaviour b = robot.empty() ? load_behaviour(file, &server_robot) : load_or_fail(file, robot);
  if (robot.empty()) {
    for (const auto& d : b.diagnostics.all())
      if (d.severity == Severity::warning && d.message.find("written for robot") == std::string::npos)
        std::cerr << d.to_string() << "\n";
    if (b.diagnostics.has_errors()) fail(b.diagnostics.first_error() + "; not played");
  }
  if (b.robot->joint_names() != s->info.joints)
    fail(file + ": its motions are for robot '" + b.robot->name + "', the server drives '" + s->info.robot + "'");
  auto& c = s->connection;
  take_control_if(*s, take_control);
  // each motion by the name the behaviour finds it by, then the text (kme::client: the editor's upload too)
  std::ifstream in(file, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (auto up = c.upload_behaviour(text, b.motions, b.motion_names, s->timeout); !up)
    s->fail_with(up.error(), "uploading " + file);
  if (auto drained = c.poll_events(client::Millis(0)); !drained) s->fail_with(drained.error());
  if (auto run = c.run_behaviour(detach, s->timeout); !run) s->fail_with(run.error(), "behaviour_run");
  if (detach) {
    if (!quiet) std::cerr << "kme: " << file << " runs on " << s->where() << ", detached: it goes on without this client\n";
    return exit_ok;
  }
  // its progress: the node it is in, until it ends
  while (true) {
    auto events = c.poll_events(client::Millis(100));
    if (!events) s->fail_with(events.error(), "while the behaviour runs");
    for (const auto& e : *events) {
      // event%behaviour%node%<line>%<keyword>, event%behaviour%end%<how>
      if (client::event_kind(e) != "behaviour" || e.fields.size() < 3) continue;
      if (e.fields[1] == "node" && e.fields.size() >= 4 && !quiet)
        std::cerr << "kme: line " << e.fields[2] << ": " << e.fields[3] << "\n";
      if (e.fields[1] == "end") {
        const std::string& how = e.fields[2];
        if (!quiet) std::cerr << "kme: the behaviour " << how << "\n";
        if (how == "succeeded") return exit_ok;
        if (how == "failed") return exit_findings;
        return exit_not_completed;
      }
    }
  }
}

int run_compile_behaviour(const std::string& file, const std::string& robot_name, const std::string& out_path,
                          double velocity_scale, double approach) {
  const LoadedBehaviour b = load_or_fail(file, robot_name);
  ExecutorFileOptions options;
  options.velocity_scale = velocity_scale;
  options.approach_scale = approach;
  // the bundle: every motion as the executor's .kmx, then the behaviour's text as written
  std::string bundle = "kbx%1\n# " + file + " for robot " + b.robot->name + ", written by kme compile: load it with "
                       "kme::exec::BehaviourPlayer::load_file\n";
  for (std::size_t m = 0; m < b.motions.size(); ++m) {
    const std::string kmx = executor_file_text(b.motions[m], *b.robot, options);
    std::string why;
    if (!executor_accepts(kmx, b.robot->size(), b.motion_files[m], &why))
      fail(b.motion_files[m] + ": cannot be compiled for the executor: " + why);
    bundle += "motion%" + b.motion_names[m] + "\n" + kmx + (kmx.empty() || kmx.back() == '\n' ? "" : "\n") + "end%motion\n";
  }
  std::ifstream in(file, std::ios::binary);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (!text.empty() && text.back() != '\n') text += '\n';
  bundle += "behaviour\n" + text + "end%behaviour\n";
  // the executor loads what is written, or nothing is written
  exec::Executor ex(b.robot->size());
  exec::BehaviourPlayer player;
  std::string why;
  const std::string out = out_path.empty() ? std::filesystem::path(file).replace_extension(".kbx").string() : out_path;
  if (!player.load_bundle(bundle, out, ex, &why)) fail(file + ": the executor would not load the bundle: " + why);
  if (const std::string error = write_file_atomically(out, bundle); !error.empty()) fail(error);
  std::cerr << "kme: wrote " << out << " (the behaviour and its " << b.motions.size() << " motion"
            << (b.motions.size() == 1 ? "" : "s") << " for robot " << b.robot->name
            << "; load it with kme::exec::BehaviourPlayer::load_file)\n";
  return exit_ok;
}

#ifdef KME_HAVE_ANALYSIS
int run_robust_behaviour(const std::string& file, const std::string& robot_name, const SimCheckCmdOptions& sim,
                         double rate, analysis::RobustOptions ro, double min_success, bool json) {
  const LoadedBehaviour b = load_or_fail(file, robot_name);
  if (b.motions.empty()) fail(file + ": the behaviour plays no motion; nothing to simulate");
  if (b.robot->model_file.empty()) fail("robot '" + b.robot->name + "' names no physics model: nothing to simulate");
  const SimMotion m{b.motions.front(), *b.robot, {}};
  SimCheckCmdOptions opts = sim;
  opts.start = behaviour_start(sim.start);
  ro.check = sim_check_options(opts, rate, 5.0, m);
  std::string error;
  const auto body = body::BodyModel::load(*b.robot, &error);
  if (!body) fail("robot '" + b.robot->name + "': " + error);
  const auto r = analysis::robust_behaviour(b, body, ro);
  if (!r.error.empty()) fail(file + ": not simulated: " + r.error);
  // what the failures were: the behaviour's end and where the robot was
  std::map<std::string, int> failures;
  for (const auto& t : r.results)
    if (!t.success) ++failures["the behaviour " + t.status + ", the robot " + t.posture];
  if (json) {
    nlohmann::json results = nlohmann::json::array(), fails = nlohmann::json::array();
    for (const auto& t : r.results)
      results.push_back({{"trial", t.trial}, {"success", t.success}, {"status", t.status}, {"posture", t.posture},
                         {"falls", t.falls}, {"ended", t.ended}});
    for (const auto& [what, count] : failures) fails.push_back({{"what", what}, {"count", count}});
    std::cout << nlohmann::json{{"file", file}, {"robot", b.robot->name}, {"seed", ro.seed}, {"trials", r.trials},
                                {"successes", r.successes}, {"success_rate", r.success_rate}, {"failures", fails},
                                {"results", results}}
                     .dump(2)
              << "\n";
  } else {
    std::cout << file << " on " << b.robot->name << ", " << r.trials << " randomized trials (seed " << ro.seed
              << ", starting " << analysis::to_string(ro.check.start.kind) << "): " << r.successes << " succeeded ("
              << format_fixed(100 * r.success_rate, 0) << " %: the behaviour succeeded and the robot stands) in "
              << format_fixed(r.wall, 1) << " s on " << r.jobs << " thread" << (r.jobs > 1 ? "s" : "") << "\n";
    if (!failures.empty()) {
      std::cout << "\nfailures:\n";
      for (const auto& [what, count] : failures) std::cout << "  " << count << "  " << what << "\n";
    }
  }
  return r.success_rate + 1e-12 >= min_success ? exit_ok : exit_findings;
}
#endif

}  // namespace kme::cli
