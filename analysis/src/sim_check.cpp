// The physics check: kme-server's control loop (lock-step) with its sim backend around a
// simulator made here, so the motion is followed exactly as the server follows it (the resolver,
// the playhead and the follower of libkme's kme/interpolation/, the server's safety rules); this
// file only measures. Per cycle, after the physics step: commanded - measured per joint, each
// servo's force, the feet's contacts and slip, the torso. See docs/safety.md "Physics check".
#include "kme/analysis/sim_check.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iterator>
#include <numbers>
#include <optional>

#include <mujoco/mujoco.h>

#include "kme/interpolation/joint_limits.hpp"
#include "kme/interpolation/trajectory.hpp"
#include "kme/numbers.hpp"
#include "kme/runtime/control_loop.hpp"
#include "kme/runtime/sim_hardware.hpp"
#include "sim_check_hardware.hpp"

namespace kme::analysis {
namespace {

// the force-limited position actuator of a model joint
int actuator_of(const mjModel* m, int jid) {
  for (int a = 0; a < m->nu; ++a)
    if (m->actuator_trntype[a] == mjTRN_JOINT && m->actuator_trnid[2 * a] == jid && m->actuator_forcelimited[a]) return a;
  return -1;
}

std::string fixed(double v, int digits) { return format_fixed(v, digits); }

std::string pose_text(int pose) { return pose >= 0 ? " in pose " + std::to_string(pose + 1) : " after the motion"; }

double degrees(double rad) { return rad * 180.0 / std::numbers::pi; }

}  // namespace

namespace {

// One physics check: the simulator and the server's loop set up, the motion played cycle by
// cycle while the joints, the feet and the torso are measured, then the summary, the findings
// over the thresholds and the verdict on the goal.
class SimRun {
 public:
  SimRun(const Motion& motion, const body::BodyModelPtr& body, const SimCheckOptions& o, const SimPerturbation* perturbation)
      : motion(motion), body(body), o(o), perturbation(perturbation), robot(body ? body->robot() : empty_robot()),
        n(robot.size()), feet(body ? body->feet() : no_feet()) {}

  SimReport run() {
    const auto wall_start = std::chrono::steady_clock::now();
    if (!set_up() || !play()) return std::move(r);
    summarize();
    add_findings();
    judge_goal();
    std::stable_sort(r.findings.begin(), r.findings.end(), [](const SimFinding& a, const SimFinding& b) { return a.time < b.time; });
    r.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    return std::move(r);
  }

 private:
  static const RobotDescription& empty_robot() {
    static const RobotDescription none;
    return none;
  }
  static const std::vector<body::FootGeoms>& no_feet() {
    static const std::vector<body::FootGeoms> none;
    return none;
  }
  bool upright() const { return rig.torso->upright(); }

  // the simulator (perturbed), the loop in lock-step on its sim backend, what is measured per
  // joint and foot, and the server's plan from where the robot is; false: r.error says why
  bool set_up() {
    if (!body) {
      r.error = "no physics model";
      return false;
    }
    if (motion.joints != robot.joint_names()) {
      r.error = "the motion's joints are not those of robot '" + robot.name + "'";
      return false;
    }
    // the simulator, the torso's rule, the loop (sim_check_hardware.hpp: the one set-up of a check)
    std::string why;
    if (!detail::set_up_check(body, o, perturbation, rig, &why)) {
      r.error = why;
      return false;
    }
    s = rig.sim;
    hw = rig.hardware;
    standing = rig.torso->standing();
    r.standing_height = standing;
    r.goal = resolve_goal(o.goal, o.start);
    r.start = std::string(to_string(o.start.kind)) + (o.start.pose.empty() ? "" : " at a pose");

    // what is measured, per joint: its dof, sign, servo
    m = s->model();
    d = s->data();
    act.assign(n, -1);
    r.joints.resize(n);
    for (std::size_t j = 0; j < n; ++j) {
      act[j] = actuator_of(m, body->joint(j).joint);
      SimJoint& sj = r.joints[j];
      sj.name = robot.joints[j].name;
      sj.effort = act[j] >= 0 ? m->actuator_forcerange[2 * act[j] + 1] : 0.0;
      sj.stall = robot.joints[j].stall_torque > 0 ? robot.joints[j].stall_torque : robot.joints[j].max_effort;
      sj.nominal = robot.joints[j].nominal_torque;
    }
    r.feet.resize(feet.size());
    for (std::size_t f = 0; f < feet.size(); ++f) r.feet[f].name = feet[f].name;
    double mass = 0;
    for (int b = 1; b < m->nbody; ++b) mass += m->body_mass[b];
    loaded_force = 0.1 * mass * std::fabs(m->opt.gravity[2]);

    // the server's plan, from where the robot is now
    double planned = 0;
    id = rig.loop->run_motion(motion, o.time_scale, 0, &planned);
    if (id == 0) {
      r.error = "the motion would take " + (std::isfinite(planned) ? fixed(planned, 0) + " s" : std::string("forever")) +
                " within the robot's velocity limits, more than 48 h; not simulated";
      return false;
    }
    dt = rig.loop->period();
    error_sq.assign(n, 0.0);
    saturated.assign(n, 0.0);
    loaded.assign(feet.size(), 0.0);
    slide.assign(feet.size(), -1.0);
    rig.torso->begin();
    r.started_upright = upright();
    upright_since = r.started_upright ? 0.0 : -1.0;
    last_pose = motion.poses.empty() ? -1 : static_cast<int>(motion.poses.size()) - 1;
    return true;
  }

