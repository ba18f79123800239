// Choregraphe motions: what the two readers (choregraphe_python.cpp, the Python export;
// choregraphe_timeline.cpp, the timeline) share (not installed). choregraphe.cpp registers them.
// docs/formats.md "Choregraphe motions" says what is read; in short:
//  - every one gives keys per joint, each joint at its own times. KME makes a pose at every time
//    some joint has a key. Between two of its own keys a joint gets the value and handles of its
//    own Bezier curve cut there, so KME plays each joint's curve as ALMotion does; before its
//    first key it is unset (KME holds it where the robot is, then moves it in the segment ending
//    at its first key, where ALMotion moves it from the start: said), after its last it is unset
//    (it holds, as in ALMotion);
//  - a handle is Choregraphe's [type, dTime, dAngle], KME's Handle exactly; a key without one
//    (a timeline key with no <Tangent>, an angle of the simplified export) gets Choregraphe's
//    bezier_auto handles, computed as libqicore's timeline computes them;
//  - the robot: the one given, else the bundled Nao with these NAOqi joints; RHipYawPitch is
//    LHipYawPitch's motor (whichever a file gives, both get it).
#pragma once

#include <cmath>
#include <cstddef>
#include <numbers>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "formats_internal.hpp"

namespace kme::detail::choregraphe {

constexpr double kMerge = 1e-6;       // s: key times closer than this are one pose
constexpr double kLargest = 1e6;      // s, rad: a larger time, value or handle is not a motion
constexpr double kAlpha = 1.0 / 3.0;  // bezier_auto: a handle is a third of its gap
constexpr double kDegree = std::numbers::pi / 180.0;
// keys in one file (each takes 64 bytes until the motion is made)
constexpr std::size_t kMaxKeys = max_motion_values / 4;

// ---- one joint's keys, as every Choregraphe format gives them ---------------------------------

// where a key's handle on one side comes from
enum class Side : unsigned char { given, automatic, linear, constant };

struct Key {
  double time = 0;   // s from the start
  double value = 0;  // rad (hands 0..1)
  Handle in, out;    // s, rad, relative to the key
  Side in_side = Side::automatic, out_side = Side::automatic;
  int line = 0;
};

struct Track {
  std::string joint;
  int line = 0;           // where the file names the joint
  std::vector<Key> keys;  // by time, each more than kMerge after the one before
};

inline bool plausible(double x) { return std::isfinite(x) && std::abs(x) <= kLargest; }

// Choregraphe's handles for the sides without one: bezier_auto as libqicore's timeline computes it
// (a third of the gap, sloped as the neighbours lie, cut so as never to overshoot them; flat at a
// turn and at the ends, none beyond the first and last key), linear (at the neighbour) and
// constant (flat: KME has no step; the reader says so)
void resolve_tangents(std::vector<Key>& keys);

// the segment a -> b cut at the times `at` (increasing, strictly between): the keys there, and a's
// out and b's in handle made those of the pieces next to them. The curve is the one KME plays for
// the handles (kernel::Bezier::normalize), so the pieces play exactly as the whole did.
std::vector<Key> cut_segment(Key& a, Key& b, std::span<const double> at);

std::string some_names(const std::vector<std::string>& names);

// a file's errors of one kind per line or key: the first 100 whole, the rest counted, so that a
// file of a million bad lines costs no more than a hundred (finish() says how many more)
class Errors {
 public:
  Errors(const std::string& file, Diagnostics& diags) : file_(file), diags_(diags) {}
  void operator()(int line, std::string message) {
    if (count_++ < kKept) diags_.error(file_, line, std::move(message));
  }
  void finish() {
    if (count_ > kKept)
      diags_.error(file_, 0,
                   std::to_string(count_ - kKept) + " more errors like the ones above; fix those and read again");
  }

 private:
  static constexpr std::size_t kKept = 100;
  const std::string& file_;
  Diagnostics& diags_;
  std::size_t count_ = 0;
};

// ---- keys per joint -> a motion of poses -----------------------------------------------------

struct Shape {
  std::string joints_from;  // for the robot note: "the joints of its names.append lines"
  double fps = 0;           // > 0: poses are named "frame N" at this rate from start_frame
  long long start_frame = 0;
};

// keys per joint -> poses at the union of their times (place_track), for the robot chosen
void build_motion(std::vector<Track> tracks, const std::string& file, const RobotDescription* robot, const Shape& shape,
                  MotionReadResult& result);

// the two readers, as SimpleCodec takes them
MotionReadResult read_python(std::string_view text, const std::string& file, const RobotDescription* robot,
                             const MotionReadOptions&);  // choregraphe_python.cpp
MotionReadResult read_timeline(std::string_view bytes, const std::string& file, const RobotDescription* robot,
                               const MotionReadOptions& options);  // choregraphe_timeline.cpp
WriteResult write_qianim(const Motion& motion, const RobotDescription* robot);  // qianim_write.cpp

}  // namespace kme::detail::choregraphe
