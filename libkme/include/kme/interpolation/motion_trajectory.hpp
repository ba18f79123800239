// A whole motion played from a start pose with a time scale, as a trajectory.
//
// Segment k goes from the pose reached before it (the start pose for k = 0) to pose k and lasts
// time_k * scale; segment starts are summed in order (c0 = 0, c(k+1) = c(k) + T(k)). A joint a
// pose leaves unset holds the value it had reached. This is the rule the executor implements,
// and the two agree bit for bit.
#pragma once

#include <memory>
#include <vector>

#include "kme/interpolation/trajectory.hpp"
#include "kme/motion.hpp"

namespace kme {

class MotionTrajectory final : public Trajectory {
 public:
  // start_pose: the robot's current joint values (one per motion joint); scale > 0
  MotionTrajectory(const Motion& motion, std::vector<double> start_pose, double scale = 1.0, std::size_t first_pose = 0);
  double start_time() const override { return 0; }
  double end_time() const override { return starts_.back(); }
  std::size_t size() const override { return start_.size(); }
  void value(double t, std::span<double> out) const override;

  std::size_t segment_count() const { return segments_.size(); }
  // index of the segment being played at t (segment_count() when finished)
  std::size_t segment_at(double t) const;
  // full target pose of segment k (unset joints resolved)
  const std::vector<double>& target(std::size_t k) const { return targets_[k]; }
  double segment_start(std::size_t k) const { return starts_[k]; }

 private:
  std::vector<double> start_;
  std::vector<std::vector<double>> targets_;  // resolved pose per segment
  std::vector<double> starts_;                // segment start times, plus the end
  std::vector<std::unique_ptr<Trajectory>> segments_;
};

}  // namespace kme