  // the motion, cycle by cycle, until it has settled (or fell, or ran out of time); false: the
  // simulator failed
  bool play() {
    for (std::size_t cycle = 1;; ++cycle) {
      if (!rig.loop->step()) {
        r.error = "the simulator failed at " + fixed(static_cast<double>(cycle) * dt, 2) + " s";
        return false;
      }
      const double t = static_cast<double>(cycle) * dt;  // since the motion started
      const server::Snapshot snap = rig.loop->snapshot();
      if (cycle == 1) {
        r.planned = snap.duration;
        limit_time = 2.0 * snap.duration + o.settle + 5.0;  // never forever
      }
      const int pose = snap.moving ? snap.pose_index : -1;
      poses.push_back(pose);
      if (ended_at < 0 && !snap.moving) {
        ended_at = t;
        r.played = t;
        for (std::size_t k = 0; k < snap.end_count && k < snap.ends.size(); ++k) {
          const auto& e = snap.ends[(snap.end_count - 1 - k) % snap.ends.size()];
          if (e.plan_id == id) {
            r.completed = e.how == server::PlanEnd::completed;
            break;
          }
        }
      }

      // joints: tracking (commanded by the loop - measured after the step) and the servo's force
      const auto q = s->positions();
      const auto& command = hw->last_command().position;
      for (std::size_t j = 0; j < n; ++j) {
        SimJoint& sj = r.joints[j];
        const double e = std::fabs(command[j] - q[j]);
        error_sq[j] += e * e;
        if (e > sj.peak_error) {
          sj.peak_error = e;
          sj.peak_error_time = t;
        }
        const double tau = act[j] >= 0 ? d->actuator_force[act[j]] : 0.0;
        torque_sq.push_back(tau * tau);
        if (std::fabs(tau) > sj.peak_torque) {
          sj.peak_torque = std::fabs(tau);
          sj.peak_torque_time = t;
        }
        const double limit = act[j] >= 0 ? m->actuator_forcerange[2 * act[j] + 1] : 0.0;
        if (limit > 0 && std::fabs(tau) >= 0.98 * limit) saturated[j] += 1;
      }

      // feet: the force on each sole from the floor, and how fast its contact point slides
      double feet_force = 0;
      std::fill(slide.begin(), slide.end(), -1.0);
      for (std::size_t f = 0; f < feet.size(); ++f) {
        const int fb = feet[f].body;
        double force = 0, point[3] = {0, 0, 0};
        for (int c = 0; c < d->ncon; ++c) {
          const mjContact& con = d->contact[c];
          const int b1 = m->geom_bodyid[con.geom1], b2 = m->geom_bodyid[con.geom2];
          if (!((b1 == fb && b2 == 0) || (b2 == fb && b1 == 0))) continue;
          mjtNum wrench[6];
          mj_contactForce(m, d, c, wrench);
          const double fn = std::fabs(wrench[0]);
          force += fn;
          for (int k = 0; k < 3; ++k) point[k] += fn * con.pos[k];
        }
        feet_force += force;
        if (force < loaded_force) continue;
        loaded[f] += 1;
        for (double& k : point) k /= force;
        mjtNum vel[6];  // rotation, then translation at the body's frame
        mj_objectVelocity(m, d, mjOBJ_XBODY, fb, vel, 0);
        const mjtNum* o3 = d->xpos + 3 * fb;
        const double rx = point[0] - o3[0], ry = point[1] - o3[1], rz = point[2] - o3[2];
        const double vx = vel[3] + vel[1] * rz - vel[2] * ry, vy = vel[4] + vel[2] * rx - vel[0] * rz;
        const double speed = std::hypot(vx, vy);
        slide[f] = speed;
      }
      // slip counts only on its feet: a stand-up drags its feet while it gathers its legs
      const bool on_feet = feet_force >= 8.0 * loaded_force && s->torso_up_components()[2] >= std::cos(std::numbers::pi / 4);
      for (std::size_t f = 0; f < feet.size(); ++f) {
        if (!on_feet || slide[f] < 0) continue;
        r.feet[f].slip += slide[f] * dt;
        r.feet[f].peak_slip_speed = std::max(r.feet[f].peak_slip_speed, slide[f]);
      }

      // a fall: up before, down now
      if (rig.torso->sample() && !r.fell) {
        r.fell = true;
        r.fall_time = t;
        r.fall_pose = pose >= 0 ? pose : (ended_at >= 0 ? -1 : last_pose);
      }
      if (!upright()) upright_since = -1;
      else if (upright_since < 0) upright_since = t;
      if (o.keep_series) {
        r.series.time.push_back(t);
        r.series.torso_height.push_back(s->torso_height());
        r.series.pose.push_back(pose);
        r.series.on_feet.push_back(on_feet ? 1 : 0);
        const auto angles = s->torso_angles();
        r.series.roll.push_back(angles[0]);
        r.series.pitch.push_back(angles[1]);
      }
      r.cycles = cycle;
      r.simulated = t;
      // (a stand-up that falls back may still get up: only the end decides it)
      if (o.stop_at_fall && r.fell && r.goal != SimGoal::stand_up && t >= r.fall_time + 0.5) break;
      if (ended_at >= 0 && t >= ended_at + o.settle - 1e-9) break;
      if (t >= limit_time) break;
    }
    if (ended_at < 0) r.played = r.simulated;
    rig.loop->stop();
    return true;

  }

