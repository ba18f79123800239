#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>

#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include "kme/client/client.hpp"
#include "kme/numbers.hpp"

namespace kme::client {

namespace {

using Clock = std::chrono::steady_clock;

int remaining_ms(Clock::time_point deadline) {
  auto left = std::chrono::duration_cast<Millis>(deadline - Clock::now()).count();
  if (left <= 0) return 0;
  return left > 1000000000 ? 1000000000 : static_cast<int>(left);
}

Clock::time_point deadline_after(Millis timeout) {
  if (timeout.count() < 0) timeout = Millis(0);
  // a huge timeout must not overflow the clock
  if (timeout > Millis(std::int64_t(1) << 40)) timeout = Millis(std::int64_t(1) << 40);
  return Clock::now() + timeout;
}

// "0.5", "2", "1.25"
std::string human(double seconds) {
  std::string s = format_fixed(seconds, 3);
  while (s.back() == '0') s.pop_back();
  if (s.back() == '.') s.pop_back();
  return s;
}

std::string seconds_text(Millis timeout) { return human(static_cast<double>(timeout.count()) / 1000.0); }

// "connection refused", "network is unreachable", …
std::string errno_text(int err) {
  if (err == ECONNREFUSED) return "connection refused";
  if (err == ETIMEDOUT) return "timed out";
  if (err == ECONNRESET) return "connection reset by the server";
  if (err == EPIPE) return "the server closed the connection";
  std::string s = std::strerror(err);
  if (!s.empty()) s[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(s[0])));
  return s;
}

Error make_error(Error::Kind kind, std::string text, int code = 0) {
  Error e;
  e.kind = kind;
  e.code = code;
  e.text = std::move(text);
  return e;
}

Error server_error(const protocol::Message& m) { return make_error(Error::Kind::server, m.error_text, m.error_code); }

// a field a request carries (a name): no separators, no line ends
bool clean_field(const std::string& s) {
  if (s.empty()) return false;
  for (char c : s)
    if (c == '%' || c == '\n' || c == '\r' || c == '\0') return false;
  return true;
}

std::string number(double v) { return format_double(v); }

std::string reply_text(const protocol::Message& m) {
  if (m.is_error) return "error " + std::to_string(m.error_code) + " " + m.error_text;
  return excerpt(protocol::join(m.word, m.fields), 60);
}

}  // namespace

// ---- Error ----------------------------------------------------------------------------------

std::string Error::message() const {
  if (kind == Kind::server) return text + " (error " + std::to_string(code) + ")";
  return text;
}

// ---- Endpoint -------------------------------------------------------------------------------

std::string Endpoint::to_string() const {
  if (host.find(':') != std::string::npos) return "[" + host + "]:" + std::to_string(port);
  return host + ":" + std::to_string(port);
}

std::optional<Endpoint> parse_endpoint(std::string_view text, std::string* error, int fallback_port) {
  auto fail = [&](const std::string& why) -> std::optional<Endpoint> {
    if (error) *error = why;
    return std::nullopt;
  };
  auto parse_port = [&](std::string_view p, int* out) {
    if (p.empty() || p.size() > 5) return false;
    int v = 0;
    for (char c : p) {
      if (c < '0' || c > '9') return false;
      v = v * 10 + (c - '0');
    }
    if (v < 1 || v > 65535) return false;
    *out = v;
    return true;
  };
  while (!text.empty() && text.front() == ' ') text.remove_prefix(1);
  while (!text.empty() && text.back() == ' ') text.remove_suffix(1);
  if (text.empty()) return fail("empty address (use HOST:PORT, e.g. 127.0.0.1:50000)");
  Endpoint e;
  e.port = fallback_port;
  std::string_view port_text;
  bool has_port = false;
  if (text.front() == '[') {
    auto close = text.find(']');
    if (close == std::string_view::npos) return fail("'" + excerpt(text) + "': missing ']' after the IPv6 address");
    e.host = std::string(text.substr(1, close - 1));
    auto rest = text.substr(close + 1);
    if (!rest.empty()) {
      if (rest.front() != ':') return fail("'" + excerpt(text) + "': expected ':PORT' after ']'");
      port_text = rest.substr(1);
      has_port = true;
    }
    if (e.host.empty()) return fail("'" + excerpt(text) + "': empty IPv6 address");
  } else {
    auto first = text.find(':');
    auto last = text.rfind(':');
    if (first == std::string_view::npos) {
      // "50001" alone is a port on this machine
      int p = 0;
      if (parse_port(text, &p)) {
        e.host = "127.0.0.1";
        e.port = p;
        return e;
      }
      e.host = std::string(text);
    } else if (first != last) {
      e.host = std::string(text);  // a bare IPv6 address: "::1"
    } else {
      e.host = first == 0 ? "127.0.0.1" : std::string(text.substr(0, first));
      port_text = text.substr(first + 1);
      has_port = true;
    }
  }
  if (has_port && !parse_port(port_text, &e.port))
    return fail("'" + excerpt(text) + "': the port must be a number from 1 to 65535");
  for (char c : e.host)
    if (static_cast<unsigned char>(c) <= ' ' || c == '/' || c == '%')
      return fail("'" + excerpt(text) + "' is not a host name or address");
  return e;
}

