#include "robot_link.hpp"

#include <QThread>
#include <QTimer>

#include "link_worker.hpp"

namespace kme::editor {

QString toString(LinkState state) {
  switch (state) {
    case LinkState::disconnected: return QStringLiteral("disconnected");
    case LinkState::connecting: return QStringLiteral("connecting…");
    case LinkState::connected: return QStringLiteral("connected");
    case LinkState::reconnecting: return QStringLiteral("server gone, reconnecting…");
  }
  return {};
}


RobotLink::RobotLink(QObject* parent) : QObject(parent), thread_(new QThread(this)), worker_(new LinkWorker(this)) {
  qRegisterMetaType<kme::editor::LinkState>();
  qRegisterMetaType<kme::editor::SimStatus>();
  thread_->setObjectName(QStringLiteral("kme-robot-link"));
  worker_->moveToThread(thread_);
  thread_->start();
  post([](LinkWorker& w) { w.start(); });
  aliveTimer_ = new QTimer(this);
  aliveTimer_->setInterval(100);
  auto stamp = [this] {
    guiAliveMs_ = std::chrono::duration_cast<std::chrono::milliseconds>(
                      std::chrono::steady_clock::now().time_since_epoch()).count();
  };
  connect(aliveTimer_, &QTimer::timeout, this, stamp);
  stamp();
  aliveTimer_->start();
}

RobotLink::~RobotLink() {
  post([](LinkWorker& w) { w.shutdown(); });
  thread_->quit();
  thread_->wait();
  delete worker_;  // its thread has finished: safe to delete from here
}

void RobotLink::post(std::function<void(LinkWorker&)> job) {
  QMetaObject::invokeMethod(worker_, [w = worker_, job = std::move(job)] { job(*w); }, Qt::QueuedConnection);
}

void RobotLink::applyState(LinkState state, const QString& text) {
  state_ = state;
  if (state != LinkState::connected) {
    stiffness_.assign(joints_.size(), std::numeric_limits<double>::quiet_NaN());
    emit stiffnessChanged();
    if (simStatus_.simulated || simStatus_.simTime) {
      simStatus_ = SimStatus{};
      emit simStatusChanged(simStatus_);
    }
  }
  emit stateChanged(state, text);
}

void RobotLink::setJointNames(const std::vector<std::string>& names) {
  joints_ = names;
  stiffness_.assign(names.size(), std::numeric_limits<double>::quiet_NaN());
  post([names](LinkWorker& w) { w.setJoints(names); });
  emit stiffnessChanged();
}

void RobotLink::connectTo(const QString& host, int port) {
  endpoint_ = QStringLiteral("%1:%2").arg(host).arg(port);
  state_ = LinkState::connecting;
  post([host, port](LinkWorker& w) { w.open(host, port); });
}

void RobotLink::disconnectFrom() {
  post([](LinkWorker& w) { w.close(); });
}

bool RobotLink::anyStiff() const {
  for (double s : stiffness_)
    if (s > 0) return true;
  return false;
}

bool RobotLink::isStiff(int joint) const {
  return joint >= 0 && joint < static_cast<int>(stiffness_.size()) && stiffness_[joint] > 0;
}

std::vector<int> RobotLink::setTarget(const kme::PoseValues& values) {
  std::vector<int> sent;
  if (!isConnected()) return sent;
  for (std::size_t j = 0; j < values.size(); ++j)
    if (values[j] && std::isfinite(*values[j]) && isStiff(static_cast<int>(j))) sent.push_back(static_cast<int>(j));
  if (sent.empty()) return sent;
  std::lock_guard lock(targetMutex_);
  if (!pendingTarget_ || pendingTarget_->size() != values.size()) pendingTarget_ = kme::PoseValues(values.size());
  for (int j : sent) (*pendingTarget_)[j] = values[j];
  return sent;
}

void RobotLink::goTo(const kme::PoseValues& values, double seconds) {
  post([values, seconds](LinkWorker& w) { w.goTo(values, seconds); });
}

void RobotLink::playMotion(const kme::Motion& motion, int from, double scale) {
  post([motion, from, scale](LinkWorker& w) { w.play(motion, from, scale); });
}

void RobotLink::stop() {
  {
    std::lock_guard lock(targetMutex_);
    pendingTarget_.reset();
  }
  post([](LinkWorker& w) { w.stop(); });
}

void RobotLink::setStiffnessAll(bool on) {
  for (auto& s : stiffness_) s = on ? 1.0 : 0.0;  // shown at once; the server's answer follows
  emit stiffnessChanged();
  post([on](LinkWorker& w) { w.stiffness({}, on); });
}

void RobotLink::setStiffnessChain(const QString& chain, const std::vector<int>& joints, bool on) {
  for (int j : joints)
    if (j >= 0 && j < static_cast<int>(stiffness_.size())) stiffness_[j] = on ? 1.0 : 0.0;
  emit stiffnessChanged();
  post([c = chain.toStdString(), on](LinkWorker& w) { w.stiffness({c}, on); });
}

void RobotLink::requestPose(int tag) {
  post([tag](LinkWorker& w) { w.capture(tag); });
}

void RobotLink::refreshStiffness() {
  post([](LinkWorker& w) { w.refreshStiffness(); });
}

void RobotLink::takeControl() {
  post([](LinkWorker& w) { w.takeControl(); });
}

void RobotLink::pressButton(const QString& name) {
  post([n = name.toStdString()](LinkWorker& w) { w.button(n); });
}

void RobotLink::request(std::function<kme::client::Status(kme::client::Connection&)> job, const QString& what,
                        std::function<void(bool)> done) {
  post([job = std::move(job), w = what.toStdString(), done = std::move(done)](LinkWorker& worker) { worker.call(job, w, done); });
}

namespace {
kme::client::SimPlacement clientPlacement(SimPlacement placement) {
  return placement == SimPlacement::faceUp      ? kme::client::SimPlacement::face_up
         : placement == SimPlacement::faceDown  ? kme::client::SimPlacement::face_down
         : placement == SimPlacement::sideLeft  ? kme::client::SimPlacement::side_left
         : placement == SimPlacement::sideRight ? kme::client::SimPlacement::side_right
                                                : kme::client::SimPlacement::standing;
}
}  // namespace

void RobotLink::simReset(SimPlacement placement) {
  const auto how = clientPlacement(placement);
  post([how](LinkWorker& w) {
    w.simulator([how](kme::client::Connection& c) { return c.sim_reset(how); }, "reset the simulator",
                [how](SimStatus& s) { s.fallen = how != kme::client::SimPlacement::standing; });
  });
}

void RobotLink::simReset(SimPlacement placement, const kme::PoseValues& pose) {
  const auto how = clientPlacement(placement);
  post([how, pose](LinkWorker& w) { w.layDown(how, pose); });
}

void RobotLink::simPause(bool pause) {
  post([pause](LinkWorker& w) {
    w.simulator([pause](kme::client::Connection& c) { return c.sim_pause(pause); },
                pause ? "pause the simulation" : "resume the simulation", [pause](SimStatus& s) { s.paused = pause; });
  });
}

void RobotLink::simTimeFactor(double factor) {
  post([factor](LinkWorker& w) {
    w.simulator([factor](kme::client::Connection& c) { return c.sim_time_factor(factor); },
                "change the simulation's pace", [factor](SimStatus& s) { s.timeFactor = factor; });
  });
}

void RobotLink::simHand(const std::vector<std::pair<int, double>>& joints, double strength) {
  std::vector<std::pair<std::string, double>> named;
  for (const auto& [j, angle] : joints)
    if (j >= 0 && j < static_cast<int>(joints_.size()) && std::isfinite(angle)) named.emplace_back(joints_[j], angle);
  post([named, strength](LinkWorker& w) { w.hand(named, strength); });
}

void RobotLink::simRelease(const std::vector<int>& joints) {
  std::vector<std::string> named;
  for (int j : joints)
    if (j >= 0 && j < static_cast<int>(joints_.size())) named.push_back(joints_[j]);
  if (joints.empty()) named.push_back("all");
  post([named](LinkWorker& w) { w.release(named); });
}

}  // namespace kme::editor
