// lola: a Nao V6 through LoLA, its low-level Unix socket (/tmp/robocup on the robot). LoLA sends a
// sensor packet every 12 ms and takes one actuator packet in answer, so the hardware sets the
// pace: read() waits for the next packet (lock-step), write() answers it.
//
// Joints map by name to LoLA's 25-joint order (RHipYawPitch, where a description has it, follows
// LHipYawPitch on the robot's one motor). A joint with stiffness 0 is sent its measured angle, as
// LoLA wants for going limp; LoLA joints the description lacks (the hands and wrists of nao-rc)
// are limp the same way. Sensors: IMU, torso angles, foot pressure, touch, battery, sonar, and per
// joint temperature, current and temperature status; a press of the chest button is the robot's
// button (the editor stores a pose). Safe state: LoLA cannot hold without answers, so a shutdown
// holds for hold_time and then ramps stiffness to 0 (sit the robot down first).
// read() and write() use fixed buffers only.
#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <thread>

#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include "kme/lola/lola.hpp"
#include "kme/numbers.hpp"
#include "kme/runtime/hardware_registry.hpp"

namespace kme::server {
namespace {

using kme::lola::kJoints;

class LolaBackend final : public RobotHardware {
 public:
  ~LolaBackend() override { close_socket(); }
  std::string name() const override { return "lola"; }
  HardwareTiming timing() const override { return {Pacing::hardware, kme::lola::kPeriod, true}; }
  SafeState safe_state() const override { return safe_; }
  const std::vector<std::string>& sensor_names() const override { return sensor_names_; }

  ReturnType on_configure(const RobotDescription& robot, const HardwareInfo* info, std::string* error) override {
    auto fail = [&](const std::string& m) {
      if (error) *error = "lola: " + m;
      return ReturnType::error;
    };
    path_ = info && !info->device.empty() ? info->device : "/tmp/robocup";
    const std::string where = info ? info->where() : std::string();
    const HardwareInfo none;
    const HardwareInfo& in = info ? *info : none;
    if (const std::string unknown = in.unknown_parameter({"safe_state", "hold_time", "connect_timeout", "packet_timeout"});
        !unknown.empty())
      return fail(where + unknown);
    const std::string safe = info ? info->parameter("safe_state", "hold") : "hold";
    if (safe != "hold" && safe != "release") return fail(where + "<param name=\"safe_state\"> must be hold or release");
    safe_.kind = safe == "release" ? SafeState::Kind::release : SafeState::Kind::hold;
    safe_.holds_unattended = false;
    if (!in.number_parameter("hold_time", 0.5, 0, 600, &safe_.hold_s) ||
        !in.number_parameter("connect_timeout", 2.0, 0, 600, &connect_timeout_) ||
        !in.number_parameter("packet_timeout", 1.0, 0.05, 60, &packet_timeout_))
      return fail(where + "hold_time, connect_timeout and packet_timeout are seconds (numbers >= 0)");

    // robot joints -> LoLA order; a mechanical follower reads its dominant joint
    joints_ = robot.size();
    map_.assign(joints_, -1);
    follow_.assign(joints_, -1);
    follow_sign_.assign(joints_, 1.0);
    for (const auto& d : robot.default_couplings) {
      if (!d.mechanical) continue;
      const int follower = d.left_dominant ? d.right : d.left;
      follow_[static_cast<std::size_t>(follower)] = d.left_dominant ? d.left : d.right;
      follow_sign_[static_cast<std::size_t>(follower)] = d.kind == CouplingKind::mirrored ? -1.0 : 1.0;
    }
    lola_used_.fill(false);
    for (std::size_t j = 0; j < joints_; ++j) {
      if (follow_[j] >= 0) continue;
      const int k = kme::lola::joint_index(robot.joints[j].name);
      if (k < 0)
        return fail("joint '" + robot.joints[j].name + "' of robot '" + robot.name +
                    "' is not a LoLA joint (LoLA's names: HeadYaw .. RHand, docs/hardware.md)");
      map_[j] = k;
      lola_used_[static_cast<std::size_t>(k)] = true;
    }
    for (std::size_t j = 0; j < joints_; ++j)
      if (follow_[j] >= 0 && map_[static_cast<std::size_t>(follow_[j])] < 0)
        return fail("joint '" + robot.joints[j].name + "' follows a joint that is not a LoLA joint");

    // sensors
    sensor_names_ = {"accel.x", "accel.y", "accel.z", "gyro.x", "gyro.y", "gyro.z", "angle.x", "angle.y",
                     "fsr.l.fl", "fsr.l.fr", "fsr.l.rl", "fsr.l.rr", "fsr.r.fl", "fsr.r.fr", "fsr.r.rl", "fsr.r.rr",
                     "battery.charge", "battery.status", "battery.current", "battery.temperature", "sonar.left",
                     "sonar.right"};
    for (auto t : kme::lola::kTouchNames) sensor_names_.push_back("touch." + std::string(t));
    for (auto n : kme::lola::kJointNames) sensor_names_.push_back("temp." + std::string(n));
    for (auto n : kme::lola::kJointNames) sensor_names_.push_back("current." + std::string(n));
    for (auto n : kme::lola::kJointNames) sensor_names_.push_back("status." + std::string(n));

    if (!connect_socket(error)) return ReturnType::error;
    // the first packet: what the robot is doing now
    char why[160] = "";
    if (!receive(packet_timeout_, why)) {
      close_socket();
      return fail(std::string(why) + " from " + path_);
    }
    return ReturnType::ok;
  }

