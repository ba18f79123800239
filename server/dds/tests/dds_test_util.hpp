// What the DDS tests share: this machine only (loopback, no multicast), a domain of their own
// (kme/testing/dds.hpp), and ROS 2's QoS.
#pragma once

#include <dds/dds.h>

#include "kme/testing/dds.hpp"

namespace kme::dds_test {

inline const bool kLoopbackOnly = [] {
  kme::testing::dds_on_loopback_only();
  return true;
}();

inline int private_domain() { return kme::testing::private_dds_domain(); }

// ROS 2's SystemDefaultsQoS (rmw_cyclonedds): reliable, volatile, keep last `depth`
inline dds_qos_t* ros_qos(int depth) {
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_INFINITY);
  dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, depth);
  return q;
}

}  // namespace kme::dds_test
