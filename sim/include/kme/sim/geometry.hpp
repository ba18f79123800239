// Small geometric queries on a MuJoCo model, shared by the simulator and the viewer.
#pragma once

#include <mujoco/mujoco.h>

namespace kme::sim {

// world z of the lowest point of geom g after kinematics (boxes, capsules and spheres exactly,
// other shapes by their bounding sphere)
double geom_lowest_z(const mjModel* m, const mjData* d, int g);

}  // namespace kme::sim
