#include "kme/server/dds_discovery.hpp"

#include <algorithm>
#include <chrono>
#include <thread>

#include <dds/dds.h>

#include "kme/server/dds_bridge.hpp"
#include "kme/server/dds_wire.hpp"
#include "ros2_messages.h"

namespace kme::server {

std::vector<std::string> discover_servers(int domain, double seconds, std::string* error) {
  std::vector<std::string> found;
  const dds_entity_t participant = dds_create_participant(static_cast<dds_domainid_t>(domain), nullptr, nullptr);
  if (participant < 0) {
    if (error) *error = "cannot join DDS domain " + std::to_string(domain) + ": " + dds_strretcode(participant);
    return found;
  }
  const dds_entity_t topic = dds_create_topic(participant, &std_msgs_msg_dds__String__desc, kServersTopic,
                                              nullptr, nullptr);
  dds_qos_t* q = dds_wire::announcement_qos(true);
  const dds_entity_t reader = topic < 0 ? topic : dds_create_reader(participant, topic, q, nullptr);
  dds_delete_qos(q);
  if (reader < 0) {
    if (error) *error = std::string("cannot read ") + kServersTopic + ": " + dds_strretcode(reader);
    dds_delete(participant);
    return found;
  }
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < until) {
    void* loaned[16] = {};
    dds_sample_info_t info[16];
    const dds_return_t n = dds_take(reader, loaned, info, 16, 16);
    for (dds_return_t i = 0; i < n; ++i) {
      if (!info[i].valid_data) continue;
      const auto* text = static_cast<const std_msgs_msg_dds__String_*>(loaned[i]);
      const std::string address = announced_address(text->data ? text->data : "");
      if (!address.empty() && std::find(found.begin(), found.end(), address) == found.end()) found.push_back(address);
    }
    if (n > 0) dds_return_loan(reader, loaned, n);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  dds_delete(participant);
  return found;
}

}  // namespace kme::server
