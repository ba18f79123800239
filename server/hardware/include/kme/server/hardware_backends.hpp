// The hardware backends built into this KME, by name (ideal, sim when built with MuJoCo,
// dynamixel, feetech, lola): what `kme-server --backend NAME` chooses from.
#pragma once

#include <memory>
#include <string>

#include "kme/runtime/hardware.hpp"
#include "kme/runtime/hardware_registry.hpp"

namespace kme::server {

const HardwareRegistry& builtin_hardware();

// builtin_hardware().make(backend, error)
std::unique_ptr<RobotHardware> make_hardware(const std::string& backend, std::string* error);

}  // namespace kme::server
