// kme play --dds-domain N: the kme-servers of a fleet, found by their announcements on DDS
// (kme-server --dds writes "kme-server robot=… tcp=HOST:PORT …" on rt/kme/servers, kept for late
// readers; docs/ros2.md). Built where Cyclone DDS is found; elsewhere it says so.
#pragma once

#include <string>
#include <vector>

namespace kme::cli {

// the TCP addresses announced on `domain` within `seconds`, in the order they came, each once;
// empty with *error when DDS cannot be used here
std::vector<std::string> discover_servers(int domain, double seconds, std::string* error);

}  // namespace kme::cli
