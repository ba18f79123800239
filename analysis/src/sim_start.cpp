// The words of the physics check (kme/analysis/sim_check.hpp): how the robot rests (posture_of),
// the goals and lying starts by name, a start as `--start` gives it (standing, pose:N, a pose file,
// face-up[:rest|@N|:FILE] ...), and which goal applies when none is said.
#include "kme/analysis/sim_check.hpp"

#include <cmath>
#include <cstdlib>
#include <numbers>
#include <optional>

#include "kme/numbers.hpp"

namespace kme::analysis {

// how the robot rests, from the world-up components of its torso's axes (x forward, y left, z up)
std::string posture_of(const std::array<double, 3>& up, bool upright, double tilt_limit) {
  if (upright) return "upright";
  if (up[2] >= std::cos(tilt_limit)) return "sitting or kneeling";
  if (std::fabs(up[0]) >= std::fabs(up[1]) && std::fabs(up[0]) >= std::fabs(up[2]))
    return up[0] > 0 ? "lying on its back" : "lying on its front";
  if (std::fabs(up[1]) >= std::fabs(up[2])) return up[1] > 0 ? "lying on its right side" : "lying on its left side";
  return up[2] > 0 ? "bent over" : "upside down";
}

const char* to_string(SimStart::Kind kind) {
  switch (kind) {
    case SimStart::Kind::standing: return "standing";
    case SimStart::Kind::face_up: return "face up";
    case SimStart::Kind::face_down: return "face down";
    case SimStart::Kind::side_left: return "on its left side";
    case SimStart::Kind::side_right: return "on its right side";
  }
  return "standing";
}

const char* to_string(SimGoal goal) {
  switch (goal) {
    case SimGoal::automatic: return "auto";
    case SimGoal::stay_up: return "stay-up";
    case SimGoal::stand_up: return "stand-up";
    case SimGoal::end_pose: return "end-pose";
  }
  return "auto";
}

std::vector<std::array<double, 2>> off_feet_intervals(const SimSeries& series, double shift) {
  std::vector<std::array<double, 2>> out;
  const std::size_t n = std::min(series.time.size(), series.on_feet.size());
  const double dt = n > 1 ? series.time[1] - series.time[0] : 0.01;
  for (std::size_t i = 0; i < n; ++i) {
    if (series.on_feet[i]) continue;
    // a cycle at time t covers (t - dt, t]: from the motion's start for the first
    const double from = std::max(0.0, (i == 0 ? 0.0 : series.time[i] - dt) - shift), to = series.time[i] - shift;
    if (to <= 0) continue;
    // (a gap of under 0.2 s on its feet, where it pushes up from the floor, is not standing)
    if (!out.empty() && out.back()[1] >= from - 0.2) out.back()[1] = to;
    else out.push_back({from, to});
  }
  return out;
}

double first_pose_time(const SimSeries& series) {
  for (std::size_t i = 0; i < series.pose.size() && i < series.time.size(); ++i)
    if (series.pose[i] >= 1 || series.pose[i] < 0) return i == 0 ? 0.0 : series.time[i - 1];
  return series.time.empty() ? 0.0 : series.time.back();
}

std::optional<SimGoal> goal_named(std::string_view word) {
  for (SimGoal g : {SimGoal::automatic, SimGoal::stay_up, SimGoal::stand_up, SimGoal::end_pose})
    if (word == to_string(g)) return g;
  return std::nullopt;
}

std::optional<LyingText> split_lying(std::string_view text) {
  static constexpr SimStart::Kind kinds[] = {SimStart::Kind::face_up, SimStart::Kind::face_down, SimStart::Kind::side_left,
                                             SimStart::Kind::side_right};
  static_assert(std::size(kinds) == lying_start_words.size());
  for (std::size_t i = 0; i < lying_start_words.size(); ++i)
    if (text.substr(0, lying_start_words[i].size()) == lying_start_words[i])
      return LyingText{kinds[i], text.substr(lying_start_words[i].size())};
  return std::nullopt;
}

std::vector<double> whole_pose(const Motion& motion, const RobotDescription& robot, std::size_t k) {
  std::vector<double> pose = robot.rest_pose();
  if (k >= motion.poses.size()) return pose;
  const auto& values = motion.poses[k].values;
  for (std::size_t j = 0; j < pose.size() && j < values.size(); ++j)
    if (values[j]) pose[j] = *values[j];
  return pose;
}

namespace {

// pose k (1-based, as text) of the motion as a whole pose, or nullopt and why
std::optional<std::vector<double>> motion_pose(const Motion& motion, const RobotDescription& robot,
                                               const std::string& number, std::string* error) {
  char* end = nullptr;
  const long k = std::strtol(number.c_str(), &end, 10);
  if (number.empty() || *end != '\0' || k < 1 || static_cast<std::size_t>(k) > motion.poses.size()) {
    *error = "takes a pose of the motion, 1 to " + std::to_string(motion.poses.size());
    return std::nullopt;
  }
  return whole_pose(motion, robot, static_cast<std::size_t>(k - 1));
}

bool is_pose_file(std::string_view text) { return text.find_first_of("./") != std::string_view::npos; }

}  // namespace

std::optional<SimStart> parse_start(std::string_view text, const Motion& motion, const RobotDescription& robot,
                                    const PoseFileReader& read_pose_file, std::string* error) {
  std::string ignored;
  if (!error) error = &ignored;
  SimStart s;
  if (text == "standing" || text.empty()) return s;
  // a file's joints, or nullopt where none may be read here
  const auto file_pose = [&](std::string_view path) -> std::optional<std::vector<double>> {
    if (read_pose_file) return read_pose_file(std::string(path));
    *error = "a pose file as the start is not read here";
    return std::nullopt;
  };
  const auto with_pose = [&](std::optional<std::vector<double>> pose) -> std::optional<SimStart> {
    if (!pose) return std::nullopt;
    s.pose = std::move(*pose);
    return s;
  };
  if (text.rfind("pose:", 0) == 0) return with_pose(motion_pose(motion, robot, std::string(text.substr(5)), error));
  // lying: in the motion's first pose, unless told otherwise
  if (const auto lying = split_lying(text)) {
    const std::string_view rest = lying->rest;
    s.kind = lying->kind;
    if (rest == ":rest") return s;  // lying in the rest pose
    const bool file = rest.size() > 1 && rest[0] == ':';
    if (file) return with_pose(file_pose(rest.substr(1)));
    if (rest.empty() || rest[0] == '@')
      return with_pose(motion_pose(motion, robot, rest.empty() ? "1" : std::string(rest.substr(1)), error));
    s.kind = SimStart::Kind::standing;  // not a lying start after all
  }
  if (is_pose_file(text)) return with_pose(file_pose(text));
  *error =
      "not a start (standing, pose:N, a pose file FILE.json, or face-up, face-down, side-left, side-right, each "
      "optionally :rest, @N or :FILE)";
  return std::nullopt;
}

std::string start_text(std::string_view given, const Motion& motion) {
  if (!given.empty()) return std::string(given);
  return motion.start.empty() ? "standing" : motion.start;
}

SimGoal goal_for(std::string_view given, const Motion& motion) {
  const std::string_view word = (given.empty() || given == "auto") && !motion.goal.empty() ? motion.goal : given;
  return goal_named(word).value_or(SimGoal::automatic);
}

SimGoal resolve_goal(SimGoal goal, const SimStart& start, bool robust) {
  if (goal != SimGoal::automatic) return goal;
  if (start.lying()) return SimGoal::stand_up;
  return robust ? SimGoal::end_pose : SimGoal::stay_up;
}

}  // namespace kme::analysis
