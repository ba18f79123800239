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

#include "kme/runtime/control_loop.hpp"
#include "kme/server/net/external_peer.hpp"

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

  // resource caps (docs/protocol.md, Limits): what one client, or many, can make the server hold
  int max_sessions = 64;              // connections at once; one more is answered error 429 and closed
  int max_sessions_per_address = 32;  // from one remote address (the same error); see session_cap_for_address
  std::size_t max_uploaded_poses = 100000;      // motion_add poses kept across all sessions (507)
  std::size_t max_queued_plays_total = 100000;  // original-dialect plays waiting across sessions (507)
  // when the server is full, a session not in control that has sent nothing for this long is
  // closed (error 408) to make room for a new connection
  double evict_idle_s = 3;
  // an extended session not in control that sends nothing for this long is closed (error 408);
  // 0 = never. The client library sends a heartbeat, so only a dead or hostile client is idle.
  double idle_timeout_s = 600;

  // liveness of the client in control (docs/protocol.md, Heartbeat): once an extended session has
  // sent `heartbeat` (or always, with require_heartbeat), a silence longer than this while a motion
  // runs or the target moves makes the robot hold, with an event saying why. 0 = off.
  double heartbeat_timeout_s = 0.5;
  bool require_heartbeat = false;

  // who may command (docs/protocol.md, Access): with a token, only extended sessions whose hello
  // carried it (hello%1%<name>%token=<token>); original-dialect sessions only with allow_original
  std::string token;  // "" = none: anyone connected may command (then listen only on loopback)
  bool allow_original = false;
  // with a token, sessions without it (strangers, and newcomers still to say hello) have their own
  // cap: one more closes the quietest of them (error 408), so they never hold more than this many
  // places; and a session that has not said hello within hello_timeout_s is closed (408), unless
  // allow_original lets the original dialect (which never says hello) in. 0 = no deadline.
  int max_strangers = 16;
  double hello_timeout_s = 5;
};

// true for 127.0.0.0/8 and ::1 (and ::ffff:127.x): a listener only this machine can reach
bool is_loopback_address(const std::string& address);
// the most sessions a peer at `address` may hold at once: max_sessions_per_address for a remote
// peer; a loopback peer shares its address with every client of this machine (and every ssh
// tunnel to it), so a per-address cap would only split this machine's own slots: max_sessions
int session_cap_for_address(const NetOptions& options, const std::string& address);
// raises the soft limit of open files towards `wanted` (within the hard limit); false and a
// warning saying what to do when the hard limit is lower
bool ensure_file_limit(std::size_t wanted, std::string* warning);
// reads a token from a file (trimmed, 8..256 printable bytes without '%'); "" and *error when not
std::string read_token_file(const std::string& path, std::string* error, std::string* warning);
bool valid_token(const std::string& token, std::string* error);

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

  // a controller beside the TCP sessions (the DDS bridge), polled every tick from run() on; one
  // at most, attached before run()
  void attach(std::unique_ptr<ExternalPeer> peer, ExternalPeerOptions options);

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
