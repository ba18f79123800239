// rUNSWift .pos motions (read only): the Nao V6 poses of UNSW's RoboCup code (getupFront.pos,
// getupBack.pos, kicks). What their reader takes (docs/formats.md "rUNSWift .pos"):
//  - only lines that start with '!' (a pose) or '$' (stiffness) count; every other line (the
//    column header, prose between poses) is a comment;
//  - '!': 25 angles in degrees in rUNSWift's V6 order, then the pose's duration in milliseconds
//    (the first pose's is the blend from wherever the robot is). Values are read as a C++ stream
//    reads numbers: whitespace separates them, and a number ends where it stops being one, so
//    columns written glued ("-33.23-89.950") are two numbers; a missing duration reads as 0 ms (a
//    warning), a missing angle is an error;
//  - '$': 25 stiffnesses 0..1 for the next pose only; rUNSWift sets every joint back to 1 after
//    each pose.
// KME keeps the poses (linear, as rUNSWift interpolates them) and their stiffness: in a file with
// '$' lines every pose gets its stiffness (the '$' before it, else 1), so it plays as on the robot;
// a file without any keeps the stiffness the editor or kme-server sets. What KME cannot keep is
// said: for a robot without them (nao-rc) the wrists and hands. RHipYawPitch, which rUNSWift does
// not list (one motor with LHipYawPitch), takes LHipYawPitch's value and stiffness.
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <sstream>

#include "formats_internal.hpp"
#include "kme/numbers.hpp"

namespace kme::detail {

namespace {

// rUNSWift's V6 joint order (robot/utils/bodyV6.hpp), as KME names the joints
constexpr std::array<const char*, 25> kColumns = {
    "HeadYaw",       "HeadPitch",      "LShoulderPitch", "LShoulderRoll", "LElbowYaw",     "LElbowRoll",
    "LWristYaw",     "LHipYawPitch",   "LHipRoll",       "LHipPitch",     "LKneePitch",    "LAnklePitch",
    "LAnkleRoll",    "RHipRoll",       "RHipPitch",      "RKneePitch",    "RAnklePitch",   "RAnkleRoll",
    "RShoulderPitch", "RShoulderRoll", "RElbowYaw",      "RElbowRoll",    "RWristYaw",     "LHand",
    "RHand"};

bool blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '!' || c == '$'; }
bool digit(char c) { return c >= '0' && c <= '9'; }

// the numbers of a line as a stream reads them: [+-]digits[.digits][(e|E)[+-]digits], each ending
// where it stops being a number; `bad` is set to the first text that is not one (then it stops)
std::vector<std::string_view> fields_of(std::string_view line, std::string_view* bad) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (true) {
    while (i < line.size() && blank(line[i])) ++i;
    if (i >= line.size()) break;
    const std::size_t from = i;
    if (line[i] == '+' || line[i] == '-') ++i;
    std::size_t digits = 0;
    while (i < line.size() && digit(line[i])) ++i, ++digits;
    if (i < line.size() && line[i] == '.') {
      ++i;
      while (i < line.size() && digit(line[i])) ++i, ++digits;
    }
    if (digits == 0) {
      std::size_t to = from;
      while (to < line.size() && !blank(line[to])) ++to;
      *bad = line.substr(from, to - from);
      break;
    }
    if (i < line.size() && (line[i] == 'e' || line[i] == 'E')) {
      std::size_t j = i + 1;
      if (j < line.size() && (line[j] == '+' || line[j] == '-')) ++j;
      if (j < line.size() && digit(line[j])) {
        while (j < line.size() && digit(line[j])) ++j;
        i = j;
      }
    }
    out.push_back(line.substr(from, i - from));
  }
  return out;
}

}  // namespace

