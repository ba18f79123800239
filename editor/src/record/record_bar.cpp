#include "record/record_bar.hpp"

#include <algorithm>

#include <QAction>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QMenu>
#include <QMenuBar>
#include <QPushButton>
#include <QSignalBlocker>
#include <QStatusBar>
#include <QTableView>
#include <QToolButton>
#include <QVBoxLayout>

#include "curves_view.hpp"
#include "document.hpp"
#include "main_window.hpp"
#include "panels/curves_panel.hpp"
#include "panels/sequence_panel.hpp"
#include "panels/stiffness_panel.hpp"
#include "record/record_controller.hpp"
#include "robot_link.hpp"

namespace kme::editor {

using State = RecordController::State;

RecordBar::RecordBar(RecordController* recorder, QWidget* parent) : QWidget(parent), recorder_(recorder) {
  setObjectName(QStringLiteral("recordBar"));
  setAutoFillBackground(true);
  auto* layout = new QHBoxLayout(this);
  layout->setContentsMargins(6, 0, 4, 0);
  dot_ = new QLabel(QStringLiteral("●"));
  layout->addWidget(dot_);
  label_ = new QLabel;
  label_->setObjectName(QStringLiteral("recordStatus"));
  label_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  label_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);  // a long summary never widens the window
  label_->setMinimumWidth(120);
  layout->addWidget(label_, 1);
  toleranceLabel_ = new QLabel(QStringLiteral("tolerance"));
  layout->addWidget(toleranceLabel_);
  tolerance_ = new QDoubleSpinBox;
  tolerance_->setObjectName(QStringLiteral("recordTolerance"));
  tolerance_->setRange(0.001, 0.5);
  tolerance_->setDecimals(3);
  tolerance_->setSingleStep(0.005);
  tolerance_->setSuffix(QStringLiteral(" rad"));
  tolerance_->setKeyboardTracking(false);
  tolerance_->setValue(recorder_->tolerance());
  tolerance_->setToolTip(QStringLiteral("how close the recorded poses' replay stays to every sample: larger, fewer poses; "
                                        "each change replaces the recorded poses (one undo step)"));
  layout->addWidget(tolerance_);
  done_ = new QPushButton(QStringLiteral("Done"));
  done_->setObjectName(QStringLiteral("recordDone"));
  done_->setToolTip(QStringLiteral("keep the recorded poses as they are and close this bar (the samples are let go)"));
  layout->addWidget(done_);
  // as tall as the status line beside it, near enough: the dock keeps its height
  for (QWidget* w : std::initializer_list<QWidget*>{tolerance_, done_}) w->setMaximumHeight(20);
  setMaximumHeight(22);

  connect(tolerance_, &QDoubleSpinBox::valueChanged, this, &RecordBar::onTolerance);
  connect(done_, &QPushButton::clicked, recorder_, &RecordController::discard);
  for (auto signal : {&RecordController::samplesAdded, &RecordController::resultChanged})
    connect(recorder_, signal, this, &RecordBar::refresh);
  connect(recorder_, &RecordController::stateChanged, this, &RecordBar::refresh);
  connect(recorder_, &RecordController::countdownChanged, this, &RecordBar::refresh);
  refresh();
}

void RecordBar::onTolerance(double value) {
  // steps less than 0.6 s apart (an arrow held, the wheel) are one undo step
  const bool merge = lastChange_.isValid() && lastChange_.elapsed() < 600;
  lastChange_.start();
  if (const QString why = recorder_->setTolerance(value, merge); !why.isEmpty()) emit recorder_->message(why, true);
}

