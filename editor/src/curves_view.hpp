// The curves view: the joints chosen, over time, as the robot will play them (CurvesModel: libkme's
// resolved trajectory), drawn with QPainter. Keyframes are points, the trajectory lines, segments a
// velocity limit stretches are shaded and say which joint limits them, Bezier handles are squares
// on their keys. Drag a key (value and time; Shift: one axis), drag a handle, click a segment's
// kind in its pose block under the plot (or right-click a segment) to change it, drag a block's
// right end to retime its pose (later poses follow): each is an edit of the Document, one undo step
// per drag. A click on a block selects its pose (again: loads it into the sliders). The findings
// lane over the plot and the pose blocks under it share its time axis (curves_lanes.hpp). Click
// or drag in the time ruler above the plot (or the playhead) to scrub: scrubbed(t) is emitted and
// the Scrubber decides what moves. The wheel zooms time, a double-click fits the whole motion.
#pragma once

#include <functional>
#include <utility>
#include <vector>

#include <QColor>
#include <QPointF>
#include <QWidget>

#include "curves_model.hpp"

namespace kme::editor {

class Document;

class CurvesView final : public QWidget {
  Q_OBJECT
 public:
  explicit CurvesView(Document* document, QWidget* parent = nullptr);

  const CurvesModel& model() const { return model_; }
  void setJoints(const std::vector<int>& joints);
  void setTimeScale(double scale);
  double playhead() const { return playhead_; }
  void setPlayhead(double t);  // display only: nothing is sent, no signal
  CurvesMapping mapping() const;
  void fit();  // the whole motion in time
  static QColor color(int index);  // of the index-th joint shown
  // the polylines last painted, in (time, value), one per joint shown (tests compare them with
  // Trajectory::value)
  const std::vector<std::vector<QPointF>>& paintedCurves() const { return painted_; }
  // the kind menu of a segment (right-click, or a click on its kind under the plot); public for tests
  void showKindMenu(int segment, int joint, QPoint globalPos);
  // what is under a point, in words (the tool tip and the panel's status line)
  QString describe(QPointF at) const;
  // a recording's samples drawn under the curves as they come (record/): per joint (wire index) its
  // (time, value) points on the motion's time axis; not part of the motion. Empty: none
  using Trace = std::vector<std::pair<int, std::vector<QPointF>>>;
  void setTrace(Trace trace);
  const Trace& trace() const { return trace_; }

 signals:
  void scrubbed(double t, bool final);  // the user moved the playhead
  void hovered(const QString& text);
  void jointsShownChanged();

 protected:
  void paintEvent(QPaintEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  void mouseDoubleClickEvent(QMouseEvent* event) override;
  void contextMenuEvent(QContextMenuEvent* event) override;
  void wheelEvent(QWheelEvent* event) override;
  bool event(QEvent* event) override;
  QSize sizeHint() const override { return {900, 300}; }
  QSize minimumSizeHint() const override { return {320, 160}; }

 private:
  enum class Drag { none, scrub, key, handle, retime };
  void rebuild();
  void scrubTo(double x, bool final);
  void dragTo(QPointF at, bool shift);
  int shownIndex(int joint) const;
  void paintAxes(class QPainter& p, const CurvesMapping& m) const;
  void paintSegments(class QPainter& p, const CurvesMapping& m) const;
  void paintTrace(class QPainter& p, const CurvesMapping& m) const;
  std::pair<double, double> shownRange() const;  // the curves' values and the trace's

  Document* document_;
  CurvesModel model_;
  double timeScale_ = 1.0;
  double playhead_ = 0;
  double t0_ = 0, t1_ = 1;
  bool zoomed_ = false;
  bool rangeFrozen_ = false;
  std::pair<double, double> range_{-1, 1};
  // the drag in progress
  Drag drag_ = Drag::none;
  CurvesHit pressed_;
  QPointF pressAt_;
  bool moved_ = false;
  int lockAxis_ = 0;  // Shift: 1 time only, 2 value only
  kme::Motion origin_;
  CurvesModel originModel_;
  int selectedPose_ = -1, selectedJoint_ = -1;
  std::vector<std::vector<QPointF>> painted_;
  Trace trace_;
  double traceEnd_ = 0;  // the last sample's time
};

}  // namespace kme::editor
