// fixed_feet.cpp - the root's motion from a fixed stance foot, mj_inverse, the ground wrench shared
// among the feet, the ZMP.
#include "kme/analysis/fixed_feet.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

namespace kme::analysis {

namespace {

using Mat6 = Eigen::Matrix<double, 6, 6>;
using Vec6 = Eigen::Matrix<double, 6, 1>;

// the most level foot among those touching: its sole's up direction nearest to world z
int most_level_foot(const body::BodyState& state, const body::SupportPolygon& support) {
  int best = -1;
  double best_z = -2;
  for (int f : support.feet) {
    const body::FootGeoms& foot = state.body().feet()[static_cast<std::size_t>(f)];
    const body::Mat3 r = state.body_rotation(foot.body);
    const auto& l = foot.sole_up;
    const double z = r[6] * l[0] + r[7] * l[1] + r[8] * l[2];
    if (z > best_z) {
      best_z = z;
      best = f;
    }
  }
  return best;
}

// the middle of a foot's sole on the ground
body::Point2 sole_centre(const mjData* d, const body::FootGeoms& foot) {
  body::Point2 c;
  for (int g : foot.geoms) {
    c.x += d->geom_xpos[3 * g];
    c.y += d->geom_xpos[3 * g + 1];
  }
  const double n = foot.geoms.empty() ? 1.0 : static_cast<double>(foot.geoms.size());
  if (foot.geoms.empty()) {
    c.x = d->xpos[3 * foot.body];
    c.y = d->xpos[3 * foot.body + 1];
  }
  return {c.x / n, c.y / n};
}

}  // namespace

FixedFeetDynamics::FixedFeetDynamics(body::BodyModelPtr model) : body_(std::move(model)) {
  m_ = mj_copyModel(nullptr, body_->model());
  // rigid-body dynamics only: no contacts, limits, equalities, no damping or springs
  m_->opt.disableflags |= mjDSBL_CONSTRAINT | mjDSBL_CONTACT | mjDSBL_PASSIVE | mjDSBL_EQUALITY | mjDSBL_LIMIT;
  d_ = mj_makeData(m_);
  const int nv = m_->nv;
  jac_.resize(6 * static_cast<std::size_t>(nv));
  qacc_.resize(static_cast<std::size_t>(nv));
  qfrc_.resize(static_cast<std::size_t>(nv));
  for (int j = 0; j < m_->njnt; ++j)
    if (m_->jnt_type[j] == mjJNT_FREE && m_->jnt_qposadr[j] == body_->root_qpos()) root_dof_ = m_->jnt_dofadr[j];
  // the gravity field as mj_objectAcceleration reports it for a body at rest
  const auto ref = body_->reference_qpos();
  std::copy(ref.begin(), ref.end(), d_->qpos);
  mju_zero(d_->qvel, nv);
  mju_zero(d_->qacc, nv);
  mj_kinematics(m_, d_);
  mj_comPos(m_, d_);
  mj_comVel(m_, d_);
  mj_rnePostConstraint(m_, d_);
  const int probe = body_->root_body() > 0 ? body_->root_body() : 0;
  mj_objectAcceleration(m_, d_, mjOBJ_BODY, probe, gravity_acc_, 0);
}

FixedFeetDynamics::~FixedFeetDynamics() {
  mj_deleteData(d_);
  mj_deleteModel(m_);
}

std::vector<double> FixedFeetDynamics::joint_inertia() const {
  mjData* d = mj_makeData(m_);
  const auto ref = body_->reference_qpos();
  std::copy(ref.begin(), ref.end(), d->qpos);
  mj_kinematics(m_, d);
  mj_comPos(m_, d);
  mj_crb(m_, d);
  std::vector<double> out(body_->joint_count());
  for (std::size_t i = 0; i < out.size(); ++i) {
    const int dof = body_->joint(i).dof;
    out[i] = d->qM[m_->dof_Madr[dof]];
  }
  mj_deleteData(d);
  return out;
}

void FixedFeetDynamics::compute(const body::BodyState& state, const body::SupportPolygon& support,
                                std::span<const double> velocity, std::span<const double> acceleration,
                                DynamicsResult& out) {
  const body::BodyModel& b = *body_;
  const int nv = m_->nv;
  const std::size_t n = b.joint_count();
  out.torque.assign(n, 0.0);
  out.grounded = root_dof_ < 0;
  out.normal_force = 0;
  out.zmp = {};
  out.zmp_margin = -std::numeric_limits<double>::infinity();
  out.stance_foot = -1;
  std::fill(root_v_, root_v_ + 6, 0.0);
  std::fill(root_a_, root_a_ + 6, 0.0);

  // the pose, and the joints' velocities and accelerations in model terms
  const auto q = state.qpos();
  std::copy(q.begin(), q.end(), d_->qpos);
  mju_zero(d_->qvel, nv);
  std::fill(qacc_.begin(), qacc_.end(), 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const body::JointMap& j = b.joint(i);
    d_->qvel[j.dof] = i < velocity.size() && std::isfinite(velocity[i]) ? j.sign * velocity[i] : 0.0;
    qacc_[static_cast<std::size_t>(j.dof)] = i < acceleration.size() && std::isfinite(acceleration[i]) ? j.sign * acceleration[i] : 0.0;
  }
  for (const body::ModelFollower& f : b.model_followers()) {
    const int lead = b.joint(static_cast<std::size_t>(f.leader)).dof;
    d_->qvel[f.dof] = f.ratio * d_->qvel[lead];
    qacc_[static_cast<std::size_t>(f.dof)] = f.ratio * qacc_[static_cast<std::size_t>(lead)];
  }

  // a free root moves so that the stance foot stays still: J_root v_root = -J_joints qdot, and
  // J_root a_root = -(J_joints qddot + Jdot qdot), Jdot qdot being the foot's acceleration at qddot = 0
  const int stance = root_dof_ >= 0 ? most_level_foot(state, support) : -1;
  if (stance >= 0) {
    const int foot = b.feet()[static_cast<std::size_t>(stance)].body;
    mj_kinematics(m_, d_);
    mj_comPos(m_, d_);
    mj_comVel(m_, d_);
    // rows: angular (3), linear (3), as mj_objectAcceleration orders them
    mj_jacBody(m_, d_, jac_.data() + 3 * nv, jac_.data(), foot);
    Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> J(jac_.data(), 6, nv);
    const Eigen::Map<const Eigen::VectorXd> qd(d_->qvel, nv);
    const Eigen::Map<const Eigen::VectorXd> qdd(qacc_.data(), nv);
    const Mat6 Jr = J.block(0, root_dof_, 6, 6);
    const Eigen::PartialPivLU<Mat6> lu(Jr);
    const Vec6 v = lu.solve(-(J * qd));
    for (int k = 0; k < 6; ++k) d_->qvel[root_dof_ + k] = root_v_[k] = v[k];
    // the foot's acceleration with the joints not accelerating (velocity-product terms only)
    mj_comVel(m_, d_);
    mju_zero(d_->qacc, nv);
    mj_rnePostConstraint(m_, d_);
    double acc[6];
    mj_objectAcceleration(m_, d_, mjOBJ_BODY, foot, acc, 0);
    Vec6 bias;
    for (int k = 0; k < 6; ++k) bias[k] = acc[k] - gravity_acc_[k];
    const Vec6 a = lu.solve(-(J * qdd + bias));
    for (int k = 0; k < 6; ++k) qacc_[static_cast<std::size_t>(root_dof_ + k)] = root_a_[k] = a[k];
    out.grounded = true;
    out.stance_foot = stance;
  }

  // the generalized forces this motion needs
  std::copy(qacc_.begin(), qacc_.end(), d_->qacc);
  // sensors skipped: nothing here reads them (the Nao's accelerometer alone cost ~5 % of kme check)
  mj_inverseSkip(m_, d_, mjSTAGE_NONE, 1);
  std::copy(d_->qfrc_inverse, d_->qfrc_inverse + nv, qfrc_.begin());

  if (stance >= 0) {
    // the ground's wrench: force f (world) and moment about the root's origin
    const double* f = d_->qfrc_inverse + root_dof_;
    const double* tl = d_->qfrc_inverse + root_dof_ + 3;
    const int rb = b.root_body();
    const double* R = d_->xmat + 9 * rb;
    const double nr[3] = {R[0] * tl[0] + R[1] * tl[1] + R[2] * tl[2], R[3] * tl[0] + R[4] * tl[1] + R[5] * tl[2],
                          R[6] * tl[0] + R[7] * tl[1] + R[8] * tl[2]};
    const double* p = d_->qpos + b.root_qpos();
    const double gz = support.ground_z;
    const double r[3] = {p[0], p[1], p[2] - gz};  // from O = (0, 0, ground) to the root
    // moment about O: n_O = n_root + r x f
    const double nO[3] = {nr[0] + r[1] * f[2] - r[2] * f[1], nr[1] + r[2] * f[0] - r[0] * f[2],
                          nr[2] + r[0] * f[1] - r[1] * f[0]};
    out.normal_force = f[2];
    const bool pushes = f[2] > 1e-9;
    if (pushes) {
      out.zmp = {-nO[1] / f[2], nO[0] / f[2]};
      out.zmp_margin = body::signed_distance(support.hull, out.zmp);
    }
    // share the wrench among the feet on the ground: by where the ZMP lies between them
    const auto& feet = support.feet;
    std::vector<body::Point2> centre(feet.size());
    std::vector<double> w(feet.size(), feet.empty() ? 0.0 : 1.0 / static_cast<double>(feet.size()));
    for (std::size_t k = 0; k < feet.size(); ++k) centre[k] = sole_centre(d_, b.feet()[static_cast<std::size_t>(feet[k])]);
    if (feet.size() == 2 && pushes) {
      const double ux = centre[1].x - centre[0].x, uy = centre[1].y - centre[0].y;
      const double len2 = ux * ux + uy * uy;
      const double s = len2 > 0 ? std::clamp(((out.zmp.x - centre[0].x) * ux + (out.zmp.y - centre[0].y) * uy) / len2, 0.0, 1.0) : 0.5;
      w = {1 - s, s};
    }
    // each foot: its share of the force at its own centre of pressure (the ZMP moved with it), and
    // its share of the moment about the vertical; without a push, shares of the wrench about O
    body::Point2 mean{};
    for (std::size_t k = 0; k < feet.size(); ++k) {
      mean.x += w[k] * centre[k].x;
      mean.y += w[k] * centre[k].y;
    }
    const double nz_zmp = pushes ? nO[2] + (0 - out.zmp.x) * f[1] - (0 - out.zmp.y) * f[0] : 0.0;
    for (std::size_t k = 0; k < feet.size(); ++k) {
      const int foot = b.feet()[static_cast<std::size_t>(feet[k])].body;
      double force[3] = {w[k] * f[0], w[k] * f[1], w[k] * f[2]};
      double point[3], torque[3];
      if (pushes) {
        point[0] = centre[k].x + out.zmp.x - mean.x;
        point[1] = centre[k].y + out.zmp.y - mean.y;
        point[2] = gz;
        torque[0] = torque[1] = 0;
        torque[2] = w[k] * nz_zmp;
      } else {
        point[0] = point[1] = 0;
        point[2] = gz;
        for (int i = 0; i < 3; ++i) torque[i] = w[k] * nO[i];
      }
      // the joints' forces are what the ground does not give: subtract its generalized force
      std::vector<double>& target = qfrc_;
      for (double& x : force) x = -x;
      for (double& x : torque) x = -x;
      mj_applyFT(m_, d_, force, torque, point, foot, target.data());
    }
  }

  // per description joint, model followers and shared motors added to their motor
  for (std::size_t i = 0; i < n; ++i) out.torque[i] = qfrc_[static_cast<std::size_t>(b.joint(i).dof)];
  for (const body::ModelFollower& f : b.model_followers())
    out.torque[static_cast<std::size_t>(f.leader)] += f.ratio * qfrc_[static_cast<std::size_t>(f.dof)];
  for (std::size_t i = 0; i < n; ++i) out.torque[i] *= b.joint(i).sign;
  for (const body::SharedMotor& s : b.shared_motors()) {
    out.torque[static_cast<std::size_t>(s.dominant)] += s.sign * out.torque[static_cast<std::size_t>(s.follower)];
    out.torque[static_cast<std::size_t>(s.follower)] = 0;
  }
}

}  // namespace kme::analysis
