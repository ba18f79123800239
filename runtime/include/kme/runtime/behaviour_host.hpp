// A behaviour (.kbeh, docs/formats.md "Behaviours") driving the control loop: kme-server runs it
// from its network thread's 100 Hz tick, and the physics check of a behaviour after each lock-step
// cycle. Each step reads the loop's latest snapshot (the torso's roll and pitch from the sensors
// angle.x and angle.y, the measured joints, whether its plan still runs), walks the tree with the
// executor's BehaviourRunner (allocation-free) and hands what it asks for to the loop: a motion as
// a plan (run_motion: an ease-in from where the robot is), stiffness ramped, stop as hold().
// A newer plan that is not the behaviour's (a client's stop or goto) ends the behaviour: stopped.
#pragma once

#include <cstdint>
#include <vector>

#include "kme/executor.hpp"
#include "kme/motion.hpp"
#include "kme/runtime/control_loop.hpp"

namespace kme::server {

enum class BehaviourEnd { running, succeeded, failed, stopped };
const char* to_string(BehaviourEnd end);  // "running", "succeeded", "failed", "stopped"

class BehaviourHost {
 public:
  // tree: its motion nodes' motion_index index `motions` (kme::load_behaviour), joints in the
  // loop's robot's order
  BehaviourHost(ControlLoop& loop, exec::behaviour::Tree tree, std::vector<Motion> motions);

  // begins at the loop time of `s`
  void start(const Snapshot& s);
  // one step at the loop's latest snapshot (several snapshots of one cycle count once)
  BehaviourEnd step(const Snapshot& s);
  // ends it now (stopped) and holds the robot
  void stop();

  BehaviourEnd end() const { return end_; }
  const exec::BehaviourRunner& runner() const { return runner_; }
  const exec::behaviour::Tree& tree() const { return runner_.tree(); }
  int current_node() const { return runner_.current_node(); }
  std::uint64_t plan() const { return plan_; }  // the plan of its motion now or last (0: none)

 private:
  ControlLoop& loop_;
  exec::BehaviourRunner runner_;
  std::vector<Motion> motions_;
  int roll_ = -1, pitch_ = -1;  // indices of angle.x, angle.y in the loop's sensors
  std::uint64_t plan_ = 0;
  std::uint64_t last_cycle_ = 0;
  double last_time_ = 0;
  bool started_ = false;
  BehaviourEnd end_ = BehaviourEnd::running;
};

}  // namespace kme::server
