// kme/sim/nao_sim.hpp - MuJoCo simulation of a Nao H25 (model: sim/models/nao.xml).
//
// kme_sim is independent of the rest of KME. It wraps one MuJoCo model + data pair and speaks in
// the robot's own terms: 26 NAOqi joints (position targets, stiffness 0..1), IMU, torso angles,
// 8 foot pressure sensors. Pacing (real time or as fast as possible) is the caller's business:
// call step(dt) as often as you like.
//
// Threading: one MujocoSim is not thread safe; use it from one thread (or lock around it).
// Allocation: load() allocates; set_*, step and the read accessors never allocate or throw.
#pragma once

#include <array>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

struct mjModel_;
struct mjData_;

namespace kme::sim {

class MujocoSim {
public:
    static constexpr int kFootSensorCount = 8;

    // Loads an MJCF (or URDF) file. On failure returns nullptr and, if error != nullptr, a message
    // that contains the path and MuJoCo's reason. The model must have 26 hinge joints with the
    // NAOqi names, an actuator per joint named like it, and the sensors documented in nao.xml.
    // The simulation starts in the rest pose (see reset()).
    static std::unique_ptr<MujocoSim> load(const std::string& path, std::string* error);

    ~MujocoSim();
    MujocoSim(const MujocoSim&) = delete;
    MujocoSim& operator=(const MujocoSim&) = delete;

    // --- joints (NAOqi "Body" order as in the model: HeadYaw ... RHand) ---
    int joint_count() const { return static_cast<int>(names_.size()); }
    const std::vector<std::string>& joint_names() const { return names_; }
    int index_of(std::string_view name) const;  // -1 if unknown
    double joint_min(int j) const;              // rad (LHand/RHand: 0..1)
    double joint_max(int j) const;
    double effort_limit(int j) const;           // N m, the servo's force limit at stiffness 1

    // The standing "rest" pose (knees slightly bent, arms down), one value per joint.
    std::span<const double> rest_pose() const { return rest_; }

    // --- commands ---
    // joint_count() position targets, each clamped to the joint's range. RHipYawPitch follows
    // LHipYawPitch (one motor on the real robot; the left joint takes priority).
    void set_targets(const double* targets);
    void set_target(int j, double target);
    double target(int j) const;
    // 0 = limp (only the limp joint damping), 1 = full servo. Scales kp and the force limit, and
    // blends the joint damping from the limp to the powered value (see nao.xml).
    void set_stiffness(int j, double stiffness);
    void set_all_stiffness(double stiffness);
    double stiffness(int j) const;

    // --- "hand of a person" (simulation only) ---
    // A person's hand holding joint j towards `angle`: a PD torque on the joint (through
    // qfrc_applied) of at most strength * kHandMaxTorque, with gain strength * kHandGain and
    // damping strength * kHandDamping (gain and damping are reduced on very light joints so
    // the explicit force stays stable). It acts between the joint's parent and child links, like
    // bending a limb with two hands. Weaker than every servo except wrist and hand, so a
    // stiff joint resists it and a limp one follows. Inactive until called; strength <= 0 clears.
    static constexpr double kHandGain = 10.0;      // N m / rad
    static constexpr double kHandDamping = 0.2;    // N m s / rad
    static constexpr double kHandMaxTorque = 1.0;  // N m
    void set_external_hold(int j, double angle, double strength = 1.0);
    void clear_external_hold(int j);
    void clear_external_holds();
    bool has_external_hold(int j) const;

    // --- time ---
    // Rest pose, targets = rest pose, stiffness 1, no holds, zero velocity, soles on the floor,
    // time 0.
    void reset();
    // Advances by `seconds` in whole model timesteps; a remainder is carried to the next call.
    // Returns the number of timesteps taken.
    int step(double seconds);
    double time() const;       // simulated seconds since reset()
    double timestep() const;   // model timestep, s

    // --- sensors / state (valid after load, reset and step) ---
    std::span<const double> positions() const { return q_; }    // rad, per joint
    std::span<const double> velocities() const { return qd_; }  // rad/s, per joint
    std::array<double, 3> accelerometer() const;  // m/s^2, IMU frame, includes gravity (+z up)
    std::array<double, 3> gyroscope() const;      // rad/s, IMU frame
    std::array<double, 2> torso_angles() const;   // roll (about x), pitch (about y), rad
    // Normal force on each sole quadrant in N, LoLA order: left FL, FR, RL, RR, right FL, FR, RL, RR.
    std::array<double, kFootSensorCount> foot_pressures() const;
    double torso_height() const;  // z of the torso reference point, m
    bool fallen() const;          // torso up axis more than 45 degrees from vertical
    double total_mass() const;    // kg

    // The whole MuJoCo qpos (model nq values: root free joint, then the hinges in tree order),
    // e.g. to mirror the state into a viewer's own mjData. Valid after load, reset and step.
    std::span<const double> qpos() const;

    // Raw MuJoCo access (e.g. for a viewer). Do not change the model's structure.
    const mjModel_* model() const { return m_; }
    const mjData_* data() const { return d_; }

private:
    MujocoSim() = default;

    struct Hold {
        bool active = false;
        double angle = 0.0;
        double strength = 0.0;
    };

    mjModel_* m_ = nullptr;  // only actuator gain/bias/forcerange and dof damping change (stiffness)
    mjData_* d_ = nullptr;
    std::vector<std::string> names_;
    std::vector<int> qpos_adr_, dof_adr_, act_id_;
    std::vector<double> lo_, hi_, kp0_, effort0_, damping_on_, damping_off_;
    std::vector<double> rest_, target_, stiffness_, q_, qd_;
    std::vector<Hold> holds_;
    int hyp_left_ = -1, hyp_right_ = -1;  // HipYawPitch pair
    int torso_body_ = -1;
    int acc_adr_ = -1, gyro_adr_ = -1, quat_adr_ = -1;
    std::array<int, kFootSensorCount> fsr_adr_{};
    std::array<int, 2> sole_geoms_{-1, -1};
    double pending_ = 0.0;  // simulated time owed to the caller (< one timestep)

    void apply_actuator(int j);
    void apply_holds();
    void refresh();
};

}  // namespace kme::sim
