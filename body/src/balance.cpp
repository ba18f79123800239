// balance.cpp - support polygon, stability margin, resting a kinematic pose on the ground.
#include "kme/body/balance.hpp"

#include <algorithm>
#include <cmath>

namespace kme::body {

namespace {

using P3 = std::array<double, 3>;

// the sole points of every foot, per foot
std::vector<std::vector<P3>> sole_points(const BodyState& s) {
  const auto& feet = s.body().feet();
  std::vector<std::vector<P3>> out(feet.size());
  for (std::size_t f = 0; f < feet.size(); ++f)
    for (int g : feet[f].geoms) geom_support_points(s.model(), s.data(), g, out[f]);
  return out;
}

double lowest_of(const std::vector<P3>& points) {
  double z = INFINITY;
  for (const P3& p : points) z = std::min(z, p[2]);
  return z;
}

// the lowest point of every robot geom (not the world's, e.g. a floor)
double lowest_robot_point(const BodyState& s) {
  const mjModel* m = s.model();
  double z = INFINITY;
  for (int g = 0; g < m->ngeom; ++g)
    if (m->geom_bodyid[g] != 0) z = std::min(z, geom_lowest_z(m, s.data(), g));
  return z;
}

}  // namespace

SupportPolygon support_polygon(const BodyState& state, const SupportOptions& options) {
  SupportPolygon out;
  auto points = sole_points(state);
  if (!options.only_feet.empty())
    for (std::size_t f = 0; f < points.size(); ++f)
      if (std::find(options.only_feet.begin(), options.only_feet.end(), static_cast<int>(f)) == options.only_feet.end())
        points[f].clear();
  double ground = INFINITY;
  for (const auto& foot : points) ground = std::min(ground, lowest_of(foot));
  if (options.ground_z) ground = *options.ground_z;
  if (!std::isfinite(ground)) return out;
  out.ground_z = ground;
  // the points touching the ground
  std::vector<Point2> touching;
  for (std::size_t f = 0; f < points.size(); ++f) {
    bool touches = false;
    for (const P3& p : points[f])
      if (p[2] <= ground + options.contact_tolerance) {
        touching.push_back({p[0], p[1]});
        touches = true;
      }
    if (touches) out.feet.push_back(static_cast<int>(f));
  }
  out.hull = convex_hull(std::move(touching));
  return out;
}

Balance balance(const BodyState& state, const SupportOptions& options) {
  Balance b;
  b.com = state.com();
  b.support = support_polygon(state, options);
  b.margin = signed_distance(b.support.hull, {b.com[0], b.com[1]});
  return b;
}

bool rest_on_ground(BodyState& state) {
  const BodyModel& body = state.body();
  if (body.root_qpos() < 0) return false;
  // upright at the origin first
  state.set_root({0, 0, 0}, {1, 0, 0, 0});
  const auto points = sole_points(state);
  int lower = -1;
  double lowest = INFINITY;
  for (std::size_t f = 0; f < points.size(); ++f)
    if (const double z = lowest_of(points[f]); z < lowest) {
      lowest = z;
      lower = static_cast<int>(f);
    }
  if (lower >= 0) {
    // turn the root so the lower sole's up direction is world z: about u x z by acos(u . z)
    const FootGeoms& foot = body.feet()[static_cast<std::size_t>(lower)];
    const Mat3 r = state.body_rotation(foot.body);
    const auto& l = foot.sole_up;
    const double u[3] = {r[0] * l[0] + r[1] * l[1] + r[2] * l[2], r[3] * l[0] + r[4] * l[1] + r[5] * l[2],
                         r[6] * l[0] + r[7] * l[1] + r[8] * l[2]};
    const double axis[3] = {u[1], -u[0], 0};  // u x (0, 0, 1)
    const double sine = std::hypot(axis[0], axis[1]);
    if (sine > 1e-12) {
      const double angle = std::atan2(sine, u[2]);
      const double h = std::sin(angle / 2) / sine;
      state.set_root({0, 0, 0}, {std::cos(angle / 2), axis[0] * h, axis[1] * h, 0});
    }
  }
  // then down (or up) onto the ground
  double z = INFINITY;
  for (const auto& foot : sole_points(state)) z = std::min(z, lowest_of(foot));
  if (!std::isfinite(z)) z = lowest_robot_point(state);
  if (std::isfinite(z)) {
    const int adr = body.root_qpos();
    const double* q = state.data()->qpos + adr;
    state.set_root({q[0], q[1], q[2] - z}, {q[3], q[4], q[5], q[6]});
  }
  return true;
}

}  // namespace kme::body
