// sim: MuJoCo physics of the robot's model (kme::sim::MujocoSim) behind the hardware interface.
// The sim's joints are the description's, in wire order (mapped into the model by the body
// layer); model joints the description lacks (hands and wrists of the 22-joint nao-rc) are held
// at the model's rest pose with full stiffness. write() sets targets and stiffness and advances
// the simulation by one period (the sim carries the remainder of whole timesteps). After each
// step the whole qpos is mirrored into a preallocated buffer for viewers (try_lock).
// A simulator: SimulatorControls (hand, reset or lying down, falls, viewer copy); simulated time, so any time factor.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <mutex>
#include <vector>

#include "kme/runtime/hardware_registry.hpp"
#include "kme/runtime/sim_hardware.hpp"
#include "kme/sim/mujoco_sim.hpp"

namespace kme::server {
namespace {

using kme::sim::MujocoSim;

class SimBackend final : public RobotHardware, public SimulatorControls {
 public:
  SimBackend() = default;
  // a simulator made by the caller (make_sim_hardware), taken by on_configure
  explicit SimBackend(std::unique_ptr<MujocoSim> given) : given_(std::move(given)) {}
  std::string name() const override { return "sim"; }
  SimulatorControls* simulator() override { return this; }

  ReturnType on_configure(const RobotDescription& robot, const HardwareInfo* /*info*/, std::string* error) override {
    auto fail = [&](std::string message) {
      if (error) *error = std::move(message);
      return ReturnType::error;
    };
    if (given_) {
      sim_ = std::move(given_);  // made by the caller (make_sim_hardware)
    } else {
      if (robot.model_file.empty())
        return fail("sim backend: robot '" + robot.name + "' names no physics model (<model> in its description " +
                    robot.source_file + "); use a bundled robot such as --robot nao-rc, or --backend ideal");
      std::error_code ec;
      if (!std::filesystem::is_regular_file(robot.model_file, ec))
        return fail("sim backend: physics model " + robot.model_file + " of robot '" + robot.name +
                    "' not found");
      std::string load_error;
      sim_ = MujocoSim::load(robot, &load_error);
      if (!sim_) return fail("sim backend: " + load_error);
    }
    if (static_cast<std::size_t>(sim_->joint_count()) != robot.size())
      return fail("sim backend: the simulator has " + std::to_string(sim_->joint_count()) + " joints for " +
                  std::to_string(robot.size()) + " in robot '" + robot.name + "'");
    {
      std::lock_guard lock(mirror_mutex_);
      mirror_qpos_.assign(sim_->qpos().size(), 0.0);
      mirror_valid_ = false;
    }
    sensor_names_ = sim_->sensor_names();
    return ReturnType::ok;
  }

  ReturnType on_activate(std::string* error) override {
    if (!sim_) {
      if (error) *error = "sim backend: activate before configure";
      return ReturnType::error;
    }
    // standing rest pose, every servo at the rest target with stiffness 1, no hands; the joints
    // the description lacks stay like that
    sim_->reset();
    publish();
    return ReturnType::ok;
  }

  ReturnType on_deactivate() override {
    if (sim_) sim_->clear_external_holds();
    return ReturnType::ok;
  }

  const std::vector<std::string>& sensor_names() const override { return sensor_names_; }

  ReturnType read(double /*time*/, double /*period*/, HardwareState& state) override {
    if (!sim_) return ReturnType::error;
    const std::size_t n = static_cast<std::size_t>(sim_->joint_count());
    if (state.position.size() != n || state.velocity.size() != n || state.sensors.size() != sensor_names_.size())
      return ReturnType::error;
    const auto q = sim_->positions();
    const auto qd = sim_->velocities();
    std::copy(q.begin(), q.end(), state.position.begin());
    std::copy(qd.begin(), qd.end(), state.velocity.begin());
    sim_->read_sensors(state.sensors);
    return ReturnType::ok;
  }

