#include "record/record_controller.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <QCloseEvent>
#include <QPointer>
#include <QStringList>
#include <QUndoStack>
#include <QWidget>

#include "document.hpp"
#include "kme/numbers.hpp"
#include "record/record_edit.hpp"
#include "robot_controller.hpp"
#include "robot_link.hpp"
#include "undo_commands.hpp"

namespace kme::editor {

using kme::client::Connection;
using kme::client::Status;

// what the link's thread learns at the start, for the jobs after it (each job and its answer run
// one after the other: the link's thread writes, the window's thread reads in the answer)
struct RecordController::Session {
  std::vector<std::string> serverJoints;
  std::vector<int> wire;        // the recorded joints, the server's indices
  std::vector<int> toDocument;  // server index -> document joint (-1: the document lacks it)
  kme::client::RecordStart start;
  bool subscribed = false;      // the stamped samples come (and joints may be limp): stop and restore
  std::optional<kme::client::HoldGap> gap;  // the last hold check's answer
};

namespace {
kme::client::Error invalid(const std::string& text) {
  kme::client::Error e;
  e.kind = kme::client::Error::Kind::invalid;
  e.text = text;
  return e;
}
QString q(const std::string& s) { return QString::fromStdString(s); }
QString rad(double v) { return QString::fromStdString(kme::format_fixed(v, v < 0.01 ? 4 : 3)); }
}  // namespace

RecordController::RecordController(Document* document, RobotLink* link, RobotController* controller, QObject* parent)
    : QObject(parent), document_(document), link_(link), robot_(controller) {
  countdown_.setInterval(1000);
  connect(&countdown_, &QTimer::timeout, this, &RecordController::tick);
  holdTimer_.setSingleShot(true);
  holdTimer_.setInterval(100);
  connect(&holdTimer_, &QTimer::timeout, this, &RecordController::checkHold);
  connect(link_, &RobotLink::eventReceived, this, &RecordController::onEvent);
  connect(link_, &RobotLink::controlChanged, this, [this](const QString& holder) {
    holder_ = holder;
    emit availabilityChanged();
    // another client took the robot: the recording ends (its stiffness is theirs to give back)
    if (holder != QLatin1String("you") && holder != QLatin1String("none") && state_ == State::recording) stop();
  });
  connect(link_, &RobotLink::stateChanged, this, [this](LinkState s) {
    if (s == LinkState::connected) return emit availabilityChanged();
    holder_ = QStringLiteral("none");
    if (state_ == State::countdown) {
      cancel();
    } else if (busy()) {
      ++run_;  // the answers of the jobs on their way no longer count
      finish(QStringLiteral("The connection broke while recording %1: kme-server holds the robot where it is and %1 "
                            "stays limp (nothing jumps); make it stiff in the Stiffness panel once connected again")
                 .arg(chainText_),
             true);
    }
    emit availabilityChanged();
  });
  if (robot_) connect(robot_, &RobotController::playingChanged, this, &RecordController::availabilityChanged);
  connect(document_, &Document::robotChanged, this, [this] {
    chains_.clear();
    discard();
    emit availabilityChanged();
  });
  connect(document_, &Document::motionEdited, this, &RecordController::resultChanged);
  connect(document_, &Document::motionReset, this, &RecordController::resultChanged);
}

void RecordController::setState(State s) {
  if (s == state_) return;
  state_ = s;
  emit stateChanged(s);
  emit availabilityChanged();
}

void RecordController::setChains(std::vector<int> chains) {
  chains_ = std::move(chains);
  emit availabilityChanged();
}

QString RecordController::chainNames() const {
  QStringList names;
  for (int c : chains_)
    if (c >= 0 && c < static_cast<int>(document_->robot().chains.size()))
      names << q(document_->robot().chains[static_cast<std::size_t>(c)].name);
  if (names.size() <= 1) return names.join(QString());
  const QString last = names.takeLast();
  return names.join(QStringLiteral(", ")) + QStringLiteral(" and ") + last;
}

QString RecordController::unavailableReason() const {
  if (!link_->isConnected()) return QStringLiteral("Connect to a robot to record (the Connection panel)");
  if (holder_ != QLatin1String("you") && holder_ != QLatin1String("none"))
    return QStringLiteral("Client %1 controls the robot: press Take control to record").arg(holder_);
  if (chains_.empty()) return QStringLiteral("Tick the chains to record: the ● beside each chain in the Stiffness panel");
  if (robot_ && robot_->playing() != RobotController::Playing::idle) return QStringLiteral("Stop the playback to record");
  return {};
}

double RecordController::elapsed() const {
  return samples_.times.size() < 2 ? 0.0 : samples_.times.back() - samples_.times.front();
}

// ---- the countdown ---------------------------------------------------------------------------

void RecordController::toggle() {
  if (state_ == State::idle) record();
  else if (state_ == State::countdown) cancel();
  else stop();
}

void RecordController::record() {
  if (busy()) return;
  if (const QString why = unavailableReason(); !why.isEmpty()) return emit message(QStringLiteral("Record: ") + why, true);
  chainText_ = chainNames();
  countdownLeft_ = std::max(0, countdownSeconds);
  setState(State::countdown);
  if (countdownLeft_ == 0) return begin();
  emit countdownChanged(countdownLeft_);
  emit status(QStringLiteral("Recording %1 in %2 s: get ready to move it by hand (Cancel or Esc stops the countdown)")
                  .arg(chainText_).arg(countdownLeft_));
  countdown_.start();
}

void RecordController::tick() {
  if (state_ != State::countdown) return countdown_.stop();
  --countdownLeft_;
  emit countdownChanged(countdownLeft_);
  if (countdownLeft_ > 0)
    return emit status(QStringLiteral("Recording %1 in %2 s…").arg(chainText_).arg(countdownLeft_));
  countdown_.stop();
  begin();
}

void RecordController::cancel() {
  if (state_ != State::countdown) return;
  countdown_.stop();
  countdownLeft_ = 0;
  setState(State::idle);
  emit countdownChanged(0);
  emit message(QStringLiteral("Recording cancelled before it began: nothing was made limp"), false);
}

// ---- the start: control, stiffness noted, stamped samples, the chains limp ------------------------

void RecordController::begin() {
  const auto& robot = document_->robot();
  std::vector<std::string> names;
  for (int c : chains_)
    for (int j : robot.chains.at(static_cast<std::size_t>(c)).joints) {
      const std::string& n = robot.joints.at(static_cast<std::size_t>(j)).name;
      if (std::find(names.begin(), names.end(), n) == names.end()) names.push_back(n);
    }
  const std::vector<std::string> documentJoints = robot.joint_names();
  session_ = std::make_shared<Session>();
  samples_ = {};
  reduced_ = {};
  inserted_.clear();
  first_ = -1;
  stopWanted_ = false;
  recorded_.clear();
  setState(State::starting);
  emit resultChanged();
  const int run = ++run_;
  const double hz = rate;
  QPointer<RecordController> self(this);
  link_->request(
      [s = session_, names, documentJoints, hz](Connection& c) -> Status {
        s->serverJoints = c.info().joints;
        s->toDocument.assign(s->serverJoints.size(), -1);
        for (std::size_t k = 0; k < s->serverJoints.size(); ++k) {
          auto it = std::find(documentJoints.begin(), documentJoints.end(), s->serverJoints[k]);
          if (it != documentJoints.end()) s->toDocument[k] = static_cast<int>(it - documentJoints.begin());
        }
        for (const auto& n : names) {
          auto it = std::find(s->serverJoints.begin(), s->serverJoints.end(), n);
          if (it != s->serverJoints.end()) s->wire.push_back(static_cast<int>(it - s->serverJoints.begin()));
        }
        if (s->wire.empty()) return invalid("the server's robot has none of these joints");
        auto started = kme::client::start_recording(c, s->wire, hz);
        if (!started) return started.error();
        s->start = *started;
        s->subscribed = true;
        return kme::client::make_limp(c, s->wire);
      },
      QStringLiteral("start the recording"),
      [self, run](bool ok) {
        if (self && run == self->run_) self->onBegun(ok);
      });
}

void RecordController::onBegun(bool ok) {
  if (state_ != State::starting) return;
  for (int k : session_->wire)
    if (session_->toDocument[static_cast<std::size_t>(k)] >= 0) recorded_.push_back(session_->toDocument[static_cast<std::size_t>(k)]);
  link_->refreshStiffness();
  QTimer::singleShot(700, link_, &RobotLink::refreshStiffness);  // after the server's 0.5-s ramp
  if (!ok && !session_->subscribed) return finish(QStringLiteral("The recording of %1 did not start (Messages say why)").arg(chainText_), true);
  if (!ok) {
    // some joints may be limp already: they come back as after a recording
    emit message(QStringLiteral("Could not make all of %1 limp: making it stiff again").arg(chainText_), true);
    setState(State::recording);
    return stop();
  }
  collecting_ = true;
  setState(State::recording);
  const QString text = QStringLiteral("Recording %1 at %2 Hz: it is limp, move it by hand; Stop (or Esc) ends the recording")
                           .arg(chainText_).arg(rate);
  emit status(text);
  emit message(text, false);
  if (stopWanted_) stop();
}

// a stamped sample, in the server's order: kept in the document's
void RecordController::onEvent(const QStringList& fields) {
  if (!collecting_ || fields.isEmpty() || fields.front() != QLatin1String("pose_at")) return;
  kme::protocol::Message m;
  m.word = "event";
  for (const QString& f : fields) m.fields.push_back(f.toStdString());
  const auto pose = kme::client::as_stamped_pose(m);
  if (!pose || pose->values.size() != session_->toDocument.size()) return;
  kme::client::StampedPose mine{pose->time, std::vector<double>(document_->robot().size(), std::numeric_limits<double>::quiet_NaN())};
  for (std::size_t k = 0; k < pose->values.size(); ++k)
    if (const int j = session_->toDocument[k]; j >= 0 && j < static_cast<int>(mine.values.size())) mine.values[static_cast<std::size_t>(j)] = pose->values[k];
  if (kme::client::append_sample(samples_, mine, recorded_, mine.values.size())) emit samplesAdded();
}

// ---- the end: samples off, the hold rule, stiffness back -----------------------------------------

void RecordController::stop() {
  if (state_ == State::countdown) return cancel();
  if (state_ == State::starting) {
    stopWanted_ = true;
    return;
  }
  if (state_ != State::recording) return;
  setState(State::stopping);
  emit message(QStringLiteral("Recording of %1 ended (%2 samples): making it stiff again where it is").arg(chainText_).arg(samples_.times.size()), false);
  const int run = run_;
  QPointer<RecordController> self(this);
  link_->request([](Connection& c) { return kme::client::stop_samples(c, RobotLink::measuredPoseHz); },
                 QStringLiteral("stop the recording's samples"), [self, run](bool ok) {
                   if (self && run == self->run_) self->onSamplesStopped(ok);
                 });
}

void RecordController::onSamplesStopped(bool) {
  collecting_ = false;
  holdClock_.start();
  lastSaid_.invalidate();
  waitingFor_.clear();
  checkHold();
}

void RecordController::checkHold() {
  if (state_ != State::stopping) return;
  const int run = run_;
  const double tolerance = holdTolerance;
  QPointer<RecordController> self(this);
  link_->request(
      [s = session_, tolerance](Connection& c) -> Status {
        auto gap = kme::client::check_hold(c, s->wire, tolerance);
        if (!gap) return gap.error();
        s->gap = *gap;
        return kme::client::Done{};
      },
      QStringLiteral("read where the recorded joints are held"),
      [self, run](bool ok) {
        if (!self || run != self->run_) return;
        const auto& gap = self->session_->gap;
        const std::string joint = gap ? self->session_->serverJoints.at(static_cast<std::size_t>(gap->joint)) : std::string();
        self->onHold(ok, ok && !gap, joint, gap ? gap->off_by : 0.0);
      });
}

void RecordController::onHold(bool ok, bool held, const std::string& joint, double offBy) {
  if (state_ != State::stopping) return;
  if (!ok)
    return finish(QStringLiteral("Could not read where %1 is held (Messages say why): it stays limp").arg(chainText_), true);
  if (held) return restore();
  if (holdClock_.elapsed() >= holdTimeoutMs) {
    link_->refreshStiffness();
    return finish(q(kme::client::stays_limp_text(joint, offBy)), true);
  }
  const QString text = q(kme::client::hold_wait_text(joint, offBy));
  emit status(text[0].toUpper() + text.mid(1));
  // Messages: once per joint waited for, and again every 3 s
  if (joint != waitingFor_ || !lastSaid_.isValid() || lastSaid_.elapsed() >= 3000) {
    emit message(text[0].toUpper() + text.mid(1), false);
    waitingFor_ = joint;
    lastSaid_.start();
  }
  holdTimer_.start();
}

void RecordController::restore() {
  const int run = run_;
  QPointer<RecordController> self(this);
  link_->request(
      [s = session_](Connection& c) { return kme::client::restore_stiffness(c, s->wire, s->start.stiffness_before); },
      QStringLiteral("make the recorded joints stiff again"), [self, run](bool ok) {
        if (!self || run != self->run_) return;
        self->link_->refreshStiffness();
        QTimer::singleShot(700, self->link_, &RobotLink::refreshStiffness);
        if (ok) self->finish(QStringLiteral("%1 is stiff again, held where it is").arg(self->chainText_), false);
        else self->finish(QStringLiteral("Could not make %1 stiff again (Messages say why): make it stiff in the Stiffness panel").arg(self->chainText_), true);
      });
}

// the state back to idle whatever the end; the samples become poses
void RecordController::finish(const QString& how, bool error) {
  countdown_.stop();
  holdTimer_.stop();
  collecting_ = false;
  setState(State::idle);
  emit message(how, error);
  if (hasRecording()) {
    if (const QString why = insertResult(); !why.isEmpty()) emit message(why, true);
    else emit message(summary(), false);
  } else if (session_ && session_->subscribed) {
    emit message(QStringLiteral("No samples came: nothing to insert"), true);
  }
  emit resultChanged();
  if (closeAfter_) {
    closeAfter_ = false;
    if (auto* w = qobject_cast<QWidget*>(parent())) QTimer::singleShot(0, w, &QWidget::close);
  }
}

// ---- the poses -------------------------------------------------------------------------------

int RecordController::insertionRow() const {
  const int row = document_->currentRow();
  return row >= 0 && row < document_->poseCount() ? row : document_->poseCount() - 1;
}

QString RecordController::insertResult() {
  const std::size_t n = samples_.times.size();
  if (n < 2) return QStringLiteral("Recorded %1 sample%2: too few for a motion, nothing inserted").arg(n).arg(n == 1 ? "" : "s");
  kme::Diagnostics clamped;
  reduced_ = kme::client::recorded_motion(samples_, document_->robot(), tolerance_, &clamped);
  auto poses = recordedPoses(reduced_, "rec");
  const int after = insertionRow();
  const QString text = QStringLiteral("Record %1 (%2 poses)").arg(chainText_).arg(poses.size());
  auto command = replaceRows(after + 1, 0, poses, text.toStdString());
  if (auto why = command->check(document_->motion()); !why.empty())
    return QStringLiteral("The recording could not be inserted (%1); its %2 samples are kept: change the tolerance in the "
                          "Recording bar to try again").arg(q(why)).arg(n);
  document_->undoStack()->push(new MotionUndoCommand(document_, std::move(command)));
  first_ = after + 1;
  inserted_ = std::move(poses);
  toleranceStep_ = -1;
  if (clamped.count() > 0)
    emit message(QStringLiteral("%1 recorded value%2 beyond a joint limit, clamped to it").arg(clamped.count()).arg(clamped.count() == 1 ? " was" : "s were"), false);
  return {};
}

QString RecordController::setTolerance(double value, bool merge) {
  if (!hasRecording()) return QStringLiteral("No recording to reduce");
  if (!(value > 0 && value <= 1)) return QStringLiteral("The tolerance must be more than 0 and at most 1 rad");
  if (busy()) return QStringLiteral("The recording has not ended yet");
  tolerance_ = value;
  if (!resultApplies()) {
    // edited or undone since: the recording goes in again, after the selected row
    const QString why = insertResult();
    emit resultChanged();
    if (why.isEmpty()) emit message(summary(), false);
    return why;
  }
  reduced_ = kme::client::recorded_motion(samples_, document_->robot(), tolerance_);
  auto poses = recordedPoses(reduced_, "rec");
  QUndoStack* undo = document_->undoStack();
  const bool folds = merge && toleranceStep_ >= 0 && toleranceStep_ == undo->index();
  auto command = replaceRows(first_, static_cast<int>(inserted_.size()), poses,
                             QStringLiteral("Recording tolerance %1 rad (%2 poses)").arg(rad(value)).arg(poses.size()).toStdString(),
                             folds);
  if (auto why = command->check(document_->motion()); !why.empty()) return q(why);
  undo->push(new MotionUndoCommand(document_, std::move(command)));
  inserted_ = std::move(poses);
  toleranceStep_ = undo->index();
  emit resultChanged();
  return {};
}

bool RecordController::resultApplies() const { return first_ >= 0 && holdsPoses(document_->motion(), first_, inserted_); }

std::vector<std::pair<int, std::vector<QPointF>>> RecordController::trace(double firstAt) const {
  std::vector<std::pair<int, std::vector<QPointF>>> out;
  if (samples_.times.empty()) return out;
  const double t0 = samples_.times.front();
  for (int j : recorded_) {
    std::vector<QPointF> points;
    points.reserve(samples_.times.size());
    for (std::size_t i = 0; i < samples_.times.size(); ++i)
      if (const double v = samples_.rows[i][static_cast<std::size_t>(j)]; std::isfinite(v))
        points.emplace_back(firstAt + samples_.times[i] - t0, v);
    out.emplace_back(j, std::move(points));
  }
  return out;
}

void RecordController::discard() {
  if (busy()) return;
  samples_ = {};
  reduced_ = {};
  inserted_.clear();
  first_ = -1;
  emit resultChanged();
}

QString RecordController::summary() const {
  const auto timing = kme::client::record_timing(samples_.times, 1.0 / rate);
  QString text = QStringLiteral("%1: %2 samples in %3 s").arg(chainText_).arg(timing.samples).arg(timing.duration, 0, 'f', 1);
  if (timing.dropped > 0) text += QStringLiteral(" (%1 dropped)").arg(timing.dropped);
  if (!inserted_.empty()) {
    text += QStringLiteral(" → %1 keyframes within %2 rad (largest %3 rad")
                .arg(inserted_.size()).arg(rad(tolerance_), rad(reduced_.largest_error));
    if (reduced_.joint >= 0 && reduced_.joint < static_cast<int>(document_->robot().size()))
      text += QStringLiteral(", %1").arg(q(document_->robot().joints[static_cast<std::size_t>(reduced_.joint)].name));
    text += QStringLiteral("), poses %1–%2").arg(first_ + 1).arg(first_ + static_cast<int>(inserted_.size()));
  }
  return text;
}

// ---- closing the window while recording: the hold rule first, then the window closes ---------------

bool RecordController::eventFilter(QObject* watched, QEvent* event) {
  if (event->type() != QEvent::Close || watched != parent()) return QObject::eventFilter(watched, event);
  if (state_ == State::countdown) cancel();
  if (!busy()) return false;
  event->ignore();
  closeAfter_ = true;
  emit message(QStringLiteral("The window closes once %1 is stiff again").arg(chainText_), false);
  stop();
  return true;
}

}  // namespace kme::editor