  ReturnType on_activate(std::string* error) override {
    if (fd_ < 0) {
      if (error) *error = "lola: activate before configure";
      return ReturnType::error;
    }
    previous_ = sensors_.position;
    chest_was_ = sensors_.touch[0] != 0;
    return ReturnType::ok;
  }

  ReturnType on_deactivate() override {
    close_socket();
    return ReturnType::ok;
  }

  ReturnType read(double, double period, HardwareState& state) override {
    if (fd_ < 0 || state.position.size() != joints_ || state.sensors.size() != sensor_names_.size())
      return ReturnType::error;
    char why[160] = "";
    if (!receive(packet_timeout_, why)) {
      state.fault.set(why);
      return ReturnType::error;
    }
    const auto& s = sensors_;
    for (std::size_t j = 0; j < joints_; ++j) {
      const int k = map_[j] >= 0 ? map_[j] : map_[static_cast<std::size_t>(follow_[j])];
      const double sign = map_[j] >= 0 ? 1.0 : follow_sign_[j];
      const auto i = static_cast<std::size_t>(k);
      state.position[j] = sign * s.position[i];
      state.velocity[j] = period > 0 ? sign * (s.position[i] - previous_[i]) / period : 0.0;
    }
    previous_ = s.position;
    // B-Human's NaoProvider inverts LoLA's accelerometer: upright reads +9.81 on z, like the sim
    double* out = state.sensors.data();
    for (float v : s.accelerometer) *out++ = -v;
    for (float v : s.gyroscope) *out++ = v;
    for (float v : s.angles) *out++ = v;
    for (float v : s.fsr) *out++ = v;
    for (float v : s.battery) *out++ = v;
    for (float v : s.sonar) *out++ = v;
    for (float v : s.touch) *out++ = v;
    for (float v : s.temperature) *out++ = v;
    for (float v : s.current) *out++ = v;
    for (auto v : s.status) *out++ = v;
    // the chest button: a press is the moment it goes down
    const bool chest = s.touch[0] != 0;
    if (chest && !chest_was_) state.button.assign("chest");  // capacity reserved by the loop
    chest_was_ = chest;
    // LoLA's own temperature protection: status 3 is critical
    for (std::size_t k = 0; k < kJoints; ++k)
      if (s.status[k] >= 3 && lola_used_[k]) {
        char text[96];
        std::snprintf(text, sizeof text, "lola: %s is critically hot (%.0f C, status %d)",
                      std::string_view(kme::lola::kJointNames[k]).data(), s.temperature[k], static_cast<int>(s.status[k]));
        state.fault.set(text);
        break;
      }
    return ReturnType::ok;
  }

  ReturnType write(double, double, const HardwareCommand& command) override {
    if (fd_ < 0 || command.position.size() != joints_) return ReturnType::error;
    auto& a = actuators_;
    // limp, at the measured angle: every LoLA joint until a robot joint says otherwise
    for (std::size_t k = 0; k < kJoints; ++k) {
      a.position[k] = sensors_.position[k];
      a.stiffness[k] = 0.0f;
    }
    for (std::size_t j = 0; j < joints_; ++j) {
      if (map_[j] < 0) continue;
      const auto k = static_cast<std::size_t>(map_[j]);
      const double s = std::clamp(command.stiffness[j], 0.0, 1.0);
      if (s > 0 && std::isfinite(command.position[j])) {
        a.position[k] = static_cast<float>(command.position[j]);
        a.stiffness[k] = static_cast<float>(s);
      }
    }
    a.chest = {0.0f, 0.6f, 0.0f};  // green: KME is answering
    const std::size_t n = kme::lola::encode(a, tx_);
    if (n == 0) return ReturnType::error;
    std::size_t done = 0;
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::milliseconds(5);
    while (done < n) {
      const ssize_t w = ::send(fd_, tx_.data() + done, n - done, MSG_NOSIGNAL | MSG_DONTWAIT);
      if (w > 0) {
        done += static_cast<std::size_t>(w);
        continue;
      }
      if (w < 0 && errno != EAGAIN && errno != EINTR) return ReturnType::error;  // LoLA is gone
      if (std::chrono::steady_clock::now() > give_up) return ReturnType::error;
      pollfd p{fd_, POLLOUT, 0};
      ::poll(&p, 1, 1);
    }
    return ReturnType::ok;
  }

