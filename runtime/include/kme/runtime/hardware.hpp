// The robot behind one interface, shaped like ros2_control's hardware component: lifecycle hooks,
// then read() and write() once per control cycle. Backends are found by name in a
// HardwareRegistry (hardware_registry.hpp); their settings come from the robot description's
// <hardware backend="..."> block (kme::HardwareInfo). What only a simulator can do (a person's
// hand, standing up again, a viewer's copy of the physics) is the optional SimulatorControls.
#pragma once

#include <array>
#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "kme/robot.hpp"

namespace kme::server {

enum class ReturnType { ok, error, deactivate };

// A fault the hardware survives, seen during one cycle (a servo that did not answer, a bad
// checksum, an overheating servo): the loop counts it, publishes the text and goes to the safe
// state. Fixed storage: setting it never allocates.
struct HardwareFault {
  static constexpr std::size_t kMax = 159;
  bool active = false;
  std::array<char, kMax + 1> text{};
  void set(std::string_view message) noexcept {
    const std::size_t n = message.size() < kMax ? message.size() : kMax;
    message.copy(text.data(), n);
    text[n] = '\0';
    active = true;
  }
  void clear() noexcept { active = false; }
  std::string_view view() const noexcept { return active ? std::string_view(text.data()) : std::string_view(); }
};

// whether two fault texts name the same fault: equal once what is in parentheses is left out, so
// "servo 3 (r_sho_roll) stopped answering (no reply, 12 cycles)" is the fault of 11 cycles too.
// Backends put details that change (counts, values, hints) in parentheses. Allocation-free.
inline bool same_fault(std::string_view a, std::string_view b) noexcept {
  // the next character of s outside parentheses, from i (moves i past it); '\0' at the end
  const auto next = [](std::string_view s, std::size_t& i) {
    int depth = 0;
    while (i < s.size()) {
      const char c = s[i++];
      if (c == '(') ++depth;
      else if (c == ')' && depth > 0) --depth;
      else if (depth == 0) return c;
    }
    return '\0';
  };
  std::size_t i = 0, j = 0;
  for (;;) {
    const char x = next(a, i), y = next(b, j);
    if (x != y) return false;
    if (x == '\0') return true;
  }
}

// what the hardware reports each cycle; sized once by the loop after on_configure, never resized
struct HardwareState {
  std::vector<double> position;  // measured joint angles, wire order
  std::vector<double> velocity;  // rad/s, 0 where unknown
  std::vector<double> sensors;   // values of sensor_names(), same order
  // a robot-side button press seen this cycle ("chest", ...); empty if none
  std::string button;
  HardwareFault fault;  // cleared by the loop before each read
};

// what the control loop commands each cycle; sized once, never resized
struct HardwareCommand {
  std::vector<double> position;   // joint targets, wire order, within limits, finite
  std::vector<double> stiffness;  // 0 (limp) .. 1 (full strength)
};

// who sets the pace of the control loop
enum class Pacing {
  loop,      // the loop sleeps until each next cycle (a servo bus, a simulator)
  hardware,  // read() blocks until the hardware's next packet (LoLA: every 12 ms); lock-step
};

struct HardwareTiming {
  Pacing pacing = Pacing::loop;
  double period = 0;       // Pacing::hardware: the hardware's period in seconds (sets the loop's)
  bool real_time = false;  // real motors: the loop runs at wall-clock speed (time factor 1 only)
};

// What the robot does when nobody commands it any more: the loop stops, the controlling client
// disconnects, the bus fails or the server shuts down. Never a jump: `hold` keeps the pose it
// has reached with stiffness; `release` holds for hold_s seconds, then lets go (stiffness ramps to
// 0 while the loop runs; torque off once it stops).
struct SafeState {
  enum class Kind { hold, release };
  Kind kind = Kind::hold;
  double hold_s = 0;
  // the hardware keeps holding once the loop has stopped (a servo holds its last goal); where it
  // does not (LoLA wants an answer every 12 ms), a shutdown releases after the hold time
  bool holds_unattended = true;
  std::string describe() const;  // "hold the pose with stiffness", "hold 2 s, then release torque"
};

// Simulator-only controls; RobotHardware::simulator() returns nullptr where there is none (real
// hardware, ideal). Called from the control thread between cycles; no allocation.
class SimulatorControls {
 public:
  virtual ~SimulatorControls() = default;
  // a person's hand pulling a joint towards an angle with a strength 0..1 (false: refused)
  virtual bool hand_hold(int joint, double angle, double strength) = 0;
  virtual bool hand_release(int joint) = 0;  // -1: all joints
  // where a reset puts the robot: standing at its rest pose, or lying on its back, its front or a
  // side with the joints as they are (to design a stand-up)
  enum class Placement { standing, face_up, face_down, side_left, side_right };
  // the robot stands at its rest pose again (after a fall), or lies down, with its joints as they
  // are or, given a lying `pose` (one value per joint, NaN = as it is), in that pose; before the
  // next read(). A pose with `standing` is refused (false)
  virtual bool reset(Placement placement, std::span<const double> pose = {}) = 0;
  // the robot has fallen (its torso more than 45 degrees from upright); read after read()
  virtual bool fallen() const = 0;
  // for a viewer: the simulator's whole state (qpos, root included) and its time as of the latest
  // cycle. Thread-safe, any thread; the control thread publishes without blocking. false when
  // nothing has been published yet.
  virtual bool copy_state(std::vector<double>& qpos, double& time) const = 0;
};

class RobotHardware {
 public:
  virtual ~RobotHardware() = default;
  virtual std::string name() const = 0;

  // lifecycle. configure maps the robot's joints, reads the description's <hardware> block for
  // this backend (`info`, nullptr when the description has none) and allocates; it may open the
  // device and check that every configured servo answers. activate powers up; deactivate leaves
  // the robot in its safe state.
  virtual ReturnType on_configure(const RobotDescription& robot, const HardwareInfo* info, std::string* error) = 0;
  virtual ReturnType on_activate(std::string* error) = 0;
  virtual ReturnType on_deactivate() = 0;
  virtual ReturnType on_error() { return ReturnType::ok; }

  // sensor names, fixed after on_configure
  virtual const std::vector<std::string>& sensor_names() const = 0;

  // once per cycle: no heap allocation, no exceptions, no blocking beyond the hardware's own
  // rate. `period` is the measured time since the previous cycle (the nominal period for a
  // simulator running faster than real time). A survivable fault goes into state.fault; error
  // means the hardware is gone (the loop stops and calls on_error).
  virtual ReturnType read(double time, double period, HardwareState& state) = 0;
  virtual ReturnType write(double time, double period, const HardwareCommand& command) = 0;

  virtual HardwareTiming timing() const { return {}; }
  // can the hardware carry a cycle of `period` seconds (a bus's bytes at its baud rate)? false
  // and a message saying what would fit; called by the loop before it starts
  virtual bool check_period(double /*period*/, std::string* /*error*/) const { return true; }
  virtual SafeState safe_state() const { return {}; }
  virtual SimulatorControls* simulator() { return nullptr; }
  const SimulatorControls* simulator() const { return const_cast<RobotHardware*>(this)->simulator(); }
};

}  // namespace kme::server
