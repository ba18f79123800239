// kme servo: servo bus tools for Dynamixel and Feetech robots (what Dynamixel Wizard's scan and
// ID / baud-rate changes do), straight on the serial port, with no kme-server running:
//   kme servo scan --port DEV [--protocol 1|2|feetech|all] [--baud B]...
//   kme servo set-id --port DEV --protocol P [--baud B] ID NEW_ID
//   kme servo set-baud --port DEV --protocol P [--baud B] ID NEW_BAUD
//   kme servo torque on|off --port DEV --protocol P [--baud B] [ID...]
#include "commands_servo.hpp"

#include <chrono>
#include <cmath>
#include <iostream>
#include <sstream>
#include <thread>

#include "kme/servo/bus.hpp"
#include "kme/servo/models.hpp"

namespace kme::cli {

namespace {

using kme::servo::BusResult;
using kme::servo::Protocol;
using kme::servo::ServoModel;

struct BusOptions {
  std::string port, protocol = "2";
  std::vector<int> bauds;
  int timeout_ms = 20;
};

void add_bus_options(CLI::App* c, BusOptions& o, bool any_protocol) {
  c->add_option("--port", o.port, "serial port of the servo bus (e.g. /dev/ttyUSB0)")->required();
  c->add_option("--protocol", o.protocol,
                any_protocol ? "1 (Dynamixel 1.0), 2 (Dynamixel 2.0), feetech (STS), scs, or all"
                             : "1 (Dynamixel 1.0), 2 (Dynamixel 2.0), feetech (STS) or scs")
      ->capture_default_str();
  c->add_option("--timeout-ms", o.timeout_ms, "how long to wait for each servo's answer")
      ->check(CLI::Range(1, 5000))
      ->capture_default_str();
}

Protocol protocol_of(const std::string& text) {
  Protocol p;
  if (text == "feetech") return Protocol::feetech_sts;
  if (!kme::servo::parse_protocol(text, &p)) fail("--protocol " + text + ": use 1, 2, feetech or scs", exit_usage);
  return p;
}

struct Bus {
  std::unique_ptr<kme::servo::SerialPort> port;
  std::unique_ptr<kme::servo::ServoBus> bus;
};

Bus open_bus(const BusOptions& o, Protocol p, int baud) {
  std::string error;
  Bus b;
  b.port = kme::servo::SerialPort::open(o.port, baud, &error);
  if (!b.port) fail(error);
  b.bus = std::make_unique<kme::servo::ServoBus>(*b.port, p);
  b.bus->set_reply_slack(std::chrono::milliseconds(o.timeout_ms));
  return b;
}

// a servo that answers PING, with its model
struct Found {
  Protocol protocol;
  int baud = 0, id = 0;
  std::uint16_t model = 0;
  std::uint8_t firmware = 0;
  const ServoModel* info = nullptr;
  std::int32_t position = 0;
  bool have_position = false;
};

std::vector<Found> scan_bus(Bus& b, Protocol p, int baud, int first, int last) {
  std::vector<Found> out;
  auto add = [&](int id, std::uint16_t model, std::uint8_t fw) {
    Found f{p, baud, id, model, fw, kme::servo::find_model(p, model)};
    // Protocol 2.0 answers a broadcast ping with models; 1.0 and Feetech keep them in the table
    if (p != Protocol::dxl2 && !f.info) f.info = nullptr;
    if (f.info) {
      std::uint8_t raw[4] = {};
      const auto& reg = f.info->present_position;
      if (b.bus->read(static_cast<std::uint8_t>(id), reg.address, std::span<std::uint8_t>(raw, reg.size), nullptr) ==
          BusResult::ok) {
        f.position = f.info->decode_position(kme::servo::get_value(p, raw, reg.size));
        f.have_position = true;
      }
    }
    out.push_back(f);
  };
  if (p == Protocol::dxl2 && first == 0 && last >= 252) {
    // one broadcast PING: every servo answers in id order
    std::vector<std::array<std::uint32_t, 3>> answers;
    b.bus->ping_all([&](std::uint8_t id, std::uint16_t model, std::uint8_t fw) { answers.push_back({id, model, fw}); },
                    std::chrono::milliseconds(300));
    for (const auto& a : answers) add(static_cast<int>(a[0]), static_cast<std::uint16_t>(a[1]), static_cast<std::uint8_t>(a[2]));
    return out;
  }
  for (int id = first; id <= last; ++id) {
    std::uint16_t model = 0;
    std::uint8_t fw = 0, err = 0;
    if (b.bus->ping(static_cast<std::uint8_t>(id), &model, &fw, &err) == BusResult::ok) add(id, model, fw);
  }
  return out;
}

int run_scan(const BusOptions& o, const std::string& ids, bool json) {
  int first = 0, last = 252;
  if (!ids.empty()) {
    const auto dash = ids.find('-');
    try {
      first = std::stoi(ids.substr(0, dash));
      last = dash == std::string::npos ? first : std::stoi(ids.substr(dash + 1));
    } catch (const std::exception&) {
      fail("--ids " + ids + ": use N or FIRST-LAST (0..252)", exit_usage);
    }
    if (first < 0 || last > 252 || first > last) fail("--ids " + ids + ": use N or FIRST-LAST (0..252)", exit_usage);
  }
  std::vector<Protocol> protocols;
  if (o.protocol == "all")
    protocols = {Protocol::dxl2, Protocol::dxl1, Protocol::feetech_sts};
  else
    protocols = {protocol_of(o.protocol)};
  const std::vector<int> bauds = o.bauds.empty() ? std::vector<int>{1000000, 57600} : o.bauds;
  std::vector<Found> all;
  std::uint64_t echoes = 0, sent = 0;
  for (Protocol p : protocols)
    for (int baud : bauds) {
      Bus b = open_bus(o, p, baud);
      const auto found = scan_bus(b, p, baud, first, last);
      echoes += b.bus->stats().echoes;
      sent += b.bus->stats().packets_sent;
      // Dynamixel 1.0 and Feetech frame alike: a servo answers both pings; its model number (at 0
      // for Dynamixel, 3 for Feetech) says which it is
      for (const auto& f : found) {
        if (protocols.size() > 1 && !f.info && p != Protocol::dxl2) continue;
        bool seen = false;
        for (const auto& g : all) seen = seen || (g.id == f.id && g.baud == f.baud && g.model == f.model);
        if (!seen) all.push_back(f);
      }
    }
  if (json) {
    nlohmann::ordered_json out = nlohmann::ordered_json::array();
    for (const auto& f : all)
      out.push_back({{"protocol", std::string(kme::servo::to_string(f.protocol))},
                     {"baud", f.baud},
                     {"id", f.id},
                     {"model_number", f.model},
                     {"model", f.info ? std::string(f.info->name) : std::string()},
                     {"firmware", f.firmware},
                     {"position", f.have_position ? nlohmann::ordered_json(f.position) : nlohmann::ordered_json()}});
    std::cout << out.dump(2) << "\n";
    return exit_ok;
  }
  if (all.empty()) {
    std::ostringstream what;
    for (std::size_t i = 0; i < bauds.size(); ++i) what << (i ? ", " : "") << bauds[i];
    std::cerr << "kme: no servo answered on " << o.port << " (" << (o.protocol == "all" ? "any protocol" : o.protocol)
              << " at " << what.str() << " baud)";
    if (echoes > 0)
      // the adapter hands back what it sends: the port and the adapter work, the servos are silent
      std::cerr << "; the adapter echoed " << echoes << " of the " << sent
                << " packets sent (a half-duplex adapter without echo cancellation; KME skips the echo), so the port "
                   "and the adapter work: check the servos' power, the cable from the adapter to the servos, the "
                   "baud rate and --protocol\n";
    else
      std::cerr << "; check power and wiring, or try other --baud and --protocol\n";
    return exit_failure;
  }
  if (echoes > 0 && !json)
    std::cerr << "note: the adapter echoes what it sends (" << echoes
              << " packets came back as sent); KME skips the echo\n";
  std::cout << pad("PROTOCOL", 15) << pad_left("BAUD", 8) << pad_left("ID", 5) << "  " << pad("MODEL", 12)
            << pad_left("FIRMWARE", 9) << pad_left("POSITION", 10) << pad_left("DEGREES", 9) << "\n";
  for (const auto& f : all) {
    std::string model = f.info ? std::string(f.info->name) : "model " + std::to_string(f.model);
    std::string pos = f.have_position ? std::to_string(f.position) : "?";
    std::string deg = "?";
    if (f.have_position && f.info) {
      std::ostringstream d;
      d.setf(std::ios::fixed);
      d.precision(1);
      d << (static_cast<double>(f.position) - static_cast<double>(f.info->centre)) / f.info->ticks_per_radian() * 180.0 / M_PI;
      deg = d.str();
    }
    std::cout << pad(std::string(kme::servo::to_string(f.protocol)), 15) << pad_left(std::to_string(f.baud), 8)
              << pad_left(std::to_string(f.id), 5) << "  " << pad(model, 12) << pad_left(std::to_string(f.firmware), 9)
              << pad_left(pos, 10) << pad_left(deg, 9) << "\n";
  }
  return exit_ok;
}

// the one servo `id` answering, with its model (fails otherwise)
Found find_servo(Bus& b, Protocol p, int baud, int id, const std::string& port) {
  std::uint16_t model = 0;
  std::uint8_t fw = 0, err = 0;
  if (b.bus->ping(static_cast<std::uint8_t>(id), &model, &fw, &err) != BusResult::ok)
    fail("no servo " + std::to_string(id) + " answers on " + port + " at " + std::to_string(baud) + " baud (" +
         std::string(kme::servo::to_string(p)) + "); `kme servo scan --port " + port + "` lists what answers");
  const ServoModel* m = kme::servo::find_model(p, model);
  if (!m) fail("servo " + std::to_string(id) + " is model " + std::to_string(model) + ", which KME does not know");
  return {p, baud, id, model, fw, m};
}

// reply_may_be_lost: a new id answers as itself, a new baud rate at its new speed; the caller
// checks with a PING instead
void write_register(Bus& b, const Found& s, const kme::servo::Register& reg, std::uint32_t value, const char* what,
                    bool reply_may_be_lost = false) {
  std::uint8_t bytes[4];
  kme::servo::put_value(s.protocol, bytes, reg.size, value);
  std::uint8_t err = 0;
  const BusResult r = b.bus->write(static_cast<std::uint8_t>(s.id), reg.address, std::span<const std::uint8_t>(bytes, reg.size), &err);
  if (r == BusResult::timeout && reply_may_be_lost) return;  // checked by a PING afterwards
  if (r != BusResult::ok) fail(std::string("servo ") + std::to_string(s.id) + ": writing its " + what + " failed (" + std::string(kme::servo::to_string(r)) + ")");
  if (err) {
    char text[80];
    kme::servo::describe_error(s.protocol, err, text);
    fail(std::string("servo ") + std::to_string(s.id) + " refused its new " + what + " (" + text + ")");
  }
}

// EEPROM writes: X series want torque off; Feetech STS a cleared Lock
void unlock_eeprom(Bus& b, const Found& s) {
  if (s.info->eeprom_needs_torque_off) write_register(b, s, s.info->torque_enable, 0, "torque enable");
  if (s.info->lock.present() && s.protocol != Protocol::dxl1) write_register(b, s, s.info->lock, 0, "lock");
}

int run_set_id(const BusOptions& o, int id, int new_id) {
  const Protocol p = protocol_of(o.protocol);
  const int baud = o.bauds.empty() ? 1000000 : o.bauds.front();
  Bus b = open_bus(o, p, baud);
  Found s = find_servo(b, p, baud, id, o.port);
  if (id == new_id) return exit_ok;
  std::uint16_t model = 0;
  std::uint8_t fw = 0, err = 0;
  if (b.bus->ping(static_cast<std::uint8_t>(new_id), &model, &fw, &err) == BusResult::ok)
    fail("id " + std::to_string(new_id) + " is taken by another servo on " + o.port + "; choose a free one");
  unlock_eeprom(b, s);
  write_register(b, s, s.info->id, static_cast<std::uint32_t>(new_id), "id", true);
  s.id = new_id;
  if (s.info->lock.present() && p != Protocol::dxl1) write_register(b, s, s.info->lock, 1, "lock");
  if (b.bus->ping(static_cast<std::uint8_t>(new_id), &model, &fw, &err) != BusResult::ok)
    fail("servo " + std::to_string(id) + " took id " + std::to_string(new_id) + " but does not answer to it");
  std::cout << "servo " << id << " (" << s.info->name << ") is now id " << new_id << "\n";
  return exit_ok;
}

int run_set_baud(const BusOptions& o, int id, int new_baud) {
  const Protocol p = protocol_of(o.protocol);
  const int baud = o.bauds.empty() ? 1000000 : o.bauds.front();
  Found s;
  {
    Bus b = open_bus(o, p, baud);
    s = find_servo(b, p, baud, id, o.port);
    const int code = kme::servo::baud_code(*s.info, new_baud);
    if (code < 0) fail(std::string("a ") + std::string(s.info->name) + " cannot talk at " + std::to_string(new_baud) + " baud", exit_usage);
    unlock_eeprom(b, s);
    write_register(b, s, s.info->baud, static_cast<std::uint32_t>(code), "baud rate", true);
    // the status of that write comes at the old rate; from now on it listens at the new one
    if (s.info->lock.present() && p != Protocol::dxl1) {
      Bus nb = open_bus(o, p, new_baud);
      write_register(nb, s, s.info->lock, 1, "lock");
    }
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  Bus b = open_bus(o, p, new_baud);
  std::uint16_t model = 0;
  std::uint8_t fw = 0, err = 0;
  if (b.bus->ping(static_cast<std::uint8_t>(id), &model, &fw, &err) != BusResult::ok)
    fail("servo " + std::to_string(id) + " took the new baud rate but does not answer at " + std::to_string(new_baud));
  std::cout << "servo " << id << " (" << s.info->name << ") now talks at " << new_baud << " baud\n";
  return exit_ok;
}

int run_torque(const BusOptions& o, bool on, const std::vector<int>& ids) {
  const Protocol p = protocol_of(o.protocol);
  const int baud = o.bauds.empty() ? 1000000 : o.bauds.front();
  Bus b = open_bus(o, p, baud);
  std::vector<int> targets = ids;
  if (targets.empty()) {
    for (const auto& f : scan_bus(b, p, baud, 0, 252)) targets.push_back(f.id);
    if (targets.empty()) fail("no servo answers on " + o.port + " at " + std::to_string(baud) + " baud");
  }
  for (int id : targets) {
    const Found s = find_servo(b, p, baud, id, o.port);
    write_register(b, s, s.info->torque_enable, on ? 1 : 0, "torque enable");
    std::cout << "servo " << id << " (" << s.info->name << "): torque " << (on ? "on" : "off") << "\n";
  }
  return exit_ok;
}

}  // namespace

void add_servo_commands(CLI::App& app, std::vector<Command>& commands) {
  auto* servo = app.add_subcommand("servo", "servo bus tools: scan for Dynamixel / Feetech servos, set id or baud rate, torque")
                    ->require_subcommand(1);
  servo->footer("These talk to the bus directly: stop any kme-server using the port first.");

  struct State {
    BusOptions scan_bus, id_bus, baud_bus, torque_bus;
    std::string ids;
    bool json = false;
    int id = 0, value = 0;
    std::string on_off;
    std::vector<int> torque_ids;
  };
  auto s = std::make_shared<State>();

  auto* scan = servo->add_subcommand("scan", "list the servos that answer: id, model, firmware, position");
  s->scan_bus.protocol = "all";
  s->scan_bus.timeout_ms = 5;
  add_bus_options(scan, s->scan_bus, true);
  scan->add_option("--baud", s->scan_bus.bauds, "baud rates to try (default 1000000 and 57600)");
  scan->add_option("--ids", s->ids, "N or FIRST-LAST: the ids to ask (default 0-252)");
  scan->add_flag("--json", s->json, "print JSON");
  commands.push_back({scan, [s] { return run_scan(s->scan_bus, s->ids, s->json); }});

  auto* set_id = servo->add_subcommand("set-id", "give servo ID the id NEW_ID (EEPROM)");
  add_bus_options(set_id, s->id_bus, false);
  set_id->add_option("--baud", s->id_bus.bauds, "the bus's baud rate (default 1000000)");
  set_id->add_option("ID", s->id, "the servo's id now")->required()->check(CLI::Range(0, 252));
  set_id->add_option("NEW_ID", s->value, "its new id")->required()->check(CLI::Range(0, 252));
  commands.push_back({set_id, [s] { return run_set_id(s->id_bus, s->id, s->value); }});

  auto* set_baud = servo->add_subcommand("set-baud", "make servo ID talk at NEW_BAUD bits per second (EEPROM)");
  add_bus_options(set_baud, s->baud_bus, false);
  set_baud->add_option("--baud", s->baud_bus.bauds, "the bus's baud rate now (default 1000000)");
  set_baud->add_option("ID", s->id, "the servo's id")->required()->check(CLI::Range(0, 252));
  set_baud->add_option("NEW_BAUD", s->value, "its new baud rate")->required()->check(CLI::PositiveNumber);
  commands.push_back({set_baud, [s] { return run_set_baud(s->baud_bus, s->id, s->value); }});

  auto* torque = servo->add_subcommand("torque", "switch torque on or off (the ids given, or every servo that answers)");
  add_bus_options(torque, s->torque_bus, false);
  torque->add_option("--baud", s->torque_bus.bauds, "the bus's baud rate (default 1000000)");
  torque->add_option("STATE", s->on_off, "on or off")->required()->check(CLI::IsMember({"on", "off"}));
  torque->add_option("ID", s->torque_ids, "servo ids (default: every servo that answers)");
  commands.push_back({torque, [s] { return run_torque(s->torque_bus, s->on_off == "on", s->torque_ids); }});
}

}  // namespace kme::cli
