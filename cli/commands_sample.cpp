// kme sample: the resolved trajectory, exactly what kme-server commands; kme compile: a motion
// prepared for the executor (.kmx). Both use libkme's one motion model.
#include "commands_behaviour.hpp"
#include "kme/behaviour_file.hpp"
#include "commands_sample.hpp"

#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "kme/interpolation/executor_file.hpp"
#include "kme/interpolation/trajectory.hpp"
#include "kme/numbers.hpp"

namespace kme::cli {

void add_playback_options(CLI::App* sub, PlaybackCli& o, bool with_speed) {
  sub->add_option("--from", o.from, "start at pose N (1 = the first, as the editor numbers them; default 1)")
      ->option_text("N");
  sub->add_option("--to", o.to, "end at pose N (default: the last)")->option_text("N");
  sub->add_flag("--reverse", o.reverse, "play the poses backwards (each transition the other way round)");
  sub->add_option("--loop", o.loops, "play the poses N times (default 1)")->check(CLI::PositiveNumber)->option_text("N");
  sub->add_flag("--rest", o.rest, "at the end, return to the robot's rest pose (minimum jerk, --rest-time)");
  sub->add_option("--rest-time", o.rest_time, "seconds for the return to the rest pose (default 2; longer where a joint needs it)")
      ->check(positive_factor_validator())
      ->option_text("S");
  if (with_speed) add_time_scale_option(sub, &o.time_scale, TimeScaleOld::speed);
  sub->add_option("--approach-speed", o.approach,
                  "the ease-in from where the robot is to the first pose moves each joint at most at F x its velocity "
                  "limit (0 < F <= 1; default 0.5)")
      ->check(CLI::Range(0.0, 1.0).description("") & positive_factor_validator())
      ->option_text("F");
}

PlaybackMotion played_motion(const Motion& motion, const RobotDescription* robot, const PlaybackCli& o,
                             const std::string& file) {
  const int count = static_cast<int>(motion.poses.size());
  if (count == 0) fail(file + ": the motion has no poses");
  const std::string range = " (1 to " + std::to_string(count) + ")";
  if (o.from < 1 || o.from > count)
    fail("--from " + std::to_string(o.from) + ": " + file + " has " + std::to_string(count) + " poses" + range, exit_usage);
  const int to = o.to == 0 ? count : o.to;
  if (to < o.from || to > count)
    fail("--to " + std::to_string(o.to) + ": " + file + " has " + std::to_string(count) + " poses" + range +
             (to < o.from ? ", and --to must not come before --from" : ""),
         exit_usage);
  PlaybackOptions p;
  p.first = static_cast<std::size_t>(o.from - 1);
  p.last = static_cast<std::size_t>(to - 1);
  p.reverse = o.reverse;
  p.loops = o.loops;
  if (o.rest) {
    if (!robot) fail(file + ": --rest needs the robot's rest pose, and the robot is not known; say --robot");
    p.rest = joint_limits(*robot).rest;
    p.rest_time = o.rest_time;
  }
  return playback_motion(motion, p);
}

ModelInput load_for_model(const std::string& file, const std::string& robot_name, const std::string& format,
                          const char* command) {
  ModelInput in;
  in.loaded = load_motion(file, robot_option(robot_name), format_option(format, "--format"));
  const auto& read = in.loaded.read.diagnostics;
  if (!in.loaded.read.motion) fail(error_line(read, file));
  if (read.has_errors()) {
    print_warnings(read, file);
    fail(error_line(read, file) + "; not " + command);
  }
  print_warnings(read, file);
  if (!in.loaded.robot())
    fail(file + ": the robot is not known (" + in.loaded.robot_note + "); its limits and velocities decide the motion, "
                "say --robot NAME|FILE");
  if (in.motion().joints != in.robot().joint_names())
    fail(file + ": the motion's joints are not those of robot " + in.robot().name);
  return in;
}

std::vector<double> read_start_pose(const std::string& path, const RobotDescription& robot) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail("--start-pose " + path + ": cannot open for reading (does it exist? is it readable?)");
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    std::string what = e.what();
    const auto at = what.find("parse error");
    fail("--start-pose " + path + ": not JSON: " + (at == std::string::npos ? what : what.substr(at)));
  }
  std::vector<double> pose(robot.size());
  const std::string how = "; expected an object joint -> radians as 'kme capture --json' prints it";
  if (doc.is_array()) {
    if (doc.size() != robot.size())
      fail("--start-pose " + path + ": " + std::to_string(doc.size()) + " values for robot " + robot.name + "'s " +
           std::to_string(robot.size()) + " joints" + how);
    for (std::size_t j = 0; j < robot.size(); ++j) {
      if (!doc[j].is_number()) fail("--start-pose " + path + ": value " + std::to_string(j + 1) + " is not a number");
      pose[j] = doc[j].get<double>();
    }
    return pose;
  }
  if (!doc.is_object()) fail("--start-pose " + path + ": not a JSON object" + how);
  std::vector<bool> seen(robot.size(), false);
  for (const auto& [name, value] : doc.items()) {
    const int j = robot.index_of(name);
    if (j < 0) fail("--start-pose " + path + ": robot " + robot.name + " has no joint '" + excerpt(name) + "'");
    if (!value.is_number() || !std::isfinite(value.get<double>()))
      fail("--start-pose " + path + ": " + name + " is not a number");
    pose[static_cast<std::size_t>(j)] = value.get<double>();
    seen[static_cast<std::size_t>(j)] = true;
  }
  for (std::size_t j = 0; j < robot.size(); ++j)
    if (!seen[j]) fail("--start-pose " + path + ": joint " + robot.joints[j].name + " is missing" + how);
  return pose;
}

