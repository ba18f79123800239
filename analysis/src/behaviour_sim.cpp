#include "kme/analysis/behaviour_sim.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <thread>
#include <memory>

#include "kme/numbers.hpp"
#include "kme/runtime/behaviour_host.hpp"
#include "kme/runtime/control_loop.hpp"
#include "kme/runtime/sim_hardware.hpp"
#include "kme/sim/mujoco_sim.hpp"
#include "sim_check_hardware.hpp"

namespace kme::analysis {

namespace {

// a condition as the file names it: its name, or its test
std::string condition_text(const exec::behaviour::Tree& t, int c) {
  using exec::behaviour::Test;
  if (c < 0 || static_cast<std::size_t>(c) >= t.conditions.size()) return "?";
  const auto& k = t.conditions[static_cast<std::size_t>(c)];
  std::string s = k.negate ? "not " : "";
  switch (k.test) {
    case Test::named: return s + k.subject;
    case Test::fallen: return s + "fallen";
    case Test::upright: return s + "upright";
    case Test::face_up: return s + "lying face-up";
    case Test::face_down: return s + "lying face-down";
    case Test::side_left: return s + "lying side-left";
    case Test::side_right: return s + "lying side-right";
    case Test::com_margin_below: return s + "com-margin below " + format_double(k.value);
    case Test::button: return s + "button " + k.subject;
    case Test::joint_above: return s + "joint " + k.subject + " above " + format_double(k.value);
    case Test::joint_below: return s + "joint " + k.subject + " below " + format_double(k.value);
    case Test::time_above: return s + "time above " + format_double(k.value);
  }
  return s;
}

// what a node is, for the report: its keyword and what it names
std::string describe(const exec::behaviour::Tree& t, const exec::behaviour::Node& n) {
  using exec::behaviour::Op;
  switch (n.op) {
    case Op::wait_until: return "wait until " + condition_text(t, n.condition);
    case Op::motion: return "motion " + n.motion + (n.number != 1 ? " speed " + format_double(n.number) : std::string());
    case Op::wait: return "wait " + format_double(n.number) + " s";
    case Op::repeat: return "repeat " + format_double(n.number);
    case Op::retry: return "retry " + format_double(n.number);
    case Op::stiffness: return "stiffness " + format_double(n.number);
    case Op::when: return n.condition < 0 ? "otherwise" : "when " + condition_text(t, n.condition);
    default: return exec::behaviour::op_name(n.op);
  }
}

}  // namespace

BehaviourSimReport simulate_behaviour(const LoadedBehaviour& behaviour, const body::BodyModelPtr& body,
                                      const SimCheckOptions& o, double limit, const SimPerturbation* perturbation) {
  BehaviourSimReport r;
  if (!behaviour.tree || behaviour.diagnostics.has_errors()) {
    r.error = "the behaviour did not read: " + behaviour.diagnostics.first_error();
    return r;
  }
  if (!body) {
    r.error = "no physics model";
    return r;
  }
  const RobotDescription& robot = body->robot();
  for (const auto& m : behaviour.motions)
    if (m.joints != robot.joint_names()) {
      r.error = "a motion's joints are not those of robot '" + robot.name + "'";
      return r;
    }
  // the simulator (its model perturbed as a trial's), the torso's rule, kme-server's loop over the
  // simulated robot laid where the check starts: the one set-up of a check (sim_check_hardware.hpp)
  std::string why;
  detail::CheckRig rig;
  if (!detail::set_up_check(body, o, perturbation, rig, &why)) {
    r.error = why;
    return r;
  }
  sim::MujocoSim* s = rig.sim;
  detail::TorsoWatch& torso = *rig.torso;
  r.standing_height = torso.standing();
  server::ControlLoop& loop = *rig.loop;
  r.start = to_string(o.start.kind);

  // the behaviour, as kme-server runs it: the host steps it at each cycle's snapshot
  server::BehaviourHost host(loop, *behaviour.tree, behaviour.motions);
  const auto& nodes = host.tree().nodes;
  const double dt = loop.period();
  std::uint64_t seen_events = 0;
  torso.begin();
  double ended_at = -1;
  server::BehaviourEnd end = server::BehaviourEnd::running;
  for (std::size_t cycle = 1;; ++cycle) {
    if (!loop.step()) {
      r.error = "the simulator failed at " + format_fixed(static_cast<double>(cycle) * dt, 2) + " s";
      return r;
    }
    const double t = static_cast<double>(cycle) * dt;
    const server::Snapshot snap = loop.snapshot();
    if (cycle == 1) host.start(snap);
    if (torso.sample()) ++r.falls;
    if (ended_at < 0) {
      end = host.step(snap);
      // the nodes that ended in this step
      const auto& runner = host.runner();
      for (; seen_events < runner.event_count(); ++seen_events) {
        const exec::BehaviourEvent& e = runner.event(seen_events);
        if (e.node <= 0) continue;  // the root: the behaviour's own end
        const auto& node = nodes[static_cast<std::size_t>(e.node)];
        r.runs.push_back({e.node, node.line, describe(host.tree(), node), t, e.ok});
      }
      if (end != server::BehaviourEnd::running || t >= limit) ended_at = t;
    }
    if (ended_at >= 0 && t >= ended_at + o.settle - 1e-9) {
      r.simulated = t;
      break;
    }
  }
  r.ended = ended_at;
  r.succeeded = end == server::BehaviourEnd::succeeded;
  r.status = end == server::BehaviourEnd::running ? "still running after " + format_fixed(limit, 0) + " s" : to_string(end);
  r.ended_upright = torso.upright();
  r.posture = posture_of(s->torso_up_components(), r.ended_upright, o.upright_tilt);
  r.torso_height = s->torso_height();
  r.verdict = "the behaviour " + r.status + " at " + format_fixed(r.ended, 2) + " s; the robot is " + r.posture +
              " at the end (torso at " + format_fixed(r.torso_height, 3) + " m" +
              (r.falls ? ", after " + std::to_string(r.falls) + (r.falls == 1 ? " fall" : " falls") : std::string()) + ")";
  return r;
}

BehaviourRobustReport robust_behaviour(const LoadedBehaviour& behaviour, const body::BodyModelPtr& body,
                                       const RobustOptions& o, double limit) {
  BehaviourRobustReport r;
  const auto wall_start = std::chrono::steady_clock::now();
  if (!body) {
    r.error = "no physics model";
    return r;
  }
  r.trials = std::max(0, o.trials);
  r.results.resize(static_cast<std::size_t>(r.trials));
  // the trials, each with its own simulator, taken in turn by the threads
  std::atomic<int> next{0};
  auto work = [&] {
    for (int i = next++; i < r.trials; i = next++) {
      const SimPerturbation p = draw_perturbation(*body, o.ranges, o.check.rate, o.seed, i, nullptr);
      const BehaviourSimReport s = simulate_behaviour(behaviour, body, o.check, limit, &p);
      BehaviourTrial& t = r.results[static_cast<std::size_t>(i)];
      t.trial = i + 1;
      t.error = s.error;
      t.status = s.status;
      t.posture = s.posture;
      t.falls = s.falls;
      t.ended = s.ended;
      t.success = s.error.empty() && s.succeeded && s.ended_upright;
    }
  };
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  r.jobs = std::clamp(o.jobs > 0 ? o.jobs : cores, 1, std::max(1, r.trials));
  std::vector<std::thread> threads;
  for (int k = 1; k < r.jobs; ++k) threads.emplace_back(work);
  work();
  for (auto& th : threads) th.join();
  for (const auto& t : r.results) {
    if (!t.error.empty() && r.error.empty()) r.error = "trial " + std::to_string(t.trial) + ": " + t.error;
    r.successes += t.success ? 1 : 0;
  }
  r.success_rate = r.trials > 0 ? static_cast<double>(r.successes) / r.trials : 0.0;
  r.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return r;
}

}  // namespace kme::analysis
