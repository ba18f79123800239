// The one set-up of a physics check (sim_check_hardware.hpp): the motion's (sim_check.cpp) and the
// behaviour's (behaviour_sim.cpp) play on it.
#include <mujoco/mujoco.h>

#include "kme/runtime/sim_hardware.hpp"
#include "sim_check_hardware.hpp"

namespace kme::analysis::detail {

namespace {

// the perturbed robot: masses, centres of mass, friction, servos
void perturb(sim::MujocoSim& s, const SimPerturbation& p) {
  mjModel* m = s.mutable_model();
  for (int b = 1; b < m->nbody; ++b) {
    const auto i = static_cast<std::size_t>(b);
    if (i < p.body_mass.size() && p.body_mass[i] > 0) {
      m->body_mass[b] *= p.body_mass[i];
      for (int k = 0; k < 3; ++k) m->body_inertia[3 * b + k] *= p.body_mass[i];
    }
    if (i < p.body_com.size())
      for (int k = 0; k < 3; ++k) m->body_ipos[3 * b + k] += p.body_com[i][static_cast<std::size_t>(k)];
  }
  if (p.friction > 0)
    for (int g = 0; g < m->ngeom; ++g) m->geom_friction[3 * g] *= p.friction;
  s.model_changed();
  for (int j = 0; j < s.joint_count(); ++j) {
    const auto i = static_cast<std::size_t>(j);
    s.perturb_servo(j, i < p.servo_strength.size() ? p.servo_strength[i] : 1.0,
                    i < p.servo_damping.size() ? p.servo_damping[i] : 1.0);
  }
}

}  // namespace

bool set_up_check(const body::BodyModelPtr& body, const SimCheckOptions& o, const SimPerturbation* perturbation,
                  CheckRig& rig, std::string* why) {
  if (!body) return (*why = "no physics model"), false;
  if (body->root_qpos() < 0)
    return (*why = "the model of robot '" + body->robot().name + "' is fixed to the world: nothing can fall or slip"), false;
  auto made = sim::MujocoSim::load(body, why);
  if (!made) return false;
  rig.sim = made.get();
  // the torso's rule measures the standing height at rest, before anything moves the model
  rig.torso.emplace(*rig.sim, o);
  if (perturbation) perturb(*rig.sim, *perturbation);
  // kme-server's loop over the simulated robot, laid where the check starts
  auto hardware = std::make_unique<SimCheckHardware>(server::make_sim_hardware(std::move(made)), rig.sim, o.start, perturbation);
  rig.hardware = hardware.get();
  server::LoopOptions lo;
  lo.rate_hz = o.rate;
  lo.time_factor = 0;
  rig.loop.emplace(body->robot(), std::move(hardware), lo);
  return rig.loop->start_lock_step(why);
}

}  // namespace kme::analysis::detail
