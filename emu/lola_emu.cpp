// kme-emu lola: the Nao V6's LoLA socket. Every 12 ms (an absolute clock: a late tick is one late
// tick) it sends a sensor packet of the robot's state, laid out as a V6's (896 bytes), and reads
// the client's actuator packets with msgpack-cxx's own decoder: Position and Stiffness drive the
// body, the MuJoCo Nao (kme::sim) or a kinematic one (joints move towards their targets at their
// speed). It measures how long each answer took: the latency the benchmark reports.
#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <memory>
#include <numeric>
#include <vector>

#include <fcntl.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <msgpack.hpp>

#include "emu.hpp"
#include "kme/lola/lola.hpp"
#include "kme/robot.hpp"
#ifdef KME_EMU_HAVE_MUJOCO
#include "kme/sim/mujoco_sim.hpp"
#endif

namespace kme::emu {

namespace {

using Clock = std::chrono::steady_clock;
using kme::lola::kJoints;
std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

// what moves: the joints in LoLA order, and what the sensors see
class Body {
 public:
  virtual ~Body() = default;
  virtual void command(const std::array<float, kJoints>& target, const std::array<float, kJoints>& stiffness) = 0;
  virtual void step(double dt) = 0;
  virtual void sense(kme::lola::SensorData& d) = 0;
};

// joints follow their targets at the robot's speed when stiff; limp ones stay
class KinematicBody final : public Body {
 public:
  explicit KinematicBody(const RobotDescription& robot) {
    for (std::size_t k = 0; k < kJoints; ++k) {
      const int j = robot.index_of(kme::lola::kJointNames[k]);
      const Joint* joint = j >= 0 ? &robot.joints[static_cast<std::size_t>(j)] : nullptr;
      lo_[k] = joint ? joint->min : -3;
      hi_[k] = joint ? joint->max : 3;
      vmax_[k] = joint && joint->max_velocity > 0 ? joint->max_velocity : 5.0;
      q_[k] = joint ? joint->clamp(joint->rest) : 0;
      target_[k] = q_[k];
      stiffness_[k] = 1;
    }
  }
  void command(const std::array<float, kJoints>& t, const std::array<float, kJoints>& s) override {
    for (std::size_t k = 0; k < kJoints; ++k) {
      if (std::isfinite(t[k])) target_[k] = std::clamp<double>(t[k], lo_[k], hi_[k]);
      stiffness_[k] = std::clamp<double>(s[k], 0, 1);
    }
  }
  void step(double dt) override {
    for (std::size_t k = 0; k < kJoints; ++k) {
      if (stiffness_[k] <= 0) continue;
      const double d = target_[k] - q_[k], m = vmax_[k] * dt;
      q_[k] += std::clamp(d, -m, m);
    }
  }
  void sense(kme::lola::SensorData& d) override {
    for (std::size_t k = 0; k < kJoints; ++k) d.position[k] = static_cast<float>(q_[k]);
    d.accelerometer = {0.0f, 0.0f, -9.81f};  // LoLA's sign: upright reads -9.81 (B-Human inverts it)
    d.gyroscope = {0, 0, 0};
    d.angles = {0, 0};
    d.fsr.fill(5.3f / 8);  // kg, standing evenly
  }

 private:
  std::array<double, kJoints> q_{}, target_{}, stiffness_{}, lo_{}, hi_{}, vmax_{};
};

#ifdef KME_EMU_HAVE_MUJOCO
class MujocoBody final : public Body {
 public:
  explicit MujocoBody(std::unique_ptr<kme::sim::MujocoSim> sim) : sim_(std::move(sim)) {
    for (std::size_t k = 0; k < kJoints; ++k) map_[k] = sim_->index_of(kme::lola::kJointNames[k]);
  }
  void command(const std::array<float, kJoints>& t, const std::array<float, kJoints>& s) override {
    for (std::size_t k = 0; k < kJoints; ++k) {
      if (map_[k] < 0) continue;
      sim_->set_target(map_[k], t[k]);  // clamped, NaN ignored
      sim_->set_stiffness(map_[k], std::clamp<double>(s[k], 0, 1));
    }
  }
  void step(double dt) override { sim_->step(dt); }
  void sense(kme::lola::SensorData& d) override {
    const auto q = sim_->positions();
    for (std::size_t k = 0; k < kJoints; ++k) d.position[k] = map_[k] >= 0 ? static_cast<float>(q[static_cast<std::size_t>(map_[k])]) : 0.0f;
    const auto acc = sim_->accelerometer();
    for (int i = 0; i < 3; ++i) d.accelerometer[static_cast<std::size_t>(i)] = static_cast<float>(-acc[static_cast<std::size_t>(i)]);
    const auto gyro = sim_->gyroscope();
    for (int i = 0; i < 3; ++i) d.gyroscope[static_cast<std::size_t>(i)] = static_cast<float>(gyro[static_cast<std::size_t>(i)]);
    const auto ang = sim_->torso_angles();
    d.angles = {static_cast<float>(ang[0]), static_cast<float>(ang[1])};
    const auto fsr = sim_->foot_pressures();  // N; LoLA reports kg
    for (std::size_t i = 0; i < 8; ++i) d.fsr[i] = static_cast<float>(fsr[i] / 9.81);
  }

