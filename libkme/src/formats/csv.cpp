// CSV motions: header time,<joint names...>; time in seconds since the motion's start.
#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "formats_internal.hpp"
#include "kme/numbers.hpp"

namespace kme::detail {

namespace {
// cells of one CSV line: commas separate, a cell may be "quoted" (with "" for a quote inside, as
// spreadsheets write it), blanks around a cell are dropped
std::vector<std::string> split_commas(std::string_view line) {
  std::vector<std::string> cells(1);
  bool quoted = false, was_quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') cells.back() += '"', ++i;
      else if (c == '"') quoted = false;
      else cells.back() += c;
    } else if (c == '"' && cells.back().find_first_not_of(" \t") == std::string::npos) {
      cells.back().clear();
      quoted = was_quoted = true;
    } else if (c == ',') {
      cells.emplace_back();
      was_quoted = false;
    } else if (!(was_quoted && (c == ' ' || c == '\t'))) {
      cells.back() += c;
    }
  }
  for (auto& cell : cells) {
    auto b = cell.find_first_not_of(" \t"), e = cell.find_last_not_of(" \t");
    cell = b == std::string::npos ? std::string() : cell.substr(b, e - b + 1);
  }
  return cells;
}
}  // namespace

MotionReadResult read_csv(std::string_view text, const std::string& file, const RobotDescription* robot) {
  MotionReadResult result;
  auto& diags = result.diagnostics;
  // spreadsheets start UTF-8 files with a byte order mark
  if (text.rfind("\xEF\xBB\xBF", 0) == 0) text.remove_prefix(3);
  LineCursor lines(text);

  // the header: first non-empty line
  TextLine header_line;
  bool have_header = false;
  while (!have_header && lines.next(header_line))
    have_header = header_line.text.find_first_not_of(" \t") != std::string_view::npos;
  if (!have_header) {
    diags.error(file, 0, "empty file; expected a header line time,<joint names>");
    return result;
  }
  if (header_line.text.size() > max_motion_line_bytes || !is_text(header_line.text)) {
    diags.error(file, header_line.number, "the header is not a text line time,<joint names>");
    return result;
  }
  auto header = split_commas(header_line.text);
  if (header.empty() || header[0] != "time") {
    diags.error(file, header_line.number, "the first column must be 'time' (header time,<joint names>)");
    return result;
  }
  std::vector<std::string> names;
  for (std::size_t c = 1; c < header.size(); ++c) names.emplace_back(header[c]);

  // the robot: given, or the bundled one with these joints
  std::optional<RobotDescription> chosen;
  if (robot) {
    chosen = *robot;
    result.choice = RobotChoice::given;
  } else if ((chosen = bundled_robot_with_joints(names))) {
    result.choice = RobotChoice::joint_names;
    result.robot_note = "robot " + chosen->name + " chosen by its joint names";
    if (chosen->size() != names.size())
      result.robot_note += " (the file has " + std::to_string(names.size()) + " of its " + std::to_string(chosen->size()) + " joints)";
  }
  if (!chosen)
    diags.warn(file, header_line.number, "no bundled robot has all of these joints; values kept by joint name (say --robot)");
  Motion motion;
  motion.robot = chosen ? chosen->name : "";
  motion.joints = chosen ? chosen->joint_names() : names;
  // each column's joint, by hash lookups (a header of 30,000 columns stays linear)
  std::unordered_map<std::string_view, int> joint_of_name;
  for (std::size_t j = 0; j < motion.joints.size(); ++j) joint_of_name.emplace(motion.joints[j], static_cast<int>(j));
  std::vector<int> column_to_joint;
  std::vector<bool> taken(motion.joints.size(), false);
  for (std::size_t c = 0; c < names.size(); ++c) {
    auto it = joint_of_name.find(names[c]);
    if (it == joint_of_name.end() || taken[static_cast<std::size_t>(it->second)]) {
      diags.error(file, header_line.number, "column " + std::to_string(c + 2) + " '" + excerpt(names[c]) +
                                                (it == joint_of_name.end() ? "' is not a joint of robot '" + motion.robot + "'"
                                                                           : "' appears twice"));
      return result;
    }
    taken[static_cast<std::size_t>(it->second)] = true;
    column_to_joint.push_back(it->second);
  }

  // one row per pose
  // errors beyond the first hundred are counted, not kept (a file of bad rows makes few lines)
  int errors = 0;
  auto error = [&](int line, std::string message) {
    if (++errors <= 100) diags.error(file, line, std::move(message));
  };
  double previous_time = 0;
  // a pose per remaining line, at most: the poses are allocated once, not doubled and copied
  const auto rows = static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')) + 1;
  motion.poses.reserve(std::min(rows, motion.joints.empty() ? rows : max_motion_values / motion.joints.size() + 1));
  for (TextLine line; lines.next(line);) {
    if (line.text.find_first_not_of(" \t") == std::string_view::npos) continue;
    if (line.text.size() > max_motion_line_bytes) {
      error(line.number, "line is " + std::to_string(line.text.size()) + " bytes long; skipped");
      continue;
    }
    if (!is_text(line.text)) {
      diags.error(file, line.number, "binary data, not a CSV text file; the rest of the file was not read");
      break;
    }
    auto cells = split_commas(line.text);
    if (cells.size() != header.size()) {
      error(line.number, "has " + std::to_string(cells.size()) + " cells, the header has " +
                                         std::to_string(header.size()) + "; skipped");
      continue;
    }
    auto time = parse_double(cells[0]);
    if (!time || !std::isfinite(*time) || *time < previous_time) {
      error(line.number, "time '" + excerpt(cells[0]) + "' is not a number >= the previous row's (" +
                                         format_double(previous_time) + "); skipped");
      continue;
    }
    if (too_many_values(motion.poses.size() + 1, motion.joints.size())) {
      diags.error(file, line.number, too_many_values_message(motion.joints.size()) + "; the rest of the file was not read");
      break;
    }
    Pose pose;
    pose.source_line = line.number;
    pose.name = "pose " + std::to_string(motion.poses.size() + 1);
    pose.time = *time - previous_time;
    pose.values.assign(motion.joints.size(), std::nullopt);
    bool ok = true;
    for (std::size_t c = 1; c < cells.size() && ok; ++c) {
      if (cells[c].empty()) continue;  // unset joint
      auto v = parse_double(cells[c]);
      if (!v || !std::isfinite(*v)) {
        error(line.number, "column " + std::to_string(c + 1) + " (" + names[c - 1] + "): '" +
                                           excerpt(cells[c]) + "' is not a number; skipped");
        ok = false;
      } else {
        pose.values[column_to_joint[c - 1]] = *v;
      }
    }
    if (!ok) continue;
    previous_time = *time;
    motion.poses.push_back(std::move(pose));
  }
  if (errors > 100) diags.error(file, 0, std::to_string(errors - 100) + " more rows could not be read (not shown)");
  result.motion = std::move(motion);
  result.robot = std::move(chosen);
  return result;
}

