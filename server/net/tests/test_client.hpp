// A small blocking TCP client for the integration tests: connect, send bytes, read lines with a
// timeout. Lines the server sends on its own (event%...) are kept apart from replies.
#pragma once

#include <chrono>
#include <cmath>
#include <cstring>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include "kme/testing/server_process.hpp"

namespace kme::testing {

class TestClient {
 public:
  explicit TestClient(int port) {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
      ::close(fd_);
      fd_ = -1;
    }
    int one = 1;
    if (fd_ >= 0) setsockopt(fd_, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  }
  ~TestClient() { close(); }
  TestClient(const TestClient&) = delete;
  TestClient& operator=(const TestClient&) = delete;

  bool ok() const { return fd_ >= 0; }
  void close() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }
  // close with a reset (SO_LINGER 0): the connection breaks rather than ends
  void abort() {
    if (fd_ < 0) return;
    linger l{1, 0};
    setsockopt(fd_, SOL_SOCKET, SO_LINGER, &l, sizeof l);
    close();
  }

  bool send(const std::string& bytes) {
    std::size_t done = 0;
    while (done < bytes.size()) {
      ssize_t n = ::send(fd_, bytes.data() + done, bytes.size() - done, MSG_NOSIGNAL);
      if (n <= 0) return false;
      done += static_cast<std::size_t>(n);
    }
    return true;
  }
  bool send_line(const std::string& line) { return send(line + "\n"); }

  // raw bytes up to and including `terminator`; nullopt on timeout or end of stream
  std::optional<std::string> read_until(const std::string& terminator, int timeout_ms) {
    auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
    while (true) {
      auto at = buffer_.find(terminator);
      if (at != std::string::npos) {
        std::string out = buffer_.substr(0, at + terminator.size());
        buffer_.erase(0, at + terminator.size());
        return out;
      }
      if (!fill(deadline)) return std::nullopt;
    }
  }

  // the next line (without "\n"; NULs between lines dropped), events included
  std::optional<std::string> read_line(int timeout_ms) {
    auto raw = read_until("\n", timeout_ms);
    if (!raw) return std::nullopt;
    std::string s = raw->substr(0, raw->size() - 1);
    while (!s.empty() && s.front() == '\0') s.erase(0, 1);
    return s;
  }

  // the next line that is not an event; events read meanwhile are kept for next_event()
  std::optional<std::string> reply(int timeout_ms = 5000) {
    while (true) {
      auto l = read_line(timeout_ms);
      if (!l) return std::nullopt;
      if (l->rfind("event%", 0) == 0) {
        events_.push_back(*l);
        continue;
      }
      return l;
    }
  }
  std::string request(const std::string& line, int timeout_ms = 5000) {
    send_line(line);
    return reply(timeout_ms).value_or("<timeout>");
  }

  // the next event starting with prefix (others are dropped); nullopt on timeout
  std::optional<std::string> event(const std::string& prefix, int timeout_ms) {
    auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
    while (true) {
      while (!events_.empty()) {
        std::string e = events_.front();
        events_.pop_front();
        if (e.rfind(prefix, 0) == 0) return e;
      }
      auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0) return std::nullopt;
      auto l = read_line(static_cast<int>(left.count()));
      if (!l) return std::nullopt;
      if (l->rfind("event%", 0) == 0) events_.push_back(*l);
    }
  }
  std::deque<std::string>& events() { return events_; }

  // true when the server closes the connection within timeout_ms (data before that is dropped)
  bool closed_within(int timeout_ms) {
    auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
    while (fill(deadline)) buffer_.clear();
    return eof_;
  }

 private:
  bool fill(std::chrono::steady_clock::time_point deadline) {
    if (fd_ < 0 || eof_) return false;
    auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) return false;
    pollfd p{fd_, POLLIN, 0};
    if (poll(&p, 1, static_cast<int>(left.count())) <= 0) return false;
    char chunk[65536];
    ssize_t n = ::recv(fd_, chunk, sizeof chunk, 0);
    if (n <= 0) {
      eof_ = true;
      return false;
    }
    buffer_.append(chunk, static_cast<std::size_t>(n));
    return true;
  }

  int fd_ = -1;
  bool eof_ = false;
  std::string buffer_;
  std::deque<std::string> events_;
};

// fields of a reply: split at '%'
inline std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    auto at = line.find('%', start);
    out.push_back(line.substr(start, at - start));
    if (at == std::string::npos) break;
    start = at + 1;
  }
  return out;
}

// joint values of a "pose%..." / "target%..." line
inline std::vector<double> values_of(const std::string& line) {
  auto f = split(line);
  std::vector<double> v;
  for (std::size_t i = 1; i < f.size(); ++i) v.push_back(std::strtod(f[i].c_str(), nullptr));
  return v;
}

// "name=value" out of a status/sensors line; nan if absent
inline double field_value(const std::string& line, const std::string& name) {
  for (const auto& f : split(line)) {
    if (f.rfind(name + "=", 0) == 0) return std::strtod(f.c_str() + name.size() + 1, nullptr);
  }
  return std::nan("");
}

}  // namespace kme::testing
