// A behaviour file (.kbeh) with the motions it names, read for one robot: what `kme check`, `kme
// play` and the physics check of a behaviour start from. The text is read by the executor's reader
// (kme/executor.hpp, kme::exec::behaviour::parse: one reader for every layer and for controllers);
// this adds what needs KME: each motion file read (relative to the behaviour's folder) by the
// format registry for the robot, and joint conditions matched to the robot's joints.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "kme/diagnostics.hpp"
#include "kme/executor.hpp"
#include "kme/motion.hpp"
#include "kme/robot.hpp"

namespace kme {

struct LoadedBehaviour {
  // set when the text read; its motion nodes' motion_index index `motions`, its joint conditions'
  // index the robot's joints
  std::optional<exec::behaviour::Tree> tree;
  std::vector<Motion> motions;             // each motion file once, in the order first named
  std::vector<std::string> motion_files;   // as found (the behaviour's folder + the name written)
  std::vector<std::string> motion_names;   // what the executor calls them: the file's stem
  std::optional<RobotDescription> robot;   // the robot it was read for
  std::string robot_note;                  // how the robot was chosen
  Diagnostics diagnostics;                 // errors: the behaviour cannot run (file:line)
};

// robot: the user's choice (--robot); else the one the behaviour names ("robot NAME"), else the
// robot its first motion is read for
LoadedBehaviour load_behaviour(const std::string& path, const RobotDescription* robot);
// the same from the text (an editor's, unsaved): path names it in messages and its folder is where
// the motions are found
LoadedBehaviour load_behaviour_text(const std::string& text, const std::string& path, const RobotDescription* robot);

// a behaviour's path: ends in .kbeh (the registry of motion formats does not hold behaviours)
bool is_behaviour_path(const std::string& path);

}  // namespace kme
