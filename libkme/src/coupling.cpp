#include "kme/coupling.hpp"

namespace kme {

Couplings::Couplings(const RobotDescription& robot) {
  // offered pairs from the description, each pair once, left side first
  auto add_pair = [&](int a, int b, CouplingKind offered) {
    for (const auto& p : pairs_)
      if ((p.left == a && p.right == b) || (p.left == b && p.right == a)) return;
    const auto& name_b = robot.joints[b].name;
    const auto& name_a = robot.joints[a].name;
    if (!name_b.empty() && name_b[0] == 'L' && (name_a.empty() || name_a[0] != 'L')) std::swap(a, b);
    pairs_.push_back({a, b, offered});
    states_.push_back({});
  };
  for (std::size_t i = 0; i < robot.joints.size(); ++i) {
    const auto& j = robot.joints[i];
    if (j.coupling_partner.empty()) continue;
    int p = robot.index_of(j.coupling_partner);
    if (p >= 0) add_pair(static_cast<int>(i), p, j.coupling_kind);
  }
  // defaults (Nao: HipYawPitch) are switched on
  for (const auto& d : robot.default_couplings) {
    add_pair(d.left, d.right, d.kind);
    // the pair holding both joints (a joint may be offered with another partner too)
    std::size_t k = 0;
    while (!((pairs_[k].left == d.left && pairs_[k].right == d.right) ||
             (pairs_[k].left == d.right && pairs_[k].right == d.left)))
      ++k;
    bool flipped = pairs_[k].left != d.left;
    states_[k] = {d.kind, flipped ? !d.left_dominant : d.left_dominant};
  }
}

int Couplings::pair_of(int joint) const {
  for (std::size_t k = 0; k < pairs_.size(); ++k)
    if (pairs_[k].left == joint || pairs_[k].right == joint) return static_cast<int>(k);
  return -1;
}

bool Couplings::is_follower(int joint) const {
  int k = pair_of(joint);
  if (k < 0 || states_[k].kind == CouplingKind::none) return false;
  int dominant = states_[k].left_dominant ? pairs_[k].left : pairs_[k].right;
  return dominant != joint;
}

std::vector<int> Couplings::set_joint(const RobotDescription& robot, std::vector<double>& values, int j,
                                      double v) const {
  values.at(j) = v;
  int k = pair_of(j);
  if (k < 0 || states_[k].kind == CouplingKind::none) return {};
  const auto& pair = pairs_[k];
  int dominant = states_[k].left_dominant ? pair.left : pair.right;
  if (dominant != j) return {};
  int follower = dominant == pair.left ? pair.right : pair.left;
  double follow = states_[k].kind == CouplingKind::mirrored ? -v : v;
  values.at(follower) = robot.joints[follower].clamp(follow);
  return {follower};
}

void Couplings::apply_all(const RobotDescription& robot, std::vector<double>& values) const {
  for (std::size_t k = 0; k < pairs_.size(); ++k) {
    if (states_[k].kind == CouplingKind::none) continue;
    int dominant = states_[k].left_dominant ? pairs_[k].left : pairs_[k].right;
    set_joint(robot, values, dominant, values.at(dominant));
  }
}

}  // namespace kme
