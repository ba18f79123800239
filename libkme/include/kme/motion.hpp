// Motions: timed sequences of (possibly partial) poses.
#pragma once

#include <optional>
#include <array>
#include <string>
#include <string_view>
#include <vector>

namespace kme {

// how the joints travel from the previous pose to this one (docs/formats.md, "Interpolation"):
//   linear        constant speed (the original KME's only kind; the default)
//   cubic         ease in and out: cubic Hermite with zero velocity at both ends
//   minimum_jerk  quintic with zero velocity and acceleration at both ends (Flash & Hogan)
//   sine          0.5 - 0.5 cos(pi r), B-Human's SinusMinToMax
//   spline        C1 monotone cubic through the keyframes of consecutive spline poses, no overshoot
//   bezier        per-joint handles (Choregraphe's keys); see PoseHandles
// the numbering is the executor's (kme::kernel::Kind); keep them in step
enum class Interpolation { linear = 0, cubic = 1, minimum_jerk = 2, sine = 3, spline = 4, bezier = 5 };
inline constexpr Interpolation all_interpolations[] = {Interpolation::linear, Interpolation::cubic,
                                                       Interpolation::minimum_jerk, Interpolation::sine,
                                                       Interpolation::spline, Interpolation::bezier};
// "linear", "cubic", "minimum-jerk", "sine", "spline", "bezier"
std::string_view to_string(Interpolation kind);
// the names above (also "minimum_jerk" and "min-jerk"); nullopt for anything else
std::optional<Interpolation> parse_interpolation(std::string_view text);
// "linear, cubic, minimum-jerk, sine, spline, bezier" for messages
std::string interpolation_names();

// one Bezier handle of a joint at a keyframe, relative to it: dt seconds (of the motion's nominal
// times), dvalue radians. Choregraphe's key [angle, [3, dt_in, da_in], [3, dt_out, da_out]] is
// value = angle, in = {dt_in, da_in}, out = {dt_out, da_out}, exactly
struct Handle {
  double dt = 0, dvalue = 0;
  bool operator==(const Handle&) const = default;
};
struct JointHandles {
  Handle in;   // towards the previous keyframe: dt <= 0
  Handle out;  // towards the next keyframe: dt >= 0
  bool operator==(const JointHandles&) const = default;
};
// per joint in wire order; empty, or nullopt for a joint: the default handles (a third of the
// neighbouring gap, flat), with which a bezier segment is a cubic ease
using PoseHandles = std::vector<std::optional<JointHandles>>;

// one value per joint in wire order; an unset joint (nullopt) is not commanded by this pose
// and holds whatever value it had reached
using PoseValues = std::vector<std::optional<double>>;

// a pose's stiffness, per joint in wire order, 0 (limp) .. 1 (full); empty, or nullopt for a
// joint: the pose does not change it. A value set holds from the start of the transition into
// this pose until a later pose (or the user) changes it; kme-server ramps a change as it ramps the
// `stiffness` request (docs/formats.md, "Stiffness")
using PoseStiffness = std::vector<std::optional<double>>;

// the longest transition kme-server plays (and so the longest any KME writer writes), seconds
inline constexpr double max_transition_time = 3600.0;

struct Pose {
  std::string name;
  double time = 1.0;  // transition time from the previous pose, seconds
  Interpolation interpolation = Interpolation::linear;
  PoseValues values;
  PoseHandles handles;  // Bezier handles of this keyframe (used by bezier segments next to it)
  PoseStiffness stiffness;  // stiffness from the start of this transition on (rUNSWift's '$', B-Human's)
  int source_line = 0;  // line in the file it was read from, 0 if none

  bool complete() const;  // every joint set
  bool has_handles() const;  // some joint has handles
  bool has_stiffness() const;  // some joint's stiffness is set
  static PoseValues full(const std::vector<double>& values);
};

struct Motion {
  std::string robot;                // robot name the values belong to, "" if unknown
  std::vector<std::string> joints;  // joint names in wire order
  std::vector<Pose> poses;
  std::string comment;              // free text the native format keeps ("what this motion is for")
  // what the motion is for and where the robot is when it starts, as `kme check --sim --goal` and
  // `--start` take them ("" = not said): goal stand-up | stay-up | end-pose; start standing |
  // face-up | face-down | side-left | side-right, optionally :rest or @N (lying in the rest pose or
  // pose N instead of the first). The native format keeps them; the simulation checks use them
  std::string goal, start;

  double duration() const;  // sum of transition times
  bool complete() const;    // every pose complete
  bool all_linear() const;  // every pose linear, no handles: what the original .kme format holds
  bool has_stiffness() const;  // some pose sets a stiffness
  bool operator==(const Motion& other) const;
};

bool operator==(const Pose& a, const Pose& b);
// the same stiffness per joint, a missing entry being unset ([] and [null, null] say the same)
bool same_stiffness(const PoseStiffness& a, const PoseStiffness& b);

// the goals and starts a motion may say (Motion::goal, Motion::start)
bool is_motion_goal(std::string_view goal);
bool is_motion_start(std::string_view start);
// the words of a lying start, in this order everywhere (kme::analysis::SimStart's kinds follow it)
inline constexpr std::array<std::string_view, 4> lying_start_words = {"face-up", "face-down", "side-left", "side-right"};

}  // namespace kme
