#include "robot_controller.hpp"

#include <cmath>

#include <QUndoStack>

#include "document.hpp"
#include "robot_link.hpp"
#include "robot_sync.hpp"

namespace kme::editor {

RobotController::RobotController(Document* document, RobotLink* link, QObject* parent)
    : QObject(parent), document_(document), link_(link), sync_(new RobotSync(document, link, this)) {
  connect(document_, &Document::currentRowChanged, this, &RobotController::onCurrentRowChanged);
  connect(document_, &Document::motionReset, this, [this] { setCursor(-1); });
  connect(link_, &RobotLink::poseReceived, this, &RobotController::onPoseReceived);
  connect(link_, &RobotLink::progress, this, [this](int pose, double, double) {
    if (playing_ == Playing::motion) setCursor(pose);
  });
  connect(link_, &RobotLink::motionDone, this, [this](const QString& how) {
    if (playing_ == Playing::idle) return;
    if (playing_ == Playing::motion && how == QLatin1String("completed")) setCursor(document_->poseCount() - 1);
    if (how != QLatin1String("completed") && how != QLatin1String("preempted"))
      emit message(QStringLiteral("Playback %1; the robot holds its pose").arg(how), false);
    setPlaying(Playing::idle);
    sync_->release();  // the sliders show where it ended
  });
  connect(link_, &RobotLink::buttonPressed, this, [this](const QString& name) {
    emit message(QStringLiteral("Robot button %1 pressed: storing the robot's pose").arg(name), false);
    link_->requestPose(buttonTag);
  });
  connect(link_, &RobotLink::stateChanged, this, [this](LinkState s, const QString&) {
    if (s != LinkState::connected) setPlaying(Playing::idle);
  });
}

bool RobotController::needLink(const char* what) {
  if (link_->isConnected()) return true;
  emit message(QStringLiteral("%1 needs a robot: connect to a kme-server first").arg(QLatin1String(what)), true);
  return false;
}

void RobotController::setTimeScale(double scale) {
  if (!(scale > 0) || !std::isfinite(scale) || scale == timeScale_) return;
  timeScale_ = scale;
  emit timeScaleChanged(scale);
}

void RobotController::setCursor(int row) {
  if (row == cursor_) return;
  cursor_ = row;
  emit cursorChanged(row);
}

void RobotController::setPlaying(Playing p) {
  if (p == playing_) return;
  playing_ = p;
  emit playingChanged(p);
}

void RobotController::play() {
  if (!needLink("Play")) return;
  if (document_->poseCount() == 0) return emit message(QStringLiteral("Play: the sequence has no poses"), true);
  int from = std::max(0, document_->currentRow());
  // the first transition starts where the robot is: at least the minimum unless it is where the
  // motion puts it before pose `from`
  kme::Motion motion = document_->motion();
  auto& first = motion.poses[from];
  const double designed = first.time * timeScale_;
  const double approach = approachSeconds(first.values, from - 1, designed);
  if (approach > designed) first.time = approach / timeScale_;
  link_->playMotion(motion, from, timeScale_);
  sync_->release();  // the sliders follow the playback
  emit message(QStringLiteral("Playing from pose %1 of %2 at time scale × %3").arg(from + 1).arg(document_->poseCount()).arg(timeScale_, 0, 'f', 2), false);
  setCursor(from);
  setPlaying(Playing::motion);
}

void RobotController::step() {
  if (!needLink("Step")) return;
  const int count = document_->poseCount();
  if (count == 0) return emit message(QStringLiteral("Step: the sequence has no poses"), true);
  int next = document_->currentRow() + 1;
  if (next >= count) {
    emit message(QStringLiteral("Step: this is the last pose; select an earlier one to step from"), false);
    return;
  }
  const auto& pose = document_->motion().poses[next];
  link_->goTo(pose.values, approachSeconds(pose.values, next - 1, pose.time * timeScale_));
  selecting_ = true;
  document_->setCurrentRow(next);
  selecting_ = false;
  sync_->release();  // the sliders follow the transition
  setCursor(next);
  setPlaying(Playing::step);
}

void RobotController::stop() {
  if (!link_->isConnected()) return;
  const bool wasPlaying = playing_ != Playing::idle;
  link_->stop();
  setPlaying(Playing::idle);
  sync_->release();  // the sliders show where it stopped
  // said, and it replaces "Playing from pose 1 of 6" in the status bar; the pose the playback was
  // moving into is its cursor (the selected row stays where the playback started)
  const int at = wasPlaying && cursor_ >= 0 ? cursor_ : document_->currentRow();
  emit message(wasPlaying && at >= 0 ? QStringLiteral("Stopped: the robot holds where it was, moving into pose %1 of %2.")
                                           .arg(at + 1)
                                           .arg(document_->poseCount())
                                     : QStringLiteral("Stopped: the robot holds where it is."),
               false);
}

void RobotController::sendPose(int row) {
  if (row < 0 || row >= document_->poseCount() || !link_->isConnected()) return;
  const auto& pose = document_->motion().poses[row];
  link_->goTo(pose.values, approachSeconds(pose.values, row - 1, pose.time * timeScale_));
  setCursor(row);
}

double RobotController::approachSeconds(const kme::PoseValues& pose, int from, double designed) const {
  constexpr double there = 0.01;  // rad: the robot is at a pose
  const double minimum = std::max(designed, RobotSync::minimumTransition);
  if (!sync_->robotKnown()) return minimum;
  if (sync_->distanceTo(pose) <= there) return designed;  // nothing moves far
  if (from >= 0 && from < document_->poseCount() && sync_->distanceTo(document_->motion().poses[from].values) <= there)
    return designed;  // the transition starts where it was designed to
  return minimum;
}

void RobotController::setGoToSeconds(double seconds) {
  if (std::isfinite(seconds)) goToSeconds_ = std::max(RobotSync::minimumTransition, seconds);
}

void RobotController::sendSliders() {
  if (!needLink("Send to robot")) return;
  if (!link_->anyStiff()) return emit message(QStringLiteral("Send to robot: every joint is limp; switch stiffness on first"), true);
  sync_->sendSliders(goToSeconds_);
  emit message(QStringLiteral("The robot goes to the slider pose in %1 s (or longer: velocity limits)").arg(goToSeconds_, 0, 'f', 1), false);
}

void RobotController::showRobotPose() {
  if (!needLink("Show robot's pose")) return;
  if (!sync_->robotKnown()) return emit message(QStringLiteral("The robot's commanded pose has not arrived yet"), true);
  std::vector<double> values = document_->pose();
  for (std::size_t j = 0; j < values.size(); ++j)
    if (std::isfinite(sync_->robotValue(static_cast<int>(j)))) values[j] = sync_->robotValue(static_cast<int>(j));
  document_->setPose(values, QStringLiteral("Sliders take the robot's pose"));
  sync_->release();
}

void RobotController::onCurrentRowChanged(int row) {
  if (row < 0) return;
  document_->loadPoseIntoSliders(row);
  if (sendSelected_ && !selecting_ && playing_ == Playing::idle) sendPose(row);
}

void RobotController::capturePose() {
  if (!needLink("Capture Pose")) return;
  link_->requestPose(captureTag);
}

void RobotController::onPoseReceived(int tag, const std::vector<double>& values) {
  // joints the server does not have keep their slider value
  std::vector<double> pose = document_->pose();
  int known = 0;
  for (std::size_t j = 0; j < pose.size() && j < values.size(); ++j)
    if (std::isfinite(values[j])) {
      pose[j] = values[j];
      ++known;
    }
  if (known == 0) return emit message(QStringLiteral("Capture: the robot reported none of this robot's joints"), true);
  auto* undo = document_->undoStack();
  undo->beginMacro(tag == buttonTag ? QStringLiteral("Store pose (robot button)") : QStringLiteral("Capture pose"));
  document_->setPose(pose, QStringLiteral("Capture pose"));
  document_->storeValues(pose, {});
  undo->endMacro();
  sync_->release();  // the sliders follow the robot again
  emit message(QStringLiteral("Captured the robot's pose as pose %1").arg(document_->poseCount()), false);
}

}  // namespace kme::editor
