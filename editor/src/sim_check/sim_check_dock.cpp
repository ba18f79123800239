#include "sim_check/sim_check_dock.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>
#include <limits>
#include <numbers>
#include <utility>

#include <QAction>
#include <QComboBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QMenu>
#include <QMenuBar>
#include <QPushButton>
#include <QTableWidget>
#include <QThread>
#include <QToolButton>
#include <QVBoxLayout>

#include "document.hpp"
#include "kme/analysis/sim_check.hpp"
#include "kme/body/model.hpp"
#include "main_window.hpp"
#include "panels/sequence_panel.hpp"
#include "pose_table_model.hpp"
#include "robot_controller.hpp"
#include "robot_link.hpp"

namespace kme::editor {
namespace {

QString fixed(double v, int digits) { return QString::number(v, 'f', digits); }
double degrees(double rad) { return rad * 180.0 / std::numbers::pi; }
QString poseText(int pose) { return pose >= 0 ? QString::number(pose + 1) : QStringLiteral("-"); }

QTableWidget* table(const QStringList& headers) {
  auto* t = new QTableWidget(0, static_cast<int>(headers.size()));
  t->setHorizontalHeaderLabels(headers);
  t->verticalHeader()->hide();
  t->setEditTriggers(QAbstractItemView::NoEditTriggers);
  t->setSelectionBehavior(QAbstractItemView::SelectRows);
  t->setSelectionMode(QAbstractItemView::SingleSelection);
  t->horizontalHeader()->setStretchLastSection(true);
  return t;
}

// the start choices in the order the combo box lists them; the fourth stands at the selected pose
using Kind = analysis::SimStart::Kind;
constexpr Kind kStarts[] = {Kind::standing, Kind::face_up, Kind::face_down, Kind::standing, Kind::side_left, Kind::side_right};
constexpr int kAtSelectedPose = 3;

void setRow(QTableWidget* t, int row, const QStringList& cells) {
  for (int c = 0; c < cells.size(); ++c) {
    auto* item = new QTableWidgetItem(cells[c]);
    if (c > 0) item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
    t->setItem(row, c, item);
  }
}

}  // namespace

SimCheckDock::SimCheckDock(MainWindow* window) : QDockWidget(QStringLiteral("Simulation check"), window), window_(window) {
  setObjectName(QStringLiteral("simCheckDock"));
  check_ = new QAction(QStringLiteral("Check in &simulation"), this);
  check_->setObjectName(QStringLiteral("actionCheckInSimulation"));
  check_->setShortcut(QKeySequence(QStringLiteral("F7")));  // F5 plays, F6 steps
  check_->setToolTip(QStringLiteral("Play the motion on the robot's physics model as kme-server would (kme check --sim) "
                                    "and show what happened"));
  connect(check_, &QAction::triggered, this, &SimCheckDock::check);
  try_ = new QAction(QStringLiteral("&Try on the simulated robot"), this);
  try_->setObjectName(QStringLiteral("actionTryInSimulation"));
  try_->setShortcut(QKeySequence(QStringLiteral("Shift+F7")));
  try_->setToolTip(QStringLiteral("On the connected simulated robot (kme-server --backend sim): lie down in pose 1 as the "
                                  "start says (or stand up), play the motion, and check the same start for the verdict"));
  connect(try_, &QAction::triggered, this, &SimCheckDock::tryOnRobot);
  const auto enableTry = [this](const SimStatus& s) {
    try_->setEnabled(s.simulated);
    try_->setStatusTip(s.simulated ? try_->toolTip() : QStringLiteral("needs a connection to kme-server --backend sim"));
  };
  connect(window_->link(), &RobotLink::simStatusChanged, this, enableTry);
  enableTry(window_->link()->simStatus());

  start_ = new QComboBox;
  start_->addItem(QStringLiteral("Standing"));
  start_->addItem(QStringLiteral("Face up, in pose 1"));
  start_->addItem(QStringLiteral("Face down, in pose 1"));
  start_->addItem(QStringLiteral("Standing at the selected pose"));
  start_->addItem(QStringLiteral("On its left side, in pose 1"));
  start_->addItem(QStringLiteral("On its right side, in pose 1"));
  start_->setToolTip(QStringLiteral("where the robot is when the motion starts; a lying robot lies in the motion's "
                                    "first pose and the check asks whether it stands up"));
  auto* run = new QToolButton;
  run->setDefaultAction(check_);
  run->setToolButtonStyle(Qt::ToolButtonTextOnly);
  auto* live = new QToolButton;
  live->setDefaultAction(try_);
  live->setToolButtonStyle(Qt::ToolButtonTextOnly);
  summary_ = new QLabel(QStringLiteral("Not checked yet: press Check in simulation (F7)."));
  summary_->setWordWrap(true);
  summary_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  // times on the Curves view's axis: seconds from pose 1 (the run's approach to it comes before 0)
  findings_ = table({QStringLiteral("Finding"), QStringLiteral("Pose"), QStringLiteral("at s"), QStringLiteral("What")});
  joints_ = table({QStringLiteral("Joint"), QStringLiteral("Track peak rad"), QStringLiteral("at s"),
                   QStringLiteral("Torque peak N m"), QStringLiteral("RMS N m"), QStringLiteral("At limit")});
  const QString axis = QStringLiteral("seconds from pose 1, on the Curves view's time axis (negative: while the robot "
                                      "went to pose 1); the messages count from the start of the run");
  findings_->horizontalHeaderItem(2)->setToolTip(axis);
  joints_->horizontalHeaderItem(2)->setToolTip(axis);
  // a finding's pose becomes the current one in the pose table
  connect(findings_, &QTableWidget::cellClicked, this, [this](int row, int) {
    if (!report_ || row < 0 || row >= static_cast<int>(report_->findings.size())) return;
    const int pose = report_->findings[static_cast<std::size_t>(row)].pose;
    if (pose >= 0 && pose < static_cast<int>(window_->document()->motion().poses.size()))
      window_->document()->setCurrentRow(pose);
  });

  // a report of another motion, or of the motion before an edit, says it is out of date
  connect(window_->document(), &Document::motionReset, this,
          [this] { markStale(QStringLiteral("another motion was opened")); });
  connect(window_->document(), &Document::motionEdited, this,
          [this] { markStale(QStringLiteral("the motion was edited since")); });
  // a motion that says how it starts (a .kmotion's "start") is checked from there
  connect(window_->document(), &Document::motionReset, this, [this] {
    const std::string& start = window_->document()->motion().start;
    if (start == "standing") start_->setCurrentIndex(0);
    if (const auto lying = analysis::split_lying(start))
      for (int i = 0; i < static_cast<int>(std::size(kStarts)); ++i)
        if (kStarts[i] == lying->kind) start_->setCurrentIndex(i);
  });

  auto* body = new QWidget;
  auto* layout = new QVBoxLayout(body);
  // the start on one row, the two ways to try it on the next (a narrow dock keeps both visible)
  auto* top = new QHBoxLayout;
  top->addWidget(new QLabel(QStringLiteral("Start:")));
  top->addWidget(start_, 1);
  layout->addLayout(top);
  auto* buttons = new QHBoxLayout;
  buttons->addWidget(run);
  buttons->addWidget(live);
  buttons->addStretch(1);
  layout->addLayout(buttons);
  layout->addWidget(summary_);
  layout->addWidget(findings_, 1);
  layout->addWidget(joints_, 2);
  setWidget(body);
}

SimCheckDock::~SimCheckDock() {
  if (thread_) thread_->wait();  // a check takes a few seconds at most
}

void SimCheckDock::check() {
  if (thread_) return;  // one at a time
  raise();  // its tab in front: the report is what the user asked for
  const Document* doc = window_->document();
  const kme::Motion motion = doc->motion();
  const kme::RobotDescription robot = doc->robot();
  if (motion.poses.empty()) {
    summary_->setText(QStringLiteral("No poses to check."));
    return;
  }
  if (robot.model_file.empty()) {
    summary_->setText(QStringLiteral("Robot %1 has no physics model (<model> in its description): nothing to simulate.")
                          .arg(QString::fromStdString(robot.name)));
    return;
  }
  analysis::SimCheckOptions options;
  const int start = std::clamp(start_->currentIndex(), 0, static_cast<int>(std::size(kStarts)) - 1);
  options.start.kind = kStarts[start];
  // the motion's own goal, if it says one (else: stand-up from lying, stay-up standing)
  options.goal = analysis::goal_named(motion.goal).value_or(analysis::SimGoal::automatic);
  // standing at the selected pose, or lying in the first (as kme check --sim --start face-up)
  const int row = start == kAtSelectedPose ? std::clamp(doc->currentRow(), 0, static_cast<int>(motion.poses.size()) - 1) : 0;
  if (start == kAtSelectedPose || options.start.lying())
    options.start.pose = analysis::whole_pose(motion, robot, static_cast<std::size_t>(row));
  options.keep_series = true;  // which poses it lies in, for the pose table
  auto result = std::make_shared<analysis::SimReport>();
  // the worker: loads the model and simulates; nothing of the window is touched there
  thread_ = QThread::create([motion, robot, options, result] {
    std::string error;
    const auto body = body::BodyModel::load(robot, &error);
    if (!body) {
      result->error = error;
      return;
    }
    *result = analysis::simulate(motion, body, options);
  });
  const QString name = QString::fromStdString(robot.name);
  connect(thread_, &QThread::finished, this, [this, result, name] {
    thread_->deleteLater();
    thread_ = nullptr;
    check_->setEnabled(true);
    show(result, name);
  });
  check_->setEnabled(false);
  summary_->setText(QStringLiteral("Simulating %1 poses on %2…").arg(motion.poses.size()).arg(name));
  thread_->start();
}

void SimCheckDock::tryOnRobot() {
  const Document* doc = window_->document();
  const kme::Motion motion = doc->motion();
  if (motion.poses.empty()) {
    summary_->setText(QStringLiteral("No poses to try."));
    return;
  }
  RobotLink* link = window_->link();
  if (!link->simStatus().simulated) {
    summary_->setText(QStringLiteral("Try on the simulated robot needs a connection to a kme-server running the sim "
                                     "backend (kme-server --backend sim; Robot ▸ Connect)."));
    return;
  }
  // where it starts: lying in pose 1 (its unset joints at the rest pose), else standing up again
  const int start = std::clamp(start_->currentIndex(), 0, static_cast<int>(std::size(kStarts)) - 1);
  const Kind kind = kStarts[start];
  const SimPlacement placement = kind == Kind::face_up     ? SimPlacement::faceUp
                                 : kind == Kind::face_down ? SimPlacement::faceDown
                                 : kind == Kind::side_left ? SimPlacement::sideLeft
                                 : kind == Kind::side_right ? SimPlacement::sideRight
                                                            : SimPlacement::standing;
  if (placement == SimPlacement::standing) {
    link->simReset(SimPlacement::standing);
    tried_ = QStringLiteral("On the simulated robot: stood up at its rest pose and played from pose 1.");
  } else {
    link->simReset(placement, kme::Pose::full(analysis::whole_pose(motion, doc->robot(), 0)));
    tried_ = QStringLiteral("On the simulated robot: laid %1 in pose 1 and played.")
                 .arg(QString::fromLatin1(analysis::to_string(kind)));
  }
  // the same order on the link's worker: lie down, then play from pose 1
  window_->document()->setCurrentRow(0);
  window_->controller()->play();
  // the verdict: the check of the same start (the same physics, in lock-step)
  check();
  if (!thread_) summary_->setText(std::exchange(tried_, QString()) + QLatin1Char(' ') + summary_->text());
}

void SimCheckDock::markStale(const QString& why) {
  if (!report_ || stale_ || thread_) return;
  stale_ = true;
  summary_->setText(QStringLiteral("<i style='color:#a05000'>Out of date: %1. Press Check in simulation (F7) again.</i><br>%2")
                        .arg(why, summary_->text()));
  findings_->setEnabled(false);
  joints_->setEnabled(false);
}

void SimCheckDock::show(std::shared_ptr<analysis::SimReport> report, const QString& robot) {
  report_ = std::move(report);
  stale_ = false;
  findings_->setEnabled(true);
  joints_->setEnabled(true);
  const analysis::SimReport& r = *report_;
  findings_->setRowCount(0);
  joints_->setRowCount(0);
  if (!r.error.empty()) {
    summary_->setText((std::exchange(tried_, QString()) +
                       QStringLiteral(" Not simulated: %1").arg(QString::fromStdString(r.error))).trimmed());
    emit checked();
    return;
  }
  // the poses it lay in (most of their cycles off its feet), marked in the pose table
  {
    const std::size_t poses = window_->document()->motion().poses.size();
    std::vector<int> off(poses, 0), all(poses, 0);
    for (std::size_t c = 0; c < r.series.pose.size() && c < r.series.on_feet.size(); ++c) {
      const int p = r.series.pose[c];
      if (p < 0 || static_cast<std::size_t>(p) >= poses) continue;
      ++all[static_cast<std::size_t>(p)];
      off[static_cast<std::size_t>(p)] += r.series.on_feet[c] ? 0 : 1;
    }
    std::vector<char> lying(poses, 0);
    bool any = false;
    for (std::size_t p = 0; p < poses; ++p) any = any || (lying[p] = all[p] > 0 && 2 * off[p] > all[p]);
    // how the torso lay when the robot reached each pose (the last cycle moving into it)
    constexpr double unknown = std::numeric_limits<double>::quiet_NaN();
    std::vector<std::array<double, 2>> angles(poses, {unknown, unknown});
    for (std::size_t c = 0; c < r.series.pose.size() && c < r.series.roll.size() && c < r.series.pitch.size(); ++c) {
      const int p = r.series.pose[c];
      if (p >= 0 && static_cast<std::size_t>(p) < poses) angles[static_cast<std::size_t>(p)] = {r.series.roll[c], r.series.pitch[c]};
    }
    window_->sequence()->model()->setLying(any ? std::move(lying) : std::vector<char>{},
                                           QStringLiteral("starting %1").arg(QString::fromStdString(r.start)),
                                           std::move(angles));
  }
  // the verdict for the goal (stand-up from a lying start, else stay-up): green only when met
  const QString verdict = QString::fromStdString(r.verdict).toHtmlEscaped();
  // an unmet goal shouts its first words (up to ':', or the first word: "FELL at 0.91 s")
  QString shown = verdict.left(1).toUpper() + verdict.mid(1);
  if (!r.goal_met) {
    qsizetype cut = shown.indexOf(QLatin1Char(':'));
    if (cut < 0) cut = shown.indexOf(QLatin1Char(' '));
    if (cut < 0) cut = shown.size();
    shown = shown.left(cut).toUpper() + shown.mid(cut);
  }
  const QString what = QStringLiteral("<b style='color:%1'>%2</b>")
                           .arg(r.goal_met ? QStringLiteral("#27ae60") : QStringLiteral("#c0392b"), shown);
  const QString tried = std::exchange(tried_, QString());
  summary_->setText(
      (tried.isEmpty() ? QString() : tried.toHtmlEscaped() + QStringLiteral(" The check of the same start:<br>")) +
      QStringLiteral("%1 — %2, starting %3; %4 s simulated in %5 s.<br>Torso at the end: %6 m, roll %7°, pitch %8°; "
                     "end pose within %9 rad. %10")
          .arg(what, robot, QString::fromStdString(r.start), fixed(r.simulated, 2), fixed(r.wall, 2), fixed(r.torso_height, 3),
               fixed(degrees(r.roll), 1), fixed(degrees(r.pitch), 1), fixed(r.end_error, 3))
          .arg(r.findings.empty() ? QStringLiteral("No findings.")
                                  : QStringLiteral("%1 finding%2:").arg(r.findings.size()).arg(r.findings.size() > 1 ? "s" : "")));
  // the run's times moved onto the motion's axis, as the Curves view draws it: 0 at pose 1
  const double fromPose1 = kme::analysis::first_pose_time(r.series);
  const auto motionTime = [&](double t) { return fixed(t - fromPose1, 2); };
  findings_->setRowCount(static_cast<int>(r.findings.size()));
  for (std::size_t i = 0; i < r.findings.size(); ++i) {
    const auto& f = r.findings[i];
    setRow(findings_, static_cast<int>(i),
           {QString::fromStdString(f.kind), poseText(f.pose), motionTime(f.time), QString::fromStdString(f.message)});
  }
  joints_->setRowCount(static_cast<int>(r.joints.size()));
  for (std::size_t j = 0; j < r.joints.size(); ++j) {
    const auto& s = r.joints[j];
    setRow(joints_, static_cast<int>(j),
           {QString::fromStdString(s.name), fixed(s.peak_error, 3), motionTime(s.peak_error_time), fixed(s.peak_torque, 2),
            fixed(s.rms_torque, 2), QStringLiteral("%1 %").arg(fixed(100 * s.saturated, 0))});
  }
  joints_->resizeColumnsToContents();
  emit checked();
}

SimCheckDock* installSimCheck(MainWindow* window) {
  auto* dock = new SimCheckDock(window);
  // a tab beside the Curves, so the 3D view has the right column to itself and the window fits
  // 1280x800 (the Curves stay in front until a check runs, which brings its report forward)
  window->addBottomTab(dock);
  // the action in the Simulator menu, the dock's toggle in the View menu
  if (QMenu* simulator = window->menu(QStringLiteral("Simulator"))) {
    simulator->addSeparator();
    simulator->addAction(dock->checkAction());
    simulator->addAction(dock->tryAction());
  }
  if (QMenu* view = window->menu(QStringLiteral("View"))) {
    QAction* toggle = dock->toggleViewAction();
    toggle->setObjectName(QStringLiteral("actionSimCheckDock"));
    view->addAction(toggle);
  }
  window->addAction(dock->checkAction());  // its shortcut works with the menu closed
  window->addAction(dock->tryAction());
  return dock;
}

}  // namespace kme::editor
