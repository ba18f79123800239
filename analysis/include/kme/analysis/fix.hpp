// kme/analysis/fix.hpp - fixes offered for what `kme check` finds (`kme fix`, the editor's "fix
// this"): each change listed, the motion otherwise left exactly as it was.
//
//   stretch   lengthens only the transitions that break a velocity, acceleration or (peak) torque
//             limit, each as little as needed: its time is bisected between the original and
//             max_factor x the original, with the analysis itself as the judge, to within
//             `tolerance` (and rounded up to the millisecond the files keep)
//   clamp     values outside a joint's limits, or nearer to them than `margin`, set to
//             limit -/+ margin (a joint whose range is narrower than two margins: its middle)
//
//   auto fixed = kme::analysis::stretch(motion, model, {});
//   for (const FixChange& c : fixed.changes) std::cout << describe(c, motion, robot) << "\n";
#pragma once

#include <string>
#include <vector>

#include "kme/analysis/analysis.hpp"

namespace kme::analysis {

struct FixChange {
  int pose = -1;        // 0-based
  int joint = -1;       // wire order; -1: the pose's transition time
  double before = 0, after = 0;  // rad, or s for a time
  FindingKind reason = FindingKind::limit;  // what it fixes
  std::string detail;   // the finding it fixes, in words ("RKneePitch 812 rad/s^2, max 400")
};

struct FixResult {
  Motion motion;                  // the fixed motion
  std::vector<FixChange> changes; // in pose order
  std::vector<Finding> unfixed;   // findings of the fixed kinds still there (e.g. a pose too heavy to hold)
};

struct StretchOptions {
  // velocity, acceleration and torque by default (torque: the peaks against the stall torque; a
  // sustained RMS over the nominal torque is not made better by going slower)
  std::vector<FindingKind> kinds = {FindingKind::velocity, FindingKind::acceleration, FindingKind::torque};
  double max_factor = 20;   // a transition is never made longer than this x its time
  double tolerance = 0.005; // relative: the stretched time is at most this much longer than needed
};

// the kinds stretch() fixes: velocity, acceleration, torque
bool stretchable(FindingKind kind);

// `analysis` gives the file, start pose, rate and thresholds; its kinds are replaced by options.kinds
FixResult stretch(const Motion& motion, const body::BodyModelPtr& model, const AnalysisOptions& analysis,
                  const StretchOptions& options = {});
// the same by the robot's description (its model loaded; without one only velocity and acceleration
// can be judged, as `kme check` does)
FixResult stretch(const Motion& motion, const RobotDescription& robot, const AnalysisOptions& analysis,
                  const StretchOptions& options = {});
// one transition only (the editor's "stretch this segment"): the same bisection on pose `pose`
FixResult stretch_pose(const Motion& motion, const body::BodyModelPtr& model, const AnalysisOptions& analysis,
                       int pose, const StretchOptions& options = {});

// margin (rad, >= 0) from each limit; `pose` >= 0: that pose only (the editor's "clamp this pose")
FixResult clamp(const Motion& motion, const RobotDescription& robot, double margin, int pose = -1);

// "pose 3 'kick': time 0.200 s -> 0.412 s (acceleration: RKneePitch ...)" / "pose 2: HeadYaw 2.1000 -> 2.0357 rad (...)"
std::string describe(const FixChange& change, const Motion& motion, const RobotDescription& robot);

}  // namespace kme::analysis