  // per joint: RMS, the torque's worst window, the saturated share, the distance to the end pose
  void summarize() {
    const double cycles = static_cast<double>(r.cycles);
    window = std::max<std::size_t>(1, static_cast<std::size_t>(std::llround(o.torque_window / dt)));
    std::vector<double> end(n, std::numeric_limits<double>::quiet_NaN());
    if (!motion.poses.empty()) {
      const Trajectory trajectory = resolve(motion, joint_limits(robot));
      trajectory.value(trajectory.duration() + 1.0, end);
    }
    const auto q = s->positions();
    for (std::size_t j = 0; j < n; ++j) {
      SimJoint& sj = r.joints[j];
      sj.rms_error = std::sqrt(error_sq[j] / cycles);
      // as kme check's static torque check: after the run the last torque is held for one window, and
      // only full windows count
      auto sq = [&](std::size_t c) { return torque_sq[std::min(c, r.cycles - 1) * n + j]; };
      double sum = 0, worst = 0;
      for (std::size_t c = 0; c + 1 < r.cycles + window; ++c) {
        sum += sq(c);
        if (c >= window) sum -= sq(c - window);
        if (c + 1 >= window) worst = std::max(worst, sum);
      }
      sj.rms_torque = std::sqrt(std::max(0.0, worst) / static_cast<double>(window));
      sj.saturated = saturated[j] / cycles;
      sj.end_error = std::isfinite(end[j]) ? std::fabs(q[j] - end[j]) : 0.0;
      if (sj.end_error > r.end_error) {
        r.end_error = sj.end_error;
        r.end_joint = sj.name;
      }
    }
    for (std::size_t f = 0; f < feet.size(); ++f) r.feet[f].loaded = loaded[f] / cycles;
    r.ended_upright = upright();
    r.stood_up_time = r.ended_upright ? upright_since : -1.0;
    r.posture = posture_of(s->torso_up_components(), r.ended_upright, o.upright_tilt);
    r.torso_height = s->torso_height();
    const auto angles = s->torso_angles();
    r.roll = angles[0];
    r.pitch = angles[1];
    const mjtNum* quat = d->xquat + 4 * body->root_body();
    r.yaw = std::atan2(2.0 * (quat[0] * quat[3] + quat[1] * quat[2]), 1.0 - 2.0 * (quat[2] * quat[2] + quat[3] * quat[3]));

  }

