// Formatting shared by the request handlers and the events.
#include <cmath>

#include "kme/numbers.hpp"
#include "net_internal.hpp"

namespace kme::server {

std::string seconds_text(double s) {
  // never a non-finite number on the wire (the handlers bound every time, so this is a last guard)
  if (!std::isfinite(s)) return "0";
  // beyond 1e9 s microseconds do not matter, and s * 1e6 could overflow to inf
  if (std::abs(s) >= 1e9) return format_double(s);
  double r = std::round(s * 1e6) / 1e6;
  if (r == 0) r = 0;  // no "-0"
  return format_double(r);
}

std::string sensors_line(const std::string& word, const std::vector<std::string>& names,
                         const std::vector<double>& values) {
  std::string out = word;
  for (std::size_t i = 0; i < names.size() && i < values.size(); ++i)
    out += "%" + names[i] + "=" + format_double(values[i]);
  return out;
}

std::string legacy_pose_line(const std::vector<double>& values) {
  // the original client reads at most 144 bytes per pose: 3 decimals, as it writes them itself
  std::string out = "pose";
  for (double v : values) out += "%" + format_fixed(v, 3);
  return out;
}

bool valid_name(const std::string& s) {
  if (s.empty() || s.size() > 63) return false;
  for (char c : s) {
    bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '.' ||
              c == '-';
    if (!ok) return false;
  }
  return true;
}

}  // namespace kme::server
