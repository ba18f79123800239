// kme/body/balance.hpp - support polygon and static stability margin of a posed body.
//
// The support polygon is the 2-D convex hull (on the ground, z up) of the feet's sole points that
// touch the ground: within `contact_tolerance` of it. The static stability margin is the signed
// distance of the centre of mass' projection to the polygon's edge: positive inside, negative
// outside (B-Human's convention with the opposite sign: here larger is safer).
#pragma once

#include <limits>
#include <optional>
#include <vector>

#include "kme/body/geometry.hpp"
#include "kme/body/state.hpp"

namespace kme::body {

struct SupportOptions {
  double contact_tolerance = 0.005;  // m above the ground that still counts as touching
  // the ground's height; unset = the lowest sole point (a kinematic pose resting on its feet)
  std::optional<double> ground_z;
  // only these feet (indices into BodyModel::feet()) can carry; empty: every foot
  std::vector<int> only_feet;
};

struct SupportPolygon {
  std::vector<Point2> hull;     // counter-clockwise; 1 or 2 points: a point or an edge of support
  double ground_z = 0;
  std::vector<int> feet;        // indices into BodyModel::feet() of the feet touching the ground
};

struct Balance {
  Vec3 com{};                   // world
  SupportPolygon support;
  // signed distance of the CoM projection to the polygon's edge (m); -infinity without support
  double margin = -std::numeric_limits<double>::infinity();
  bool supported() const { return !support.hull.empty(); }
};

SupportPolygon support_polygon(const BodyState& state, const SupportOptions& options = {});
Balance balance(const BodyState& state, const SupportOptions& options = {});

// The placement a kinematic pose would settle in when standing: the root is turned (about a
// horizontal axis, the heading kept) until the lower foot's sole is as flat as in the model's
// flat pose (flat_qpos), then lifted or lowered until the lowest sole point is at z = 0. A robot
// without feet, or with a fixed base, is only moved up or down (free root) or left as it is.
// Calls set_root(); returns false when the root is fixed to the world (nothing moved).
bool rest_on_ground(BodyState& state);

}  // namespace kme::body
