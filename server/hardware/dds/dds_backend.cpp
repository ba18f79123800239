// dds: a robot that a ROS 2 controller runs, driven over plain DDS (no ROS installed). kme-server
// reads the robot's sensor_msgs/JointState (joint_state_broadcaster's `joint_states`) and commands
// it as a stream of one-point trajectory_msgs/JointTrajectory to its joint_trajectory_controller
// (`<controller>/joint_trajectory`), each reaching the loop's target `lead` seconds later. The
// robot description's joints map to the message's by name; one the robot never reports is an error
// at start. Settings (<hardware backend="dds">, docs/ros2.md):
//   <param name="domain">0</param>                    the DDS domain (default: $ROS_DOMAIN_ID, else 0)
//   <param name="state_topic">joint_states</param>
//   <param name="command_topic">joint_trajectory_controller/joint_trajectory</param>
//   <param name="lead">0.05</param>                   each point's time_from_start, s
//   <param name="state_timeout">0.5</param>           joint_states older than this is a fault, s
//   <param name="connect_timeout">5</param>           the first joint_states within, s
// joint_trajectory_controller has no stiffness: a joint at stiffness 0 is sent its measured angle
// (it follows what it is moved to, where the robot's controller lets it), and the safe state is
// `hold` (the controller holds its last point). read() and write() use buffers sized at configure.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <thread>

#include <dds/dds.h>

#include "kme/numbers.hpp"
#include "kme/runtime/hardware_registry.hpp"
#include "kme/server/dds_wire.hpp"
#include "ros2_messages.h"

namespace kme::server {
namespace {

using dds_wire::kJointStateHash;
using dds_wire::kJointTrajectoryHash;
using dds_wire::ros_qos;

// "rt/<name>" for a ROS 2 topic name given with or without its leading '/'
std::string dds_topic(const std::string& ros_name) {
  return "rt/" + (ros_name.empty() || ros_name[0] != '/' ? ros_name : ros_name.substr(1));
}

class DdsBackend final : public RobotHardware {
 public:
  ~DdsBackend() override {
    if (participant_ > 0) dds_delete(participant_);
  }
  std::string name() const override { return "dds"; }
  HardwareTiming timing() const override { return {Pacing::loop, 0, true}; }
  const std::vector<std::string>& sensor_names() const override { return sensor_names_; }

