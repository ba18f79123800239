#include "kme/runtime/behaviour_host.hpp"

#include <algorithm>

namespace kme::server {

const char* to_string(BehaviourEnd end) {
  switch (end) {
    case BehaviourEnd::running: return "running";
    case BehaviourEnd::succeeded: return "succeeded";
    case BehaviourEnd::failed: return "failed";
    case BehaviourEnd::stopped: return "stopped";
  }
  return "?";
}

BehaviourHost::BehaviourHost(ControlLoop& loop, exec::behaviour::Tree tree, std::vector<Motion> motions)
    : loop_(loop), motions_(std::move(motions)) {
  runner_.load(std::move(tree));
  // the IMU's angles, by the names every backend with a torso uses (docs/protocol.md, Sensors)
  const auto& names = loop_.sensor_names();
  const auto at = [&](const char* name) {
    const auto it = std::find(names.begin(), names.end(), name);
    return it == names.end() ? -1 : static_cast<int>(it - names.begin());
  };
  roll_ = at("angle.x");
  pitch_ = at("angle.y");
}

void BehaviourHost::start(const Snapshot& s) {
  runner_.start();
  plan_ = 0;
  last_cycle_ = s.cycle;
  last_time_ = s.time;
  started_ = true;
  end_ = BehaviourEnd::running;
}

void BehaviourHost::stop() {
  if (end_ != BehaviourEnd::running) return;
  end_ = BehaviourEnd::stopped;
  loop_.hold();
}

BehaviourEnd BehaviourHost::step(const Snapshot& s) {
  if (!started_ || end_ != BehaviourEnd::running) return end_;
  if (s.cycle == last_cycle_) return end_;  // this cycle was stepped already
  // another plan than its own replaced the behaviour's: a client stopped it or moved the robot
  if (plan_ != 0 && s.plan_id > plan_) {
    end_ = BehaviourEnd::stopped;
    return end_;
  }
  const double dt = std::max(0.0, s.time - last_time_);
  last_cycle_ = s.cycle;
  last_time_ = s.time;

  // what the robot measures now; a sensor the backend lacks is unknown (NaN)
  exec::Sensors sensors;
  if (roll_ >= 0 && static_cast<std::size_t>(roll_) < s.sensors.size()) sensors.torso_roll = s.sensors[static_cast<std::size_t>(roll_)];
  if (pitch_ >= 0 && static_cast<std::size_t>(pitch_) < s.sensors.size()) sensors.torso_pitch = s.sensors[static_cast<std::size_t>(pitch_)];
  const std::size_t n = loop_.robot().size();
  sensors.joints = s.position.size() == n ? s.position.data() : nullptr;
  // (a plan posted is taken at the loop's next cycle: until a snapshot shows it, it is pending)
  const bool playing = plan_ != 0 && (s.plan_id < plan_ || (s.plan_id == plan_ && s.moving));

  // one step of the tree; what it asks goes to the loop
  exec::BehaviourCommand command;
  const exec::BehaviourStatus st = runner_.tick(dt, sensors, n, playing, &command);
  switch (command.kind) {
    case exec::BehaviourCommand::start_motion: {
      const auto m = static_cast<std::size_t>(command.motion);
      plan_ = m < motions_.size() ? loop_.run_motion(motions_[m], 1.0 / command.value, 0) : 0;
      if (plan_ == 0) runner_.motion_failed();
      break;
    }
    case exec::BehaviourCommand::stop_motion: plan_ = loop_.hold(); break;
    case exec::BehaviourCommand::set_stiffness: loop_.set_stiffness(-1, command.value); break;
    case exec::BehaviourCommand::none: break;
  }
  if (st == exec::BehaviourStatus::succeeded) end_ = BehaviourEnd::succeeded;
  if (st == exec::BehaviourStatus::failed) end_ = BehaviourEnd::failed;
  return end_;
}

}  // namespace kme::server
