// Retargeting: a motion moved onto another robot by a joint map (kme retarget, docs/retarget.md).
//
// A map gives each joint of the target robot the joint of the motion it comes from, with a sign,
// an offset and a scale: target = offset + sign * scale * source. Without a map, joints go by
// name (nao-rc, nao-academics and nao-v6 name theirs alike). Joints the target lacks are
// dropped; joints it has in addition stay unset (partial poses: they hold where they are);
// values are clamped to the target's limits; a follower of one motor (the Nao's RHipYawPitch)
// takes its leader's value. The report says each of these, per joint.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "kme/diagnostics.hpp"
#include "kme/motion.hpp"
#include "kme/robot.hpp"

namespace kme {

struct JointMapEntry {
  std::string from, to;  // a joint of the motion, a joint of the target robot
  double sign = 1, offset = 0, scale = 1;
  int line = 0;          // in the map file, 0 if none
};

struct JointMap {
  std::vector<JointMapEntry> entries;  // at most one per target joint
};

// "TO FROM [SIGN [OFFSET [SCALE]]]" a line, '#' starts a comment; SIGN is + / - (or 1 / -1);
// OFFSET in the target joint's unit (rad). Errors with file:line; nullopt when there are errors.
std::optional<JointMap> parse_joint_map(std::string_view text, const std::string& file, Diagnostics& diagnostics);
std::optional<JointMap> read_joint_map(const std::string& path, Diagnostics& diagnostics);
// every target joint from the motion's joint of the same name
JointMap map_by_name(const std::vector<std::string>& from_joints, const RobotDescription& to);

// the bundled joint maps (data/maps/NAME.map, in a "maps" folder beside each folder of
// robot_search_path(): build/share/kme/maps, or the installed prefix's), by path, sorted
std::vector<std::string> bundled_map_paths();
// a bundled map by its name ("nao-to-op3"); "" if there is none
std::string bundled_map_path(const std::string& name);
// the bundled map that moves a motion of these joints onto this robot: the one every FROM joint of
// which the motion has and every TO joint of which the robot has; "" when none fits
std::string bundled_map_for(const std::vector<std::string>& from_joints, const RobotDescription& to);

// the map kme retarget and the editor use: `given`, a map file or a bundled map's name; without
// one, by joint name, else the bundled map that fits both (bundled_map_for). No map: `error` says
// why (a file that does not read: its diagnostics, with file:line, in `diagnostics`)
struct ChosenMap {
  std::optional<JointMap> map;
  std::string file;      // the map file read, "" for by name
  bool bundled = false;  // a bundled map (named, or the one that fits)
  std::string error;
  Diagnostics diagnostics;
};
ChosenMap choose_joint_map(const std::vector<std::string>& from_joints, const RobotDescription& to,
                           const std::string& given = {});

struct RetargetResult {
  std::optional<Motion> motion;     // for the target robot (its joints, in its order)
  std::vector<std::string> report;  // what happened, one line per kind of change
  Diagnostics diagnostics;          // errors: the map does not fit the motion or the robot
};
RetargetResult retarget(const Motion& motion, const RobotDescription& to, const JointMap& map);

}  // namespace kme
