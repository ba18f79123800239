// state.cpp - BodyState: a kinematic pose of the body and what it answers.
#include "kme/body/state.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace kme::body {

BodyState::BodyState(BodyModelPtr model) : model_(std::move(model)) {
  d_ = mj_makeData(model_->model());
  const auto ref = model_->reference_qpos();
  std::copy(ref.begin(), ref.end(), d_->qpos);
  update();
}

BodyState::~BodyState() {
  if (d_) mj_deleteData(d_);
}

BodyState::BodyState(BodyState&& other) noexcept : model_(std::move(other.model_)), d_(std::exchange(other.d_, nullptr)) {}

BodyState& BodyState::operator=(BodyState&& other) noexcept {
  if (this != &other) {
    if (d_) mj_deleteData(d_);
    model_ = std::move(other.model_);
    d_ = std::exchange(other.d_, nullptr);
  }
  return *this;
}

void BodyState::update() {
  const mjModel* m = model();
  mj_kinematics(m, d_);
  mj_comPos(m, d_);
}

void BodyState::set_pose(std::span<const double> values) {
  const BodyModel& b = *model_;
  const auto ref = b.reference_qpos();
  // each joint: its value clamped, else the reference
  for (std::size_t i = 0; i < b.joint_count(); ++i) {
    const JointMap& j = b.joint(i);
    const double v = i < values.size() ? values[i] : NAN;
    d_->qpos[j.qpos] = std::isfinite(v) ? b.to_model(i, std::clamp(v, j.min, j.max)) : ref[static_cast<std::size_t>(j.qpos)];
  }
  // a follower takes its dominant's value
  for (const SharedMotor& s : b.shared_motors()) {
    const auto di = static_cast<std::size_t>(s.dominant), fi = static_cast<std::size_t>(s.follower);
    const double v = b.from_model(di, d_->qpos[b.joint(di).qpos]);
    const JointMap& f = b.joint(fi);
    d_->qpos[f.qpos] = b.to_model(fi, std::clamp(s.sign * v, f.min, f.max));
  }
  // model joints an equality ties to a description joint move with it
  for (const ModelFollower& f : b.model_followers())
    d_->qpos[f.qpos] = f.ratio * d_->qpos[b.joint(static_cast<std::size_t>(f.leader)).qpos];
  update();
}

void BodyState::set_root(const Vec3& position, const Quat& orientation) {
  const int adr = model_->root_qpos();
  if (adr < 0) return;
  double q[4] = {orientation[0], orientation[1], orientation[2], orientation[3]};
  mju_normalize4(q);
  for (int k = 0; k < 3; ++k) d_->qpos[adr + k] = position[static_cast<std::size_t>(k)];
  for (int k = 0; k < 4; ++k) d_->qpos[adr + 3 + k] = q[k];
  update();
}

void BodyState::set_qpos(std::span<const double> qpos) {
  const auto n = std::min(qpos.size(), static_cast<std::size_t>(model()->nq));
  std::copy(qpos.begin(), qpos.begin() + static_cast<std::ptrdiff_t>(n), d_->qpos);
  update();
}

std::vector<double> BodyState::pose() const {
  std::vector<double> out(model_->joint_count());
  pose(out);
  return out;
}

void BodyState::pose(std::span<double> out) const {
  for (std::size_t i = 0; i < model_->joint_count() && i < out.size(); ++i)
    out[i] = model_->from_model(i, d_->qpos[model_->joint(i).qpos]);
}

std::span<const double> BodyState::qpos() const { return {d_->qpos, static_cast<std::size_t>(model()->nq)}; }

Vec3 BodyState::body_position(int body) const {
  const mjtNum* p = d_->xpos + 3 * body;
  return {p[0], p[1], p[2]};
}

Mat3 BodyState::body_rotation(int body) const {
  Mat3 r;
  std::copy(d_->xmat + 9 * body, d_->xmat + 9 * body + 9, r.begin());
  return r;
}

Quat BodyState::body_quaternion(int body) const {
  const mjtNum* q = d_->xquat + 4 * body;
  return {q[0], q[1], q[2], q[3]};
}

Vec3 BodyState::site_position(int site) const {
  const mjtNum* p = d_->site_xpos + 3 * site;
  return {p[0], p[1], p[2]};
}

Mat3 BodyState::site_rotation(int site) const {
  Mat3 r;
  std::copy(d_->site_xmat + 9 * site, d_->site_xmat + 9 * site + 9, r.begin());
  return r;
}

Vec3 BodyState::com() const {
  // body 0's subtree is every body; mj_comPos fills it
  const mjtNum* c = d_->subtree_com;
  return {c[0], c[1], c[2]};
}

Vec3 BodyState::to_root(const Vec3& world) const {
  const int r = model_->root_body();
  const mjtNum* x = d_->xpos + 3 * r;
  const mjtNum* R = d_->xmat + 9 * r;
  const double v[3] = {world[0] - x[0], world[1] - x[1], world[2] - x[2]};
  // R^T v
  return {R[0] * v[0] + R[3] * v[1] + R[6] * v[2], R[1] * v[0] + R[4] * v[1] + R[7] * v[2],
          R[2] * v[0] + R[5] * v[1] + R[8] * v[2]};
}

Vec3 BodyState::from_root(const Vec3& p) const {
  const int r = model_->root_body();
  const mjtNum* x = d_->xpos + 3 * r;
  const mjtNum* R = d_->xmat + 9 * r;
  return {x[0] + R[0] * p[0] + R[1] * p[1] + R[2] * p[2], x[1] + R[3] * p[0] + R[4] * p[1] + R[5] * p[2],
          x[2] + R[6] * p[0] + R[7] * p[1] + R[8] * p[2]};
}

void BodyState::point_jacobian(int body, const Vec3& point, double* jacp, double* jacr) const {
  const mjtNum p[3] = {point[0], point[1], point[2]};
  mj_jac(model(), d_, jacp, jacr, p, body);
}

void BodyState::com_jacobian(double* jacp) const {
  // mj_jacSubtreeCom of body 0 is the whole robot's; it only uses d's scratch stack
  mj_jacSubtreeCom(model(), d_, jacp, 0);
}

}  // namespace kme::body
