// The Record controls (thin: RecordController does the work): the Record button beside Capture
// (Record, Cancel during the countdown, Stop while recording; its tool tip says why it cannot
// start), the Recording bar beside the Curves status line (the countdown, the recording's time and samples,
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
  void refresh();  // shown or hidden, its words, from the recorder
  // while the bar shows beside `beside`, `above` gives up of its minimum what the bar is taller, so
  // the dock (and the window) keep their size
  void takeRoomFrom(QWidget* above, QWidget* beside) {
    above_ = above;
    beside_ = beside;
  }

 private:
  void onTolerance(double value);

  RecordController* recorder_;
  QLabel* dot_;
  QLabel* label_;
  QLabel* toleranceLabel_;
  QDoubleSpinBox* tolerance_;
  QPushButton* done_;
  QWidget* above_ = nullptr;
  QWidget* beside_ = nullptr;
  QElapsedTimer lastChange_;  // spin box steps in quick succession fold into one undo step
};

// what installRecorder made (the tests drive them)
struct RecordUi {
  RecordController* controller = nullptr;
  QAction* action = nullptr;  // the Record button's (also in the Robot menu; Ctrl+R)
  RecordBar* bar = nullptr;
};

// the Record button beside Capture, the bar beside the Curves status line, the chains from the Stiffness
// panel, the trace in the Curves view, Esc to cancel or stop, and the window's close waits for the
// hold rule
RecordUi installRecorder(MainWindow* window);

}  // namespace kme::editor