  ReturnType write(double /*time*/, double period, const HardwareCommand& command) override {
    if (!sim_) return ReturnType::error;
    const int n = sim_->joint_count();
    if (command.position.size() != static_cast<std::size_t>(n) || command.stiffness.size() != static_cast<std::size_t>(n))
      return ReturnType::error;
    for (int i = 0; i < n; ++i) {
      sim_->set_target(i, command.position[static_cast<std::size_t>(i)]);  // clamped to the range, NaN ignored
      sim_->set_stiffness(i, command.stiffness[static_cast<std::size_t>(i)]);
    }
    sim_->step(period);
    publish();
    return ReturnType::ok;
  }

  bool hand_hold(int joint, double angle, double strength) override {
    if (!sim_ || joint < 0 || joint >= sim_->joint_count()) return false;
    if (!std::isfinite(angle) || !std::isfinite(strength)) return false;
    sim_->set_external_hold(joint, angle, strength);
    return true;
  }

  bool hand_release(int joint) override {
    if (!sim_) return false;
    if (joint == -1) {
      sim_->clear_external_holds();
      return true;
    }
    if (joint < 0 || joint >= sim_->joint_count()) return false;
    sim_->clear_external_hold(joint);
    return true;
  }

  // standing rest pose again, as on_activate (the hand lets go, the sim's clock restarts), or
  // lying on its back or front with the joints as they are (the clock runs on); the loop writes
  // its stiffness before the next step
  bool reset(Placement placement, std::span<const double> pose = {}) override {
    if (!sim_) return false;
    using Lying = MujocoSim::Lying;
    if (!pose.empty()) {
      if (placement == Placement::standing) return false;  // (MujocoSim::reset(pose) allocates)
      sim_->pose_joints(pose);
    }
    switch (placement) {
      case Placement::standing: sim_->reset(); break;
      case Placement::face_up: sim_->lay(Lying::face_up); break;
      case Placement::face_down: sim_->lay(Lying::face_down); break;
      case Placement::side_left: sim_->lay(Lying::side_left); break;
      case Placement::side_right: sim_->lay(Lying::side_right); break;
    }
    publish();
    return true;
  }

  bool fallen() const override { return sim_ && sim_->fallen(); }

  bool copy_state(std::vector<double>& qpos, double& time) const override {
    std::lock_guard lock(mirror_mutex_);
    if (!mirror_valid_) return false;
    qpos.assign(mirror_qpos_.begin(), mirror_qpos_.end());
    time = mirror_time_;
    return true;
  }

 private:
  std::unique_ptr<MujocoSim> given_;  // until on_configure takes it
  std::unique_ptr<MujocoSim> sim_;
  std::vector<std::string> sensor_names_;
  // the viewer's mirror: sized by on_configure, filled by the control thread (never waits)
  mutable std::mutex mirror_mutex_;
  std::vector<double> mirror_qpos_;
  double mirror_time_ = 0;
  bool mirror_valid_ = false;

  // control thread: copy the state unless a reader is copying it right now (then skip a cycle)
  void publish() noexcept {
    std::unique_lock lock(mirror_mutex_, std::try_to_lock);
    if (!lock.owns_lock()) return;
    const auto q = sim_->qpos();
    if (q.size() != mirror_qpos_.size()) return;
    std::copy(q.begin(), q.end(), mirror_qpos_.begin());
    mirror_time_ = sim_->time();
    mirror_valid_ = true;
  }
};

}  // namespace

std::unique_ptr<RobotHardware> make_sim_hardware(std::unique_ptr<kme::sim::MujocoSim> sim) {
  return std::make_unique<SimBackend>(std::move(sim));
}

void register_sim_backend(HardwareRegistry& registry) {
  registry.add({"sim", "the robot's MuJoCo model (<model> of its description), real physics",
                [] { return std::unique_ptr<RobotHardware>(std::make_unique<SimBackend>()); }});
}

}  // namespace kme::server
