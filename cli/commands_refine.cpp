// kme refine FILE OUT --goal G [--start S] [--budget N] [--trials-per-candidate K] [--seed S]: the
// motion as the seed of a CMA-ES search in simulation over its transition times and joint offsets,
// every candidate scored on the same K randomized robots of kme robust (kme::analysis::refine).
// OUT is written in its format; progress on stderr; the before/after report on stdout (or JSON).
// Deterministic for a seed whatever --jobs, and whatever the number of processes under mpirun or
// srun (rank 0 writes OUT and prints; docs/refine.md "Beyond one machine"). docs/refine.md.
#include "commands_refine.hpp"

#include <iostream>
#include <memory>
#include <sstream>

#include "commands_sim_check.hpp"
#include "kme/numbers.hpp"

#ifdef KME_HAVE_ANALYSIS
#include "commands_sample.hpp"
#include "kme/analysis/refine.hpp"
#include "kme/body/model.hpp"
#include "kme/interpolation/resample.hpp"
#endif

namespace kme::cli {

namespace {

struct RefineCmdOptions {
  std::string file, out, robot, from, to;
  long budget = 1000;
  int trials = 8, jobs = 0;
  std::uint64_t seed = 1;
  double rate = 100, max_offset = 0.3, min_scale = 0.5, max_scale = 2.0, mpi_timeout = 300;
  std::vector<std::string> vary = {"time", "joints"}, joints;
  bool asymmetric = false, json = false, quiet = false;
  SimCheckCmdOptions sim;
};

#ifdef KME_HAVE_ANALYSIS

std::string percent(double rate) { return format_fixed(100 * rate, 0) + " %"; }

std::string seconds_or_dash(double s) { return s >= 0 ? format_fixed(s, 2) + " s" : std::string("-"); }

nlohmann::json null_or(double v) { return v >= 0 ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json score_json(const analysis::RefineScore& s) {
  return {{"score", s.score},
          {"trials", s.trials},
          {"successes", s.successes},
          {"success_rate", s.success_rate},
          {"upright_time", null_or(s.upright_time)},
          {"fall_time", null_or(s.fall_time)},
          {"peak_torque", s.peak_torque}};
}

nlohmann::json report_json(const analysis::RefineReport& r, const RefineCmdOptions& o, const std::string& robot,
                           const std::string& start) {
  auto joints = nlohmann::json::array();
  for (const auto& c : r.joint_changes)
    joints.push_back({{"joint", c.joint}, {"pose", c.pose + 1}, {"before", c.before}, {"after", c.after}});
  auto poses = nlohmann::json::array();
  for (const auto& p : r.pose_changes)
    poses.push_back({{"pose", p.pose + 1},
                     {"time_before", p.time_before},
                     {"time_after", p.time_after},
                     {"joint", p.joint.empty() ? nlohmann::json(nullptr) : nlohmann::json(p.joint)},
                     {"joint_change", p.joint_change}});
  return {{"file", o.file},
          {"out", o.out},
          {"robot", robot},
          {"start", start},
          {"goal", analysis::to_string(r.goal)},
          {"seed", o.seed},
          {"trials_per_candidate", o.trials},
          {"budget", o.budget},
          {"variables", {{"total", r.variables}, {"times", r.time_variables}, {"joint_offsets", r.joint_variables}}},
          {"population", r.lambda},
          {"generations", r.generations},
          {"candidates", r.candidates},
          {"rejected", r.rejected},
          {"rejected_kinematic", r.rejected_kinematic},
          {"rejected_collision", r.rejected_collision},
          {"rollouts", r.rollouts},
          {"improved", r.improved},
          {"before", score_json(r.before)},
          {"after", score_json(r.after)},
          {"joint_changes", joints},
          {"pose_changes", poses},
          {"wall", r.wall},
          {"jobs", r.jobs},
          {"processes", r.processes}};
}

void print_report(const analysis::RefineReport& r, const RefineCmdOptions& o, const std::string& robot,
                  const std::string& start) {
  std::cout << o.file << " on " << robot << ", refined for " << analysis::to_string(r.goal) << " starting " << start
            << ": " << r.candidates << " candidates (" << r.rejected << " rejected: " << r.rejected_kinematic
            << " by limits, speeds or times, " << r.rejected_collision << " by self-collision), "
            << r.rollouts << " of " << o.budget << " rollouts, " << format_fixed(r.wall, 1) << " s on "
            << (r.processes > 1 ? std::to_string(r.processes) + " processes x " : std::string()) << r.jobs << " thread"
            << (r.jobs > 1 ? "s" : "") << "\n";
  std::cout << "variables: " << r.variables << " (" << r.time_variables << " transition times, " << r.joint_variables
            << " joint offsets" << (o.asymmetric ? "" : ", mirrored pairs together") << "), population " << r.lambda
            << ", " << r.generations << " generations, seed " << o.seed << "\n";
  std::cout << "\non the same " << o.trials << " randomized trials   before      after\n";
  auto row = [](const std::string& name, const std::string& a, const std::string& b) {
    std::cout << "  " << pad(name, 32) << pad(a, 12) << b << "\n";
  };
  row("success", percent(r.before.success_rate), percent(r.after.success_rate));
  if (r.goal == analysis::SimGoal::stand_up)
    row("time to upright (mean)", seconds_or_dash(r.before.upright_time), seconds_or_dash(r.after.upright_time));
  else
    row("fall time (mean of falls)", seconds_or_dash(r.before.fall_time), seconds_or_dash(r.after.fall_time));
  row("peak torque / effort (mean)", percent(r.before.peak_torque), percent(r.after.peak_torque));
  if (!r.improved) {
    std::cout << "\nno candidate did better than the motion itself: OUT is the motion as it was\n";
  } else {
    std::cout << "\nPOSE  TIME BEFORE  TIME AFTER  LARGEST JOINT CHANGE\n";
    for (const auto& p : r.pose_changes)
      std::cout << pad_left(std::to_string(p.pose + 1), 4) << "  " << pad_left(format_fixed(p.time_before, 3), 11) << "  "
                << pad_left(format_fixed(p.time_after, 3), 10) << "  "
                << (p.joint.empty() || p.joint_change == 0 ? std::string("-")
                                                           : p.joint + " " + (p.joint_change > 0 ? "+" : "") +
                                                                 format_fixed(p.joint_change, 3) + " rad")
                << "\n";
    if (!r.joint_changes.empty()) {
      std::cout << "\nlargest change per joint:\n";
      for (const auto& c : r.joint_changes)
        if (c.after != c.before)
          std::cout << "  " << pad(c.joint, 16) << " pose " << pad(std::to_string(c.pose + 1), 4) << format_fixed(c.before, 3)
                    << " -> " << format_fixed(c.after, 3) << " rad\n";
    }
  }
  std::cout << "\nwrote " << o.out << "; check it with: kme robust " << o.out << " --trials 100\n";
}

analysis::RefineOptions refine_options(const RefineCmdOptions& o, const SimMotion& m, analysis::RolloutRunner* runner) {
  analysis::RefineOptions ro;
  ro.trials.trials = o.trials;
  ro.trials.seed = o.seed;
  ro.trials.jobs = o.jobs;
  ro.trials.runner = runner;
  ro.trials.check = sim_check_options(o.sim, o.rate, 5.0, m);
  ro.budget = o.budget;
  ro.seed = o.seed;
  ro.vary_time = ro.vary_joints = false;
  for (const auto& v : o.vary) {
    if (v == "time") ro.vary_time = true;
    else if (v == "joints") ro.vary_joints = true;
    else fail("--vary: '" + excerpt(v) + "' is not something refine varies (time, joints)", exit_usage);
  }
  ro.asymmetric = o.asymmetric;
  ro.joints = o.joints;
  for (const auto& j : o.joints)
    if (m.robot.index_of(j) < 0) fail("--joints: '" + excerpt(j) + "' is not a joint of robot '" + m.robot.name + "'", exit_usage);
  ro.max_offset = o.max_offset;
  ro.min_time_scale = o.min_scale;
  ro.max_time_scale = o.max_scale;
  if (!o.quiet && (!runner || runner->root()))
    ro.progress = [](const analysis::RefineProgress& p) {
      std::cerr << "kme refine: generation " << p.generation << ": " << p.candidates << " candidates (" << p.rejected
                << " rejected), " << p.rollouts
                << " rollouts, best " << percent(p.best_success_rate) << " (seed " << percent(p.seed_success_rate)
                << ", score " << format_fixed(p.best_score, 5) << ")\n";
    };
  return ro;
}

// OUT in its format; the original .kme holds linear poses only: its writer resamples others
void write_out(const RefineCmdOptions& o, const Motion& motion, const RobotDescription& robot, MotionFormat format) {
  Diagnostics written;
  std::vector<std::string> losses;
  const std::string error = write_motion_file(o.out, motion, &robot, format, &written, &losses);
  if (!error.empty()) fail(written.has_errors() ? error_line(written, o.out, false) : error);
  print_warnings(written, o.out);
  print_losses(o.out, format, losses);
}

// the search on `runner` (null: this process's threads); only the root (rank 0) writes and prints
int refine_on(const RefineCmdOptions& o, analysis::RolloutRunner* runner) {
  const bool root = !runner || runner->root();
  const MotionFormat out_format = format_of(o.out, format_option(o.to, "--out-format"), "--out-format");
  const SimMotion m = load_sim_motion(o.file, o.robot, o.from);
  const analysis::RefineOptions ro = refine_options(o, m, runner);
  std::string error;
  const auto body = body::BodyModel::load(m.robot, &error);
  if (!body) fail("robot '" + m.robot.name + "': " + error);
  if (!o.json && root) print_warnings(m.warnings, o.file);
  const analysis::RefineReport r = analysis::refine(m.motion, body, ro);
  if (!r.error.empty()) fail(o.file + ": not refined: " + r.error + "; nothing written");
  // the refined motion says what it was refined for, where the seed did not
  const std::string start = effective_start(o.sim, m);
  Motion out = r.motion;
  if (out.goal.empty()) out.goal = analysis::to_string(r.goal);
  if (out.start.empty() && is_motion_start(start)) out.start = start;
  if (!root) return exit_ok;  // the other ranks write and print nothing
  write_out(o, out, m.robot, out_format);
  if (o.json)
    std::cout << report_json(r, o, m.robot.name, start).dump(2) << "\n";
  else
    print_report(r, o, m.robot.name, start);
  return exit_ok;
}

int run_refine(const RefineCmdOptions& o) {
  return on_rollout_runner(o.jobs, o.mpi_timeout, "run the whole search",
                           [&](analysis::RolloutRunner* runner) { return refine_on(o, runner); });
}

#else

int run_refine(const RefineCmdOptions&) { fail("kme refine needs the simulator: this kme was built without MuJoCo"); }

#endif

}  // namespace

void add_refine_command(CLI::App& app, std::vector<Command>& commands) {
  auto o = std::make_shared<RefineCmdOptions>();
  o->sim.goal = "auto";
  auto* sub = app.add_subcommand("refine", "improve a motion in simulation: CMA-ES over its transition times and joint "
                                           "offsets, every candidate on the same randomized robots");
  sub->add_option("FILE", o->file, "motion file, the seed (" + motion_file_types() + ")")->required();
  sub->add_option("OUT", o->out, "the refined motion, written in its format (by extension, or --to)")->required();
  sub->add_option("--robot", o->robot, "robot: a bundled name (see 'kme robots') or a robot description file")
      ->option_text("NAME|FILE");
  add_format_option(sub, &o->from);
  add_out_format_option(sub, &o->to);
  sub->add_option("--budget", o->budget, "simulated rollouts in all, the seed's included (default 1000)")
      ->check(CLI::Range(1L, 100000000L))
      ->option_text("ROLLOUTS");
  sub->add_option("--trials-per-candidate", o->trials,
                  "randomized trials per candidate, the same K robots for every candidate (default 8)")
      ->check(CLI::Range(1, 10000))
      ->option_text("K");
  sub->add_option("--seed", o->seed, "seed of the robots and of the search: the same seed gives the same OUT (default 1)")
      ->option_text("S");
  sub->add_option("--jobs", o->jobs,
                  "threads (default: every core; under mpirun: per process, the host's cores shared); the result does "
                  "not depend on it")
      ->check(CLI::Range(1, 1024))
      ->option_text("J");
  sub->add_option("--mpi-timeout", o->mpi_timeout,
                  "under mpirun or srun: a process silent this long while it owes rollouts is lost, and the job ends "
                  "naming it (default 300)")
      ->check(CLI::Range(0.1, 1e6))
      ->option_text("S");
  sub->add_option("--vary", o->vary, "what to vary: time (each transition's), joints (offsets per pose); default both")
      ->delimiter(',')
      ->check(CLI::IsMember({"time", "joints"}))
      ->option_text("time,joints");
  sub->add_option("--joints", o->joints, "offsets only for these joints (comma-separated; default: every joint a pose sets)")
      ->delimiter(',')
      ->option_text("NAMES");
  sub->add_flag("--asymmetric", o->asymmetric, "each joint its own offset (default: mirrored pairs move together)");
  sub->add_option("--max-offset", o->max_offset, "largest joint offset per pose, rad (default 0.3)")
      ->check(CLI::Range(0.0, 3.2))
      ->option_text("RAD");
  sub->add_option("--min-time-scale", o->min_scale, "shortest transition, times its own (default 0.5)")
      ->check(CLI::Range(0.05, 1.0))
      ->option_text("X");
  sub->add_option("--max-time-scale", o->max_scale, "longest transition, times its own (default 2)")
      ->check(CLI::Range(1.0, 20.0))
      ->option_text("X");
  sub->add_option("--rate", o->rate, "control rate in Hz (default 100, kme-server's)")->check(CLI::Range(1.0, 10000.0))->option_text("HZ");
  add_sim_check_options(sub, o->sim, false);
  sub->add_flag("-q,--quiet", o->quiet, "no progress on stderr");
  sub->add_flag("--json", o->json,
                "print JSON: file, out, robot, start, goal, seed, trials_per_candidate, budget, variables, population, "
                "generations, candidates, rejected (rejected_kinematic, rejected_collision), rollouts, improved, before and after (score, successes, "
                "success_rate, upright_time, fall_time, peak_torque), joint_changes, pose_changes, wall, jobs, processes");
  sub->footer("The trials are kme robust's (its default ranges), robot i of every candidate drawn from (--seed, i). "
              "Before/after are measured on those same trials; check OUT on fresh ones with 'kme robust OUT --trials 100 "
              "--seed 2'. Objective, bounds: docs/refine.md.\n"
              "Exit status: 0 OUT written (also when nothing beat the seed: then OUT is the seed), 1 the file could "
              "not be read or OUT not written, 2 usage error.\n"
              "Under 'mpirun -np N kme refine ...' (or srun) the rollouts are spread over the N processes, OUT is the "
              "same byte for byte, and only rank 0 writes it and prints (docs/refine.md).");
  commands.push_back({sub, [o] { return run_refine(*o); }});
}

}  // namespace kme::cli
