// The DDS bridge: Cyclone DDS's C API on the network thread (polled every 10 ms tick), never in
// the control loop. Wire facts (names, types, QoS, type hashes): docs/ros2.md.
#include "kme/server/dds_bridge.hpp"

#include <chrono>
#include <cmath>
#include <cstring>
#include <vector>

#include <dds/dds.h>

#include "kme/joint_trajectory.hpp"
#include "kme/numbers.hpp"
#include "kme/server/dds_wire.hpp"
#include "ros2_messages.h"

namespace kme::server {

namespace {

using dds_wire::kJointStateHash;
using dds_wire::kJointTrajectoryHash;
using dds_wire::ros_qos;

// trajectories taken per tick: a flood waits in the reader's history (the newest 10 kept)
constexpr std::uint32_t kTakePerTick = 8;
// the largest trajectory played: points (as many as a motion KME plays) and joint names
constexpr std::uint32_t kMaxPoints = 100000, kMaxNames = 1000;

// text from the wire for the log: no control bytes, not too long; for an event line also no '%'
// (the protocol's separator)
std::string printable(const std::string& text, bool in_event = false) {
  std::string out;
  for (char c : text.substr(0, 200))
    out += ((in_event && c == '%') || static_cast<unsigned char>(c) < 0x20) ? '?' : c;
  return text.size() > 200 ? out + "..." : out;
}

double seconds_of(const builtin_interfaces_msg_dds__Duration_& d) {
  return static_cast<double>(d.sec) + static_cast<double>(d.nanosec) * 1e-9;
}

// a received message as the joint trajectory kme/joint_trajectory.hpp turns into a motion;
// accelerations and efforts are not played (said once in the log)
JointTrajectory trajectory_of(const trajectory_msgs_msg_dds__JointTrajectory_& m, bool* accelerations) {
  JointTrajectory t;
  for (std::uint32_t i = 0; i < m.joint_names._length; ++i)
    t.joint_names.emplace_back(m.joint_names._buffer[i] ? m.joint_names._buffer[i] : "");
  t.points.resize(m.points._length);
  for (std::uint32_t p = 0; p < m.points._length; ++p) {
    const auto& in = m.points._buffer[p];
    auto& out = t.points[p];
    out.positions.assign(in.positions._buffer, in.positions._buffer + in.positions._length);
    out.velocities.assign(in.velocities._buffer, in.velocities._buffer + in.velocities._length);
    // a nanosec of 1e9 or more is no Duration ROS 2 makes: refused as a time that is not finite
    out.time_from_start = in.time_from_start.nanosec < 1000000000u ? seconds_of(in.time_from_start) : NAN;
    if (in.accelerations._length > 0) *accelerations = true;
  }
  return t;
}

class DdsBridge final : public ExternalPeer {
 public:
  DdsBridge(const RobotDescription& robot, const DdsOptions& options) : options_(options), joints_(robot.joint_names()) {
    for (const auto& name : joints_) name_pointers_.push_back(const_cast<char*>(name.c_str()));
  }
  ~DdsBridge() override {
    if (participant_ > 0) dds_delete(participant_);
  }

  bool open(const std::string& trajectory_topic, std::string* error) {
    participant_ = dds_create_participant(static_cast<dds_domainid_t>(options_.domain), nullptr, nullptr);
    if (participant_ < 0) return failed("cannot join DDS domain " + std::to_string(options_.domain), participant_, error);
    const dds_entity_t states = dds_create_topic(participant_, &sensor_msgs_msg_dds__JointState__desc, "rt/joint_states",
                                                 nullptr, nullptr);
    if (states < 0) return failed("cannot create the topic rt/joint_states", states, error);
    const dds_entity_t trajectories = dds_create_topic(
        participant_, &trajectory_msgs_msg_dds__JointTrajectory__desc, trajectory_topic.c_str(), nullptr, nullptr);
    if (trajectories < 0) return failed("cannot create the topic " + trajectory_topic, trajectories, error);
    dds_qos_t* wq = ros_qos(1, kJointStateHash);
    writer_ = dds_create_writer(participant_, states, wq, nullptr);
    dds_delete_qos(wq);
    if (writer_ < 0) return failed("cannot publish rt/joint_states", writer_, error);
    // as deep as a ROS 2 publisher's default (KEEP_LAST 10): a burst of trajectories is not lost
    dds_qos_t* rq = ros_qos(10, kJointTrajectoryHash);
    reader_ = dds_create_reader(participant_, trajectories, rq, nullptr);
    dds_delete_qos(rq);
    if (reader_ < 0) return failed("cannot subscribe to " + trajectory_topic, reader_, error);
    topic_ = trajectory_topic;
    // the announcement: kept for late joiners (transient local), one per server
    if (!options_.announce.empty()) {
      const dds_entity_t servers = dds_create_topic(participant_, &std_msgs_msg_dds__String__desc, kServersTopic, nullptr, nullptr);
      dds_qos_t* aq = dds_wire::announcement_qos(false);
      const dds_entity_t announcer = servers < 0 ? servers : dds_create_writer(participant_, servers, aq, nullptr);
      dds_delete_qos(aq);
      if (announcer < 0) return failed("cannot announce the server on " + std::string(kServersTopic), announcer, error);
      std_msgs_msg_dds__String_ text{const_cast<char*>(options_.announce.c_str())};
      if (const dds_return_t rc = dds_write(announcer, &text); rc < 0)
        return failed("cannot announce the server on " + std::string(kServersTopic), rc, error);
    }
    return true;
  }