  // the pose the motion was in at time t (-1: after it)
  int pose_at(double t) const {
    const auto c = static_cast<std::size_t>(std::llround(t / dt));
    return c >= 1 && c <= poses.size() ? poses[c - 1] : -1;
  }
  void add(std::string kind, int pose, double t, std::string subject, double value, double limit, std::string unit,
           std::string message) {
    r.findings.push_back({std::move(kind), pose, t, std::move(subject), value, limit, std::move(unit), std::move(message)});
  }

  // the thresholds: a fall, tracking, sustained torque, slip, the end pose
  void add_findings() {
    if (r.fell)
      add("fall", r.fall_pose, r.fall_time, "", r.fall_time, 0, "s",
          "the robot fell at " + fixed(r.fall_time, 2) + " s" + pose_text(r.fall_pose) +
              " (torso more than 45 degrees from upright and below 60 % of its standing height)");
    for (const SimJoint& sj : r.joints) {
      if (sj.peak_error > o.max_tracking) {
        const int p = pose_at(sj.peak_error_time);
        add("tracking", p, sj.peak_error_time, sj.name, sj.peak_error, o.max_tracking, "rad",
            sj.name + " lagged " + fixed(sj.peak_error, 3) + " rad behind its command at " + fixed(sj.peak_error_time, 2) +
                " s" + pose_text(p) + " (limit " + fixed(o.max_tracking, 3) + " rad)");
      }
      if (sj.nominal > 0 && sj.rms_torque > sj.nominal) {
        const int p = pose_at(sj.peak_torque_time);
        add("torque", p, sj.peak_torque_time, sj.name, sj.rms_torque, sj.nominal, "N m",
            sj.name + " needed " + fixed(sj.rms_torque, 2) + " N m RMS over " + fixed(static_cast<double>(window) * dt, 1) +
                " s, above its nominal " + fixed(sj.nominal, 2) + " N m (peak " + fixed(sj.peak_torque, 2) + " N m at " +
                fixed(sj.peak_torque_time, 2) + " s)");
      }
    }
    for (const SimFoot& f : r.feet)
      if (f.slip > o.max_slip)
        add("slip", -1, r.simulated, f.name, f.slip, o.max_slip, "m",
            f.name + " slid " + fixed(f.slip * 1000, 0) + " mm over the floor while bearing weight (limit " +
                fixed(o.max_slip * 1000, 0) + " mm; peak " + fixed(f.peak_slip_speed, 2) + " m/s)");
    if (!r.fell && !r.completed)
      add("end_pose", -1, r.simulated, "", r.simulated, limit_time, "s",
          "the motion did not end within " + fixed(r.simulated, 1) + " s (planned " + fixed(r.planned, 2) + " s)");
    else if (!r.fell && r.end_error > o.end_tolerance)
      add("end_pose", -1, r.simulated, r.end_joint, r.end_error, o.end_tolerance, "rad",
          "the robot ended " + fixed(r.end_error, 3) + " rad from the last pose (" + r.end_joint + "; tolerance " +
              fixed(o.end_tolerance, 3) + " rad)");
  }

