// Couplings of symmetric joints: setting the dominant joint sets its partner.
#pragma once

#include <vector>

#include "kme/robot.hpp"

namespace kme {

struct JointPair {
  int left = -1;   // joint index of the robot's left side (or the first of the pair)
  int right = -1;
  CouplingKind offered = CouplingKind::matching;  // what the description suggests
};

struct CouplingState {
  CouplingKind kind = CouplingKind::none;
  bool left_dominant = true;
};

class Couplings {
 public:
  Couplings() = default;
  // the pairs a robot offers, with its default couplings switched on
  explicit Couplings(const RobotDescription& robot);

  const std::vector<JointPair>& pairs() const { return pairs_; }
  const CouplingState& state(std::size_t pair) const { return states_.at(pair); }
  void set_state(std::size_t pair, CouplingState state) { states_.at(pair) = state; }
  // pair containing joint j, or -1
  int pair_of(int joint) const;
  // true if joint j follows a partner in an active coupling
  bool is_follower(int joint) const;

  // set joint j to v in `values` (wire order); when j is the dominant joint of an active
  // coupling the partner follows (same sign or negated), clamped to the partner's limits.
  // returns the indices of the joints that changed besides j
  std::vector<int> set_joint(const RobotDescription& robot, std::vector<double>& values, int j, double v) const;
  // re-apply every active coupling from its dominant joint
  void apply_all(const RobotDescription& robot, std::vector<double>& values) const;

 private:
  std::vector<JointPair> pairs_;
  std::vector<CouplingState> states_;
};

}  // namespace kme
