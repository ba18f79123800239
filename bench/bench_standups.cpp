// bench_standups.cpp - which stand-ups written for real robots KME's simulator stands up, from which
// lying start: the validation table of docs/standups.md, re-run by this program, not by hand.
//
//   bench_standups [--robot R] [--write PATH] ENTRY...
//
// ENTRY is FILE (every lying start it may be for: its own "start", else face down and face up) or
// FILE@START (face-down, face-up, side-left, side-right, with :rest or @N as kme check --sim takes
// them). A file that holds several motions (B-Human's keyframeMotionEngine.cfg, a ROBOTIS
// motion_4095.bin) names one as FILE#MOTION or FILE#MOTION@START: MOTION as `kme --motion` takes
// it (its name, or its number from 1), read alone (MotionReadOptions::motion), and the table's
// "motion" column says FILE#MOTION. Each file is read by KME's own reader for its format (.kme with
// the original timing rule, .pos, .kmotion, .csv, .cfg ...) for robot R (default nao-rc, the
// simulated Nao), and played by `kme check --sim --goal stand-up` (kme::analysis::simulate) from
// that start. The table says whether it stood up and when, or the verdict; the read warnings count
// what KME could not keep. --write puts the table between the bench:standups markers of PATH
// (docs/standups.md).
#include <chrono>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "kme/analysis/sim_check.hpp"
#include "kme/formats/motion_file.hpp"
#include "report.hpp"

namespace {

using namespace kme;
using kme::bench::fixed;

struct Entry {
  std::string file, start;  // start "": the file's own, else face down and face up
  std::string motion;       // "": the file's only motion; else the one of several (FILE#MOTION)
};

// FILE[#MOTION][@START]: '#' after the file's last '/' names the motion, and the first '@' after
// it the start; without '#', the start is after the first '@' past the last '/' that no '.' or
// '/' follows (a file name may hold '@'; the start may hold "@N")
Entry entry_of(const std::string& arg) {
  const std::size_t slash = arg.find_last_of('/');
  const std::size_t name_from = slash == std::string::npos ? 0 : slash + 1;
  Entry e;
  const std::size_t hash = arg.find('#', name_from);
  if (hash != std::string::npos) {
    e.file = arg.substr(0, hash);
    const std::string rest = arg.substr(hash + 1);
    const std::size_t at = rest.find('@');
    e.motion = rest.substr(0, at);
    if (at != std::string::npos) e.start = rest.substr(at + 1);
    return e;
  }
  for (std::size_t at = arg.find('@', name_from); at != std::string::npos; at = arg.find('@', at + 1))
    if (arg.find_first_of("/.", at) == std::string::npos) {
      e.file = arg.substr(0, at);
      e.start = arg.substr(at + 1);
      return e;
    }
  e.file = arg;
  return e;
}

// the lying start as kme check --sim takes it (its words; the motion's pose 1 by default, :rest
// the rest pose, @N pose N)
bool start_of(const std::string& text, const Motion& motion, const RobotDescription& robot, analysis::SimStart* out) {
  const auto lying = analysis::split_lying(text);
  if (!lying) return false;
  const std::string rest(lying->rest);
  std::size_t pose = 1;
  if (rest == ":rest") pose = 0;
  else if (!rest.empty() && rest[0] == '@') pose = static_cast<std::size_t>(std::strtoul(rest.c_str() + 1, nullptr, 10));
  else if (!rest.empty()) return false;
  if (pose > motion.poses.size()) return false;
  out->kind = lying->kind;
  out->pose.clear();
  if (pose > 0) out->pose = analysis::whole_pose(motion, robot, pose - 1);
  return true;
}

std::string base_name(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

}  // namespace

int main(int argc, char** argv) {
  std::string robot_name = "nao-rc", write_path, command = "bench_standups";
  std::vector<Entry> entries;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (i + 1 < argc && (arg == "--robot" || arg == "--write")) {
      const std::string v = argv[++i];
      command += " " + arg + " " + (arg == "--write" ? base_name(v) : v);
      (arg == "--robot" ? robot_name : write_path) = v;
    } else if (!arg.empty() && arg[0] != '-') {
      entries.push_back(entry_of(arg));
      command += " " + base_name(entries.back().file) + arg.substr(entries.back().file.size());
    } else {
      std::fprintf(stderr, "usage: %s [--robot R] [--write PATH] FILE[#MOTION][@START]...\n", argv[0]);
      return 2;
    }
  }
  if (entries.empty()) {
    std::fprintf(stderr, "%s: no motions given (FILE[#MOTION][@START]...)\n", argv[0]);
    return 2;
  }
  auto loaded = find_robot(robot_name);
  if (!loaded.robot) {
    std::fprintf(stderr, "%s: robot %s: %s\n", argv[0], robot_name.c_str(), loaded.diagnostics.first_error().c_str());
    return 1;
  }
  const RobotDescription robot = *loaded.robot;
  std::string error;
  const auto body = body::BodyModel::load(robot, &error);
  if (!body) {
    std::fprintf(stderr, "%s: robot %s: %s\n", argv[0], robot_name.c_str(), error.c_str());
    return 1;
  }

