// Pieces shared by the client's source files (not installed).
#pragma once

#include <cerrno>
#include <chrono>
#include <cstring>
#include <string>

#include "kme/client/client.hpp"
#include "kme/numbers.hpp"

namespace kme::client::detail {

using Clock = std::chrono::steady_clock;

inline int remaining_ms(Clock::time_point deadline) {
  auto left = std::chrono::duration_cast<Millis>(deadline - Clock::now()).count();
  if (left <= 0) return 0;
  return left > 1000000000 ? 1000000000 : static_cast<int>(left);
}

inline Clock::time_point deadline_after(Millis timeout) {
  if (timeout.count() < 0) timeout = Millis(0);
  // a huge timeout must not overflow the clock
  if (timeout > Millis(std::int64_t(1) << 40)) timeout = Millis(std::int64_t(1) << 40);
  return Clock::now() + timeout;
}

// "0.5", "2", "1.25"
inline std::string human(double seconds) {
  std::string s = format_fixed(seconds, 3);
  while (s.back() == '0') s.pop_back();
  if (s.back() == '.') s.pop_back();
  return s;
}

inline std::string seconds_text(Millis timeout) { return human(static_cast<double>(timeout.count()) / 1000.0); }

// "connection refused", "network is unreachable", …
inline std::string errno_text(int err) {
  if (err == ECONNREFUSED) return "connection refused";
  if (err == ETIMEDOUT) return "timed out";
  if (err == ECONNRESET) return "connection reset by the server";
  if (err == EPIPE) return "the server closed the connection";
  std::string s = std::strerror(err);
  if (!s.empty()) s[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(s[0])));
  return s;
}

inline Error make_error(Error::Kind kind, std::string text, int code = 0) {
  Error e;
  e.kind = kind;
  e.code = code;
  e.text = std::move(text);
  return e;
}

inline Error server_error(const protocol::Message& m) { return make_error(Error::Kind::server, m.error_text, m.error_code); }

// a field a request carries (a name): no separators, no line ends
inline bool clean_field(const std::string& s) {
  if (s.empty()) return false;
  for (char c : s)
    if (c == '%' || c == '\n' || c == '\r' || c == '\0') return false;
  return true;
}

inline std::string number(double v) { return format_double(v); }

inline std::string reply_text(const protocol::Message& m) {
  if (m.is_error) return "error " + std::to_string(m.error_code) + " " + m.error_text;
  return excerpt(protocol::join(m.word, m.fields), 60);
}


}  // namespace kme::client::detail