// ---- events ---------------------------------------------------------------------------------

std::string event_kind(const protocol::Message& m) {
  if (m.word != "event" || m.fields.empty()) return {};
  return m.fields[0];
}

std::optional<ProgressEvent> as_progress(const protocol::Message& m) {
  if (event_kind(m) != "progress" || m.fields.size() < 4) return std::nullopt;
  auto pose = parse_double(m.fields[1]);
  auto elapsed = parse_double(m.fields[2]);
  auto duration = parse_double(m.fields[3]);
  if (!pose || !elapsed || !duration || !std::isfinite(*pose) || !std::isfinite(*elapsed) ||
      !std::isfinite(*duration))
    return std::nullopt;
  return ProgressEvent{static_cast<int>(*pose), *elapsed, *duration};
}

std::optional<std::string> as_done(const protocol::Message& m) {
  if (event_kind(m) != "done" || m.fields.size() < 2) return std::nullopt;
  return m.fields[1];
}

std::optional<Sensors> parse_named_values(const std::vector<std::string>& fields, std::size_t first) {
  Sensors out;
  for (std::size_t i = first; i < fields.size(); ++i) {
    const auto& f = fields[i];
    if (f.empty()) continue;
    auto eq = f.find('=');
    if (eq == std::string::npos || eq == 0) return std::nullopt;
    auto v = parse_double(std::string_view(f).substr(eq + 1));
    if (!v) return std::nullopt;
    out.emplace_back(f.substr(0, eq), *v);
  }
  return out;
}

// ---- Connection: plumbing -------------------------------------------------------------------

Connection::~Connection() { close(); }

Connection::Connection(Connection&& other) noexcept { *this = std::move(other); }

Connection& Connection::operator=(Connection&& other) noexcept {
  if (this == &other) return *this;
  close();
  fd_ = other.fd_;
  other.fd_ = -1;
  extended_ = other.extended_;
  lost_text_ = std::move(other.lost_text_);
  framer_ = std::move(other.framer_);
  info_ = std::move(other.info_);
  outstanding_ = std::move(other.outstanding_);
  replies_ = std::move(other.replies_);
  next_id_ = other.next_id_;
  events_ = std::move(other.events_);
  dropped_events_ = other.dropped_events_;
  dropped_errors_ = other.dropped_errors_;
  last_dropped_error_ = std::move(other.last_dropped_error_);
  ping_counter_ = other.ping_counter_;
  return *this;
}

void Connection::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  extended_ = false;
  framer_ = protocol::LineFramer();
  outstanding_.clear();
  replies_.clear();
  lost_text_.clear();
}

void Connection::disconnect() {
  if (fd_ >= 0 && lost_text_.empty()) {
    // best effort, briefly: the server closes the connection itself
    write_all("disconnect\n", deadline_after(Millis(500)));
  }
  close();
}

Error Connection::lost_error() const {
  if (fd_ < 0 && lost_text_.empty()) return make_error(Error::Kind::lost, "not connected");
  return make_error(Error::Kind::lost, "connection lost: " + (lost_text_.empty() ? "closed" : lost_text_));
}

