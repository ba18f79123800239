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

namespace {

// the root upright at the origin, turned (about a horizontal axis) so that foot f's sole is as
// flat as in the model's flat pose
void flatten_foot(BodyState& state, int f) {
  state.set_root({0, 0, 0}, {1, 0, 0, 0});
  const FootGeoms& foot = state.body().feet()[static_cast<std::size_t>(f)];
  const Mat3 r = state.body_rotation(foot.body);
  const auto& l = foot.sole_up;
  // turn the root so the sole's up direction is world z: about u x z by acos(u . z)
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

// moves a free root down (or up) by z
void lower_by(BodyState& state, double z) {
  if (!std::isfinite(z)) return;
  const int adr = state.body().root_qpos();
  const double* q = state.data()->qpos + adr;
  state.set_root({q[0], q[1], q[2] - z}, {q[3], q[4], q[5], q[6]});
}

// the point of a convex polygon's boundary (or its one or two points) nearest to p
Point2 nearest_on_boundary(const std::vector<Point2>& hull, Point2 p) {
  if (hull.size() == 1) return hull[0];
  Point2 best = hull[0];
  double best_d = INFINITY;
  const std::size_t edges = hull.size() == 2 ? 1 : hull.size();
  for (std::size_t i = 0; i < edges; ++i) {
    const Point2 a = hull[i], b = hull[(i + 1) % hull.size()];
    const double dx = b.x - a.x, dy = b.y - a.y, len2 = dx * dx + dy * dy;
    const double s = len2 > 0 ? std::clamp(((p.x - a.x) * dx + (p.y - a.y) * dy) / len2, 0.0, 1.0) : 0.0;
    const Point2 c{a.x + s * dx, a.y + s * dy};
    if (const double d = std::hypot(p.x - c.x, p.y - c.y); d < best_d) {
      best_d = d;
      best = c;
    }
  }
  return best;
}

// Tips a body whose CoM is outside its support polygon over the polygon's edge nearest the CoM,
// until another sole point comes down to the ground (a foot flat on its own, the CoM beside it,
// rocks onto the other foot's edge): what a rigid robot does on a flat floor. Stops when the CoM
// is over the support, when no sole point lies on that side, or when the tilt would pass max_tilt
// (then the robot falls: the last support stays). Returns the tilt added (rad).
double rock(BodyState& state, Balance& b, const SupportOptions& on_ground, double max_tilt) {
  double tilt = 0;
  for (int step = 0; step < 4 && b.margin < 0 && !b.support.hull.empty(); ++step) {
    const Point2 com{b.com[0], b.com[1]};
    const Point2 c = nearest_on_boundary(b.support.hull, com);
    double ux = com.x - c.x, uy = com.y - c.y;
    const double len = std::hypot(ux, uy);
    if (!(len > 1e-9)) return tilt;
    ux /= len;
    uy /= len;
    // the smallest turn about the edge (axis z x u through c) that brings a sole point down
    double turn = INFINITY;
    for (const auto& foot : sole_points(state))
      for (const P3& p : foot) {
        const double d = (p[0] - c.x) * ux + (p[1] - c.y) * uy;
        if (d > 1e-4) turn = std::min(turn, std::atan2(std::max(0.0, p[2]), d));
      }
    if (!std::isfinite(turn) || tilt + turn > max_tilt) return tilt;
    // the root turned by `turn` about that axis: position about c, orientation composed
    const double k[3] = {-uy, ux, 0};
    const double ch = std::cos(turn / 2), sh = std::sin(turn / 2);
    const double r[4] = {ch, k[0] * sh, k[1] * sh, k[2] * sh};
    const double* q = state.data()->qpos + state.body().root_qpos();
    const double rel[3] = {q[0] - c.x, q[1] - c.y, q[2]};
    double rel_turned[3];
    mju_rotVecQuat(rel_turned, rel, r);
    double root_quat[4] = {q[3], q[4], q[5], q[6]}, turned[4];
    mju_mulQuat(turned, r, root_quat);
    mju_normalize4(turned);
    state.set_root({c.x + rel_turned[0], c.y + rel_turned[1], rel_turned[2]}, {turned[0], turned[1], turned[2], turned[3]});
    tilt += turn;
    b = balance(state, on_ground);
  }
  return tilt;
}

}  // namespace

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
  if (lower >= 0) flatten_foot(state, lower);
  // then down (or up) onto the ground
  double z = INFINITY;
  for (const auto& foot : sole_points(state)) z = std::min(z, lowest_of(foot));
  if (!std::isfinite(z)) z = lowest_robot_z(state.model(), state.data());
  lower_by(state, z);
  return true;
}

bool rest_on_foot(BodyState& state, int foot) {
  const BodyModel& body = state.body();
  if (body.root_qpos() < 0 || foot < 0 || static_cast<std::size_t>(foot) >= body.feet().size()) return false;
  flatten_foot(state, foot);
  lower_by(state, lowest_of(sole_points(state)[static_cast<std::size_t>(foot)]));
  return true;
}

Stance stand(BodyState& state, int previous, double tolerance, double max_tilt) {
  Stance out;
  const auto& feet = state.body().feet();
  const int count = static_cast<int>(feet.size());
  SupportOptions on_ground;
  on_ground.ground_z = 0.0;
  if (state.body().root_qpos() < 0 || count == 0) {
    rest_on_ground(state);
    out.balance = balance(state, on_ground);
    return out;
  }
  // how deep the other feet reach into the ground standing on foot f
  auto depth = [&](int f) {
    rest_on_foot(state, f);
    const auto points = sole_points(state);
    double lowest = INFINITY;
    for (int k = 0; k < count; ++k)
      if (k != f) lowest = std::min(lowest, lowest_of(points[static_cast<std::size_t>(k)]));
    return std::isfinite(lowest) ? std::max(0.0, -lowest) : 0.0;
  };
  int best = -1, least = 0;
  double best_margin = -INFINITY, least_depth = INFINITY;
  auto consider = [&](int f) {
    const double d = depth(f);
    if (d < least_depth) {
      least_depth = d;
      least = f;
    }
    Balance b = balance(state, on_ground);
    if (d > tolerance) return false;
    if (best < 0 || b.margin > best_margin) {
      best = f;
      best_margin = b.margin;
      out.balance = std::move(b);
    }
    return true;
  };
  // the previous foot, while it stands and the CoM is over it
  if (previous >= 0 && previous < count && consider(previous) && best_margin >= 0) {
    out.foot = previous;
    return out;
  }
  for (int f = 0; f < count; ++f)
    if (f != previous) consider(f);
  out.foot = best >= 0 ? best : least;
  rest_on_foot(state, out.foot);
  if (best < 0) out.balance = balance(state, on_ground);
  // the CoM beside every foot it can stand on: it rocks onto another foot's edge, if one is near
  if (out.balance.margin < 0 && count > 1) {
    Balance rocked = out.balance;
    rock(state, rocked, on_ground, max_tilt);
    if (rocked.margin > out.balance.margin)
      out.balance = std::move(rocked);
    else
      rest_on_foot(state, out.foot);
  }
  return out;
}

}  // namespace kme::body
