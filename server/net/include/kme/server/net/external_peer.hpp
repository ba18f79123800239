// A controller of the robot that is not a TCP session: kme-server's DDS bridge (ROS 2 topics).
// The network thread polls it every tick (10 ms) with the loop's snapshot; it publishes what it
// likes and commands the robot under the control rules every client obeys (docs/protocol.md,
// Control), holding control under its own name (`control%dds`, `event%control%holder%dds`).
#pragma once

#include <string>

#include "kme/runtime/control_loop.hpp"

namespace kme::server {

class ExternalPeer {
 public:
  // what a peer may do, on the network thread only
  class Host {
   public:
    virtual ControlLoop& loop() = 0;
    // may the peer command the robot now? true when it holds control, or takes it (control free
    // and the server lets the peer take it); else false and *why ("client 3 controls the robot")
    virtual bool may_command(std::string* why) = 0;
    virtual void tell(const std::string& event) = 0;  // an event line to every extended session
    virtual void log(const std::string& line) = 0;    // kme-server's log (stderr)

   protected:
    ~Host() = default;
  };

  virtual ~ExternalPeer() = default;
  // each tick; never blocks
  virtual void poll(const Snapshot& snapshot, Host& host) = 0;
};

// how NetServer lets a peer in: its name in control events, whether it takes control when nobody
// holds it (else only once a client hands it over with give_control%<name>), and what to tell a
// user about that when it is refused
struct ExternalPeerOptions {
  std::string name = "dds";
  bool takes_free_control = false;
  std::string how_to_allow;  // "start kme-server with --dds-control, or send give_control%dds"
};

}  // namespace kme::server
