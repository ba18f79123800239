// The Curves dock: the joints to plot (a checkable list, by chain; "Moving" picks the joints that
// move most), the curves view, and a line saying what is under the mouse or at the playhead. The
// playhead scrubs through the Scrubber; while the robot plays, it follows the playback.
#pragma once

#include <vector>

#include <QWidget>

class QHBoxLayout;
class QLabel;
class QListWidget;
class QListWidgetItem;

namespace kme::editor {

class CurvesView;
class Document;
class RobotController;
class RobotLink;
class Scrubber;

class CurvesPanel final : public QWidget {
  Q_OBJECT
 public:
  CurvesPanel(Document* document, RobotLink* link, RobotController* controller, QWidget* parent = nullptr);
  CurvesView* view() const { return view_; }
  Scrubber* scrubber() const { return scrubber_; }
  QListWidget* jointList() const { return list_; }
  QLabel* statusLine() const { return status_; }
  // a widget beside the status line, sharing its row (the Recording bar, record/)
  void addStatusWidget(QWidget* widget, int stretch = 0);
  std::vector<int> shownJoints() const;
  void showJoints(const std::vector<int>& joints);
  // up to `count` joints, those that travel furthest in the motion first
  void showMovingJoints(int count = 4);

 signals:
  void message(const QString& text, bool isError);

 private:
  void fillList();
  void onItemChanged(QListWidgetItem* item);
  void refreshSwatches();
  void showPlayheadStatus();

  Document* document_;
  RobotController* controller_;
  CurvesView* view_;
  Scrubber* scrubber_;
  QListWidget* list_;
  QLabel* status_;
  QHBoxLayout* statusRow_;
  bool filling_ = false;
  int progressPose_ = -1;       // the pose the playback approached at its last progress event
  double progressOffset_ = 0;  // playhead time - server elapsed time
};

}  // namespace kme::editor
