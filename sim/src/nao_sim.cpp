// nao_sim.cpp - MujocoSim: the Nao model in MuJoCo 2.2.2.
//
// Internally free functions on (const mjModel*, mjData*); the class only holds indices and
// command state. The model is treated as immutable except for the three actuator fields that
// implement stiffness (actuator gainprm[0], biasprm[1], forcerange and the joint's dof_damping),
// written by scale_servo().
#include "kme/sim/nao_sim.hpp"
#include "kme/sim/geometry.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace kme::sim {
namespace {

constexpr std::array<const char*, 26> kJointNames = {
    "HeadYaw",        "HeadPitch",     "LShoulderPitch", "LShoulderRoll", "LElbowYaw",
    "LElbowRoll",     "LWristYaw",     "LHand",          "LHipYawPitch",  "LHipRoll",
    "LHipPitch",      "LKneePitch",    "LAnklePitch",    "LAnkleRoll",    "RHipYawPitch",
    "RHipRoll",       "RHipPitch",     "RKneePitch",     "RAnklePitch",   "RAnkleRoll",
    "RShoulderPitch", "RShoulderRoll", "RElbowYaw",      "RElbowRoll",    "RWristYaw",
    "RHand"};

constexpr std::array<const char*, MujocoSim::kFootSensorCount> kFsrSensors = {
    "l_fsr_fl", "l_fsr_fr", "l_fsr_rl", "l_fsr_rr", "r_fsr_fl", "r_fsr_fr", "r_fsr_rl", "r_fsr_rr"};

struct RestValue {
    const char* joint;
    double value;
};
// Standing rest pose: flat feet (HipPitch + KneePitch + AnklePitch = 0), arms hanging a little
// forward and out, elbows bent. Joints not listed rest at 0 (clamped into range).
constexpr RestValue kRestPose[] = {
    {"LHipPitch", -0.45},     {"LKneePitch", 0.9},      {"LAnklePitch", -0.45},
    {"RHipPitch", -0.45},     {"RKneePitch", 0.9},      {"RAnklePitch", -0.45},
    {"LShoulderPitch", 1.4},  {"LShoulderRoll", 0.2},   {"LElbowYaw", -1.2},
    {"LElbowRoll", -0.5},     {"RShoulderPitch", 1.4},  {"RShoulderRoll", -0.2},
    {"RElbowYaw", 1.2},       {"RElbowRoll", 0.5},
};

int sensor_adr(const mjModel* m, const char* name, int type) {
    const int id = mj_name2id(m, mjOBJ_SENSOR, name);
    if (id < 0 || m->sensor_type[id] != type) return -1;
    return m->sensor_adr[id];
}

struct Servo {
    int actuator;
    int dof;
    double kp;            // N m / rad at stiffness 1
    double effort;        // N m at stiffness 1
    double damping_on;    // N m s / rad at stiffness 1 (motor driven)
    double damping_off;   // N m s / rad at stiffness 0 (limp)
};

// Stiffness: the <position> servo force is kp*(ctrl - q), clipped to forcerange. Scaling kp and
// the range by s gives s * (servo at stiffness 1); the joint damping goes from the limp value to
// the powered one (the motor's back-EMF braking only exists while it is driven).
void scale_servo(mjModel* m, const Servo& sv, double s) {
    const int a = sv.actuator;
    m->actuator_gainprm[a * mjNGAIN + 0] = s * sv.kp;
    m->actuator_biasprm[a * mjNBIAS + 1] = -s * sv.kp;
    m->actuator_forcerange[a * 2 + 0] = -s * sv.effort;
    m->actuator_forcerange[a * 2 + 1] = s * sv.effort;
    m->dof_damping[sv.dof] = sv.damping_off + s * (sv.damping_on - sv.damping_off);
}

// Torso up axis (body z) dotted with world z, from a unit quaternion (w, x, y, z).
double up_cosine(const mjtNum* q) { return 1.0 - 2.0 * (q[1] * q[1] + q[2] * q[2]); }

// PD torque of a person's hand on one dof, limited for stability of the explicit force:
// gain <= 0.25 M/dt^2 and damping <= 0.5 M/dt with M the dof's inertia (incl. armature).
double hand_torque(const mjModel* m, const mjData* d, int dof, double angle, double q, double qd,
                   double strength) {
    const double dt = m->opt.timestep;
    const double mii = d->qM[m->dof_Madr[dof]];
    const double k = std::min(strength * MujocoSim::kHandGain, 0.25 * mii / (dt * dt));
    const double kd = std::min(strength * MujocoSim::kHandDamping, 0.5 * mii / dt);
    const double limit = strength * MujocoSim::kHandMaxTorque;
    return std::clamp(k * (angle - q) - kd * qd, -limit, limit);
}

}  // namespace

