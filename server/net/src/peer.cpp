// The controller beside the sessions (the DDS bridge): how it holds control, how a client hands
// control to it, and what it may do each tick (docs/protocol.md, Control).
#include "kme/numbers.hpp"
#include "net_internal.hpp"

namespace kme::server {

using protocol::Error;
using protocol::Message;

namespace {

// what the peer reaches of the server, on the network thread
class PeerHost final : public ExternalPeer::Host {
 public:
  explicit PeerHost(NetServer::Impl& server) : server_(server) {}
  ControlLoop& loop() override { return server_.loop; }
  bool may_command(std::string* why) override { return server_.peer_may_command(why); }
  void tell(const std::string& event) override { server_.tell_all(event); }
  void log(const std::string& line) override { server_.log(line); }

 private:
  NetServer::Impl& server_;
};

}  // namespace

std::string NetServer::Impl::holder_text(int holder) const {
  return holder == kPeerController ? peer_options.name : "client " + std::to_string(holder);
}

std::string NetServer::Impl::holder_word(int holder) const {
  return holder == kPeerController ? peer_options.name : std::to_string(holder);
}

bool NetServer::Impl::peer_may_command(std::string* why) {
  if (controller == kPeerController) return true;
  if (seen_failure) {
    if (why) *why = "the robot backend failed; restart kme-server";
    return false;
  }
  if (controller != 0) {
    if (why) *why = holder_text(controller) + " controls the robot";
    return false;
  }
  if (!peer_options.takes_free_control) {
    if (why) *why = "nobody handed control to " + peer_options.name + " (" + peer_options.how_to_allow + ")";
    return false;
  }
  controller = kPeerController;
  log(peer_options.name + " has control");
  tell_control(0, 0, "event%control%holder%" + peer_options.name);
  return true;
}

void NetServer::Impl::give_control_to_peer(Session& from) {
  if (from.id == controller) from.clear_plays();
  loop.hold();
  controller = kPeerController;
  log("client " + std::to_string(from.id) + " handed control to " + peer_options.name + ": holding the pose until it commands");
  tell_control(from.id, 0, "event%control%holder%" + peer_options.name);
}

void Session::cmd_give_control(const Message& m) {
  if (!expect_fields(m, 1, 1, "give_control%<name> (" + server_.peer_options.name + ")")) return;
  if (!server_.peer || m.fields[0] != server_.peer_options.name)
    return reply_error(protocol::conflict, "no controller named '" + excerpt(m.fields[0]) + "' here" +
                                               (server_.peer ? " (this server has " + server_.peer_options.name + ")"
                                                             : " (kme-server runs without --dds)"));
  if (Error e; !server_.may_control(*this, &e)) return reply_error(e);
  // only the holder gives control away, or anyone while it is free
  if (server_.controller != id && server_.controller != 0 && server_.controller != NetServer::Impl::kPeerController)
    return reply_error(protocol::not_in_control,
                       server_.holder_text(server_.controller) + " controls the robot (send take_control first)");
  if (server_.controller != NetServer::Impl::kPeerController) server_.give_control_to_peer(*this);
  send("ok%give_control");
}

void NetServer::attach(std::unique_ptr<ExternalPeer> peer, ExternalPeerOptions options) {
  impl_->peer = std::move(peer);
  impl_->peer_options = std::move(options);
}

void NetServer::Impl::poll_peer(const Snapshot& s) {
  if (!peer || stopping) return;
  PeerHost host(*this);
  peer->poll(s, host);
}

}  // namespace kme::server
