// distance.cpp - nearest points of two bodies through mjCOLLISIONFUNC with a margin.
#include "kme/body/distance.hpp"

#include <array>

namespace kme::body {

BodyDistance body_distance(const BodyState& state, int body1, int body2, double max_distance) {
  const mjModel* m = state.model();
  const mjData* d = state.data();
  BodyDistance best;
  best.distance = max_distance;
  std::array<mjContact, mjMAXCONPAIR> contacts{};
  for (int g1 = 0; g1 < m->ngeom; ++g1) {
    if (m->geom_bodyid[g1] != body1) continue;
    for (int g2 = 0; g2 < m->ngeom; ++g2) {
      if (m->geom_bodyid[g2] != body2 || g1 == g2) continue;
      // the table is upper triangular in the geom types
      int a = g1, b = g2;
      if (m->geom_type[a] > m->geom_type[b]) std::swap(a, b);
      mjfCollision collide = mjCOLLISIONFUNC[m->geom_type[a]][m->geom_type[b]];
      if (!collide) continue;
      const int n = collide(m, d, contacts.data(), a, b, max_distance);
      for (int k = 0; k < n; ++k) {
        const mjContact& c = contacts[static_cast<std::size_t>(k)];
        if (c.dist >= best.distance && best.valid()) continue;
        if (c.dist > max_distance) continue;
        best.distance = c.dist;
        // the normal points from geom a to geom b; pos is the midpoint
        const double* nrm = c.frame;
        Vec3 pa, pb;
        for (int i = 0; i < 3; ++i) {
          pa[static_cast<std::size_t>(i)] = c.pos[i] - 0.5 * c.dist * nrm[i];
          pb[static_cast<std::size_t>(i)] = c.pos[i] + 0.5 * c.dist * nrm[i];
        }
        const bool swapped = a != g1;
        best.point1 = swapped ? pb : pa;
        best.point2 = swapped ? pa : pb;
        best.geom1 = g1;
        best.geom2 = g2;
      }
    }
  }
  return best;
}

}  // namespace kme::body