Status Connection::connect(const std::string& host, int port, Millis timeout) {
  close();
  events_.clear();
  info_ = {};
  if (port < 1 || port > 65535) return make_error(Error::Kind::invalid, "port " + std::to_string(port) + " is out of range");
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = AI_NUMERICSERV;
  addrinfo* list = nullptr;
  const std::string service = std::to_string(port);
  int rc = ::getaddrinfo(host.c_str(), service.c_str(), &hints, &list);
  if (rc != 0 || !list) {
    std::string why = rc == EAI_NONAME ? "unknown host '" + excerpt(host) + "'" : std::string(gai_strerror(rc));
    return make_error(Error::Kind::connect, why);
  }
  const auto deadline = deadline_after(timeout);
  std::string last = "no address";
  bool refused = false;
  for (addrinfo* a = list; a; a = a->ai_next) {
    int fd = ::socket(a->ai_family, a->ai_socktype | SOCK_CLOEXEC | SOCK_NONBLOCK, a->ai_protocol);
    if (fd < 0) {
      last = errno_text(errno);
      continue;
    }
    int err = 0;
    if (::connect(fd, a->ai_addr, a->ai_addrlen) != 0) {
      err = errno;
      if (err == EINPROGRESS) {
        err = ETIMEDOUT;
        while (true) {
          pollfd p{fd, POLLOUT, 0};
          int n = ::poll(&p, 1, remaining_ms(deadline));
          if (n < 0 && errno == EINTR) continue;
          if (n > 0) {
            socklen_t len = sizeof err;
            if (::getsockopt(fd, SOL_SOCKET, SO_ERROR, &err, &len) != 0) err = errno;
          }
          break;
        }
      }
    }
    if (err != 0) {
      ::close(fd);
      refused = refused || err == ECONNREFUSED;
      last = errno_text(err);
      continue;
    }
    int one = 1;
    ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    fd_ = fd;
    break;
  }
  ::freeaddrinfo(list);
  if (fd_ < 0) {
    // "localhost" may resolve to ::1 first: the refusal there says more than a later timeout
    if (refused && last != "connection refused" && last != "timed out") last = "connection refused";
    return make_error(Error::Kind::connect, last);
  }
  return Done{};
}

bool Connection::read_some(Clock::time_point deadline, bool wait) {
  if (fd_ < 0 || !lost_text_.empty()) return false;
  while (true) {
    pollfd p{fd_, POLLIN, 0};
    int n = ::poll(&p, 1, wait ? remaining_ms(deadline) : 0);
    if (n < 0) {
      if (errno == EINTR) return true;  // the caller looks at its deadline (and its signal flags)
      lost_text_ = errno_text(errno);
      return false;
    }
    if (n == 0) return true;
    char buffer[65536];
    ssize_t got = ::recv(fd_, buffer, sizeof buffer, 0);
    if (got == 0) {
      lost_text_ = "the server closed the connection";
      return false;
    }
    if (got < 0) {
      if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return true;
      lost_text_ = errno_text(errno);
      return false;
    }
    std::vector<protocol::LineFramer::Line> lines;
    framer_.feed(std::string_view(buffer, static_cast<std::size_t>(got)), lines);
    for (auto& l : lines)
      if (!l.overlong) handle_line(std::move(l.text));
    // more may be waiting; take it without blocking
    if (static_cast<std::size_t>(got) < sizeof buffer) return true;
    wait = false;
  }
}

void Connection::handle_line(std::string line) {
  auto m = protocol::parse(line);
  if (m.word.empty() && !m.is_error) return;  // empty line
  if (m.word == "event") {
    if (events_.size() >= max_queued_events) {
      events_.pop_front();
      ++dropped_events_;
    }
    events_.push_back(std::move(m));
    return;
  }
  // the original dialect's unsolicited lines, before hello switched the session over
  if (!extended_ && (m.word == "pose" || m.word == "store")) return;
  if (outstanding_.empty()) return;  // nothing asked: a stray line
  Pending p = outstanding_.front();
  outstanding_.pop_front();
  if (p.wanted) {
    replies_.emplace(p.id, std::move(m));
  } else if (m.is_error) {
    ++dropped_errors_;
    last_dropped_error_ = server_error(m);
  }
}

