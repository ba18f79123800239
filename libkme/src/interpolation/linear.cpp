#include "kme/interpolation/linear.hpp"

namespace kme {

LinearSegment::LinearSegment(std::vector<double> from, std::vector<double> to, double t0, double duration)
    : from_(std::move(from)), to_(std::move(to)), t0_(t0), duration_(duration) {}

void LinearSegment::value(double t, std::span<double> out) const {
  // at or past the end (or a zero-length transition) the target is reached
  if (t >= t0_ + duration_) {
    for (std::size_t j = 0; j < to_.size(); ++j) out[j] = to_[j];
    return;
  }
  if (t < t0_) t = t0_;
  for (std::size_t j = 0; j < from_.size(); ++j) out[j] = lerp_joint(from_[j], to_[j], t, t0_, duration_);
}

}  // namespace kme
