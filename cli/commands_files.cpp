// kme info, check, convert, mirror, scale: commands on motion files.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>

#include "cli_common.hpp"
#include "kme/check.hpp"
#include "kme/formats/write_loss.hpp"
#include "kme/interpolation/resample.hpp"
#include "kme/transform.hpp"

namespace kme::cli {

namespace {

const char* const robot_help = "robot: a bundled name (see 'kme robots') or a robot description file";

// ---- kme formats --------------------------------------------------------------------------

// the motion formats: name, extension, read/write, robots, what each cannot hold (motion_formats())
int run_formats(bool json) {
  if (json) {
    auto list = nlohmann::ordered_json::array();
    for (const auto& f : motion_formats()) {
      auto names = nlohmann::ordered_json::array({f.name});
      for (const auto& alias : f.aliases) names.push_back(alias);
      list.push_back({{"name", f.name}, {"names", names}, {"extension", f.extensions.front()},
                      {"extensions", f.extensions}, {"title", f.title}, {"read", true}, {"write", f.writes},
                      {"many", f.holds_many}, {"replaces_one", f.replaces_one}, {"robots", f.robots}, {"loses", f.loses}});
    }
    std::cout << list.dump(2) << "\n";
    return exit_ok;
  }
  for (const auto& f : motion_formats()) {
    std::string names(f.name), extensions;
    for (const auto& alias : f.aliases) names += ", " + alias;
    for (const auto& e : f.extensions) extensions += (extensions.empty() ? "" : " ") + e;
    std::cout << f.name << "  " << extensions << "  " << f.title << " (" << (f.writes ? "read and write" : "read only")
              << (f.replaces_one ? "; one motion written into an existing file with kme convert --into" : "")
              << ")\n  names:  " << names << "\n  robots: " << f.robots
              << "\n  loses:  " << (f.loses.empty() ? std::string("nothing") : f.loses) << "\n";
  }
  return exit_ok;
}

// ---- kme info -----------------------------------------------------------------------------

struct InfoOptions {
  std::string file, robot, from;
  bool json = false;
};

int run_info(const InfoOptions& o) {
  auto robot = robot_option(o.robot);
  auto loaded = load_motion(o.file, robot, format_option(o.from, "--format"));
  const auto& read = loaded.read.diagnostics;
  // nothing read (a missing file, not a motion): one error, no report
  if (!loaded.read.motion) fail(error_line(read, o.file));
  const Motion& motion = *loaded.read.motion;

  Diagnostics checks;
  if (loaded.read.motion && loaded.robot()) {
    CheckOptions options;
    options.file = o.file;
    checks = check_motion(motion, *loaded.robot(), options);
  }
  const std::string robot_name = loaded.robot() ? loaded.robot()->name : motion.robot;
  std::size_t stiffened = 0;  // poses that set a stiffness (docs/formats.md, "Stiffness per pose")
  for (const Pose& p : motion.poses) stiffened += p.has_stiffness() ? 1 : 0;

  if (o.json) {
    // "warnings" holds every finding (read errors and warnings, check findings); "errors" the read errors
    auto warnings = nlohmann::json::array();
    for (const auto grouped = read.grouped(); const auto& d : grouped.all()) warnings.push_back(to_json(d));
    for (const auto grouped = checks.grouped(); const auto& d : grouped.all()) warnings.push_back(to_json(d));
    nlohmann::json doc = {{"robot", robot_name},
                          {"joints", motion.joints.size()},
                          {"poses", motion.poses.size()},
                          {"duration", motion.duration()},
                          {"stiffness_poses", stiffened},
                          {"motions_in_file", loaded.read.motions_in_file},
                          {"warnings", warnings},
                          {"errors", to_json(read, true)}};
    std::cout << doc.dump(2) << "\n";
  } else {
    std::cout << "file:      " << o.file << " (" << to_string(loaded.format) << ")\n"
              << "robot:     " << (robot_name.empty() ? "unknown" : robot_name)
              << (loaded.robot_note.empty() ? "" : " (" + loaded.robot_note + ")") << "\n"
              << (loaded.read.motions_in_file.size() > 1
                      ? "motion:    " + (read_options().motion.empty() ? std::string("?") : read_options().motion) +
                            " (the file holds " + std::to_string(loaded.read.motions_in_file.size()) + ")\n"
                      : std::string())
              << "joints:    " << motion.joints.size() << "\n"
              << "poses:     " << motion.poses.size() << "\n"
              << "duration:  " << human_number(motion.duration()) << " s\n";
    if (stiffened > 0)
      std::cout << "stiffness: set by " << stiffened << " of the " << motion.poses.size()
                << " poses (from the transition into each on)\n";
    if (!loaded.robot()) std::cout << "check:     not done (the robot is not known)\n";
    std::cout << "errors:    " << read.error_count() << "\n";
    for (const auto& d : read.all())
      if (d.severity == Severity::error) std::cout << "  " << describe(d, o.file) << "\n";
    // every finding counted; findings of one kind in many poses told once
    std::cout << "warnings:  " << read.warning_count() + checks.count() << "\n";
    for (const auto grouped = read.grouped(); const auto& d : grouped.all())
      if (d.severity == Severity::warning) std::cout << "  " << describe(d, o.file) << "\n";
    for (const auto grouped = checks.grouped(); const auto& d : grouped.all()) std::cout << "  " << describe(d, o.file) << "\n";
  }
  if (read.has_errors()) return error_exit(error_line(read, o.file, false));
  return exit_ok;
}

// ---- kme convert / mirror / scale ---------------------------------------------------------

// "play_motion2": the formats KME writes one motion into, from the registry
std::string replacing_formats() {
  std::string out;
  for (const auto& f : motion_formats())
    if (f.replaces_one) out += (out.empty() ? "" : ", ") + f.name;
  return out;
}

struct ConvertOptions {
  std::string in, out, robot, to, from, into;
  bool mirror = false;
  double scale = 1;
  double resample_ms = default_resample_period * 1000;
  bool keep_going = false, verbose = false, clamp = false, json = false;
};

// what was written and what of the motion it does not hold, for --json: the loss report's lines
// and the measured difference in how it plays, per joint and per pose (poses and times as the
// text report gives them: poses from 1, seconds after the first pose)
nlohmann::ordered_json written_json(const ConvertOptions& o, MotionFormat format, const Motion& motion,
                                    const std::vector<std::string>& losses, const MeasuredLoss& measured) {
  const auto deviations = [](const std::vector<Deviation>& list) {
    auto out = nlohmann::ordered_json::array();
    for (const auto& d : list)
      out.push_back({{"joint", d.joint}, {"largest", std::isfinite(d.largest) ? nlohmann::ordered_json(d.largest) : nullptr},
                     {"pose", d.pose + 1}, {"time", d.time}});
    return out;
  };
  nlohmann::ordered_json played = {{"measured", measured.measured}};
  if (!measured.measured) played["not_measured"] = measured.not_measured;
  played["largest"] = measured.largest();
  played["joints"] = deviations(measured.joints);
  played["poses"] = deviations(measured.poses);
  return {{"file", o.out},        {"format", std::string(to_string(format))}, {"motion", o.into},
          {"poses", motion.poses.size()}, {"duration", motion.duration()},     {"losses", losses},
          {"plays_differently", played}};
}

int run_convert(const ConvertOptions& o) {
  auto robot = robot_option(o.robot);
  // the output's format first: a wrong name is found before any work is done
  const MotionFormat out_format = format_of(o.out, format_option(o.to, "--out-format"), "--out-format");
  auto loaded = load_motion(o.in, robot, format_option(o.from, "--format"));
  const auto& read = loaded.read.diagnostics;
  if (!loaded.read.motion) fail(error_line(read, o.in));
  if (read.has_errors() && !o.keep_going) {
    print_warnings(read, o.in);
    fail(error_line(read, o.in) + "; nothing written (--keep-going writes the poses that could be read)");
  }
  print_warnings(read, o.in, /*include_errors=*/true);

  Motion motion = *loaded.read.motion;
  if (motion.poses.empty()) fail(o.in + ": the motion has no poses; nothing written");
  const RobotDescription* r = loaded.robot();
  if (o.mirror) {
    if (!r) fail(o.in + ": mirroring needs the robot's mirror map, and the robot is not known; say --robot");
    std::string error;
    motion = mirror(motion, *r, &error);
    if (!error.empty()) fail(o.in + ": " + error);
  }
  if (o.scale != 1) motion = scale_time(motion, o.scale);
  if (o.clamp) {
    if (!r) fail(o.in + ": --clamp needs the robot's limits, and the robot is not known; say --robot");
    Diagnostics clamped;
    motion = clamp_to_limits(motion, *r, &clamped);
    print_warnings(clamped, o.out);
  }

  if (out_format == MotionFormat::legacy_kme && !r)
    fail(o.out + ": a .kme file has no joint names, so writing one needs the robot, which is not known; say --robot");
  Diagnostics written;
  // the original format holds linear poses: other kinds are resampled (and the deviation said)
  // (at another step than the writer's own: then what is measured below is the file against the
  // resampled motion, and the resampling's own deviation is said here)
  if (out_format == MotionFormat::legacy_kme && motion.joints == r->joint_names() &&
      o.resample_ms != default_resample_period * 1000)
    motion = linear_poses(motion, *r, o.resample_ms / 1000, written);
  std::vector<std::string> losses;
  MeasuredLoss measured;
  measured.not_measured = "the robot is not known (say --robot)";
  std::string error;
  if (!o.into.empty()) {
    // one motion of an existing container replaced (or added), the others kept as they are
    if (!format_info(out_format).replaces_one)
      fail(o.out + ": --into writes one motion into a file that holds several (" + replacing_formats() + "); a " +
           format_info(out_format).title + " file is written whole");
    std::error_code ec;
    if (!std::filesystem::exists(o.out, ec))
      fail(o.out + ": does not exist; --into replaces or adds a motion in an existing file (without it KME writes "
                   "a fresh one)");
    error = write_motion_into_file(o.out, o.into, motion, r, out_format, &written, &losses, &measured);
  } else {
    error = write_motion_file(o.out, motion, r, out_format, &written, &losses, &measured);
  }
  if (!error.empty()) fail(written.has_errors() ? error_line(written, o.out, false) : error);
  print_warnings(written, o.out);
  print_losses(o.out, out_format, losses);  // what the file could not hold of this motion
  if (o.json) std::cout << written_json(o, out_format, motion, losses, measured).dump(2) << "\n";
  if (std::any_of(written.all().begin(), written.all().end(),
                  [](const Diagnostic& d) { return d.group.starts_with("write limits "); }))
    std::cerr << "kme: values outside their limits are written exactly; --clamp writes them clamped\n";
  if (o.verbose)
    std::cerr << "kme: wrote " << o.out << " (" << to_string(out_format) << ", " << motion.poses.size()
              << " poses, " << human_number(motion.duration()) << " s, robot "
              << (motion.robot.empty() ? "unknown" : motion.robot) << ")\n";
  return exit_ok;
}

// options convert, mirror and scale share
void add_io_options(CLI::App* sub, ConvertOptions& o) {
  sub->add_option("--robot", o.robot, robot_help)->option_text("NAME|FILE");
  add_out_format_option(sub, &o.to);
  sub->add_option("--into", o.into,
                  "OUT exists and holds several motions (" + replacing_formats() +
                      "): replace its motion NAME with this one, or add it, keeping every other byte of the file")
      ->option_text("NAME");
  add_format_option(sub, &o.from);
  sub->add_option("--resample-ms", o.resample_ms,
                  "writing .kme (linear poses only): cut other interpolation kinds into steps of about MS "
                  "milliseconds, at least 200 (the original KME played a shorter time as 1 s; default 200); the "
                  "largest deviation is reported")
      ->check(CLI::Range(200.0, 3600000.0))
      ->option_text("MS");
  sub->add_flag("--keep-going", o.keep_going,
                "write the poses that could be read even if some could not (errors shown as warnings)");
  sub->add_flag("--clamp", o.clamp,
                "write values outside their joint's limits clamped to the limits (default: exactly, with a warning)");
  sub->add_flag("-v,--verbose", o.verbose, "say what was written");
  sub->add_flag("--json", o.json,
                "print JSON of what was written: file, format, motion, poses, duration, losses (the loss report's "
                "lines) and plays_differently (read back and played beside the motion: measured, largest, and per "
                "joint and per pose the largest difference, rad, with its pose and time)");
}

void add_in_out(CLI::App* sub, ConvertOptions& o) {
  sub->add_option("IN", o.in, "input motion file (" + motion_file_types() + ")")->required();
  sub->add_option("OUT", o.out, "output motion file, written atomically (format by extension unless --to)")
      ->required();
}

}  // namespace

void add_file_commands(CLI::App& app, std::vector<Command>& commands) {
  {
    auto json = std::make_shared<bool>(false);
    auto* sub = app.add_subcommand("formats", "the motion file formats KME reads and writes, and what each cannot hold");
    sub->add_flag("--json", *json, "print JSON: per format name, names, extension, extensions, title, read, write, many, replaces_one, robots, loses");
    sub->footer("Every command that reads a motion takes the format from the file's extension; --format NAME "
                "overrides it. Exit status: 0.");
    commands.push_back({sub, [json] { return run_formats(*json); }});
  }
  {
    auto o = std::make_shared<InfoOptions>();
    auto* sub = app.add_subcommand("info", "summary of a motion file: robot, joints, poses, duration, findings");
    sub->add_option("FILE", o->file, "motion file (" + motion_file_types() + ")")->required();
    sub->add_option("--robot", o->robot, robot_help)->option_text("NAME|FILE");
    add_format_option(sub, &o->from);
    sub->add_flag("--json", o->json, "print JSON: robot, joints, poses, duration, stiffness_poses (poses that set a stiffness), motions_in_file, warnings, errors");
    sub->footer("Exit status: 0 read without errors (warnings are fine), 1 read errors (what was read is "
                "still shown), 2 usage error.");
    commands.push_back({sub, [o] { return run_info(*o); }});
  }
  add_check_command(app, commands);  // kme check: commands_check.cpp
#ifdef KME_HAVE_ANALYSIS
  add_fix_command(app, commands);  // kme fix: commands_fix.cpp
#endif
  {
    auto o = std::make_shared<ConvertOptions>();
    auto* sub = app.add_subcommand("convert", "convert a motion between formats, optionally mirrored or retimed");
    add_in_out(sub, *o);
    sub->add_flag("--mirror", o->mirror, "mirror in the sagittal plane (left and right exchanged)");
    add_time_scale_option(sub, &o->scale, TimeScaleOld::scale);
    add_io_options(sub, *o);
    sub->footer("Read errors abort (nothing is written) unless --keep-going. Exit status: 0 written, 1 read or "
                "write error, 2 usage error.");
    commands.push_back({sub, [o] { return run_convert(*o); }});
  }
  {
    auto o = std::make_shared<ConvertOptions>();
    o->mirror = true;
    auto* sub = app.add_subcommand("mirror", "mirror a motion in the sagittal plane (= convert --mirror)");
    add_in_out(sub, *o);
    add_io_options(sub, *o);
    sub->footer("Exit status: 0 written, 1 read or write error, 2 usage error.");
    commands.push_back({sub, [o] { return run_convert(*o); }});
  }
  {
    auto o = std::make_shared<ConvertOptions>();
    auto* sub = app.add_subcommand("scale", "multiply a motion's transition times (= convert --scale FACTOR)");
    add_in_out(sub, *o);
    sub->add_option("FACTOR", o->scale, "time factor > 0 (2 plays twice as slow)")
        ->required()
        ->check(positive_factor_validator());
    add_io_options(sub, *o);
    sub->footer("Exit status: 0 written, 1 read or write error, 2 usage error.");
    commands.push_back({sub, [o] { return run_convert(*o); }});
  }
}

}  // namespace kme::cli