MotionReadResult read_runswift_pos(std::string_view text, const std::string& file, const RobotDescription* robot) {
  MotionReadResult result;
  auto& diags = result.diagnostics;
  // the robot: the one given, else the Nao V6 rUNSWift writes for
  std::optional<RobotDescription> chosen = given_or_bundled(result, file, robot, "nao-v6", RobotChoice::named_by_file,
                                                            "a rUNSWift .pos file is for the Nao V6");
  if (!chosen) return result;
  const RobotDescription& r = *chosen;
  // where each column goes (-1: the robot has no such joint)
  std::array<int, kColumns.size()> target{};
  std::string dropped;
  for (std::size_t c = 0; c < kColumns.size(); ++c) {
    target[c] = r.index_of(kColumns[c]);
    if (target[c] < 0) dropped += (dropped.empty() ? "" : ", ") + std::string(kColumns[c]);
  }
  const int rhyp = r.index_of("RHipYawPitch"), lhyp = r.index_of("LHipYawPitch");

  Motion motion;
  motion.robot = r.name;
  motion.joints = r.joint_names();
  LineCursor lines(text);
  TextLine line;
  int stiffness_lines = 0, clamped_stiffness = 0;
  std::optional<std::array<double, kColumns.size()>> pending;  // the '$' line for the next pose
  while (lines.next(line)) {
    const std::string_view t = line.text;
    if (t.empty() || (t[0] != '!' && t[0] != '$')) continue;  // a comment
    if (t.size() > max_motion_line_bytes || !is_text(t)) {
      diags.error(file, line.number, "not a text line; skipped");
      continue;
    }
    std::string_view bad;
    auto fields = fields_of(t, &bad);
    if (t[0] == '$') {
      ++stiffness_lines;
      std::array<double, kColumns.size()> s{};
      std::size_t i = 0;
      for (; i < kColumns.size() && i < fields.size(); ++i) {
        const auto x = parse_double(fields[i]);
        if (!x || !std::isfinite(*x)) break;
        if (*x < 0 || *x > 1) ++clamped_stiffness;
        s[i] = std::clamp(*x, 0.0, 1.0);
      }
      if (i < kColumns.size()) {
        diags.error(file, line.number,
                    "a stiffness line ('$') has " + std::to_string(i) + " stiffnesses" +
                        (i < fields.size() ? " before '" + excerpt(fields[i]) + "', which is not one"
                                           : bad.empty() ? std::string() : " before '" + excerpt(bad) + "', which is not a number") +
                        "; expected 25 from 0 to 1; skipped (the next pose plays at 1)");
        continue;
      }
      pending = s;
      continue;
    }
    if (fields.size() < kColumns.size()) {
      diags.error(file, line.number,
                  "a pose ('!') has " + std::to_string(fields.size()) + " angles" +
                      (bad.empty() ? std::string() : " before '" + excerpt(bad) + "', which is not a number") +
                      "; expected 25 in degrees, then a duration in ms; skipped");
      continue;
    }
    if (fields.size() > kColumns.size() + 1)
      diags.warn(file, line.number, "a pose ('!') has " + std::to_string(fields.size()) + " numbers; those after the 25 "
                                    "angles and the duration are ignored, as rUNSWift ignores them");
    if (fields.size() == kColumns.size())
      diags.warn(file, line.number, "a pose ('!') has no duration: 0 ms, as rUNSWift reads it");
    std::array<double, kColumns.size() + 1> v{};
    bool ok = true;
    for (std::size_t i = 0; i < kColumns.size() + 1 && i < fields.size() && ok; ++i) {
      const auto x = parse_double(fields[i]);
      ok = x && std::isfinite(*x);
      if (!ok)
        diags.error(file, line.number,
                    std::string(i < kColumns.size() ? kColumns[i] : "the duration") + " is out of range: '" +
                        excerpt(fields[i]) + "'; pose skipped");
      else v[i] = *x;
    }
    if (!ok) continue;
    v.back() = std::trunc(v.back());  // read as a whole number of ms
    if (v.back() < 0) {
      diags.error(file, line.number, "a negative duration (" + format_double(v.back()) + " ms); pose skipped");
      continue;
    }
    if (too_many_values(motion.poses.size() + 1, motion.joints.size())) {
      diags.error(file, line.number, too_many_values_message(motion.joints.size()) + "; the rest of the file was not read");
      break;
    }
    Pose pose;
    pose.source_line = line.number;
    pose.name = "pose " + std::to_string(motion.poses.size() + 1);
    pose.time = v.back() / 1000.0;
    pose.values.assign(motion.joints.size(), std::nullopt);
    // degrees to radians for every column, the hands too, as rUNSWift's reader does
    for (std::size_t c = 0; c < kColumns.size(); ++c)
      if (target[c] >= 0) pose.values[static_cast<std::size_t>(target[c])] = v[c] * std::numbers::pi / 180.0;
    if (rhyp >= 0 && lhyp >= 0) pose.values[static_cast<std::size_t>(rhyp)] = pose.values[static_cast<std::size_t>(lhyp)];
    // its stiffness, rUNSWift's default (1) where no '$' line came before it
    pose.stiffness.assign(motion.joints.size(), std::nullopt);
    for (std::size_t c = 0; c < kColumns.size(); ++c)
      if (target[c] >= 0) pose.stiffness[static_cast<std::size_t>(target[c])] = pending ? (*pending)[c] : 1.0;
    if (rhyp >= 0 && lhyp >= 0) pose.stiffness[static_cast<std::size_t>(rhyp)] = pose.stiffness[static_cast<std::size_t>(lhyp)];
    pending.reset();
    motion.poses.push_back(std::move(pose));
  }
  // a file without '$' lines says nothing of stiffness: KME keeps the one set when it plays
  if (stiffness_lines == 0)
    for (Pose& pose : motion.poses) pose.stiffness.clear();
  if (motion.poses.empty() && !diags.has_errors())
    diags.error(file, 0, "no poses: a rUNSWift .pos file has lines starting with '!' (25 angles in degrees, a duration in ms)");
  // what KME cannot keep, once each
  if (clamped_stiffness > 0)
    diags.warn(file, 0, std::to_string(clamped_stiffness) + " stiffness value" + (clamped_stiffness > 1 ? "s" : "") +
                            " outside 0..1, taken as the nearest of 0 and 1");
  if (pending) diags.warn(file, 0, "the last stiffness line ('$') has no pose after it; not kept");
  if (!dropped.empty() && !motion.poses.empty())
    diags.warn(file, 0, "robot " + r.name + " has no " + dropped + ": those columns are not kept");
  result.motion = std::move(motion);
  result.robot = std::move(chosen);
  return result;
}

