#include "refine/refine_dialog.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include <QAction>
#include <QCheckBox>
#include <QCloseEvent>
#include <QComboBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QMenu>
#include <QProgressBar>
#include <QPushButton>
#include <QRegularExpression>
#include <QSpinBox>
#include <QThread>
#include <QVBoxLayout>

#include "document.hpp"
#include "kme/analysis/refine.hpp"
#include "kme/body/model.hpp"
#include "main_window.hpp"
#include "refine/refine_curves.hpp"
#include "simulator_menu.hpp"

namespace kme::editor {
namespace {

QString fixed(double v, int digits) { return QString::number(v, 'f', digits); }
QString percent(double rate) { return QStringLiteral("%1 %").arg(fixed(100 * rate, 0)); }
QString secondsOrDash(double s) { return s >= 0 ? QStringLiteral("%1 s").arg(fixed(s, 2)) : QStringLiteral("–"); }
QString signedRad(double d) { return QStringLiteral("%1%2 rad").arg(d > 0 ? QStringLiteral("+") : QString(), fixed(d, 3)); }

QSpinBox* spinBox(int low, int high, int value, const QString& tip) {
  auto* s = new QSpinBox;
  s->setRange(low, high);
  s->setValue(value);
  s->setToolTip(tip);
  s->setAccelerated(true);
  return s;
}

// the summary's table: a row of before and after
QString row(const QString& name, const QString& before, const QString& after) {
  return QStringLiteral("<tr><td>%1</td><td align=right>&nbsp;&nbsp;%2</td><td align=right>&nbsp;&nbsp;%3</td></tr>")
      .arg(name, before, after);
}

}  // namespace

RefineDialog::RefineDialog(MainWindow* window) : QDialog(window), window_(window) {
  setObjectName(QStringLiteral("refineDialog"));
  const Document* doc = window_->document();
  const kme::Motion& motion = doc->motion();
  setWindowTitle(QStringLiteral("Refine in simulation — %1").arg(doc->displayName()));

  // the goal: the motion's own by default (auto), as kme refine takes it
  goal_ = new QComboBox;
  goal_->addItem(motion.goal.empty() ? QStringLiteral("auto (stand-up from lying, else end-pose)")
                                     : QStringLiteral("%1 (the motion's own)").arg(QString::fromStdString(motion.goal)),
                 QStringLiteral("auto"));
  for (const char* g : {"stand-up", "stay-up", "end-pose"}) goal_->addItem(QString::fromLatin1(g), QString::fromLatin1(g));
  goal_->setToolTip(QStringLiteral("what success is: stand-up (upright at the end, held), stay-up (no fall), end-pose "
                                   "(no fall, ending in the last pose)"));
  // the start: the motion's own by default, else standing; any text kme refine --start takes
  start_ = new QComboBox;
  start_->setEditable(true);
  for (const char* s : {"standing", "face-up", "face-down", "side-left", "side-right"}) start_->addItem(QString::fromLatin1(s));
  start_->setCurrentText(QString::fromStdString(analysis::start_text({}, motion)));
  start_->setToolTip(QStringLiteral("where the robot starts, as kme refine --start: standing, pose:N, or face-up, "
                                    "face-down, side-left, side-right (in pose 1; LYING@N in pose N, LYING:rest in the "
                                    "rest pose)"));
  budget_ = spinBox(2, 10000000, 1000, QStringLiteral("simulated rollouts in all, the seed's included (kme refine --budget)"));
  budget_->setSuffix(QStringLiteral(" rollouts"));
  trials_ = spinBox(1, 10000, 8, QStringLiteral("randomized robots every candidate is played on, the same for every "
                                                "candidate (kme refine --trials-per-candidate)"));
  seed_ = spinBox(0, std::numeric_limits<int>::max(), 1,
                  QStringLiteral("seed of the robots and of the search: the same seed gives the same result"));
  varyTime_ = new QCheckBox(QStringLiteral("transition times"));
  varyJoints_ = new QCheckBox(QStringLiteral("joint values"));
  varyTime_->setChecked(true);
  varyJoints_->setChecked(true);
  joints_ = new QLineEdit;
  joints_->setPlaceholderText(QStringLiteral("every joint a pose sets"));
  joints_->setToolTip(QStringLiteral("only these joints get offsets (names, separated by commas or spaces)"));

  form_ = new QWidget;
  auto* form = new QFormLayout(form_);
  form->setContentsMargins(0, 0, 0, 0);
  form->addRow(QStringLiteral("Goal:"), goal_);
  form->addRow(QStringLiteral("Start:"), start_);
  auto* numbers = new QHBoxLayout;
  numbers->addWidget(budget_, 2);
  numbers->addWidget(new QLabel(QStringLiteral("Trials per candidate:")));
  numbers->addWidget(trials_, 1);
  numbers->addWidget(new QLabel(QStringLiteral("Seed:")));
  numbers->addWidget(seed_, 1);
  form->addRow(QStringLiteral("Budget:"), numbers);
  auto* vary = new QHBoxLayout;
  vary->addWidget(varyTime_);
  vary->addWidget(varyJoints_);
  vary->addWidget(new QLabel(QStringLiteral("of")));
  vary->addWidget(joints_, 1);
  form->addRow(QStringLiteral("Vary:"), vary);

  // the run: start and cancel, the rollouts, the generation's line
  startButton_ = new QPushButton(QStringLiteral("&Start"));
  cancelButton_ = new QPushButton(QStringLiteral("&Cancel Run"));
  cancelButton_->setToolTip(QStringLiteral("stop at the end of this generation with the best motion so far"));
  progress_ = new QProgressBar;
  progress_->setFormat(QStringLiteral("%v of %m rollouts"));
  progress_->setRange(0, budget_->value());
  progress_->setValue(0);
  status_ = new QLabel(QStringLiteral("Only the simulation runs: the connected robot does not move."));
  status_->setObjectName(QStringLiteral("refineStatus"));
  status_->setWordWrap(true);
  auto* run = new QHBoxLayout;
  run->addWidget(startButton_);
  run->addWidget(cancelButton_);
  run->addWidget(progress_, 1);

  // the result: before and after, the curves of a joint
  summary_ = new QLabel;
  summary_->setObjectName(QStringLiteral("refineSummary"));
  summary_->setWordWrap(true);
  summary_->setTextFormat(Qt::RichText);
  summary_->setAlignment(Qt::AlignTop | Qt::AlignLeft);
  summary_->setMinimumWidth(260);
  plotJoint_ = new QComboBox;
  plotJoint_->setToolTip(QStringLiteral("the joint plotted: the refined curve over the original, as the robot plays them"));
  curves_ = new RefineCurves;
  auto* plotColumn = new QVBoxLayout;
  auto* plotTop = new QHBoxLayout;
  plotTop->addWidget(new QLabel(QStringLiteral("Joint:")));
  plotTop->addWidget(plotJoint_, 1);
  plotColumn->addLayout(plotTop);
  plotColumn->addWidget(curves_, 1);
  auto* resultBox = new QGroupBox(QStringLiteral("Result"));
  auto* result = new QHBoxLayout(resultBox);
  result->addWidget(summary_, 2);
  result->addLayout(plotColumn, 3);

  applyButton_ = new QPushButton(QStringLiteral("&Apply"));
  applyButton_->setToolTip(QStringLiteral("replace the motion's poses by the refined ones (one undo step)"));
  discardButton_ = new QPushButton(QStringLiteral("&Discard"));
  discardButton_->setToolTip(QStringLiteral("close, the motion as it was"));
  auto* bottom = new QHBoxLayout;
  bottom->addStretch(1);
  bottom->addWidget(applyButton_);
  bottom->addWidget(discardButton_);

  auto* layout = new QVBoxLayout(this);
  layout->addWidget(form_);
  layout->addLayout(run);
  layout->addWidget(status_);
  layout->addWidget(resultBox, 1);
  layout->addLayout(bottom);

  connect(startButton_, &QPushButton::clicked, this, [this] { start(); });
  connect(cancelButton_, &QPushButton::clicked, this, &RefineDialog::cancel);
  connect(applyButton_, &QPushButton::clicked, this, [this] { apply(); });
  connect(discardButton_, &QPushButton::clicked, this, &QDialog::close);
  connect(budget_, &QSpinBox::valueChanged, this, [this](int v) {
    if (!running()) progress_->setRange(0, v);
  });
  connect(plotJoint_, &QComboBox::currentIndexChanged, this, [this](int i) {
    if (i >= 0) curves_->setJoint(plotJoint_->itemData(i).toInt());
  });
  startButton_->setDefault(true);
  setRunning(false);
  resize(920, 620);
}

RefineDialog::~RefineDialog() {
  // a run stops at its next generation; the window waits for it (the worker holds nothing of ours)
  if (cancel_) cancel_->store(true);
  if (thread_) {
    thread_->wait();
    delete thread_;
  }
}

QString RefineDialog::start() {
  if (running()) return QStringLiteral("a run is in progress");
  const Document* doc = window_->document();
  const kme::Motion motion = doc->motion();
  const kme::RobotDescription robot = doc->robot();
  if (motion.poses.empty()) return fail(QStringLiteral("The motion has no poses: nothing to refine."));
  if (robot.model_file.empty())
    return fail(QStringLiteral("Robot %1 has no physics model (<model> in its description): nothing to simulate.")
                    .arg(QString::fromStdString(robot.name)));

  // the options as kme refine fills them: the start and goal texts, the motion's own by default
  analysis::RefineOptions o;
  std::string error;
  const std::string startText = analysis::start_text(start_->currentText().trimmed().toStdString(), motion);
  const auto where = analysis::parse_start(startText, motion, robot, nullptr, &error);
  if (!where)
    return fail(QStringLiteral("Start '%1': %2.").arg(QString::fromStdString(startText), QString::fromStdString(error)));
  o.trials.check.start = *where;
  o.trials.check.goal = analysis::goal_for(goal_->currentData().toString().toStdString(), motion);
  o.trials.trials = trials_->value();
  o.trials.seed = static_cast<std::uint64_t>(seed_->value());
  o.seed = o.trials.seed;
  o.budget = budget_->value();
  o.vary_time = varyTime_->isChecked();
  o.vary_joints = varyJoints_->isChecked();
  for (const QString& j : joints_->text().split(QRegularExpression(QStringLiteral("[,\\s]+")), Qt::SkipEmptyParts))
    o.joints.push_back(j.toStdString());

  // the worker: loads the model and searches; progress and the end come back queued to this thread
  cancel_ = std::make_shared<std::atomic<bool>>(false);
  o.cancelled = [flag = cancel_] { return flag->load(); };
  o.progress = [this](const analysis::RefineProgress& p) {
    QMetaObject::invokeMethod(
        this, [this, p] { onProgress(p.generation, p.candidates, p.rollouts, p.rejected, p.best_success_rate, p.seed_success_rate); },
        Qt::QueuedConnection);
  };
  seed_motion_ = motion;
  robot_ = robot;
  auto result = std::make_shared<analysis::RefineReport>();
  thread_ = QThread::create([motion, robot, o, result] {
    std::string loadError;
    const auto body = body::BodyModel::load(robot, &loadError);
    if (!body) {
      result->error = loadError;
      return;
    }
    *result = analysis::refine(motion, body, o);
  });
  connect(thread_, &QThread::finished, this, [this, result] {
    report_ = result;
    onFinished();
  });
  report_.reset();
  summary_->clear();
  progress_->setRange(0, static_cast<int>(o.budget));
  progress_->setValue(0);
  status_->setStyleSheet({});
  status_->setText(QStringLiteral("Scoring the motion itself on %1 randomized robots…").arg(o.trials.trials));
  setRunning(true);
  thread_->start();
  return {};
}

void RefineDialog::cancel() {
  if (!running() || !cancel_) return;
  cancel_->store(true);
  cancelButton_->setEnabled(false);
  status_->setText(status_->text() + QStringLiteral(" — stopping at the end of this generation…"));
}

QString RefineDialog::apply() {
  if (running()) return QStringLiteral("a run is in progress");
  if (!report_ || !report_->error.empty() || !report_->improved) return QStringLiteral("nothing refined to apply");
  Document* doc = window_->document();
  if (!(doc->motion() == seed_motion_))
    return fail(QStringLiteral("The motion was edited since the run started: Start again to refine it as it is now."));
  // every pose replaced in one command: one undo step restores the original
  std::vector<std::pair<int, kme::Pose>> poses;
  for (std::size_t i = 0; i < report_->motion.poses.size(); ++i) poses.emplace_back(static_cast<int>(i), report_->motion.poses[i]);
  const QString why = doc->replacePoses(std::move(poses), QStringLiteral("Refine in Simulation"));
  if (!why.isEmpty()) return fail(QStringLiteral("Not applied: %1").arg(why));
  window_->showMessage(QStringLiteral("Applied the refined motion (success %1 → %2 on its trials); Edit ▸ Undo restores "
                                      "the original.")
                           .arg(percent(report_->before.success_rate), percent(report_->after.success_rate)),
                       false);
  accept();
  return {};
}

void RefineDialog::closeEvent(QCloseEvent* event) {
  // a run in progress stops first (at its generation's end); the dialog closes when it has
  if (running()) {
    cancel();
    closeAfterRun_ = true;
    event->ignore();
    return;
  }
  QDialog::closeEvent(event);
}

void RefineDialog::reject() {
  if (running()) {
    cancel();
    closeAfterRun_ = true;
    return;
  }
  QDialog::reject();
}

void RefineDialog::onProgress(int generation, long candidates, long rollouts, long rejected, double best, double seedRate) {
  if (!running()) return;
  progress_->setValue(static_cast<int>(std::min<long>(rollouts, progress_->maximum())));
  status_->setText(QStringLiteral("Generation %1: %2 candidates (%3 rejected), %4 rollouts; best %5 (the motion itself %6)%7")
                       .arg(generation)
                       .arg(candidates)
                       .arg(rejected)
                       .arg(rollouts)
                       .arg(percent(best), percent(seedRate),
                            cancel_ && cancel_->load() ? QStringLiteral(" — stopping…") : QString()));
  emit progressed(generation, static_cast<qint64>(rollouts));
}

void RefineDialog::onFinished() {
  thread_->deleteLater();
  thread_ = nullptr;
  setRunning(false);
  if (closeAfterRun_) {
    close();
    return;
  }
  if (!report_->error.empty()) fail(QStringLiteral("Not refined: %1.").arg(QString::fromStdString(report_->error)));
  else showReport();
  setRunning(false);  // Apply and the joint choice as the report allows
  emit finished();
}

void RefineDialog::showReport() {
  const analysis::RefineReport& r = *report_;
  progress_->setValue(static_cast<int>(std::min<long>(r.rollouts, progress_->maximum())));
  status_->setStyleSheet({});
  // the budget's rest: a generation that would pass it is not started
  const bool rest = !r.cancelled && r.rollouts < progress_->maximum();
  status_->setText(QStringLiteral("%1 after %2 generations: %3 candidates (%4 rejected), %5 of %6 rollouts in %7 s%8.")
                       .arg(r.cancelled ? QStringLiteral("Cancelled") : QStringLiteral("Done"))
                       .arg(r.generations)
                       .arg(r.candidates)
                       .arg(r.rejected)
                       .arg(r.rollouts)
                       .arg(progress_->maximum())
                       .arg(fixed(r.wall, 1), rest ? QStringLiteral(" (another generation would pass the budget)") : QString()));
  // before and after on the same trials, and the largest joint changes
  QString html = r.improved ? QStringLiteral("<b style='color:#27ae60'>Improved</b> on the same %1 randomized robots:")
                                  .arg(r.before.trials)
                            : QStringLiteral("<b style='color:#c0392b'>No candidate did better</b> than the motion on "
                                             "its %1 randomized robots: nothing to apply.")
                                  .arg(r.before.trials);
  html += QStringLiteral("<table cellspacing=2><tr><td></td><td align=right><i>before</i></td><td align=right><i>after</i></td></tr>");
  html += row(QStringLiteral("success (%1)").arg(QString::fromLatin1(analysis::to_string(r.goal))),
              percent(r.before.success_rate), percent(r.after.success_rate));
  if (r.goal == analysis::SimGoal::stand_up)
    html += row(QStringLiteral("time to upright"), secondsOrDash(r.before.upright_time), secondsOrDash(r.after.upright_time));
  else
    html += row(QStringLiteral("fall time (of falls)"), secondsOrDash(r.before.fall_time), secondsOrDash(r.after.fall_time));
  html += row(QStringLiteral("peak torque / effort"), percent(r.before.peak_torque), percent(r.after.peak_torque));
  html += QStringLiteral("</table>");
  int shown = 0;
  for (const auto& c : r.joint_changes) {
    if (c.after == c.before || shown == 5) continue;
    html += (shown++ == 0 ? QStringLiteral("<br><b>Largest joint changes</b>:<br>") : QStringLiteral("<br>")) +
            QStringLiteral("%1 (pose %2): %3 → %4 rad").arg(QString::fromStdString(c.joint)).arg(c.pose + 1).arg(fixed(c.before, 3), fixed(c.after, 3));
  }
  int retimed = 0;
  for (const auto& p : r.pose_changes) retimed += p.time_after != p.time_before ? 1 : 0;
  if (r.improved)
    html += QStringLiteral("<br><br>%1 of %2 transition times changed. In-sample figures: check the result on fresh "
                           "robots (kme robust FILE --trials 100 --seed 2).")
                .arg(retimed)
                .arg(r.pose_changes.size());
  summary_->setText(html);

  // the joints for the plot: the changed ones first (largest first), then the others
  const QSignalBlocker block(plotJoint_);
  plotJoint_->clear();
  std::vector<bool> listed(robot_.size(), false);
  for (const auto& c : r.joint_changes) {
    const int j = robot_.index_of(c.joint);
    if (j < 0 || c.after == c.before) continue;
    listed[static_cast<std::size_t>(j)] = true;
    plotJoint_->addItem(QStringLiteral("%1  (%2 in pose %3)").arg(QString::fromStdString(c.joint), signedRad(c.after - c.before)).arg(c.pose + 1), j);
  }
  // nothing changed: the joint the motion moves most is shown first
  const int changed = plotJoint_->count();
  int widest = 0;
  double range = -1;
  for (std::size_t j = 0; j < robot_.size(); ++j) {
    if (listed[j]) continue;
    plotJoint_->addItem(QString::fromStdString(robot_.joints[j].name), static_cast<int>(j));
    double lo = INFINITY, hi = -INFINITY;
    for (const auto& p : seed_motion_.poses) {
      if (j >= p.values.size() || !p.values[j]) continue;
      lo = std::min(lo, *p.values[j]);
      hi = std::max(hi, *p.values[j]);
    }
    if (hi - lo > range) {
      range = hi - lo;
      widest = plotJoint_->count() - 1;
    }
  }
  plotJoint_->setCurrentIndex(changed > 0 ? 0 : widest);
  curves_->setMotions(seed_motion_, r.motion, robot_);
  curves_->setJoint(plotJoint_->currentData().toInt());
}

void RefineDialog::setRunning(bool running) {
  form_->setEnabled(!running);
  startButton_->setEnabled(!running);
  cancelButton_->setEnabled(running);
  applyButton_->setEnabled(!running && report_ && report_->error.empty() && report_->improved);
  plotJoint_->setEnabled(!running && curves_->hasMotions());
}

QString RefineDialog::fail(const QString& why) {
  status_->setStyleSheet(QStringLiteral("color: #c0392b"));
  status_->setText(why);
  return why;
}

QAction* installRefine(MainWindow* window) {
  auto* action = new QAction(QStringLiteral("&Refine…"), window);
  action->setObjectName(QStringLiteral("actionRefine"));
  action->setToolTip(QStringLiteral("search in simulation for a better motion close to this one (kme refine): the "
                                    "same poses, times and joint values moved a little; the robot does not move"));
  QObject::connect(action, &QAction::triggered, window, [window] {
    auto* dialog = new RefineDialog(window);
    dialog->setAttribute(Qt::WA_DeleteOnClose);
    dialog->open();
  });
  QMenu* menu = window->simulator()->menu();
  menu->addSeparator();
  menu->addAction(action);
  return action;
}

}  // namespace kme::editor
