#include "kme/interpolation/resample.hpp"

#include <algorithm>
#include <cmath>

#include "kme/interpolation/trajectory.hpp"
#include "kme/numbers.hpp"

namespace kme {

Resampled resample_linear(const Motion& motion, const JointLimits& limits, double period) {
  if (!(period > 0) || !std::isfinite(period)) period = default_resample_period;
  Resampled out;
  out.motion.robot = motion.robot;
  out.motion.joints = motion.joints;
  out.motion.comment = motion.comment;
  out.motion.goal = motion.goal;
  out.motion.start = motion.start;
  if (motion.poses.empty()) return out;
  const Trajectory t = resolve(motion, limits);
  const std::size_t n = t.joints();
  std::vector<double> row(n), exact(n), a(n);

  // the first pose, as the trajectory starts at it
  Pose first;
  first.name = motion.poses[0].name;
  first.time = motion.poses[0].time;
  first.values = Pose::full(std::vector<double>(t.start_pose().begin(), t.start_pose().end()));
  first.stiffness = motion.poses[0].stiffness;
  out.motion.poses.push_back(first);

  for (std::size_t s = 0; s < t.segments(); ++s) {
    const SegmentInfo& seg = t.segment(s);
    const std::size_t steps =
        seg.kind == Interpolation::linear ? 1 : std::max<std::size_t>(1, static_cast<std::size_t>(std::floor(seg.duration / period + 1e-9)));
    const double step = seg.duration / static_cast<double>(steps);
    // the previous pose written, for the deviation of the linear steps from the curve
    for (std::size_t j = 0; j < n; ++j) a[j] = *out.motion.poses.back().values[j];
    for (std::size_t i = 1; i <= steps; ++i) {
      if (i == steps) t.keyframe(s, row);  // keyframes exactly
      else t.value(seg.start + step * static_cast<double>(i), row);
      Pose p;
      p.name = i == steps ? motion.poses[seg.pose].name : std::string();
      p.time = step;
      p.values = Pose::full(row);
      // a stiffness begins with the transition into its pose: with the first step
      if (i == 1) p.stiffness = motion.poses[seg.pose].stiffness;
      // how far the straight step strays from the curve (ten points inside it)
      for (int k = 1; k < 10 && seg.kind != Interpolation::linear; ++k) {
        const double u = k / 10.0;
        const double time = seg.start + step * (static_cast<double>(i - 1) + u);
        t.value(time, exact);
        for (std::size_t j = 0; j < n; ++j) {
          const double d = std::fabs(a[j] + (row[j] - a[j]) * u - exact[j]);
          if (d > out.deviation) {
            out.deviation = d;
            out.joint = static_cast<int>(j);
            out.time = time;
          }
        }
      }
      a = row;
      out.motion.poses.push_back(std::move(p));
    }
  }
  return out;
}

std::string resample_note(const Resampled& r, const Motion& original, const RobotDescription& robot, double period) {
  std::string where = r.joint >= 0 && static_cast<std::size_t>(r.joint) < robot.size()
                          ? " (" + robot.joints[static_cast<std::size_t>(r.joint)].name + ", " + format_fixed(r.time, 2) +
                                " s after the first pose)"
                          : "";
  return "the motion has interpolation kinds other than linear: resampled every " + format_double(period * 1000) +
         " ms for linear playback, " + std::to_string(original.poses.size()) + " poses became " +
         std::to_string(r.motion.poses.size()) + "; largest deviation " + format_fixed(r.deviation, 4) + " rad" + where;
}

Motion linear_poses(const Motion& motion, const RobotDescription& robot, double period, Diagnostics& notes) {
  if (motion.all_linear()) return motion;
  Resampled r = resample_linear(motion, joint_limits(robot), period);
  notes.warn("", 0, resample_note(r, motion, robot, period));
  return std::move(r.motion);
}

}  // namespace kme
