// kme/body/distance.hpp - how far apart two bodies of a posed robot are.
#pragma once

#include "kme/body/state.hpp"

namespace kme::body {

struct BodyDistance {
  double distance = 0;   // m between the nearest points of the two bodies' geoms; < 0: they overlap
  Vec3 point1{}, point2{};  // the nearest points (world), on body 1 and on body 2
  int geom1 = -1, geom2 = -1;
  bool valid() const { return geom1 >= 0; }
};

// The distance between the geoms of two bodies (every geom, visual ones included), by MuJoCo's
// own collision functions with a margin of `max_distance`: pairs further apart than that are not
// measured; when none is nearer, valid() is false. Geoms MuJoCo has no pair function for (planes
// with planes, height fields) are skipped.
BodyDistance body_distance(const BodyState& state, int body1, int body2, double max_distance = 1.0);

}  // namespace kme::body
