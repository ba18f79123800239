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
// The same with `foot` (an index into BodyModel::feet()) as the foot it stands on: that foot made
// flat, its lowest sole point at z = 0, whatever the other feet do (they may be below the ground:
// the caller decides). False for a fixed root or no such foot (nothing moved).
bool rest_on_foot(BodyState& state, int foot);

// The foot a kinematic pose stands on as a motion goes on (a pose alone does not say: a kick's
// swing foot, made flat, may lift the stance foot off the ground). The candidates are the feet it
// can stand on flat without pushing another foot more than `tolerance` into the ground; of those
// `previous` while the CoM stays over it (no switching between equal stances), else the one the CoM
// is most over (the robot rocks onto it). When every foot pushes another into the ground, the one
// that does so least. Leaves the state standing on that foot (z = 0); balance is measured on the
// ground z = 0. When the CoM is beside that foot, the body tips over the support's edge nearest the
// CoM until another sole point touches (rocking onto the other foot's edge, as a rigid robot does),
// at most `max_tilt` in all; beyond that it falls and stays flat on the foot. Without feet or with
// a fixed root: rest_on_ground, foot -1.
struct Stance {
  int foot = -1;      // index into BodyModel::feet()
  Balance balance;    // on the ground z = 0, standing on `foot` (perhaps rocked onto another's edge)
};
Stance stand(BodyState& state, int previous, double tolerance = 0.002, double max_tilt = 0.26);

}  // namespace kme::body
