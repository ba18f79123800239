// Samples to linear keyframes; see kme/interpolation/reduce.hpp.
#include "kme/interpolation/reduce.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace kme {

namespace {

// the worst sample strictly between keyframes a and b: its index and deviation (over every joint)
struct Worst {
  std::size_t index = 0;
  double deviation = 0;
  int joint = -1;
};

Worst worst_between(const JointSamples& s, std::size_t a, std::size_t b) {
  Worst w;
  const double ta = s.times[a], tb = s.times[b];
  for (std::size_t i = a + 1; i < b; ++i) {
    const double r = tb > ta ? (s.times[i] - ta) / (tb - ta) : 0.0;
    for (std::size_t j = 0; j < s.rows[i].size(); ++j) {
      const double va = s.rows[a][j], vb = s.rows[b][j], v = s.rows[i][j];
      if (!std::isfinite(v) || !std::isfinite(va) || !std::isfinite(vb)) continue;
      const double d = std::abs(va + r * (vb - va) - v);
      if (d > w.deviation) w = {i, d, static_cast<int>(j)};
    }
  }
  return w;
}

}  // namespace

ReducedMotion reduce_to_keyframes(const JointSamples& samples, const std::vector<std::string>& joints, double tolerance) {
  ReducedMotion out;
  out.samples = samples.times.size();
  out.motion.joints = joints;
  const std::size_t n = std::min(samples.times.size(), samples.rows.size());
  if (n == 0 || !(tolerance > 0)) return out;

  // fill each joint's gaps with the value it held (a segment's ends must be numbers)
  JointSamples s = samples;
  s.times.resize(n);
  s.rows.resize(n);
  for (auto& row : s.rows) row.resize(joints.size(), std::nan(""));
  for (std::size_t j = 0; j < joints.size(); ++j) {
    double last = std::nan("");
    for (std::size_t i = 0; i < n; ++i) {
      if (std::isfinite(s.rows[i][j])) last = s.rows[i][j];
      else s.rows[i][j] = last;
    }
  }

  // Douglas-Peucker without recursion: split a segment at its worst sample while it is too far
  std::vector<bool> keep(n, false);
  keep.front() = keep.back() = true;
  std::vector<std::pair<std::size_t, std::size_t>> todo{{0, n - 1}};
  while (!todo.empty()) {
    const auto [a, b] = todo.back();
    todo.pop_back();
    if (b <= a + 1) continue;
    const Worst w = worst_between(s, a, b);
    if (w.deviation <= tolerance) continue;
    keep[w.index] = true;
    todo.emplace_back(a, w.index);
    todo.emplace_back(w.index, b);
  }

  // the poses, and the largest error of the replay
  double previous = 0;
  std::size_t last = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!keep[i]) continue;
    if (i > 0) {
      const Worst w = worst_between(s, last, i);
      if (w.deviation > out.largest_error) {
        out.largest_error = w.deviation;
        out.joint = w.joint;
        out.time = s.times[w.index];
      }
    }
    Pose pose;
    pose.time = std::max(0.0, s.times[i] - (i == 0 ? 0.0 : previous));
    pose.name = "pose " + std::to_string(out.motion.poses.size() + 1);
    pose.values.resize(joints.size());
    for (std::size_t j = 0; j < joints.size(); ++j)
      if (std::isfinite(s.rows[i][j])) pose.values[j] = s.rows[i][j];
    out.motion.poses.push_back(std::move(pose));
    previous = s.times[i];
    last = i;
  }
  return out;
}

}  // namespace kme
