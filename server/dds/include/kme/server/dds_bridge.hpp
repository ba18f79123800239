// kme-server on ROS 2 without ROS: a bridge to plain DDS (Eclipse Cyclone DDS) speaking the topics
// and types ROS 2 nodes put on the wire (docs/ros2.md).
//   - publishes sensor_msgs/msg/JointState on `joint_states` (DDS topic rt/joint_states), one
//     message per control cycle or at a chosen rate, the measured angles of every joint;
//   - takes trajectory_msgs/msg/JointTrajectory on `<ns>/joint_trajectory` (rt/<ns>/joint_trajectory)
//     and plays each as a motion (kme/joint_trajectory.hpp) through the same limits and ease-in as
//     any motion, under the control rules: refused unless kme-server was started with
//     --dds-control or a client handed control to DDS.
// QoS as ROS 2's SystemDefaultsQoS under rmw_cyclonedds: RELIABLE, VOLATILE, KEEP_LAST.
#pragma once

#include <memory>
#include <string>

#include "kme/robot.hpp"
#include "kme/server/net/external_peer.hpp"

namespace kme::server {

struct DdsOptions {
  int domain = 0;               // the DDS domain (ROS_DOMAIN_ID), 0..232
  std::string ns = "kme";       // trajectories on rt/<ns>/joint_trajectory
  double rate_hz = 0;           // joint_states per second on the loop's clock; 0 = every cycle
  bool control = false;         // trajectories may take control when nobody holds it (--dds-control)
  // what the server announces on rt/kme/servers for fleets to find it (kme play --dds-domain):
  // "kme-server robot=<name> tcp=<host:port> protocol=<n>"; "" = no announcement
  std::string announce;
};

// the announcement's topic, and its text for a server of `robot` reachable at `tcp` ("host:port")
inline constexpr const char* kServersTopic = "rt/kme/servers";
std::string announcement(const std::string& robot, const std::string& tcp, int protocol);
// the TCP address in an announcement ("" when it is not one)
std::string announced_address(const std::string& text);

// the bridge, its participant and endpoints created; nullptr and *error when DDS cannot start
// (a bad domain, no network interface)
std::unique_ptr<ExternalPeer> open_dds_bridge(const RobotDescription& robot, const DdsOptions& options,
                                              std::string* error);

// "rt/<ns>/joint_trajectory" for a namespace given as "kme", "/kme" or "/robots/kme/"; "" and *error
// for a name ROS 2 would refuse (empty parts, characters other than letters, digits and '_', a
// part starting with a digit)
std::string trajectory_topic(const std::string& ns, std::string* error);

}  // namespace kme::server
