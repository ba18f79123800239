// What the DDS tests share: this machine only (loopback, no multicast), a domain of their own, and
// ROS 2's QoS.
#pragma once

#include <cstdlib>
#include <random>
#include <string>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <dds/dds.h>

namespace kme::dds_test {

// loopback only, no multicast: the test's participants find each other on this machine alone
inline const bool kLoopbackOnly = [] {
  setenv("CYCLONEDDS_URI",
         "<CycloneDDS><Domain><General><Interfaces><NetworkInterface address=\"127.0.0.1\"/></Interfaces>"
         "<AllowMulticast>false</AllowMulticast></General><Discovery><ParticipantIndex>auto</ParticipantIndex>"
         "<MaxAutoParticipantIndex>60</MaxAutoParticipantIndex><Peers><Peer Address=\"127.0.0.1\"/></Peers>"
         "</Discovery></Domain></CycloneDDS>",
         1);
  return true;
}();

// a domain no other test on this machine uses at the same time (ctest runs them in parallel): the
// first of 100..229 whose lock file this process can hold (kept until it exits)
inline int private_domain() {
  static std::random_device rd;
  const int first = static_cast<int>(rd() % 130);
  for (int i = 0; i < 130; ++i) {
    const int domain = 100 + (first + i) % 130;
    const std::string path = "/tmp/kme-dds-domain-" + std::to_string(domain) + ".lock";
    const int fd = ::open(path.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0666);
    if (fd < 0) continue;
    if (::flock(fd, LOCK_EX | LOCK_NB) == 0) return domain;  // fd stays open: the lock is held
    ::close(fd);
  }
  return 100 + first;
}

// ROS 2's SystemDefaultsQoS (rmw_cyclonedds): reliable, volatile, keep last `depth`
inline dds_qos_t* ros_qos(int depth) {
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_INFINITY);
  dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, depth);
  return q;
}

}  // namespace kme::dds_test
