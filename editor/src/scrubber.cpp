#include "scrubber.hpp"

#include <algorithm>
#include <cmath>

#include "curves_model.hpp"
#include "document.hpp"
#include "robot_controller.hpp"
#include "robot_link.hpp"
#include "robot_sync.hpp"

namespace kme::editor {

double scrubSeconds(const std::vector<double>& robot, const kme::PoseValues& target, const kme::JointLimits& limits,
                    double approachScale, double floor) {
  double seconds = floor;
  for (std::size_t j = 0; j < target.size() && j < robot.size() && j < limits.size(); ++j) {
    if (!target[j] || !std::isfinite(robot[j])) continue;
    const double speed = approachScale * limits.vmax[j];
    if (speed > 0 && std::isfinite(speed)) seconds = std::max(seconds, std::abs(*target[j] - robot[j]) / speed);
  }
  return seconds;
}

Scrubber::Scrubber(Document* document, RobotLink* link, RobotController* controller, QObject* parent)
    : QObject(parent), document_(document), link_(link), controller_(controller) {
  timer_.setSingleShot(true);
  timer_.setInterval(sendInterval);
  connect(&timer_, &QTimer::timeout, this, &Scrubber::flush);
}

void Scrubber::scrub(const CurvesModel& model, double t, bool final) {
  if (controller_->playing() != RobotController::Playing::idle) {
    if (!told_) emit message(QStringLiteral("The robot is playing: the playhead moves the robot once it is stopped"), false);
    told_ = true;
    return;
  }
  told_ = false;
  auto pose = model.poseAt(t);
  document_->showValues(pose);
  if (!link_->isConnected() || !link_->anyStiff()) {
    continuing_ = false;
    return;
  }
  limits_ = kme::joint_limits(model.robot());
  pending_ = std::move(pose);
  pendingTime_ = t;
  if (final) {
    timer_.stop();
    flush();
    continuing_ = false;
  } else if (!timer_.isActive()) {
    // the first move of a scrub goes at once, the next ones at most every sendInterval
    if (!continuing_) flush();
    else timer_.start();
  }
}

void Scrubber::flush() {
  if (!pending_ || !link_->isConnected()) return;
  kme::PoseValues stiff(pending_->size());
  bool any = false;
  for (std::size_t j = 0; j < stiff.size(); ++j)
    if ((*pending_)[j] && link_->isStiff(static_cast<int>(j))) {
      stiff[j] = (*pending_)[j];
      any = true;
    }
  pending_.reset();
  // the same place again (a click: pressed, then released): the robot is on its way already
  if (!any || (continuing_ && stiff == lastSent_)) return;
  auto* sync = controller_->sync();
  const double step = std::max(shortestStep, std::abs(pendingTime_ - lastTime_));
  // the robot may be anywhere before a scrub begins: the editor's whole-pose minimum, unless it is
  // there already; during a scrub it is on its way to the playhead
  const double floor = continuing_ || sync->distanceTo(stiff) <= 0.01 ? step : RobotSync::minimumTransition;
  lastSeconds_ = scrubSeconds(sync->robotValues(), stiff, limits_, kme::default_approach_scale, floor);
  sync->sendPose(stiff, lastSeconds_);
  lastTime_ = pendingTime_;
  lastSent_ = std::move(stiff);
  continuing_ = true;
  ++sent_;
}

}  // namespace kme::editor
