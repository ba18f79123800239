// kme/analysis/fixed_feet.hpp - inverse dynamics of a pose in motion with its feet fixed on the
// ground: the torque each motor must give and the zero moment point (ZMP).
//
// The joints move with the trajectory's analytic velocities and accelerations. A free-floating
// robot stands on its feet: the most level foot touching the ground does not move (its twist and
// its acceleration are zero), which gives the root's velocity and acceleration; mj_inverse then
// gives the generalized forces, whose root part is the wrench the ground must supply. Its zero
// moment point is the ZMP. The wrench is shared among the feet touching the ground by where the ZMP
// lies between them (all of it on one foot in single support); each foot's share acts at its own
// sole, and the joint torques are what remains. A fixed base needs no ground: the torques are
// mj_inverse's.
//
// Passive forces (the model's joint damping, which stands for the motor's speed limit in the
// simulator) and constraints (contacts, limits, equalities) are left out; rotor inertia (armature)
// is in. Joints sharing one motor: their torques add up on the dominant joint's motor.
#pragma once

#include <limits>
#include <span>
#include <vector>

#include "kme/body/balance.hpp"
#include "kme/body/state.hpp"

namespace kme::analysis {

struct DynamicsResult {
  // N m per description joint (wire order): what its motor must give; a joint whose motor drives
  // another joint too (a shared motor) carries both, the follower 0
  std::vector<double> torque;
  bool grounded = false;     // a free root stands on a foot (a fixed base: true)
  double normal_force = 0;   // N the ground must push up with (free root)
  body::Point2 zmp{};        // world, on the ground
  double zmp_margin = -std::numeric_limits<double>::infinity();  // m to the polygon's edge, > 0 inside
  int stance_foot = -1;      // index into BodyModel::feet() of the foot held still
};

class FixedFeetDynamics {
 public:
  explicit FixedFeetDynamics(body::BodyModelPtr model);
  ~FixedFeetDynamics();
  FixedFeetDynamics(const FixedFeetDynamics&) = delete;
  FixedFeetDynamics& operator=(const FixedFeetDynamics&) = delete;

  // `state`: the pose, standing (body::rest_on_ground) - its root placement is used as it is;
  // `support`: its support polygon; velocity, acceleration: per description joint (rad/s, rad/s^2)
  void compute(const body::BodyState& state, const body::SupportPolygon& support, std::span<const double> velocity,
               std::span<const double> acceleration, DynamicsResult& out);

  // the joint-space inertia (armature included) of each description joint in the reference pose
  // with every other joint and the root held: kg m^2 (rad), kg (slide)
  std::vector<double> joint_inertia() const;

  // the root's 6 velocities and accelerations of the last compute() (free root; MuJoCo's order)
  std::span<const double> root_velocity() const { return {root_v_, 6}; }
  std::span<const double> root_acceleration() const { return {root_a_, 6}; }

 private:
  body::BodyModelPtr body_;
  mjModel* m_ = nullptr;  // a copy without constraints and passive forces
  mjData* d_ = nullptr;
  int root_dof_ = -1;
  double gravity_acc_[6] = {};  // what mj_objectAcceleration reports at rest: the gravity field
  double root_v_[6] = {}, root_a_[6] = {};
  std::vector<double> jac_, qacc_, qfrc_;
};

}  // namespace kme::analysis
