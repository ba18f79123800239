// KME's native motion format (.kmotion): JSON, one pose per line, versioned.
#include <algorithm>
#include <cmath>
#include <set>

#include <nlohmann/json.hpp>

#include "formats_internal.hpp"
#include "kme/numbers.hpp"

namespace kme::detail {

namespace {
// version 2 adds interpolation kinds besides linear and Bezier handles, version 3 a pose's
// stiffness; a file is written in the lowest version that holds it (one with neither is version 1,
// which the first KME reads too)
constexpr int native_version = 3;
constexpr const char* native_format_name = "kme-motion";
using json = nlohmann::json;

// (every reader gives UTF-8 names; a byte that is not becomes U+FFFD rather than an exception)
std::string quoted(const std::string& s) { return json(s).dump(-1, ' ', false, json::error_handler_t::replace); }
}  // namespace

namespace {
MotionReadResult read_native_document(std::string_view text, const std::string& file, const RobotDescription* robot);
// a string member, or "" when absent or not a string
std::string string_member(const json& object, const char* key) {
  auto it = object.find(key);
  return it != object.end() && it->is_string() ? it->get<std::string>() : std::string();
}
}  // namespace

MotionReadResult read_native(std::string_view text, const std::string& file, const RobotDescription* robot) {
  // nlohmann reports wrong types and out-of-range numbers by throwing: never let that escape
  try {
    return read_native_document(text, file, robot);
  } catch (const json::exception& e) {
    MotionReadResult result;
    std::string what = e.what();
    auto bracket = what.find("] ");
    result.diagnostics.error(file, 0, "not a valid .kmotion file: " + (bracket == std::string::npos ? what : what.substr(bracket + 2)));
    return result;
  }
}

namespace {
MotionReadResult read_native_document(std::string_view text, const std::string& file, const RobotDescription* robot) {
  MotionReadResult result;
  auto& diags = result.diagnostics;
  json doc;
  try {
    doc = json::parse(text.begin(), text.end());
  } catch (const json::parse_error& e) {
    // nlohmann says "parse error at line L, column C: ..."; keep that part
    std::string what = e.what();
    auto at = what.find("parse error");
    diags.error(file, 0, "not a valid .kmotion (JSON) file: " + (at == std::string::npos ? what : what.substr(at)));
    return result;
  }
  auto fail = [&](const std::string& where, const std::string& message) {
    diags.error(file, 0, where + ": " + message);
    return result;
  };
  if (!doc.is_object()) return fail("top level", "expected a JSON object");
  if (string_member(doc, "format") != native_format_name)
    return fail("\"format\"", "expected \"kme-motion\"; is this a KME motion file?");
  if (!doc.contains("version") || !doc["version"].is_number_integer())
    return fail("\"version\"", "missing or not a whole number");
  const auto version = doc["version"].get<long long>();
  if (version < 1) return fail("\"version\"", "must be 1 or more");
  if (version > native_version)
    return fail("\"version\"", "file version " + std::to_string(version) + " is newer than this KME reads (" +
                                   std::to_string(native_version) + "); update KME");
  static const std::set<std::string> known = {"format", "version", "robot", "joints", "poses", "comment", "goal", "start"};
  for (const auto& [key, value] : doc.items())
    if (!known.count(key)) diags.warn(file, 0, "unknown key \"" + key + "\" ignored");

  // joints named by the file
  if (!doc.contains("joints") || !doc["joints"].is_array()) return fail("\"joints\"", "missing or not a list of names");
  std::vector<std::string> file_joints;
  for (const auto& j : doc["joints"]) {
    if (!j.is_string()) return fail("\"joints\"", "every joint name must be a string");
    file_joints.push_back(j.get<std::string>());
  }
  std::string robot_name = doc.contains("robot") && doc["robot"].is_string() ? doc["robot"].get<std::string>() : "";

  // the robot: the one given, else the one the file names, else the values stay in the file's order
  std::optional<RobotDescription> chosen;
  if (robot) {
    chosen = *robot;
    result.choice = RobotChoice::given;
  } else if (!robot_name.empty()) {
    auto found = find_robot(robot_name);
    if (found.robot) chosen = std::move(found.robot), result.choice = RobotChoice::named_by_file;
    else diags.warn(file, 0, "robot '" + robot_name + "' is not a bundled robot; values kept in the file's joint order");
  } else if ((chosen = bundled_robot_with_joints(file_joints))) {
    // no robot named: the bundled one with these joints, as for CSV
    result.robot_note = "robot " + chosen->name + " chosen by its joint names";
    result.choice = RobotChoice::joint_names;
  }
  Motion motion;
  motion.robot = chosen ? chosen->name : robot_name;
  motion.joints = chosen ? chosen->joint_names() : file_joints;
  if (doc.contains("comment") && doc["comment"].is_string()) motion.comment = doc["comment"].get<std::string>();
  // what it is for and how it starts (kme check --sim --goal / --start)
  const auto said = [&](const char* key, bool (*valid)(std::string_view), const char* allowed, std::string* out) {
    if (!doc.contains(key)) return;
    const std::string value = doc[key].is_string() ? doc[key].get<std::string>() : std::string();
    if (valid(value)) *out = value;
    else diags.warn(file, 0, std::string("\"") + key + "\": " + (doc[key].is_string() ? "'" + excerpt(value) + "'" : std::string("not a string")) +
                                 " is not one of " + allowed + "; ignored");
  };
  said("goal", is_motion_goal, "stand-up, stay-up, end-pose", &motion.goal);
  said("start", is_motion_start, "standing, face-up, face-down, side-left, side-right (optionally :rest or @N)", &motion.start);

  // where each file column goes
  std::vector<int> column_to_joint(file_joints.size(), -1);
  for (std::size_t c = 0; c < file_joints.size(); ++c) {
    for (std::size_t k = 0; k < c; ++k)
      if (file_joints[k] == file_joints[c]) return fail("\"joints\"", "joint '" + file_joints[c] + "' listed twice");
    auto it = std::find(motion.joints.begin(), motion.joints.end(), file_joints[c]);
    if (it == motion.joints.end())
      return fail("\"joints\"", "joint '" + file_joints[c] + "' is not a joint of robot '" + motion.robot + "'");
    column_to_joint[c] = static_cast<int>(it - motion.joints.begin());
  }
  if (chosen && file_joints.size() < motion.joints.size())
    diags.warn(file, 0, std::to_string(motion.joints.size() - file_joints.size()) +
                            " joints of the robot are not in the file; they are left unset");

  if (!doc.contains("poses") || !doc["poses"].is_array()) return fail("\"poses\"", "missing or not a list");
  const auto& poses = doc["poses"];
  for (std::size_t p = 0; p < poses.size(); ++p) {
    const auto& jp = poses[p];
    const std::string where = "poses[" + std::to_string(p) + "]";
    if (!jp.is_object()) return fail(where, "expected an object");
    Pose pose;
    pose.name = jp.contains("name") && jp["name"].is_string() ? jp["name"].get<std::string>() : "";
    if (!jp.contains("time") || !jp["time"].is_number()) return fail(where, "\"time\" missing or not a number");
    pose.time = jp["time"].get<double>();
    if (!std::isfinite(pose.time) || pose.time < 0) return fail(where, "\"time\" must be >= 0");
    if (jp.contains("interpolation") && !jp["interpolation"].is_string())
      return fail(where, "\"interpolation\" must be a name such as \"linear\"");
    auto interp = jp.contains("interpolation") ? jp["interpolation"].get<std::string>() : std::string("linear");
    if (auto kind = parse_interpolation(interp)) pose.interpolation = *kind;
    else return fail(where, "interpolation '" + interp + "' unknown (this KME knows: " + interpolation_names() + ")");
    if (!jp.contains("values") || !jp["values"].is_array()) return fail(where, "\"values\" missing or not a list");
    const auto& values = jp["values"];
    if (values.size() != file_joints.size())
      return fail(where, "has " + std::to_string(values.size()) + " values for " + std::to_string(file_joints.size()) +
                             " joints");
    pose.values.assign(motion.joints.size(), std::nullopt);
    for (std::size_t c = 0; c < values.size(); ++c) {
      if (values[c].is_null()) continue;  // unset joint
      if (!values[c].is_number())
        return fail(where, "value for '" + file_joints[c] + "' is not a number or null");
      pose.values[column_to_joint[c]] = values[c].get<double>();
    }
    // Bezier handles, one [in dt, in dvalue, out dt, out dvalue] or null per joint
    if (jp.contains("handles")) {
      const auto& handles = jp["handles"];
      if (!handles.is_array() || handles.size() != file_joints.size())
        return fail(where, "\"handles\" must be a list with one entry per joint (" + std::to_string(file_joints.size()) +
                               "): [in dt, in dvalue, out dt, out dvalue] or null");
      for (std::size_t c = 0; c < handles.size(); ++c) {
        const auto& h = handles[c];
        if (h.is_null()) continue;
        const std::string what = "handles for '" + file_joints[c] + "'";
        if (!h.is_array() || h.size() != 4) return fail(where, what + " must be [in dt, in dvalue, out dt, out dvalue]");
        double v[4];
        for (std::size_t i = 0; i < 4; ++i) {
          if (!h[i].is_number() || !std::isfinite(h[i].get<double>())) return fail(where, what + " must be four numbers");
          v[i] = h[i].get<double>();
        }
        if (v[0] > 0) return fail(where, what + ": the in handle's dt must be <= 0 (it points back in time)");
        if (v[2] < 0) return fail(where, what + ": the out handle's dt must be >= 0");
        pose.handles.resize(motion.joints.size());
        pose.handles[column_to_joint[c]] = JointHandles{{v[0], v[1]}, {v[2], v[3]}};
      }
    }
    // stiffness from this transition on, one 0..1 or null (unchanged) per joint
    if (jp.contains("stiffness")) {
      const auto& stiffness = jp["stiffness"];
      if (!stiffness.is_array() || stiffness.size() != file_joints.size())
        return fail(where, "\"stiffness\" must be a list with one entry per joint (" + std::to_string(file_joints.size()) +
                               "): a number 0..1 or null");
      for (std::size_t c = 0; c < stiffness.size(); ++c) {
        if (stiffness[c].is_null()) continue;
        if (!stiffness[c].is_number() || !(stiffness[c].get<double>() >= 0 && stiffness[c].get<double>() <= 1))
          return fail(where, "stiffness of '" + file_joints[c] + "' must be a number 0..1 or null");
        pose.stiffness.resize(motion.joints.size());
        pose.stiffness[column_to_joint[c]] = stiffness[c].get<double>();
      }
    }
    motion.poses.push_back(std::move(pose));
  }
  result.motion = std::move(motion);
  result.robot = std::move(chosen);
  return result;
}

}  // namespace

WriteResult write_native(const Motion& motion) {
  WriteResult out;
  std::string& t = out.text;
  t += "{\n";
  t += "  \"format\": \"kme-motion\",\n";
  const int version = motion.has_stiffness() ? 3 : motion.all_linear() ? 1 : 2;
  t += "  \"version\": " + std::to_string(version) + ",\n";
  t += "  \"robot\": " + quoted(motion.robot) + ",\n";
  if (!motion.comment.empty()) t += "  \"comment\": " + quoted(motion.comment) + ",\n";
  if (!motion.goal.empty()) t += "  \"goal\": " + quoted(motion.goal) + ",\n";
  if (!motion.start.empty()) t += "  \"start\": " + quoted(motion.start) + ",\n";
  t += "  \"joints\": [";
  for (std::size_t j = 0; j < motion.joints.size(); ++j) t += (j ? ", " : "") + quoted(motion.joints[j]);
  t += "],\n";
  t += "  \"poses\": [";
  for (std::size_t p = 0; p < motion.poses.size(); ++p) {
    const auto& pose = motion.poses[p];
    if (!std::isfinite(pose.time)) {
      out.diagnostics.error("", 0, "pose " + std::to_string(p + 1) + " has a time that is not a number");
      return out;
    }
    // one pose per line, so that a change to a pose is a one-line diff
    t += p ? ",\n" : "\n";
    t += "    {\"name\": " + quoted(pose.name) + ", \"time\": " + format_double(pose.time) +
         ", \"interpolation\": \"" + std::string(to_string(pose.interpolation)) + "\", \"values\": [";
    for (std::size_t j = 0; j < pose.values.size(); ++j) {
      if (j) t += ", ";
      if (!pose.values[j]) {
        t += "null";
      } else if (!std::isfinite(*pose.values[j])) {
        out.diagnostics.error("", 0, "pose " + std::to_string(p + 1) + ": " + motion.joints[j] + " is not a number");
        return out;
      } else {
        t += format_double(*pose.values[j]);
      }
    }
    t += "]";
    if (pose.has_handles()) {
      t += ", \"handles\": [";
      for (std::size_t j = 0; j < motion.joints.size(); ++j) {
        if (j) t += ", ";
        const auto* h = j < pose.handles.size() && pose.handles[j] ? &*pose.handles[j] : nullptr;
        if (!h) {
          t += "null";
          continue;
        }
        for (double v : {h->in.dt, h->in.dvalue, h->out.dt, h->out.dvalue})
          if (!std::isfinite(v)) {
            out.diagnostics.error("", 0, "pose " + std::to_string(p + 1) + ": a handle of " + motion.joints[j] + " is not a number");
            return out;
          }
        t += "[" + format_double(h->in.dt) + ", " + format_double(h->in.dvalue) + ", " + format_double(h->out.dt) + ", " +
             format_double(h->out.dvalue) + "]";
      }
      t += "]";
    }
    if (pose.has_stiffness()) {
      t += ", \"stiffness\": [";
      for (std::size_t j = 0; j < motion.joints.size(); ++j) {
        if (j) t += ", ";
        const auto s = j < pose.stiffness.size() ? pose.stiffness[j] : std::nullopt;
        if (s && !(*s >= 0 && *s <= 1)) {
          out.diagnostics.error("", 0, "pose " + std::to_string(p + 1) + ": the stiffness of " + motion.joints[j] + " is not 0..1");
          return out;
        }
        t += s ? format_double(*s) : std::string("null");
      }
      t += "]";
    }
    t += "}";
  }
  t += motion.poses.empty() ? "]\n}\n" : "\n  ]\n}\n";
  return out;
}

void register_native(MotionFormatRegistry& registry) {
  MotionFormatInfo info;
  info.name = "kmotion";
  info.aliases = {"native"};
  info.extensions = {".kmotion"};
  info.title = "KME native";
  info.names_robot = true;
  info.robots = "any robot: it names the robot and its joints";
  info.holds = {true, true, true, true, true, true, {all_interpolations, all_interpolations + std::size(all_interpolations)}};
  registry.add(std::make_unique<SimpleCodec>(
      std::move(info),
      [](std::string_view bytes, const std::string& file, const RobotDescription* robot, const MotionReadOptions&) {
        return read_native(bytes, file, robot);
      },
      [](const Motion& motion, const RobotDescription*) { return write_native(motion); }));
}

}  // namespace kme::detail