  ReturnType on_configure(const RobotDescription& robot, const HardwareInfo* info, std::string* error) override {
    auto fail = [&](const std::string& m) {
      if (error) *error = "dds: " + m;
      return ReturnType::error;
    };
    const std::string where = info ? info->where() : std::string();
    const HardwareInfo none;
    const HardwareInfo& in = info ? *info : none;
    if (const std::string unknown =
            in.unknown_parameter({"domain", "state_topic", "command_topic", "lead", "state_timeout", "connect_timeout"});
        !unknown.empty())
      return fail(where + unknown);
    // the domain: the description's, else ROS 2's environment variable, else 0
    double domain = 0;
    const char* env = std::getenv("ROS_DOMAIN_ID");
    const auto from_env = env && *env ? parse_double(env) : std::optional<double>(0.0);
    if (!from_env || !(*from_env >= 0 && *from_env <= 232) || std::floor(*from_env) != *from_env)
      return fail("ROS_DOMAIN_ID='" + excerpt(env ? env : "") + "' is no DDS domain (a whole number 0..232)");
    if (!in.number_parameter("domain", *from_env, 0, 232, &domain) || std::floor(domain) != domain)
      return fail(where + "<param name=\"domain\"> is a DDS domain, a whole number 0..232");
    if (!in.number_parameter("lead", 0.05, 0.001, 10, &lead_) ||
        !in.number_parameter("state_timeout", 0.5, 0.01, 60, &state_timeout_) ||
        !in.number_parameter("connect_timeout", 5, 0, 600, &connect_timeout_))
      return fail(where + "lead (0.001..10), state_timeout (0.01..60) and connect_timeout (0..600) are seconds");
    const std::string states = dds_topic(in.parameter("state_topic", "joint_states"));
    const std::string commands = dds_topic(in.parameter("command_topic", "joint_trajectory_controller/joint_trajectory"));
    states_topic_ = states;

    // the robot's joints, the buffers of read() and write()
    joints_ = robot.joint_names();
    for (auto& n : joints_) name_pointers_.push_back(n.data());
    position_.assign(joints_.size(), NAN);
    previous_.assign(joints_.size(), NAN);
    command_.assign(joints_.size(), 0.0);
    map_.reserve(joints_.size() * 2);

    // the participant and the endpoints
    participant_ = dds_create_participant(static_cast<dds_domainid_t>(domain), nullptr, nullptr);
    if (participant_ < 0) return fail("cannot join DDS domain " + std::to_string(static_cast<int>(domain)) + ": " +
                                      dds_strretcode(participant_));
    const dds_entity_t st = dds_create_topic(participant_, &sensor_msgs_msg_dds__JointState__desc, states.c_str(), nullptr, nullptr);
    const dds_entity_t ct = dds_create_topic(participant_, &trajectory_msgs_msg_dds__JointTrajectory__desc, commands.c_str(),
                                             nullptr, nullptr);
    if (st < 0 || ct < 0) return fail("cannot create the topics " + states + " and " + commands);
    dds_qos_t* rq = ros_qos(1, kJointStateHash);
    reader_ = dds_create_reader(participant_, st, rq, nullptr);
    dds_delete_qos(rq);
    dds_qos_t* wq = ros_qos(1, kJointTrajectoryHash);
    writer_ = dds_create_writer(participant_, ct, wq, nullptr);
    dds_delete_qos(wq);
    if (reader_ < 0 || writer_ < 0) return fail("cannot subscribe to " + states + " or publish " + commands);

    // the first joint_states: every joint of the robot must be in it
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::duration<double>(connect_timeout_);
    bool got = false;
    while (!(got = take()) && std::chrono::steady_clock::now() < give_up)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    if (!got)
      return fail("no " + states + " on DDS domain " + std::to_string(static_cast<int>(domain)) + " within " +
                  format_double(connect_timeout_) + " s (is the robot's joint_state_broadcaster running, on this " +
                  "domain? see docs/ros2.md, Networks)");
    std::string missing;
    for (std::size_t j = 0; j < joints_.size(); ++j)
      if (std::isnan(position_[j])) missing += (missing.empty() ? "" : ", ") + joints_[j];
    if (!missing.empty())
      return fail(states + " has no " + missing + " of robot '" + robot.name +
                  "' (the description's joint names must be the robot's URDF names)");
    return ReturnType::ok;
  }

  ReturnType on_activate(std::string*) override {
    last_state_ = std::chrono::steady_clock::now();
    sent_ = false;
    return ReturnType::ok;
  }
  ReturnType on_deactivate() override { return ReturnType::ok; }

  ReturnType read(double, double period, HardwareState& state) override {
    if (state.position.size() != joints_.size()) return ReturnType::error;
    const auto now = std::chrono::steady_clock::now();
    if (take()) last_state_ = now;
    const double age = std::chrono::duration<double>(now - last_state_).count();
    if (age > state_timeout_) {
      char text[HardwareFault::kMax + 1];
      std::snprintf(text, sizeof text, "dds: no %s for %.1f s (the robot's controller stopped publishing?)",
                    states_topic_.c_str(), age);
      state.fault.set(text);
    }
    for (std::size_t j = 0; j < joints_.size(); ++j) {
      state.velocity[j] = period > 0 && !std::isnan(previous_[j]) ? (position_[j] - previous_[j]) / period : 0.0;
      state.position[j] = position_[j];
    }
    std::copy(position_.begin(), position_.end(), previous_.begin());
    return ReturnType::ok;
  }

