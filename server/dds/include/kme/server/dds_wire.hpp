// The DDS side of ROS 2 as KME speaks it, shared by the bridge (kme-server --dds), the dds
// backend and kme play --dds-domain: QoS, type hashes, the servers' announcement (docs/ros2.md).
#pragma once

#include <cstdint>
#include <cstring>

#include <dds/dds.h>

namespace kme::server::dds_wire {

// ROS 2 (Iron on) reads each endpoint's type hash from USER_DATA; without it Jazzy warns per
// endpoint. RIHS01 hashes only names and types of the fields: the same for every distribution
inline constexpr const char* kJointStateHash =
    "typehash=RIHS01_a13ee3a330e346c9d87b5aa18d24e11690752bd33a0350f11c5882bc9179260e;";
inline constexpr const char* kJointTrajectoryHash =
    "typehash=RIHS01_179b33eba59d676f6d967ac71fe35e7ca2f64b2f3928f4a018cec115e213796e;";

// ROS 2's SystemDefaultsQoS under rmw_cyclonedds: reliable, volatile, keep last `depth`, with the
// type's hash; the caller deletes it (dds_delete_qos)
inline dds_qos_t* ros_qos(std::int32_t depth, const char* type_hash) {
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_INFINITY);
  dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, depth);
  dds_qset_userdata(q, type_hash, std::strlen(type_hash));
  return q;
}

// the servers' announcement (rt/kme/servers): reliable and transient local, so a reader that comes
// later still gets it; the writer keeps its one, a reader every server's (one topic without a key:
// a history of one would keep only the last to come)
inline dds_qos_t* announcement_qos(bool reader) {
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_INFINITY);
  dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
  if (reader) dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
  else dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
  return q;
}

}  // namespace kme::server::dds_wire
