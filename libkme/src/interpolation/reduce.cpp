// Samples to keyframes (linear, or spline where fewer); see kme/interpolation/reduce.hpp.
#include "kme/interpolation/reduce.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "kme/interpolation/spline.hpp"

namespace kme {

namespace {

// the worst sample strictly between two keyframes: its index and deviation (over every joint)
struct Worst {
  std::size_t index = 0;
  double deviation = 0;
  int joint = -1;
};

// the samples with each joint's gaps filled by the value it held (a segment's ends must be numbers)
JointSamples filled(const JointSamples& samples, std::size_t n, std::size_t joints) {
  JointSamples s = samples;
  s.times.resize(n);
  s.rows.resize(n);
  for (auto& row : s.rows) row.resize(joints, std::nan(""));
  for (std::size_t j = 0; j < joints; ++j) {
    double last = std::nan("");
    for (std::size_t i = 0; i < n; ++i) {
      if (std::isfinite(s.rows[i][j])) last = s.rows[i][j];
      else s.rows[i][j] = last;
    }
  }
  return s;
}

// ---- linear: Douglas-Peucker ----------------------------------------------------------------

Worst linear_worst(const JointSamples& s, std::size_t a, std::size_t b) {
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

// without recursion: split a segment at its worst sample while it is too far
std::vector<std::size_t> linear_keys(const JointSamples& s, double tolerance) {
  const std::size_t n = s.times.size();
  std::vector<bool> keep(n, false);
  keep.front() = keep.back() = true;
  std::vector<std::pair<std::size_t, std::size_t>> todo{{0, n - 1}};
  while (!todo.empty()) {
    const auto [a, b] = todo.back();
    todo.pop_back();
    if (b <= a + 1) continue;
    const Worst w = linear_worst(s, a, b);
    if (w.deviation <= tolerance) continue;
    keep[w.index] = true;
    todo.emplace_back(a, w.index);
    todo.emplace_back(w.index, b);
  }
  std::vector<std::size_t> keys;
  for (std::size_t i = 0; i < n; ++i)
    if (keep[i]) keys.push_back(i);
  return keys;
}

// ---- spline: KME's spline through the keyframes ---------------------------------------------

// joint j's velocity at keyframe k of keys (at rest at the first and the last, as played)
double spline_tangent(const JointSamples& s, const std::vector<std::size_t>& keys, std::size_t k, std::size_t j) {
  if (k == 0 || k + 1 >= keys.size()) return 0.0;
  const std::size_t a = keys[k - 1], b = keys[k], c = keys[k + 1];
  return kernel::Spline::tangent(s.rows[a][j], s.rows[b][j], s.rows[c][j], s.times[b] - s.times[a], s.times[c] - s.times[b]);
}

// the worst sample of segments [first, last) of keys (segment k: keys[k] to keys[k + 1])
Worst spline_worst(const JointSamples& s, const std::vector<std::size_t>& keys, std::size_t first, std::size_t last) {
  Worst w;
  const std::size_t joints = s.rows.empty() ? 0 : s.rows.front().size();
  for (std::size_t k = first; k < last && k + 1 < keys.size(); ++k) {
    const std::size_t a = keys[k], b = keys[k + 1];
    const double T = s.times[b] - s.times[a];
    for (std::size_t j = 0; j < joints; ++j) {
      const double va = s.rows[a][j], vb = s.rows[b][j];
      if (!std::isfinite(va) || !std::isfinite(vb)) continue;
      const double ma = spline_tangent(s, keys, k, j), mb = spline_tangent(s, keys, k + 1, j);
      for (std::size_t i = a + 1; i < b; ++i) {
        const double v = s.rows[i][j];
        if (!std::isfinite(v)) continue;
        const double r = T > 0 ? (s.times[i] - s.times[a]) / T : 0.0;
        const double d = std::abs(kernel::Spline::value(va, vb, ma, mb, T, r) - v);
        if (d > w.deviation) w = {i, d, static_cast<int>(j)};
      }
    }
  }
  return w;
}

std::vector<std::size_t> spline_keys(const JointSamples& s, double tolerance) {
  const std::size_t n = s.times.size();
  std::vector<std::size_t> keys{0, n - 1};
  if (n <= 2) return std::vector<std::size_t>(keys.begin(), keys.begin() + static_cast<long>(n));
  // each segment too far gets its worst sample as a keyframe, until none is (every sample a
  // keyframe replays exactly, so this ends)
  for (bool added = true; added;) {
    added = false;
    std::vector<std::size_t> more;
    for (std::size_t k = 0; k + 1 < keys.size(); ++k) {
      const Worst w = spline_worst(s, keys, k, k + 1);
      if (w.deviation > tolerance) more.push_back(w.index);
    }
    if (more.empty()) break;
    added = true;
    keys.insert(keys.end(), more.begin(), more.end());
    std::sort(keys.begin(), keys.end());
    keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  }
  // then each keyframe goes whose neighbourhood (the segments whose tangents it sets) stays within
  for (std::size_t k = 1; k + 1 < keys.size();) {
    const std::size_t removed = keys[k];
    keys.erase(keys.begin() + static_cast<long>(k));
    const std::size_t first = k >= 2 ? k - 2 : 0, last = std::min(keys.size() - 1, k + 2);
    if (spline_worst(s, keys, first, last).deviation <= tolerance) continue;
    keys.insert(keys.begin() + static_cast<long>(k), removed);
    ++k;
  }
  return keys;
}

// ---- the motion -----------------------------------------------------------------------------

ReducedMotion build(const JointSamples& s, const std::vector<std::string>& joints, const std::vector<std::size_t>& keys,
                    Interpolation kind, std::size_t samples) {
  ReducedMotion out;
  out.samples = samples;
  out.kind = kind;
  out.motion.joints = joints;
  // the largest error of the replay, segment by segment
  for (std::size_t k = 0; k + 1 < keys.size(); ++k) {
    const Worst w = kind == Interpolation::spline ? spline_worst(s, keys, k, k + 1) : linear_worst(s, keys[k], keys[k + 1]);
    if (w.deviation > out.largest_error) {
      out.largest_error = w.deviation;
      out.joint = w.joint;
      out.time = s.times[w.index];
    }
  }
  double previous = 0;
  for (std::size_t k = 0; k < keys.size(); ++k) {
    const std::size_t i = keys[k];
    Pose pose;
    pose.time = std::max(0.0, s.times[i] - (k == 0 ? 0.0 : previous));
    pose.name = "pose " + std::to_string(k + 1);
    pose.interpolation = k == 0 ? Interpolation::linear : kind;
    pose.values.resize(joints.size());
    for (std::size_t j = 0; j < joints.size(); ++j)
      if (std::isfinite(s.rows[i][j])) pose.values[j] = s.rows[i][j];
    out.motion.poses.push_back(std::move(pose));
    previous = s.times[i];
  }
  return out;
}

}  // namespace

ReducedMotion reduce_to_keyframes(const JointSamples& samples, const std::vector<std::string>& joints, double tolerance,
                                  const ReduceOptions& options) {
  ReducedMotion out;
  out.samples = samples.times.size();
  out.motion.joints = joints;
  const std::size_t n = std::min(samples.times.size(), samples.rows.size());
  if (n == 0 || !(tolerance > 0)) return out;
  const JointSamples s = filled(samples, n, joints.size());
  const auto linear = linear_keys(s, tolerance);
  if (options.try_spline && n > 2) {
    const auto spline = spline_keys(s, tolerance);
    if (spline.size() < linear.size()) return build(s, joints, spline, Interpolation::spline, out.samples);
  }
  return build(s, joints, linear, Interpolation::linear, out.samples);
}

ReducedMotion reduce_to_keyframes(const JointSamples& samples, const std::vector<std::string>& joints, double tolerance) {
  return reduce_to_keyframes(samples, joints, tolerance, ReduceOptions{false});
}

}  // namespace kme
