// dynamixel and feetech: serial servo buses behind the hardware interface. One class for both;
// the protocol (Dynamixel 1.0 / 2.0, Feetech STS / SCS) decides the bytes.
//
// configure: read the <hardware> block, open the port, PING every configured id and check its
//   model number; refuse to start naming the ids that do not answer or are another model.
// activate:  optional return delay, goal := present position (torque on then moves nothing).
// read:      one SYNC READ (2.0, STS), BULK READ (1.0, all MX) or a READ per servo (AX, SCS) of
//   load, velocity and position (every status_every cycles with voltage and temperature too);
//   a servo that stops answering for fault_after cycles, a status error (overheating, overload,
//   voltage; 2.0's alert bit with its Hardware Error Status) or a temperature above
//   max_temperature becomes a fault: the loop holds or releases per the safe state.
// write:     SYNC WRITE of every goal position each cycle; torque enable and torque limit (the
//   stiffness) only when they change.
// deactivate: hold (servos keep their last goal with torque) or release (torque off).
// Nothing in read() or write() allocates: every buffer is sized by configure.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <vector>

#include "kme/runtime/hardware_registry.hpp"
#include "kme/servo/bus.hpp"
#include "servo_config.hpp"

namespace kme::server {
namespace servo_backend {
namespace {

using kme::servo::BusResult;
using kme::servo::Protocol;
using kme::servo::ServoModel;

class ServoBackend final : public RobotHardware {
 public:
  explicit ServoBackend(Family family) : family_(family) {}

  std::string name() const override { return family_ == Family::dynamixel ? "dynamixel" : "feetech"; }
  HardwareTiming timing() const override { return {Pacing::loop, 0, true}; }
  SafeState safe_state() const override { return config_.safe; }
  const std::vector<std::string>& sensor_names() const override { return sensor_names_; }

  ReturnType on_configure(const RobotDescription& robot, const HardwareInfo* info, std::string* error) override {
    if (!read_servo_config(family_, robot, info, config_, error)) return ReturnType::error;
    const std::string who = name() + ": ";
    port_ = kme::servo::SerialPort::open(config_.device, config_.baud, error);
    if (!port_) {
      if (error) *error = who + *error;
      return ReturnType::error;
    }
    bus_ = std::make_unique<kme::servo::ServoBus>(*port_, config_.protocol);
    bus_->set_reply_slack(std::chrono::microseconds(config_.reply_slack_us));
    if (!check_servos(error)) return ReturnType::error;
    size_buffers(robot);
    return ReturnType::ok;
  }

  ReturnType on_activate(std::string* error) override {
    if (!bus_) {
      if (error) *error = name() + ": activate before configure";
      return ReturnType::error;
    }
    const std::size_t n = config_.servos.size();
    // the return delay, an EEPROM value (X series: only with torque off)
    if (config_.return_delay_us >= 0) {
      if (config_.servos.front().model->eeprom_needs_torque_off) put_all(config_.servos.front().model->torque_enable, 0);
      for (std::size_t i = 0; i < n; ++i) {
        const ServoModel& m = *config_.servos[i].model;
        std::uint8_t value = static_cast<std::uint8_t>(config_.return_delay_us / 2), err = 0;
        BusResult r = BusResult::timeout;
        for (int attempt = 0; attempt < 3 && r != BusResult::ok; ++attempt)  // a reply lost to noise
          r = bus_->write(config_.servos[i].id, m.return_delay.address, std::span<const std::uint8_t>(&value, 1), &err);
        if (r != BusResult::ok) return fail_servo(i, "could not set its return delay", error);
      }
    }
    // goal := present position, so switching torque on moves nothing
    for (std::size_t i = 0; i < n; ++i) {
      const ServoJoint& s = config_.servos[i];
      std::uint8_t raw[4] = {};
      BusResult r = BusResult::timeout;
      for (int attempt = 0; attempt < 3 && r != BusResult::ok; ++attempt)
        r = bus_->read(s.id, s.model->present_position.address,
                       std::span<std::uint8_t>(raw, s.model->present_position.size), nullptr);
      if (r != BusResult::ok) return fail_servo(i, "did not report its position", error);
      steps_[i] = s.model->decode_position(kme::servo::get_value(config_.protocol, raw, s.model->present_position.size));
      if (!plausible(*s.model, steps_[i])) {
        const std::string what = "reports an impossible position " + std::to_string(steps_[i]) + " (its range is " +
                                 std::to_string(s.model->min_step) + ".." + std::to_string(s.model->max_step) +
                                 "): a sensor or bus fault; nothing was moved";
        return fail_servo(i, what.c_str(), error);
      }
      angle_[i] = s.angle(steps_[i]);
    }
    write_goals_steps();
    std::fill(sent_stiffness_.begin(), sent_stiffness_.end(), -1.0);  // the first write() sets torque
    missed_.assign(n, 0);
    cycle_ = 0;
    return ReturnType::ok;
  }

