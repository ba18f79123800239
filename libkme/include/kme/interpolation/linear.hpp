// Linear interpolation between two poses over one transition.
#pragma once

#include <span>
#include <vector>

#include "kme/interpolation/trajectory.hpp"

namespace kme {

// the one formula shared with the executor: a + (b - a) * u, u = (t - t0) / duration
inline double lerp_joint(double a, double b, double t, double t0, double duration) {
  if (duration <= 0) return b;
  return a + (b - a) * ((t - t0) / duration);
}

class LinearSegment final : public Trajectory {
 public:
  LinearSegment(std::vector<double> from, std::vector<double> to, double t0, double duration);
  double start_time() const override { return t0_; }
  double end_time() const override { return t0_ + duration_; }
  std::size_t size() const override { return from_.size(); }
  void value(double t, std::span<double> out) const override;

 private:
  std::vector<double> from_, to_;
  double t0_, duration_;
};

}  // namespace kme
