// Webots .motion files (read and write): the keyframe motions Webots ships for its robots
// (StandUpFromFront.motion for the NAO). What Webots' own loader takes (docs/formats.md "Webots"):
//  - line 1: #WEBOTS_MOTION,V1.0, then the joints, comma separated, as Webots names its motors
//    (the NAO's are NAOqi names, with both HipYawPitch motors and LPhalanx1..8 for the hands);
//  - then one pose a line: time,name,v1,...,vN with time in ms (1500), S:ms (1:500) or M:S:ms
//    (00:01:500), strictly increasing; each value a number (rad) or '*' (the joint is not driven);
//  - only commas and line ends separate; an empty line ends the file; extra cells are an error.
// Webots plays the segments linearly, from the first pose at its time. KME keeps the poses as
// linear transitions (the first pose's time is its transition from where the robot is) and the
// pose names; '*' is an unset joint. Writing: cumulative whole milliseconds, other kinds resampled.
#include <algorithm>
#include <cmath>
#include <regex>

#include "formats_internal.hpp"
#include "kme/numbers.hpp"

namespace kme::detail {

namespace {

constexpr std::string_view kHeader = "#WEBOTS_MOTION";
constexpr std::string_view kVersion = "V1.0";
constexpr std::size_t kWebotsLine = 4095;  // Webots reads lines with fgets(buffer, 4096)
constexpr double kResamplePeriod = 0.04;   // s: other kinds become linear steps this long (25 Hz)

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

// the cells of a line, as Webots' tokenizer splits it (commas; empty cells are skipped by strtok,
// so "a,,b" is two cells)
std::vector<std::string_view> cells_of(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t from = 0;
  while (from <= line.size()) {
    const std::size_t comma = line.find(',', from);
    const std::size_t to = comma == std::string_view::npos ? line.size() : comma;
    if (to > from) out.push_back(line.substr(from, to - from));
    if (comma == std::string_view::npos) break;
    from = comma + 1;
  }
  return out;
}

// "00:01:500", "1:500" or "1500" -> ms; nullopt if not digits and at most two colons
std::optional<long long> time_of(std::string_view text) {
  long long parts[3] = {0, 0, 0};
  int count = 0;
  std::size_t digits = 0;
  for (char c : text) {
    if (c == ':') {
      if (digits == 0 || ++count > 2) return std::nullopt;
      digits = 0;
    } else if (c >= '0' && c <= '9') {
      if (++digits > 9) return std::nullopt;
      parts[count] = parts[count] * 10 + (c - '0');
    } else {
      return std::nullopt;
    }
  }
  if (digits == 0) return std::nullopt;
  if (count == 0) return parts[0];
  if (count == 1) return parts[0] * 1000 + parts[1];
  return parts[0] * 60000 + parts[1] * 1000 + parts[2];
}

std::string time_text(long long ms) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%02lld:%02lld:%03lld", ms / 60000, (ms / 1000) % 60, ms % 1000);
  return buf;
}

// the bundled robot for the header's joints: one with all of them, else one with all but the
// Webots-only ones (hand phalanxes; RHipYawPitch, one motor with LHipYawPitch on a real Nao)
std::optional<RobotDescription> robot_for(const std::vector<std::string>& names) {
  if (auto r = bundled_robot_with_joints(names)) return r;
  static const std::regex webots_only("[LR]Phalanx[0-9]+|RHipYawPitch");
  std::vector<std::string> kept;
  for (const auto& n : names)
    if (!std::regex_match(n, webots_only)) kept.push_back(n);
  if (kept.empty() || kept.size() == names.size()) return std::nullopt;
  return bundled_robot_with_joints(kept);
}

MotionReadResult read_webots(std::string_view text, const std::string& file, const RobotDescription* robot,
                             const MotionReadOptions&) {
  MotionReadResult result;
  auto& diags = result.diagnostics;
  LineCursor lines(text);
  TextLine line;
  if (!lines.next(line) || line.text.empty()) {
    diags.error(file, 1, "empty file; a Webots motion starts with #WEBOTS_MOTION,V1.0,<joint names>");
    return result;
  }
  if (line.text.size() > max_motion_line_bytes || !is_text(line.text)) {
    diags.error(file, 1, "not a text line; is this a Webots .motion file?");
    return result;
  }
  const auto head = cells_of(line.text);
  if (head.empty() || trim(head[0]) != kHeader) {
    diags.error(file, 1, "expected #WEBOTS_MOTION first; is this a Webots .motion file?");
    return result;
  }
  if (head.size() < 2 || trim(head[1]) != kVersion) {
    diags.error(file, 1, "expected version V1.0 after #WEBOTS_MOTION (the only one Webots reads)");
    return result;
  }
  std::vector<std::string> names;
  for (std::size_t i = 2; i < head.size(); ++i) names.emplace_back(trim(head[i]));
  if (names.empty()) {
    diags.error(file, 1, "no joints after #WEBOTS_MOTION,V1.0; the header names the motors each column drives");
    return result;
  }
  // the robot: the one given, else the bundled one with these joints
  std::optional<RobotDescription> chosen;
  if (robot) {
    chosen = *robot;
    result.choice = RobotChoice::given;
  } else if ((chosen = robot_for(names))) {
    result.choice = RobotChoice::joint_names;
    result.robot_note = "joint names of its header";
  } else {
    std::string some;
    for (std::size_t i = 0; i < names.size() && i < 4; ++i) some += (i ? ", " : "") + excerpt(names[i]);
    diags.error(file, 1, "no bundled robot has the joints of this motion (" + some + (names.size() > 4 ? ", ..." : "") +
                             "); say --robot (a description with these joint names)");
    return result;
  }
  const RobotDescription& r = *chosen;
  std::vector<int> target(names.size(), -1);
  std::string dropped;
  for (std::size_t c = 0; c < names.size(); ++c) {
    target[c] = r.index_of(names[c]);
    if (target[c] < 0) dropped += (dropped.empty() ? "" : ", ") + names[c];
  }
  // both HipYawPitch motors of a Webots NAO are one on the robot when it lists only one
  const int rhyp_column = [&] {
    for (std::size_t c = 0; c < names.size(); ++c)
      if (names[c] == "RHipYawPitch" && target[c] < 0 && r.index_of("LHipYawPitch") >= 0) return static_cast<int>(c);
    return -1;
  }();

  Motion motion;
  motion.robot = r.name;
  motion.joints = r.joint_names();
  long long last_ms = -1;
  int stars = 0, first_star = 0, hyp_differs = 0;
  while (lines.next(line)) {
    if (line.text.empty()) {
      // Webots stops reading here; say so when something follows
      TextLine after;
      int more = 0, first = 0;
      while (lines.next(after))
        if (!trim(after.text).empty() && more++ == 0) first = after.number;
      if (more > 0)
        diags.warn(file, first, "an empty line (line " + std::to_string(line.number) + ") ends a Webots motion: the " +
                                    std::to_string(more) + " lines after it are not read, as Webots does not read them");
      break;
    }
    if (line.text.size() > max_motion_line_bytes || !is_text(line.text)) {
      diags.error(file, line.number, "not a text line; skipped");
      continue;
    }
    if (line.text.size() > kWebotsLine)
      diags.warn(file, line.number, "longer than the 4,095 characters Webots reads of a line; Webots misreads it");
    const auto cells = cells_of(line.text);
    if (cells.size() < 2) {
      diags.error(file, line.number, "expected time,name,values...; skipped");
      continue;
    }
    const auto ms = time_of(cells[0]);
    if (!ms) {
      diags.error(file, line.number, "'" + excerpt(cells[0]) + "' is not a time (ms, S:ms or M:S:ms, digits only); skipped");
      continue;
    }
    if (*ms <= last_ms) {
      diags.error(file, line.number, "time " + time_text(*ms) + " is not after the previous pose's " + time_text(last_ms) +
                                         " (Webots refuses a non-increasing time sequence); skipped");
      continue;
    }
    if (cells.size() - 2 != names.size()) {
      diags.error(file, line.number, std::to_string(cells.size() - 2) + " values for " + std::to_string(names.size()) +
                                         " joints in the header; skipped");
      continue;
    }
    if (too_many_values(motion.poses.size() + 1, motion.joints.size())) {
      diags.error(file, line.number, too_many_values_message(motion.joints.size()) + "; the rest of the file was not read");
      break;
    }
    Pose pose;
    pose.source_line = line.number;
    pose.name = std::string(cells[1]);
    pose.time = static_cast<double>(*ms - std::max(0LL, last_ms)) / 1000.0;
    pose.values.assign(motion.joints.size(), std::nullopt);
    bool ok = true;
    std::optional<double> rhyp;
    for (std::size_t c = 0; c < names.size() && ok; ++c) {
      const std::string_view cell = trim(cells[c + 2]);
      if (cell == "*") {
        if (stars++ == 0) first_star = line.number;
        continue;
      }
      const auto x = parse_double(cell);
      ok = x && std::isfinite(*x);
      if (!ok) {
        diags.error(file, line.number, names[c] + ": '" + excerpt(cell) + "' is not a number or '*'; pose skipped");
        break;
      }
      if (static_cast<int>(c) == rhyp_column) rhyp = *x;
      if (target[c] >= 0) pose.values[static_cast<std::size_t>(target[c])] = *x;
    }
    if (!ok) continue;
    const int lhyp = r.index_of("LHipYawPitch");
    if (rhyp && lhyp >= 0 && pose.values[static_cast<std::size_t>(lhyp)] &&
        std::abs(*rhyp - *pose.values[static_cast<std::size_t>(lhyp)]) > 1e-6 && hyp_differs++ == 0)
      diags.warn(file, line.number, "RHipYawPitch differs from LHipYawPitch; robot " + r.name +
                                        " has one motor for both, which plays LHipYawPitch's value");
    last_ms = *ms;
    motion.poses.push_back(std::move(pose));
  }
  if (motion.poses.empty() && !diags.has_errors())
    diags.error(file, 0, "no poses: after the header, one line a pose: time,name,values");
  if (stars > 0)
    diags.warn(file, first_star,
               std::to_string(stars) + " '*' cell" + (stars > 1 ? "s" : "") +
                   ": KME holds such a joint where it is and moves it over the next segment; Webots leaves it "
                   "undriven in both segments beside the '*' and then moves it at full speed");
  std::string dropped_kept = dropped;
  if (rhyp_column >= 0) {
    // RHipYawPitch is not lost: it is LHipYawPitch's motor
    std::regex rhyp_name("(, )?RHipYawPitch");
    dropped_kept = std::regex_replace(dropped, rhyp_name, "", std::regex_constants::format_first_only);
    if (dropped_kept.starts_with(", ")) dropped_kept.erase(0, 2);
  }
  if (!dropped_kept.empty() && !motion.poses.empty())
    diags.warn(file, 1, "robot " + r.name + " has no " + dropped_kept + ": those columns are not kept");
  result.motion = std::move(motion);
  result.robot = std::move(chosen);
  return result;
}

WriteResult write_webots(const Motion& given, const RobotDescription* robot) {
  WriteResult out;
  Motion motion = given;
  // Webots plays linear segments: other kinds become linear steps
  if (!make_linear_for_writing(motion, robot, kResamplePeriod, "a Webots motion", out)) return out;
  out.text = std::string(kHeader) + "," + std::string(kVersion);
  for (const auto& j : motion.joints) out.text += "," + j;
  out.text += "\n";
  std::vector<std::optional<double>> held(motion.joints.size());
  double t = 0;
  long long last_ms = -1;
  int rounded = 0, pushed = 0;
  for (std::size_t p = 0; p < motion.poses.size(); ++p) {
    const Pose& pose = motion.poses[p];
    t += pose.time;
    long long ms = std::llround(t * 1000.0);
    if (std::abs(static_cast<double>(ms) - t * 1000.0) > 1e-6) ++rounded;
    if (ms <= last_ms) {
      ms = last_ms + 1;  // Webots needs strictly increasing times
      ++pushed;
    }
    last_ms = ms;
    std::string name = pose.name.empty() ? "Pose" + std::to_string(p + 1) : pose.name;
    std::replace(name.begin(), name.end(), ',', ';');
    std::replace(name.begin(), name.end(), '\n', ' ');
    std::string row = time_text(ms) + "," + name;
    for (std::size_t j = 0; j < motion.joints.size(); ++j) {
      if (j < pose.values.size() && pose.values[j]) held[j] = pose.values[j];
      // a joint not yet set is not driven ('*'); one set before holds its value (a '*' would
      // leave it undriven in both segments beside it)
      row += "," + (held[j] ? format_double(*held[j]) : std::string("*"));
    }
    if (row.size() > kWebotsLine)
      out.diagnostics.warn("", 0, "pose " + std::to_string(p + 1) + ": its line is longer than the 4,095 characters "
                                  "Webots reads of a line");
    out.text += row + "\n";
  }
  if (rounded > 0) out.losses.push_back("exact times (" + std::to_string(rounded) + " rounded to whole milliseconds)");
  if (pushed > 0)
    out.losses.push_back("transitions of 0 ms (" + std::to_string(pushed) +
                         " written 1 ms long: Webots needs each time after the previous)");
  return out;
}

}  // namespace

void register_webots_motion(MotionFormatRegistry& registry) {
  MotionFormatInfo info;
  info.name = "webots";
  info.extensions = {".motion"};
  info.title = "Webots motion";
  info.robots = "any Webots robot whose motors a bundled robot names (the NAO's NAOqi names; hands and the second "
                "HipYawPitch are dropped)";
  info.loses = "interpolation kinds other than linear (resampled into 40 ms linear steps), Bezier handles, unset "
               "joints after their first value (written as held), the comment, goal and start, stiffness; times rounded to ms";
  info.holds.pose_names = true;
  info.holds.resamples_kinds = true;
  registry.add(std::make_unique<SimpleCodec>(std::move(info), read_webots, write_webots));
}

}  // namespace kme::detail
