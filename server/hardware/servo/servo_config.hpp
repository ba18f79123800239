// Private: a servo bus backend's settings, read from the robot's <hardware> block and checked
// (servo_config.cpp) before any byte goes out.
#pragma once

#include <string>
#include <vector>

#include "kme/robot.hpp"
#include "kme/runtime/hardware.hpp"
#include "kme/servo/models.hpp"

namespace kme::server::servo_backend {

// which servos a backend name speaks to
enum class Family { dynamixel, feetech };

struct ServoJoint {
  int joint = -1;                // robot joint (wire order)
  std::string name;
  std::uint8_t id = 0;
  const kme::servo::ServoModel* model = nullptr;
  int sign = 1;
  double offset = 0;
  double ticks_per_radian = 0;   // servo steps per joint radian (resolution times ratio)
  double ratio = 1;
  int source_line = 0;

  // joint angle <-> servo steps, clamped to the servo's range
  std::int32_t steps(double angle) const;
  double angle(std::int32_t steps) const;
};

struct ServoConfig {
  Family family = Family::dynamixel;
  kme::servo::Protocol protocol = kme::servo::Protocol::dxl2;
  std::string device;
  int baud = 1000000;
  std::vector<ServoJoint> servos;     // in id order
  // joints that follow another (mechanical coupling) and so need no servo of their own
  struct Follower {
    int joint = -1, dominant = -1;
    double sign = 1;
  };
  std::vector<Follower> followers;
  int reply_slack_us = 20000;         // what a reply may take beyond its bytes on the wire (USB adapters: up to 16 ms)
  int return_delay_us = -1;           // written to every servo when >= 0
  int fault_after = 5;                // cycles without an answer before a servo counts as lost
  int status_every = 10;              // cycles between reads of voltage and temperature
  double max_temperature = 70;        // deg C: hotter is a fault
  SafeState safe;
  std::string where;                  // "file:line: " of the <hardware> block
};

// the settings for `family` from the robot and its block; false and a message naming the line
// and what to write when something is missing or wrong
bool read_servo_config(Family family, const RobotDescription& robot, const HardwareInfo* info, ServoConfig& out,
                       std::string* error);

}  // namespace kme::server::servo_backend
