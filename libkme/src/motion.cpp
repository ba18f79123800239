#include "kme/motion.hpp"

namespace kme {

std::string_view to_string(Interpolation kind) {
  switch (kind) {
    case Interpolation::linear: return "linear";
    case Interpolation::cubic: return "cubic";
    case Interpolation::minimum_jerk: return "minimum-jerk";
    case Interpolation::sine: return "sine";
    case Interpolation::spline: return "spline";
    case Interpolation::bezier: return "bezier";
  }
  return "linear";
}

std::optional<Interpolation> parse_interpolation(std::string_view text) {
  for (Interpolation kind : all_interpolations)
    if (text == to_string(kind)) return kind;
  if (text == "minimum_jerk" || text == "min-jerk") return Interpolation::minimum_jerk;
  return std::nullopt;
}

std::string interpolation_names() {
  std::string out;
  for (Interpolation kind : all_interpolations) out += (out.empty() ? "" : ", ") + std::string(to_string(kind));
  return out;
}

bool Pose::complete() const {
  for (const auto& v : values)
    if (!v) return false;
  return true;
}

bool Pose::has_handles() const {
  for (const auto& h : handles)
    if (h) return true;
  return false;
}

bool Pose::has_stiffness() const {
  for (const auto& s : stiffness)
    if (s) return true;
  return false;
}

PoseValues Pose::full(const std::vector<double>& values) { return PoseValues(values.begin(), values.end()); }

bool same_stiffness(const PoseStiffness& a, const PoseStiffness& b) {
  for (std::size_t j = 0; j < a.size() || j < b.size(); ++j) {
    const bool x = j < a.size() && a[j].has_value(), y = j < b.size() && b[j].has_value();
    if (x != y || (x && *a[j] != *b[j])) return false;
  }
  return true;
}

bool operator==(const Pose& a, const Pose& b) {
  // source_line is where a pose came from, not what it is
  return a.name == b.name && a.time == b.time && a.interpolation == b.interpolation && a.values == b.values &&
         a.has_handles() == b.has_handles() && (!a.has_handles() || a.handles == b.handles) &&
         same_stiffness(a.stiffness, b.stiffness);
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

bool Motion::all_linear() const {
  for (const auto& p : poses)
    if (p.interpolation != Interpolation::linear || p.has_handles()) return false;
  return true;
}

bool Motion::has_stiffness() const {
  for (const auto& p : poses)
    if (p.has_stiffness()) return true;
  return false;
}

bool Motion::operator==(const Motion& other) const {
  return robot == other.robot && joints == other.joints && poses == other.poses && comment == other.comment &&
         goal == other.goal && start == other.start;
}

bool is_motion_goal(std::string_view goal) { return goal == "stand-up" || goal == "stay-up" || goal == "end-pose"; }

bool is_motion_start(std::string_view start) {
  if (start == "standing") return true;
  for (std::string_view lying : lying_start_words) {
    if (start.substr(0, lying.size()) != lying) continue;
    std::string_view rest = start.substr(lying.size());
    if (rest.empty() || rest == ":rest") return true;
    if (rest.size() < 2 || rest[0] != '@' || rest.size() > 8) return false;
    for (char c : rest.substr(1))
      if (c < '0' || c > '9') return false;
    return rest[1] != '0';
  }
  return false;
}

}  // namespace kme
