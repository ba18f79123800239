// kme balance: the static stability margin of a motion's poses and along its playback, on the
// robot's body model (kme::body::motion_balance, the same numbers the editor shows).
#include <cmath>
#include <iostream>
#include <memory>

#include "commands_body.hpp"
#include "commands_sample.hpp"
#include "kme/body/motion_balance.hpp"
#include "kme/interpolation/trajectory.hpp"
#include "kme/numbers.hpp"

namespace kme::cli {

namespace {

using json = nlohmann::ordered_json;

struct BalanceOptions {
  std::string file, robot, format;
  double rate = 50;
  double min_margin_mm = NAN;  // --min-margin: exit 3 below it
  bool json = false;
};

// "l_sole + r_sole", or "none" without support
std::string support_text(const body::BodyModel& model, const body::Balance& b) {
  std::string s;
  for (int f : b.support.feet) s += (s.empty() ? "" : " + ") + model.feet()[static_cast<std::size_t>(f)].name;
  return s.empty() ? "none" : s;
}

// metres as millimetres with one decimal; "-inf" without support
std::string mm(double metres) { return std::isfinite(metres) ? format_fixed(1000 * metres, 1) : "-inf"; }

// "pose 3" when t is when a pose is reached, else "between poses 2 and 3"
std::string where(const body::MotionBalance& b, double t) {
  for (std::size_t s = 0; s < b.time.size(); ++s) {
    if (std::fabs(b.time[s] - t) < 1e-9) return "pose " + std::to_string(b.pose[s] + 1);
    if (s + 1 < b.time.size() && t < b.time[s + 1])
      return "between poses " + std::to_string(b.pose[s] + 1) + " and " + std::to_string(b.pose[s + 1] + 1);
  }
  return "after the last pose";
}

json number_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

int run_balance(const BalanceOptions& o) {
  const ModelInput in = load_for_model(o.file, o.robot, o.format, "measured");
  const RobotDescription& robot = in.robot();
  std::string error;
  auto model = body::BodyModel::load(robot, &error);
  if (!model) fail(error);
  const Trajectory trajectory = resolve(in.motion(), joint_limits(robot));
  const body::MotionBalance b = body::motion_balance(model, trajectory, o.rate);
  const auto& poses = in.motion().poses;

  const double limit = o.min_margin_mm / 1000;
  std::vector<std::string> below;
  for (std::size_t s = 0; s < b.poses.size(); ++s)
    if (std::isfinite(limit) && !(b.poses[s].margin >= limit)) below.push_back(std::to_string(b.pose[s] + 1));

  if (o.json) {
    json doc;
    doc["robot"] = robot.name;
    doc["poses"] = json::array();
    for (std::size_t s = 0; s < b.poses.size(); ++s) {
      const body::Balance& p = b.poses[s];
      json feet = json::array();
      for (int f : p.support.feet) feet.push_back(model->feet()[static_cast<std::size_t>(f)].name);
      doc["poses"].push_back({{"pose", b.pose[s] + 1},
                              {"name", poses[b.pose[s]].name},
                              {"time", b.time[s]},
                              {"margin", number_or_null(p.margin)},
                              {"com", {p.com[0], p.com[1], p.com[2]}},
                              {"support", feet}});
    }
    doc["playback"] = {{"rate", b.rate},
                       {"duration", trajectory.duration()},
                       {"lowest_margin", number_or_null(b.lowest)},
                       {"lowest_time", b.lowest_time},
                       {"outside_s", b.outside_s}};
    std::cout << doc.dump(2) << "\n";
  } else {
    std::cout << "robot " << robot.name << ": static stability margin (mm; CoM over the support polygon, standing on "
              << "its soles; < 0: outside)\n";
    std::cout << pad("pose", 6) << pad("name", 18) << pad_left("at s", 8) << pad_left("margin", 9) << "  support\n";
    for (std::size_t s = 0; s < b.poses.size(); ++s)
      std::cout << pad(std::to_string(b.pose[s] + 1), 6) << pad(poses[b.pose[s]].name, 18)
                << pad_left(format_fixed(b.time[s], 2), 8) << pad_left(mm(b.poses[s].margin), 9)
                << "  " << support_text(*model, b.poses[s]) << "\n";
    std::cout << "along playback (" << human_number(b.rate) << " Hz, " << format_fixed(trajectory.duration(), 2)
              << " s): lowest " << mm(b.lowest) << " mm at " << format_fixed(b.lowest_time, 2) << " s ("
              << where(b, b.lowest_time) << "), outside the support polygon " << format_fixed(b.outside_s, 2) << " s\n";
  }
  if (std::isfinite(limit) && (!below.empty() || !(b.lowest >= limit))) {
    std::string text = "the margin falls below " + human_number(o.min_margin_mm) + " mm";
    if (!below.empty()) {
      text += " at pose";
      text += below.size() > 1 ? "s " : " ";
      for (std::size_t i = 0; i < below.size(); ++i) text += (i ? ", " : "") + below[i];
    } else {
      text += " between poses";
    }
    text += " (lowest " + mm(b.lowest) + " mm at " + format_fixed(b.lowest_time, 2) + " s)";
    return error_exit(text, exit_findings);
  }
  return exit_ok;
}

}  // namespace

void add_balance_command(CLI::App& app, std::vector<Command>& commands) {
  auto o = std::make_shared<BalanceOptions>();
  auto* sub = app.add_subcommand("balance", "static stability margin of a motion's poses and along its playback");
  sub->add_option("FILE", o->file, "motion file (" + motion_file_types() + ")")->required();
  sub->add_option("--robot", o->robot, "the robot (a bundled name or a description file); default: the one the file "
                                       "names or matches")
      ->option_text("NAME|FILE");
  add_format_option(sub, &o->format, false);
  sub->add_option("--rate", o->rate, "samples per second along playback (default 50)")
      ->check(positive_factor_validator())
      ->option_text("HZ");
  sub->add_option("--min-margin", o->min_margin_mm,
                  "exit 3 when a pose, or playback between them, has less margin than MM millimetres")
      ->option_text("MM");
  sub->add_flag("--json", o->json,
                "print JSON: per pose its margin (m), CoM (m) and the feet that support it; the playback's lowest "
                "margin, when, and the time outside");
  sub->footer(
      "Each pose is measured as the robot holds it (unset joints held, limits, shared motors) standing on its\n"
      "stance foot as kme check does (the foot the pose before stood on while the CoM stays over it; a CoM beside\n"
      "it rocks the robot onto the other foot's edge, docs/safety.md); playback is the trajectory kme-server\n"
      "commands (kme sample).\n"
      "Exit status: 0 ok, 1 the file or the robot's model could not be read, 2 usage error, 3 below --min-margin.");
  commands.push_back({sub, [o] { return run_balance(*o); }});
}

}  // namespace kme::cli