void RecordBar::refresh() {
  const State s = recorder_->state();
  const bool shown = s != State::idle || recorder_->hasRecording();
  setVisible(shown);
  if (above_ && beside_) {
    const int taller = std::max(0, sizeHint().height() - beside_->sizeHint().height());
    above_->setMinimumHeight(shown && taller > 0 ? std::max(60, above_->minimumSizeHint().height() - taller) : 0);
  }
  const bool after = s == State::idle;
  toleranceLabel_->setVisible(after);
  tolerance_->setVisible(after);
  done_->setVisible(after);
  const bool live = s == State::recording || s == State::starting;
  QPalette p = palette();
  p.setColor(QPalette::Window, live ? QColor(255, 232, 230) : s == State::countdown ? QColor(255, 244, 214) : QColor(236, 242, 250));
  setPalette(p);
  dot_->setStyleSheet(QStringLiteral("color: %1; font-size: 10pt;").arg(live ? "#D02020" : s == State::countdown ? "#D08000" : "#7080A0"));
  const QString chains = recorder_->recordingChains();
  switch (s) {
    case State::countdown:
      label_->setText(QStringLiteral("<b>Recording %1 in %2…</b> get ready to move it by hand (Cancel stops the countdown)")
                          .arg(chains).arg(recorder_->countdownLeft()));
      break;
    case State::starting: label_->setText(QStringLiteral("<b>Making %1 limp…</b>").arg(chains)); break;
    case State::recording:
      label_->setText(QStringLiteral("<b>REC %1</b> %2 s · %3 samples at %4 Hz — move it by hand; Stop ends it")
                          .arg(chains).arg(recorder_->elapsed(), 0, 'f', 1).arg(recorder_->samples().times.size()).arg(recorder_->rate));
      break;
    case State::stopping:
      label_->setText(QStringLiteral("<b>Stopping:</b> %1 is made stiff again once it is held where it is").arg(chains));
      break;
    case State::idle: {
      // short: the tolerance is beside it, the whole summary in the tool tip and Messages
      const auto n = recorder_->samples().times.size();
      QString text = recorder_->resultApplies()
                         ? QStringLiteral("<b>%1</b>: poses %2–%3 (%4) from %5 samples, %6 s; largest %7 rad")
                               .arg(chains).arg(recorder_->firstRow() + 1).arg(recorder_->firstRow() + recorder_->poseCount())
                               .arg(recorder_->poseCount()).arg(n).arg(recorder_->elapsed(), 0, 'f', 1)
                               .arg(recorder_->reduced().largest_error, 0, 'f', 4)
                         : QStringLiteral("<b>%1</b>: %2 samples, %3 s kept, not in the motion as recorded (edited, undone or refused): "
                                          "a new tolerance inserts them again")
                               .arg(chains).arg(n).arg(recorder_->elapsed(), 0, 'f', 1);
      label_->setText(text);
      label_->setToolTip(recorder_->summary());
      break;
    }
  }
  if (s != State::idle) label_->setToolTip(label_->text());
  const QSignalBlocker block(tolerance_);
  tolerance_->setValue(recorder_->tolerance());
}

namespace {

// the Record button right after Capture in the sequence panel's row of buttons
void placeBesideCapture(MainWindow* window, QAction* record) {
  for (auto* b : window->sequence()->findChildren<QToolButton*>()) {
    if (b->defaultAction() != window->actions().capture) continue;
    QLayout* row = b->parentWidget() ? b->parentWidget()->layout() : nullptr;
    if (!row) break;
    auto* button = new QToolButton;
    button->setObjectName(QStringLiteral("recordButton"));
    button->setDefaultAction(record);
    button->setToolButtonStyle(Qt::ToolButtonTextOnly);
    button->setMinimumHeight(b->minimumHeight());
    button->setStyleSheet(QStringLiteral("font-weight: bold;"));
    // the items after Capture come out and go back after the new button
    const int at = row->indexOf(b);
    std::vector<QLayoutItem*> rest;
    while (row->count() > at + 1) rest.push_back(row->takeAt(at + 1));
    row->addWidget(button);
    for (QLayoutItem* item : rest) row->addItem(item);
    return;
  }
}

// the button's words: what a click does now, and why it cannot start
void refreshAction(QAction* a, RecordController* r) {
  const State s = r->state();
  const QString why = r->unavailableReason();
  a->setEnabled(s == State::idle ? why.isEmpty() : s != State::stopping);
  switch (s) {
    case State::idle:
      a->setText(QStringLiteral("● Record"));
      a->setToolTip(why.isEmpty() ? QStringLiteral("Record %1 by moving it by hand: after a %2-s countdown it goes limp; Stop "
                                                   "ends it and the recording becomes poses after the selected one (Ctrl+R)")
                                        .arg(r->chainNames()).arg(r->countdownSeconds)
                                  : why);
      break;
    case State::countdown:
      a->setText(QStringLiteral("Cancel (%1)").arg(r->countdownLeft()));
      a->setToolTip(QStringLiteral("cancel the countdown: nothing goes limp"));
      break;
    case State::starting:
    case State::recording:
      a->setText(QStringLiteral("■ Stop recording"));
      a->setToolTip(QStringLiteral("end the recording: the chains become stiff where they are held, the samples become poses"));
      break;
    case State::stopping:
      a->setText(QStringLiteral("Stopping…"));
      a->setToolTip(QStringLiteral("waiting until every recorded joint is within 0.1 rad of its hold"));
      break;
  }
}

}  // namespace