  // the goal: met or not, and the verdict in words
  void judge_goal() {
    const std::string state = "torso at " + fixed(r.torso_height, 3) + " m (" +
                              fixed(100.0 * r.torso_height / standing, 0) + " % of standing), roll " + fixed(degrees(r.roll), 1) +
                              " deg, pitch " + fixed(degrees(r.pitch), 1) + " deg, " + r.posture;
    const double hold = std::min(o.hold, o.settle);
    const bool held = r.ended_upright && r.stood_up_time >= 0 && r.simulated - r.stood_up_time >= hold - 1e-9;
    switch (r.goal) {
      case SimGoal::stand_up:
        // upright at the end, held: a fall back before it got up for the last time does not undo
        // that (upright and fallen exclude each other, so no fall lies inside the held stretch)
        r.goal_met = held;
        if (r.goal_met)
          r.verdict = r.started_upright && !r.fell ? "stayed up (it started upright)"
                                                   : "stood up at " + fixed(r.stood_up_time, 2) + " s" +
                                                         (r.fell ? ", after falling back at " + fixed(r.fall_time, 2) + " s" : "");
        else if (r.fell)
          r.verdict = "did not stand up: it fell at " + fixed(r.fall_time, 2) + " s" + pose_text(r.fall_pose) + "; " + state;
        else if (r.ended_upright)
          r.verdict = "did not stand up: upright only from " + fixed(r.stood_up_time, 2) + " s, less than the " +
                      fixed(hold, 2) + " s it must hold; " + state;
        else
          r.verdict = "did not stand up: " + state;
        if (!r.goal_met && !r.fell) add("goal", -1, r.simulated, "", r.torso_height, o.upright_height * standing, "m", r.verdict);
        break;
      case SimGoal::stay_up:
      case SimGoal::end_pose:
      case SimGoal::automatic: {
        // from a lying start it has to be up at the end (no fall counts from lying)
        const bool ends = r.goal != SimGoal::end_pose || (r.completed && r.end_error <= o.end_tolerance);
        const bool lay = o.start.lying() && !r.ended_upright;
        r.goal_met = !r.fell && !lay && ends;
        if (r.fell)
          r.verdict = "fell at " + fixed(r.fall_time, 2) + " s" + pose_text(r.fall_pose);
        else if (lay)
          r.verdict = "did not get up (" + state + "): a motion from a lying start is judged with --goal stand-up";
        else if (!ends)
          r.verdict = "stayed up, but did not end in its last pose";
        else
          r.verdict = r.ended_upright ? "stayed up" : "did not fall (ended " + r.posture + ")";
        if (lay && !r.fell) add("goal", -1, r.simulated, "", r.torso_height, o.upright_height * standing, "m", r.verdict);
        break;
      }
    }
  }

  // what is checked
  const Motion& motion;
  const body::BodyModelPtr& body;
  const SimCheckOptions& o;
  const SimPerturbation* perturbation;
  const RobotDescription& robot;
  const std::size_t n;                    // joints
  const std::vector<body::FootGeoms>& feet;
  SimReport r;
  // the simulator and the loop playing on it
  sim::MujocoSim* s = nullptr;            // owned by the loop's hardware
  detail::CheckRig rig;                    // the simulator, the torso's rule, the loop (sim_check_hardware.hpp)
  double standing = 0;                    // the torso's standing height
  const detail::SimCheckHardware* hw = nullptr;
  const mjModel* m = nullptr;
  const mjData* d = nullptr;
  std::vector<int> act;                   // each joint's servo (-1: none)
  double loaded_force = 0;                // N: a foot bears weight from here
  std::uint64_t id = 0;                   // the plan
  double dt = 0;
  // measured along the run
  std::vector<double> error_sq, torque_sq;  // torque_sq: cycles x joints
  std::vector<double> saturated, loaded;
  std::vector<double> slide;              // each loaded foot's sliding speed in this cycle (-1: not loaded)
  std::vector<int> poses;
  double upright_since = -1;              // s: the current upright stretch began
  double ended_at = -1, limit_time = -1;
  int last_pose = -1;
  std::size_t window = 1;                 // cycles of the torque window
};

}  // namespace

SimReport simulate(const Motion& motion, const body::BodyModelPtr& body, const SimCheckOptions& o,
                   const SimPerturbation* perturbation) {
  return SimRun(motion, body, o, perturbation).run();
}

}  // namespace kme::analysis
