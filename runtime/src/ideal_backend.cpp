// ideal: perfect position servos without physics. Each write() moves a stiff joint towards its
// target by at most max_velocity * period (no limit where the description gives no velocity); a
// limp joint (stiffness 0) stays where it is: there is no gravity. No sensors, no hand (the
// protocol answers sim_hand on ideal with 501). Not bound to the wall clock, so it runs at any time
// factor; the loop's own period is what it integrates over (ros2_control's GenericSystem).
#include <cmath>
#include <limits>
#include <vector>

#include "kme/runtime/hardware_registry.hpp"

namespace kme::server {
namespace {

class IdealBackend final : public RobotHardware {
 public:
  std::string name() const override { return "ideal"; }

  ReturnType on_configure(const RobotDescription& robot, const HardwareInfo* /*info*/, std::string* /*error*/) override {
    const std::size_t n = robot.size();
    min_.resize(n);
    max_.resize(n);
    vmax_.resize(n);
    rest_.resize(n);
    for (std::size_t j = 0; j < n; ++j) {
      const Joint& joint = robot.joints[j];
      min_[j] = joint.min;
      max_[j] = joint.max;
      vmax_[j] = joint.max_velocity > 0 ? joint.max_velocity : std::numeric_limits<double>::infinity();
      rest_[j] = joint.clamp(joint.rest);
    }
    position_.assign(n, 0.0);
    velocity_.assign(n, 0.0);
    configured_ = true;
    return ReturnType::ok;
  }

  ReturnType on_activate(std::string* error) override {
    if (!configured_) {
      if (error) *error = "ideal backend: activate before configure";
      return ReturnType::error;
    }
    position_ = rest_;
    velocity_.assign(velocity_.size(), 0.0);
    return ReturnType::ok;
  }

  ReturnType on_deactivate() override { return ReturnType::ok; }

  const std::vector<std::string>& sensor_names() const override { return sensor_names_; }

  ReturnType read(double /*time*/, double /*period*/, HardwareState& state) override {
    const std::size_t n = position_.size();
    if (state.position.size() != n || state.velocity.size() != n) return ReturnType::error;
    for (std::size_t j = 0; j < n; ++j) {
      state.position[j] = position_[j];
      state.velocity[j] = velocity_[j];
    }
    return ReturnType::ok;
  }

  ReturnType write(double /*time*/, double period, const HardwareCommand& command) override {
    const std::size_t n = position_.size();
    if (command.position.size() != n || command.stiffness.size() != n) return ReturnType::error;
    for (std::size_t j = 0; j < n; ++j) {
      const double before = position_[j];
      const double target = command.position[j];
      if (command.stiffness[j] > 0 && std::isfinite(target)) {
        const double goal = target < min_[j] ? min_[j] : (target > max_[j] ? max_[j] : target);
        const double step = vmax_[j] * period;
        const double delta = goal - before;
        position_[j] = delta > step ? before + step : (delta < -step ? before - step : goal);
      }
      velocity_[j] = period > 0 ? (position_[j] - before) / period : 0.0;
    }
    return ReturnType::ok;
  }

 private:
  bool configured_ = false;
  std::vector<double> min_, max_, vmax_, rest_, position_, velocity_;
  std::vector<std::string> sensor_names_;  // none
};

}  // namespace

void register_ideal_backend(HardwareRegistry& registry) {
  registry.add({"ideal", "perfect position servos without physics (no device; any time factor)",
                [] { return std::unique_ptr<RobotHardware>(std::make_unique<IdealBackend>()); }});
}

}  // namespace kme::server
