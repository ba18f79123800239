// kme-server's network side: a TCP listener whose sessions speak the wire protocol
// (docs/protocol.md) and drive one ControlLoop.
//
// Threads: run() serves every session on the calling thread (one asio io_context); the control
// loop runs in its own thread and is only reached through its thread-safe commands and
// snapshot(), which this side polls every 10 ms for events.
#pragma once

#include <cstddef>
#include <memory>
#include <string>

#include "kme/server/control_loop.hpp"

namespace kme::server {

struct NetOptions {
  std::string listen = "127.0.0.1";
  int port = 50000;       // first port tried
  int port_tries = 10;    // ports tried from `port` upward
  std::string version = "0";  // server version in the hello reply
  std::string backend;    // backend name for `status`
  double rate_hz = 100;   // control rate for `status`
  // a session whose unsent output exceeds this is disconnected (it does not read)
  std::size_t max_queued_bytes = 1 << 20;
  // above this much unsent output, periodic lines (pose/sensor streams, idle poses) are skipped:
  // a newer one follows anyway
  std::size_t stream_skip_bytes = 64 << 10;
  bool log = true;        // one line per connect/disconnect/control change/error on stderr
};

class NetServer {
 public:
  NetServer(ControlLoop& loop, NetOptions options);
  ~NetServer();
  NetServer(const NetServer&) = delete;
  NetServer& operator=(const NetServer&) = delete;

  // bind and listen on the first free port of options.port .. port + port_tries - 1; false and a
  // message ("no free port in 50000..50009 on 127.0.0.1 (...)") when none is free
  bool bind(std::string* error);
  int port() const;
  std::string address() const;  // "127.0.0.1:50000"

  // from now on SIGINT and SIGTERM stop run() (call before announcing the port)
  void catch_signals();
  // serve until stop() or a caught signal; returns the signal number that ended it, or 0
  int run();
  // thread-safe; run() returns soon after
  void stop();

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace kme::server
