// emu/emu.hpp - kme-emu: emulators of real hardware that speak its wire protocol byte for byte,
// written from the protocol documents (devices/), not from KME's backends. Used by the tests,
// the benchmarks and the demo when no robot is attached.
#pragma once

#include <string>
#include <vector>

#include "kme/servo/packets.hpp"

namespace kme::emu {

class ServoBusEmulator;

struct ServoOptions {
  kme::servo::Protocol protocol = kme::servo::Protocol::dxl2;
  int baud = 1000000;
  std::string link;   // a symlink to the pty (e.g. /tmp/kme-op3), removed on exit
  std::string log;    // every packet received and sent, in hex, with its time
  std::string state;  // the servos' state, rewritten every 50 ms and on exit
  bool wire_time = true;
  // like a half-duplex adapter without echo cancellation: every byte the host sends comes back
  // to it first (then the servos' replies)
  bool echo = false;
};

// serves the bus until SIGINT / SIGTERM; 0 or 1
int run_servo_bus(const ServoOptions& options, ServoBusEmulator& bus);

struct LolaOptions {
  std::string socket = "/tmp/robocup";
  std::string robot = "nao-v6";
  std::string physics = "auto";  // mujoco, kinematic, auto (MuJoCo when built with it)
  double period_s = 0.012;
  std::string stats;             // answer latencies, written on exit
  std::string log;               // every actuator packet's Position and Stiffness, one line each
  int packets = 0;               // stop after this many sensor packets (0: run until stopped)
  struct Press {
    int touch = 0;                 // index in LoLA's 14 touch sensors (0: the chest button)
    double at = 0, seconds = 0.2;  // when, for how long
  };
  std::vector<Press> presses;
};

int run_lola(const LolaOptions& options);

}  // namespace kme::emu