  ReturnType on_deactivate() override {
    if (bus_ && config_.safe.kind == SafeState::Kind::release && !config_.servos.empty())
      put_all(config_.servos.front().model->torque_enable, 0);  // let go; hold: the servos keep their goal
    bus_.reset();
    port_.reset();
    return ReturnType::ok;
  }

  ReturnType on_error() override { return on_deactivate(); }

  bool check_period(double period, std::string* error) const override {
    const double need = cycle_seconds();
    if (need <= 0.9 * period) return true;
    if (error) {
      char text[400];
      std::snprintf(text, sizeof text,
                    "%s: %zu servos at %d baud need %.1f ms per cycle on the bus (goals, reads, replies), more than "
                    "90%% of the %.1f ms period; lower --rate to %.0f Hz or less, raise the baud rate, or set "
                    "<param name=\"return_delay_us\">0</param>",
                    name().c_str(), config_.servos.size(), config_.baud, need * 1e3, period * 1e3,
                    std::floor(0.9 / need));
      *error = text;
    }
    return false;
  }

  ReturnType read(double, double, HardwareState& state) override;
  ReturnType write(double, double, const HardwareCommand& command) override;

 private:
  bool check_servos(std::string* error);
  void size_buffers(const RobotDescription& robot);
  double cycle_seconds() const;
  void put_all(const kme::servo::Register& reg, std::uint32_t value);
  void write_goals_steps();
  void fault(HardwareState& state, std::size_t i, const char* what);
  // a position a servo can report: within its step range, or a turn beyond it (multi-turn)
  static bool plausible(const ServoModel& m, std::int32_t steps) {
    const double span = static_cast<double>(m.max_step) - static_cast<double>(m.min_step);
    return static_cast<double>(steps) >= m.min_step - span && static_cast<double>(steps) <= m.max_step + span;
  }
  ReturnType fail_servo(std::size_t i, const char* what, std::string* error) {
    if (error) {
      const ServoJoint& s = config_.servos[i];
      *error = name() + ": servo " + std::to_string(s.id) + " (" + s.name + ") " + what + " on " + config_.device;
    }
    return ReturnType::error;
  }

