// mujoco_sim.cpp - MujocoSim: a robot description's physics model in MuJoCo 2.2.2.
//
// Internally free functions on (const mjModel*, mjData*); the class holds indices and command
// state. The model is a copy of the body layer's, treated as immutable except for the fields that
// implement stiffness (actuator gainprm[0], biasprm[1], forcerange and the joint's dof_damping).
#include "kme/sim/mujoco_sim.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "kme/body/balance.hpp"
#include "kme/body/geometry.hpp"
#include "kme/body/state.hpp"

namespace kme::sim {
namespace {

// Stiffness: the <position> servo force is kp*(ctrl - q), clipped to forcerange. Scaling kp and
// the range by s gives s * (servo at stiffness 1); the joint damping goes from the limp value to
// the powered one (the motor's back-EMF braking only exists while it is driven).
void scale_servo(mjModel* m, int a, int dof, double kp, double effort, double on, double off, double s) {
  m->actuator_gainprm[a * mjNGAIN + 0] = s * kp;
  m->actuator_biasprm[a * mjNBIAS + 1] = -s * kp;
  m->actuator_forcerange[a * 2 + 0] = -s * effort;
  m->actuator_forcerange[a * 2 + 1] = s * effort;
  m->dof_damping[dof] = off + s * (on - off);
}

// body z axis dotted with world z, from a unit quaternion (w, x, y, z)
double up_cosine(const mjtNum* q) { return 1.0 - 2.0 * (q[1] * q[1] + q[2] * q[2]); }

// PD torque of a person's hand on one dof, limited for stability of the explicit force:
// gain <= 0.25 M/dt^2 and damping <= 0.5 M/dt with M the dof's inertia (incl. armature).
double hand_torque(const mjModel* m, const mjData* d, int dof, double angle, double q, double qd, double strength) {
  const double dt = m->opt.timestep;
  const double mii = d->qM[m->dof_Madr[dof]];
  const double k = std::min(strength * MujocoSim::kHandGain, 0.25 * mii / (dt * dt));
  const double kd = std::min(strength * MujocoSim::kHandDamping, 0.5 * mii / dt);
  const double limit = strength * MujocoSim::kHandMaxTorque;
  return std::clamp(k * (angle - q) - kd * qd, -limit, limit);
}

// the first force-limited <position> actuator driving joint jid, -1 if none
int servo_actuator(const mjModel* m, int jid) {
  for (int a = 0; a < m->nu; ++a)
    if (m->actuator_trntype[a] == mjTRN_JOINT && m->actuator_trnid[2 * a] == jid &&
        m->actuator_biastype[a] == mjBIAS_AFFINE && m->actuator_forcelimited[a])
      return a;
  return -1;
}

int first_sensor(const mjModel* m, int type, const char* preferred) {
  const int named = mj_name2id(m, mjOBJ_SENSOR, preferred);
  if (named >= 0 && m->sensor_type[named] == type) return m->sensor_adr[named];
  for (int s = 0; s < m->nsensor; ++s)
    if (m->sensor_type[s] == type) return m->sensor_adr[s];
  return -1;
}

// "l_fsr_fl" -> "fsr.l.fl"; any other touch sensor -> "touch.<name>"
std::string touch_name(const std::string& name) {
  if (name.size() > 6 && (name[0] == 'l' || name[0] == 'r') && name.compare(1, 5, "_fsr_") == 0)
    return "fsr." + name.substr(0, 1) + "." + name.substr(6);
  return "touch." + name;
}

}  // namespace

struct SimLoader {
  MujocoSim& s;
  std::string error;

  bool fail(std::string message) {
    error = std::move(message);
    return false;
  }

