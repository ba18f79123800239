// The curves view's logic, without widgets: the motion resolved by libkme's resolver (the one model
// kme-server plays, kme/interpolation/trajectory.hpp), the keyframes, Bezier handles and segments
// of the joints shown, the mapping between (time, value) and pixels, hit-testing, and the poses an
// edit produces (the Document applies them as one undo step). curves_view.* draws it and routes the
// mouse; the tests drive this directly.
//
// Time is the trajectory's: pose 0 at t = 0 (the motion as designed, at rest at its first pose),
// pose k at the end of segment k - 1, after velocity stretching and the playback time scale.
#pragma once

#include <optional>
#include <utility>
#include <vector>

#include <QPointF>
#include <QRectF>
#include <QSizeF>

#include "kme/interpolation/trajectory.hpp"
#include "kme/motion.hpp"
#include "kme/robot.hpp"

namespace kme::editor {

// a keyframe of a joint shown: pose `pose` sets `joint`
struct CurveKey {
  int pose = -1;
  int joint = -1;
  double time = 0;
  double value = 0;      // as played: clamped to the limits, a shared motor's follower coupled
  bool clamped = false;  // the pose's own value differs (beyond a limit, or a follower's)
};

// a Bezier control point: the out handle of `pose` (towards pose + 1) or its in handle
struct CurveHandle {
  int pose = -1;
  int joint = -1;
  bool out = false;
  double time = 0, value = 0;        // where it acts (bezier.hpp: at most half the segment long)
  double keyTime = 0, keyValue = 0;  // its keyframe
  bool given = false;                // the pose has handles for the joint (else the default)
};

// segment s: from pose s to pose s + 1
struct CurveSegment {
  int index = -1;
  int pose = -1;  // the pose it ends at (its kind is that pose's)
  kme::Interpolation kind = kme::Interpolation::linear;
  double start = 0, end = 0;
  double nominalEnd = 0;      // start + the pose's time (time scale applied)
  bool stretched = false;     // a velocity limit made it longer
  int limitingJoint = -1;     // the joint whose limit sets its duration
  double limitingSpeed = 0;   // that joint's limit, rad/s
};

// where things are on the widget, top to bottom: the legend, the time ruler (the playhead is
// scrubbed there), the findings lane, the plot, the pose blocks (curves_lanes.hpp) and under them
// the time labels; (t0..t1, v0..v1) fill the plot, and every lane shares its time axis
struct CurvesMapping {
  QRectF legend, ruler, findings, plot, blocks;
  double t0 = 0, t1 = 1, v0 = -1, v1 = 1;

  static CurvesMapping layout(QSizeF size, double t0, double t1, double v0, double v1);
  QPointF toScreen(double t, double v) const;
  double x(double t) const;
  double y(double v) const;
  double timeAt(double x) const;
  double valueAt(double y) const;
};

struct CurvesHit {
  // poseBlock: a pose's block (the upper line; pose 1's is the ease-in before 0), kindLabel: its kind
  // (the lower line), blockEdge: a block's right end (a pose's key time), findingLane: the lane
  enum class Kind { none, key, handle, playhead, ruler, kindLabel, segment, poseBlock, blockEdge, findingLane };
  Kind kind = Kind::none;
  int pose = -1;     // key, handle, poseBlock, blockEdge
  int joint = -1;    // key, handle
  bool out = false;  // handle
  int segment = -1;  // kindLabel, segment, blockEdge (also for key and handle: the segment at the point)
};

// the poses an edit replaces: (index, new pose)
using PoseChanges = std::vector<std::pair<int, kme::Pose>>;

class CurvesModel {
 public:
  // resolves the motion (motion.joints must be the robot's); timeScale: the playback scale
  void setMotion(const kme::Motion& motion, const kme::RobotDescription& robot, double timeScale = 1.0);
  void setJoints(std::vector<int> joints);  // the joints shown (wire order indices)

