// Private: the hardware a physics check plays on. kme-server's sim backend (make_sim_hardware)
// around a simulator the check made, with what a trial adds around it: the start placement (after
// the backend's own activation, so the loop's first read finds the robot there), command latency
// (whole cycles) and sensor noise. It keeps the loop's last command for the check to read.
#pragma once

#include <cmath>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "kme/analysis/sim_check.hpp"
#include "kme/runtime/control_loop.hpp"
#include "kme/runtime/hardware.hpp"
#include "kme/sim/mujoco_sim.hpp"

namespace kme::analysis::detail {

// splitmix64: a small, fully specified generator, so every platform draws the same numbers
struct Random {
  std::uint64_t state = 0;
  explicit Random(std::uint64_t seed) : state(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  double gaussian() {  // Box-Muller
    const double u = 1.0 - uniform(), v = uniform();
    return std::sqrt(-2.0 * std::log(u)) * std::cos(6.283185307179586 * v);
  }
};

// the physics check's rule for where the torso is (docs/safety.md "Goals"), for the check of a
// motion and of a behaviour alike. down: the sim's fallen() (more than 45 degrees from upright) and
// below 60 % of its standing height (a deep bow tilts past 45 degrees without falling); up: within
// 45 degrees and at least 60 %; upright: SimCheckOptions' height and tilt (sitting or kneeling is
// neither). A fall is down after having been up since it was last down: a stand-up's pike, head
// down with the hips high, is neither up nor a fall
class TorsoWatch {
 public:
  // measures the standing height: make it while the model stands at rest, before the start places it
  TorsoWatch(const sim::MujocoSim& sim, const SimCheckOptions& o)
      : sim_(sim), standing_(sim.torso_height()), upright_height_(o.upright_height), upright_cos_(std::cos(o.upright_tilt)) {}
  // where the robot starts (after the start placed it)
  void begin() { up_since_down_ = up(); }
  double standing() const { return standing_; }
  bool down() const { return sim_.fallen() && sim_.torso_height() < 0.6 * standing_; }
  bool up() const { return !sim_.fallen() && sim_.torso_height() >= 0.6 * standing_; }
  bool upright() const {
    return sim_.torso_height() >= upright_height_ * standing_ && sim_.torso_up_components()[2] >= upright_cos_;
  }
  // one sample: true when the robot fell in it
  bool sample() {
    const bool is_down = down();
    const bool fell = is_down && up_since_down_;
    if (is_down) up_since_down_ = false;
    else if (up()) up_since_down_ = true;
    return fell;
  }

 private:
  const sim::MujocoSim& sim_;
  double standing_, upright_height_, upright_cos_;
  bool up_since_down_ = false;
};

class SimCheckHardware final : public server::RobotHardware {
 public:
  SimCheckHardware(std::unique_ptr<server::RobotHardware> backend, sim::MujocoSim* sim, SimStart start,
                   const SimPerturbation* perturbation)
      : inner_(std::move(backend)), sim_(sim), start_(std::move(start)), noise_(perturbation ? perturbation->noise_seed : 0) {
    if (perturbation) {
      latency_ = perturbation->latency_cycles > 0 ? perturbation->latency_cycles : 0;
      position_noise_ = perturbation->position_noise;
      imu_noise_ = perturbation->imu_noise;
      offset_ = perturbation->start_offset;
      roll_ = perturbation->start_roll;
      pitch_ = perturbation->start_pitch;
      drop_ = perturbation->start_drop;
    }
  }

  std::string name() const override { return inner_->name(); }
  server::SimulatorControls* simulator() override { return inner_->simulator(); }
  server::HardwareTiming timing() const override { return inner_->timing(); }
  server::SafeState safe_state() const override { return inner_->safe_state(); }

  server::ReturnType on_configure(const RobotDescription& robot, const HardwareInfo* info, std::string* error) override {
    const auto r = inner_->on_configure(robot, info, error);
    if (r != server::ReturnType::ok) return r;
    const std::size_t n = robot.size();
    last_.position.assign(n, 0.0);
    last_.stiffness.assign(n, 0.0);
    delayed_.assign(static_cast<std::size_t>(latency_) + 1, last_);
    const auto& names = inner_->sensor_names();
    imu_.assign(names.size(), false);
    for (std::size_t i = 0; i < names.size(); ++i)
      imu_[i] = names[i].rfind("accel.", 0) == 0 || names[i].rfind("gyro.", 0) == 0 || names[i].rfind("angle.", 0) == 0;
    return r;
  }

