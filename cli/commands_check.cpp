// kme check: is a motion safe to play on its robot? The analysis of kme::analysis (limits,
// speeds, accelerations, times, self-collision, balance, ZMP, torque) along the resolved trajectory;
// without the body layer (a build without MuJoCo) the kinematic checks of libkme.
#include <algorithm>
#include <iostream>
#include <memory>
#include <sstream>

#include "cli_common.hpp"
#include "commands_sample.hpp"
#include "commands_behaviour.hpp"
#include "commands_sim_check.hpp"
#include "kme/behaviour_file.hpp"
#include "kme/check.hpp"
#include "kme/interpolation/trajectory.hpp"
#include "kme/numbers.hpp"
#ifdef KME_HAVE_ANALYSIS
#include "kme/analysis/analysis.hpp"
#include "kme/analysis/sim_check.hpp"
#include "kme/body/model.hpp"
#endif

namespace kme::cli {

namespace {

struct CheckCmdOptions {
  std::string file, robot, from, start_pose, after;
  bool json = false, no_speed = false, verbose = false, all_findings = false;
  std::vector<std::string> checks, skip;
  double rate = 100;
  double margin = 0, zmp_margin = 0, clearance = 0;
  std::string torque = "nominal";
  double torque_window = 5.0;
};

std::vector<FindingKind> kinds_of(const std::vector<std::string>& names, const char* option) {
  std::vector<FindingKind> out;
  for (const auto& list : names) {
    std::stringstream in(list);
    std::string name;
    while (std::getline(in, name, ',')) {
      if (name.empty()) continue;
      auto k = parse_finding_kind(name);
      if (!k) {
        std::string known;
        for (FindingKind x : finding_kinds()) known += (known.empty() ? "" : ", ") + std::string(to_string(x));
        fail(std::string(option) + ": unknown check '" + excerpt(name) + "' (known: " + known + ")", exit_usage);
      }
      out.push_back(*k);
    }
  }
  return out;
}

// "by how much" for people, in the finding's unit
std::string amount(const Finding& f) { return format_amount(f.excess(), f.unit); }

nlohmann::json finding_json(const Finding& f) {
  nlohmann::json j = {{"kind", std::string(to_string(f.kind))},
                      {"pose", f.pose >= 0 ? nlohmann::json(f.pose + 1) : nlohmann::json(nullptr)},
                      {"line", f.line},
                      {"time", f.time},
                      {"start", f.start},
                      {"end", f.end},
                      {"subject", f.subject},
                      {"value", std::isfinite(f.value) ? nlohmann::json(f.value) : nlohmann::json(nullptr)},
                      {"limit", f.limit},
                      {"excess", f.excess()},
                      {"unit", f.unit},
                      {"message", f.message},
                      {"fix", f.fix}};
  if (f.joint >= 0) j["joint"] = f.subject;
  if (!f.lines.empty()) j["lines"] = f.lines;  // a finding told once for every line it is on
  if (f.poses.size() > 1) {
    auto poses = nlohmann::json::array();
    for (int p : f.poses) poses.push_back(p + 1);
    j["poses"] = poses;
  }
  if (f.count > 1) {  // a group told once: how many it stands for, how many of them were folded
    j["count"] = f.count;
    j["folded"] = f.folded;
  }
  return j;
}

// the last pose of a motion as the robot ends it (--after)
std::vector<double> end_of(const std::string& path, const RobotDescription& robot) {
  auto loaded = load_motion(path, robot, std::nullopt);
  const auto& read = loaded.read.diagnostics;
  if (!loaded.read.motion || read.has_errors()) fail("--after " + error_line(read, path));
  if (loaded.read.motion->joints != robot.joint_names())
    fail("--after " + path + ": the motion's joints are not those of robot " + robot.name);
  const Trajectory t = resolve(*loaded.read.motion, joint_limits(robot));
  std::vector<double> end(robot.size());
  t.value(t.duration() + 1, end);
  return end;
}

#ifdef KME_HAVE_ANALYSIS
// fills ao.off_feet from a simulation from `start` when that start lies
void lying_stretches(const Motion& motion, const RobotDescription& robot, const std::string& start, double rate,
                     analysis::AnalysisOptions& ao) {
  // (kme check's trajectory starts at the first pose, unless it starts from a pose of its own)
  const bool from_first_pose = ao.check.start_pose == nullptr;
  const SimMotion m{motion, robot, {}};
  analysis::SimCheckOptions so;
  so.start = parse_sim_start(start, m);
  if (!so.start.lying() || robot.model_file.empty()) return;
  so.rate = rate;
  so.keep_series = true;
  so.settle = 0;
  std::string error;
  const auto body = body::BodyModel::load(robot, &error);
  if (!body) return;  // the analysis says the model did not load
  const analysis::SimReport r = analysis::simulate(motion, body, so);
  if (!r.error.empty()) return;
  ao.off_feet = analysis::off_feet_intervals(r.series, from_first_pose ? analysis::first_pose_time(r.series) : 0.0);
  ao.off_feet_source = std::string("a simulation starting ") + r.start;
}
#endif

// start: --start, where the robot is when the motion begins ("" = the motion's own start)
int run_check(const CheckCmdOptions& o, const std::string& start_option) {
  auto robot_choice = robot_option(o.robot);
  auto loaded = load_motion(o.file, robot_choice, format_option(o.from, "--format"));
  const auto& read = loaded.read.diagnostics;
  if (!loaded.read.motion || read.has_errors()) fail(error_line(read, o.file) + "; not checked");
  if (!loaded.robot()) fail(o.file + ": the robot is not known (" + loaded.robot_note + ")");
  const Motion& motion = *loaded.read.motion;
  const RobotDescription& robot = *loaded.robot();
  if (motion.joints != robot.joint_names()) fail(o.file + ": the motion's joints are not those of robot '" + robot.name + "'");
  if (!o.start_pose.empty() && !o.after.empty()) fail("--start-pose and --after both say where the motion starts; give one", exit_usage);

  std::vector<FindingKind> kinds = kinds_of(o.checks, "--checks");
  if (kinds.empty()) kinds.assign(finding_kinds().begin(), finding_kinds().end());
  for (FindingKind k : kinds_of(o.skip, "--skip")) kinds.erase(std::remove(kinds.begin(), kinds.end(), k), kinds.end());
  if (o.no_speed) kinds.erase(std::remove(kinds.begin(), kinds.end(), FindingKind::velocity), kinds.end());
  if (kinds.empty()) fail("no check left to run (see --checks and --skip)", exit_usage);

  std::vector<double> start;
  CheckOptions check;
  check.file = o.file;
  check.rate = o.rate;
  check.check_speed = !o.no_speed;
  if (!o.start_pose.empty()) {
    start = read_start_pose(o.start_pose, robot);
    check.start_pose = &start;
    check.start_name = "the start pose " + o.start_pose;
  } else if (!o.after.empty()) {
    start = end_of(o.after, robot);
    check.start_pose = &start;
    check.start_name = "the end of " + o.after;
  }

  std::vector<Finding> findings;
  std::vector<FoldedFindings> folded;  // of each group beyond the first kept_per_group (not with --all-findings)
  const std::size_t kept_per_group = o.all_findings ? 0 : FindingList::default_kept_per_group;
  std::vector<std::string> ran, notes;
  nlohmann::json excluded = nlohmann::json::array();
  std::vector<std::string> excluded_text;
  double duration = 0;
  std::size_t samples = 0;
#ifdef KME_HAVE_ANALYSIS
  analysis::AnalysisOptions ao;
  ao.check = check;
  ao.kinds = kinds;
  ao.margin = o.margin;
  ao.zmp_margin = o.zmp_margin;
  ao.clearance = o.clearance;
  ao.torque = o.torque == "stall" ? analysis::TorqueLimit::stall : analysis::TorqueLimit::nominal;
  ao.torque_window = o.torque_window;
  ao.kept_per_group = kept_per_group;
  // a motion that starts lying (its own "start", or --start): where it stands on its feet comes
  // from a physics run, so lying poses are not judged as if they stood on their soles
  const std::string& begins = start_option.empty() ? motion.start : start_option;
  if (!begins.empty()) lying_stretches(motion, robot, begins, o.rate, ao);
  analysis::AnalysisReport report = analysis::analyze(motion, robot, ao);
  findings = std::move(report.findings);
  folded = std::move(report.folded);
  for (FindingKind k : report.ran) ran.emplace_back(to_string(k));
  notes = report.notes;
  for (const auto& e : report.excluded) {
    excluded.push_back({{"bodies", {e.body1, e.body2}}, {"reason", e.reason}});
    excluded_text.push_back(e.body1 + " / " + e.body2 + " (" + e.reason + ")");
  }
  duration = report.duration;
  samples = report.samples;
#else
  check.check_acceleration = std::find(kinds.begin(), kinds.end(), FindingKind::acceleration) != kinds.end();
  FindingList kinematic(kept_per_group);
  check_findings(motion, robot, check, kinematic);
  auto wanted = [&](FindingKind k) { return std::find(kinds.begin(), kinds.end(), k) != kinds.end(); };
  for (Finding& f : kinematic.kept())
    if (wanted(f.kind)) findings.push_back(std::move(f));
  for (const FoldedFindings& f : kinematic.folded())
    if (wanted(f.kind)) folded.push_back(f);
  for (FindingKind k : {FindingKind::limit, FindingKind::velocity, FindingKind::time})
    if (std::find(kinds.begin(), kinds.end(), k) != kinds.end()) ran.emplace_back(to_string(k));
  notes.push_back("acceleration, collision, balance, zmp and torque not checked: this kme was built without MuJoCo");
#endif

  std::size_t total = findings.size();
  for (const FoldedFindings& f : folded) total += f.count;
  // a finding repeated in many poses is told once ("48 poses (lines 7-54): ..."), folded ones
  // counted in it; with --all-findings every one on its own
  const std::vector<Finding> shown = o.all_findings ? findings : group_findings(findings, folded);
  if (o.json) {
    auto list = nlohmann::json::array();
    for (const auto& f : shown) list.push_back(finding_json(f));
    nlohmann::json doc = {{"robot", robot.name},
                          {"poses", motion.poses.size()},
                          {"duration", duration},
                          {"rate", o.rate},
                          {"samples", samples},
                          {"checks", ran},
                          {"finding_count", total},
                          {"findings", list},
                          {"excluded_pairs", excluded},
                          {"notes", notes},
                          {"warnings", to_json(read, false)},
                          {"errors", to_json(read, true)}};
    std::cout << doc.dump(2) << "\n";
  } else {
    print_warnings(read, o.file);
    if (!findings.empty()) {
      // the table, then each finding in full
      std::vector<std::array<std::string, 6>> rows = {{"KIND", "POSE", "TIME", "JOINT/BODIES", "BY", "FIX"}};
      for (const auto& f : shown)
        rows.push_back({std::string(to_string(f.kind)),
                        f.pose < 0 ? "-" : std::to_string(f.pose + 1) + (f.count > 1 ? " (+" + std::to_string(f.count - 1) + ")" : ""),
                        format_fixed(f.time, 2) + " s", f.subject.empty() ? "-" : f.subject, amount(f), f.fix});
      std::array<std::size_t, 6> width{};
      for (const auto& r : rows)
        for (std::size_t c = 0; c < 5; ++c) width[c] = std::max(width[c], r[c].size());
      for (const auto& r : rows) {
        std::string line;
        for (std::size_t c = 0; c < 6; ++c) line += c == 1 || c == 2 || c == 4 ? pad_left(r[c], width[c]) + "  " : (c == 5 ? r[c] : pad(r[c], width[c]) + "  ");
        while (!line.empty() && line.back() == ' ') line.pop_back();
        std::cout << line << "\n";
      }
      std::cout << "\n";
      for (const auto& f : shown)
        std::cout << (f.line > 0 ? o.file + ":" + std::to_string(f.line) : o.file) << ": " << f.message << "\n";
    }
    for (const auto& n : notes) std::cout << "note: " << n << "\n";
    if (!excluded_text.empty()) {
      std::cout << "self-collision: " << excluded_text.size() << " body pairs not checked (adjacent, touching in the rest pose, or excluded by the model)";
      if (o.verbose) {
        std::cout << ":\n";
        for (const auto& e : excluded_text) std::cout << "  " << e << "\n";
      } else {
        std::cout << "; -v lists them\n";
      }
    }
    std::string checks;
    for (const auto& r : ran) checks += (checks.empty() ? "" : ", ") + r;
    if (findings.empty())
      std::cout << o.file << ": no findings (" << motion.poses.size() << " poses checked against robot " << robot.name
                << ": " << checks << ")\n";
    else
      std::cout << o.file << ": " << total << " finding" << (total > 1 ? "s" : "") << " (" << checks << ")\n";
  }
  return total == 0 ? exit_ok : exit_findings;
}

}  // namespace

void add_check_command(CLI::App& app, std::vector<Command>& commands) {
  auto o = std::make_shared<CheckCmdOptions>();
  auto* sub = app.add_subcommand("check", "is a motion safe to play? limits, speeds, accelerations, times, self-collision, "
                                          "balance, ZMP and motor torques along the played trajectory");
  sub->add_option("FILE", o->file, "motion file (" + motion_file_types() + ")")->required();
  sub->add_option("--robot", o->robot, "robot: a bundled name (see 'kme robots') or a robot description file")
      ->option_text("NAME|FILE");
  add_format_option(sub, &o->from);
  sub->add_option("--checks", o->checks,
                  "run only these checks, comma-separated: limit, velocity, acceleration, time, collision, balance, zmp, "
                  "torque (default: all)")
      ->option_text("LIST")
      ->delimiter(',');
  sub->add_option("--skip", o->skip, "leave these checks out (same names)")->option_text("LIST")->delimiter(',');
  sub->add_flag("--no-speed", o->no_speed, "do not check joint speeds against the robot's max velocities");
  sub->add_option("--rate", o->rate, "control rate in Hz: samples along the trajectory (default 100, kme-server's)")
      ->check(CLI::Range(1.0, 10000.0))
      ->option_text("HZ");
  sub->add_option("--margin", o->margin,
                  "balance: flag samples where the centre of mass is less than M metres inside the support polygon "
                  "(default 0: outside)")
      ->option_text("M");
  sub->add_option("--zmp-margin", o->zmp_margin, "the same for the ZMP (default 0)")->option_text("M");
  sub->add_option("--clearance", o->clearance,
                  "collision: flag bodies nearer than M metres (default 0: touching or penetrating)")
      ->check(CLI::Range(0.0, 1.0))
      ->option_text("M");
  sub->add_option("--torque", o->torque,
                  "nominal: RMS over --torque-window against each motor's nominal torque, and peaks against its stall "
                  "torque (default); stall: peaks only")
      ->check(CLI::IsMember({"nominal", "stall"}))
      ->option_text("nominal|stall");
  sub->add_option("--torque-window", o->torque_window, "seconds of the RMS window (default 5: of the order of a small motor winding's thermal time constant)")
      ->check(CLI::Range(0.01, 600.0))
      ->option_text("S");
  sub->add_option("--start-pose", o->start_pose,
                  "where the robot is when the motion starts (JSON joint -> radians, as 'kme capture --json'); the first "
                  "transition is checked from there")
      ->option_text("FILE.json");
  sub->add_option("--after", o->after,
                  "the motion played before this one: checks the jump from its end to this motion's start")
      ->option_text("MOTION");
  sub->add_flag("-v,--verbose", o->verbose, "list the body pairs left out of the self-collision check");
  sub->add_flag("--all-findings", o->all_findings,
                "every finding whole and on its own (by default findings of one kind in many places are told once, "
                "and beyond the first 100 of a kind only their place and size are kept)");
  sub->add_flag("--json", o->json,
                "print JSON: robot, poses, duration, rate, samples, checks, finding_count, findings (kind, pose, time, "
                "start, end, subject, value, limit, excess, unit, message, fix; a group: lines, poses, count, folded), "
                "excluded_pairs, notes, warnings, errors");
  sub->footer("Exit status: 0 no findings, 3 findings (listed on stdout), 1 the file could not be read "
              "(or only in part), 2 usage error. Schema and thresholds: docs/safety.md.");
  auto sim = std::make_shared<SimCheckCmdOptions>();  // --sim: commands_sim_check.cpp
  add_sim_check_options(sub, *sim, true);
  commands.push_back({sub, [o, sim] {
                        if (is_behaviour_path(o->file))  // a .kbeh: commands_behaviour.cpp
                          return run_behaviour_check(o->file, o->robot, o->json, sim->sim, *sim, o->rate);
                        return sim->sim ? run_sim_check(*sim, {o->file, o->robot, o->from, o->json, o->rate,
                                                                o->torque_window, o->start_pose})
                                        : run_check(*o, sim->start);
                      }});
}

}  // namespace kme::cli
