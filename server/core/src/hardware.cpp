#include "kme/server/hardware.hpp"

#include "backends.hpp"

namespace kme::server {

std::unique_ptr<RobotHardware> make_hardware(const std::string& backend, std::string* error) {
  if (backend == "ideal") return detail::make_ideal_backend();
  if (backend == "sim") return detail::make_sim_backend();
  if (error) *error = "unknown hardware backend '" + backend + "' (known: ideal, sim)";
  return nullptr;
}

}  // namespace kme::server
