#include "kme/motion.hpp"

namespace kme {

std::string_view to_string(Interpolation kind) {
  switch (kind) {
    case Interpolation::linear: return "linear";
  }
  return "linear";
}

std::optional<Interpolation> parse_interpolation(std::string_view text) {
  if (text == "linear") return Interpolation::linear;
  return std::nullopt;
}

bool Pose::complete() const {
  for (const auto& v : values)
    if (!v) return false;
  return true;
}

PoseValues Pose::full(const std::vector<double>& values) { return PoseValues(values.begin(), values.end()); }

bool operator==(const Pose& a, const Pose& b) {
  // source_line is where a pose came from, not what it is
  return a.name == b.name && a.time == b.time && a.interpolation == b.interpolation && a.values == b.values;
}

double Motion::duration() const {
  double total = 0;
  for (const auto& p : poses) total += p.time;
  return total;
}

bool Motion::complete() const {
  for (const auto& p : poses)
    if (!p.complete()) return false;
  return true;
}

bool Motion::operator==(const Motion& other) const {
  return robot == other.robot && joints == other.joints && poses == other.poses && comment == other.comment;
}

}  // namespace kme
