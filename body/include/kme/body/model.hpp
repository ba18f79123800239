// kme/body/model.hpp - a robot's body: the physics model its description names (<model>, MJCF or
// URDF through MuJoCo 2.2.2), with the description's joints mapped into it.
//
// Like MuJoCo's own mjModel a BodyModel is immutable once loaded and shared (shared_ptr<const>);
// every pose lives in a BodyState (state.hpp), one per thread or view. Loading returns nullptr and
// a message naming the file and the reason, never throws.
#pragma once

#include <array>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <mujoco/mujoco.h>

#include "kme/robot.hpp"

namespace kme::body {

// one joint of the description in the model: model value = offset + sign * description value
struct JointMap {
  int joint = -1;  // MuJoCo joint id (hinge or slide)
  int qpos = -1;   // its qpos address
  int dof = -1;    // its dof address
  int body = -1;   // the body it moves
  int sign = +1;
  double offset = 0;
  double min = 0, max = 0;  // limits in description values: the description's, within the model's range
};

// two joints driven by one motor (a mechanical <DefaultCoupling>): follower = sign * dominant
struct SharedMotor {
  int dominant = -1, follower = -1;  // description joint indices
  int sign = +1;
};

// a model joint the description lacks that a joint equality constraint ties to one of its joints
// (the Nao model's RHipYawPitch for the 25-joint nao-v6): model value = ratio * the leader's model
// value. Poses, the IK and the simulator move it with its leader.
struct ModelFollower {
  int joint = -1, qpos = -1, dof = -1;  // the model joint
  int leader = -1;                      // description joint index
  double ratio = 1;
};

// a foot for the support polygon: a body and the geoms that are its sole
struct FootGeoms {
  std::string name;  // the body's name in the model
  int body = -1;
  std::vector<int> geoms;
  // the ground's normal in the foot body's frame when the foot is flat (the model's flat pose)
  std::array<double, 3> sole_up{0, 0, 1};
};

class BodyModel {
 public:
  // The description's physics model (robot.model_file), its joints mapped by name (<modelJoint>),
  // feet from <Foot> (or the model's geoms named *sole*, else bodies named *foot*), shared motors
  // from mechanical <DefaultCoupling>s. nullptr + message when the description names no model, the
  // file does not load, or a joint is not a hinge/slide joint of the model.
  static std::shared_ptr<const BodyModel> load(const RobotDescription& robot, std::string* error);

  ~BodyModel();
  BodyModel(const BodyModel&) = delete;
  BodyModel& operator=(const BodyModel&) = delete;

  const mjModel* model() const { return m_; }
  const RobotDescription& robot() const { return robot_; }

  // --- joints (description wire order) ---
  std::size_t joint_count() const { return joints_.size(); }
  const JointMap& joint(std::size_t i) const { return joints_[i]; }
  double to_model(std::size_t i, double value) const { return joints_[i].offset + joints_[i].sign * value; }
  double from_model(std::size_t i, double q) const { return (q - joints_[i].offset) * joints_[i].sign; }
  const std::vector<SharedMotor>& shared_motors() const { return shared_; }
  const std::vector<ModelFollower>& model_followers() const { return followers_; }
  // description joint of a MuJoCo joint id, -1 if it is none of the description's
  int joint_of_model_joint(int mj_joint) const;

  // --- bodies ---
  // the robot's root body (the top of the tree that holds its joints): targets and `kme ik`
  // coordinates are in its frame; root_qpos() is the qpos address of its free joint, -1 when the
  // model fixes it to the world
  int root_body() const { return root_body_; }
  int root_qpos() const { return root_qpos_; }
  int body_id(std::string_view name) const;  // -1 if none
  int site_id(std::string_view name) const;  // -1 if none
  std::string body_name(int body) const;
  // the chain of a body: the description chain of the nearest description joint at or above it
  // (-1 above every joint, e.g. the root)
  int chain_of_body(int body) const;
  const std::vector<FootGeoms>& feet() const { return feet_; }
  double total_mass() const { return total_mass_; }

  // The qpos every pose starts from: the description's rest pose, joints the description lacks
  // at the model's keyframe "rest" (else its first keyframe, else qpos0), a free root at the origin
  // upright.
  std::span<const double> reference_qpos() const { return reference_; }
  // The qpos in which the feet count as flat: every joint at the model's qpos0 value (zero), the
  // root at the origin upright.
  std::span<const double> flat_qpos() const { return flat_; }

 private:
  BodyModel() = default;
  mjModel* m_ = nullptr;
  RobotDescription robot_;
  std::vector<JointMap> joints_;
  std::vector<int> joint_of_mj_;  // per MuJoCo joint
  std::vector<int> chain_of_body_;
  std::vector<SharedMotor> shared_;
  std::vector<ModelFollower> followers_;
  std::vector<FootGeoms> feet_;
  std::vector<double> reference_, flat_;
  int root_body_ = -1, root_qpos_ = -1;
  double total_mass_ = 0;

  friend struct ModelLoader;
};

using BodyModelPtr = std::shared_ptr<const BodyModel>;

// MuJoCo loads a model and fills an error text on failure: nullptr and "<path>: <reason>"
mjModel* load_mujoco_model(const std::string& path, std::string* error);

}  // namespace kme::body