Status Connection::write_all(const std::string& data, Clock::time_point deadline) {
  if (fd_ < 0 || !lost_text_.empty()) return lost_error();
  std::size_t done = 0;
  while (done < data.size()) {
    ssize_t n = ::send(fd_, data.data() + done, data.size() - done, MSG_NOSIGNAL);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK) {
      lost_text_ = errno_text(errno);
      return lost_error();
    }
    // the send buffer is full: read what the server sends meanwhile (so neither side blocks
    // on the other) until there is room again
    pollfd p{fd_, POLLIN | POLLOUT, 0};
    int r = ::poll(&p, 1, remaining_ms(deadline));
    if (r < 0 && errno == EINTR) continue;
    if (r == 0) {
      // half a line is on the wire: the session cannot go on
      lost_text_ = "the server stopped reading (write timed out)";
      return lost_error();
    }
    if (r > 0 && (p.revents & (POLLIN | POLLHUP | POLLERR)))
      if (!read_some(deadline, false)) return lost_error();
  }
  return Done{};
}

std::uint64_t Connection::enqueue(bool wanted) {
  std::uint64_t id = next_id_++;
  outstanding_.push_back({wanted, id});
  return id;
}

void Connection::abandon(std::uint64_t from_id) {
  for (auto& p : outstanding_)
    if (p.id >= from_id) p.wanted = false;
  for (auto it = replies_.lower_bound(from_id); it != replies_.end();) it = replies_.erase(it);
}

Result<protocol::Message> Connection::await(std::uint64_t id, Clock::time_point deadline, Millis timeout) {
  while (true) {
    if (auto it = replies_.find(id); it != replies_.end()) {
      auto m = std::move(it->second);
      replies_.erase(it);
      return m;
    }
    if (fd_ < 0 || !lost_text_.empty()) return lost_error();
    if (Clock::now() >= deadline) {
      abandon(id);
      return make_error(Error::Kind::timeout, "no reply from the server in " + seconds_text(timeout) + " s (timed out)");
    }
    read_some(deadline, true);
  }
}

Result<protocol::Message> Connection::request(const std::string& line, Millis timeout) {
  if (fd_ < 0 || !lost_text_.empty()) return lost_error();
  if (line.find('\n') != std::string::npos || line.size() + 1 > protocol::max_line_bytes)
    return make_error(Error::Kind::invalid, "a request must be one line of at most 4095 bytes");
  const auto deadline = deadline_after(timeout);
  auto id = enqueue(true);
  if (auto w = write_all(line + "\n", deadline); !w) return w.error();
  return await(id, deadline, timeout);
}

Result<std::vector<protocol::Message>> Connection::request_all(const std::vector<std::string>& lines,
                                                               Millis timeout) {
  if (fd_ < 0 || !lost_text_.empty()) return lost_error();
  for (const auto& l : lines)
    if (l.find('\n') != std::string::npos || l.size() + 1 > protocol::max_line_bytes)
      return make_error(Error::Kind::invalid, "a request must be one line of at most 4095 bytes");
  std::vector<protocol::Message> out;
  out.reserve(lines.size());
  std::vector<std::uint64_t> ids;
  ids.reserve(lines.size());
  std::size_t sent = 0;
  while (out.size() < lines.size()) {
    // top the window up with one write
    if (sent < lines.size() && sent - out.size() < pipeline_window) {
      std::string chunk;
      while (sent < lines.size() && sent - out.size() < pipeline_window) {
        chunk += lines[sent];
        chunk += '\n';
        ids.push_back(enqueue(true));
        ++sent;
      }
      if (auto w = write_all(chunk, deadline_after(timeout)); !w) {
        abandon(ids[out.size()]);
        return w.error();
      }
    }
    auto reply = await(ids[out.size()], deadline_after(timeout), timeout);
    if (!reply) {
      abandon(ids[out.size()]);
      return reply.error();
    }
    out.push_back(std::move(*reply));
  }
  return out;
}

Status Connection::send(const std::string& line) {
  if (fd_ < 0 || !lost_text_.empty()) return lost_error();
  if (line.find('\n') != std::string::npos || line.size() + 1 > protocol::max_line_bytes)
    return make_error(Error::Kind::invalid, "a request must be one line of at most 4095 bytes");
  // take in what has arrived so replies do not pile up in the socket
  read_some(Clock::now(), false);
  enqueue(false);
  return write_all(line + "\n", deadline_after(default_timeout));
}