namespace {

// the motion as rUNSWift reads it: every pose a '!' line of the 25 V6 columns in degrees (a joint
// the motion does not set holds its value; before any value, the robot's rest pose), then its
// duration in whole ms; other kinds resampled into linear steps. A motion that sets stiffness gets
// a '$' line before every pose it plays at other than full stiffness (rUNSWift's default, which it
// goes back to after each pose): the stiffness set last for each joint, 1 where none was
WriteResult write_runswift_pos(const Motion& given, const RobotDescription* robot) {
  WriteResult out;
  if (!robot || given.joints != robot->joint_names()) {
    out.diagnostics.error("", 0, "writing a .pos file needs the motion's robot (a Nao: say --robot)");
    return out;
  }
  std::array<int, kColumns.size()> column{};
  std::string missing;
  for (std::size_t c = 0; c < kColumns.size(); ++c) {
    column[c] = robot->index_of(kColumns[c]);
    if (column[c] < 0) missing += (missing.empty() ? "" : ", ") + std::string(kColumns[c]);
  }
  if (column[0] < 0 && column[2] < 0) {  // neither HeadYaw nor LShoulderPitch
    out.diagnostics.error("", 0, "robot " + robot->name + " is not a Nao: a .pos file holds the Nao V6's 25 joints");
    return out;
  }
  Motion motion = given;
  if (!make_linear_for_writing(motion, robot, 0.05, "a .pos file", out)) return out;
  std::vector<double> held = robot->rest_pose();
  out.text = "  HY    HP    LSP   LSR   LEY   LER   LWY   LHYP  LHR   LHP   LKP   LAP   LAR   RHR   RHP   RKP   RAP   "
             "RAR   RSP   RSR   REY   RER   RWY   LH    RH    DUR\n";
  int rounded = 0, never_set = 0;
  const bool stiffness = motion.has_stiffness();
  std::vector<std::optional<double>> stiff(held.size());
  for (const Pose& pose : motion.poses) {
    for (std::size_t j = 0; j < held.size() && j < pose.values.size(); ++j)
      if (pose.values[j]) held[j] = *pose.values[j];
    for (std::size_t j = 0; j < stiff.size() && j < pose.stiffness.size(); ++j)
      if (pose.stiffness[j]) stiff[j] = *pose.stiffness[j];
    if (stiffness) {
      std::string line = "$";
      bool full = true, unset = false;
      for (std::size_t c = 0; c < kColumns.size(); ++c) {
        const auto v = column[c] >= 0 ? stiff[static_cast<std::size_t>(column[c])] : std::optional<double>();
        full = full && (!v || *v == 1.0);
        unset = unset || (column[c] >= 0 && !v);
        line += " " + format_double(v ? *v : 1.0);
      }
      if (!full) {
        out.text += line + "\n";
        never_set += unset ? 1 : 0;
      }
    }
    std::string line = "!";
    for (std::size_t c = 0; c < kColumns.size(); ++c)
      line += " " + format_fixed(column[c] >= 0 ? held[static_cast<std::size_t>(column[c])] * 180.0 / std::numbers::pi : 0.0, 3);
    const double ms = std::round(pose.time * 1000.0);
    if (std::abs(ms - pose.time * 1000.0) > 1e-6) ++rounded;
    out.text += line + " " + format_double(ms) + "\n";
  }
  if (!missing.empty()) out.losses.push_back("nothing for " + missing + " (robot " + robot->name + " has no such joints; written as 0)");
  if (rounded > 0) out.losses.push_back("exact times (" + std::to_string(rounded) + " rounded to whole milliseconds)");
  if (never_set > 0)
    out.losses.push_back("the stiffness kme-server holds for joints no pose sets, in " + std::to_string(never_set) +
                         (never_set == 1 ? " pose" : " poses") + " (a stiffness line gives them 1, rUNSWift's default)");
  return out;
}

}  // namespace

void register_runswift_pos(MotionFormatRegistry& registry) {
  MotionFormatInfo info;
  info.name = "pos";
  info.aliases = {"runswift"};
  info.extensions = {".pos"};
  info.title = "rUNSWift pos";
  info.robots = "Nao V6 (nao-v6; nao-rc reads it too)";
  info.loses = "writing: interpolation kinds other than linear (resampled into 50 ms steps), Bezier handles, unset "
               "joints (written as held), pose names, the comment, goal and start";
  info.holds.resamples_kinds = true;
  info.holds.stiffness = true;
  registry.add(std::make_unique<SimpleCodec>(
      std::move(info),
      [](std::string_view bytes, const std::string& file, const RobotDescription* robot, const MotionReadOptions&) {
        return read_runswift_pos(bytes, file, robot);
      },
      write_runswift_pos));
}

}  // namespace kme::detail