  // the backend stands the robot at rest; then it goes where the check starts
  server::ReturnType on_activate(std::string* error) override {
    const auto r = inner_->on_activate(error);
    if (r != server::ReturnType::ok) return r;
    std::vector<double> pose = start_.pose;
    if (!offset_.empty()) {
      if (pose.empty()) pose.assign(sim_->rest_pose().begin(), sim_->rest_pose().end());
      for (std::size_t j = 0; j < pose.size() && j < offset_.size(); ++j) pose[j] += offset_[j];
    }
    if (!pose.empty()) sim_->reset(pose);
    using Lying = sim::MujocoSim::Lying;
    const auto lay = [&](Lying how) { sim_->lay(how, roll_, pitch_, drop_); };
    if (start_.kind == SimStart::Kind::face_up) lay(Lying::face_up);
    if (start_.kind == SimStart::Kind::face_down) lay(Lying::face_down);
    if (start_.kind == SimStart::Kind::side_left) lay(Lying::side_left);
    if (start_.kind == SimStart::Kind::side_right) lay(Lying::side_right);
    primed_ = false;
    return r;
  }
  server::ReturnType on_deactivate() override { return inner_->on_deactivate(); }
  const std::vector<std::string>& sensor_names() const override { return inner_->sensor_names(); }

  server::ReturnType read(double time, double period, server::HardwareState& state) override {
    const auto r = inner_->read(time, period, state);
    if (r != server::ReturnType::ok) return r;
    if (position_noise_ > 0)
      for (double& q : state.position) q += position_noise_ * noise_.gaussian();
    if (imu_noise_ > 0)
      for (std::size_t i = 0; i < state.sensors.size() && i < imu_.size(); ++i)
        if (imu_[i]) state.sensors[i] += imu_noise_ * noise_.gaussian();
    return r;
  }

  // the loop's command arrives `latency_` cycles later (until then the servos keep the first one)
  server::ReturnType write(double time, double period, const server::HardwareCommand& command) override {
    last_.position = command.position;  // same sizes: no allocation
    last_.stiffness = command.stiffness;
    if (latency_ == 0) return inner_->write(time, period, command);
    if (!primed_) {
      for (auto& c : delayed_) c = command;
      primed_ = true;
    }
    delayed_[head_] = command;
    head_ = (head_ + 1) % delayed_.size();
    return inner_->write(time, period, delayed_[head_]);  // the oldest
  }

  // what the loop commanded in the latest cycle (before the latency)
  const server::HardwareCommand& last_command() const { return last_; }

 private:
  std::unique_ptr<server::RobotHardware> inner_;
  sim::MujocoSim* sim_;
  SimStart start_;
  Random noise_;
  int latency_ = 0;
  double position_noise_ = 0, imu_noise_ = 0;
  std::vector<double> offset_;
  double roll_ = 0, pitch_ = 0, drop_ = 0;  // a lying start's extra tilt and drop
  std::vector<bool> imu_;
  server::HardwareCommand last_;
  std::vector<server::HardwareCommand> delayed_;
  std::size_t head_ = 0;
  bool primed_ = false;
};

// What a check plays on, the motion's and the behaviour's alike: the simulator (its model
// perturbed), the torso's rule measured at rest, and kme-server's loop in lock-step over the sim
// backend with the robot placed where the check starts.
struct CheckRig {
  sim::MujocoSim* sim = nullptr;               // owned by the loop's hardware
  std::optional<TorsoWatch> torso;
  const SimCheckHardware* hardware = nullptr;  // the loop's
  std::optional<server::ControlLoop> loop;
};
// false and *why when there is no model, the model is fixed to the world (nothing could fall or
// slip), the simulator does not load or the loop does not start
bool set_up_check(const body::BodyModelPtr& body, const SimCheckOptions& o, const SimPerturbation* perturbation,
                  CheckRig& rig, std::string* why);

}  // namespace kme::analysis::detail