namespace {


// ---- kme sample -------------------------------------------------------------------------------

struct SampleOptions {
  std::string file, robot, format, start_pose;
  double rate = 100, velocity_scale = 1, acceleration = default_max_acceleration;
  bool csv = false, json = false;
  PlaybackCli play;
};

int run_sample(const SampleOptions& o) {
  const ModelInput in = load_for_model(o.file, o.robot, o.format, "sampled");
  const RobotDescription& robot = in.robot();
  const PlaybackMotion played = played_motion(in.motion(), &robot, o.play, o.file);
  std::vector<double> start;
  ResolveOptions ro;
  ro.time_scale = o.play.time_scale;
  ro.approach_scale = o.play.approach;
  if (!o.start_pose.empty()) {
    start = read_start_pose(o.start_pose, robot);
    ro.start = &start;
  }
  const Trajectory t = resolve(played.motion, joint_limits(robot, o.velocity_scale, o.acceleration), ro);
  const Samples s = t.samples(o.rate);
  const std::size_t n = robot.size();
  if (o.json) {
    // one row per line: a long trajectory stays readable and diffable
    std::string out = "{\n  \"joints\": [";
    for (std::size_t j = 0; j < n; ++j) out += (j ? ", " : "") + nlohmann::json(robot.joints[j].name).dump();
    out += "],\n  \"samples\": [";
    for (std::size_t i = 0; i < s.times.size(); ++i) {
      out += (i ? ",\n    [" : "\n    [") + format_double(s.times[i]);
      for (std::size_t j = 0; j < n; ++j) out += ", " + format_double(s.values[i * n + j]);
      out += "]";
    }
    out += "\n  ]\n}\n";
    std::cout << out;
  } else {
    std::string out = "time";
    for (const auto& j : robot.joints) out += "," + j.name;
    out += "\n";
    for (std::size_t i = 0; i < s.times.size(); ++i) {
      out += format_double(s.times[i]);
      for (std::size_t j = 0; j < n; ++j) out += "," + format_double(s.values[i * n + j]);
      out += "\n";
    }
    std::cout << out;
  }
  std::cout.flush();
  if (!std::cout) return error_exit("cannot write the samples to standard output");
  return exit_ok;
}

// ---- kme compile ------------------------------------------------------------------------------

struct CompileOptions {
  std::string file, out, robot, format;
  double velocity_scale = 1;
  PlaybackCli play;
};

int run_compile(const CompileOptions& o) {
  if (is_behaviour_path(o.file))  // a .kbeh and its motions in one .kbx (commands_behaviour.cpp)
    return run_compile_behaviour(o.file, o.robot, o.out, o.velocity_scale, o.play.approach);
  const ModelInput in = load_for_model(o.file, o.robot, o.format, "compiled");
  const PlaybackMotion played = played_motion(in.motion(), &in.robot(), o.play, o.file);
  ExecutorFileOptions options;
  options.velocity_scale = o.velocity_scale;
  options.approach_scale = o.play.approach;
  const std::string out = o.out.empty() ? std::filesystem::path(o.file).replace_extension(".kmx").string() : o.out;
  if (const std::string error = write_executor_file(out, played.motion, in.robot(), options); !error.empty())
    fail(o.file + ": cannot be compiled for the executor: " + error);
  std::cerr << "kme: wrote " << out << " (" << played.motion.poses.size() << " poses for robot " << in.robot().name
            << "; load it with kme::exec::Executor::load_file)\n";
  return exit_ok;
}

}  // namespace

