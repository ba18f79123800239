// kme robust FILE --trials N --seed S [--jobs J]: the physics check on N randomized robots in
// parallel (kme::analysis::run_trials); the success rate, where failures start, the weakest
// parameters. Deterministic for a seed whatever --jobs, and whatever the number of processes under
// mpirun or srun (rank 0 prints; docs/refine.md "Beyond one machine"). docs/safety.md "Robustness".
#include <cmath>
#include <iostream>
#include <memory>

#include "commands_behaviour.hpp"
#include "commands_sim_check.hpp"
#include "kme/behaviour_file.hpp"
#include "kme/numbers.hpp"

#ifdef KME_HAVE_ANALYSIS
#include "kme/analysis/robust.hpp"
#include "kme/body/model.hpp"
#endif

namespace kme::cli {

namespace {

struct RobustCmdOptions {
  std::string file, robot, from;
  int trials = 20, jobs = 0;
  std::uint64_t seed = 1;
  double rate = 100, min_success = 1.0, mpi_timeout = 300;
  bool json = false, verbose = false;
  SimCheckCmdOptions sim;
  // percent, ms, rad as on the command line
  double mass = 10, com = 5, friction = 20, strength = 10, damping = 20, latency_ms = 20;
  double noise = 0.002, imu_noise = 0.02, jitter = 0.02, lying_tilt = 0.05, drop = 0.02;
};

#ifdef KME_HAVE_ANALYSIS

std::string pose_name(int pose) { return pose >= 0 ? "in pose " + std::to_string(pose + 1) : "after the motion"; }

nlohmann::json pose_json(int pose) { return pose >= 0 ? nlohmann::json(pose + 1) : nlohmann::json(nullptr); }

nlohmann::json report_json(const analysis::RobustReport& r, const RobustCmdOptions& o, const analysis::RobustRanges& g,
                           const SimMotion& m, const std::string& start, analysis::SimGoal goal) {
  auto poses = nlohmann::json::array();
  for (const auto& f : r.failure_poses) poses.push_back({{"pose", pose_json(f.pose)}, {"kind", f.kind}, {"count", f.count}});
  auto params = nlohmann::json::array();
  for (const auto& e : r.parameters)
    params.push_back({{"name", e.name},
                      {"worst_third", e.worst_third},
                      {"worst_failure_rate", e.worst_failure_rate},
                      {"rest_failure_rate", e.rest_failure_rate},
                      {"low", e.low},
                      {"high", e.high}});
  auto trials = nlohmann::json::array();
  const auto& names = analysis::trial_parameter_names();
  for (const auto& t : r.results) {
    nlohmann::json p = nlohmann::json::object();
    const auto values = analysis::trial_parameter_values(t.parameters);
    for (std::size_t k = 0; k < names.size(); ++k) p[names[k]] = values[k];
    trials.push_back({{"trial", t.trial + 1},
                      {"success", t.success},
                      {"fell", t.fell},
                      {"fall_time", t.fell ? nlohmann::json(t.fall_time) : nlohmann::json(nullptr)},
                      {"fall_pose", t.fell ? pose_json(t.fall_pose) : nlohmann::json(nullptr)},
                      {"completed", t.completed},
                      {"end_error", t.end_error},
                      {"stood_up", t.stood_up},
                      {"verdict", t.verdict},
                      {"parameters", p}});
  }
  return {{"robot", m.robot.name},
          {"start", start},
          {"goal", analysis::to_string(goal)},
          {"seed", o.seed},
          {"trials", r.trials},
          {"successes", r.successes},
          {"success_rate", r.success_rate},
          {"ranges",
           {{"mass", g.mass},
            {"com", g.com},
            {"friction", g.friction},
            {"strength", g.strength},
            {"damping", g.damping},
            {"latency", g.latency},
            {"position_noise", g.position_noise},
            {"imu_noise", g.imu_noise},
            {"jitter", g.jitter},
            {"lying_tilt", g.lying_tilt},
            {"drop", g.drop}}},
          {"end_tolerance", o.sim.end_tolerance},
          {"failure_poses", poses},
          {"parameters", params},
          {"results", trials}};
}

// the trials, seed, threads and ranges of the command line
analysis::RobustOptions robust_options(const RobustCmdOptions& o) {
  analysis::RobustOptions ro;
  ro.trials = o.trials;
  ro.seed = o.seed;
  ro.jobs = o.jobs;
  analysis::RobustRanges& g = ro.ranges;
  g.mass = o.mass / 100;
  g.com = o.com / 100;
  g.friction = o.friction / 100;
  g.strength = o.strength / 100;
  g.damping = o.damping / 100;
  g.latency = o.latency_ms / 1000;
  g.position_noise = o.noise;
  g.imu_noise = o.imu_noise;
  g.jitter = o.jitter;
  g.lying_tilt = o.lying_tilt;
  g.drop = o.drop;
  return ro;
}

// the trials on `runner` (null: this process's threads); only the root (rank 0) prints
int robust_on(const RobustCmdOptions& o, analysis::RolloutRunner* runner) {
  const bool root = !runner || runner->root();
  const SimMotion m = load_sim_motion(o.file, o.robot, o.from);
  analysis::RobustOptions ro = robust_options(o);
  ro.runner = runner;
  ro.check = sim_check_options(o.sim, o.rate, 5.0, m);
  const analysis::RobustRanges& g = ro.ranges;
  std::string error;
  const auto body = body::BodyModel::load(m.robot, &error);
  if (!body) fail("robot '" + m.robot.name + "': " + error);
  const analysis::RobustReport r = analysis::run_trials(m.motion, body, ro);
  if (!r.error.empty()) fail(o.file + ": not simulated: " + r.error);
  const std::string start = effective_start(o.sim, m);
  if (root && o.json) {
    std::cout << report_json(r, o, g, m, start, analysis::resolve_goal(ro.check.goal, ro.check.start, true)).dump(2)
              << "\n";
  } else if (root) {  // the other ranks print nothing
    print_warnings(m.warnings, o.file);
    std::cout << o.file << " on " << m.robot.name << ", " << r.trials << " randomized trials (seed " << o.seed
              << ", starting " << start << ", goal "
              << analysis::to_string(analysis::resolve_goal(ro.check.goal, ro.check.start, true)) << "): " << r.successes
              << " succeeded ("
              << format_fixed(100 * r.success_rate, 0) << " %) in " << format_fixed(r.wall, 1) << " s on "
              << (r.processes > 1 ? std::to_string(r.processes) + " processes x " : std::string()) << r.jobs << " thread"
              << (r.jobs > 1 ? "s" : "") << "\n";
    std::cout << "ranges: mass +-" << human_number(o.mass) << " %, CoM +-" << human_number(o.com) << " % of the link, friction +-"
              << human_number(o.friction) << " %, servo strength +-" << human_number(o.strength) << " %, damping +-"
              << human_number(o.damping) << " %, latency 0-" << human_number(o.latency_ms) << " ms, noise 0-"
              << human_number(o.noise) << " rad, start jitter +-" << human_number(o.jitter) << " rad"
              << (ro.check.start.lying() ? ", lying tilt +-" + human_number(o.lying_tilt) + " rad, drop 0-" +
                                               human_number(o.drop) + " m"
                                         : std::string())
              << "\n";
    if (!r.failure_poses.empty()) {
      std::cout << "\nfailures start:\n";
      for (const auto& f : r.failure_poses)
        std::cout << "  " << pad_left(std::to_string(f.count), 4) << "  "
                  << (f.kind == "fall"       ? "fell " + pose_name(f.pose)
                      : f.kind == "stand_up" ? std::string("did not stand up")
                                             : std::string("did not end at the last pose"))
                  << "\n";
      std::cout << "\nweakest parameters (failure rate in the worst third of the trials vs the rest):\n";
      for (const auto& e : r.parameters)
        std::cout << "  " << pad(e.name, 9) << " " << pad(e.worst_third, 6) << " (" << human_number(std::round(e.low * 1000) / 1000) << " .. "
                  << human_number(std::round(e.high * 1000) / 1000) << "): " << format_fixed(100 * e.worst_failure_rate, 0) << " % vs "
                  << format_fixed(100 * e.rest_failure_rate, 0) << " %\n";
    }
    if (o.verbose) {
      std::cout << "\nTRIAL  RESULT\n";
      for (const auto& t : r.results)
        std::cout << pad_left(std::to_string(t.trial + 1), 5) << "  "
                  << (t.success ? std::string("ok")
                                : t.fell ? "fell at " + format_fixed(t.fall_time, 2) + " s " + pose_name(t.fall_pose)
                                         : t.verdict)
                  << "\n";
    }
  }
  return r.success_rate + 1e-12 >= o.min_success ? exit_ok : exit_findings;
}

int run_robust(const RobustCmdOptions& o) {
  const int launched = analysis::mpi_launch_size();
  // a behaviour: its own trials, threads only (commands_behaviour.cpp)
  if (is_behaviour_path(o.file)) {
    if (launched > 1) fail("kme robust FILE.kbeh runs on one machine's threads; run it without mpirun", exit_usage);
    return run_robust_behaviour(o.file, o.robot, o.sim, o.rate, robust_options(o), o.min_success, o.json);
  }
  return on_rollout_runner(o.jobs, o.mpi_timeout, "run every trial",
                           [&](analysis::RolloutRunner* runner) { return robust_on(o, runner); });
}

#else

int run_robust(const RobustCmdOptions&) { fail("kme robust needs the simulator: this kme was built without MuJoCo"); }

#endif

}  // namespace

void add_robust_command(CLI::App& app, std::vector<Command>& commands) {
  auto o = std::make_shared<RobustCmdOptions>();
  auto* sub = app.add_subcommand("robust", "does a motion survive a robot that is not quite the model? the physics check "
                                           "on N randomized robots, in parallel");
  sub->add_option("FILE", o->file, "motion file (" + motion_file_types() + ")")->required();
  sub->add_option("--robot", o->robot, "robot: a bundled name (see 'kme robots') or a robot description file")
      ->option_text("NAME|FILE");
  add_format_option(sub, &o->from);
  sub->add_option("--trials", o->trials, "number of randomized trials (default 20)")->check(CLI::Range(1, 100000))->option_text("N");
  sub->add_option("--seed", o->seed, "seed: the same seed gives the same report, whatever --jobs (default 1)")->option_text("S");
  sub->add_option("--jobs", o->jobs, "threads (default: every core; under mpirun: per process, the host's cores shared)")
      ->check(CLI::Range(1, 1024))
      ->option_text("J");
  sub->add_option("--mpi-timeout", o->mpi_timeout,
                  "under mpirun or srun: a process silent this long while it owes trials is lost, and the job ends "
                  "naming it (default 300)")
      ->check(CLI::Range(0.1, 1e6))
      ->option_text("S");
  sub->add_option("--rate", o->rate, "control rate in Hz (default 100, kme-server's)")->check(CLI::Range(1.0, 10000.0))->option_text("HZ");
  sub->add_option("--min-success", o->min_success, "exit 3 when fewer trials than this share succeed (default 1: any failure)")
      ->check(CLI::Range(0.0, 1.0))
      ->option_text("RATE");
  sub->add_option("--mass", o->mass, "each link's mass and inertia +- PCT % (default 10)")->check(CLI::Range(0.0, 90.0))->option_text("PCT");
  sub->add_option("--com", o->com, "each link's centre of mass +- PCT % of its size, per axis (default 5)")->check(CLI::Range(0.0, 100.0))->option_text("PCT");
  sub->add_option("--friction", o->friction, "friction +- PCT % (default 20)")->check(CLI::Range(0.0, 90.0))->option_text("PCT");
  sub->add_option("--strength", o->strength, "each servo's gain and force limit +- PCT % (default 10)")->check(CLI::Range(0.0, 90.0))->option_text("PCT");
  sub->add_option("--damping", o->damping, "each joint's damping +- PCT % (default 20)")->check(CLI::Range(0.0, 90.0))->option_text("PCT");
  sub->add_option("--latency", o->latency_ms, "command latency 0..MS ms, in whole control cycles (default 20)")->check(CLI::Range(0.0, 1000.0))->option_text("MS");
  sub->add_option("--noise", o->noise, "joint angle noise, standard deviation 0..RAD (default 0.002)")->check(CLI::Range(0.0, 1.0))->option_text("RAD");
  sub->add_option("--imu-noise", o->imu_noise, "IMU noise, standard deviation 0..X (default 0.02)")->check(CLI::Range(0.0, 10.0))->option_text("X");
  sub->add_option("--jitter", o->jitter, "each joint of the start pose +- RAD (default 0.02)")->check(CLI::Range(0.0, 1.0))->option_text("RAD");
  sub->add_option("--lying-tilt", o->lying_tilt, "a lying start's torso tilted +- RAD about each horizontal axis (default 0.05)")
      ->check(CLI::Range(0.0, 0.5))
      ->option_text("RAD");
  sub->add_option("--drop", o->drop, "a lying start dropped from 0 .. M metres above the floor (default 0.02)")
      ->check(CLI::Range(0.0, 0.5))
      ->option_text("M");
  add_sim_check_options(sub, o->sim, false);
  sub->add_flag("-v,--verbose", o->verbose, "list every trial");
  sub->add_flag("--json", o->json,
                "print JSON: robot, start, seed, trials, successes, success_rate, ranges, end_tolerance, failure_poses "
                "(pose, kind, count), parameters (name, worst_third, worst_failure_rate, rest_failure_rate, low, high), "
                "results (per trial)");
  sub->footer("A trial succeeds when its --goal is met: by default, from a lying start, when the robot stood up and "
              "stayed up; else when it did not fall and ended within --end-tolerance of the last pose.\n"
              "Exit status: 0 every trial succeeded (or --min-success was met), 3 not, 1 the file could not be read, "
              "2 usage error. Ranges: docs/safety.md.\n"
              "Under 'mpirun -np N kme robust ...' (or srun) the trials are spread over the N processes, the report "
              "is the same byte for byte, and only rank 0 prints (docs/refine.md).");
  commands.push_back({sub, [o] { return run_robust(*o); }});
}

}  // namespace kme::cli