  ReturnType write(double, double, const HardwareCommand& command) override {
    if (command.position.size() != joints_.size()) return ReturnType::error;
    // a limp joint follows where it is (joint_trajectory_controller has no stiffness)
    bool changed = !sent_;
    for (std::size_t j = 0; j < joints_.size(); ++j) {
      const double target = command.stiffness[j] > 0 && std::isfinite(command.position[j]) ? command.position[j] : position_[j];
      if (target != command_[j]) changed = true;
      command_[j] = target;
    }
    // the controller holds its last point: send only what changed
    if (!changed) return ReturnType::ok;
    trajectory_msgs_msg_dds__JointTrajectoryPoint_ point{};
    point.positions = {static_cast<std::uint32_t>(command_.size()), static_cast<std::uint32_t>(command_.size()),
                       command_.data(), false};
    point.time_from_start.sec = static_cast<std::int32_t>(std::floor(lead_));
    point.time_from_start.nanosec = static_cast<std::uint32_t>((lead_ - std::floor(lead_)) * 1e9);
    trajectory_msgs_msg_dds__JointTrajectory_ m{};
    m.header.frame_id = const_cast<char*>("");
    m.joint_names = {static_cast<std::uint32_t>(name_pointers_.size()), static_cast<std::uint32_t>(name_pointers_.size()),
                     name_pointers_.data(), false};
    m.points = {1, 1, &point, false};
    if (dds_write(writer_, &m) < 0) return ReturnType::error;
    sent_ = true;
    return ReturnType::ok;
  }

 private:
  // the newest joint_states into position_ (joints it names; the others keep their last value);
  // false when none came
  bool take() {
    void* loaned[1] = {};
    dds_sample_info_t info[1];
    const dds_return_t n = dds_take(reader_, loaned, info, 1, 1);
    if (n <= 0) return false;
    bool got = false;
    if (info[0].valid_data) {
      const auto& m = *static_cast<const sensor_msgs_msg_dds__JointState_*>(loaned[0]);
      const std::uint32_t count = std::min(m.name._length, m.position._length);
      // the message's order is usually the same every time: look each name up once per order
      if (map_.size() != count || !same_order(m, count)) remap(m, count);
      for (std::uint32_t i = 0; i < count; ++i)
        if (map_[i] >= 0 && std::isfinite(m.position._buffer[i])) position_[static_cast<std::size_t>(map_[i])] = m.position._buffer[i];
      got = true;
    }
    dds_return_loan(reader_, loaned, n);
    return got;
  }
  bool same_order(const sensor_msgs_msg_dds__JointState_& m, std::uint32_t count) const {
    for (std::uint32_t i = 0; i < count; ++i) {
      const int j = map_[i];
      const char* name = m.name._buffer[i] ? m.name._buffer[i] : "";
      if (j >= 0 ? std::strcmp(name, joints_[static_cast<std::size_t>(j)].c_str()) != 0 : mapped_name(name) >= 0) return false;
    }
    return true;
  }
  int mapped_name(const char* name) const {
    for (std::size_t j = 0; j < joints_.size(); ++j)
      if (std::strcmp(name, joints_[j].c_str()) == 0) return static_cast<int>(j);
    return -1;
  }
  // (allocates only when the robot's controller sends more names than ever before)
  void remap(const sensor_msgs_msg_dds__JointState_& m, std::uint32_t count) {
    map_.resize(count);
    for (std::uint32_t i = 0; i < count; ++i) map_[i] = mapped_name(m.name._buffer[i] ? m.name._buffer[i] : "");
  }

  std::vector<std::string> joints_, sensor_names_;
  std::vector<char*> name_pointers_;
  std::vector<double> position_, previous_, command_;
  std::vector<int> map_;  // the last message's name i -> robot joint (-1: not the robot's)
  std::string states_topic_;
  double lead_ = 0.05, state_timeout_ = 0.5, connect_timeout_ = 5;
  dds_entity_t participant_ = 0, reader_ = 0, writer_ = 0;
  std::chrono::steady_clock::time_point last_state_{};
  bool sent_ = false;
};

}  // namespace

void register_dds_backend(HardwareRegistry& registry) {
  registry.add({"dds", "a ROS 2 robot over DDS: its joint_states in, trajectories to its joint_trajectory_controller out",
                [] { return std::unique_ptr<RobotHardware>(std::make_unique<DdsBackend>()); }});
}

}  // namespace kme::server