  Family family_;
  ServoConfig config_;
  std::unique_ptr<kme::servo::SerialPort> port_;
  std::unique_ptr<kme::servo::ServoBus> bus_;
  std::vector<std::string> sensor_names_;
  // per servo (id order)
  std::vector<std::uint8_t> ids_, read_errors_, block_, goal_bytes_, torque_bytes_, limit_bytes_;
  std::vector<BusResult> results_;
  std::vector<std::int32_t> steps_;
  std::vector<double> angle_, velocity_, load_, voltage_, temperature_, sent_stiffness_;
  std::vector<int> missed_, hw_error_;
  std::size_t joints_ = 0;
  std::uint64_t cycle_ = 0;
  // the servo whose fault went to the loop this cycle and the last (npos: none)
  std::size_t fault_servo_ = static_cast<std::size_t>(-1), previous_fault_servo_ = static_cast<std::size_t>(-1);
  // the registers read each cycle: [first, first + fast) and every status_every cycles [first, first + slow)
  std::uint16_t block_first_ = 0, block_fast_ = 0, block_slow_ = 0;
  bool bulk_ = false, individual_ = false;
};

bool ServoBackend::check_servos(std::string* error) {
  // every configured id must answer with the model the description names
  std::string missing, wrong;
  for (const ServoJoint& s : config_.servos) {
    std::uint16_t model = 0;
    std::uint8_t firmware = 0, err = 0;
    BusResult r = bus_->ping(s.id, &model, &firmware, &err);
    for (int retry = 0; retry < 2 && r != BusResult::ok && r != BusResult::io_error; ++retry)
      r = bus_->ping(s.id, &model, &firmware, &err);  // noise, or a servo still booting
    if (r != BusResult::ok) {
      missing += (missing.empty() ? "" : ", ") + std::to_string(s.id) + " (" + s.name + ")";
      continue;
    }
    if (model != s.model->number) {
      const ServoModel* found = kme::servo::find_model(config_.protocol, model);
      wrong += (wrong.empty() ? "" : "; ") + std::string("id ") + std::to_string(s.id) + " (" + s.name + ") is " +
               (found ? std::string(found->name) + " " : std::string()) + "model " + std::to_string(model) +
               ", the description says " + std::string(s.model->name) + " (" + std::to_string(s.model->number) + ")";
    }
  }
  if (missing.empty() && wrong.empty()) return true;
  if (error) {
    std::string m = name() + ": ";
    if (!missing.empty())
      m += "no answer from servo id(s) " + missing + " on " + config_.device + " at " + std::to_string(config_.baud) +
           " baud (" + std::string(kme::servo::to_string(config_.protocol)) +
           "); check power, wiring, baud rate and protocol, or list what answers with `kme servo scan --port " +
           config_.device + "`";
    if (!wrong.empty()) m += (missing.empty() ? "" : "; ") + wrong;
    *error = m;
  }
  return false;
}

void ServoBackend::size_buffers(const RobotDescription& robot) {
  const std::size_t n = config_.servos.size();
  joints_ = robot.size();
  const ServoModel& m = *config_.servos.front().model;
  // one contiguous block: load, velocity and position; voltage and temperature when they follow
  const std::uint16_t a = std::min({m.present_position.address, m.present_velocity.address, m.present_load.address});
  const std::uint16_t b = std::max({m.present_position.address + m.present_position.size,
                                    m.present_velocity.address + m.present_velocity.size,
                                    m.present_load.address + m.present_load.size});
  const std::uint16_t c = std::max(b, static_cast<std::uint16_t>(std::max(m.voltage.address + m.voltage.size,
                                                                          m.temperature.address + m.temperature.size)));
  block_first_ = a;
  block_fast_ = static_cast<std::uint16_t>(b - a);
  block_slow_ = static_cast<std::uint16_t>(c - a);
  if (block_slow_ <= block_fast_ + 4) block_fast_ = block_slow_;  // close enough: read all every cycle
  const bool all_mx = std::all_of(config_.servos.begin(), config_.servos.end(),
                                  [](const ServoJoint& s) { return s.model->number == 29; });
  bulk_ = config_.protocol == Protocol::dxl1 && all_mx;
  individual_ = (config_.protocol == Protocol::dxl1 && !all_mx) || config_.protocol == Protocol::feetech_scs;
  ids_.resize(n);
  for (std::size_t i = 0; i < n; ++i) ids_[i] = config_.servos[i].id;
  read_errors_.assign(n, 0);
  results_.assign(n, BusResult::ok);
  block_.assign(n * block_slow_, 0);
  goal_bytes_.assign(n * m.goal_position.size, 0);
  torque_bytes_.assign(n, 0);
  limit_bytes_.assign(n * std::max<std::size_t>(m.torque_limit.size, 1), 0);
  steps_.assign(n, 0);
  angle_.assign(n, 0.0);
  velocity_.assign(n, 0.0);
  load_.assign(n, 0.0);
  voltage_.assign(n, 0.0);
  temperature_.assign(n, 0.0);
  sent_stiffness_.assign(n, -1.0);
  missed_.assign(n, 0);
  hw_error_.assign(n, 0);
  // sensors: per servo temperature, voltage, load (or current), hardware error; the bus's counts
  sensor_names_.clear();
  const char* load_name = m.load_is_current ? "current." : "load.";
  for (const auto& s : config_.servos) {
    sensor_names_.push_back("temp." + s.name);
    sensor_names_.push_back("volt." + s.name);
    sensor_names_.push_back(load_name + s.name);
    sensor_names_.push_back("error." + s.name);
  }
  for (const char* counter : {"bus.timeouts", "bus.checksum_errors", "bus.status_errors"})
    sensor_names_.push_back(counter);
}

double ServoBackend::cycle_seconds() const {
  if (config_.servos.empty()) return 0;
  const Protocol p = config_.protocol;
  const std::size_t n = config_.servos.size();
  const ServoModel& m = *config_.servos.front().model;
  const std::size_t head = p == Protocol::dxl2 ? 4 : 2;
  std::size_t bytes = kme::servo::instruction_size(p, head + n * (1 + m.goal_position.size));
  const std::size_t reply = kme::servo::status_size(p, block_fast_);
  if (individual_)
    bytes += n * (kme::servo::instruction_size(p, p == Protocol::dxl2 ? 4 : 2) + reply);
  else
    bytes += kme::servo::instruction_size(p, head + n * (bulk_ ? 3 : 1)) + n * reply;
  const double delay_us = config_.return_delay_us >= 0 ? config_.return_delay_us : 2.0 * m.default_return_delay;
  return static_cast<double>(bytes) * 10.0 / config_.baud + static_cast<double>(n) * delay_us * 1e-6;
}

void ServoBackend::put_all(const kme::servo::Register& reg, std::uint32_t value) {
  for (std::size_t i = 0; i < ids_.size(); ++i) kme::servo::put_value(config_.protocol, &torque_bytes_[i], 1, value);
  if (reg.size == 1) bus_->sync_write(reg.address, 1, ids_, torque_bytes_);
}

void ServoBackend::write_goals_steps() {
  const ServoModel& m = *config_.servos.front().model;
  const std::size_t size = m.goal_position.size;
  for (std::size_t i = 0; i < ids_.size(); ++i)
    kme::servo::put_value(config_.protocol, &goal_bytes_[i * size], size,
                          config_.servos[i].model->encode_position(steps_[i]));
  bus_->sync_write(m.goal_position.address, static_cast<std::uint16_t>(size), ids_, goal_bytes_);
}

// one fault a cycle goes to the loop, the first, except that another servo's takes the place of a
// fault repeated from the cycle before: a servo that stays lost does not hide a new fault forever
// (every one is counted by the bus and the sensors)
void ServoBackend::fault(HardwareState& state, std::size_t i, const char* what) {
  if (state.fault.active) {
    const bool repeated = fault_servo_ == previous_fault_servo_;
    if (!repeated || i == fault_servo_ || fault_servo_ == static_cast<std::size_t>(-1)) return;
  }
  fault_servo_ = i;
  char text[HardwareFault::kMax + 1];
  const ServoJoint& s = config_.servos[i];
  std::snprintf(text, sizeof text, "%s: servo %u (%s) %s", family_ == Family::dynamixel ? "dynamixel" : "feetech",
                static_cast<unsigned>(s.id), s.name.c_str(), what);
  state.fault.set(text);
}

ReturnType ServoBackend::read(double, double, HardwareState& state) {
  const std::size_t n = ids_.size();
  if (!bus_ || state.position.size() != joints_ || state.sensors.size() != sensor_names_.size()) return ReturnType::error;
  const Protocol p = config_.protocol;
  const bool slow = cycle_ % static_cast<std::uint64_t>(config_.status_every) == 0;
  ++cycle_;
  previous_fault_servo_ = fault_servo_;
  fault_servo_ = static_cast<std::size_t>(-1);
  const std::uint16_t length = slow ? block_slow_ : block_fast_;
  // one transaction for all, or one per servo
  if (individual_) {
    for (std::size_t i = 0; i < n; ++i)
      results_[i] = bus_->read(ids_[i], block_first_, std::span<std::uint8_t>(&block_[i * length], length), &read_errors_[i]);
  } else {
    bus_->sync_read(block_first_, length, ids_, std::span<std::uint8_t>(block_.data(), n * length), results_,
                    read_errors_, bulk_);
  }
  for (std::size_t i = 0; i < n; ++i) {
    const ServoJoint& s = config_.servos[i];
    const ServoModel& m = *s.model;
    if (results_[i] == BusResult::io_error) {
      state.fault.set("serial port failed (unplugged?)");
      return ReturnType::error;
    }
    if (results_[i] != BusResult::ok) {
      // a lost servo: its last position stays; after fault_after cycles in a row it is a fault
      if (++missed_[i] >= config_.fault_after) {
        char what[64];
        std::snprintf(what, sizeof what, "stopped answering (%s, %d cycles)",
                      results_[i] == BusResult::bad_checksum ? "bad checksums" : "no reply", missed_[i]);
        fault(state, i, what);
      }
      continue;
    }
    missed_[i] = 0;
    const std::uint8_t* b = &block_[i * length];
    auto reg = [&](const kme::servo::Register& r) {
      return kme::servo::get_value(p, b + (r.address - block_first_), r.size);
    };
    const std::int32_t now = m.decode_position(reg(m.present_position));
    if (!plausible(m, now)) {
      char what[112];
      std::snprintf(what, sizeof what, "reports an impossible position %ld (its range is %ld..%ld): a sensor or bus fault",
                    static_cast<long>(now), static_cast<long>(m.min_step), static_cast<long>(m.max_step));
      fault(state, i, what);
      continue;  // its last position stays
    }
    steps_[i] = now;
    angle_[i] = s.angle(steps_[i]);
    const int vbit = m.position_encoding == kme::servo::Encoding::twos_complement ? -1 : m.sign_bit;
    velocity_[i] = s.sign * m.decode_signed(reg(m.present_velocity), m.present_velocity.size, vbit) * m.velocity_unit /
                   s.ratio;
    load_[i] = m.decode_signed(reg(m.present_load), m.present_load.size, m.load_sign_bit) * m.load_unit;
    // a status error: what the servo says about itself
    const std::uint8_t err = read_errors_[i];
    if (err) {
      char what[120] = "reports ";
      if (p == Protocol::dxl2 && (err & kme::servo::error2::alert) && m.hardware_error.present()) {
        std::uint8_t hw = 0;
        if (bus_->read(s.id, m.hardware_error.address, std::span<std::uint8_t>(&hw, 1), nullptr) == BusResult::ok)
          hw_error_[i] = hw;
        static const char* bits[] = {"input voltage", "bit 1", "overheating", "motor encoder", "electrical shock",
                                     "overload", "bit 6", "bit 7"};
        std::size_t used = std::strlen(what);
        for (int k = 0; k < 8; ++k)
          if (hw_error_[i] & (1 << k))
            used += static_cast<std::size_t>(std::snprintf(what + used, sizeof what - used, "%s%s",
                                                           used > 8 ? ", " : "", bits[k]));
        if (used == 8) std::snprintf(what + used, sizeof what - used, "a hardware error");
        std::snprintf(what + std::strlen(what), sizeof what - std::strlen(what), " (torque is off until a reboot)");
      } else {
        hw_error_[i] = err;
        kme::servo::describe_error(p, err, std::span<char>(what + 8, sizeof what - 8));
      }
      fault(state, i, what);
    }
    if (length == block_slow_) {
      voltage_[i] = reg(m.voltage) * m.voltage_unit;
      temperature_[i] = reg(m.temperature);
      if (temperature_[i] > config_.max_temperature) {
        char what[64];
        std::snprintf(what, sizeof what, "is too hot (%.0f C, max_temperature %.0f C)", temperature_[i],
                      config_.max_temperature);
        fault(state, i, what);
      }
    }
  }
  // measured angles per joint; a follower sits where its dominant joint is
  for (std::size_t i = 0; i < n; ++i) {
    state.position[static_cast<std::size_t>(config_.servos[i].joint)] = angle_[i];
    state.velocity[static_cast<std::size_t>(config_.servos[i].joint)] = velocity_[i];
  }
  for (const auto& f : config_.followers) {
    state.position[static_cast<std::size_t>(f.joint)] = f.sign * state.position[static_cast<std::size_t>(f.dominant)];
    state.velocity[static_cast<std::size_t>(f.joint)] = f.sign * state.velocity[static_cast<std::size_t>(f.dominant)];
  }
  double* out = state.sensors.data();
  for (std::size_t i = 0; i < n; ++i) {
    *out++ = temperature_[i];
    *out++ = voltage_[i];
    *out++ = load_[i];
    *out++ = hw_error_[i];
  }
  const auto& st = bus_->stats();
  *out++ = static_cast<double>(st.timeouts);
  *out++ = static_cast<double>(st.checksum_errors);
  *out++ = static_cast<double>(st.status_errors);
  return ReturnType::ok;
}

ReturnType ServoBackend::write(double, double, const HardwareCommand& command) {
  const std::size_t n = ids_.size();
  if (!bus_ || command.position.size() != joints_) return ReturnType::error;
  const Protocol p = config_.protocol;
  const ServoModel& m = *config_.servos.front().model;
  // stiffness: torque limit and torque enable, only when they change
  bool limits = false, torque = false;
  for (std::size_t i = 0; i < n; ++i) {
    const double s = std::clamp(command.stiffness[static_cast<std::size_t>(config_.servos[i].joint)], 0.0, 1.0);
    const double was = sent_stiffness_[i];
    if (std::fabs(s - was) < 1e-3) continue;
    if ((s > 0) != (was > 0) || was < 0) torque = true;
    if (m.torque_limit.present()) limits = true;
    sent_stiffness_[i] = s;
  }
  if (limits) {
    const double full = m.torque_limit.address == 100 ? 885 : (m.protocol == Protocol::feetech_sts ? 1000 : 1023);
    const std::size_t size = m.torque_limit.size;
    for (std::size_t i = 0; i < n; ++i)
      kme::servo::put_value(p, &limit_bytes_[i * size], size, static_cast<std::uint32_t>(std::lround(sent_stiffness_[i] * full)));
    if (bus_->sync_write(m.torque_limit.address, static_cast<std::uint16_t>(size), ids_,
                         std::span<const std::uint8_t>(limit_bytes_.data(), n * size)) == BusResult::io_error)
      return ReturnType::error;
  }
  if (torque) {
    for (std::size_t i = 0; i < n; ++i) torque_bytes_[i] = sent_stiffness_[i] > 0 ? 1 : 0;
    if (bus_->sync_write(m.torque_enable.address, 1, ids_, torque_bytes_) == BusResult::io_error) return ReturnType::error;
  }
  // every goal, every cycle
  for (std::size_t i = 0; i < n; ++i) {
    const double a = command.position[static_cast<std::size_t>(config_.servos[i].joint)];
    if (std::isfinite(a)) steps_[i] = config_.servos[i].steps(a);
  }
  const std::size_t size = m.goal_position.size;
  for (std::size_t i = 0; i < n; ++i)
    kme::servo::put_value(p, &goal_bytes_[i * size], size, config_.servos[i].model->encode_position(steps_[i]));
  if (bus_->sync_write(m.goal_position.address, static_cast<std::uint16_t>(size), ids_, goal_bytes_) ==
      BusResult::io_error)
    return ReturnType::error;
  return ReturnType::ok;
}

}  // namespace
}  // namespace servo_backend

void register_dynamixel_backend(HardwareRegistry& registry) {
  registry.add({"dynamixel", "ROBOTIS Dynamixel servos on a serial bus, Protocol 1.0 (AX, MX) and 2.0 (X series)", [] {
                  return std::unique_ptr<RobotHardware>(
                      std::make_unique<servo_backend::ServoBackend>(servo_backend::Family::dynamixel));
                }});
}

void register_feetech_backend(HardwareRegistry& registry) {
  registry.add({"feetech", "Feetech STS (STS3215: SO-100/SO-101 arms) and SCS servos on a serial bus", [] {
                  return std::unique_ptr<RobotHardware>(
                      std::make_unique<servo_backend::ServoBackend>(servo_backend::Family::feetech));
                }});
}

}  // namespace kme::server
