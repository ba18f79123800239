// Choosing one motion of a file that holds several (formats_internal.hpp: choose_motion).
#include <cmath>

#include "formats_internal.hpp"
#include "kme/numbers.hpp"

namespace kme::detail {

std::optional<std::size_t> choose_motion(const std::vector<std::string>& names, const std::string& wanted,
                                         const std::string& file, Diagnostics& diags) {
  if (names.empty()) {
    diags.error(file, 0, "the file holds no motion");
    return std::nullopt;
  }
  if (wanted.empty()) {
    if (names.size() == 1) return 0;
    std::string list;
    for (std::size_t i = 0; i < names.size() && i < 20; ++i) list += (i ? ", " : "") + names[i];
    diags.error(file, 0, "the file holds " + std::to_string(names.size()) + " motions (" + list +
                             (names.size() > 20 ? ", ..." : "") + "); choose one with --motion NAME or a number");
    return std::nullopt;
  }
  // by name first (a motion may be named "2"), then by number
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == wanted) return i;
  const auto number = parse_double(wanted);
  if (number && *number >= 1 && *number <= static_cast<double>(names.size()) && *number == std::floor(*number))
    return static_cast<std::size_t>(*number) - 1;
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
  diags.error(file, 0, "no motion '" + excerpt(wanted) + "' in the file (it holds " + excerpt(list, 200) + ")");
  return std::nullopt;
}

}  // namespace kme::detail
