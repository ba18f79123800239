// Private to kme robot import: a model joint as the import sees it, and the steps shared by the
// describing (import.cpp) and the simulator copy (import_sim.cpp).
#pragma once

#include <array>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "kme/robot.hpp"

namespace kme::body::detail {

struct ImportedJoint {
  int mj = -1;     // MuJoCo joint id
  int body = -1;   // the body it moves
  std::string name, chain;
  Color color;
  bool hinge = true;
  bool servo = false;  // driven by a force-limited <position> actuator
  double min = 0, max = 0, rest = 0;
  double effort = 0, velocity = 0;  // 0 = unknown
  std::array<double, 3> anchor{}, axis{};  // world, zero pose
  int mirror = -1, mirror_sign = +1;
};

// the description's joints, layout, couplings and notes from the imported joints
void fill_description(RobotDescription& robot, const std::vector<ImportedJoint>& joints,
                      std::vector<std::string>& notes);

// the simulator cannot drive the model as it is: a joint without a servo, or a standing robot
// (one with feet) without a free root or a floor
bool needs_sim_copy(const mjModel* m, const mjData* d, const std::vector<ImportedJoint>& joints,
                    const RobotDescription& robot);

// MuJoCo's MJCF of the model (the last one loaded) with servos, a free root, a floor and geoms that
// touch only the floor, written to `path`; false + message when MuJoCo cannot save or reload it
bool write_sim_model(const mjModel* m, const mjData* d, const std::string& source, std::vector<ImportedJoint> joints,
                     const RobotDescription& robot, const std::string& path, std::string* error,
                     std::vector<std::string>& notes);

}  // namespace kme::body::detail
