// kme/body/state.hpp - one pose of a body: MuJoCo data posed by kinematics only (mj_kinematics +
// mj_comPos, no physics), and what it answers: where bodies are, Jacobians, the centre of mass.
//
// A BodyState is mutable and not thread-safe; make one per thread or view (they share the model).
// Coordinates are the model's world frame. For a free-floating robot the root sits at the origin,
// upright, unless set_root() or set_qpos() says otherwise, so the world frame is the root frame.
#pragma once

#include <array>
#include <span>
#include <vector>

#include "kme/body/model.hpp"

namespace kme::body {

using Vec3 = std::array<double, 3>;
using Mat3 = std::array<double, 9>;  // row-major, as MuJoCo's xmat
using Quat = std::array<double, 4>;  // w, x, y, z

class BodyState {
 public:
  explicit BodyState(BodyModelPtr model);
  ~BodyState();
  BodyState(const BodyState&) = delete;
  BodyState& operator=(const BodyState&) = delete;
  BodyState(BodyState&& other) noexcept;
  BodyState& operator=(BodyState&& other) noexcept;

  const BodyModel& body() const { return *model_; }
  const BodyModelPtr& body_ptr() const { return model_; }
  const mjModel* model() const { return model_->model(); }
  const mjData* data() const { return d_; }
  mjData* data() { return d_; }

  // Poses the body from description values (wire order; a NaN or missing value keeps the
  // reference pose's), each clamped to its joint's limits; a joint sharing a motor follows its
  // dominant. Computes the kinematics. The root keeps its placement.
  void set_pose(std::span<const double> values);
  // a free root's placement in the world (no effect on a fixed base); computes the kinematics
  void set_root(const Vec3& position, const Quat& orientation);
  // the whole MuJoCo qpos (e.g. a simulator's state, root included); computes the kinematics
  void set_qpos(std::span<const double> qpos);
  // after changing data()->qpos directly
  void update();

  // description values of the current qpos
  std::vector<double> pose() const;
  void pose(std::span<double> out) const;
  std::span<const double> qpos() const;

  // --- what the pose answers (world frame) ---
  Vec3 body_position(int body) const;
  Mat3 body_rotation(int body) const;
  Quat body_quaternion(int body) const;
  Vec3 site_position(int site) const;
  Mat3 site_rotation(int site) const;
  Vec3 com() const;  // whole robot
  // the root body's frame: a world point in root coordinates and back
  Vec3 to_root(const Vec3& world) const;
  Vec3 from_root(const Vec3& root) const;
  // 3 x nv Jacobians (row-major) of a world point moving with `body`; jacr may be null
  void point_jacobian(int body, const Vec3& point, double* jacp, double* jacr) const;
  void com_jacobian(double* jacp) const;  // 3 x nv of the whole robot's centre of mass

 private:
  BodyModelPtr model_;
  mjData* d_ = nullptr;
};

}  // namespace kme::body
