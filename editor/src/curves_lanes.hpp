// The two lanes of the Curves view that share the plot's time axis (curves_view.* draws the plot
// between them, and one playhead crosses all three):
//  - above the plot, the findings lane: what kme check finds along the motion, as red bars; bars
//    that touch on screen merge into one that names its kinds ("torque · zmp"), so a motion with
//    hundreds of findings reads as a few bars, not a red wall over the curves;
//  - below it, the pose sequence as blocks: pose k's block spans its transition, from the key
//    before it to its own key, with the pose's number and name over its time and kind (a stretched
//    one says by how much and why). Pose 1's block is the ease-in before t = 0, from wherever the
//    robot is, hatched: it is not part of the motion's length and its length is a lower bound.
// The logic (what is drawn where) is pure and tested; paint*() only draw it.
#pragma once

#include <vector>

#include <QString>
#include <QStringList>

#include "curves_model.hpp"
#include "kme/check.hpp"

class QFont;
class QPainter;

namespace kme::editor {

// one bar of the findings lane, in pixels on the mapping it was made for
struct FindingBar {
  double x0 = 0, x1 = 0;
  QStringList kinds;          // distinct kinds, in the order met
  std::vector<int> findings;  // indices into the list given
};

// the findings about a time of the motion (pose >= 0), each at least `minimumWidth` px wide (an
// instant, or a finding of a pose: a band at its moment), merged where they touch within 2 px;
// bars entirely outside the plot are left out, the others clipped to it
std::vector<FindingBar> findingBars(const std::vector<kme::Finding>& findings, const CurvesMapping& map,
                                    double minimumWidth = 6.0);

// one block of the pose lane: pose `pose` reached at `end`; segment -1 for the ease-in
struct PoseBlock {
  int pose = -1;
  int segment = -1;
  double start = 0, end = 0;  // s on the view's axis
  bool easeIn() const { return segment < 0; }
};
std::vector<PoseBlock> poseBlocks(const CurvesModel& model);

// the two lines of a block: "6 legs spread wide", "1.22 s · minimum-jerk" (stretched: "×1.40
// RKneePitch"; the ease-in: "ease-in ≥ 1.00 s")
QString blockTitle(const CurvesModel& model, const PoseBlock& block);
QString blockDetail(const CurvesModel& model, const PoseBlock& block);

// the findings under x, one line each (at most `lines`, then "… and N more"); empty if none
QString describeFindingsAt(const std::vector<kme::Finding>& findings, const CurvesMapping& map, double x, int lines = 6);

void paintFindingLane(QPainter& p, const CurvesMapping& map, const std::vector<kme::Finding>& findings, const QFont& font);
void paintPoseBlocks(QPainter& p, const CurvesMapping& map, const CurvesModel& model, int currentRow, const QFont& font);

}  // namespace kme::editor
