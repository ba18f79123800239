// The registry of hardware backends and the safe-state description; no backend is named here.
#include "kme/runtime/hardware.hpp"

#include <cmath>
#include <sstream>

#include "kme/runtime/hardware_registry.hpp"

namespace kme::server {

std::string SafeState::describe() const {
  if (kind == Kind::hold) return "hold the pose with stiffness";
  std::ostringstream s;
  s << "hold " << hold_s << " s, then release torque";
  return s.str();
}

bool HardwareRegistry::add(HardwareBackendInfo info, std::string* error) {
  auto fail = [&](const std::string& message) {
    if (error) *error = message;
    return false;
  };
  if (info.name.empty()) return fail("hardware registry: a backend needs a name");
  if (!info.make) return fail("hardware registry: backend '" + info.name + "' has no factory");
  if (find(info.name)) return fail("hardware registry: backend '" + info.name + "' is registered twice");
  backends_.push_back(std::move(info));
  return true;
}

const HardwareBackendInfo* HardwareRegistry::find(std::string_view name) const {
  for (const auto& b : backends_)
    if (b.name == name) return &b;
  return nullptr;
}

std::unique_ptr<RobotHardware> HardwareRegistry::make(std::string_view name, std::string* error) const {
  if (const HardwareBackendInfo* b = find(name)) return b->make();
  if (error) {
    std::string known;
    for (const auto& b : backends_) known += (known.empty() ? "" : ", ") + b.name;
    *error = "unknown hardware backend '" + std::string(name) + "' (known: " + known + ")";
  }
  return nullptr;
}

std::vector<std::string> HardwareRegistry::names() const {
  std::vector<std::string> out;
  for (const auto& b : backends_) out.push_back(b.name);
  return out;
}

}  // namespace kme::server