std::unique_ptr<MujocoSim> MujocoSim::load(const std::string& path, std::string* error) {
    auto fail = [&](const std::string& why) -> std::unique_ptr<MujocoSim> {
        if (error) *error = "cannot load simulation model '" + path + "': " + why;
        return nullptr;
    };

    char err[1024] = "";
    mjModel* m = mj_loadXML(path.c_str(), nullptr, err, sizeof err);
    if (!m) return fail(err[0] ? err : "mj_loadXML failed");

    std::unique_ptr<MujocoSim> sim(new MujocoSim());
    sim->m_ = m;  // owned from here on (deleted by the destructor)

    const std::size_t n = kJointNames.size();
    sim->names_.reserve(n);
    for (const char* name : kJointNames) {
        const int jid = mj_name2id(m, mjOBJ_JOINT, name);
        if (jid < 0 || m->jnt_type[jid] != mjJNT_HINGE)
            return fail(std::string("no hinge joint named ") + name);
        const int a = mj_name2id(m, mjOBJ_ACTUATOR, name);
        if (a < 0 || m->actuator_trntype[a] != mjTRN_JOINT || m->actuator_trnid[2 * a] != jid)
            return fail(std::string("no actuator named ") + name + " driving joint " + name);
        if (m->actuator_biastype[a] != mjBIAS_AFFINE || !m->actuator_forcelimited[a])
            return fail(std::string("actuator ") + name + " is not a force-limited <position> servo");
        sim->names_.emplace_back(name);
        sim->qpos_adr_.push_back(m->jnt_qposadr[jid]);
        sim->dof_adr_.push_back(m->jnt_dofadr[jid]);
        sim->act_id_.push_back(a);
        sim->lo_.push_back(m->jnt_range[2 * jid]);
        sim->hi_.push_back(m->jnt_range[2 * jid + 1]);
        sim->kp0_.push_back(m->actuator_gainprm[a * mjNGAIN]);
        sim->effort0_.push_back(m->actuator_forcerange[2 * a + 1]);
        const double damping = m->dof_damping[m->jnt_dofadr[jid]];
        sim->damping_on_.push_back(damping);
        // user[0] = limp damping (nao.xml); without it the damping does not depend on stiffness
        sim->damping_off_.push_back(m->nuser_jnt >= 1 ? std::clamp(m->jnt_user[jid * m->nuser_jnt], 0.0, damping)
                                                      : damping);
    }
    sim->hyp_left_ = sim->index_of("LHipYawPitch");
    sim->hyp_right_ = sim->index_of("RHipYawPitch");

    sim->torso_body_ = mj_name2id(m, mjOBJ_BODY, "torso");
    if (sim->torso_body_ < 0 || m->body_jntnum[sim->torso_body_] < 1 ||
        m->jnt_type[m->body_jntadr[sim->torso_body_]] != mjJNT_FREE)
        return fail("no free-floating body named torso");

    sim->acc_adr_ = sensor_adr(m, "imu_acc", mjSENS_ACCELEROMETER);
    sim->gyro_adr_ = sensor_adr(m, "imu_gyro", mjSENS_GYRO);
    sim->quat_adr_ = sensor_adr(m, "torso_quat", mjSENS_FRAMEQUAT);
    if (sim->acc_adr_ < 0 || sim->gyro_adr_ < 0 || sim->quat_adr_ < 0)
        return fail("missing sensor imu_acc, imu_gyro or torso_quat");
    for (std::size_t i = 0; i < kFsrSensors.size(); ++i) {
        sim->fsr_adr_[i] = sensor_adr(m, kFsrSensors[i], mjSENS_TOUCH);
        if (sim->fsr_adr_[i] < 0) return fail(std::string("missing touch sensor ") + kFsrSensors[i]);
    }
    sim->sole_geoms_ = {mj_name2id(m, mjOBJ_GEOM, "l_sole"), mj_name2id(m, mjOBJ_GEOM, "r_sole")};
    if (sim->sole_geoms_[0] < 0 || sim->sole_geoms_[1] < 0) return fail("missing geom l_sole or r_sole");

    sim->rest_.assign(n, 0.0);
    for (const auto& rv : kRestPose) {
        const int j = sim->index_of(rv.joint);
        sim->rest_[j] = rv.value;
    }
    for (std::size_t j = 0; j < n; ++j) sim->rest_[j] = std::clamp(sim->rest_[j], sim->lo_[j], sim->hi_[j]);
    sim->target_.assign(n, 0.0);
    sim->stiffness_.assign(n, 1.0);
    sim->q_.assign(n, 0.0);
    sim->qd_.assign(n, 0.0);
    sim->holds_.assign(n, Hold{});

    sim->d_ = mj_makeData(m);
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

double MujocoSim::joint_min(int j) const { return lo_[j]; }
double MujocoSim::joint_max(int j) const { return hi_[j]; }
double MujocoSim::effort_limit(int j) const { return effort0_[j]; }

// --- commands ---

void MujocoSim::apply_actuator(int j) {
    const Servo sv{act_id_[j], dof_adr_[j], kp0_[j], effort0_[j], damping_on_[j], damping_off_[j]};
    scale_servo(m_, sv, stiffness_[j]);
    d_->ctrl[act_id_[j]] = target_[j];
}

void MujocoSim::set_target(int j, double target) {
    if (j < 0 || j >= joint_count() || j == hyp_right_ || !std::isfinite(target)) return;
    target_[j] = std::clamp(target, lo_[j], hi_[j]);
    apply_actuator(j);
    if (j == hyp_left_ && hyp_right_ >= 0) {
        target_[hyp_right_] = std::clamp(target_[j], lo_[hyp_right_], hi_[hyp_right_]);
        apply_actuator(hyp_right_);
    }
}

void MujocoSim::set_targets(const double* targets) {
    if (!targets) return;
    for (int j = 0; j < joint_count(); ++j) set_target(j, targets[j]);
}

double MujocoSim::target(int j) const { return target_[j]; }

void MujocoSim::set_stiffness(int j, double stiffness) {
    if (j < 0 || j >= joint_count() || j == hyp_right_ || std::isnan(stiffness)) return;
    stiffness_[j] = std::clamp(stiffness, 0.0, 1.0);
    apply_actuator(j);
    if (j == hyp_left_ && hyp_right_ >= 0) {
        stiffness_[hyp_right_] = stiffness_[j];
        apply_actuator(hyp_right_);
    }
}

void MujocoSim::set_all_stiffness(double stiffness) {
    for (int j = 0; j < joint_count(); ++j) set_stiffness(j, stiffness);
}

double MujocoSim::stiffness(int j) const { return stiffness_[j]; }

// --- hand of a person ---

void MujocoSim::set_external_hold(int j, double angle, double strength) {
    if (j < 0 || j >= joint_count() || !std::isfinite(angle) || !std::isfinite(strength)) return;
    if (strength <= 0.0) return clear_external_hold(j);
    holds_[j] = Hold{true, std::clamp(angle, lo_[j], hi_[j]), std::min(strength, 1.0)};
}

void MujocoSim::clear_external_hold(int j) {
    if (j < 0 || j >= joint_count()) return;
    holds_[j] = Hold{};
    d_->qfrc_applied[dof_adr_[j]] = 0.0;
}

void MujocoSim::clear_external_holds() {
    for (int j = 0; j < joint_count(); ++j) clear_external_hold(j);
}

bool MujocoSim::has_external_hold(int j) const {
    return j >= 0 && j < joint_count() && holds_[j].active;
}

void MujocoSim::apply_holds() {
    for (int j = 0; j < joint_count(); ++j) {
        const Hold& h = holds_[j];
        if (!h.active) continue;
        const int dof = dof_adr_[j];
        d_->qfrc_applied[dof] = hand_torque(m_, d_, dof, h.angle, d_->qpos[qpos_adr_[j]],
                                            d_->qvel[dof], h.strength);
    }
}

// --- time ---

void MujocoSim::reset() {
    mj_resetData(m_, d_);
    const int root = m_->jnt_qposadr[m_->body_jntadr[torso_body_]];
    mjtNum* qp = d_->qpos;
    qp[root + 0] = 0.0;
    qp[root + 1] = 0.0;
    qp[root + 2] = 0.0;
    qp[root + 3] = 1.0;
    qp[root + 4] = qp[root + 5] = qp[root + 6] = 0.0;
    for (int j = 0; j < joint_count(); ++j) qp[qpos_adr_[j]] = rest_[j];
    // keep the coupled HipYawPitch pair consistent with the equality constraint
    if (hyp_left_ >= 0 && hyp_right_ >= 0) qp[qpos_adr_[hyp_right_]] = qp[qpos_adr_[hyp_left_]];

    // put the lower sole exactly on the floor (z = 0)
    mj_kinematics(m_, d_);
    const double lowest = std::min(geom_lowest_z(m_, d_, sole_geoms_[0]), geom_lowest_z(m_, d_, sole_geoms_[1]));
    qp[root + 2] = -lowest;

    for (int j = 0; j < joint_count(); ++j) {
        target_[j] = rest_[j];
        stiffness_[j] = 1.0;
        holds_[j] = Hold{};
        apply_actuator(j);
    }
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
    for (int j = 0; j < joint_count(); ++j) {
        q_[j] = d_->qpos[qpos_adr_[j]];
        qd_[j] = d_->qvel[dof_adr_[j]];
    }
}

// --- sensors ---
// Sensor values come from sensordata, computed inside mj_step before the integration, i.e. one
// timestep old (like a sensor latency). Height and "fallen" use the current free-joint state.

std::array<double, 3> MujocoSim::accelerometer() const {
    const mjtNum* s = d_->sensordata + acc_adr_;
    return {s[0], s[1], s[2]};
}

std::array<double, 3> MujocoSim::gyroscope() const {
    const mjtNum* s = d_->sensordata + gyro_adr_;
    return {s[0], s[1], s[2]};
}

std::array<double, 2> MujocoSim::torso_angles() const {
    const mjtNum* q = d_->sensordata + quat_adr_;  // w, x, y, z
    const double roll = std::atan2(2.0 * (q[0] * q[1] + q[2] * q[3]), 1.0 - 2.0 * (q[1] * q[1] + q[2] * q[2]));
    const double pitch = std::asin(std::clamp(2.0 * (q[0] * q[2] - q[3] * q[1]), -1.0, 1.0));
    return {roll, pitch};
}

std::array<double, MujocoSim::kFootSensorCount> MujocoSim::foot_pressures() const {
    std::array<double, kFootSensorCount> out{};
    for (int i = 0; i < kFootSensorCount; ++i) out[i] = d_->sensordata[fsr_adr_[i]];
    return out;
}

double MujocoSim::torso_height() const {
    return d_->qpos[m_->jnt_qposadr[m_->body_jntadr[torso_body_]] + 2];
}

bool MujocoSim::fallen() const {
    const mjtNum* q = d_->qpos + m_->jnt_qposadr[m_->body_jntadr[torso_body_]] + 3;
    return up_cosine(q) < std::cos(std::numbers::pi / 4.0);
}

double MujocoSim::total_mass() const { return mj_getTotalmass(m_); }

}  // namespace kme::sim
