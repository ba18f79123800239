// FC Portugal slot behaviors (read only): the keyframe motions of FCPCodebase, the most forked base
// team of the RoboCup 3D simulation league, for the SimSpark NAO:
//   <behavior description="..." auto_head="0|1">
//     <slot delta="0.25"> <!-- a name --> <move id="6" angle="40"/> ... </slot> ...
// What FCPCodebase's Slot_Engine does with one (docs/formats.md "FC Portugal slot behaviors"):
//  - each slot moves the joints it lists linearly, over `delta` seconds, from the targets of the
//    slot before (the first from where the robot is); a joint a slot does not list is not moved;
//  - `id` is FCPCodebase's joint index (0 head yaw ... 21 right elbow roll, 22/23 the toes of its
//    robot type 4) and `angle` degrees in FCPCodebase's symmetric convention (it negates five
//    SimSpark joints so that one value means the same on both sides).
// KME reads each slot as one linear pose of that time, onto a Nao (NAOqi joint names), turning each
// angle into the Nao's sign convention (kJoints: derived from SimSpark's ranges and FCPCodebase's
// own poses; docs/formats.md says how).
#include <array>
#include <cmath>
#include <numbers>

#include <pugixml.hpp>

#include "formats_internal.hpp"
#include "kme/numbers.hpp"
#include "kme/robot.hpp"