WriteResult write_csv(const Motion& motion) {
  WriteResult out;
  out.text = "time";
  for (const auto& j : motion.joints) out.text += "," + j;
  out.text += "\n";
  // about 9 bytes a value: the text grows once instead of doubling through a copy of itself
  out.text.reserve(out.text.size() + motion.poses.size() * (motion.joints.size() + 1) * 9);
  double t = 0;
  for (std::size_t p = 0; p < motion.poses.size(); ++p) {
    const auto& pose = motion.poses[p];
    t += pose.time;
    std::string row = format_double(t);
    for (std::size_t j = 0; j < pose.values.size(); ++j) {
      row += ",";
      if (!pose.values[j]) continue;
      if (!std::isfinite(*pose.values[j])) {
        out.diagnostics.error("", 0, "pose " + std::to_string(p + 1) + ": " + motion.joints[j] + " is not a number");
        return out;
      }
      row += format_double(*pose.values[j]);
    }
    out.text += row + "\n";
  }
  return out;
}

void register_csv(MotionFormatRegistry& registry) {
  MotionFormatInfo info;
  info.name = "csv";
  info.extensions = {".csv"};
  info.title = "CSV";
  info.robots = "any robot: joints named in the header";
  info.loses = "interpolation kinds and Bezier handles, pose names, the comment, goal and start, stiffness";
  info.holds.partial_poses = true;  // an empty cell
  registry.add(std::make_unique<SimpleCodec>(
      std::move(info),
      [](std::string_view bytes, const std::string& file, const RobotDescription* robot, const MotionReadOptions&) {
        return read_csv(bytes, file, robot);
      },
      [](const Motion& motion, const RobotDescription*) { return write_csv(motion); }));
}

}  // namespace kme::detail