void add_model_commands(CLI::App& app, std::vector<Command>& commands) {
  const char* const robot_help =
      "the robot (a bundled name or a description file); default: the one the file names or matches";
  {
    auto o = std::make_shared<SampleOptions>();
    auto* sub = app.add_subcommand("sample", "print the resolved trajectory: every joint's target at each control cycle");
    sub->add_option("FILE", o->file, "motion file (" + motion_file_types() + ")")->required();
    sub->add_option("--robot", o->robot, robot_help)->option_text("NAME|FILE");
    add_format_option(sub, &o->format, false);  // (--from is the first pose here)
    sub->add_option("--rate", o->rate, "control rate in Hz (default 100, kme-server's)")
        ->check(positive_factor_validator())
        ->option_text("HZ");
    sub->add_option("--start-pose", o->start_pose,
                    "where the robot starts: a JSON object joint -> radians ('kme capture --json > current.json'); "
                    "the first pose is then reached by the ease-in. Default: start at the first pose")
        ->option_text("FILE.json");
    sub->add_option("--velocity-scale", o->velocity_scale, "as kme-server's --velocity-scale (default 1)")
        ->check(positive_factor_validator())
        ->option_text("F");
    sub->add_option("--max-acceleration", o->acceleration,
                    "as kme-server's --max-acceleration: rad/s² for joints whose description gives none (default 100)")
        ->check(CLI::Range(0.1, 100000.0))
        ->option_text("RAD/S2");
    add_playback_options(sub, o->play);
    auto* csv = sub->add_flag("--csv", o->csv, "CSV: a header time,<joints...>, then one row per cycle (the default)");
    auto* json = sub->add_flag("--json", o->json, "JSON: {\"joints\": [names], \"samples\": [[time, values...], ...]}");
    csv->excludes(json);
    sub->footer(
        "Rows at t = 0, 1/HZ, 2/HZ, ... up to the first at or after the end (the last pose): exactly the targets\n"
        "kme-server commands at that rate when 'kme play' is given the same options and the robot starts at\n"
        "--start-pose (partial poses hold unset joints, limits clamp, joints sharing a motor follow, transitions\n"
        "are stretched to the velocity limits at their kind's peak speed).\n"
        "Exit status: 0 ok, 1 the file or the start pose could not be read or the robot is not known, 2 usage error.");
    commands.push_back({sub, [o] { return run_sample(*o); }});
  }
  {
    auto o = std::make_shared<CompileOptions>();
    auto* sub = app.add_subcommand("compile", "prepare a motion (.kmx) or a behaviour with its motions (.kbx) for the executor of your robot controller");
    sub->add_option("FILE", o->file, "motion file (" + motion_file_types() + ") or behaviour (.kbeh)")->required();
    sub->add_option("-o,--output", o->out, "the .kmx file to write (default: FILE with .kmx)")->option_text("OUT");
    sub->add_option("--robot", o->robot, robot_help)->option_text("NAME|FILE");
    add_format_option(sub, &o->format, false);  // (--from is the first pose here)
    sub->add_option("--velocity-scale", o->velocity_scale, "as kme-server's --velocity-scale (default 1)")
        ->check(positive_factor_validator())
        ->option_text("F");
    add_playback_options(sub, o->play, /*with_speed=*/false);
    sub->footer(
        "The .kmx file holds the motion with every interpolation kind, Bezier handle and partial pose, and the\n"
        "robot's limits, velocity limits and shared motors: kme/executor.hpp plays it as kme-server does, bit for\n"
        "bit (its start() takes the time scale and the pose the robot is in).\n"
        "Exit status: 0 written, 1 the file could not be read or written or the robot is not known, 2 usage error.");
    commands.push_back({sub, [o] { return run_compile(*o); }});
  }
}

}  // namespace kme::cli