 private:
  std::unique_ptr<kme::sim::MujocoSim> sim_;
  std::array<int, kJoints> map_{};
};
#endif

void fill_config(kme::lola::SensorData& d) {
  std::snprintf(d.robot_config[0].data(), 32, "%s", "P0000073A07S00000KME");  // 20 characters, as a V6's
  std::snprintf(d.robot_config[1].data(), 32, "%s", "6.0.0");
  std::snprintf(d.robot_config[2].data(), 32, "%s", "P0000074A05S00000KME");
  std::snprintf(d.robot_config[3].data(), 32, "%s", "6.0.0");
}

// Position and Stiffness of an actuator map (msgpack-cxx's reading: independent of the backend's)
bool read_actuators(const msgpack::object& o, std::array<float, kJoints>& pos, std::array<float, kJoints>& stiff) {
  if (o.type != msgpack::type::MAP) return false;
  bool got_p = false, got_s = false;
  for (std::uint32_t i = 0; i < o.via.map.size; ++i) {
    const auto& kv = o.via.map.ptr[i];
    if (kv.key.type != msgpack::type::STR) continue;
    const std::string k = kv.key.as<std::string>();
    if ((k != "Position" && k != "Stiffness") || kv.val.type != msgpack::type::ARRAY || kv.val.via.array.size != kJoints)
      continue;
    auto& out = k == "Position" ? pos : stiff;
    for (std::size_t j = 0; j < kJoints; ++j) out[j] = kv.val.via.array.ptr[j].as<float>();
    (k == "Position" ? got_p : got_s) = true;
  }
  return got_p && got_s;
}

}  // namespace

int run_lola(const LolaOptions& o) {
  auto loaded = find_robot(o.robot);
  if (!loaded.robot) {
    std::cerr << "kme-emu: cannot load robot '" << o.robot << "': " << loaded.diagnostics.first_error() << "\n";
    return 1;
  }
  const RobotDescription& robot = *loaded.robot;
  std::unique_ptr<Body> body;
  std::string physics = o.physics;
#ifdef KME_EMU_HAVE_MUJOCO
  if (physics == "auto") physics = robot.model_file.empty() ? "kinematic" : "mujoco";
  if (physics == "mujoco") {
    std::string error;
    auto sim = kme::sim::MujocoSim::load(robot, &error);
    if (!sim) {
      std::cerr << "kme-emu: cannot load the physics model of '" << robot.name << "': " << error << "\n";
      return 1;
    }
    body = std::make_unique<MujocoBody>(std::move(sim));
  }
#else
  if (physics == "mujoco") {
    std::cerr << "kme-emu: built without MuJoCo (KME_WITH_MUJOCO=OFF): use --physics kinematic\n";
    return 2;
  }
  physics = "kinematic";
#endif
  if (!body) body = std::make_unique<KinematicBody>(robot);

  // the socket LoLA serves
  const int server = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  if (o.socket.size() >= sizeof addr.sun_path) {
    std::cerr << "kme-emu: socket path too long\n";
    return 2;
  }
  std::memcpy(addr.sun_path, o.socket.c_str(), o.socket.size() + 1);
  ::unlink(o.socket.c_str());
  if (server < 0 || ::bind(server, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0 || ::listen(server, 1) != 0) {
    std::cerr << "kme-emu: cannot serve " << o.socket << ": " << std::strerror(errno) << "\n";
    return 1;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::signal(SIGPIPE, SIG_IGN);
  std::cout << o.socket << std::endl;
  std::cerr << "kme-emu: LoLA for " << robot.name << " (" << physics << ") on " << o.socket
            << ": a sensor packet every " << o.period_s * 1000 << " ms; stop with Ctrl+C" << std::endl;

  std::FILE* log = o.log.empty() ? nullptr : std::fopen(o.log.c_str(), "w");
  std::vector<double> latency_us;  // per packet sent: the answer's latency, or -1 (none in time)
  latency_us.reserve(1 << 16);
  std::uint64_t packets = 0, answered = 0, missed = 0, extra = 0, late_ticks = 0;
  int client = -1;
  msgpack::unpacker unpacker;
  kme::lola::SensorData sensors;
  fill_config(sensors);
  std::array<float, kJoints> target{}, stiffness{};
  std::array<std::uint8_t, kme::lola::kMaxPacket> buf{};
  const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.period_s));
  const auto start = Clock::now();
  auto next = start;

  while (!g_stop && (o.packets <= 0 || packets < static_cast<std::uint64_t>(o.packets))) {
    if (client < 0) {
      client = ::accept4(server, nullptr, nullptr, SOCK_CLOEXEC | SOCK_NONBLOCK);
      if (client >= 0) unpacker = msgpack::unpacker();
    }
    const double t = std::chrono::duration<double>(Clock::now() - start).count();
    // the world moves one period with what was commanded, then the robot reports
    body->step(o.period_s);
    body->sense(sensors);
    sensors.stiffness = stiffness;
    for (std::size_t k = 0; k < kJoints; ++k) {
      sensors.temperature[k] = 30.0f + 10.0f * stiffness[k];
      sensors.current[k] = stiffness[k] * std::min(1.0f, 4.0f * std::fabs(target[k] - sensors.position[k]));
      sensors.status[k] = 0;
    }
    sensors.battery = {0.95f, 0.0f, -1.1f, 30.0f};
    sensors.sonar = {2.55f, 2.55f};
    sensors.touch.fill(0.0f);
    for (const auto& p : o.presses)
      if (t >= p.at && t < p.at + p.seconds) sensors.touch[static_cast<std::size_t>(p.touch)] = 1.0f;
    bool waiting = false;
    Clock::time_point sent_at{};
    if (client >= 0) {
      const std::size_t n = kme::lola::encode(sensors, buf);
      const ssize_t w = ::send(client, buf.data(), n, MSG_NOSIGNAL | MSG_DONTWAIT);
      sent_at = Clock::now();
      if (w != static_cast<ssize_t>(n)) {
        ::close(client);  // gone (or so slow its buffer is full): wait for the next one
        client = -1;
      } else {
        ++packets;
        waiting = true;
        if (log) {
          std::fprintf(log, "sensor %llu %.6f", static_cast<unsigned long long>(packets), t);
          for (float v : sensors.position) std::fprintf(log, " %.6g", v);
          std::fprintf(log, "\n");
        }
      }
    }
    // until the next tick: the answers, each timed from the packet it answers
    next += period;
    for (;;) {
      const auto now = Clock::now();
      if (now >= next) break;
      if (client < 0) {
        timespec ts{0, static_cast<long>(std::chrono::duration_cast<std::chrono::nanoseconds>(next - now).count())};
        nanosleep(&ts, nullptr);
        break;
      }
      pollfd p{client, POLLIN, 0};
      const auto wait = std::chrono::duration_cast<std::chrono::nanoseconds>(next - now).count();
      timespec ts{static_cast<time_t>(wait / 1000000000), static_cast<long>(wait % 1000000000)};
      if (::ppoll(&p, 1, &ts, nullptr) <= 0) continue;
      unpacker.reserve_buffer(4096);
      const ssize_t n = ::recv(client, unpacker.buffer(), unpacker.buffer_capacity(), MSG_DONTWAIT);
      const auto got = Clock::now();
      if (n == 0 || (n < 0 && errno != EAGAIN && errno != EINTR)) {
        ::close(client);
        client = -1;
        continue;
      }
      if (n < 0) continue;
      unpacker.buffer_consumed(static_cast<std::size_t>(n));
      msgpack::object_handle oh;
      while (unpacker.next(oh)) {
        std::array<float, kJoints> pos{}, st{};
        if (!read_actuators(oh.get(), pos, st)) continue;
        target = pos;
        stiffness = st;
        body->command(target, stiffness);
        if (waiting) {
          const double us = std::chrono::duration<double, std::micro>(got - sent_at).count();
          latency_us.push_back(us);
          ++answered;
          waiting = false;
          if (log) {
            std::fprintf(log, "answer %llu %.1f", static_cast<unsigned long long>(packets), us);
            for (float v : pos) std::fprintf(log, " %.6g", v);
            for (float v : st) std::fprintf(log, " %.6g", v);
            std::fprintf(log, "\n");
          }
        } else {
          ++extra;
        }
      }
    }
    if (waiting) {
      ++missed;
      latency_us.push_back(-1);
    }
    // a late tick is one late tick: the clock restarts from now, no burst of packets
    if (Clock::now() > next + period) {
      ++late_ticks;
      next = Clock::now();
    }
  }
  if (client >= 0) ::close(client);
  ::close(server);
  ::unlink(o.socket.c_str());
  if (log) std::fclose(log);
  if (!o.stats.empty()) {
    std::ofstream out(o.stats);
    for (double v : latency_us) v < 0 ? out << "-\n" : out << v << "\n";
  }
  latency_us.erase(std::remove(latency_us.begin(), latency_us.end(), -1.0), latency_us.end());
  std::sort(latency_us.begin(), latency_us.end());
  auto pct = [&](double q) {
    return latency_us.empty() ? 0.0 : latency_us[std::min(latency_us.size() - 1, static_cast<std::size_t>(q * latency_us.size()))];
  };
  std::cerr << "kme-emu: stopped: " << packets << " sensor packets, " << answered << " answered (p50 " << pct(0.5)
            << " us, p99 " << pct(0.99) << " us), " << missed << " not answered in time, " << extra << " extra answers, "
            << late_ticks << " late ticks" << std::endl;
  return 0;
}

}  // namespace kme::emu