namespace kme::detail {

namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

// FCPCodebase's joint indices (world/Robot.py MAP_PERCEPTOR_TO_INDEX): the SimSpark perceptor, the
// Nao joint that moves alike, and the sign from FCPCodebase's convention to the Nao's
struct SlotJoint {
  const char* perceptor;
  const char* nao;  // nullptr: the Nao has no such joint (the toes)
  double sign;
};
constexpr std::array<SlotJoint, 24> kJoints = {{
    {"hj1", "HeadYaw", 1},          {"hj2", "HeadPitch", -1},         // 0, 1
    {"llj1", "LHipYawPitch", 1},    {"rlj1", "RHipYawPitch", 1},      // 2, 3
    {"llj2", "LHipRoll", 1},        {"rlj2", "RHipRoll", -1},         // 4, 5
    {"llj3", "LHipPitch", -1},      {"rlj3", "RHipPitch", -1},        // 6, 7
    {"llj4", "LKneePitch", -1},     {"rlj4", "RKneePitch", -1},       // 8, 9
    {"llj5", "LAnklePitch", -1},    {"rlj5", "RAnklePitch", -1},      // 10, 11
    {"llj6", "LAnkleRoll", -1},     {"rlj6", "RAnkleRoll", 1},        // 12, 13
    {"laj1", "LShoulderPitch", -1}, {"raj1", "RShoulderPitch", -1},   // 14, 15
    {"laj2", "LShoulderRoll", 1},   {"raj2", "RShoulderRoll", -1},    // 16, 17
    {"laj3", "LElbowYaw", -1},      {"raj3", "RElbowYaw", 1},         // 18, 19
    {"laj4", "LElbowRoll", -1},     {"raj4", "RElbowRoll", 1},        // 20, 21
    {"llj7", nullptr, 1},           {"rlj7", nullptr, 1},             // 22, 23: robot type 4's toes
}};

std::string_view trimmed(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

// FCPCodebase reads an id with Python's int(): digits, a sign and spaces around
bool python_int_spelling(std::string_view text) {
  text = trimmed(text);
  if (!text.empty() && (text.front() == '+' || text.front() == '-')) text.remove_prefix(1);
  if (text.empty()) return false;
  for (char c : text)
    if (c < '0' || c > '9') return false;
  return true;
}

// what is left out or differs from FCPCodebase, said once each with the first line
struct Tally {
  int count = 0, line = 0;
  void add(int at) {
    if (count++ == 0) line = at;
  }
};

class SlotReader {
 public:
  SlotReader(std::string_view text, const std::string& file, MotionReadResult& result)
      : lines_(text), file_(file), result_(result), diags_(result.diagnostics) {}

  void read(pugi::xml_node root, const RobotDescription& robot);

 private:
  int line_of(pugi::xml_node node) const { return lines_.line_at(node.offset_debug()); }
  bool read_move(pugi::xml_node move, const RobotDescription& robot, Pose& pose, std::vector<bool>& set_here);
  void say_tallies(const RobotDescription& robot);

  LineIndex lines_;
  const std::string& file_;
  MotionReadResult& result_;
  Diagnostics& diags_;
  Tally toes_, absent_, not_move_, id_spelling_, repeated_, hip_yaw_differs_;
  std::string absent_joints_;
};

void SlotReader::read(pugi::xml_node root, const RobotDescription& robot) {
  Motion motion;
  motion.robot = robot.name;
  motion.joints = robot.joint_names();
  motion.comment = root.attribute("description").value();
  // FCPCodebase reads auto_head without a default: a file without it does not load there
  const auto auto_head = root.attribute("auto_head");
  if (!auto_head)
    diags_.warn(file_, line_of(root), "<behavior> has no auto_head attribute; FCPCodebase refuses such a file "
                                      "(KeyError), KME reads it as auto_head=\"0\"");
  else if (std::string_view(auto_head.value()) == "1")
    diags_.warn(file_, line_of(root), "auto_head=\"1\": FCPCodebase turns the head itself during this behaviour "
                                      "(towards the ball); KME plays the head as the slots say");
  for (auto slot : root.children()) {
    if (slot.type() != pugi::node_element) continue;
    const int line = line_of(slot);
    if (std::string_view(slot.name()) != "slot") {
      diags_.error(file_, line, "<" + excerpt(slot.name()) + "> in a <behavior>: only <slot> elements are read "
                                "(FCPCodebase refuses the file); skipped");
      continue;
    }
    const auto delta_text = slot.attribute("delta");
    const auto delta = delta_text ? parse_double(delta_text.value()) : std::nullopt;
    if (!delta || !std::isfinite(*delta) || *delta <= 0) {
      diags_.error(file_, line, delta_text ? "delta '" + excerpt(delta_text.value()) +
                                                 "' is not a time in seconds above 0; slot skipped"
                                           : std::string("<slot> without delta (its time in seconds); slot skipped"));
      continue;
    }
    if (too_many_values(motion.poses.size() + 1, motion.joints.size())) {
      diags_.error(file_, line, too_many_values_message(motion.joints.size()) + "; the rest of the file was not read");
      break;
    }
    Pose pose;
    pose.source_line = line;
    pose.time = *delta;
    pose.interpolation = Interpolation::linear;
    pose.values.assign(motion.joints.size(), std::nullopt);
    // a comment first in the slot names it (<slot delta="1.0"> <!-- GO DOWN -->)
    for (auto child : slot.children()) {
      if (child.type() == pugi::node_comment) pose.name = std::string(trimmed(child.value()));
      if (child.type() == pugi::node_comment || child.type() == pugi::node_element) break;
    }
    std::vector<bool> set_here(motion.joints.size(), false);
    for (auto move : slot.children())
      if (move.type() == pugi::node_element) read_move(move, robot, pose, set_here);
    motion.poses.push_back(std::move(pose));
  }
  if (motion.poses.empty() && !diags_.has_errors())
    diags_.error(file_, line_of(root), "no slots: a behavior is <slot delta=\"s\"><move id=\"j\" angle=\"deg\"/>...</slot>...");
  say_tallies(robot);
  result_.motion = std::move(motion);
}

// one <move id= angle=/> into the pose; false (said) when it is not read
bool SlotReader::read_move(pugi::xml_node move, const RobotDescription& robot, Pose& pose, std::vector<bool>& set_here) {
  const int line = line_of(move);
  // FCPCodebase reads any element of a slot as a move
  if (std::string_view(move.name()) != "move") not_move_.add(line);
  const auto id_text = move.attribute("id");
  const auto angle_text = move.attribute("angle");
  const auto id = id_text ? parse_integer(id_text.value(), 0, static_cast<long long>(kJoints.size()) - 1) : std::nullopt;
  if (!id) {
    diags_.error(file_, line, id_text ? "id '" + excerpt(id_text.value()) + "' is not a joint index 0..23; move skipped"
                                      : std::string("<move> without id (FCPCodebase's joint index 0..23); skipped"));
    return false;
  }
  if (!python_int_spelling(id_text.value())) id_spelling_.add(line);
  const auto angle = angle_text ? parse_double(angle_text.value()) : std::nullopt;
  if (!angle || !std::isfinite(*angle)) {
    diags_.error(file_, line, angle_text ? "angle '" + excerpt(angle_text.value()) + "' is not a number of degrees; move skipped"
                                         : std::string("<move> without angle (degrees); skipped"));
    return false;
  }
  const SlotJoint& joint = kJoints[static_cast<std::size_t>(*id)];
  if (!joint.nao) {
    toes_.add(line);
    return false;
  }
  int j = robot.index_of(joint.nao);
  // one HipYawPitch motor on a Nao that lists one: the right one is the left one's
  const bool right_hip_yaw = std::string_view(joint.nao) == "RHipYawPitch";
  if (j < 0 && right_hip_yaw) {
    const int left = robot.index_of("LHipYawPitch");
    if (left >= 0) {
      const auto& was = pose.values[static_cast<std::size_t>(left)];
      if (was && std::abs(*was - joint.sign * *angle * kDegree) > 1e-9) hip_yaw_differs_.add(line);
      return false;  // the left one's value plays
    }
  }
  if (j < 0) {
    absent_.add(line);
    if (absent_joints_.find(joint.nao) == std::string::npos)
      absent_joints_ += (absent_joints_.empty() ? "" : ", ") + std::string(joint.nao);
    return false;
  }
  const auto at = static_cast<std::size_t>(j);
  // the same id twice in a slot: the later one plays (numpy assigns in order)
  if (set_here[at]) repeated_.add(line);
  set_here[at] = true;
  pose.values[at] = joint.sign * *angle * kDegree;
  return true;
}

void SlotReader::say_tallies(const RobotDescription& robot) {
  if (toes_.count > 0)
    diags_.warn(file_, toes_.line, std::to_string(toes_.count) + " move" + (toes_.count > 1 ? "s" : "") +
                                       " of the toes (ids 22, 23: SimSpark's NAO type 4): a Nao has no toes; not kept");
  if (absent_.count > 0)
    diags_.warn(file_, absent_.line, "robot " + robot.name + " has no " + absent_joints_ + ": " +
                                         std::to_string(absent_.count) + " move" + (absent_.count > 1 ? "s" : "") +
                                         " not kept");
  if (not_move_.count > 0)
    diags_.warn(file_, not_move_.line, std::to_string(not_move_.count) + " element" + (not_move_.count > 1 ? "s" : "") +
                                           " in a slot not named <move>; read as moves, as FCPCodebase reads them");
  if (id_spelling_.count > 0)
    diags_.warn(file_, id_spelling_.line, std::to_string(id_spelling_.count) + " id" + (id_spelling_.count > 1 ? "s" : "") +
                                              " not written as a whole number (\"6.0\"); KME reads them, FCPCodebase "
                                              "refuses the file (Python's int())");
  if (repeated_.count > 0)
    diags_.warn(file_, repeated_.line, std::to_string(repeated_.count) + " id" + (repeated_.count > 1 ? "s" : "") +
                                           " given twice in one slot; the later angle is kept, as FCPCodebase plays it");
  if (hip_yaw_differs_.count > 0)
    diags_.warn(file_, hip_yaw_differs_.line, "the right HipYawPitch (id 3) differs from the left (id 2); robot " +
                                                  robot.name + " has one motor for both, which plays the left one's value");
}

MotionReadResult read_fcp_slots(std::string_view text, const std::string& file, const RobotDescription* robot,
                                const MotionReadOptions&) {
  MotionReadResult result;
  auto& diags = result.diagnostics;
  pugi::xml_document doc;
  const auto parsed = doc.load_buffer(text.data(), text.size(), pugi::parse_default | pugi::parse_comments);
  if (!parsed) {
    diags.error(file, LineIndex(text).line_at(parsed.offset),
                std::string("not well-formed XML: ") + parsed.description() + "; is this an FC Portugal slot behavior?");
    return result;
  }
  const auto root = doc.document_element();
  const std::string_view root_name = root.name();
  if (root_name != "behavior") {
    const int line = LineIndex(text).line_at(root.offset_debug());
    if (root_name == "Robot")
      diags.error(file, line, "a robot description (<Robot>), not a motion; give it with --robot");
    else
      diags.error(file, line, "root element <" + excerpt(root_name) + ">: an FC Portugal slot behavior is <behavior> "
                              "with <slot delta=\"s\"><move id=\"j\" angle=\"deg\"/></slot> in it; say --format if "
                              "this is another format's XML");
    return result;
  }
  // the robot: the one given, else the bundled Nao with both HipYawPitch (as SimSpark's NAO has)
  std::optional<RobotDescription> chosen =
      given_or_bundled(result, file, robot, "nao-academics", RobotChoice::joint_names,
                       "FC Portugal's ids are the SimSpark NAO's joints: a Nao with both HipYawPitch, as SimSpark has them");
  if (!chosen) return result;
  bool any = false;
  for (const auto& joint : kJoints) any = any || (joint.nao && chosen->index_of(joint.nao) >= 0);
  if (!any) {
    diags.error(file, 0, "robot " + chosen->name + " has none of the Nao joints an FC Portugal slot behavior drives; "
                         "say --robot nao-academics, nao-v6 or nao-rc");
    return result;
  }
  SlotReader(text, file, result).read(root, *chosen);
  result.robot = std::move(chosen);
  return result;
}

}  // namespace

void register_fcp_slots(MotionFormatRegistry& registry) {
  MotionFormatInfo info;
  info.name = "fcp";
  info.aliases = {"fc-portugal", "fcp-slots"};
  info.extensions = {".xml"};
  info.title = "FC Portugal slot behavior";
  info.robots = "the SimSpark NAO of RoboCup 3D (FCPCodebase's joint ids), read onto a Nao (nao-academics by default; "
                "nao-v6 and nao-rc read it too)";
  info.loses = "read only; the toes of SimSpark's NAO type 4 and auto_head (FCPCodebase's own head turning) are not "
               "kept; KME's speed limits apply instead of FCPCodebase's 7.03 degrees per 20 ms step";
  registry.add(std::make_unique<SimpleCodec>(std::move(info), read_fcp_slots));
}

}  // namespace kme::detail