  MujocoSim::Servo servo(int jid, int a) const {
    const mjModel* m = s.m_;
    MujocoSim::Servo sv;
    sv.actuator = a;
    sv.joint = jid;
    sv.qpos = m->jnt_qposadr[jid];
    sv.dof = m->jnt_dofadr[jid];
    sv.kp = m->actuator_gainprm[a * mjNGAIN];
    sv.effort = m->actuator_forcerange[2 * a + 1];
    sv.damping_on = m->dof_damping[sv.dof];
    // user[0] = limp damping (nao.xml); without it the damping does not depend on stiffness
    sv.damping_off = m->nuser_jnt >= 1 ? std::clamp(m->jnt_user[jid * m->nuser_jnt], 0.0, sv.damping_on) : sv.damping_on;
    return sv;
  }

  bool servos() {
    const body::BodyModel& b = *s.body_;
    const mjModel* m = s.m_;
    const RobotDescription& r = b.robot();
    for (std::size_t i = 0; i < b.joint_count(); ++i) {
      const int jid = b.joint(i).joint;
      const int a = servo_actuator(m, jid);
      if (a < 0)
        return fail("joint '" + r.joints[i].name + "' has no force-limited <position> actuator in the model " +
                    r.model_file + " (kme robot import writes a model with one per joint)");
      s.names_.push_back(r.joints[i].name);
      s.servo_.push_back(servo(jid, a));
      s.lo_.push_back(b.joint(i).min);
      s.hi_.push_back(b.joint(i).max);
    }
    // actuated joints the description lacks stay at the reference pose, stiff
    const auto ref = b.reference_qpos();
    for (int jid = 0; jid < m->njnt; ++jid) {
      if (b.joint_of_model_joint(jid) >= 0) continue;
      const int a = servo_actuator(m, jid);
      if (a < 0) continue;
      s.extra_.push_back(servo(jid, a));
      s.extra_rest_.push_back(ref[static_cast<std::size_t>(m->jnt_qposadr[jid])]);
      s.extra_leader_.push_back(-1);
      s.extra_ratio_.push_back(1.0);
      for (const body::ModelFollower& f : b.model_followers())
        if (f.joint == jid) {
          s.extra_leader_.back() = f.leader;
          s.extra_ratio_.back() = f.ratio;
        }
    }
    s.follower_of_.assign(s.names_.size(), -1);
    for (std::size_t k = 0; k < b.shared_motors().size(); ++k)
      s.follower_of_[static_cast<std::size_t>(b.shared_motors()[k].follower)] = static_cast<int>(k);
    return true;
  }

  void sensors() {
    const mjModel* m = s.m_;
    s.acc_adr_ = first_sensor(m, mjSENS_ACCELEROMETER, "imu_acc");
    s.gyro_adr_ = first_sensor(m, mjSENS_GYRO, "imu_gyro");
    auto& names = s.sensor_names_;
    if (s.has_imu()) names.insert(names.end(), {"accel.x", "accel.y", "accel.z", "gyro.x", "gyro.y", "gyro.z"});
    if (s.body_->root_qpos() >= 0) names.insert(names.end(), {"angle.x", "angle.y"});
    for (int k = 0; k < m->nsensor; ++k) {
      if (m->sensor_type[k] != mjSENS_TOUCH) continue;
      s.touch_adr_.push_back(m->sensor_adr[k]);
      const char* n = mj_id2name(m, mjOBJ_SENSOR, k);
      names.push_back(touch_name(n ? n : "sensor" + std::to_string(k)));
    }
    names.insert(names.end(), {"sim.torso_height", "sim.fallen"});
    s.touch_.assign(s.touch_adr_.size(), 0.0);
  }

