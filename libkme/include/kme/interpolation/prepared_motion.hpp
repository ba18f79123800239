// A motion prepared for playing on a robot: everything of the playhead's rule (playhead.hpp) that
// does not depend on the pose the robot starts from, computed once, in flat arrays.
//
// Keyframe s is pose first + s with unset (or non-finite) values holding the value reached (NaN
// while a joint has not been set since the start), clamped to the joint limits and with joints
// sharing a motor following their dominant joint; nominal times are scaled; Bezier handles are
// normalised per joint (bezier.hpp); the duration of every segment that does not depend on the
// start pose is precomputed. Building allocates; playing it (kernel::Playhead over view()) does
// not. Moving a PreparedMotion keeps its view valid (the arrays move with it); copying is not
// allowed, so a view never points into a copy's storage.
#pragma once

#include <cstddef>
#include <limits>
#include <vector>

#include "kme/interpolation/joint_limits.hpp"
#include "kme/interpolation/playhead.hpp"
#include "kme/motion.hpp"

namespace kme {

struct PrepareOptions {
  std::size_t first = 0;                                   // first pose played
  std::size_t end = std::numeric_limits<std::size_t>::max();  // one past the last pose played
  double time_scale = 1.0;   // multiplies every pose time (2: twice as slow)
  double first_scale = 1.0;  // factor on the first segment's velocity limits (the ease-in)
  // the start pose is pose first - 1 as designed (its out handles shape the first segment);
  // otherwise it is wherever the robot is
  bool continues = false;
};

class PreparedMotion {
 public:
  PreparedMotion() = default;
  // the motion's values in the limits' joint order (motion.joints.size() == limits.size())
  PreparedMotion(const Motion& motion, const JointLimits& limits, const PrepareOptions& options = {});
  PreparedMotion(const PreparedMotion&) = delete;
  PreparedMotion& operator=(const PreparedMotion&) = delete;
  PreparedMotion(PreparedMotion&&) = default;
  PreparedMotion& operator=(PreparedMotion&&) = default;

  const kernel::MotionView& view() const { return view_; }
  std::size_t joints() const { return view_.joints; }
  std::size_t segments() const { return view_.segments; }
  std::size_t first_pose() const { return first_; }  // the pose segment 0 ends at
  // keyframe s of joint j: NaN while the joint still holds its start value
  double knot(std::size_t s, std::size_t j) const { return knots_[s * view_.joints + j]; }
  Interpolation kind(std::size_t s) const { return static_cast<Interpolation>(kinds_[s]); }
  double nominal(std::size_t s) const { return nominal_[s]; }
  // bytes held (for the benchmarks)
  std::size_t memory_bytes() const;

 private:
  void point_view();

  std::size_t first_ = 0;
  std::vector<double> knots_;
  std::vector<unsigned char> kinds_;
  std::vector<double> nominal_, fixed_;
  std::vector<std::size_t> handle_at_;
  std::vector<double> handles_;
  std::vector<double> vmax_, lo_, hi_;
  std::vector<int> follows_;
  std::vector<double> follow_sign_;
  kernel::MotionView view_;
};

}  // namespace kme