Result<std::vector<protocol::Message>> Connection::poll_events(Millis timeout) {
  const auto deadline = deadline_after(timeout);
  read_some(deadline, false);
  while (events_.empty() && lost_text_.empty() && fd_ >= 0 && Clock::now() < deadline) read_some(deadline, true);
  if (events_.empty() && (fd_ < 0 || !lost_text_.empty())) return lost_error();
  std::vector<protocol::Message> out(std::make_move_iterator(events_.begin()), std::make_move_iterator(events_.end()));
  events_.clear();
  return out;
}

// ---- Connection: requests -------------------------------------------------------------------

Result<ServerInfo> Connection::hello(const std::string& client_name, Millis timeout) {
  std::string name;
  for (char c : client_name) name += (c == '%' || c == '\n' || c == '\r' || c == '\0') ? '_' : c;
  if (name.size() > 200) name.resize(200);
  auto reply = request(name.empty() ? "hello%1" : "hello%1%" + name, timeout);
  if (!reply) return reply.error();
  const auto& m = *reply;
  if (m.is_error) return server_error(m);
  if (m.word != "hello" || m.fields.size() < 5)
    return make_error(Error::Kind::protocol, "the server did not answer hello as a kme-server does (got '" +
                                                 reply_text(m) + "')");
  ServerInfo info;
  auto version = parse_double(m.fields[0]);
  auto count = parse_double(m.fields[3]);
  if (!version || !count || *count < 0 || *count > 10000 || m.fields.size() != 5 + static_cast<std::size_t>(*count))
    return make_error(Error::Kind::protocol, "malformed hello reply '" + reply_text(m) + "'");
  info.protocol_version = static_cast<int>(*version);
  info.server_version = m.fields[1];
  info.robot = m.fields[2];
  const auto n = static_cast<std::size_t>(*count);
  info.joints.assign(m.fields.begin() + 4, m.fields.begin() + 4 + static_cast<std::ptrdiff_t>(n));
  info.client_id = m.fields[4 + n];
  info_ = info;
  extended_ = true;
  return info;
}

Result<protocol::Message> Connection::expect(const std::string& line, std::string_view reply_word, Millis timeout) {
  auto reply = request(line, timeout);
  if (!reply) return reply.error();
  if (reply->is_error) return server_error(*reply);
  if (reply->word != reply_word)
    return make_error(Error::Kind::protocol, "unexpected reply '" + reply_text(*reply) + "' to '" +
                                                 excerpt(line, 40) + "'");
  return reply;
}

Status Connection::expect_ok(const std::string& line, std::string_view word, Millis timeout) {
  auto reply = expect(line, "ok", timeout);
  if (!reply) return reply.error();
  if (reply->fields.empty() || reply->fields[0] != word)
    return make_error(Error::Kind::protocol, "unexpected reply '" + reply_text(*reply) + "' to '" +
                                                 excerpt(line, 40) + "'");
  return Done{};
}

Result<std::vector<double>> Connection::values_reply(const std::string& line, std::string_view reply_word,
                                                     Millis timeout) {
  auto reply = expect(line, reply_word, timeout);
  if (!reply) return reply.error();
  const std::size_t n = joint_count() ? joint_count() : reply->fields.size();
  protocol::Error err;
  auto values = protocol::parse_pose(reply->fields, 0, n, false, &err);
  if (!values) return make_error(Error::Kind::protocol, "bad '" + std::string(reply_word) + "' reply: " + err.text);
  std::vector<double> out;
  out.reserve(n);
  for (const auto& v : *values) out.push_back(*v);
  return out;
}

Status Connection::check_pose(const PoseValues& values) const {
  if (joint_count() && values.size() != joint_count())
    return make_error(Error::Kind::invalid, "expected " + std::to_string(joint_count()) + " joint values for robot " +
                                                info_.robot + ", got " + std::to_string(values.size()));
  for (std::size_t i = 0; i < values.size(); ++i)
    if (values[i] && !std::isfinite(*values[i]))
      return make_error(Error::Kind::invalid, "value " + std::to_string(i + 1) + " is not a finite number");
  return Done{};
}

