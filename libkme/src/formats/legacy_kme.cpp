// The original KME motion format: one pose per line, play%v1%...%vN%t.
//
// What the original tools accepted, and so do we (docs/formats.md):
//  - prefix play or pose (the original readers skipped whatever came before the first %),
//  - numbers with a sign (+0.064), exponents (4.19617e-05), bare integers (0, 1),
//  - CRLF, trailing NUL, trailing %, blank lines; several poses run together on one line,
//  - lines with the joint values but no time (1 s assumed, as a warning).
// A line that cannot be read is reported with its number and skipped; the rest is read.
#include <algorithm>
#include <cmath>

#include "formats_internal.hpp"
#include "kme/numbers.hpp"

namespace kme::detail {

namespace {

struct Record {
  int line;
  std::string_view text;
};

struct ParsedRecord {
  int line;
  std::vector<double> numbers;
};

constexpr int max_warnings_of_a_kind = 10;

// split a line into records: whitespace-separated, and again wherever "play%"/"pose%" starts
void split_records(const TextLine& line, std::vector<Record>& out) {
  std::string_view rest = line.text;
  while (!rest.empty()) {
    auto start = rest.find_first_not_of(" \t");
    if (start == std::string_view::npos) break;
    rest.remove_prefix(start);
    auto end = rest.find_first_of(" \t");
    auto token = rest.substr(0, end);
    rest = end == std::string_view::npos ? std::string_view() : rest.substr(end);
    // "...%1.000play%..." : records glued together without a newline
    std::size_t from = 0;
    for (std::size_t i = 1; i + 5 <= token.size(); ++i) {
      auto word = token.substr(i, 5);
      if (word == "play%" || word == "pose%") {
        out.push_back({line.number, token.substr(from, i - from)});
        from = i;
      }
    }
    out.push_back({line.number, token.substr(from)});
  }
}

}  // namespace

MotionReadResult read_legacy_kme(std::string_view text, const std::string& file, const RobotDescription* robot) {
  MotionReadResult result;
  auto& diags = result.diagnostics;
  int warnings_prefix = 0, warnings_time = 0;

  // lines into records
  std::vector<Record> records;
  for (const auto& line : split_lines(text)) {
    if (line.text.size() > max_motion_line_bytes) {
      diags.error(file, line.number, "line is " + std::to_string(line.text.size()) + " bytes long (limit " +
                                         std::to_string(max_motion_line_bytes) + "); skipped");
      continue;
    }
    auto trimmed = line.text;
    while (!trimmed.empty() && (trimmed.front() == ' ' || trimmed.front() == '\t')) trimmed.remove_prefix(1);
    if (trimmed.empty() || trimmed.front() == '#') continue;
    if (!is_text(trimmed)) {
      // binary data: nothing after it can be trusted
      diags.error(file, line.number, "binary data, not a .kme text file; the rest of the file was not read");
      break;
    }
    split_records({line.number, trimmed}, records);
  }

  // records into numbers
  std::vector<ParsedRecord> parsed;
  for (const auto& r : records) {
    std::string_view body = r.text;
    auto percent = body.find('%');
    std::string_view prefix = body.substr(0, percent);
    if (percent != std::string_view::npos && (prefix == "play" || prefix == "pose")) {
      body.remove_prefix(percent + 1);
    } else if (percent != std::string_view::npos && !prefix.empty() && !parse_double(prefix)) {
      if (warnings_prefix++ < max_warnings_of_a_kind)
        diags.warn(file, r.line, "unknown prefix '" + excerpt(prefix) + "' (expected play%); read as play%");
      body.remove_prefix(percent + 1);
    } else if (percent == std::string_view::npos && !parse_double(body)) {
      diags.error(file, r.line, "'" + excerpt(body) + "' is not a pose (expected play%v1%...%vN%time); skipped");
      continue;
    } else {
      if (warnings_prefix++ < max_warnings_of_a_kind)
        diags.warn(file, r.line, "no play% prefix; read as a pose");
    }
    if (!body.empty() && body.back() == '%') body.remove_suffix(1);  // trailing %

    ParsedRecord pr{r.line, {}};
    bool ok = true;
    int field = 0;
    while (ok) {
      auto next = body.find('%');
      auto piece = body.substr(0, next);
      ++field;
      auto value = parse_double(piece);
      if (piece.empty()) {
        diags.error(file, r.line, "field " + std::to_string(field) + " is empty (two % in a row); skipped");
        ok = false;
      } else if (!value) {
        diags.error(file, r.line, "field " + std::to_string(field) + " ('" + excerpt(piece) + "') is not a number; skipped");
        ok = false;
      } else if (!std::isfinite(*value)) {
        diags.error(file, r.line, "field " + std::to_string(field) + " is " + excerpt(piece) +
                                      ", not a finite number; skipped");
        ok = false;
      } else {
        pr.numbers.push_back(*value);
      }
      if (next == std::string_view::npos) break;
      body.remove_prefix(next + 1);
    }
    if (ok) parsed.push_back(std::move(pr));
  }

  // choose the robot by the number of values when none was given
  std::optional<RobotDescription> chosen;
  if (robot) {
    chosen = *robot;
  } else if (!parsed.empty()) {
    // values + time first, then values alone; the paper's robot (nao-rc) wins ties
    const std::size_t n = parsed.front().numbers.size();
    auto names = bundled_robot_names();
    std::stable_partition(names.begin(), names.end(), [](const std::string& name) { return name == "nao-rc"; });
    std::vector<RobotDescription> candidates;
    for (const auto& name : names)
      if (auto loaded = find_robot(name); loaded.robot) candidates.push_back(std::move(*loaded.robot));
    for (std::size_t with_time : {1u, 0u}) {
      for (const auto& candidate : candidates)
        if (!chosen && candidate.size() + with_time == n) chosen = candidate;
    }
    if (!chosen) {
      diags.error(file, parsed.front().line,
                  std::to_string(n) + " numbers per pose match no bundled robot; say which robot with --robot");
      return result;
    }
    result.robot_note = "robot " + chosen->name + " chosen for " + std::to_string(n) + " numbers per pose";
  }

  Motion motion;
  if (chosen) {
    motion.robot = chosen->name;
    motion.joints = chosen->joint_names();
  }
  const std::size_t joints = motion.joints.size();
  std::size_t wrong_count = 0;
  for (const auto& pr : parsed) {
    Pose pose;
    pose.source_line = pr.line;
    pose.name = "pose " + std::to_string(motion.poses.size() + 1);
    if (pr.numbers.size() == joints + 1) {
      pose.time = pr.numbers.back();
    } else if (pr.numbers.size() == joints) {
      pose.time = 1.0;
      if (warnings_time++ < max_warnings_of_a_kind)
        diags.warn(file, pr.line, "no transition time after the " + std::to_string(joints) + " values; 1 s assumed");
    } else {
      ++wrong_count;
      diags.error(file, pr.line, "has " + std::to_string(pr.numbers.size()) + " numbers, expected " +
                                     std::to_string(joints) + " joint values and a time for robot " +
                                     motion.robot + "; skipped");
      continue;
    }
    if (pose.time < 0) {
      diags.error(file, pr.line, "transition time " + format_double(pose.time) + " is negative; skipped");
      continue;
    }
    for (std::size_t j = 0; j < joints; ++j) pose.values.push_back(pr.numbers[j]);
    motion.poses.push_back(std::move(pose));
  }
  if (warnings_prefix > max_warnings_of_a_kind)
    diags.warn(file, 0, std::to_string(warnings_prefix - max_warnings_of_a_kind) + " more lines without play% prefix");
  if (warnings_time > max_warnings_of_a_kind)
    diags.warn(file, 0, std::to_string(warnings_time - max_warnings_of_a_kind) + " more lines without a time");
  if (wrong_count > 0 && wrong_count == parsed.size())
    diags.error(file, 0, "no line has the value count of robot " + motion.robot + " (" + std::to_string(joints) +
                             " values + time); is this file for another robot? say --robot");
  if (records.empty() && !diags.has_errors()) diags.warn(file, 0, "the file holds no poses");

  result.motion = std::move(motion);
  result.robot = std::move(chosen);
  return result;
}

WriteResult write_legacy_kme(const Motion& motion, const RobotDescription& robot) {
  WriteResult out;
  if (motion.joints != robot.joint_names()) {
    out.diagnostics.error("", 0, "the motion's joints are not those of robot '" + robot.name +
                                     "'; a .kme file has no joint names, so it must be written for its robot");
    return out;
  }
  // a .kme pose is complete: unset joints take the value reached so far (the rest pose at first)
  std::vector<double> reached = robot.rest_pose();
  for (std::size_t p = 0; p < motion.poses.size(); ++p) {
    const auto& pose = motion.poses[p];
    std::string line = "play";
    bool filled = false;
    for (std::size_t j = 0; j < robot.size(); ++j) {
      if (pose.values[j]) reached[j] = *pose.values[j];
      else filled = true;
      if (!std::isfinite(reached[j]) || !std::isfinite(pose.time)) {
        out.diagnostics.error("", 0, "pose " + std::to_string(p + 1) + " holds a value that is not a number");
        return out;
      }
      line += "%" + format_plain(reached[j]);
    }
    line += "%" + format_plain(pose.time) + "\n";
    if (filled)
      out.diagnostics.warn("", 0, "pose " + std::to_string(p + 1) +
                                      " is partial; .kme needs every joint, so unset joints hold their previous value");
    out.text += line;
  }
  return out;
}

}  // namespace kme::detail