RecordUi installRecorder(MainWindow* window) {
  RecordUi ui;
  auto* r = ui.controller = new RecordController(window->document(), window->link(), window->controller(), window);
  auto* a = ui.action = new QAction(QStringLiteral("● Record"), window);
  a->setObjectName(QStringLiteral("actionRecord"));
  a->setShortcut(QKeySequence(QStringLiteral("Ctrl+R")));
  QObject::connect(a, &QAction::triggered, r, &RecordController::toggle);
  placeBesideCapture(window, a);
  if (QMenu* robot = window->menu(QStringLiteral("Robot"))) {
    robot->addSeparator();
    robot->addAction(a);
  }
  const auto update = [a, r] { refreshAction(a, r); };
  QObject::connect(r, &RecordController::availabilityChanged, a, update);
  QObject::connect(r, &RecordController::countdownChanged, a, update);
  update();

  // the chains ticked in the Stiffness panel
  StiffnessPanel* stiffness = window->stiffness();
  const auto chains = [r, stiffness] { r->setChains(stiffness->recordChains()); };
  QObject::connect(stiffness, &StiffnessPanel::recordChainsChanged, r, chains);
  chains();

  // the bar under the curves, where the trace and the recorded poses' curves are, beside their status line
  CurvesPanel* curves = window->curves();
  ui.bar = new RecordBar(r);
  curves->addStatusWidget(ui.bar, 3);
  ui.bar->takeRoomFrom(curves->view(), curves->statusLine());
  ui.bar->refresh();

  // Esc (Stop) cancels the countdown or ends the recording too
  QObject::connect(window->actions().stop, &QAction::triggered, r, [r] {
    if (r->state() == State::countdown) r->cancel();
    else if (r->busy()) r->stop();
  });
  QObject::connect(r, &RecordController::message, window, &MainWindow::showMessage);
  QObject::connect(r, &RecordController::status, window, [window](const QString& t) { window->statusBar()->showMessage(t, 10000); });
  window->installEventFilter(r);

  // the live trace: the recorded joints plotted, their samples under the curves (at most 10 times a second)
  auto* traceTimer = new QTimer(r);
  traceTimer->setSingleShot(true);
  traceTimer->setInterval(100);
  QObject::connect(traceTimer, &QTimer::timeout, curves, [r, curves] {
    const CurvesModel& m = curves->view()->model();
    const bool shown = r->busy() || r->resultApplies();
    double firstAt = 0;
    if (r->resultApplies()) firstAt = m.keyTime(r->firstRow());
    else if (const int row = r->insertionRow(); row >= 0) firstAt = m.keyTime(row) + 1.0 * m.timeScale();
    curves->view()->setTrace(shown ? r->trace(firstAt) : CurvesView::Trace{});
  });
  const auto later = [traceTimer] {
    if (!traceTimer->isActive()) traceTimer->start();
  };
  QObject::connect(r, &RecordController::samplesAdded, traceTimer, later);
  QObject::connect(r, &RecordController::resultChanged, traceTimer, later);
  QObject::connect(r, &RecordController::stateChanged, curves, [r, curves, window](State s) {
    // the countdown and the recording in front, the recorded joints plotted
    if (s == State::countdown)
      if (auto* dock = window->findChild<QDockWidget*>(QStringLiteral("curvesDock"))) dock->raise();
    if (s == State::recording) curves->showJoints(r->recordedJoints());
  });
  return ui;
}

}  // namespace kme::editor
