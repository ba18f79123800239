// What the sessions may hold together (docs/protocol.md, Limits): the session caps, with room made
// by closing an idle observer; the idle timeout; memory given back after a big session.
#include <algorithm>

#include <sys/resource.h>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include "net_internal.hpp"

namespace kme::server {

namespace {

double seconds_between(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

}  // namespace

int session_cap_for_address(const NetOptions& options, const std::string& address) {
  return is_loopback_address(address) ? options.max_sessions : options.max_sessions_per_address;
}

bool ensure_file_limit(std::size_t wanted, std::string* warning) {
  rlimit files{};
  if (getrlimit(RLIMIT_NOFILE, &files) != 0) return true;  // nothing known, nothing to say
  const auto want = static_cast<rlim_t>(wanted);
  if (files.rlim_cur != RLIM_INFINITY && files.rlim_cur < want) {
    files.rlim_cur = files.rlim_max == RLIM_INFINITY ? want : std::min(want, files.rlim_max);
    setrlimit(RLIMIT_NOFILE, &files);
    getrlimit(RLIMIT_NOFILE, &files);
  }
  if (files.rlim_cur == RLIM_INFINITY || files.rlim_cur >= want) return true;
  *warning = "only " + std::to_string(files.rlim_cur) + " open files are allowed (ulimit -n), fewer than the " +
             std::to_string(wanted) + " the session caps need; connections beyond it wait in the listen queue "
             "(raise the limit, e.g. ulimit -n " + std::to_string(wanted) + ", or lower --max-sessions)";
  return false;
}

bool NetServer::Impl::make_room(const std::string& address, std::string* why) {
  const auto now = Clock::now();
  // sessions that count (closing ones do not), and the quietest observer, overall and from this address.
  // With a token, a session without it (a stranger, or one still to say hello) makes room however
  // busy it is, the quietest first: strangers cannot keep the token's holders out by talking, and a
  // newcomer (perhaps a holder, who says hello next) always gets in. Holders and the controller
  // are never closed for room.
  const bool trust = !options.token.empty();
  int total = 0, from_address = 0, strangers = 0;
  Session* quietest = nullptr;
  Session* quietest_here = nullptr;
  for (auto& [id, p] : sessions) {
    if (p->closing()) continue;
    ++total;
    const bool here = p->address == address;
    from_address += here;
    if (id == controller) continue;
    const bool trusted = p->authorised || (!p->extended && options.allow_original);
    strangers += trust && !trusted;
    if (trust ? trusted : seconds_between(p->last_heard, now) < options.evict_idle_s) continue;
    if (!quietest || p->last_heard < quietest->last_heard) quietest = p.get();
    if (here && (!quietest_here || p->last_heard < quietest_here->last_heard)) quietest_here = p.get();
  }
  // (a loopback peer's cap is the total: then only the total is full)
  const int address_cap = session_cap_for_address(options, address);
  const bool address_full = address_cap < options.max_sessions && from_address >= address_cap;
  const bool server_full = total >= options.max_sessions;
  // the newcomer is a stranger until its hello carries the token: strangers have their own cap
  const bool strangers_full = trust && strangers >= options.max_strangers;
  if (!address_full && !server_full && !strangers_full) return true;
  // one eviction frees one slot of every kind when the observer is from this address
  Session* victim = address_full ? quietest_here : quietest;
  if (!victim) {
    *why = address_full ? std::to_string(from_address) + " sessions from " + address + " are open, the most kme-server "
                              "allows from one address (--max-sessions-per-address); none is idle"
                        : std::to_string(total) + " sessions are open, the most kme-server allows (--max-sessions); none "
                              "is idle";
    return false;
  }
  if (trust && !victim->authorised)
    victim->close_with_error(protocol::idle, "closed to make room for a new connection: the server is full, and this "
                                             "session has no token (sessions with one keep their place)");
  else
    victim->close_with_error(protocol::idle, "closed to make room for a new connection: this session has sent "
                                             "nothing for " + seconds_text(seconds_between(victim->last_heard, now)) +
                                             " s and the server is full");
  return true;
}

void NetServer::Impl::refuse(asio::ip::tcp::socket socket, const std::string& line) {
  // one line (ending as the original dialect expects, since the peer has said nothing), then closed;
  // the socket and the text live until the write ends
  auto peer = std::make_shared<asio::ip::tcp::socket>(std::move(socket));
  auto text = std::make_shared<std::string>(line + "\n" + '\0');
  asio::async_write(*peer, asio::buffer(*text), [peer, text](std::error_code, std::size_t) {
    std::error_code ec;
    peer->shutdown(asio::ip::tcp::socket::shutdown_both, ec);
    peer->close(ec);
  });
  ++refused;
  const auto now = Clock::now();
  if (now - refused_logged >= std::chrono::seconds(1)) {
    refused_logged = now;
    log("refused " + std::to_string(refused) + " connection(s) so far: " + line);
  }
}

void NetServer::Impl::close_idle(Clock::time_point now) {
  if (now < next_idle_check) return;
  next_idle_check = now + std::chrono::seconds(1);
  std::vector<std::shared_ptr<Session>> idle, stuck, unintroduced;
  for (auto& [id, p] : sessions) {
    // a session told to close whose peer does not read its last line: closed now
    if (p->closing() && !p->closed() && now - p->closing_since() > std::chrono::seconds(2)) stuck.push_back(p);
    // with a token, a session that has not said hello in time (the original dialect never does:
    // exempt only when allowed in)
    if (!options.token.empty() && options.hello_timeout_s > 0 && !p->closing() && !p->extended &&
        !options.allow_original && seconds_between(p->connected_at, now) >= options.hello_timeout_s)
      unintroduced.push_back(p);
    if (options.idle_timeout_s <= 0 || p->closing() || id == controller || !p->extended) continue;
    if (seconds_between(p->last_heard, now) >= options.idle_timeout_s) idle.push_back(p);
  }
  for (auto& p : idle)
    p->close_with_error(protocol::idle, "idle: nothing received for " + seconds_text(options.idle_timeout_s) +
                                            " s (kme-server --idle-timeout); closing");
  for (auto& p : unintroduced)
    p->close_with_error(protocol::idle, "no hello within " + seconds_text(options.hello_timeout_s) +
                                            " s: this server has a token, every client must say hello%1%<name>"
                                            "%token=<token> first (kme-server --hello-timeout); closing");
  for (auto& p : stuck) p->close("its peer does not read");
}

void NetServer::Impl::trim_memory() {
#if defined(__GLIBC__)
  // freed poses sit in malloc's arenas; give the pages back so RSS falls when big sessions leave
  malloc_trim(0);
#endif
}

}  // namespace kme::server