Result<double> Connection::ping(Millis timeout) {
  const std::string token = std::to_string(++ping_counter_);
  const auto start = Clock::now();
  auto reply = expect("ping%" + token, "pong", timeout);
  if (!reply) return reply.error();
  if (reply->fields.empty() || reply->fields[0] != token)
    return make_error(Error::Kind::protocol, "pong with the wrong token '" + reply_text(*reply) + "'");
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

Result<std::vector<double>> Connection::get_pose(Millis timeout) { return values_reply("get_pose", "pose", timeout); }
Result<std::vector<double>> Connection::get_target(Millis timeout) {
  return values_reply("get_target", "target", timeout);
}
Result<std::vector<double>> Connection::get_stiffness(Millis timeout) {
  return values_reply("get_stiffness", "stiffness", timeout);
}

Status Connection::set_target(const PoseValues& values, Millis timeout) {
  if (auto c = check_pose(values); !c) return c;
  return expect_ok(protocol::pose_line("set", values), "set", timeout);
}

Status Connection::send_target(const PoseValues& values) {
  if (auto c = check_pose(values); !c) return c;
  return send(protocol::pose_line("set", values));
}

Result<double> Connection::go_to(const PoseValues& values, double seconds, Millis timeout) {
  if (auto c = check_pose(values); !c) return c.error();
  if (!std::isfinite(seconds) || seconds < 0)
    return make_error(Error::Kind::invalid, "the time must be a finite number of seconds >= 0");
  auto reply = expect(protocol::pose_line("goto", values) + "%" + number(seconds), "ok", timeout);
  if (!reply) return reply.error();
  if (reply->fields.size() < 2 || reply->fields[0] != "goto" || !parse_double(reply->fields[1]))
    return make_error(Error::Kind::protocol, "unexpected reply '" + reply_text(*reply) + "' to goto");
  return *parse_double(reply->fields[1]);
}

Status Connection::upload_motion(const Motion& motion, Millis timeout) {
  if (!motion.joints.empty() && !info_.joints.empty() && motion.joints != info_.joints)
    return make_error(Error::Kind::invalid, "the motion's joints are not the server robot's (" + info_.robot +
                                                ") in its wire order");
  if (motion.poses.size() > protocol::max_motion_poses)
    return make_error(Error::Kind::invalid, "the motion has " + std::to_string(motion.poses.size()) +
                                                " poses; the server takes at most " +
                                                std::to_string(protocol::max_motion_poses));
  std::vector<std::string> lines;
  lines.reserve(motion.poses.size() + 1);
  lines.push_back("motion_clear");
  for (std::size_t i = 0; i < motion.poses.size(); ++i) {
    const auto& p = motion.poses[i];
    if (auto c = check_pose(p.values); !c)
      return make_error(Error::Kind::invalid, "pose " + std::to_string(i + 1) + ": " + c.error().text);
    if (!std::isfinite(p.time) || p.time < 0)
      return make_error(Error::Kind::invalid, "pose " + std::to_string(i + 1) + ": the time is not a number >= 0");
    lines.push_back(protocol::pose_line("motion_add", p.values) + "%" + number(p.time));
  }
  auto replies = request_all(lines, timeout);
  if (!replies) return replies.error();
  for (std::size_t i = 0; i < replies->size(); ++i) {
    const auto& m = (*replies)[i];
    const std::string what = i == 0 ? "motion_clear" : "motion_add";
    if (m.is_error) {
      auto e = server_error(m);
      if (i > 0) e.text = "pose " + std::to_string(i) + ": " + e.text;
      return e;
    }
    if (m.word != "ok" || m.fields.empty() || m.fields[0] != what)
      return make_error(Error::Kind::protocol, "unexpected reply '" + reply_text(m) + "' to " + what);
  }
  return Done{};
}

Result<double> Connection::run_motion(double scale, std::size_t from, Millis timeout) {
  if (!std::isfinite(scale) || scale <= 0) return make_error(Error::Kind::invalid, "the time scale must be > 0");
  auto reply = expect("motion_run%" + number(scale) + "%" + std::to_string(from), "ok", timeout);
  if (!reply) return reply.error();
  if (reply->fields.size() < 2 || reply->fields[0] != "motion_run" || !parse_double(reply->fields[1]))
    return make_error(Error::Kind::protocol, "unexpected reply '" + reply_text(*reply) + "' to motion_run");
  return *parse_double(reply->fields[1]);
}

Status Connection::stop(Millis timeout) { return expect_ok("stop", "stop", timeout); }

Status Connection::stiffness_all(double s, Millis timeout) {
  if (!std::isfinite(s)) return make_error(Error::Kind::invalid, "stiffness must be a number from 0 to 1");
  return expect_ok("stiffness%all%" + number(s), "stiffness", timeout);
}

Status Connection::stiffness_chain(const std::string& chain, double s, Millis timeout) {
  if (!clean_field(chain)) return make_error(Error::Kind::invalid, "'" + excerpt(chain) + "' is not a chain name");
  if (!std::isfinite(s)) return make_error(Error::Kind::invalid, "stiffness must be a number from 0 to 1");
  return expect_ok("stiffness%chain%" + chain + "%" + number(s), "stiffness", timeout);
}

Status Connection::stiffness_joint(const std::string& joint, double s, Millis timeout) {
  if (!clean_field(joint)) return make_error(Error::Kind::invalid, "'" + excerpt(joint) + "' is not a joint name");
  if (!std::isfinite(s)) return make_error(Error::Kind::invalid, "stiffness must be a number from 0 to 1");
  return expect_ok("stiffness%joint%" + joint + "%" + number(s), "stiffness", timeout);
}

Result<Sensors> Connection::sensors(Millis timeout) {
  auto reply = expect("sensors", "sensors", timeout);
  if (!reply) return reply.error();
  auto values = parse_named_values(reply->fields, 0);
  if (!values) return make_error(Error::Kind::protocol, "malformed sensors reply '" + reply_text(*reply) + "'");
  return *values;
}

Result<ServerStatus> Connection::status(Millis timeout) {
  auto reply = expect("status", "status", timeout);
  if (!reply) return reply.error();
  ServerStatus s;
  for (const auto& f : reply->fields) {
    auto eq = f.find('=');
    if (eq == std::string::npos) continue;
    s.fields[f.substr(0, eq)] = f.substr(eq + 1);
  }
  auto num = [&](const char* key) -> double {
    auto it = s.fields.find(key);
    if (it == s.fields.end()) return 0;
    auto v = parse_double(it->second);
    return v && std::isfinite(*v) ? *v : 0;
  };
  s.time = num("time");
  s.cycle = static_cast<std::uint64_t>(std::max(0.0, num("cycle")));
  s.rate = num("rate");
  s.moving = num("moving") != 0;
  s.overruns = static_cast<std::uint64_t>(std::max(0.0, num("overruns")));
  if (auto it = s.fields.find("backend"); it != s.fields.end()) s.backend = it->second;
  return s;
}

Status Connection::subscribe_pose(double hz, Millis timeout) {
  if (!std::isfinite(hz) || hz < 0) return make_error(Error::Kind::invalid, "the rate must be a number >= 0");
  return expect_ok("subscribe%pose%" + number(hz), "subscribe", timeout);
}

Status Connection::subscribe_sensors(double hz, Millis timeout) {
  if (!std::isfinite(hz) || hz < 0) return make_error(Error::Kind::invalid, "the rate must be a number >= 0");
  return expect_ok("subscribe%sensors%" + number(hz), "subscribe", timeout);
}

Result<std::string> Connection::control(Millis timeout) {
  auto reply = expect("control", "control", timeout);
  if (!reply) return reply.error();
  if (reply->fields.empty()) return make_error(Error::Kind::protocol, "control reply without a holder");
  return reply->fields[0];
}

Status Connection::take_control(Millis timeout) { return expect_ok("take_control", "take_control", timeout); }
Status Connection::release_control(Millis timeout) { return expect_ok("release_control", "release_control", timeout); }

Status Connection::button(const std::string& name, Millis timeout) {
  if (!clean_field(name)) return make_error(Error::Kind::invalid, "'" + excerpt(name) + "' is not a button name");
  return expect_ok("button%" + name, "button", timeout);
}

Status Connection::sim_hand(const std::string& joint, double angle, double strength, Millis timeout) {
  if (!clean_field(joint)) return make_error(Error::Kind::invalid, "'" + excerpt(joint) + "' is not a joint name");
  if (!std::isfinite(angle) || !std::isfinite(strength))
    return make_error(Error::Kind::invalid, "angle and strength must be finite numbers");
  return expect_ok("sim_hand%" + joint + "%" + number(angle) + "%" + number(strength), "sim_hand", timeout);
}

Status Connection::sim_release(const std::string& joint, Millis timeout) {
  if (!clean_field(joint)) return make_error(Error::Kind::invalid, "'" + excerpt(joint) + "' is not a joint name");
  return expect_ok("sim_release%" + joint, "sim_release", timeout);
}

}  // namespace kme::client