  void poll(const Snapshot& s, Host& host) override {
    publish(s, host);
    take(host);
  }

 private:
  bool failed(const std::string& what, dds_return_t rc, std::string* error) {
    if (error) *error = what + ": " + dds_strretcode(rc);
    return false;
  }

  // every measured cycle since the last tick, decimated to the rate on the loop's clock
  void publish(const Snapshot& s, Host& host) {
    samples_.clear();
    after_ = host.loop().measured_since(after_, samples_);
    if (samples_.empty()) return;
    const auto wall = std::chrono::system_clock::now().time_since_epoch();
    const double now = std::chrono::duration<double>(wall).count();
    const double newest = samples_.back().time;
    for (const MeasuredSample& m : samples_) {
      if (options_.rate_hz > 0) {
        if (m.time + 1e-9 < next_) continue;
        next_ = std::max(next_ + 1.0 / options_.rate_hz, m.time);
      }
      // the stamp: the wall clock when the loop measured it (the loop's clock runs at its pace)
      const double factor = s.time_factor > 0 ? s.time_factor : 1.0;
      const double stamp = now - (newest - m.time) / factor;
      sensor_msgs_msg_dds__JointState_ msg{};
      msg.header.stamp.sec = static_cast<std::int32_t>(std::floor(stamp));
      msg.header.stamp.nanosec = static_cast<std::uint32_t>(std::min(999999999.0, (stamp - std::floor(stamp)) * 1e9));
      msg.header.frame_id = const_cast<char*>("");
      msg.name._length = msg.name._maximum = static_cast<std::uint32_t>(name_pointers_.size());
      msg.name._buffer = name_pointers_.data();
      position_ = m.position;
      msg.position._length = msg.position._maximum = static_cast<std::uint32_t>(position_.size());
      msg.position._buffer = position_.data();
      if (const dds_return_t rc = dds_write(writer_, &msg); rc < 0 && !write_failed_) {
        write_failed_ = true;
        host.log(std::string("dds: cannot publish joint_states: ") + dds_strretcode(rc));
      }
    }
  }

  // the trajectories that came in since the last tick, each played (or refused) in turn
  void take(Host& host) {
    void* loaned[kTakePerTick] = {};
    dds_sample_info_t info[kTakePerTick];
    const dds_return_t n = dds_take(reader_, loaned, info, kTakePerTick, kTakePerTick);
    if (n <= 0) return;
    for (dds_return_t i = 0; i < n; ++i)
      if (info[i].valid_data) play(*static_cast<const trajectory_msgs_msg_dds__JointTrajectory_*>(loaned[i]), host);
    dds_return_loan(reader_, loaned, n);
  }

