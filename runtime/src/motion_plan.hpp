// Private: what one command becomes. A plan is built in the caller's thread (where allocating is
// fine) with every buffer the loop thread needs later; the loop begins it at pick-up from the pose
// commanded at that moment and samples it once per cycle, without allocating:
//  - move: a prepared motion (kme/interpolation/prepared_motion.hpp: partial poses, clamping,
//    shared motors, kinds, handles) played by the playhead (kme/interpolation/playhead.hpp), the
//    one rule kme sample, libkme's Trajectory and the executor follow too. Beginning costs
//    O(segments + joints x the segments where a joint is first set), each cycle O(joints);
//  - stop: every joint decelerates from the velocity commanded at pick-up to rest at a constant
//    rate within stop_time seconds (no fast joint is frozen), or as long as the slowest joint's
//    acceleration limit needs, then holds.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "kme/interpolation/joint_limits.hpp"
#include "kme/interpolation/prepared_motion.hpp"

namespace kme::server::detail {

class MotionPlan {
 public:
  enum class Kind {
    move,  // a motion, a transition or a slider target
    stop,  // decelerate to rest and hold; stops what runs
  };

  // --- building (caller thread) ---
  static std::unique_ptr<MotionPlan> stop(std::uint64_t id, std::size_t joints, double stop_time);
  // reports_end: the loop records how it ended (go_to, run_motion; not set_target)
  static std::unique_ptr<MotionPlan> move(std::uint64_t id, PreparedMotion prepared, bool reports_end);
  // the stiffness the poses of `motion` (the one prepared) set (Pose::stiffness): the first pose
  // played takes its own with that of the poses before it, each later one its own, from the
  // segment into it on
  void set_stiffness(const Motion& motion);
  // the duration begin() would give from `start` (allocates: caller thread only)
  double estimate_duration(std::span<const double> start) const;

  // --- loop thread: no allocation ---
  // start: the pose commanded now; velocity: its velocity (stop plans decelerate it, within their
  // stop time or longer where a joint's acceleration limit amax, rad/s², needs longer)
  void begin(std::span<const double> start, std::span<const double> velocity, const JointLimits& limits,
             std::span<const double> amax = {}) noexcept;
  // targets at plan time t (seconds since pick-up, never going back); true once t reached the
  // end (out: the final pose)
  bool sample(double t, std::span<double> out) noexcept;
  // after sample: the stiffness of the segments begun since the last call, into `desired` (the
  // joints their poses set; a motion setting none leaves it alone)
  void take_stiffness(std::span<double> desired) noexcept;

  std::uint64_t id() const { return id_; }
  Kind kind() const { return kind_; }
  bool reports_end() const { return reports_end_; }
  double duration() const { return duration_; }  // after begin()
  int pose_index() const;                         // pose being played (move)
  // where joint j, moving with `velocity`, should come to rest: the end of the linear segment
  // being played when the joint stops or turns back there; NaN when it goes on (or for a stop plan,
  // which decelerates by itself)
  double stop_point(std::size_t j, double velocity) const noexcept;
  const PreparedMotion& prepared() const { return prepared_; }

 private:
  MotionPlan(std::uint64_t id, Kind kind, bool reports_end) : id_(id), kind_(kind), reports_end_(reports_end) {}

  std::uint64_t id_;
  Kind kind_;
  bool reports_end_;
  double duration_ = 0;
  // move
  PreparedMotion prepared_;
  kernel::Playhead head_;
  std::vector<double> scratch_;  // the playhead's 3 x joints
  std::vector<double> stiffness_;  // segments x joints, NaN: not set; empty when no pose sets one
  std::size_t stiffness_next_ = 0;  // the first segment whose stiffness is not yet taken
  // stop
  const JointLimits* limits_ = nullptr;
  std::vector<double> from_, speed_;
  double stop_time_ = 0;
};

}  // namespace kme::server::detail
