// The kme-servers of a fleet, found by their announcements on DDS (kme play --dds-domain N, the
// editor's Play on Several Robots): kme-server --dds writes "kme-server robot=… tcp=HOST:PORT …"
// on rt/kme/servers, kept for late readers (docs/ros2.md).
#pragma once

#include <string>
#include <vector>

namespace kme::server {

// the TCP addresses announced on `domain` within `seconds`, in the order they came, each once;
// empty with *error when DDS cannot be used here
std::vector<std::string> discover_servers(int domain, double seconds, std::string* error);

}  // namespace kme::server
