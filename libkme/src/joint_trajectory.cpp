#include "kme/joint_trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "kme/numbers.hpp"

namespace kme {

namespace {

TrajectoryMotion refused(std::string why, int point = -1) {
  TrajectoryMotion r;
  r.error = std::move(why);
  r.point = point;
  return r;
}

bool all_finite(const std::vector<double>& v) {
  return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

}  // namespace

TrajectoryMotion motion_from_trajectory(const JointTrajectory& trajectory, const std::vector<std::string>& joints,
                                        UnknownJoints unknown, std::size_t max_poses) {
  const std::size_t names = trajectory.joint_names.size();
  if (names == 0 || trajectory.points.empty()) return refused("no joint names or no points");
  if (trajectory.points.size() > max_poses)
    return refused(std::to_string(trajectory.points.size()) + " points, more than the " + std::to_string(max_poses) +
                   " KME plays as one motion");

  // each named joint's column in the robot's wire order (-1: left out)
  TrajectoryMotion result;
  std::vector<int> column(names, -1);
  std::set<std::string> seen;
  for (std::size_t c = 0; c < names; ++c) {
    const std::string& name = trajectory.joint_names[c];
    if (!seen.insert(name).second) return refused("joint " + name + " is named twice");
    const auto at = std::find(joints.begin(), joints.end(), name);
    if (at != joints.end()) {
      column[c] = static_cast<int>(at - joints.begin());
    } else if (unknown == UnknownJoints::refuse) {
      return refused("the robot has no joint " + name);
    } else {
      result.dropped.push_back(name);
    }
  }

  // one pose per point, its time the gap since the point before
  Motion motion;
  motion.joints = joints;
  motion.poses.reserve(trajectory.points.size());
  double last = 0, total = 0;
  for (std::size_t r = 0; r < trajectory.points.size(); ++r) {
    const TrajectoryPoint& point = trajectory.points[r];
    const int at = static_cast<int>(r);
    const double t = point.time_from_start;
    if (!std::isfinite(t) || t < 0 || (r > 0 && t <= last))
      return refused("times_from_start[" + std::to_string(r) + "] = " + format_double(t) +
                         " is not after the time before it",
                     at);
    if (point.positions.size() != names)
      return refused("point " + std::to_string(r) + " has " + std::to_string(point.positions.size()) +
                         " positions for " + std::to_string(names) + " joint names",
                     at);
    if (!point.velocities.empty() && point.velocities.size() != names)
      return refused("point " + std::to_string(r) + " has " + std::to_string(point.velocities.size()) +
                         " velocities for " + std::to_string(names) + " joint names (give one per joint, or none)",
                     at);
    if (!all_finite(point.positions) || !all_finite(point.velocities))
      return refused("point " + std::to_string(r) + " holds a value that is not a finite number", at);
    Pose pose;
    pose.name = "pose " + std::to_string(r + 1);
    pose.time = t - (r == 0 ? 0.0 : last);
    pose.values.assign(joints.size(), std::nullopt);
    for (std::size_t c = 0; c < names; ++c)
      if (column[c] >= 0) pose.values[static_cast<std::size_t>(column[c])] = point.positions[c];
    total += pose.time;
    last = t;
    motion.poses.push_back(std::move(pose));
  }
  if (total > 24 * 3600.0) return refused("the trajectory lasts " + format_double(total) + " s, more than 24 h");

  // velocities: each segment the cubic through its ends' positions and velocities, as Bezier
  // handles a third of the segment long (the time curve stays linear: the cubic exactly)
  for (std::size_t r = 0; r < trajectory.points.size(); ++r)
    if (!trajectory.points[r].velocities.empty()) result.velocities = true;
  if (result.velocities) {
    for (std::size_t r = 0; r < motion.poses.size(); ++r) {
      Pose& pose = motion.poses[r];
      pose.interpolation = Interpolation::bezier;
      pose.handles.assign(joints.size(), std::nullopt);
      const std::vector<double>& v = trajectory.points[r].velocities;
      const double in = pose.time / 3;
      const double out = r + 1 < motion.poses.size() ? motion.poses[r + 1].time / 3 : 0.0;
      for (std::size_t c = 0; c < names; ++c) {
        if (column[c] < 0) continue;
        const double speed = v.empty() ? 0.0 : v[c];  // a point without velocities: at rest there
        pose.handles[static_cast<std::size_t>(column[c])] = JointHandles{{-in, -speed * in}, {out, speed * out}};
      }
    }
  }
  result.motion = std::move(motion);
  return result;
}

}  // namespace kme
