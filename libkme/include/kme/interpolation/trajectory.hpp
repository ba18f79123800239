// A trajectory gives joint values as a function of time.
#pragma once

#include <span>

namespace kme {

class Trajectory {
 public:
  virtual ~Trajectory() = default;
  virtual double start_time() const = 0;
  virtual double end_time() const = 0;
  virtual std::size_t size() const = 0;  // number of joints
  // joint values at time t (clamped to [start_time, end_time]) into out (size() values)
  virtual void value(double t, std::span<double> out) const = 0;
};

}  // namespace kme
