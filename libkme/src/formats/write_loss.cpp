// What writing changed of how a motion plays (kme/formats/write_loss.hpp): both motions resolved on
// the robot and compared sample by sample.
#include "kme/formats/write_loss.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "kme/interpolation/trajectory.hpp"
#include "kme/numbers.hpp"

namespace kme {

namespace {

// the motion's joints as the robot's, in its order: joints it lacks dropped, joints it adds unset
Motion in_robot_order(const Motion& motion, const RobotDescription& robot) {
  Motion out;
  out.robot = robot.name;
  out.joints = robot.joint_names();
  std::vector<int> from(out.joints.size(), -1);
  for (std::size_t j = 0; j < out.joints.size(); ++j) {
    auto it = std::find(motion.joints.begin(), motion.joints.end(), out.joints[j]);
    if (it != motion.joints.end()) from[j] = static_cast<int>(it - motion.joints.begin());
  }
  out.poses.reserve(motion.poses.size());
  for (const Pose& p : motion.poses) {
    Pose q;
    q.name = p.name;
    q.time = p.time;
    q.interpolation = p.interpolation;
    q.values.resize(out.joints.size());
    if (!p.handles.empty()) q.handles.resize(out.joints.size());
    for (std::size_t j = 0; j < out.joints.size(); ++j) {
      const int f = from[j];
      if (f < 0) continue;
      if (static_cast<std::size_t>(f) < p.values.size()) q.values[j] = p.values[f];
      if (!p.handles.empty() && static_cast<std::size_t>(f) < p.handles.size()) q.handles[j] = p.handles[f];
    }
    out.poses.push_back(std::move(q));
  }
  return out;
}

// the pose of the motion whose transition is played at t, a keyframe's time its own pose's: the
// first segment ending at or after t
std::size_t pose_at(const Trajectory& t, double time, std::size_t poses) {
  if (t.segments() == 0) return 0;
  std::size_t lo = 0, hi = t.segments() - 1;
  while (lo < hi) {
    const std::size_t mid = (lo + hi) / 2;
    if (t.segment(mid).end() >= time) hi = mid;
    else lo = mid + 1;
  }
  return std::min(poses - 1, t.segment(lo).pose);
}

}  // namespace

MeasuredLoss measure_loss(const Motion& original, const Motion& written, const RobotDescription& robot, double step) {
  MeasuredLoss out;
  if (original.poses.empty()) {
    out.not_measured = "the motion has no poses";
    return out;
  }
  if (written.poses.empty()) {
    out.not_measured = "the file read back holds no poses";
    return out;
  }
  // both played from their first pose on the robot, as kme sample plays them
  const JointLimits limits = joint_limits(robot);
  const Trajectory a = resolve(in_robot_order(original, robot), limits);
  const Trajectory b = resolve(in_robot_order(written, robot), limits);
  const std::size_t n = a.joints();
  std::vector<double> va(n), vb(n);
  std::vector<Deviation> per_joint(n), per_pose(original.poses.size());
  for (std::size_t j = 0; j < n; ++j) per_joint[j].joint = robot.joints[j].name;
  // one instant compared: every joint's difference into its own and its pose's largest
  const auto compare = [&](double t) {
    a.value(t, va);
    b.value(t, vb);
    const std::size_t pose = pose_at(a, t, original.poses.size());
    for (std::size_t j = 0; j < n; ++j) {
      // (a joint neither motion has set is NaN in both: the same)
      const bool both_nan = std::isnan(va[j]) && std::isnan(vb[j]);
      const double d = both_nan ? 0.0 : std::isnan(va[j] - vb[j]) ? INFINITY : std::abs(va[j] - vb[j]);
      if (d > per_joint[j].largest) per_joint[j] = {per_joint[j].joint, d, pose, t};
      if (d > per_pose[pose].largest) per_pose[pose] = {per_joint[j].joint, d, pose, t};
    }
  };
  // every step until both are over (at most kMaxSteps of them: a motion of hours is compared more
  // coarsely, never for hours), and every keyframe of either
  constexpr double kMaxSteps = 2e6;
  const double end = std::max(a.duration(), b.duration());
  step = std::max(step, end / kMaxSteps);
  const auto steps = static_cast<std::size_t>(std::ceil(end / step));
  for (std::size_t i = 0; i <= steps; ++i) compare(std::min(end, static_cast<double>(i) * step));
  for (const Trajectory* t : {&a, &b})
    for (std::size_t s = 0; s < t->segments(); ++s) compare(t->segment(s).end());
  out.measured = true;
  for (auto& d : per_joint)
    if (d.largest > deviation_tolerance) out.joints.push_back(std::move(d));
  std::stable_sort(out.joints.begin(), out.joints.end(),
                   [](const Deviation& x, const Deviation& y) { return x.largest > y.largest; });
  for (auto& d : per_pose)
    if (d.largest > deviation_tolerance) out.poses.push_back(std::move(d));
  return out;
}

MeasuredLoss measure_written_loss(const Motion& original, std::string_view bytes, MotionFormat format,
                                  const RobotDescription& robot, const std::string& name) {
  MotionReadOptions options;
  options.motion = name;
  const auto read = read_motion_text(bytes, format, "the written file", &robot, options);
  if (!read.motion || read.diagnostics.has_errors()) {
    MeasuredLoss out;
    out.not_measured = "the written file does not read back (" +
                       (read.diagnostics.has_errors() ? read.diagnostics.first_error() : std::string("no motion")) + ")";
    return out;
  }
  return measure_loss(original, *read.motion, robot);
}

namespace {
// "pose 3 \"lift\"" (a name the reader made up, "pose 3", not repeated)
std::string pose_words(std::size_t pose, const Motion& original) {
  std::string where = "pose " + std::to_string(pose + 1);
  if (pose < original.poses.size() && !original.poses[pose].name.empty() && original.poses[pose].name != where)
    where += " \"" + original.poses[pose].name + "\"";
  return where;
}
// "0.0021 rad (0.12 deg)": three significant digits, small as they come
std::string angle_words(double rad) {
  char text[64];
  std::snprintf(text, sizeof text, "%.3g rad (%.3g deg)", rad, rad * 180.0 / std::numbers::pi);
  return text;
}
}  // namespace

std::string deviation_line(const Deviation& d, const Motion& original) {
  if (!std::isfinite(d.largest)) return d.joint + ": not a number in one of them, " + pose_words(d.pose, original);
  return d.joint + ": up to " + angle_words(d.largest) + ", " + pose_words(d.pose, original) + ", " +
         format_fixed(d.time, 3) + " s after the first pose";
}

std::string loss_summary(const MeasuredLoss& measured, const Motion& original) {
  if (!measured.measured) return "the motion exactly as it plays, perhaps (not measured: " + measured.not_measured + ")";
  if (measured.joints.empty()) return {};
  const Deviation& worst = measured.joints.front();
  const auto count = [](std::size_t n, const char* one) { return std::to_string(n) + " " + one + (n == 1 ? "" : "s"); };
  return "the motion exactly as it plays: up to " + angle_words(worst.largest) + " off, " + worst.joint + " at " +
         pose_words(worst.pose, original) + ", " + format_fixed(worst.time, 3) + " s after the first pose; " +
         count(measured.joints.size(), "joint") + " off in " + count(measured.poses.size(), "pose");
}

}  // namespace kme
