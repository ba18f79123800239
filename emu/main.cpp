// kme-emu: emulated robot hardware for tests, benchmarks and demos.
//   kme-emu servo --protocol 1|2|feetech --robot R [--link PATH] ...   a servo bus on a pty
//   kme-emu lola [--socket PATH] [--physics mujoco|kinematic] ...      the Nao V6's LoLA socket
#include <cmath>
#include <cstdlib>
#include <iostream>

#include <CLI/CLI.hpp>

#include "emu.hpp"
#include "kme/lola/lola.hpp"
#include "kme/robot.hpp"
#include "kme/servo/models.hpp"
#include "servo_bus.hpp"

namespace {

// the servos of a robot's <hardware> block, each at its joint's rest pose
// (`at`: JOINT=RAD, joints found at another angle, e.g. beyond their limits)
bool servos_of_robot(const std::string& name, const std::string& backend, const std::vector<std::string>& at,
                     kme::servo::Protocol* protocol, int* baud, std::vector<kme::emu::ServoBusEmulator::Spec>& out,
                     std::string* error) {
  auto loaded = kme::find_robot(name);
  if (!loaded.robot) {
    *error = "cannot load robot '" + name + "': " + loaded.diagnostics.first_error();
    return false;
  }
  const kme::RobotDescription& r = *loaded.robot;
  const kme::HardwareInfo* h = r.hardware_for(backend);
  if (!h) {
    *error = "robot '" + r.name + "' has no <hardware backend=\"" + backend + "\"> block";
    return false;
  }
  if (!h->protocol.empty()) {
    kme::servo::Protocol p;
    if (!kme::servo::parse_protocol(h->protocol, &p)) {
      *error = h->where() + "unknown protocol " + h->protocol;
      return false;
    }
    const bool feetech = p == kme::servo::Protocol::feetech_sts || p == kme::servo::Protocol::feetech_scs;
    if (backend == "feetech" && feetech) *protocol = p;
    if (p != *protocol) {
      *error = "robot '" + r.name + "' speaks " + std::string(kme::servo::to_string(p)) + ", not " +
               std::string(kme::servo::to_string(*protocol));
      return false;
    }
  }
  if (h->baud > 0 && *baud <= 0) *baud = h->baud;
  std::vector<double> angle(r.size());
  for (std::size_t j = 0; j < r.size(); ++j) angle[j] = r.joints[j].clamp(r.joints[j].rest);
  for (const auto& a : at) {
    const auto eq = a.find('=');
    const int joint = eq == std::string::npos ? -1 : r.index_of(a.substr(0, eq));
    char* end = nullptr;
    const double rad = eq == std::string::npos ? 0.0 : std::strtod(a.c_str() + eq + 1, &end);
    if (joint < 0 || end == a.c_str() + eq + 1 || *end != '\0' || !std::isfinite(rad)) {
      *error = "--at " + a + ": expected JOINT=RAD with a joint of robot '" + r.name + "'";
      return false;
    }
    angle[static_cast<std::size_t>(joint)] = rad;
  }
  for (const auto& j : h->joints) {
    const std::string model_name = j.model.empty() ? h->model : j.model;
    const kme::servo::ServoModel* m = kme::servo::find_model(model_name);
    if (!m || j.id < 0) {
      *error = h->where() + "joint '" + j.name + "': no id or unknown model '" + model_name + "'";
      return false;
    }
    const double tpr = (j.ticks_per_radian > 0 ? j.ticks_per_radian : m->ticks_per_radian()) * j.ratio;
    const double start = angle[static_cast<std::size_t>(j.joint)];
    out.push_back({j.id, m, m->centre + j.sign * tpr * (start - j.offset)});
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"kme-emu: emulated robot hardware speaking the real wire protocols (for tests and demos)"};
  app.require_subcommand(1);

  kme::emu::ServoOptions so;
  std::string protocol = "2", robot;
  std::vector<std::string> servos, faults;
  int delay_us = -1, baud = 0;
  std::string wire = "on";
  auto* servo = app.add_subcommand("servo", "a bus of Dynamixel or Feetech servos on a pseudo-terminal");
  servo->add_option("--protocol", protocol, "1 (Dynamixel 1.0), 2 (Dynamixel 2.0) or feetech (STS/SCS)")
      ->check(CLI::IsMember({"1", "2", "feetech"}))
      ->capture_default_str();
  servo->add_option("--robot", robot, "the servos of this robot's <hardware> block (a bundled name or a file)");
  servo->add_option("--servo", servos, "one more servo, ID:MODEL[:STEPS] (e.g. 7:XM430-W350)");
  servo->add_option("--baud", baud, "the servos' baud rate (default: the robot's, else 1000000)");
  servo->add_option("--link", so.link, "make PATH a symlink to the pseudo-terminal (removed on exit)");
  servo->add_option("--delay-us", delay_us, "return delay of every servo in microseconds (default: the model's)");
  servo->add_option("--fault", faults, "ID:KIND[=RATE][@SECONDS], KIND missing|drop|corrupt|overheat");
  servo->add_option("--wire-time", wire, "hand replies over at the wire's pace for the baud rate (on) or at once (off)")
      ->check(CLI::IsMember({"on", "off"}))
      ->capture_default_str();
  std::vector<std::string> registers;
  servo->add_option("--register", registers, "ID:ADDRESS=HEXBYTES: bytes a servo's control table keeps (tests)");
  servo->add_flag("--echo", so.echo,
                  "echo every byte the host sends back to it, as a half-duplex adapter without echo cancellation "
                  "does");
  servo->add_option("--log", so.log, "write every packet (rx/tx, hex) to FILE");
  servo->add_option("--state", so.state, "keep FILE up to date with each servo's torque, goal and position");
  std::vector<std::string> at;
  servo->add_option("--at", at, "JOINT=RAD: with --robot, that joint's servo starts at RAD instead of the rest pose");

  kme::emu::LolaOptions lo;
  auto* lola = app.add_subcommand("lola", "the Nao V6's LoLA socket: a sensor packet every 12 ms, one answer each");
  lola->add_option("--socket", lo.socket, "Unix socket path")->capture_default_str();
  lola->add_option("--robot", lo.robot, "robot description for the joints' limits and rest pose")->capture_default_str();
  lola->add_option("--physics", lo.physics, "mujoco (the simulated Nao), kinematic (joints follow their targets), auto")
      ->check(CLI::IsMember({"mujoco", "kinematic", "auto"}))
      ->capture_default_str();
  lola->add_option("--stats", lo.stats, "on exit, write per sensor packet its answer's latency in microseconds, or - when none came in time");
  lola->add_option("--log", lo.log, "write each actuator packet's positions and stiffnesses to FILE");
  lola->add_option("--packets", lo.packets, "stop after this many sensor packets");
  std::vector<std::string> presses;
  lola->add_option("--press", presses, "TOUCH@SECONDS[:DURATION]: press a touch sensor (chest, or a LoLA name such as HeadFront)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }

  if (lola->parsed()) {
    for (const auto& p : presses) {
      kme::emu::LolaOptions::Press press;
      const auto at = p.find('@');
      std::string name = p.substr(0, at);
      if (name == "chest") name = "ChestBoard";
      press.touch = -1;
      for (std::size_t i = 0; i < kme::lola::kTouchNames.size(); ++i)
        if (kme::lola::kTouchNames[i] == name) press.touch = static_cast<int>(i);
      if (press.touch < 0 || at == std::string::npos) {
        std::cerr << "kme-emu: --press " << p << ": expected TOUCH@SECONDS[:DURATION] (chest, HeadFront, ...)\n";
        return 2;
      }
      const std::string when = p.substr(at + 1);
      const auto colon = when.find(':');
      press.at = std::atof(when.substr(0, colon).c_str());
      if (colon != std::string::npos) press.seconds = std::atof(when.substr(colon + 1).c_str());
      lo.presses.push_back(press);
    }
    return kme::emu::run_lola(lo);
  }

  // servo bus
  so.protocol = protocol == "1" ? kme::servo::Protocol::dxl1
                : protocol == "2" ? kme::servo::Protocol::dxl2
                                  : kme::servo::Protocol::feetech_sts;
  so.wire_time = wire == "on";
  std::vector<kme::emu::ServoBusEmulator::Spec> specs;
  std::string error;
  if (!robot.empty() &&
      !servos_of_robot(robot, protocol == "feetech" ? "feetech" : "dynamixel", at, &so.protocol, &baud, specs, &error)) {
    std::cerr << "kme-emu: " << error << "\n";
    return 1;
  }
  for (const auto& s : servos) {
    const auto a = s.find(':');
    const auto b = s.find(':', a == std::string::npos ? a : a + 1);
    const kme::servo::ServoModel* m =
        a == std::string::npos ? nullptr : kme::servo::find_model(s.substr(a + 1, b == std::string::npos ? b : b - a - 1));
    if (!m) {
      std::cerr << "kme-emu: --servo " << s << ": expected ID:MODEL[:STEPS] with a known model\n";
      return 2;
    }
    const int id = std::atoi(s.substr(0, a).c_str());
    const double steps = b == std::string::npos ? m->centre : std::atof(s.substr(b + 1).c_str());
    specs.push_back({id, m, steps});
    const bool feetech = m->protocol == kme::servo::Protocol::feetech_sts || m->protocol == kme::servo::Protocol::feetech_scs;
    if (feetech && protocol == "feetech") so.protocol = m->protocol;  // STS or SCS, as the model says
    if (m->protocol != so.protocol) {
      std::cerr << "kme-emu: --servo " << s << ": a " << m->name << " speaks " << kme::servo::to_string(m->protocol)
                << ", not " << kme::servo::to_string(so.protocol) << " (--protocol)\n";
      return 2;
    }
  }
  if (specs.empty()) {
    std::cerr << "kme-emu: no servos: give --robot R (with a <hardware> block) or --servo ID:MODEL\n";
    return 2;
  }
  so.baud = baud > 0 ? baud : 1000000;
  kme::emu::ServoBusEmulator bus(so.protocol, specs, so.baud);
  if (delay_us >= 0) bus.set_return_delay_us(delay_us);
  for (const auto& r : registers)
    if (!bus.add_register(r, &error)) {
      std::cerr << "kme-emu: " << error << "\n";
      return 2;
    }
  for (const auto& f : faults) {
    kme::emu::ServoFault fault;
    if (!kme::emu::parse_fault(f, &fault, &error)) {
      std::cerr << "kme-emu: " << error << "\n";
      return 2;
    }
    bus.add_fault(fault);
  }
  return kme::emu::run_servo_bus(so, bus);
}
