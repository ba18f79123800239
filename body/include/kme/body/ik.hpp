// kme/body/ik.hpp - Cartesian posing: damped least-squares inverse kinematics on the model's
// Jacobians (in the manner of mink and mjctrl), kinematics only.
//
// Tasks in priority order, each solved in the null space of the ones before:
//   1. pinned bodies keep their position and orientation: both feet with keep_feet, or any body
//      named in `pinned` (a foot pinned alone); the root then floats (its free joint moves), so
//      the body rides on its feet;
//   2. the targets (a point of a body to a position, optionally the body to an orientation) and,
//      with keep_com, the centre of mass' projection over the support polygon (active only where
//      the margin would fall below com_margin);
//   3. the posture: the start pose, so joints no task needs do not move.
// Joint limits are enforced every iteration (a joint at its limit stops pushing on it), locked
// joints and the followers of shared motors are not variables of their own. Couplings and the
// mirror mode are the caller's: it passes them as ties (follower = sign * dominant), which the
// solver keeps exactly; it moves only what it is asked to.
//
// Frames: targets are in the root body's frame at the start pose. With keep_feet or keep_com the
// start pose first rests on the ground (balance.hpp), so "down" is the ground's normal.
#pragma once

#include <cmath>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "kme/body/state.hpp"

namespace kme::body {

struct IkTarget {
  int body = -1;
  Vec3 point{};      // the point that moves, in the body's frame (0 = its origin; a site's offset)
  Vec3 position{};   // where it should go, root frame (m)
  std::optional<Quat> orientation;  // the body's orientation, root frame
  double weight = 1;
};

// a target for a body or a site of the model by name, at `position` (root frame); nullopt + message
// naming the bodies when there is no such body or site
std::optional<IkTarget> make_target(const BodyModel& model, std::string_view name, const Vec3& position,
                                    std::string* error);

struct IkOptions {
  bool keep_feet = false;      // both (every) feet keep their pose; the root floats
  bool keep_com = false;       // the CoM stays over the support polygon (implies keep_feet)
  std::vector<int> pinned;     // more bodies that keep their pose
  // feet (bodies) keep_feet leaves free, e.g. the foot being dragged; keep_com then keeps the CoM
  // over the polygon of the feet that stay
  std::vector<int> free_feet;
  std::vector<bool> locked;    // per description joint: stays at its start value
  // joints tied to others by the caller (the editor's couplings and mirror mode): follower =
  // sign * dominant, description joints. The follower is no variable of its own; the dominant
  // keeps both within their limits. Ties on joints that share a motor are ignored.
  std::vector<SharedMotor> ties;
  int max_iterations = 100;
  double tolerance = 1e-5;     // m and rad: converged
  double damping = 1e-2;       // lambda of the damped pseudo-inverses
  double max_step = 0.25;      // rad (m for slide joints) per iteration and joint
  double posture_gain = 0.1;   // pull towards the start pose in the remaining null space
  double com_margin = 0.015;   // m the CoM keeps inside the support polygon's edge
};

struct IkResult {
  std::vector<double> pose;                 // description values (wire order)
  std::vector<double> position_errors;      // per target, m
  std::vector<double> orientation_errors;   // per target, rad (0 without an orientation)
  double error = 0;                         // the largest position error, m
  double pin_error = 0;                     // the largest drift of a pinned body, m or rad
  double com_margin = NAN;                  // with keep_com: the result's stability margin, m
  int iterations = 0;
  bool converged = false;                   // every task within the tolerance
};

// Reusable: allocates at construction and at the first solve with a given task size; one per
// thread.
class IkSolver {
 public:
  explicit IkSolver(BodyModelPtr model);
  ~IkSolver();
  IkSolver(const IkSolver&) = delete;
  IkSolver& operator=(const IkSolver&) = delete;

  // start: description values (NaN = the reference pose's)
  IkResult solve(std::span<const double> start, std::span<const IkTarget> targets, const IkOptions& options);

  // the pose of the last solve (root placement included), e.g. to draw it
  const BodyState& state() const { return state_; }

 private:
  struct Work;
  BodyState state_;
  std::unique_ptr<Work> work_;
};

}  // namespace kme::body