  void play(const trajectory_msgs_msg_dds__JointTrajectory_& m, Host& host) {
    // what no robot's trajectory holds is refused before anything is copied (anyone on the domain
    // may write to the topic)
    if (m.points._length > kMaxPoints || m.joint_names._length > kMaxNames)
      return refuse("a trajectory of " + std::to_string(m.points._length) + " points",
                    std::to_string(m.joint_names._length) + " joint names and " + std::to_string(m.points._length) +
                        " points, more than KME plays (" + std::to_string(kMaxNames) + " joints, " +
                        std::to_string(kMaxPoints) + " points)",
                    host);
    bool accelerations = false;
    const JointTrajectory t = trajectory_of(m, &accelerations);
    std::string why;
    // an empty trajectory stops what runs, as joint_trajectory_controller takes one
    if (t.points.empty()) {
      if (!host.may_command(&why)) return refuse("a stop (a trajectory without points)", why, host);
      host.loop().hold();
      host.log("dds: a trajectory without points: holding the pose");
      host.tell("event%dds%stopped");
      return;
    }
    const TrajectoryMotion made = motion_from_trajectory(t, joints_, UnknownJoints::refuse, kMaxPoints);
    const std::string what = "a trajectory of " + std::to_string(t.points.size()) + " points";
    if (!made.motion) return refuse(what, made.error, host);
    if (!host.may_command(&why)) return refuse(what, why, host);
    if (accelerations && !said_accelerations_) {
      said_accelerations_ = true;
      host.log("dds: trajectories' accelerations are not played (positions, and velocities where given, are)");
    }
    double planned = 0;
    if (host.loop().run_motion(*made.motion, 1.0, 0, &planned) == 0)
      return refuse(what, "it would take more than 48 h within the robot's velocity limits", host);
    ++played_;
    if (played_ == 1 || played_ % 1000 == 0)
      host.log("dds: playing " + what + " from " + topic_ + " (" + format_double(planned) + " s; " +
               std::to_string(played_) + " so far)");
    host.tell("event%dds%trajectory%" + std::to_string(t.points.size()) + "%" + format_double(planned));
  }

  // said to the clients every time, in the log at most once a second (a node may send 100 a second)
  void refuse(const std::string& what, const std::string& why, Host& host) {
    ++refused_;
    host.tell("event%dds%refused%" + printable(why, true));
    const auto now = std::chrono::steady_clock::now();
    if (now - refused_logged_ < std::chrono::seconds(1)) return;
    refused_logged_ = now;
    host.log("dds: refused " + what + " from " + topic_ + ": " + printable(why) +
             (refused_ > 1 ? " (" + std::to_string(refused_) + " refused so far)" : ""));
  }

  DdsOptions options_;
  std::vector<std::string> joints_;
  std::vector<char*> name_pointers_;  // into joints_, for the JointState's name sequence
  std::vector<double> position_;
  std::vector<MeasuredSample> samples_;
  std::uint64_t after_ = 0;
  double next_ = 0;  // loop time of the next joint_states at a chosen rate
  dds_entity_t participant_ = 0, writer_ = 0, reader_ = 0;
  std::string topic_;
  bool write_failed_ = false, said_accelerations_ = false;
  std::uint64_t played_ = 0, refused_ = 0;
  std::chrono::steady_clock::time_point refused_logged_{};
};

bool name_part_ok(const std::string& part) {
  if (part.empty() || (part[0] >= '0' && part[0] <= '9')) return false;
  for (char c : part)
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_')) return false;
  return true;
}

}  // namespace

std::string trajectory_topic(const std::string& ns, std::string* error) {
  std::string path;
  std::size_t start = 0;
  const std::string trimmed = ns.size() > 1 && ns.back() == '/' ? ns.substr(0, ns.size() - 1) : ns;
  const std::string body = !trimmed.empty() && trimmed[0] == '/' ? trimmed.substr(1) : trimmed;
  while (start <= body.size() && !body.empty()) {
    const std::size_t slash = body.find('/', start);
    const std::string part = body.substr(start, slash == std::string::npos ? std::string::npos : slash - start);
    if (!name_part_ok(part)) {
      if (error)
        *error = "namespace '" + printable(ns) + "': '" + printable(part) +
                 "' is no ROS 2 name (letters, digits and '_', not starting with a digit)";
      return "";
    }
    path += part + "/";
    if (slash == std::string::npos) break;
    start = slash + 1;
  }
  return "rt/" + path + "joint_trajectory";
}

std::string announcement(const std::string& robot, const std::string& tcp, int protocol) {
  return "kme-server robot=" + robot + " tcp=" + tcp + " protocol=" + std::to_string(protocol);
}

std::string announced_address(const std::string& text) {
  if (text.rfind("kme-server ", 0) != 0) return "";
  const auto at = text.find(" tcp=");
  if (at == std::string::npos) return "";
  const auto end = text.find(' ', at + 5);
  return text.substr(at + 5, end == std::string::npos ? std::string::npos : end - at - 5);
}

std::unique_ptr<ExternalPeer> open_dds_bridge(const RobotDescription& robot, const DdsOptions& options,
                                              std::string* error) {
  if (options.domain < 0 || options.domain > 232) {
    if (error) *error = "DDS domain " + std::to_string(options.domain) + " is outside 0..232";
    return nullptr;
  }
  const std::string topic = trajectory_topic(options.ns, error);
  if (topic.empty()) return nullptr;
  auto bridge = std::make_unique<DdsBridge>(robot, options);
  if (!bridge->open(topic, error)) return nullptr;
  return bridge;
}

}  // namespace kme::server