  std::ostringstream table;
  table << "| motion | read as | start | stands up | what the simulation says |\n|---|---|---|---|---|\n";
  int rows = 0, stood = 0;
  const auto wall_start = std::chrono::steady_clock::now();
  for (const Entry& e : entries) {
    MotionReadOptions read_options;
    read_options.motion = e.motion;
    const auto read = read_motion_file(e.file, &robot, std::nullopt, read_options);
    const std::string name = base_name(e.file) + (e.motion.empty() ? std::string() : "#" + e.motion);
    const auto format = format_from_path(e.file);
    const std::string as = format ? std::string(format_info(*format).title) : "?";
    if (!read.motion || read.diagnostics.has_errors() || read.motion->poses.empty()) {
      std::string why = read.diagnostics.first_error();
      if (why.starts_with(e.file)) why = base_name(e.file) + why.substr(e.file.size());  // bare names, as the command line
      table << "| " << name << " | " << as << " | - | not read | " << why << " |\n";
      continue;
    }
    const Motion& motion = *read.motion;
    std::vector<std::string> starts;
    if (!e.start.empty()) starts = {e.start};
    else if (!motion.start.empty()) starts = {motion.start};
    else starts = {"face-down", "face-up"};
    for (const std::string& start : starts) {
      analysis::SimCheckOptions o;
      o.goal = analysis::SimGoal::stand_up;
      o.settle = 2.0;
      if (!start_of(start, motion, robot, &o.start)) {
        table << "| " << name << " | " << as << " | " << start << " | - | not a lying start |\n";
        continue;
      }
      const analysis::SimReport r = analysis::simulate(motion, body, o);
      ++rows;
      stood += r.goal_met ? 1 : 0;
      const std::size_t lost = read.diagnostics.warning_count();
      table << "| " << name << " | " << as << (lost ? " (" + std::to_string(lost) + " read warnings)" : std::string())
            << " | " << start << " | " << (r.error.empty() ? (r.goal_met ? "**yes**" : "no") : "not simulated") << " | "
            << (r.error.empty() ? r.verdict : r.error) << " |\n";
    }
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();

  std::ostringstream body_text;
  body_text << "Measured " << kme::bench::today_utc(true) << " on " << kme::bench::cpu_model() << " (" << kme::bench::compiler()
            << ", " << kme::bench::build_config() << "), robot " << robot.name << " (" << base_name(robot.model_file)
            << "): " << stood << " of " << rows << " runs stood up, " << fixed(wall, 1) << " s in all.\n\n"
            << "```sh\n" << command << "\n```\n\n"
            << table.str();
  std::fputs(body_text.str().c_str(), stdout);
  return kme::bench::publish_section(argv[0], write_path, "standups", body_text.str()) ? 0 : 1;
}