  // the standing rest state: the body layer's rest pose resting on its soles
  void rest_state() {
    const body::BodyModel& b = *s.body_;
    body::BodyState state(s.body_);
    std::vector<double> rest = b.robot().rest_pose();
    for (std::size_t i = 0; i < rest.size(); ++i) rest[i] = std::clamp(rest[i], s.lo_[i], s.hi_[i]);
    state.set_pose(rest);
    body::rest_on_ground(state);
    s.reset_qpos_.assign(state.qpos().begin(), state.qpos().end());
    s.rest_ = state.pose();
  }
};

std::unique_ptr<MujocoSim> MujocoSim::load(const RobotDescription& robot, std::string* error) {
  std::string why;
  auto body = body::BodyModel::load(robot, &why);
  if (!body) {
    if (error) *error = why;
    return nullptr;
  }
  return load(body, error);
}

std::unique_ptr<MujocoSim> MujocoSim::load(const body::BodyModelPtr& body, std::string* error) {
  auto fail = [&](const std::string& why) -> std::unique_ptr<MujocoSim> {
    if (error) *error = why;
    return nullptr;
  };
  if (!body) return fail("no body model");
  const RobotDescription& robot = body->robot();
  std::unique_ptr<MujocoSim> sim(new MujocoSim());
  sim->body_ = body;
  sim->m_ = mj_copyModel(nullptr, body->model());
  if (!sim->m_) return fail("cannot copy the physics model " + robot.model_file);
  // a timestep of 0 froze the physics silently, and 1e-7 s slowed a 100 Hz loop to 4 Hz
  const double step = sim->m_->opt.timestep;
  if (!(step >= 1e-4 && step <= 0.05)) {
    char text[160];
    std::snprintf(text, sizeof text, "the physics model's timestep is %g s; the simulator takes 0.0001 .. 0.05 s (MuJoCo's default is 0.002)", step);
    return fail(robot.model_file + ": " + text + " (<option timestep=...>)");
  }
  SimLoader loader{*sim, {}};
  if (!loader.servos()) return fail(loader.error);
  loader.sensors();
  loader.rest_state();

  const std::size_t n = sim->names_.size();
  sim->target_.assign(n, 0.0);
  sim->stiffness_.assign(n, 1.0);
  sim->q_.assign(n, 0.0);
  sim->qd_.assign(n, 0.0);
  sim->holds_.assign(n, Hold{});
  sim->d_ = mj_makeData(sim->m_);
  if (!sim->d_) return fail("mj_makeData failed");
  sim->reset();
  return sim;
}

MujocoSim::~MujocoSim() {
  if (d_) mj_deleteData(d_);
  if (m_) mj_deleteModel(m_);
}

int MujocoSim::index_of(std::string_view name) const {
  for (std::size_t i = 0; i < names_.size(); ++i)
    if (names_[i] == name) return static_cast<int>(i);
  return -1;
}

double MujocoSim::joint_min(int j) const { return lo_[static_cast<std::size_t>(j)]; }
double MujocoSim::joint_max(int j) const { return hi_[static_cast<std::size_t>(j)]; }
double MujocoSim::effort_limit(int j) const { return servo_[static_cast<std::size_t>(j)].effort; }

// --- commands ---

void MujocoSim::apply(const Servo& s, double stiffness, double ctrl) {
  scale_servo(m_, s.actuator, s.dof, s.strength * s.kp, s.strength * s.effort, s.damping * s.damping_on,
              s.damping * s.damping_off, stiffness);
  d_->ctrl[s.actuator] = ctrl;
}

// joint j's target and stiffness into its actuator, and into its follower's
void MujocoSim::apply_joint(int j) {
  const auto i = static_cast<std::size_t>(j);
  apply(servo_[i], stiffness_[i], body_->to_model(i, target_[i]));
  for (const body::SharedMotor& sm : body_->shared_motors()) {
    if (sm.dominant != j) continue;
    const auto f = static_cast<std::size_t>(sm.follower);
    target_[f] = std::clamp(sm.sign * target_[i], lo_[f], hi_[f]);
    stiffness_[f] = stiffness_[i];
    apply(servo_[f], stiffness_[f], body_->to_model(f, target_[f]));
  }
  // model joints the description lacks that an equality ties to this one (nao-v6's RHipYawPitch)
  for (std::size_t k = 0; k < extra_.size(); ++k)
    if (extra_leader_[k] == j) apply(extra_[k], stiffness_[i], extra_ratio_[k] * body_->to_model(i, target_[i]));
}

void MujocoSim::set_target(int j, double target) {
  if (j < 0 || j >= joint_count() || follower_of_[static_cast<std::size_t>(j)] >= 0 || !std::isfinite(target)) return;
  const auto i = static_cast<std::size_t>(j);
  target_[i] = std::clamp(target, lo_[i], hi_[i]);
  apply_joint(j);
}

void MujocoSim::set_targets(const double* targets) {
  if (!targets) return;
  for (int j = 0; j < joint_count(); ++j) set_target(j, targets[j]);
}

double MujocoSim::target(int j) const { return target_[static_cast<std::size_t>(j)]; }

void MujocoSim::set_stiffness(int j, double stiffness) {
  if (j < 0 || j >= joint_count() || follower_of_[static_cast<std::size_t>(j)] >= 0 || std::isnan(stiffness)) return;
  stiffness_[static_cast<std::size_t>(j)] = std::clamp(stiffness, 0.0, 1.0);
  apply_joint(j);
}

void MujocoSim::set_all_stiffness(double stiffness) {
  for (int j = 0; j < joint_count(); ++j) set_stiffness(j, stiffness);
}

double MujocoSim::stiffness(int j) const { return stiffness_[static_cast<std::size_t>(j)]; }

// --- hand of a person ---

void MujocoSim::set_external_hold(int j, double angle, double strength) {
  if (j < 0 || j >= joint_count() || !std::isfinite(angle) || !std::isfinite(strength)) return;
  if (strength <= 0.0) return clear_external_hold(j);
  const auto i = static_cast<std::size_t>(j);
  holds_[i] = Hold{true, body_->to_model(i, std::clamp(angle, lo_[i], hi_[i])), std::min(strength, 1.0)};
}

void MujocoSim::clear_external_hold(int j) {
  if (j < 0 || j >= joint_count()) return;
  holds_[static_cast<std::size_t>(j)] = Hold{};
  d_->qfrc_applied[servo_[static_cast<std::size_t>(j)].dof] = 0.0;
}

void MujocoSim::clear_external_holds() {
  for (int j = 0; j < joint_count(); ++j) clear_external_hold(j);
}

bool MujocoSim::has_external_hold(int j) const {
  return j >= 0 && j < joint_count() && holds_[static_cast<std::size_t>(j)].active;
}

void MujocoSim::apply_holds() {
  for (std::size_t j = 0; j < holds_.size(); ++j) {
    const Hold& h = holds_[j];
    if (!h.active) continue;
    const Servo& s = servo_[j];
    d_->qfrc_applied[s.dof] = hand_torque(m_, d_, s.dof, h.angle, d_->qpos[s.qpos], d_->qvel[s.dof], h.strength);
  }
}

// --- time and placement ---

void MujocoSim::reset() {
  mj_resetData(m_, d_);
  std::copy(reset_qpos_.begin(), reset_qpos_.end(), d_->qpos);
  for (int j = 0; j < joint_count(); ++j) {
    const auto i = static_cast<std::size_t>(j);
    target_[i] = rest_[i];
    stiffness_[i] = 1.0;
    holds_[i] = Hold{};
    apply(servo_[i], 1.0, body_->to_model(i, target_[i]));
  }
  for (std::size_t k = 0; k < extra_.size(); ++k)
    apply(extra_[k], 1.0,
          extra_leader_[k] >= 0 ? extra_ratio_[k] * body_->to_model(static_cast<std::size_t>(extra_leader_[k]),
                                                                     target_[static_cast<std::size_t>(extra_leader_[k])])
                                : extra_rest_[k]);
  pending_ = 0.0;
  mj_forward(m_, d_);
  refresh();
}

void MujocoSim::reset(std::span<const double> pose) {
  // the pose resting on its soles, as load() computes the rest state
  std::vector<double> p(rest_.begin(), rest_.end());
  for (std::size_t i = 0; i < p.size() && i < pose.size(); ++i)
    if (std::isfinite(pose[i])) p[i] = std::clamp(pose[i], lo_[i], hi_[i]);
  body::BodyState state(body_);
  state.set_pose(p);
  body::rest_on_ground(state);
  reset();
  std::copy(state.qpos().begin(), state.qpos().end(), d_->qpos);
  const auto q = state.pose();
  for (int j = 0; j < joint_count(); ++j) {
    target_[static_cast<std::size_t>(j)] = q[static_cast<std::size_t>(j)];
    apply_joint(j);
  }
  mj_forward(m_, d_);
  refresh();
}

void MujocoSim::perturb_servo(int j, double strength, double damping) {
  if (j < 0 || j >= joint_count() || !(strength >= 0) || !(damping >= 0) || !std::isfinite(strength) ||
      !std::isfinite(damping))
    return;
  Servo& s = servo_[static_cast<std::size_t>(j)];
  s.strength = strength;
  s.damping = damping;
  apply(s, stiffness_[static_cast<std::size_t>(j)], d_->ctrl[s.actuator]);
}

void MujocoSim::model_changed() {
  mj_setConst(m_, d_);
  reset();
}

void MujocoSim::pose_joints(std::span<const double> pose) {
  // the joints (followers and tied model joints follow through apply_joint), then at rest
  for (int j = 0; j < joint_count(); ++j) {
    const auto i = static_cast<std::size_t>(j);
    if (i >= pose.size() || !std::isfinite(pose[i]) || follower_of_[i] >= 0) continue;
    target_[i] = std::clamp(pose[i], lo_[i], hi_[i]);
    d_->qpos[servo_[i].qpos] = body_->to_model(i, target_[i]);
    apply_joint(j);
  }
  for (const body::SharedMotor& sm : body_->shared_motors()) {
    const auto f = static_cast<std::size_t>(sm.follower);
    d_->qpos[servo_[f].qpos] = body_->to_model(f, target_[f]);
  }
  for (std::size_t k = 0; k < extra_.size(); ++k)
    if (extra_leader_[k] >= 0)
      d_->qpos[extra_[k].qpos] =
          extra_ratio_[k] * body_->to_model(static_cast<std::size_t>(extra_leader_[k]),
                                            target_[static_cast<std::size_t>(extra_leader_[k])]);
  mju_zero(d_->qvel, m_->nv);
  mju_zero(d_->qacc_warmstart, m_->nv);
  mj_forward(m_, d_);
  refresh();
}

void MujocoSim::lay(Lying how, double roll, double pitch, double drop) {
  const int root = body_->root_qpos();
  if (root < 0) return;
  clear_external_holds();
  mju_zero(d_->qvel, m_->nv);
  mju_zero(d_->qacc_warmstart, m_->nv);
  // face up: the root's forward (x) axis turned to point up, about y by -90 degrees; face down: +90;
  // on its left side: the left (y) axis turned down, about x by -90 degrees; right side: +90
  const double quarter = std::numbers::pi / 4;
  const bool side = how == Lying::side_left || how == Lying::side_right;
  const double half = (how == Lying::face_up || how == Lying::side_left ? -1.0 : 1.0) * quarter;
  const mjtNum base[4] = {std::cos(half), side ? std::sin(half) : 0.0, side ? 0.0 : std::sin(half), 0.0};
  // then the extra tilt, about the world's axes
  if (!std::isfinite(roll)) roll = 0;
  if (!std::isfinite(pitch)) pitch = 0;
  if (!(drop >= 0) || !std::isfinite(drop)) drop = 0;
  const mjtNum about_x[4] = {std::cos(roll / 2), std::sin(roll / 2), 0, 0};
  const mjtNum about_y[4] = {std::cos(pitch / 2), 0, std::sin(pitch / 2), 0};
  mjtNum tilt[4], turned[4];
  mju_mulQuat(tilt, about_x, about_y);
  mju_mulQuat(turned, tilt, base);
  mju_normalize4(turned);
  mjtNum* q = d_->qpos + root;
  q[0] = q[1] = 0;
  for (int k = 0; k < 4; ++k) q[3 + k] = turned[k];
  // just above the floor: the lowest point of the robot 2 mm above z = 0
  q[2] = 0;
  mj_kinematics(m_, d_);
  double lowest = INFINITY;
  for (int g = 0; g < m_->ngeom; ++g)
    if (m_->geom_bodyid[g] != 0) lowest = std::min(lowest, body::geom_lowest_z(m_, d_, g));
  if (std::isfinite(lowest)) q[2] = 0.002 + drop - lowest;
  pending_ = 0.0;
  mj_forward(m_, d_);
  refresh();
}

int MujocoSim::step(double seconds) {
  if (!(seconds > 0.0)) return 0;  // also rejects NaN
  const double dt = m_->opt.timestep;
  pending_ += seconds;
  const int n = static_cast<int>(std::floor(pending_ / dt + 1e-6));
  pending_ = std::max(0.0, pending_ - n * dt);
  for (int i = 0; i < n; ++i) {
    apply_holds();
    mj_step(m_, d_);
  }
  refresh();
  return n;
}

double MujocoSim::time() const { return d_->time; }
double MujocoSim::timestep() const { return m_->opt.timestep; }
std::span<const double> MujocoSim::qpos() const { return {d_->qpos, static_cast<std::size_t>(m_->nq)}; }

void MujocoSim::refresh() {
  for (std::size_t j = 0; j < servo_.size(); ++j) {
    q_[j] = body_->from_model(j, d_->qpos[servo_[j].qpos]);
    qd_[j] = body_->joint(j).sign * d_->qvel[servo_[j].dof];
  }
  for (std::size_t k = 0; k < touch_adr_.size(); ++k) touch_[k] = d_->sensordata[touch_adr_[k]];
}

// --- sensors ---
// Sensor values come from sensordata, computed inside mj_step before the integration, i.e. one
// timestep old (like a sensor latency); so do the torso angles (xquat of the same pass). Height
// and "fallen" use the current free-joint state.

std::array<double, 3> MujocoSim::accelerometer() const {
  if (acc_adr_ < 0) return {0, 0, 0};
  const mjtNum* s = d_->sensordata + acc_adr_;
  return {s[0], s[1], s[2]};
}

std::array<double, 3> MujocoSim::gyroscope() const {
  if (gyro_adr_ < 0) return {0, 0, 0};
  const mjtNum* s = d_->sensordata + gyro_adr_;
  return {s[0], s[1], s[2]};
}

std::array<double, 2> MujocoSim::torso_angles() const {
  const mjtNum* q = d_->xquat + 4 * body_->root_body();  // w, x, y, z
  const double roll = std::atan2(2.0 * (q[0] * q[1] + q[2] * q[3]), 1.0 - 2.0 * (q[1] * q[1] + q[2] * q[2]));
  const double pitch = std::asin(std::clamp(2.0 * (q[0] * q[2] - q[3] * q[1]), -1.0, 1.0));
  return {roll, pitch};
}

double MujocoSim::torso_height() const {
  const int root = body_->root_qpos();
  return root >= 0 ? d_->qpos[root + 2] : d_->xpos[3 * body_->root_body() + 2];
}

bool MujocoSim::fallen() const {
  const int root = body_->root_qpos();
  return root >= 0 && up_cosine(d_->qpos + root + 3) < std::cos(std::numbers::pi / 4.0);
}

std::array<double, 3> MujocoSim::torso_up_components() const {
  const mjtNum* r = d_->xmat + 9 * body_->root_body();  // row-major: column k is the body's axis k
  return {r[6], r[7], r[8]};
}

double MujocoSim::total_mass() const { return body_->total_mass(); }

void MujocoSim::read_sensors(std::span<double> out) const {
  if (out.size() != sensor_names_.size()) return;
  double* s = out.data();
  if (has_imu()) {
    for (double v : accelerometer()) *s++ = v;
    for (double v : gyroscope()) *s++ = v;
  }
  if (body_->root_qpos() >= 0)
    for (double v : torso_angles()) *s++ = v;
  for (double v : touch_) *s++ = v;
  *s++ = torso_height();
  *s++ = fallen() ? 1.0 : 0.0;
}

}  // namespace kme::sim
