// Motions: timed sequences of (possibly partial) poses.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace kme {

// how a joint travels from the previous pose to this one
enum class Interpolation { linear };
std::string_view to_string(Interpolation kind);
std::optional<Interpolation> parse_interpolation(std::string_view text);

// one value per joint in wire order; an unset joint (nullopt) is not commanded by this pose
// and holds whatever value it had reached
using PoseValues = std::vector<std::optional<double>>;

struct Pose {
  std::string name;
  double time = 1.0;  // transition time from the previous pose, seconds
  Interpolation interpolation = Interpolation::linear;
  PoseValues values;
  int source_line = 0;  // line in the file it was read from, 0 if none

  bool complete() const;  // every joint set
  static PoseValues full(const std::vector<double>& values);
};

struct Motion {
  std::string robot;                // robot name the values belong to, "" if unknown
  std::vector<std::string> joints;  // joint names in wire order
  std::vector<Pose> poses;
  std::string comment;              // free text the native format keeps ("what this motion is for")

  double duration() const;  // sum of transition times
  bool complete() const;    // every pose complete
  bool operator==(const Motion& other) const;
};

bool operator==(const Pose& a, const Pose& b);

}  // namespace kme
