// kme/sim/mujoco_sim.hpp - MuJoCo physics of the robot a description names (<model>), in the
// description's own terms: its joints in wire order (position targets, stiffness 0..1), its rest
// pose, its shared motors; IMU, torso angles and touch sensors where the model has them.
//
// The bundled Nao (data/models/nao.xml) is the default robot; any model works whose description
// joints have a force-limited <position> actuator (what `kme robot import` writes). The mapping of
// names, signs and offsets, the rest pose and the feet come from the body layer (kme/body).
// Pacing (real time or as fast as possible) is the caller's business: call step(dt) as often as
// you like.
//
// Threading: one MujocoSim is not thread safe; use it from one thread (or lock around it).
// Allocation: load() allocates; set_*, step, reset, lay, read_sensors and the read accessors never
// allocate or throw.
#pragma once

#include <array>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "kme/body/model.hpp"
#include "kme/robot.hpp"

namespace kme::sim {

class MujocoSim {
 public:
  // The description's physics model with its joints mapped (kme::body::BodyModel). nullptr and, if
  // error != nullptr, a message naming the file, the joint and what to do.
  // The simulation starts in the rest pose (see reset()).
  static std::unique_ptr<MujocoSim> load(const RobotDescription& robot, std::string* error);
  // the same from a body model loaded once (many simulators of one robot: kme robust); the
  // simulator copies the model, so each one may be perturbed on its own
  static std::unique_ptr<MujocoSim> load(const body::BodyModelPtr& body, std::string* error);

  ~MujocoSim();
  MujocoSim(const MujocoSim&) = delete;
  MujocoSim& operator=(const MujocoSim&) = delete;

  const body::BodyModel& body() const { return *body_; }
  const body::BodyModelPtr& body_ptr() const { return body_; }

  // --- joints: the description's, in wire order ---
  int joint_count() const { return static_cast<int>(names_.size()); }
  const std::vector<std::string>& joint_names() const { return names_; }
  int index_of(std::string_view name) const;  // -1 if unknown
  double joint_min(int j) const;              // description values (rad; Nao hands 0..1)
  double joint_max(int j) const;
  double effort_limit(int j) const;           // N m, the servo's force limit at stiffness 1

  // The rest pose of the description (clamped into range), one value per joint.
  std::span<const double> rest_pose() const { return rest_; }

  // --- commands ---
  // joint_count() position targets, each clamped to the joint's range. A joint that shares a motor
  // follows its dominant joint (Nao: RHipYawPitch follows LHipYawPitch): commands and stiffness
  // sent to the follower are ignored.
  void set_targets(const double* targets);
  void set_target(int j, double target);
  double target(int j) const;
  // 0 = limp (only the limp joint damping), 1 = full servo. Scales kp and the force limit, and
  // blends the joint damping from the limp to the powered value (joint user[0], see nao.xml).
  void set_stiffness(int j, double stiffness);
  void set_all_stiffness(double stiffness);
  double stiffness(int j) const;

  // --- "hand of a person" (simulation only) ---
  // A person's hand holding joint j towards `angle`: a PD torque on the joint (through
  // qfrc_applied) of at most strength * kHandMaxTorque, with gain strength * kHandGain and
  // damping strength * kHandDamping (gain and damping are reduced on very light joints so
  // the explicit force stays stable). It acts between the joint's parent and child links, like
  // bending a limb with two hands. Weaker than every Nao servo except wrist and hand, so a
  // stiff joint resists it and a limp one follows. Inactive until called; strength <= 0 clears.
  static constexpr double kHandGain = 10.0;      // N m / rad
  static constexpr double kHandDamping = 0.2;    // N m s / rad
  static constexpr double kHandMaxTorque = 1.0;  // N m
  void set_external_hold(int j, double angle, double strength = 1.0);
  void clear_external_hold(int j);
  void clear_external_holds();
  bool has_external_hold(int j) const;

  // --- time and placement ---
  // Rest pose, targets = rest pose, stiffness 1, no holds, zero velocity, standing on its soles
  // (the lower one on the floor, z = 0), time 0.
  void reset();
  // The same, standing at `pose` (one value per joint, clamped into range; NaN = the rest value):
  // the lower sole on the floor, targets = the pose. Unlike reset(), this one allocates.
  void reset(std::span<const double> pose);
  // Lays the robot on its back (face up), its front (face down) or a side, to design a stand-up:
  // the joints keep their angles, targets and stiffness, velocities are zeroed, the hand lets go,
  // and the torso lies flat with its lowest point just above the floor. roll and pitch (rad) tilt
  // it further about the world's x and y axes, and it is dropped from `drop` metres higher (kme
  // robust randomizes the three). No effect without a free root.
  enum class Lying { face_up, face_down, side_left, side_right };
  void lay(Lying how, double roll = 0, double pitch = 0, double drop = 0);
  // Puts the joints at `pose` (one value per joint, clamped into range; NaN or a missing value:
  // the joint stays where it is) and makes it their targets, velocities zero; the root stays where
  // it is (lay() afterwards lies the robot down in that pose). Allocation-free: the control loop
  // calls it between cycles (sim_reset with a pose).
  void pose_joints(std::span<const double> pose);
  // Advances by `seconds` in whole model timesteps; a remainder is carried to the next call.
  // Returns the number of timesteps taken.
  int step(double seconds);
  double time() const;       // simulated seconds since reset()
  double timestep() const;   // model timestep, s

