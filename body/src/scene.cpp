// scene.cpp - balance decor geoms for MuJoCo's renderer.
#include "kme/body/scene.hpp"

#include <cmath>

namespace kme::body {

namespace {

constexpr double kLift = 0.001;  // m above the ground, so the floor does not hide the decor

mjvGeom* next_geom(mjvScene* scene) {
  if (scene->ngeom >= scene->maxgeom) return nullptr;
  return scene->geoms + scene->ngeom++;
}

void connector(mjvScene* scene, int type, double width, const double a[3], const double b[3], const std::array<float, 4>& rgba) {
  mjvGeom* g = next_geom(scene);
  if (!g) return;
  mjv_initGeom(g, type, nullptr, nullptr, nullptr, rgba.data());
  mjv_makeConnector(g, type, width, a[0], a[1], a[2], b[0], b[1], b[2]);
  g->category = mjCAT_DECOR;
}

}  // namespace

std::array<float, 4> margin_colour(double margin, double safe) {
  if (!(margin >= 0)) return {0.9f, 0.15f, 0.1f, 1};   // outside (or no support)
  if (margin < safe) return {0.95f, 0.65f, 0.1f, 1};   // close to the edge
  return {0.2f, 0.8f, 0.3f, 1};
}

void add_balance_overlay(mjvScene* scene, const Balance& balance, double safe_margin) {
  const auto colour = margin_colour(balance.margin, safe_margin);
  const double z = balance.support.ground_z + kLift;
  // the support polygon's edges
  const auto& h = balance.support.hull;
  for (std::size_t i = 0; i < h.size() && h.size() >= 2; ++i) {
    const Point2 a = h[i], b = h[(i + 1) % h.size()];
    if (h.size() == 2 && i == 1) break;
    const double pa[3] = {a.x, a.y, z}, pb[3] = {b.x, b.y, z};
    connector(scene, mjGEOM_CAPSULE, 0.003, pa, pb, colour);
  }
  // the CoM: a disc where it projects, a line up to it and a small ball at it
  const double ground[3] = {balance.com[0], balance.com[1], z};
  const double com[3] = {balance.com[0], balance.com[1], balance.com[2]};
  if (mjvGeom* g = next_geom(scene)) {
    const mjtNum size[3] = {0.012, 0.012, 0.0015};
    const mjtNum pos[3] = {ground[0], ground[1], ground[2]};
    mjv_initGeom(g, mjGEOM_CYLINDER, size, pos, nullptr, colour.data());
    g->category = mjCAT_DECOR;
  }
  auto faint = colour;
  faint[3] = 0.6f;
  connector(scene, mjGEOM_LINE, 2, ground, com, faint);
  if (mjvGeom* g = next_geom(scene)) {
    const mjtNum size[3] = {0.008, 0.008, 0.008};
    mjv_initGeom(g, mjGEOM_SPHERE, size, com, nullptr, colour.data());
    g->category = mjCAT_DECOR;
  }
}

}  // namespace kme::body
