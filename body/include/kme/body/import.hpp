// kme/body/import.hpp - a KME robot description from a MuJoCo model (MJCF or URDF): what
// `kme robot import` writes.
//
// From the model: the hinge and slide joints with their limits (effort from force-limited
// actuators or URDF <limit effort>, velocity from URDF <limit velocity>), chains guessed from the
// kinematic tree, mirror pairs found from names (L/R, left/right, _l/_r) or positions, their signs
// from the joint axes, shared motors from joint equality constraints, feet from sole/foot names or
// the ends of leg chains, the rest pose from the keyframe "rest" (or the first one). A model the
// simulator cannot drive as it is (a joint without a force-limited <position> servo, a standing
// robot without a free root or floor, e.g. any URDF) gets a simulator-ready copy beside the
// description, NAME.sim.xml: MuJoCo's own MJCF of it plus servos, a free root, a floor and robot
// geoms that touch only the floor; the description's <model> names that copy.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "kme/robot.hpp"

namespace kme::body {

struct ImportOptions {
  std::string name;     // the robot's name; "" = the model's name, else the file's stem
  std::string out_dir;  // where NAME.robot.xml (and NAME.sim.xml) go; "" = the current directory
};

struct ImportResult {
  std::optional<RobotDescription> robot;  // as written (model_file relative to the description)
  std::string description_path;           // the NAME.robot.xml written
  std::string sim_model_path;             // the NAME.sim.xml written, "" when the model is used as it is
  std::vector<std::string> notes;         // what was guessed or estimated, for the user
  std::string error;                      // set when nothing was written
};

ImportResult import_robot(const std::string& model_path, const ImportOptions& options);

}  // namespace kme::body
