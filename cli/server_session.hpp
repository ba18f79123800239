// The kme commands that talk to a kme-server share these: --server / --timeout, a connected and
// greeted session whose failures end the command with the server's words, --take-control.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "cli_common.hpp"
#include "kme/client/client.hpp"

namespace kme::cli {

extern const char* const take_control_help;

struct ServerOptions {
  std::string server = "127.0.0.1:50000";
  double timeout = 5;  // seconds, connect and each reply
  client::Millis timeout_ms() const;
};

// --server and --timeout; with `several`, --server may be given more than once (into *several)
void add_server_options(CLI::App* sub, ServerOptions& o, std::vector<std::string>* several = nullptr);

struct Session {
  client::Endpoint endpoint;
  client::Connection connection;
  client::ServerInfo info;
  client::Millis timeout{5000};
  std::string where() const { return endpoint.to_string(); }
  // "kme: 127.0.0.1:50000: <what the error says>"
  [[noreturn]] void fail_with(const client::Error& e, const std::string& doing = "") const;
};

// connects and says hello; fails (exit 1) naming the server when it cannot
std::unique_ptr<Session> open_session(const ServerOptions& o, const std::string& client_name);
void take_control_if(Session& s, bool take);

// while alive, SIGINT and SIGTERM are caught instead of killing the program (no SA_RESTART, so a
// wait returns early): caught_signal() says which came (0: none)
class SignalGuard {
 public:
  SignalGuard();
  ~SignalGuard();
  SignalGuard(const SignalGuard&) = delete;
  SignalGuard& operator=(const SignalGuard&) = delete;

 private:
  struct Saved;
  std::unique_ptr<Saved> saved_;
};
int caught_signal();

// "a, b, c, ..." (at most `max` names)
std::string joined(const std::vector<std::string>& names, std::size_t max = 8);

}  // namespace kme::cli
