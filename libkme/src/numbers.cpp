#include "kme/numbers.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>

#include "kme/executor.hpp"

namespace kme {

namespace {
bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f'; }
}  // namespace

std::optional<double> parse_double(std::string_view text) {
  // trim surrounding blanks
  while (!text.empty() && is_space(text.front())) text.remove_prefix(1);
  while (!text.empty() && is_space(text.back())) text.remove_suffix(1);
  // one rule for every number KME reads: the executor's, which controllers embed on their own
  double value = 0;
  const bool negative = !text.empty() && text.front() == '-';
  switch (exec::detail::parse_number(text, &value)) {
    case exec::detail::NumberStatus::ok: return value;
    case exec::detail::NumberStatus::not_a_number: return std::nullopt;
    // spelled nan or inf, or too large for a double: callers refuse it as not finite
    case exec::detail::NumberStatus::not_finite: {
      const char first = text[negative || text.front() == '+' ? 1 : 0];
      if (first == 'n' || first == 'N') return std::numeric_limits<double>::quiet_NaN();
      return negative ? -HUGE_VAL : HUGE_VAL;
    }
    case exec::detail::NumberStatus::out_of_range: return negative ? -HUGE_VAL : HUGE_VAL;
  }
  return std::nullopt;
}

std::optional<long long> parse_integer(std::string_view text, long long lo, long long hi) {
  auto v = parse_double(text);
  // compared as doubles first: a value beyond [lo, hi] is never cast
  if (!v || !std::isfinite(*v) || *v != std::floor(*v) || *v < static_cast<double>(lo) ||
      *v > static_cast<double>(hi))
    return std::nullopt;
  // hi (or lo) rounded to a double can be 2^63, which no long long holds: refused before the cast
  if (*v >= 0x1p63 || *v < -0x1p63) return std::nullopt;
  const long long n = static_cast<long long>(*v);
  if (n < lo || n > hi) return std::nullopt;  // hi rounded up to a double: still out
  return n;
}

bool spells_too_large(std::string_view text) {
  return text.find_first_of("0123456789") != std::string_view::npos;
}

std::string format_double(double value) {
  if (value == 0.0) return "0";  // -0.0 too: a file never says "-0"
  char buf[64];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, value);
  if (ec != std::errc()) return "nan";
  return std::string(buf, end);
}

std::string format_fixed(double value, int decimals) {
  if (!std::isfinite(value)) return format_double(value);
  // 1e308 has 309 digits before the point
  char buf[400];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, value, std::chars_format::fixed, decimals);
  if (ec != std::errc()) return "nan";
  std::string out(buf, end);
  // a negative value that rounds to zero prints as "-0.000": show "0.000"
  if (out.front() == '-' && out.find_first_not_of("-0.") == std::string::npos) out.erase(0, 1);
  return out;
}

std::string format_plain(double value) {
  std::string text;
  for (int decimals = 1; decimals <= 12; ++decimals) {
    text = format_fixed(value, decimals);
    if (auto back = parse_double(text); back && *back == value) return text;
  }
  // no exact short form: 12 decimals without trailing zeros ("0.1" for 0.09999999999999998)
  while (text.size() > 2 && text.back() == '0' && text[text.size() - 2] != '.') text.pop_back();
  return text;
}

std::string excerpt(std::string_view text, std::size_t max_chars) {
  std::string out;
  for (std::size_t i = 0; i < text.size() && out.size() < max_chars; ++i) {
    auto c = static_cast<unsigned char>(text[i]);
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", c);
      out += hex;
    }
  }
  if (out.size() >= max_chars && text.size() > max_chars) out += "...";
  return out;
}

}  // namespace kme
