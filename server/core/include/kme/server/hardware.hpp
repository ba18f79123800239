// The robot behind one interface, shaped like ros2_control's hardware component: lifecycle hooks,
// then read() and write() once per control cycle. Backends: ideal (perfect servos, no physics),
// sim (MuJoCo); real hardware (LoLA, Dynamixel) implements the same interface later.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "kme/robot.hpp"

namespace kme::server {

enum class ReturnType { ok, error, deactivate };

// what the hardware reports each cycle; sized once by on_configure, never resized
struct HardwareState {
  std::vector<double> position;  // measured joint angles, wire order
  std::vector<double> velocity;  // rad/s, 0 where unknown
  std::vector<double> sensors;   // values of sensor_names(), same order
  // a robot-side button press seen this cycle ("chest", ...); empty if none
  std::string button;
};

// what the control loop commands each cycle; sized once, never resized
struct HardwareCommand {
  std::vector<double> position;   // joint targets, wire order, within limits, finite
  std::vector<double> stiffness;  // 0 (limp) .. 1 (full strength)
};

class RobotHardware {
 public:
  virtual ~RobotHardware() = default;
  virtual std::string name() const = 0;

  // lifecycle: configure maps the robot's joints and allocates; activate powers up
  virtual ReturnType on_configure(const RobotDescription& robot, std::string* error) = 0;
  virtual ReturnType on_activate(std::string* error) = 0;
  virtual ReturnType on_deactivate() = 0;
  virtual ReturnType on_error() { return ReturnType::ok; }

  // sensor names, fixed after on_configure
  virtual const std::vector<std::string>& sensor_names() const = 0;

  // once per cycle: no heap allocation, no exceptions, no blocking beyond the hardware's own rate
  virtual ReturnType read(double time, double period, HardwareState& state) = 0;
  virtual ReturnType write(double time, double period, const HardwareCommand& command) = 0;

  // hardware that sets the pace itself (LoLA sends a packet every 12 ms) blocks in read()
  virtual bool drives_timing() const { return false; }

  // simulator-only: a person's hand pulling a joint (returns false where unsupported);
  // called from the control thread between cycles
  virtual bool hand_hold(int /*joint*/, double /*angle*/, double /*strength*/) { return false; }
  virtual bool hand_release(int /*joint*/) { return false; }  // -1: all joints
  virtual bool supports_hand() const { return false; }
  // simulator-only: the robot stands at its rest pose again (after a fall), called from the
  // control thread between cycles, before read(); no allocation. false where unsupported
  virtual bool reset_sim() { return false; }
  virtual bool supports_sim_reset() const { return false; }
  // simulate a robot-side button press (reported by the next read)
  virtual void press_button(const std::string& /*name*/) {}

  // simulator-only, for a viewer: copies the simulator's whole state (the physics model's qpos,
  // root included) and its time, as of the latest cycle. Thread-safe, any thread; the control
  // thread publishes it without blocking (a cycle whose publication finds a reader copying skips
  // it). false where there is no simulator (ideal, real hardware) or nothing published yet.
  virtual bool copy_sim_state(std::vector<double>& /*qpos*/, double& /*time*/) const { return false; }
};

// backends by name: "ideal" or "sim"; nullptr and a message for an unknown one
std::unique_ptr<RobotHardware> make_hardware(const std::string& backend, std::string* error);

}  // namespace kme::server
