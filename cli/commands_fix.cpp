// kme fix: the fixes kme check offers, applied and each one printed: --stretch lengthens only the
// transitions that break velocity, acceleration or torque limits, as little as needed; --clamp
// moves values inside their joint's limits by a margin. Nothing is written on an error.
#include <algorithm>
#include <iostream>
#include <memory>

#include "cli_common.hpp"
#include "commands_sample.hpp"
#include "kme/analysis/fix.hpp"
#include "kme/interpolation/resample.hpp"
#include "kme/numbers.hpp"

namespace kme::cli {

namespace {

struct FixCmdOptions {
  std::string in, out, robot, from, to, start_pose;
  bool stretch = false, clamp = false, json = false;
  double margin = 0, rate = 100, max_factor = 20;
  std::vector<std::string> kinds;
};

std::vector<FindingKind> stretch_kinds(const std::vector<std::string>& names) {
  std::vector<FindingKind> out;
  for (const auto& name : names) {
    const auto k = parse_finding_kind(name);
    if (!k || !analysis::stretchable(*k))
      fail("--kinds: '" + excerpt(name) + "' is not one --stretch fixes (velocity, acceleration, torque)", exit_usage);
    out.push_back(*k);
  }
  return out;
}

int run_fix(const FixCmdOptions& o) {
  if (!o.stretch && !o.clamp) fail("say what to fix: --stretch, --clamp or both", exit_usage);
  const MotionFormat out_format = format_of(o.out, format_option(o.to, "--out-format"), "--out-format");
  auto loaded = load_motion(o.in, robot_option(o.robot), format_option(o.from, "--format"));
  const auto& read = loaded.read.diagnostics;
  if (!loaded.read.motion || read.has_errors()) fail(error_line(read, o.in) + "; nothing written");
  if (!loaded.robot()) fail(o.in + ": the robot is not known (" + loaded.robot_note + "); say --robot; nothing written");
  const RobotDescription& robot = *loaded.robot();
  const Motion& original = *loaded.read.motion;
  if (original.joints != robot.joint_names())
    fail(o.in + ": the motion's joints are not those of robot '" + robot.name + "'; nothing written");
  if (original.poses.empty()) fail(o.in + ": the motion has no poses; nothing written");
  print_warnings(read, o.in);

  Motion motion = original;
  std::vector<analysis::FixChange> changes;
  std::vector<Finding> unfixed;
  // clamp first: the stretch then judges the values that will be played
  if (o.clamp) {
    auto clamped = analysis::clamp(motion, robot, o.margin);
    motion = std::move(clamped.motion);
    changes.insert(changes.end(), clamped.changes.begin(), clamped.changes.end());
  }
  if (o.stretch) {
    analysis::AnalysisOptions ao;
    ao.check.file = o.in;
    ao.check.rate = o.rate;
    std::vector<double> start;
    if (!o.start_pose.empty()) {
      start = read_start_pose(o.start_pose, robot);
      ao.check.start_pose = &start;
      ao.check.start_name = "the start pose " + o.start_pose;
    }
    analysis::StretchOptions so;
    if (!o.kinds.empty()) so.kinds = stretch_kinds(o.kinds);
    so.max_factor = o.max_factor;
    auto stretched = analysis::stretch(motion, robot, ao, so);
    motion = std::move(stretched.motion);
    changes.insert(changes.end(), stretched.changes.begin(), stretched.changes.end());
    unfixed = std::move(stretched.unfixed);
  }

  // (the original format holds linear poses: its writer resamples other kinds, as kme convert does)
  Diagnostics written;
  const std::string error = write_motion_file(o.out, motion, &robot, out_format, &written);
  if (!error.empty()) fail(written.has_errors() ? error_line(written, o.out, false) : error);
  print_warnings(written, o.out);

  if (o.json) {
    auto list = nlohmann::json::array();
    for (const auto& c : changes)
      list.push_back({{"pose", c.pose + 1},
                      {"joint", c.joint >= 0 ? nlohmann::json(robot.joints[static_cast<std::size_t>(c.joint)].name) : nlohmann::json(nullptr)},
                      {"what", c.joint >= 0 ? "value" : "time"},
                      {"before", c.before},
                      {"after", c.after},
                      {"kind", std::string(to_string(c.reason))},
                      {"message", analysis::describe(c, motion, robot)}});
    auto left = nlohmann::json::array();
    for (const auto& f : unfixed) left.push_back({{"kind", std::string(to_string(f.kind))}, {"pose", f.pose + 1}, {"message", f.message}});
    std::cout << nlohmann::json{{"written", o.out}, {"fixes", list}, {"unfixed", left}}.dump(2) << "\n";
  } else {
    for (const auto& c : changes) std::cout << analysis::describe(c, motion, robot) << "\n";
    for (const auto& f : unfixed)
      std::cout << "not fixed: " << (f.line > 0 ? o.in + ":" + std::to_string(f.line) + ": " : "") << f.message
                << (f.fix.empty() ? "" : " (" + f.fix + ")") << "\n";
    std::cout << o.out << ": written, " << changes.size() << " fix" << (changes.size() == 1 ? "" : "es")
              << (unfixed.empty() ? "" : ", " + std::to_string(unfixed.size()) + " not fixed") << "\n";
  }
  return unfixed.empty() ? exit_ok : exit_findings;
}

}  // namespace

void add_fix_command(CLI::App& app, std::vector<Command>& commands) {
  auto o = std::make_shared<FixCmdOptions>();
  auto* sub = app.add_subcommand("fix", "apply the fixes kme check offers: stretch too-fast transitions, clamp values "
                                        "to their limits; each fix printed");
  sub->add_option("FILE", o->in, "motion file (" + motion_file_types() + ")")->required();
  sub->add_option("OUT", o->out, "the fixed motion, written atomically (format by extension unless --to)")->required();
  sub->add_flag("--stretch", o->stretch,
                "lengthen only the transitions that break a velocity, acceleration or (peak) torque limit, each as "
                "little as needed (bisection with kme check's analysis as the judge, to 0.5 %, rounded up to 1 ms)");
  sub->add_flag("--clamp", o->clamp,
                "move values outside their joint's limits (or nearer than --margin) to limit -/+ margin; a joint "
                "that shares a motor takes the value of the joint the robot follows");
  sub->add_option("--margin", o->margin, "--clamp: radians to keep from each limit (default 0)")
      ->check(CLI::Range(0.0, 1.0))
      ->option_text("RAD");
  sub->add_option("--kinds", o->kinds, "--stretch: only these findings, comma-separated (default velocity,acceleration,torque)")
      ->delimiter(',')
      ->option_text("LIST");
  sub->add_option("--max-factor", o->max_factor, "--stretch: never lengthen a transition more than F times (default 20)")
      ->check(CLI::Range(1.0, 1000.0))
      ->option_text("F");
  sub->add_option("--rate", o->rate, "control rate in Hz, as kme check (default 100)")
      ->check(CLI::Range(1.0, 10000.0))
      ->option_text("HZ");
  sub->add_option("--start-pose", o->start_pose, "where the robot is when the motion starts, as kme check")
      ->option_text("FILE.json");
  sub->add_option("--robot", o->robot, "robot: a bundled name (see 'kme robots') or a robot description file")
      ->option_text("NAME|FILE");
  add_format_option(sub, &o->from);
  add_out_format_option(sub, &o->to);
  sub->add_flag("--json", o->json, "print JSON: written, fixes (pose, joint, what, before, after, kind, message), unfixed");
  sub->footer("Exit status: 0 written and nothing of the fixed kinds left, 3 written but some findings could not be "
              "fixed (listed), 1 read or write error (nothing written), 2 usage error. docs/safety.md says how.");
  commands.push_back({sub, [o] { return run_fix(*o); }});
}

}  // namespace kme::cli
