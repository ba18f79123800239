// self_collision.cpp - geom pairs to test, chosen once per model; per pose a bounding-sphere test
// and MuJoCo's pair function for those that pass.
#include "kme/analysis/self_collision.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "kme/numbers.hpp"

namespace kme::analysis {

namespace {

// the nearest contact of geoms a and b within `margin`; false when they are further apart
bool nearest(const mjModel* m, const mjData* d, int a, int b, double margin, mjContact& best) {
  if (m->geom_type[a] > m->geom_type[b]) std::swap(a, b);
  mjfCollision collide = mjCOLLISIONFUNC[m->geom_type[a]][m->geom_type[b]];
  if (!collide) return false;
  std::array<mjContact, mjMAXCONPAIR> contacts;
  const int n = collide(m, d, contacts.data(), a, b, margin);
  bool found = false;
  for (int k = 0; k < n; ++k) {
    const mjContact& c = contacts[static_cast<std::size_t>(k)];
    if (c.dist > margin || (found && c.dist >= best.dist)) continue;
    best = c;
    best.geom1 = a;
    best.geom2 = b;
    found = true;
  }
  return found;
}

}  // namespace

SelfCollision::SelfCollision(const body::BodyModelPtr& model, double touch_distance) {
  const mjModel* m = model->model();
  const auto nbody = static_cast<std::size_t>(m->nbody);
  // a link: a body with a joint, or the root; bodies welded to their parent belong to its link
  link_.assign(nbody, 0);
  for (int b = 1; b < m->nbody; ++b) {
    int l = b;
    while (m->body_jntnum[l] == 0 && m->body_parentid[l] != 0) l = m->body_parentid[l];
    link_[static_cast<std::size_t>(b)] = l;
  }
  // collision geoms: the robot's geoms that collide with something (all of them if none says so)
  bool any_colliding = false;
  for (int g = 0; g < m->ngeom; ++g)
    any_colliding = any_colliding || (m->geom_bodyid[g] != 0 && (m->geom_contype[g] || m->geom_conaffinity[g]));
  std::vector<int> geoms;
  std::vector<bool> has_geoms(nbody, false);
  for (int g = 0; g < m->ngeom; ++g) {
    if (m->geom_bodyid[g] == 0 || m->geom_type[g] == mjGEOM_PLANE || m->geom_type[g] == mjGEOM_HFIELD) continue;
    if (any_colliding && !m->geom_contype[g] && !m->geom_conaffinity[g]) continue;
    geoms.push_back(g);
    has_geoms[static_cast<std::size_t>(link_[static_cast<std::size_t>(m->geom_bodyid[g])])] = true;
  }
  // the link that carries a link, passing over links without geoms; -1 at the top
  auto carrier = [&](int l) {
    while (m->body_parentid[l] != 0) {
      l = link_[static_cast<std::size_t>(m->body_parentid[l])];
      if (has_geoms[static_cast<std::size_t>(l)]) return l;
    }
    return -1;
  };
  // MuJoCo 2.2 signs an <exclude> pair as ((body1 + 1) << 16) + body2 + 1
  auto excluded_by_model = [&](int b1, int b2) {
    for (int i = 0; i < m->nexclude; ++i) {
      const int s = m->exclude_signature[i];
      if (s == ((b1 + 1) << 16) + b2 + 1 || s == ((b2 + 1) << 16) + b1 + 1) return true;
    }
    return false;
  };

  // the rest pose decides which pairs always touch
  body::BodyState rest(model);
  rest.set_qpos(model->reference_qpos());
  std::vector<int> links;
  for (std::size_t l = 0; l < nbody; ++l)
    if (has_geoms[l]) links.push_back(static_cast<int>(l));
  for (std::size_t i = 0; i < links.size(); ++i)
    for (std::size_t k = i + 1; k < links.size(); ++k) {
      const int la = links[i], lb = links[k];
      if (carrier(la) == lb || carrier(lb) == la) {
        excluded_.push_back({la, lb, "adjacent"});
        continue;
      }
      if (excluded_by_model(la, lb)) {
        excluded_.push_back({la, lb, "excluded by the model"});
        continue;
      }
      std::vector<GeomPair> these;
      double rest_distance = INFINITY;
      for (int ga : geoms)
        for (int gb : geoms) {
          if (link_[static_cast<std::size_t>(m->geom_bodyid[ga])] != la ||
              link_[static_cast<std::size_t>(m->geom_bodyid[gb])] != lb)
            continue;
          GeomPair p{ga, gb, la, lb};
          if (m->geom_type[p.a] > m->geom_type[p.b]) std::swap(p.a, p.b);
          if (!mjCOLLISIONFUNC[m->geom_type[p.a]][m->geom_type[p.b]]) continue;
          mjContact c{};
          if (nearest(m, rest.data(), p.a, p.b, touch_distance, c)) rest_distance = std::min(rest_distance, c.dist);
          these.push_back(p);
        }
      if (rest_distance <= touch_distance) {
        const double mm = rest_distance * 1000;
        excluded_.push_back({la, lb,
                             "touch in the rest pose (" + (mm < 0 ? format_fixed(-mm, 1) + " mm deep" : format_fixed(mm, 1) + " mm apart") + ")"});
        continue;
      }
      pairs_.insert(pairs_.end(), these.begin(), these.end());
    }
}

void SelfCollision::find(const body::BodyState& state, double clearance, std::vector<BodyContact>& out) const {
  out.clear();
  const mjModel* m = state.model();
  const mjData* d = state.data();
  for (const GeomPair& p : pairs_) {
    // bounding spheres first
    const double* xa = d->geom_xpos + 3 * p.a;
    const double* xb = d->geom_xpos + 3 * p.b;
    const double reach = m->geom_rbound[p.a] + m->geom_rbound[p.b] + clearance;
    const double dx = xa[0] - xb[0], dy = xa[1] - xb[1], dz = xa[2] - xb[2];
    if (dx * dx + dy * dy + dz * dz > reach * reach) continue;
    mjContact c{};
    if (!nearest(m, d, p.a, p.b, clearance, c)) continue;
    // pairs of one link pair are consecutive: keep the nearest
    if (!out.empty() && out.back().body1 == std::min(p.link_a, p.link_b) && out.back().body2 == std::max(p.link_a, p.link_b)) {
      if (c.dist >= out.back().distance) continue;
      out.pop_back();
    }
    BodyContact bc;
    bc.body1 = std::min(p.link_a, p.link_b);
    bc.body2 = std::max(p.link_a, p.link_b);
    const bool swapped = link_[static_cast<std::size_t>(m->geom_bodyid[c.geom1])] != bc.body1;
    bc.geom1 = swapped ? c.geom2 : c.geom1;
    bc.geom2 = swapped ? c.geom1 : c.geom2;
    bc.distance = c.dist;
    bc.point = {c.pos[0], c.pos[1], c.pos[2]};
    out.push_back(bc);
  }
}

}  // namespace kme::analysis
