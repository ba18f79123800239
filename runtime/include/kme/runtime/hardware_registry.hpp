// Hardware backends found by name, as ros2_control's plugins are: each backend registers a
// factory under its name; kme-server makes the one --backend names. The registry of the backends
// built into this KME is kme::server::builtin_hardware() (kme/server/hardware_backends.hpp).
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "kme/runtime/hardware.hpp"

namespace kme::server {

using HardwareFactory = std::unique_ptr<RobotHardware> (*)();

struct HardwareBackendInfo {
  std::string name;     // what --backend takes ("dynamixel")
  std::string summary;  // one line for --help ("Dynamixel servos, Protocol 1.0 and 2.0")
  HardwareFactory make = nullptr;
};

class HardwareRegistry {
 public:
  // false (and a message) when the name is empty, taken, or there is no factory
  bool add(HardwareBackendInfo info, std::string* error = nullptr);
  const HardwareBackendInfo* find(std::string_view name) const;
  // a new backend by name; nullptr and a message naming the known ones for an unknown name
  std::unique_ptr<RobotHardware> make(std::string_view name, std::string* error) const;
  std::vector<std::string> names() const;  // in registration order
  const std::vector<HardwareBackendInfo>& all() const { return backends_; }

 private:
  std::vector<HardwareBackendInfo> backends_;
};

// registration function of the ideal backend (server core's own: perfect servos, no physics)
void register_ideal_backend(HardwareRegistry& registry);

}  // namespace kme::server
