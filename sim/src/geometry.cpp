#include "kme/sim/geometry.hpp"

#include <cmath>

namespace kme::sim {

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
    default:
      return z - m->geom_rbound[g];
  }
}

}  // namespace kme::sim