  // --- sensors / state (valid after load, reset and step) ---
  std::span<const double> positions() const { return q_; }    // description values, per joint
  std::span<const double> velocities() const { return qd_; }  // per joint
  bool has_imu() const { return acc_adr_ >= 0 && gyro_adr_ >= 0; }
  std::array<double, 3> accelerometer() const;  // m/s^2, IMU frame, includes gravity (+z up)
  std::array<double, 3> gyroscope() const;      // rad/s, IMU frame
  std::array<double, 2> torso_angles() const;   // root roll (about x), pitch (about y), rad
  // Normal force on each touch sensor (N), in model order (Nao: LoLA order, left FL, FR, RL, RR,
  // right FL, FR, RL, RR).
  std::span<const double> foot_pressures() const { return touch_; }
  double torso_height() const;  // z of the root body, m
  bool fallen() const;          // root up axis more than 45 degrees from vertical
  // the z (world up) components of the root's own x (forward), y (left) and z (up) axes
  std::array<double, 3> torso_up_components() const;
  double total_mass() const;    // kg

  // Every sensor value in one list for a server: "accel.x/y/z", "gyro.x/y/z" (with an IMU),
  // "angle.x/y" (free root), one per touch sensor ("fsr.l.fl" for a sensor named l_fsr_fl, else
  // "touch.<name>"), "sim.torso_height", "sim.fallen" (1 or 0).
  const std::vector<std::string>& sensor_names() const { return sensor_names_; }
  void read_sensors(std::span<double> out) const;  // sensor_names().size() values

  // The whole MuJoCo qpos (model nq values: root free joint, then the joints in tree order),
  // e.g. to mirror the state into a viewer's own mjData. Valid after load, reset and step.
  std::span<const double> qpos() const;

  // Raw MuJoCo access (e.g. for a viewer). Do not change the model's structure.
  const mjModel* model() const { return m_; }
  const mjData* data() const { return d_; }

  // --- a perturbed robot (robustness trials, simulation only) ---
  // Joint j's servo with `strength` times the model's gain and force limit and `damping` times its
  // powered and limp damping (1, 1 = the model's); takes effect at once, and stays over reset().
  void perturb_servo(int j, double strength, double damping);
  // The model's numbers to perturb: body masses, inertias and centres of mass (body_mass,
  // body_inertia, body_ipos), contact friction (geom_friction), not its structure. Call
  // model_changed() afterwards: it recomputes what MuJoCo derives from them and resets.
  mjModel* mutable_model() { return m_; }
  void model_changed();

 private:
  MujocoSim() = default;

  struct Hold {
    bool active = false;
    double angle = 0.0;     // model value
    double strength = 0.0;
  };
  // a servo: one position actuator on one model joint
  struct Servo {
    int actuator = -1, joint = -1, qpos = -1, dof = -1;
    double kp = 0, effort = 0, damping_on = 0, damping_off = 0;
    double strength = 1, damping = 1;  // perturb_servo
  };

  body::BodyModelPtr body_;
  mjModel* m_ = nullptr;  // a copy: only actuator gain/bias/forcerange and dof damping change
  mjData* d_ = nullptr;
  std::vector<std::string> names_;
  std::vector<Servo> servo_;              // per description joint
  std::vector<Servo> extra_;              // actuated model joints the description lacks
  std::vector<double> extra_rest_;        // their model values (held there unless they follow)
  std::vector<int> extra_leader_;         // description joint an equality ties them to, or -1
  std::vector<double> extra_ratio_;       // model value = ratio * the leader's model value
  std::vector<int> follower_of_;          // per joint: index into body().shared_motors(), or -1
  std::vector<double> lo_, hi_, rest_, target_, stiffness_, q_, qd_, touch_;
  std::vector<Hold> holds_;
  std::vector<double> reset_qpos_;        // the standing rest state, computed by load()
  std::vector<int> touch_adr_;
  std::vector<std::string> sensor_names_;
  int acc_adr_ = -1, gyro_adr_ = -1;
  double pending_ = 0.0;  // simulated time owed to the caller (< one timestep)

  void apply(const Servo& s, double stiffness, double ctrl);
  void apply_joint(int j);
  void apply_holds();
  void refresh();
  friend struct SimLoader;
};

}  // namespace kme::sim
