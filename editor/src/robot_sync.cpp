#include "robot_sync.hpp"

#include <cmath>
#include <limits>

#include "document.hpp"
#include "robot_link.hpp"

namespace kme::editor {

namespace {
constexpr double reachedTolerance = 1e-5;  // the robot is at the slider's value (rad)
constexpr double shownTolerance = 5e-4;    // a difference worth marking (the fields show 3 decimals)
const double unknown = std::numeric_limits<double>::quiet_NaN();
}  // namespace

RobotSync::RobotSync(Document* document, RobotLink* link, QObject* parent)
    : QObject(parent), document_(document), link_(link) {
  reset();
  connect(link_, &RobotLink::targetReceived, this, &RobotSync::onTarget);
  connect(link_, &RobotLink::stateChanged, this, [this](LinkState s) {
    // a new connection: every slider follows the robot; no connection: nothing to follow
    reset();
    if (s == LinkState::connected) emit changed();
  });
  connect(document_, &Document::robotChanged, this, &RobotSync::reset);
  connect(document_, &Document::jointsMoved, this, &RobotSync::onMoved);
  connect(document_, &Document::jointsLoaded, this, &RobotSync::onLoaded);
  connect(document_, &Document::poseChanged, this, &RobotSync::changed);
}

void RobotSync::reset() {
  const std::size_t n = document_->pose().size();
  robot_.assign(n, unknown);
  held_.assign(n, false);
  emit changed();
}

bool RobotSync::robotKnown() const {
  if (!link_->isConnected()) return false;
  for (double v : robot_)
    if (std::isfinite(v)) return true;
  return false;
}

double RobotSync::robotValue(int joint) const {
  return joint >= 0 && joint < static_cast<int>(robot_.size()) ? robot_[joint] : unknown;
}

bool RobotSync::isHeld(int joint) const {
  return joint >= 0 && joint < static_cast<int>(held_.size()) && held_[joint];
}

bool RobotSync::differs(int joint) const {
  const double r = robotValue(joint);
  return link_->isConnected() && std::isfinite(r) && std::abs(r - document_->jointValue(joint)) > shownTolerance;
}

int RobotSync::differingCount() const {
  int n = 0;
  for (int j = 0; j < static_cast<int>(robot_.size()); ++j) n += differs(j) ? 1 : 0;
  return n;
}

double RobotSync::distanceTo(const kme::PoseValues& pose) const {
  double d = 0;
  for (std::size_t j = 0; j < pose.size() && j < robot_.size(); ++j)
    if (pose[j] && std::isfinite(robot_[j])) d = std::max(d, std::abs(*pose[j] - robot_[j]));
  return d;
}

void RobotSync::release() {
  held_.assign(held_.size(), false);
  follow();
  emit changed();
}

void RobotSync::sendSliders(double seconds) {
  if (!link_->isConnected()) return;
  sendPose(document_->sliderValues(), std::max(minimumTransition, seconds));
}

void RobotSync::sendPose(const kme::PoseValues& pose, double seconds) {
  if (!link_->isConnected()) return;
  kme::PoseValues stiff(pose.size());
  bool any = false;
  for (std::size_t j = 0; j < pose.size() && j < held_.size(); ++j)
    if (pose[j] && link_->isStiff(static_cast<int>(j))) {
      stiff[j] = pose[j];
      held_[j] = true;  // until the transition gets there
      any = true;
    }
  if (!any) return;
  link_->goTo(stiff, seconds);
  emit changed();
}

void RobotSync::onMoved(const std::vector<int>& joints) {
  if (!link_->isConnected()) return;
  // only these joints go to the robot; the ones it cannot take (limp) stay held as well
  const auto values = document_->sliderValues();
  kme::PoseValues moved(values.size());
  for (int j : joints)
    if (j >= 0 && j < static_cast<int>(values.size())) {
      moved[j] = values[j];
      held_[j] = true;
    }
  link_->setTarget(moved);
  emit changed();
}

void RobotSync::onLoaded(const std::vector<int>& joints) {
  if (!link_->isConnected()) return;
  for (int j : joints)
    if (j >= 0 && j < static_cast<int>(held_.size()))
      held_[j] = !(std::isfinite(robot_[j]) && std::abs(robot_[j] - document_->jointValue(j)) <= reachedTolerance);
  emit changed();
}

void RobotSync::onTarget(const std::vector<double>& values) {
  if (values.size() != robot_.size()) return;
  robot_ = values;
  // a held joint the robot has reached follows again (not while its slider is dragged: the robot
  // may just pass the slider's value on its way)
  if (!document_->dragging())
    for (std::size_t j = 0; j < held_.size(); ++j)
      if (held_[j] && std::isfinite(robot_[j]) && std::abs(robot_[j] - document_->pose()[j]) <= reachedTolerance)
        held_[j] = false;
  follow();
  emit changed();
}

void RobotSync::follow() {
  std::vector<std::pair<int, double>> values;
  for (std::size_t j = 0; j < robot_.size(); ++j)
    if (!held_[j] && std::isfinite(robot_[j])) values.emplace_back(static_cast<int>(j), robot_[j]);
  document_->followRobot(values);
}

}  // namespace kme::editor
