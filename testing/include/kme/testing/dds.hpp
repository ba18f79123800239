// What tests of DDS share (kme-server --dds, --backend dds, kme play --dds-domain): this machine
// only, and a domain of their own.
#pragma once

#include <cstdlib>
#include <random>
#include <string>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

namespace kme::testing {

// Cyclone DDS on loopback only, without multicast, for this process and the programs it starts:
// the tests' participants find each other on this machine alone (call before any participant)
inline void dds_on_loopback_only() {
  setenv("CYCLONEDDS_URI",
         "<CycloneDDS><Domain><General><Interfaces><NetworkInterface address=\"127.0.0.1\"/></Interfaces>"
         "<AllowMulticast>false</AllowMulticast></General><Discovery><ParticipantIndex>auto</ParticipantIndex>"
         "<MaxAutoParticipantIndex>60</MaxAutoParticipantIndex><Peers><Peer Address=\"127.0.0.1\"/></Peers>"
         "</Discovery></Domain></CycloneDDS>",
         1);
}

// a domain no other test on this machine uses at the same time (ctest runs them in parallel): the
// first of 100..229 whose lock file this process can hold (kept until it exits)
inline int private_dds_domain() {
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

}  // namespace kme::testing
