// ROS 2 play_motion2 motion files (read and write): the YAML parameter files in which ROS 2 robots
// (PAL's TIAGo, any ros2_control arm) keep named motions. What play_motion2's loader takes
// (docs/formats.md "play_motion2"):
//   /**:                       (any node name)
//     ros__parameters:
//       motions:
//         wave:                (one motion per key)
//           joints: [j1, j2]
//           positions: [..]    row-major: one row of len(joints) values per time
//           times_from_start: [1.0, 2.5]
//           meta: {name: Wave, usage: demo, description: ...}
// play_motion2 sends positions only, so joint_trajectory_controller interpolates linearly: KME
// reads each row as a linear pose. A file holds several motions (MotionReadOptions::motion picks
// one). Writing: one motion, complete rows, other kinds resampled into linear steps.
#include <algorithm>
#include <cmath>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "formats_internal.hpp"
#include "kme/joint_trajectory.hpp"
#include "kme/numbers.hpp"

namespace kme::detail {

namespace {

constexpr double kResamplePeriod = 0.04;  // s: other kinds become linear steps this long
constexpr int kMaxNesting = 64;           // yaml-cpp parses nesting recursively: deeper input is refused

int line_of(const YAML::Node& node) { return node.Mark().line >= 0 ? node.Mark().line + 1 : 0; }

// the deepest bracket or indentation nesting of the text (a cheap bound before yaml-cpp recurses)
int nesting_of(std::string_view text) {
  int depth = 0, deepest = 0;
  std::size_t indent = 0;
  bool line_start = true;
  for (char c : text) {
    if (c == '\n') {
      line_start = true;
      indent = 0;
      continue;
    }
    if (line_start && (c == ' ' || c == '-')) {
      ++indent;
      deepest = std::max(deepest, static_cast<int>(indent / 2));
      continue;
    }
    line_start = false;
    if (c == '[' || c == '{') deepest = std::max(deepest, ++depth);
    if ((c == ']' || c == '}') && depth > 0) --depth;
  }
  return deepest;
}

// the `motions` map: under a node's ros__parameters, or at the top
YAML::Node motions_of(const YAML::Node& root) {
  if (!root.IsMap()) return {};
  if (root["motions"] && root["motions"].IsMap()) return root["motions"];
  for (const auto& entry : root)
    if (entry.second.IsMap() && entry.second["ros__parameters"] && entry.second["ros__parameters"].IsMap() &&
        entry.second["ros__parameters"]["motions"] && entry.second["ros__parameters"]["motions"].IsMap())
      return entry.second["ros__parameters"]["motions"];
  return {};
}

// a sequence of numbers or strings, or the error
template <class T>
std::optional<std::vector<T>> list_of(const YAML::Node& node, const char* what, const std::string& file,
                                      const std::string& motion, Diagnostics& diags) {
  if (!node || !node.IsSequence()) {
    diags.error(file, node ? line_of(node) : 0,
                "motion '" + motion + "': " + what + " must be a list (play_motion2 needs joints, positions and "
                "times_from_start)");
    return std::nullopt;
  }
  std::vector<T> out;
  out.reserve(node.size());
  for (const auto& item : node) {
    try {
      out.push_back(item.as<T>());
    } catch (const YAML::Exception&) {
      diags.error(file, line_of(item), "motion '" + motion + "': " + what + " holds '" + excerpt(YAML::Dump(item)) +
                                           "', not a " + (std::is_same_v<T, std::string> ? "name" : "number"));
      return std::nullopt;
    }
    if constexpr (std::is_same_v<T, double>) {
      if (!std::isfinite(out.back())) {
        diags.error(file, line_of(item), "motion '" + motion + "': " + what + " holds a value that is not finite");
        return std::nullopt;
      }
    }
  }
  return out;
}

// the comment a motion's meta reads as: "name: Wave; usage: demo; description: ..."
std::string comment_of(const YAML::Node& meta) {
  std::string comment;
  for (const char* field : {"name", "usage", "description"})
    if (meta[field] && meta[field].IsScalar())
      comment += (comment.empty() ? "" : "; ") + std::string(field) + ": " + meta[field].as<std::string>();
  return comment;
}

// one motion of the file, for `robot` (or for its own joints when no robot has them)
void read_one(const std::string& key, const YAML::Node& node, const std::string& file, const RobotDescription* robot,
              MotionReadResult& result) {
  auto& diags = result.diagnostics;
  const auto joints = list_of<std::string>(node["joints"], "joints", file, key, diags);
  const auto positions = list_of<double>(node["positions"], "positions", file, key, diags);
  const auto times = list_of<double>(node["times_from_start"], "times_from_start", file, key, diags);
  if (!joints || !positions || !times) return;
  if (joints->empty() || times->empty()) {
    diags.error(file, line_of(node), "motion '" + key + "' has no joints or no times");
    return;
  }
  // play_motion2's own check: one row of positions per time
  if (positions->size() != times->size() * joints->size()) {
    diags.error(file, line_of(node["positions"]),
                "motion '" + key + "': " + std::to_string(positions->size()) + " positions for " +
                    std::to_string(times->size()) + " times x " + std::to_string(joints->size()) +
                    " joints (play_motion2 needs one row of positions per time)");
    return;
  }
  if (too_many_values(times->size(), joints->size())) {
    diags.error(file, line_of(node), too_many_values_message(joints->size()));
    return;
  }
  // the robot: given, else the bundled one with these joints, else the file's own joint names
  std::optional<RobotDescription> chosen;
  if (robot) {
    chosen = *robot;
    result.choice = RobotChoice::given;
  } else if ((chosen = bundled_robot_with_joints(*joints))) {
    result.choice = RobotChoice::joint_names;
    result.robot_note = "joint names of motion '" + key + "'";
  }
  // the poses by the one trajectory rule (kme/joint_trajectory.hpp); columns of joints the robot
  // lacks are left out
  JointTrajectory trajectory;
  trajectory.joint_names = *joints;
  trajectory.points.resize(times->size());
  for (std::size_t r = 0; r < times->size(); ++r) {
    trajectory.points[r].time_from_start = (*times)[r];
    trajectory.points[r].positions.assign(positions->begin() + static_cast<std::ptrdiff_t>(r * joints->size()),
                                          positions->begin() + static_cast<std::ptrdiff_t>((r + 1) * joints->size()));
  }
  if (!chosen)
    diags.warn(file, line_of(node["joints"]),
               "no bundled robot has the joints of motion '" + key + "'; read with its own joint names (say --robot "
               "for limits and a body)");
  // no robot has them: kept as named (commands that need limits say so)
  const std::vector<std::string> columns = chosen ? chosen->joint_names() : *joints;
  TrajectoryMotion made = motion_from_trajectory(trajectory, columns, UnknownJoints::drop);
  if (!made.motion) {
    const int line = made.point >= 0 ? line_of(node["times_from_start"]) : line_of(node);
    diags.error(file, line, "motion '" + key + "': " + made.error + "; nothing read of it");
    return;
  }
  Motion motion = std::move(*made.motion);
  if (chosen) motion.robot = chosen->name;
  for (Pose& pose : motion.poses) pose.source_line = line_of(node["times_from_start"]);
  std::string dropped;
  for (const std::string& name : made.dropped) dropped += (dropped.empty() ? "" : ", ") + name;
  // meta: the comment
  if (const YAML::Node meta = node["meta"]; meta && meta.IsMap()) motion.comment = comment_of(meta);
  if (!dropped.empty())
    diags.warn(file, line_of(node["joints"]), "robot " + chosen->name + " has no " + dropped + ": those columns are not kept");
  result.motion = std::move(motion);
  if (chosen) result.robot = std::move(chosen);
}

MotionReadResult read_play_motion2(std::string_view text, const std::string& file, const RobotDescription* robot,
                                   const MotionReadOptions& options) {
  MotionReadResult result;
  auto& diags = result.diagnostics;
  if (text.find('\0') != std::string_view::npos) {
    diags.error(file, 0, "not a text file; is this a play_motion2 YAML file?");
    return result;
  }
  if (nesting_of(text) > kMaxNesting) {
    diags.error(file, 0, "nested more than " + std::to_string(kMaxNesting) + " levels deep; not a play_motion2 file");
    return result;
  }
  YAML::Node root;
  try {
    root = YAML::Load(std::string(text));
  } catch (const YAML::Exception& e) {
    diags.error(file, e.mark.line >= 0 ? e.mark.line + 1 : 0, "not valid YAML: " + e.msg);
    return result;
  }
  const YAML::Node motions = motions_of(root);
  if (!motions || motions.size() == 0) {
    diags.error(file, 1, "no 'motions' map (play_motion2 keeps them under <node>: ros__parameters: motions:)");
    return result;
  }
  // the motions, by key; the one asked for
  std::vector<std::pair<std::string, YAML::Node>> all;
  for (const auto& entry : motions) {
    if (!entry.first.IsScalar()) continue;
    all.emplace_back(entry.first.as<std::string>(), entry.second);
    result.motions_in_file.push_back(all.back().first);
  }
  const auto chosen = choose_motion(result.motions_in_file, options.motion, file, diags);
  if (!chosen) return result;
  const std::size_t pick = *chosen;
  if (all.empty() || !all[pick].second.IsMap()) {
    diags.error(file, all.empty() ? 0 : line_of(all[pick].second), "a motion must be a map of joints, positions, times_from_start");
    return result;
  }
  read_one(all[pick].first, all[pick].second, file, robot, result);
  return result;
}

// a motion key play_motion2 and ROS 2 parameter names take: letters, digits, '_'
std::string key_of(const Motion& motion) {
  std::string key = motion.robot.empty() ? "motion" : motion.robot + "_motion";
  for (char& c : key)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return key;
}

// the motion as the map play_motion2 reads under its key (joints, positions, times_from_start,
// meta) into y; `meta` the motion's old meta, kept when the comment is still what it read as
void emit_motion(YAML::Emitter& y, const Motion& motion, const RobotDescription* robot, const std::string& key,
                 const YAML::Node& meta) {
  // the joints the motion moves (play_motion2 commands those it lists and no other); every row
  // complete: a joint unset so far is at the robot's rest pose (or 0 without a robot)
  std::vector<std::size_t> used;
  for (std::size_t j = 0; j < motion.joints.size(); ++j)
    if (std::any_of(motion.poses.begin(), motion.poses.end(),
                    [j](const Pose& p) { return j < p.values.size() && p.values[j]; }))
      used.push_back(j);
  std::vector<double> held(motion.joints.size(), 0.0);
  if (robot && motion.joints == robot->joint_names()) held = robot->rest_pose();
  std::vector<std::string> joints, positions, times;  // numbers as the shortest text that reads back
  for (std::size_t j : used) joints.push_back(motion.joints[j]);
  double t = 0;
  for (const Pose& pose : motion.poses) {
    t += pose.time;
    times.push_back(format_double(t));
    for (std::size_t j = 0; j < motion.joints.size(); ++j)
      if (j < pose.values.size() && pose.values[j]) held[j] = *pose.values[j];
    for (std::size_t j : used) positions.push_back(format_double(held[j]));
  }
  y << YAML::BeginMap;
  y << YAML::Key << "joints" << YAML::Value << YAML::Flow << joints;
  y << YAML::Key << "positions" << YAML::Value << YAML::Flow << positions;
  y << YAML::Key << "times_from_start" << YAML::Value << YAML::Flow << times;
  if (meta && meta.IsMap() && comment_of(meta) == motion.comment) {
    y << YAML::Key << "meta" << YAML::Value << meta;
  } else {
    y << YAML::Key << "meta" << YAML::Value << YAML::BeginMap << YAML::Key << "name" << YAML::Value << key;
    if (!motion.comment.empty()) y << YAML::Key << "description" << YAML::Value << motion.comment;
    y << YAML::EndMap;
  }
  y << YAML::EndMap;
}

// a motion that sets no joint in any pose: play_motion2 takes no motion without joints (nor
// would it command anything), so none is written
bool sets_no_joint(const Motion& motion, WriteResult& out) {
  for (const Pose& p : motion.poses)
    if (std::any_of(p.values.begin(), p.values.end(), [](const auto& v) { return v.has_value(); })) return false;
  out.diagnostics.error("", 0, "the motion sets no joint in any pose, and a play_motion2 motion needs at least one "
                               "joint; nothing written");
  return true;
}

std::vector<std::string> losses_of_rows(const Motion& motion) {
  if (!motion.poses.empty() && motion.poses.front().time <= 0)
    return {"the first pose's 0 s (play_motion2 computes its own approach to the first row)"};
  return {};
}

WriteResult write_play_motion2(const Motion& given, const RobotDescription* robot) {
  WriteResult out;
  Motion motion = given;
  if (sets_no_joint(motion, out) || !make_linear_for_writing(motion, robot, kResamplePeriod, "play_motion2", out))
    return out;
  YAML::Emitter y;
  y << YAML::BeginMap << YAML::Key << "/**" << YAML::Value << YAML::BeginMap << YAML::Key << "ros__parameters"
    << YAML::Value << YAML::BeginMap << YAML::Key << "motions" << YAML::Value << YAML::BeginMap;
  y << YAML::Key << key_of(motion) << YAML::Value;
  emit_motion(y, motion, robot, key_of(motion), YAML::Node());
  y << YAML::EndMap << YAML::EndMap << YAML::EndMap << YAML::EndMap;
  if (!y.good()) {
    out.diagnostics.error("", 0, "writing YAML failed: " + y.GetLastError());
    return out;
  }
  out.text = std::string(y.c_str()) + "\n";
  out.losses = losses_of_rows(motion);
  return out;
}

// the lines of a text, each with its line end
std::vector<std::string_view> lines_of(std::string_view text) {
  std::vector<std::string_view> out;
  while (!text.empty()) {
    const std::size_t end = text.find('\n');
    const std::size_t n = end == std::string_view::npos ? text.size() : end + 1;
    out.push_back(text.substr(0, n));
    text.remove_prefix(n);
  }
  return out;
}

// the last line of the block a key at (line, column) starts: its own line and those after it
// that are indented deeper (blank and comment lines after its last one are not its)
std::size_t block_end(const std::vector<std::string_view>& lines, std::size_t line, std::size_t column) {
  std::size_t last = line;
  for (std::size_t i = line + 1; i < lines.size(); ++i) {
    const std::string_view l = lines[i];
    const std::size_t indent = l.find_first_not_of(' ');
    if (indent == std::string_view::npos || l[indent] == '\n' || l[indent] == '\r' || l[indent] == '#') continue;
    if (indent <= column) break;
    last = i;
  }
  return last;
}

// the motion `name` of an existing play_motion2 file replaced by this one (or added after the
// last), as text: the lines of every other motion, comment and parameter are kept as they are
WriteResult write_play_motion2_into(std::string_view existing, const std::string& file, const std::string& name,
                                    const Motion& given, const RobotDescription* robot) {
  WriteResult out;
  auto& diags = out.diagnostics;
  // the file must read as play_motion2 motions first
  MotionReadResult before = read_play_motion2(existing, file, nullptr, MotionReadOptions{.motion = name});
  const bool has_it =
      std::find(before.motions_in_file.begin(), before.motions_in_file.end(), name) != before.motions_in_file.end();
  if (before.motions_in_file.empty()) {
    diags.error(file, 0, "not a play_motion2 file KME can write into (" + before.diagnostics.first_error() +
                             "); write to a new file");
    return out;
  }
  Motion motion = given;
  if (sets_no_joint(motion, out) || !make_linear_for_writing(motion, robot, kResamplePeriod, "play_motion2", out))
    return out;
  // the key whose block is replaced: this motion's, else the last one (the new motion goes after it)
  YAML::Mark key_at;
  YAML::Node meta;
  try {
    const YAML::Node motions = motions_of(YAML::Load(std::string(existing)));
    for (const auto& entry : motions) {
      if (!entry.first.IsScalar()) continue;
      if (!has_it || entry.first.as<std::string>() == name) {
        key_at = entry.first.Mark();
        if (has_it && entry.second.IsMap() && entry.second["meta"]) meta.reset(entry.second["meta"]);
        if (has_it) break;
      }
    }
  } catch (const YAML::Exception& e) {  // it read above, so this is not expected; said, never thrown
    diags.error(file, e.mark.line + 1, "not valid YAML: " + e.msg);
    return out;
  }
  const auto lines = lines_of(existing);
  const std::size_t line = static_cast<std::size_t>(std::max(0, key_at.line));
  const std::size_t column = static_cast<std::size_t>(std::max(0, key_at.column));
  if (key_at.line < 0 || line >= lines.size() || lines[line].find_first_not_of(' ') != column) {
    diags.error(file, key_at.line + 1, "the motions are written in flow style ({...}) or on one line; KME replaces a "
                                       "motion only in block style (one key a line); write to a new file");
    return out;
  }
  const std::size_t last = block_end(lines, line, column);
  // the new block, at the key's indentation, with the file's line ends
  YAML::Emitter y;
  y << YAML::BeginMap << YAML::Key << name << YAML::Value;
  emit_motion(y, motion, robot, name, meta);
  y << YAML::EndMap;
  if (!y.good()) {
    diags.error(file, 0, "writing YAML failed: " + y.GetLastError());
    return out;
  }
  const std::string_view eol = lines[line].ends_with("\r\n") ? "\r\n" : "\n";
  std::string block;
  for (const auto l : lines_of(y.c_str())) {
    std::string_view text = l;
    if (text.ends_with('\n')) text.remove_suffix(1);
    block += std::string(column, ' ') + std::string(text) + std::string(eol);
  }
  // before the block, the block, after it (a new motion goes after the last one's block)
  std::string text;
  const std::size_t from = has_it ? line : last + 1;
  for (std::size_t i = 0; i < from; ++i) text += lines[i];
  if (!has_it && from > 0 && !lines[from - 1].ends_with('\n')) text += eol;
  text += block;
  for (std::size_t i = last + 1; i < lines.size(); ++i) text += lines[i];
  // what was written reads back: every motion the file held, and this one
  MotionReadResult after = read_play_motion2(text, file, nullptr, MotionReadOptions{.motion = name});
  auto expected = before.motions_in_file;
  if (!has_it) expected.push_back(name);
  if (!after.motion || after.diagnostics.has_errors() || after.motions_in_file != expected) {
    diags.error(file, line + 1, "the file with motion '" + excerpt(name) + "' " + (has_it ? "replaced" : "added") +
                                    " does not read back as it should (" + after.diagnostics.first_error() +
                                    "); nothing written");
    return out;
  }
  diags.warn(file, static_cast<int>(line) + 1,
             "motion '" + name + "' " + (has_it ? "replaced" : "added") + "; the file's other " +
                 std::to_string(before.motions_in_file.size() - (has_it ? 1 : 0)) + " motions are kept as they were");
  out.text = std::move(text);
  out.losses = losses_of_rows(motion);
  return out;
}

}  // namespace

void register_play_motion2(MotionFormatRegistry& registry) {
  MotionFormatInfo info;
  info.name = "play_motion2";
  info.aliases = {"ros2", "play-motion2"};
  info.extensions = {".yaml", ".yml"};
  info.title = "ROS 2 play_motion2";
  info.holds_many = true;
  info.robots = "any ros2_control robot: joints named (a bundled robot with them, else the file's own names)";
  info.loses = "interpolation kinds other than linear (resampled into 40 ms linear steps), Bezier handles, unset "
               "joints (written as held), pose names, goal and start, stiffness; writing into an existing file (--into NAME) "
               "replaces or adds that one motion and keeps the rest as it was";
  info.holds.comment = true;  // meta description
  info.holds.resamples_kinds = true;
  registry.add(std::make_unique<SimpleCodec>(std::move(info), read_play_motion2, write_play_motion2, write_play_motion2_into));
}

}  // namespace kme::detail
