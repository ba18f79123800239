// The sim backend (runtime/sim) around a simulator the caller made: analyses that play a
// motion on the physics as kme-server does (kme check --sim, kme robust) give it a perturbed model
// or keep a pointer to read the physics between the cycles they run (ControlLoop::step).
#pragma once

#include <memory>

#include "kme/runtime/hardware.hpp"
#include "kme/runtime/hardware_registry.hpp"

namespace kme::sim {
class MujocoSim;
}

namespace kme::server {

// The "sim" backend driving `sim` (not null), which it owns: on_configure takes it instead of
// loading the description's model (the joint count must match the robot's); everything else is the
// backend kme-server --backend sim uses. The caller may keep a raw pointer to `sim` while the
// backend lives and read it from the thread that runs the cycles, between them.
std::unique_ptr<RobotHardware> make_sim_hardware(std::unique_ptr<kme::sim::MujocoSim> sim);

// adds "sim" (the description's MuJoCo model) to a registry, as kme-server's has it
void register_sim_backend(HardwareRegistry& registry);

}  // namespace kme::server
