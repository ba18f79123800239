// kme/analysis/self_collision.hpp - does a pose make the robot hit itself?
//
// Every collision geom of the robot (contype or conaffinity set; every geom when none is) is tested
// against every other on another link, with MuJoCo's own pair functions, except pairs that cannot
// or always touch: geoms of one rigid link, adjacent links (one carries the other, links without
// geoms in between skipped), pairs the model excludes (<contact><exclude>), and pairs that already
// touch in the rest pose. The excluded pairs are listed with the reason.
#pragma once

#include <string>
#include <vector>

#include "kme/body/state.hpp"

namespace kme::analysis {

struct ExcludedPair {
  int body1 = -1, body2 = -1;  // MuJoCo body ids (the links)
  std::string reason;          // "adjacent", "touch in the rest pose (0.4 mm)", "excluded by the model"
};

struct BodyContact {
  int body1 = -1, body2 = -1;  // links, body1 < body2
  int geom1 = -1, geom2 = -1;  // the geoms of the deepest contact
  double distance = 0;         // m; negative: penetration depth
  body::Vec3 point{};          // world, between the two surfaces
};

class SelfCollision {
 public:
  // pairs touching within `touch_distance` (m) in the model's reference (rest) pose are excluded
  explicit SelfCollision(const body::BodyModelPtr& model, double touch_distance = 0.001);

  const std::vector<ExcludedPair>& excluded() const { return excluded_; }
  std::size_t pair_count() const { return pairs_.size(); }  // geom pairs tested per pose
  // the link (the body a rigid group of bodies hangs from) of a body
  int link_of(int body) const { return link_[static_cast<std::size_t>(body)]; }

  // Link pairs of the posed state nearer than `clearance` (m; 0 = touching or penetrating), the
  // nearest contact of each pair, into `out` (cleared first). Allocation-free once `out` has grown.
  void find(const body::BodyState& state, double clearance, std::vector<BodyContact>& out) const;

 private:
  struct GeomPair {
    int a = -1, b = -1;  // geom ids, type(a) <= type(b) as the pair functions want
    int link_a = -1, link_b = -1;
  };
  std::vector<int> link_;
  std::vector<GeomPair> pairs_;
  std::vector<ExcludedPair> excluded_;
};

}  // namespace kme::analysis
