// The listener, the control rule and the server's life cycle.
#include <csignal>
#include <iostream>

#include "net_internal.hpp"

namespace kme::server {

NetServer::Impl::Impl(ControlLoop& l, NetOptions o) : loop(l), options(std::move(o)) {}

void NetServer::Impl::log(const std::string& line) const {
  if (options.log) std::cerr << "kme-server: " << line << std::endl;
}

Session* NetServer::Impl::find(int id) {
  auto it = sessions.find(id);
  return it == sessions.end() ? nullptr : it->second.get();
}

void NetServer::Impl::accept() {
  acceptor.async_accept([this](std::error_code ec, asio::ip::tcp::socket socket) {
    if (stopping) return;
    if (!ec) {
      // the caps: a connection beyond them is told why and closed at once (limits.cpp)
      std::error_code peer_error;
      const auto remote = socket.remote_endpoint(peer_error);
      std::string why;
      if (!make_room(peer_error ? std::string("?") : remote.address().to_string(), &why)) {
        refuse(std::move(socket), protocol::error_line(protocol::too_many_sessions, why));
        accept();
        return;
      }
      int id = next_id++;
      auto s = std::make_shared<Session>(*this, std::move(socket), id);
      sessions[id] = s;
      log("client " + std::to_string(id) + " connected from " + s->peer);
      s->start();
      accept();
    } else if (ec != asio::error::operation_aborted) {
      // e.g. out of file descriptors: try again a little later rather than spin
      log("accept failed: " + ec.message());
      accept_retry.expires_after(std::chrono::milliseconds(100));
      accept_retry.async_wait([this](std::error_code e) {
        if (!e && !stopping) accept();
      });
    }
  });
}

void NetServer::Impl::session_closed(Session& s, const std::string& why) {
  log("client " + std::to_string(s.id) + " disconnected (" + why + ")");
  const bool big = s.uploaded.poses.size() + s.play_queue.size() > 1000;
  s.clear_plays();
  s.clear_upload();
  // its behaviour ends with it, unless it was started detached (then it runs on, owned by none)
  if (behaviour && behaviour_owner == s.id) {
    if (behaviour_detached) behaviour_owner = 0;
    else stop_behaviour("its client disconnected");
  }
  if (controller == s.id) {
    loop.enter_safe_state();  // holds; releases after the hold time where the backend says so
    controller = 0;
    log("client " + std::to_string(s.id) + " was in control: " + loop.safe_state().describe() + "; control is free");
    tell_control(s.id, 0, "event%control%free");
  }
  // the session may still be referenced by a pending handler: erase last
  auto keep = sessions[s.id];
  sessions.erase(s.id);
  if (big) trim_memory();
}

bool NetServer::Impl::may_command(Session& s, protocol::Error* error) {
  if (!may_control(s, error)) return false;
  if (controller == s.id) return true;
  if (controller == 0 || !s.extended) {
    take_control(s);
    return true;
  }
  if (error) *error = {protocol::not_in_control, holder_text(controller) + " controls the robot (send take_control)"};
  return false;
}

void NetServer::Impl::take_control(Session& s) {
  if (controller == s.id) return;
  int previous = controller;
  controller = s.id;
  // the previous holder's queued plays are dropped (a pose in progress ends as a motion would:
  // taking control does not stop it)
  if (Session* p = find(previous)) p->clear_plays();
  if (previous != 0) {
    log("client " + std::to_string(s.id) + " took control from " + holder_text(previous));
    if (Session* p = find(previous); p && p->extended) p->send("event%control%lost%" + std::to_string(s.id));
  } else {
    log("client " + std::to_string(s.id) + " has control");
  }
  // the others learn who holds control now (the previous holder was told above)
  tell_control(s.id, previous, "event%control%holder%" + std::to_string(s.id));
}

void NetServer::Impl::tell_control(int skip, int skip_too, const std::string& event) {
  if (stopping) return;
  // copy: a send may close a session, which erases it from `sessions`
  std::vector<std::shared_ptr<Session>> others;
  for (auto& [id, p] : sessions)
    if (id != skip && id != skip_too && p->extended) others.push_back(p);
  for (auto& p : others) p->send(event);
}

void NetServer::Impl::release_control(Session& s) {
  if (controller != s.id) return;
  s.clear_plays();
  loop.hold();
  controller = 0;
  log("client " + std::to_string(s.id) + " released control: holding the pose");
  tell_control(s.id, 0, "event%control%free");
}

void NetServer::Impl::start_ticks() {
  next_tick = Clock::now() + std::chrono::milliseconds(10);
  timer.expires_at(next_tick);
  timer.async_wait([this](std::error_code ec) {
    if (ec || stopping) return;
    tick();
    start_ticks();
  });
}

void NetServer::Impl::shutdown() {
  if (stopping) return;
  stopping = true;
  std::error_code ec;
  acceptor.close(ec);
  timer.cancel();
  accept_retry.cancel();
  if (signals) signals->cancel(ec);
  auto all = sessions;  // close() erases from sessions
  for (auto& [id, s] : all) s->close("server stopping");
  io.stop();
}

NetServer::NetServer(ControlLoop& loop, NetOptions options)
    : impl_(std::make_unique<Impl>(loop, std::move(options))) {}

NetServer::~NetServer() = default;

bool NetServer::bind(std::string* error) {
  auto& d = *impl_;
  std::error_code ec;
  auto address = asio::ip::make_address(d.options.listen, ec);
  if (ec) {
    if (error) *error = "bad listen address '" + d.options.listen + "': " + ec.message();
    return false;
  }
  int tries = d.options.port_tries < 1 ? 1 : d.options.port_tries;
  int first = d.options.port, last = first;
  for (int i = 0; i < tries; ++i) {
    int port = first + i;
    if (port < 1 || port > 65535) break;
    last = port;
    asio::ip::tcp::endpoint endpoint(address, static_cast<unsigned short>(port));
    d.acceptor.open(endpoint.protocol(), ec);
    if (ec) {
      if (error) *error = "cannot open a socket: " + ec.message();
      return false;
    }
    // lets a restarted server take its port while old connections linger in TIME_WAIT; a port with
    // a listener on it stays taken
    d.acceptor.set_option(asio::socket_base::reuse_address(true), ec);
    d.acceptor.bind(endpoint, ec);
    if (!ec) d.acceptor.listen(asio::socket_base::max_listen_connections, ec);
    if (!ec) {
      d.bound_port = port;
      return true;
    }
    std::error_code ignored;
    d.acceptor.close(ignored);
  }
  if (error)
    *error = "no free port in " + std::to_string(first) + ".." + std::to_string(last) + " on " + d.options.listen +
             " (another server running? use --port)";
  return false;
}

int NetServer::port() const { return impl_->bound_port; }

std::string NetServer::address() const { return impl_->options.listen + ":" + std::to_string(impl_->bound_port); }

void NetServer::catch_signals() {
  auto& d = *impl_;
  if (d.signals) return;
  d.signals.emplace(d.io, SIGINT, SIGTERM);
  d.signals->async_wait([&d](std::error_code ec, int signal) {
    if (ec) return;
    d.stop_signal = signal;
    d.log(std::string("got ") + (signal == SIGINT ? "SIGINT" : "SIGTERM") + ": stopping");
    d.shutdown();
  });
}

int NetServer::run() {
  auto& d = *impl_;
  auto s = d.loop.snapshot();
  d.seen_buttons = s.button_count;
  d.seen_ends = s.end_count;
  d.seen_faults = s.fault_count;
  d.accept();
  d.start_ticks();
  d.io.run();
  return d.stop_signal;
}

void NetServer::stop() {
  asio::post(impl_->io, [d = impl_.get()] { d->shutdown(); });
}

}  // namespace kme::server
