// kme check FILE --sim: the physics check (kme::analysis::simulate) - the motion played on the
// robot's MuJoCo model by kme-server's own control loop, lock-step, faster than real time. A table
// for people or --json; exit 3 when it fell or broke a threshold. docs/safety.md "Physics check".
#include "commands_sim_check.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <iostream>
#include <numbers>

#include "commands_sample.hpp"
#include "kme/numbers.hpp"

#ifdef KME_HAVE_ANALYSIS
#include "kme/body/model.hpp"
#endif
#ifdef KME_HAVE_MPI
#include "kme/analysis/mpi_runner.hpp"
#endif

namespace kme::cli {

void add_sim_check_options(CLI::App* sub, SimCheckCmdOptions& o, bool with_flag) {
  if (with_flag)
    sub->add_flag("--sim", o.sim,
                  "the physics check instead: play the motion on the robot's MuJoCo model as kme-server does "
                  "(lock-step, faster than real time) and report falls, tracking, torques, foot slip, the end state");
  sub->add_option("--start", o.start,
                  "simulation: where the robot starts: standing (at the rest pose), pose:N (standing at the motion's "
                  "pose N), a pose file (JSON joint -> radians, as 'kme capture --json'), or lying: face-up, face-down, "
                  "side-left, side-right, in the motion's first pose (LYING:rest in the rest pose, LYING@N in pose N, "
                  "LYING:FILE in a pose file); default: the motion's own start (a .kmotion's \"start\"), else standing")
      ->option_text("WHERE");
  sub->add_option("--goal", o.goal,
                  "simulation: what success is: stand-up (upright at the end, held), stay-up (no fall), end-pose (no "
                  "fall, ending in the last pose) or auto (stand-up from a lying start, else stay-up; kme robust: "
                  "end-pose; a .kmotion's own \"goal\" first); default auto")
      ->check(CLI::IsMember({"auto", "stand-up", "stay-up", "end-pose"}))
      ->option_text("GOAL");
  sub->add_option("--settle", o.settle, "simulation: seconds simulated after the motion ends (default 1)")
      ->check(CLI::Range(0.0, 60.0))
      ->option_text("S");
  add_time_scale_option(sub, &o.scale, TimeScaleOld::scale, "simulation: ")->check(CLI::Range(0.01, 100.0));
  sub->add_option("--max-tracking", o.max_tracking,
                  "simulation: a joint more than RAD behind its command is a finding (default 0.25)")
      ->check(CLI::Range(0.0, 10.0))
      ->option_text("RAD");
  sub->add_option("--max-slip", o.max_slip, "simulation: a loaded foot sliding more than M metres is a finding (default 0.05)")
      ->check(CLI::Range(0.0, 10.0))
      ->option_text("M");
  sub->add_option("--end-tolerance", o.end_tolerance,
                  "simulation: every joint must end within RAD of the last pose (default 0.1)")
      ->check(CLI::Range(0.0, 10.0))
      ->option_text("RAD");
}

#ifndef KME_HAVE_ANALYSIS

int run_sim_check(const SimCheckCmdOptions&, const SimCheckInput&) {
  fail("kme check --sim needs the simulator: this kme was built without MuJoCo");
}

#else

SimMotion load_sim_motion(const std::string& file, const std::string& robot_name, const std::string& from) {
  auto loaded = load_motion(file, robot_option(robot_name), format_option(from, "--format"));
  const auto& read = loaded.read.diagnostics;
  if (!loaded.read.motion || read.has_errors()) fail(error_line(read, file) + "; not simulated");
  if (!loaded.robot()) fail(file + ": the robot is not known (" + loaded.robot_note + ")");
  SimMotion m{*loaded.read.motion, *loaded.robot(), read};
  if (m.motion.joints != m.robot.joint_names())
    fail(file + ": the motion's joints are not those of robot '" + m.robot.name + "'");
  if (m.motion.poses.empty()) fail(file + ": the motion has no poses; nothing to simulate");
  if (m.robot.model_file.empty())
    fail("robot '" + m.robot.name + "' names no physics model (<model> in " + m.robot.source_file +
         "): nothing to simulate; use a bundled robot such as --robot nao-academics");
  return m;
}

analysis::SimStart parse_sim_start(const std::string& text, const SimMotion& m) {
  std::string error;
  const auto read = [&m](const std::string& path) { return read_start_pose(path, m.robot); };
  const auto start = analysis::parse_start(text, m.motion, m.robot, read, &error);
  if (!start) fail("--start " + excerpt(text) + ": " + error, exit_usage);
  return *start;
}

std::string effective_start(const SimCheckCmdOptions& o, const SimMotion& m) { return analysis::start_text(o.start, m.motion); }

analysis::SimCheckOptions sim_check_options(const SimCheckCmdOptions& o, double rate, double torque_window,
                                            const SimMotion& m) {
  analysis::SimCheckOptions so;
  so.start = parse_sim_start(effective_start(o, m), m);
  so.goal = analysis::goal_for(o.goal, m.motion);
  so.rate = rate;
  so.time_scale = o.scale;
  so.settle = o.settle;
  so.max_tracking = o.max_tracking;
  so.max_slip = o.max_slip;
  so.end_tolerance = o.end_tolerance;
  so.torque_window = torque_window;
  return so;
}

namespace {

double degrees(double rad) { return rad * 180.0 / std::numbers::pi; }

nlohmann::json null_or(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json pose_json(int pose) { return pose >= 0 ? nlohmann::json(pose + 1) : nlohmann::json(nullptr); }

nlohmann::json report_json(const analysis::SimReport& r, const SimMotion& m, const analysis::SimCheckOptions& so) {
  auto joints = nlohmann::json::array();
  for (const auto& j : r.joints)
    joints.push_back({{"name", j.name},
                      {"peak_error", j.peak_error},
                      {"peak_error_time", j.peak_error_time},
                      {"rms_error", j.rms_error},
                      {"peak_torque", j.peak_torque},
                      {"peak_torque_time", j.peak_torque_time},
                      {"rms_torque", j.rms_torque},
                      {"saturated", j.saturated},
                      {"effort", j.effort},
                      {"stall", j.stall},
                      {"nominal", j.nominal},
                      {"end_error", j.end_error}});
  auto feet = nlohmann::json::array();
  for (const auto& f : r.feet)
    feet.push_back({{"name", f.name}, {"slip", f.slip}, {"peak_slip_speed", f.peak_slip_speed}, {"loaded", f.loaded}});
  auto findings = nlohmann::json::array();
  for (const auto& f : r.findings)
    findings.push_back({{"kind", f.kind},
                        {"pose", pose_json(f.pose)},
                        {"time", f.time},
                        {"subject", f.subject},
                        {"value", null_or(f.value)},
                        {"limit", null_or(f.limit)},
                        {"unit", f.unit},
                        {"message", f.message}});
  return {{"robot", m.robot.name},
          {"poses", m.motion.poses.size()},
          {"start", r.start},
          {"rate", so.rate},
          {"planned", r.planned},
          {"played", r.played},
          {"simulated", r.simulated},
          {"cycles", r.cycles},
          {"completed", r.completed},
          {"fell", r.fell},
          {"fall_time", r.fell ? nlohmann::json(r.fall_time) : nlohmann::json(nullptr)},
          {"fall_pose", r.fell ? pose_json(r.fall_pose) : nlohmann::json(nullptr)},
          {"started_upright", r.started_upright},
          {"ended_upright", r.ended_upright},
          {"goal", analysis::to_string(r.goal)},
          {"goal_met", r.goal_met},
          {"stood_up", r.goal == analysis::SimGoal::stand_up && r.goal_met},
          {"stood_up_time", r.stood_up_time >= 0 ? nlohmann::json(r.stood_up_time) : nlohmann::json(nullptr)},
          {"posture", r.posture},
          {"verdict", r.verdict},
          {"standing_height", r.standing_height},
          {"torso", {{"height", r.torso_height}, {"roll", r.roll}, {"pitch", r.pitch}, {"yaw", r.yaw}}},
          {"end_error", r.end_error},
          {"end_joint", r.end_joint},
          {"joints", joints},
          {"feet", feet},
          {"thresholds",
           {{"max_tracking", so.max_tracking},
            {"max_slip", so.max_slip},
            {"end_tolerance", so.end_tolerance},
            {"torque_window", so.torque_window}}},
          {"findings", findings},
          {"warnings", to_json(m.warnings, false)}};
}

void print_table(const std::vector<std::vector<std::string>>& rows) {
  std::vector<std::size_t> width(rows.front().size(), 0);
  for (const auto& r : rows)
    for (std::size_t c = 0; c < r.size(); ++c) width[c] = std::max(width[c], r[c].size());
  for (const auto& r : rows) {
    std::string line;
    for (std::size_t c = 0; c < r.size(); ++c) line += (c == 0 ? pad(r[c], width[c]) : pad_left(r[c], width[c])) + "  ";
    while (!line.empty() && line.back() == ' ') line.pop_back();
    std::cout << line << "\n";
  }
}

void print_report(const analysis::SimReport& r, const SimMotion& m, const std::string& file) {
  print_warnings(m.warnings, file);
  const double speed = r.wall > 0 ? r.simulated / r.wall : 0;
  std::cout << file << " on " << m.robot.name << " (MuJoCo), starting " << r.start << ": played "
            << format_fixed(r.played, 2) << " s (planned " << format_fixed(r.planned, 2) << " s), "
            << format_fixed(r.simulated, 2) << " s simulated in " << format_fixed(r.wall, 2) << " s ("
            << format_fixed(speed, 0) << "x real time)\n";
  // the verdict, for the goal: shouted when it is not met
  std::string verdict = r.verdict;
  if (!r.goal_met && !verdict.empty()) {
    // up to its first ':' (or its first word)
    std::size_t cut = verdict.find(':');
    if (cut == std::string::npos) cut = verdict.find(' ');
    for (std::size_t i = 0; i < std::min(cut, verdict.size()); ++i)
      verdict[i] = static_cast<char>(std::toupper(static_cast<unsigned char>(verdict[i])));
  }
  std::cout << "goal " << analysis::to_string(r.goal) << ": " << verdict << "\n";
  std::cout << "torso at the end: " << format_fixed(r.torso_height, 3) << " m high, roll " << format_fixed(degrees(r.roll), 1)
            << " deg, pitch " << format_fixed(degrees(r.pitch), 1) << " deg, yaw " << format_fixed(degrees(r.yaw), 1)
            << " deg; " << r.posture << "\n";
  std::cout << "end pose: within " << format_fixed(r.end_error, 3) << " rad"
            << (r.end_joint.empty() ? "" : " (furthest: " + r.end_joint + ")") << "\n\n";
  std::vector<std::vector<std::string>> rows = {
      {"JOINT", "TRACK PEAK", "AT", "RMS", "TORQUE PEAK", "AT", "RMS", "AT LIMIT", "LIMIT", "STALL", "NOMINAL"}};
  auto torque = [](double v) { return v > 0 ? format_fixed(v, 2) : std::string("-"); };
  for (const auto& j : r.joints)
    rows.push_back({j.name, format_fixed(j.peak_error, 3), format_fixed(j.peak_error_time, 2), format_fixed(j.rms_error, 3),
                    format_fixed(j.peak_torque, 2), format_fixed(j.peak_torque_time, 2), format_fixed(j.rms_torque, 2),
                    format_fixed(j.saturated * 100, 0) + " %", torque(j.effort), torque(j.stall), torque(j.nominal)});
  print_table(rows);
  std::cout << "(tracking in rad: commanded - measured; torques in N m: the servo's force; AT LIMIT: share of the "
               "cycles at the servo's force limit LIMIT)\n\n";
  std::vector<std::vector<std::string>> feet = {{"FOOT", "SLIP", "PEAK SPEED", "LOADED"}};
  for (const auto& f : r.feet)
    feet.push_back({f.name, format_fixed(f.slip * 1000, 1) + " mm", format_fixed(f.peak_slip_speed, 3) + " m/s",
                    format_fixed(f.loaded * 100, 0) + " %"});
  print_table(feet);
  std::cout << "\n";
  for (const auto& f : r.findings) std::cout << file << ": " << f.kind << ": " << f.message << "\n";
  if (r.findings.empty())
    std::cout << file << ": no findings in simulation\n";
  else
    std::cout << file << ": " << r.findings.size() << " finding" << (r.findings.size() > 1 ? "s" : "") << " in simulation\n";
}

}  // namespace

int run_sim_check(const SimCheckCmdOptions& o, const SimCheckInput& in) {
  const SimMotion m = load_sim_motion(in.file, in.robot, in.from);
  SimCheckCmdOptions opts = o;
  if (!in.start_pose.empty()) {
    if (!o.start.empty()) fail("--start-pose and --start both say where the robot starts; give one", exit_usage);
    opts.start = in.start_pose;
  }
  const analysis::SimCheckOptions so = sim_check_options(opts, in.rate, in.torque_window, m);
  std::string error;
  const auto body = body::BodyModel::load(m.robot, &error);
  if (!body) fail("robot '" + m.robot.name + "': " + error);
  const analysis::SimReport r = analysis::simulate(m.motion, body, so);
  if (!r.error.empty()) fail(in.file + ": not simulated: " + r.error);
  if (in.json)
    std::cout << report_json(r, m, so).dump(2) << "\n";
  else
    print_report(r, m, in.file);
  return r.findings.empty() ? exit_ok : exit_findings;
}

int on_rollout_runner(int jobs, double mpi_timeout, const std::string& each_would,
                      const std::function<int(analysis::RolloutRunner*)>& run) {
  const int launched = analysis::mpi_launch_size();
#ifdef KME_HAVE_MPI
  (void)each_would;
  if (launched == 0) return run(nullptr);
  // started by mpirun or srun: one rank of the job; a failure ends every rank
  analysis::MpiRunner mpi(jobs, mpi_timeout);
  if (!mpi.error().empty()) fail("Open MPI did not start: " + mpi.error());
  try {
    return run(&mpi);
  } catch (const std::exception& e) {
    if (mpi.processes() == 1) throw;
    const auto* f = dynamic_cast<const Failure*>(&e);
    const std::string what = f ? e.what() : std::string("internal error: ") + e.what();
    mpi.abort(error_exit(mpi.root() ? what : mpi.name_of(mpi.rank()) + ": " + what, f ? f->code : exit_failure));
  }
#else
  (void)jobs;
  (void)mpi_timeout;
  if (launched > 1)
    fail("this kme was built without Open MPI: each of the " + std::to_string(launched) + " processes would " +
         each_would + "; run it without mpirun (or build it with libopenmpi-dev, KME_WITH_MPI)");
  return run(nullptr);
#endif
}

#endif

}  // namespace kme::cli
