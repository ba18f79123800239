// kme/body/scene.hpp - what the 3D views draw over MuJoCo's picture of the robot: the centre of
// mass projected on the ground and the support polygon, coloured by the stability margin. Adds
// decor geoms to an mjvScene after mjv_updateScene (no OpenGL here).
#pragma once

#include <array>

#include <mujoco/mujoco.h>

#include "kme/body/balance.hpp"

namespace kme::body {

// green from `safe` metres of margin up, amber between 0 and `safe`, red outside (negative)
std::array<float, 4> margin_colour(double margin, double safe = 0.02);

// the CoM's projection (a disc on the ground and a thin line up to the CoM) and the support
// polygon's edges, just above the ground; stops when the scene is full
void add_balance_overlay(mjvScene* scene, const Balance& balance, double safe_margin = 0.02);

}  // namespace kme::body
