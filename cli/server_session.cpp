// The kme commands that talk to a kme-server: options, connecting, failing with the server's words.
#include "server_session.hpp"

#include <algorithm>
#include <csignal>

namespace kme::cli {

using client::Connection;
using client::Millis;

namespace {

const char* const server_help =
    "the kme-server to talk to: HOST:PORT, HOST or :PORT ([::1]:PORT for IPv6; port 50000 if none); default "
    "127.0.0.1:50000";

}  // namespace

const char* const take_control_help =
    "take control of the robot from the client that has it (without this, a robot controlled by another "
    "client is refused)";

// ---- options and connecting ---------------------------------------------------------------

client::Millis ServerOptions::timeout_ms() const {
  // a timeout beyond a year is a year: never cast a double that does not fit
  return client::Millis(static_cast<long long>(std::min(timeout, 365.0 * 86400) * 1000));
}

void add_server_options(CLI::App* sub, ServerOptions& o, std::vector<std::string>* several) {
  if (several)
    sub->add_option("-s,--server", *several,
                    std::string(server_help) + "; give it again for more servers: the motion starts on all at one "
                    "agreed time (a fleet, docs/protocol.md)")
        ->option_text("HOST:PORT");
  else
    sub->add_option("-s,--server", o.server, server_help)->option_text("HOST:PORT");
  sub->add_option("--timeout", o.timeout, "seconds to wait for the server to connect and to answer each request (default 5)")
      ->check(positive_factor_validator())
      ->option_text("S")
      ;
}

void Session::fail_with(const client::Error& e, const std::string& doing) const {
  std::string text = e.message();
  if (e.kind == client::Error::Kind::server && e.code == protocol::not_in_control) {
    // the server's hint names the protocol request; a kme user has an option for it
    std::string t = e.text;
    if (auto at = t.find(" (send take_control)"); at != std::string::npos) t.erase(at, 20);
    text = t + "; say --take-control to take it over (error 403)";
  }
  fail(where() + ": " + (doing.empty() ? "" : doing + ": ") + text);
}

std::unique_ptr<Session> open_session(const ServerOptions& o, const std::string& client_name) {
  auto s = std::make_unique<Session>();
  std::string error;
  auto endpoint = client::parse_endpoint(o.server, &error);
  if (!endpoint) fail("--server: " + error, exit_usage);
  s->endpoint = *endpoint;
  s->timeout = o.timeout_ms();
  if (auto c = s->connection.connect(*endpoint, s->timeout); !c) {
    std::string text = "cannot connect to " + s->where() + ": " + c.error().message();
    if (c.error().text == "connection refused") text += " (is kme-server running?)";
    fail(text);
  }
  auto hello = s->connection.hello(client_name, s->timeout);
  if (!hello) s->fail_with(hello.error(), "hello");
  s->info = *hello;
  return s;
}

void take_control_if(Session& s, bool take) {
  if (!take) return;
  if (auto t = s.connection.take_control(s.timeout); !t) s.fail_with(t.error(), "take_control");
}

std::string joined(const std::vector<std::string>& names, std::size_t max) {
  std::string out;
  for (std::size_t i = 0; i < names.size() && i < max; ++i) out += (i ? ", " : "") + names[i];
  if (names.size() > max) out += ", ...";
  return out;
}

// ---- Ctrl-C ---------------------------------------------------------------------------------

namespace {
volatile std::sig_atomic_t g_signal = 0;
extern "C" void on_signal(int signal) { g_signal = signal; }
}  // namespace

struct SignalGuard::Saved {
  struct sigaction old_int {}, old_term {};
};

SignalGuard::SignalGuard() : saved_(std::make_unique<Saved>()) {
  g_signal = 0;
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;
  sigaction(SIGINT, &sa, &saved_->old_int);
  sigaction(SIGTERM, &sa, &saved_->old_term);
}

SignalGuard::~SignalGuard() {
  sigaction(SIGINT, &saved_->old_int, nullptr);
  sigaction(SIGTERM, &saved_->old_term, nullptr);
}

int caught_signal() { return g_signal; }

}  // namespace kme::cli
