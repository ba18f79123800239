// kme retarget: a motion moved onto another robot by a joint map (kme/retarget.hpp,
// docs/retarget.md).
#include <iostream>

#include "cli_common.hpp"
#include "kme/retarget.hpp"

namespace kme::cli {

namespace {

struct RetargetOptions {
  std::string in, out, robot, from_robot, map, from, to;
  bool clamp_quietly = false;
};

int run_retarget(const RetargetOptions& o) {
  // the target robot and the output's format first: a wrong name is found before any work
  auto target = robot_option(o.robot);
  if (!target) fail("--robot: the robot to retarget onto is required", exit_usage);
  const MotionFormat out_format = format_of(o.out, format_option(o.to, "--out-format"), "--out-format");
  auto source = robot_option(o.from_robot);
  auto loaded = load_motion(o.in, source, format_option(o.from, "--format"));
  const auto& read = loaded.read.diagnostics;
  if (!loaded.read.motion || read.has_errors()) fail(error_line(read, o.in) + "; nothing written");
  print_warnings(read, o.in);
  const Motion& motion = *loaded.read.motion;

  // the map: the file given, else by name
  // the map: the file given (or a bundled one of that name), else by name, else the bundled map
  // that fits the motion's joints and the robot's
  auto chosen = choose_joint_map(motion.joints, *target, o.map);
  if (!chosen.map) {
    if (chosen.diagnostics.has_errors()) fail(error_line(chosen.diagnostics, chosen.file) + "; nothing written");
    fail(o.in + ": " + chosen.error + " (--map FILE|NAME)");
  }
  const JointMap& map = *chosen.map;
  const std::string& map_file = chosen.file;
  auto result = retarget(motion, *target, map);
  if (!result.motion) {
    for (auto& d : result.diagnostics.all()) std::cerr << "kme: " << (map_file.empty() ? std::string() : map_file + ":" + std::to_string(d.line) + ": ") << d.message << "\n";
    fail("the map does not fit; nothing written");
  }
  // written for the target robot, with what the file could not hold said
  Diagnostics written;
  std::vector<std::string> losses;
  auto error = write_motion_file(o.out, *result.motion, &*target, out_format, &written, &losses);
  if (!error.empty()) fail(written.has_errors() ? error_line(written, o.out, false) : error);
  print_warnings(written, o.out);
  std::cout << "retargeted " << o.in << " (" << (motion.robot.empty() ? "its joints" : motion.robot) << ") onto "
            << target->name << ": " << result.motion->poses.size() << " poses\n";
  if (!map_file.empty()) std::cout << "  joint map: " << map_file << (chosen.bundled ? " (bundled)" : "") << "\n";
  for (const auto& line : result.report) std::cout << "  " << line << "\n";
  print_losses(o.out, out_format, losses);
  return exit_ok;
}

}  // namespace

void add_retarget_command(CLI::App& app, std::vector<Command>& commands) {
  auto o = std::make_shared<RetargetOptions>();
  auto* sub = app.add_subcommand("retarget", "move a motion onto another robot by a joint map (or by joint names)");
  sub->add_option("IN", o->in, "input motion file (" + motion_file_types() + ")")->required();
  sub->add_option("OUT", o->out, "output motion file for the target robot, written atomically")->required();
  sub->add_option("--robot", o->robot, "the robot to retarget onto: a bundled name or a description file")
      ->required()
      ->option_text("NAME|FILE");
  sub->add_option("--from-robot", o->from_robot, "the motion's robot, when its file does not say it")
      ->option_text("NAME|FILE");
  sub->add_option("--map", o->map,
                  "joint map: a file of one line 'TO FROM [SIGN [OFFSET [SCALE]]]' per target joint, or a bundled "
                  "map's name (nao-to-op3, op3-to-nao; default: by name, else the bundled map that fits both robots)")
      ->option_text("FILE|NAME");
  add_out_format_option(sub, &o->to);
  add_format_option(sub, &o->from);
  sub->footer("Joints the target lacks are dropped, joints it has in addition stay unset, values are clamped to its "
              "limits, a follower of one motor takes its leader's value; each is said. Exit status: 0 written, 1 "
              "read, map or write error, 2 usage error.");
  commands.push_back({sub, [o] { return run_retarget(*o); }});
}

}  // namespace kme::cli
