// geometry.cpp - lowest points and support points of geoms; convex hulls and distances in 2-D.
#include "kme/body/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace kme::body {

namespace {

using P3 = std::array<double, 3>;

// world point of a geom-frame point
P3 to_world(const mjData* d, int g, double x, double y, double z) {
  const mjtNum* r = d->geom_xmat + 9 * g;
  const mjtNum* p = d->geom_xpos + 3 * g;
  return {p[0] + r[0] * x + r[1] * y + r[2] * z, p[1] + r[3] * x + r[4] * y + r[5] * z,
          p[2] + r[6] * x + r[7] * y + r[8] * z};
}

double cross(Point2 o, Point2 a, Point2 b) { return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x); }

double segment_distance(Point2 a, Point2 b, Point2 p) {
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double len2 = dx * dx + dy * dy;
  double t = len2 > 0 ? ((p.x - a.x) * dx + (p.y - a.y) * dy) / len2 : 0;
  t = std::clamp(t, 0.0, 1.0);
  return std::hypot(p.x - (a.x + t * dx), p.y - (a.y + t * dy));
}

constexpr int kRimPoints = 16;  // per circle of a cylinder

}  // namespace

double lowest_robot_z(const mjModel* m, const mjData* d) {
  double z = INFINITY;
  for (int g = 0; g < m->ngeom; ++g)
    if (m->geom_bodyid[g] != 0) z = std::min(z, geom_lowest_z(m, d, g));
  return z;
}

double geom_lowest_z(const mjModel* m, const mjData* d, int g) {
  const mjtNum* r = d->geom_xmat + 9 * g;
  const mjtNum* s = m->geom_size + 3 * g;
  const double z = d->geom_xpos[3 * g + 2];
  switch (m->geom_type[g]) {
    case mjGEOM_BOX:
      return z - (std::fabs(r[6]) * s[0] + std::fabs(r[7]) * s[1] + std::fabs(r[8]) * s[2]);
    case mjGEOM_CAPSULE:
      return z - std::fabs(r[8]) * s[1] - s[0];
    case mjGEOM_SPHERE:
      return z - s[0];
    case mjGEOM_CYLINDER:
      // the rim: radius times the horizontal extent of the axis' normal plane, plus the half length
      return z - std::fabs(r[8]) * s[1] - s[0] * std::sqrt(std::max(0.0, 1.0 - r[8] * r[8]));
    case mjGEOM_MESH: {
      // the lowest vertex (no allocation: the simulator calls this from its control thread)
      const int mesh = m->geom_dataid[g];
      if (mesh < 0 || m->mesh_vertnum[mesh] <= 0) return z - m->geom_rbound[g];
      const float* v = m->mesh_vert + 3 * m->mesh_vertadr[mesh];
      double lowest = std::numeric_limits<double>::infinity();
      for (int k = 0; k < m->mesh_vertnum[mesh]; ++k)
        lowest = std::min(lowest, z + r[6] * v[3 * k] + r[7] * v[3 * k + 1] + r[8] * v[3 * k + 2]);
      return lowest;
    }
    default:
      return z - m->geom_rbound[g];
  }
}

void geom_support_points(const mjModel* m, const mjData* d, int g, std::vector<P3>& out) {
  const mjtNum* s = m->geom_size + 3 * g;
  const mjtNum* r = d->geom_xmat + 9 * g;
  const mjtNum* c = d->geom_xpos + 3 * g;
  switch (m->geom_type[g]) {
    case mjGEOM_BOX:
      for (int i = 0; i < 8; ++i)
        out.push_back(to_world(d, g, (i & 1 ? 1 : -1) * s[0], (i & 2 ? 1 : -1) * s[1], (i & 4 ? 1 : -1) * s[2]));
      return;
    case mjGEOM_SPHERE:
      out.push_back({c[0], c[1], c[2] - s[0]});
      return;
    case mjGEOM_CAPSULE:
      for (int e : {-1, 1}) {
        const P3 end = to_world(d, g, 0, 0, e * s[1]);
        out.push_back({end[0], end[1], end[2] - s[0]});
      }
      return;
    case mjGEOM_CYLINDER:
      for (int e : {-1, 1})
        for (int k = 0; k < kRimPoints; ++k) {
          const double a = 2 * M_PI * k / kRimPoints;
          out.push_back(to_world(d, g, s[0] * std::cos(a), s[0] * std::sin(a), e * s[1]));
        }
      return;
    case mjGEOM_MESH: {
      const int mesh = m->geom_dataid[g];
      if (mesh < 0) break;
      const float* v = m->mesh_vert + 3 * m->mesh_vertadr[mesh];
      for (int k = 0; k < m->mesh_vertnum[mesh]; ++k)
        out.push_back(to_world(d, g, v[3 * k], v[3 * k + 1], v[3 * k + 2]));
      return;
    }
    default:
      break;
  }
  // other shapes: the lowest point of the bounding sphere
  (void)r;
  out.push_back({c[0], c[1], c[2] - m->geom_rbound[g]});
}

std::vector<Point2> convex_hull(std::vector<Point2> p) {
  std::sort(p.begin(), p.end(), [](Point2 a, Point2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3) return p;
  std::vector<Point2> h(2 * p.size());
  std::size_t k = 0;
  // lower hull, then upper hull
  for (const Point2& q : p) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], q) <= 0) --k;
    h[k++] = q;
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  h.resize(k - 1);
  return h;
}

double signed_distance(const std::vector<Point2>& hull, Point2 p) {
  if (hull.empty()) return -std::numeric_limits<double>::infinity();
  if (hull.size() == 1) return -std::hypot(p.x - hull[0].x, p.y - hull[0].y);
  if (hull.size() == 2) return -segment_distance(hull[0], hull[1], p);
  bool inside = true;
  double nearest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Point2 a = hull[i], b = hull[(i + 1) % hull.size()];
    if (cross(a, b, p) < 0) inside = false;
    nearest = std::min(nearest, segment_distance(a, b, p));
  }
  return inside ? nearest : -nearest;
}

Point2 centroid(const std::vector<Point2>& hull) {
  if (hull.empty()) return {};
  double area = 0, cx = 0, cy = 0;
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Point2 a = hull[i], b = hull[(i + 1) % hull.size()];
    const double w = a.x * b.y - b.x * a.y;
    area += w;
    cx += (a.x + b.x) * w;
    cy += (a.y + b.y) * w;
  }
  if (std::fabs(area) < 1e-12) {
    Point2 mean;
    for (const Point2& q : hull) {
      mean.x += q.x / static_cast<double>(hull.size());
      mean.y += q.y / static_cast<double>(hull.size());
    }
    return mean;
  }
  return {cx / (3 * area), cy / (3 * area)};
}

}  // namespace kme::body
