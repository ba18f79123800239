// The Record controls (thin: RecordController does the work): the Record button beside Capture
// (Record, Cancel during the countdown, Stop while recording; its tool tip says why it cannot
// start), the Recording bar over the pose table (the countdown, the recording's time and samples,
// then the result and its tolerance), the live trace in the Curves view, and installRecorder(),
// which puts them into the main window.
#pragma once

#include <QElapsedTimer>
#include <QTimer>
#include <QWidget>

class QAction;
class QDoubleSpinBox;
class QLabel;
class QPushButton;

namespace kme::editor {

class MainWindow;
class RecordController;

class RecordBar final : public QWidget {
  Q_OBJECT
 public:
  RecordBar(RecordController* recorder, QWidget* parent = nullptr);
  QLabel* label() const { return label_; }
  QDoubleSpinBox* toleranceBox() const { return tolerance_; }
  QPushButton* doneButton() const { return done_; }

 private:
  void refresh();
  void onTolerance(double value);

  RecordController* recorder_;
  QLabel* dot_;
  QLabel* label_;
  QLabel* toleranceLabel_;
  QDoubleSpinBox* tolerance_;
  QPushButton* done_;
  QElapsedTimer lastChange_;  // spin box steps in quick succession fold into one undo step
};

// what installRecorder made (the tests drive them)
struct RecordUi {
  RecordController* controller = nullptr;
  QAction* action = nullptr;  // the Record button's (also in the Robot menu; Ctrl+R)
  RecordBar* bar = nullptr;
};

// the Record button beside Capture, the bar over the pose table, the chains from the Stiffness
// panel, the trace in the Curves view, Esc to cancel or stop, and the window's close waits for the
// hold rule
RecordUi installRecorder(MainWindow* window);

}  // namespace kme::editor
