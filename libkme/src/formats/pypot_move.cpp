// pypot Move JSON (read only): the moves Poppy robots record (pypot's MoveRecorder):
//   {"framerate": 50, "positions": {"0.02": {"m1": [12.5, 0.0], "m2": [-3.0, 1.2]}, ...}}
// keys are seconds, each motor's first value its position in degrees (the second its speed,
// which pypot's player ignores). pypot plays the samples as they are; KME reduces them to linear
// keyframes within a tolerance (kme/interpolation/reduce.hpp, MotionReadOptions::tolerance), the
// same reduction a recording gets, and says how many it kept and the largest error.
#include <algorithm>
#include <cmath>
#include <numbers>

#include <nlohmann/json.hpp>

#include "formats_internal.hpp"
#include "kme/interpolation/reduce.hpp"
#include "kme/numbers.hpp"

namespace kme::detail {

namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

MotionReadResult read_pypot(std::string_view text, const std::string& file, const RobotDescription* robot,
                            const MotionReadOptions& options) {
  MotionReadResult result;
  auto& diags = result.diagnostics;
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(text.begin(), text.end());
  } catch (const nlohmann::json::exception& e) {  // parse errors, numbers beyond a double
    diags.error(file, 0, std::string("not valid JSON: ") + e.what());
    return result;
  }
  if (!doc.is_object() || !doc.contains("positions") || !doc["positions"].is_object()) {
    diags.error(file, 0, "no \"positions\" object; a pypot move is {\"framerate\": F, \"positions\": {\"<s>\": {...}}}");
    return result;
  }
  // the samples, by time; the motors in the order first seen
  std::vector<std::pair<double, const nlohmann::json*>> frames;
  std::vector<std::string> motors;
  for (const auto& [key, frame] : doc["positions"].items()) {
    const auto t = parse_double(key);
    if (!t || !std::isfinite(*t) || *t < 0 || !frame.is_object()) {
      diags.error(file, 0, "positions: '" + excerpt(key) + "' is not a time in seconds with an object of motors; skipped");
      continue;
    }
    frames.emplace_back(*t, &frame);
    for (const auto& [motor, value] : frame.items())
      if (std::find(motors.begin(), motors.end(), motor) == motors.end()) motors.push_back(motor);
  }
  std::sort(frames.begin(), frames.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  if (frames.empty() || motors.empty()) {
    if (!diags.has_errors()) diags.error(file, 0, "no samples in \"positions\"");
    return result;
  }
  if (too_many_values(frames.size(), motors.size())) {
    diags.error(file, 0, too_many_values_message(motors.size()));
    return result;
  }
  // the robot: the one given, else a bundled one with these motors, else the motors' own names
  std::optional<RobotDescription> chosen;
  if (robot) {
    chosen = *robot;
    result.choice = RobotChoice::given;
  } else if ((chosen = bundled_robot_with_joints(motors))) {
    result.choice = RobotChoice::joint_names;
    result.robot_note = "motor names of the move";
  }
  const std::vector<std::string> joints = chosen ? chosen->joint_names() : motors;
  std::vector<int> column(motors.size(), -1);
  std::string dropped;
  for (std::size_t m = 0; m < motors.size(); ++m) {
    const auto it = std::find(joints.begin(), joints.end(), motors[m]);
    if (it != joints.end()) column[m] = static_cast<int>(it - joints.begin());
    else dropped += (dropped.empty() ? "" : ", ") + motors[m];
  }
  // the samples in radians (a repeated time keeps the later frame)
  JointSamples samples;
  int bad = 0;
  for (const auto& [t, frame] : frames) {
    std::vector<double> row(joints.size(), std::nan(""));
    for (std::size_t m = 0; m < motors.size(); ++m) {
      if (column[m] < 0 || !frame->contains(motors[m])) continue;
      const auto& v = (*frame)[motors[m]];
      const nlohmann::json& position = v.is_array() && !v.empty() ? v[0] : v;
      if (!position.is_number() || !std::isfinite(position.get<double>())) {
        ++bad;
        continue;
      }
      row[static_cast<std::size_t>(column[m])] = position.get<double>() * kDegree;
    }
    if (!samples.times.empty() && t <= samples.times.back()) {
      samples.rows.back() = std::move(row);
      continue;
    }
    samples.times.push_back(t);
    samples.rows.push_back(std::move(row));
  }
  ReducedMotion reduced = reduce_to_keyframes(samples, joints, options.tolerance);
  reduced.motion.robot = chosen ? chosen->name : "";
  if (bad > 0) diags.warn(file, 0, std::to_string(bad) + " motor values are not numbers; those samples of them are not kept");
  if (!dropped.empty()) diags.warn(file, 0, "robot " + chosen->name + " has no " + dropped + ": those motors are not kept");
  if (!chosen)
    diags.warn(file, 0, "no bundled robot has the motors of this move; read with their own names (say --robot for "
                        "limits and a body)");
  diags.warn(file, 0, std::to_string(samples.times.size()) + " samples reduced to " +
                          std::to_string(reduced.motion.poses.size()) + " linear keyframes within " +
                          format_double(options.tolerance) + " rad (largest error " +
                          format_fixed(reduced.largest_error, 4) + " rad)",
             "pypot reduced", "samples reduced to linear keyframes");
  result.motion = std::move(reduced.motion);
  if (chosen) result.robot = std::move(chosen);
  return result;
}

}  // namespace

void register_pypot_move(MotionFormatRegistry& registry) {
  MotionFormatInfo info;
  info.name = "pypot";
  info.aliases = {"poppy"};
  info.extensions = {".move"};
  info.title = "pypot move (Poppy)";
  info.robots = "any pypot robot (Poppy): motors named (a bundled robot with them, else the move's own names)";
  info.loses = "read only; the samples are reduced to linear keyframes within a tolerance (0.01 rad), the speeds "
               "are not kept";
  registry.add(std::make_unique<SimpleCodec>(std::move(info), read_pypot));
}

}  // namespace kme::detail