  const kme::Motion& motion() const { return motion_; }
  const kme::RobotDescription& robot() const { return robot_; }
  const kme::Trajectory& trajectory() const { return trajectory_; }
  const kme::JointLimits& limits() const { return limits_; }
  const std::vector<int>& joints() const { return joints_; }
  double timeScale() const { return timeScale_; }
  int poseCount() const { return static_cast<int>(motion_.poses.size()); }
  double duration() const { return trajectory_.duration(); }
  // the ease-in before pose 1, from wherever the robot is: pose 1's own time at the time scale (the
  // editor gives it at least RobotSync::minimumTransition and kme-server stretches it to keep the
  // joints within their approach speed when the robot is elsewhere); drawn before t = 0
  double easeIn() const;

  double keyTime(int pose) const;     // when pose `pose` is reached
  double keyValue(int pose, int joint) const;  // the joint's value there as played
  bool sets(int pose, int joint) const;        // the pose sets the joint
  std::vector<CurveKey> keys() const;          // of the joints shown, by joint then pose
  std::vector<CurveHandle> handles() const;    // of the bezier segments of the joints shown
  std::vector<CurveSegment> segments() const;
  CurveSegment segment(int s) const;
  int segmentAt(double t) const;  // the segment played at t (clamped to the first/last), -1 if none

  // the resolved curve: Trajectory::value at `count` evenly spaced times from t0 to t1 and at every
  // keyframe time between; times and one row of joints() values (wire order, every joint) per time
  struct Samples {
    std::vector<double> times;
    std::vector<std::vector<double>> rows;
  };
  Samples sample(double t0, double t1, int count) const;
  double value(int joint, double t) const;
  // the range of values of the joints shown (curves, keys and handles), at least 0.1 rad tall
  std::pair<double, double> valueRange() const { return range_; }

  // the robot's pose at t: every joint some pose up to the one being approached sets (with the
  // followers of a shared motor), at Trajectory::value(t); the others unset (they hold)
  kme::PoseValues poseAt(double t) const;

 private:
  void updateRange();

  kme::Motion motion_;
  kme::RobotDescription robot_;
  kme::JointLimits limits_;
  kme::Trajectory trajectory_;
  double timeScale_ = 1.0;
  std::vector<int> joints_;
  std::pair<double, double> range_{-1.0, 1.0};
};

// what is under the point (handles over keys over the playhead over the segment)
CurvesHit hitTest(const CurvesModel& model, const CurvesMapping& map, QPointF at, double playhead, double radius = 7.0);

// ---- edits (pure: the Document applies the result as one undo step; a drag recomputes from the
// motion as it was when the drag began, `origin`, so nothing drifts) ----

// the shortest pose time a key drag leaves (s, nominal)
inline constexpr double minimumPoseTime = 0.02;

// key (pose, joint) moved: its value to `value` (clamped to the joint's limits) when moveValue; the
// pose to time `time` when moveTime (the pose's time and the next pose's change so that every other
// key stays where it is; pose 0 does not move in time). Always the key's pose and (unless it is the
// first or the last) the next one, changed or not, so the moves of one drag fold into one step. The
// key of a joint that shares its dominant's motor moves the dominant (the robot plays it so)
PoseChanges moveKey(const kme::Motion& origin, const CurvesModel& originModel, int pose, int joint, double time,
                    double value, bool moveTime, bool moveValue);
// a Bezier handle dragged to (time, value): stored as Choregraphe's (dt, dvalue) of the pose's
// handles (the joint gets explicit handles; the other one keeps its place)
PoseChanges moveHandle(const kme::Motion& origin, const CurvesModel& originModel, int pose, int joint, bool out,
                       double time, double value);
// the joint's handles of that pose back to the default (nullopt)
PoseChanges resetHandles(const kme::Motion& motion, int pose, int joint);
// the block of pose `pose` (> 0) dragged so that the pose is reached at `time` (on origin's axis):
// its time becomes what that takes (at least minimumPoseTime, to 0.01 s), the later poses follow
PoseChanges retimePose(const kme::Motion& origin, const CurvesModel& originModel, int pose, double time);
// the segment ending at `pose` takes this kind
PoseChanges setKind(const kme::Motion& motion, int pose, kme::Interpolation kind);

}  // namespace kme::editor
