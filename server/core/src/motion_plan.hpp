// Private: what one command becomes. A plan is a list of partial target poses with nominal
// durations, built in the caller's thread (where allocating is fine) with every buffer the loop
// thread needs later. When the loop picks it up, resolve() fixes it to the pose commanded at that
// moment, without allocating:
//  - segment 0 starts at the commanded pose (never a jump); unset joints hold the value reached;
//  - every target is clamped to the joint's limits, and joints sharing a motor follow their
//    dominant joint (Nao: RHipYawPitch follows LHipYawPitch);
//  - each segment lasts max(nominal, max_j |delta_j| / vmax_j), so no joint goes faster than vmax.
// sample(t) then interpolates with kme::lerp_joint over the absolute segment starts.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "kme/motion.hpp"

namespace kme::server::detail {

// per joint, wire order; vmax already includes the server's velocity scale
struct JointLimits {
  std::vector<double> min, max, vmax;
  // joints driven by another joint's motor (mechanical couplings): follows[j] = dominant or -1
  std::vector<int> follows;
  std::vector<double> follow_sign;
  std::size_t size() const { return min.size(); }
  // commanded values of followers taken from their dominant joint, clamped
  void couple(double* row) const noexcept {
    for (std::size_t j = 0; j < follows.size(); ++j)
      if (follows[j] >= 0) row[j] = clamp(j, follow_sign[j] * row[follows[j]]);
  }
  double clamp(std::size_t j, double v) const { return v < min[j] ? min[j] : (v > max[j] ? max[j] : v); }
};

class MotionPlan {
 public:
  enum class Kind {
    move,  // segments towards targets
    hold,  // keep the commanded target; stops what runs
  };

  // --- building (caller thread) ---
  static std::unique_ptr<MotionPlan> hold(std::uint64_t id, std::size_t joints);
  // reports_end: the loop records how it ended (go_to, run_motion; not set_target);
  // first_pose: what pose_index() adds to the segment number (run_motion's `from`)
  static std::unique_ptr<MotionPlan> move(std::uint64_t id, std::size_t joints, std::size_t segments,
                                          bool reports_end, int first_pose);
  // values in wire order; missing, unset or non-finite values leave the joint where it is;
  // nominal seconds (negative or non-finite = 0)
  void set_segment(std::size_t s, const PoseValues& values, double nominal);

  // --- loop thread (also usable by the caller before handing the plan over): no allocation ---
  void resolve(std::span<const double> start, const JointLimits& limits) noexcept;
  // targets at plan time t (seconds since pick-up); true when t reached the end (out = last pose)
  bool sample(double t, std::span<double> out) noexcept;

  std::uint64_t id() const { return id_; }
  Kind kind() const { return kind_; }
  bool reports_end() const { return reports_end_; }
  std::size_t segments() const { return nominal_.size(); }
  double duration() const { return total_; }  // after resolve()
  int pose_index() const { return first_pose_ + static_cast<int>(cursor_); }  // segment being sampled
  // resolved target pose s (0 = start), after resolve()
  std::span<const double> resolved(std::size_t s) const { return {&rows_[s * joints_], joints_}; }
  double segment_start(std::size_t s) const { return start_[s]; }
  double segment_duration(std::size_t s) const { return length_[s]; }

 private:
  MotionPlan(std::uint64_t id, Kind kind, std::size_t joints, std::size_t segments, bool reports_end,
             int first_pose);

  std::uint64_t id_;
  Kind kind_;
  std::size_t joints_;
  bool reports_end_;
  int first_pose_;
  std::vector<double> values_;   // segments x joints, NaN = unset
  std::vector<double> nominal_;  // per segment
  // resolved
  std::vector<double> rows_;     // (segments + 1) x joints; row 0 = start
  std::vector<double> start_, length_;
  double total_ = 0;
  std::size_t cursor_ = 0;       // current segment (sample() only moves it forward)
};

}  // namespace kme::server::detail