 private:
  bool connect_socket(std::string* error) {
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    if (path_.size() >= sizeof addr.sun_path) {
      if (error) *error = "lola: socket path too long: " + path_;
      return false;
    }
    std::memcpy(addr.sun_path, path_.c_str(), path_.size() + 1);
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::duration<double>(connect_timeout_);
    int last = 0;
    do {
      fd_ = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
      if (fd_ >= 0 && ::connect(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) == 0) return true;
      last = errno;
      close_socket();
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    } while (std::chrono::steady_clock::now() < give_up);
    if (error)
      *error = "lola: cannot connect to LoLA at " + path_ + ": " + std::strerror(last) +
               " (is LoLA running? On a Nao V6 its socket is /tmp/robocup; `kme-emu lola --socket PATH` serves one)";
    return false;
  }

  void close_socket() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
    rx_len_ = 0;
  }

  // the newest whole sensor packet into sensors_, waiting up to `timeout` s; false and why
  bool receive(double timeout, char* why) {
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout);
    bool got = false;
    for (;;) {
      // every packet already here: the newest counts (older ones were answered late, or never)
      for (;;) {
        std::size_t used = 0;
        const auto r = kme::lola::decode(std::span<const std::uint8_t>(rx_.data(), rx_len_), incoming_, &used, error_);
        if (r == kme::lola::DecodeResult::incomplete) break;
        if (r == kme::lola::DecodeResult::malformed) {
          std::snprintf(why, 160, "lola: a malformed sensor packet (%s)", error_.data());
          return false;
        }
        std::memmove(rx_.data(), rx_.data() + used, rx_len_ - used);
        rx_len_ -= used;
        sensors_ = incoming_;
        got = true;
      }
      if (got) return true;
      if (rx_len_ == rx_.size()) {
        std::snprintf(why, 160, "lola: a sensor packet larger than %zu bytes", rx_.size());
        return false;
      }
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(give_up - std::chrono::steady_clock::now());
      if (left.count() <= 0) {
        std::snprintf(why, 160, "lola: no sensor packet for %.2f s", timeout);
        return false;
      }
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, static_cast<int>(left.count())) <= 0) continue;
      const ssize_t n = ::recv(fd_, rx_.data() + rx_len_, rx_.size() - rx_len_, MSG_DONTWAIT);
      if (n == 0 || (n < 0 && errno != EAGAIN && errno != EINTR)) {
        std::snprintf(why, 160, "lola: the LoLA socket closed");
        return false;
      }
      if (n > 0) rx_len_ += static_cast<std::size_t>(n);
    }
  }

  std::string path_;
  int fd_ = -1;
  double connect_timeout_ = 2.0, packet_timeout_ = 1.0;
  SafeState safe_;
  std::size_t joints_ = 0;
  std::vector<int> map_, follow_;
  std::vector<double> follow_sign_;
  std::array<bool, kJoints> lola_used_{};
  std::vector<std::string> sensor_names_;
  kme::lola::SensorData sensors_, incoming_;
  kme::lola::ActuatorData actuators_;
  std::array<float, kJoints> previous_{};
  bool chest_was_ = false;
  std::array<std::uint8_t, 4 * kme::lola::kMaxPacket> rx_{};
  std::size_t rx_len_ = 0;
  std::array<std::uint8_t, kme::lola::kMaxPacket> tx_{};
  std::array<char, 120> error_{};
};

}  // namespace

void register_lola_backend(HardwareRegistry& registry) {
  registry.add({"lola", "a Nao V6 through LoLA (the Unix socket /tmp/robocup), paced by its 12 ms packets",
                [] { return std::unique_ptr<RobotHardware>(std::make_unique<LolaBackend>()); }});
}

}  // namespace kme::server
