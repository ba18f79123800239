// The editor's connection to a kme-server. A worker thread owns the blocking
// kme::client::Connection, so the window never waits for the network. Values are in the
// document's joint order and mapped by joint name to the server's wire order.
//
// Slider targets are coalesced: setTarget() merges into the one waiting target (a newer value
// of a joint replaces the older one, other joints stay); the worker sends it at most every
// targetInterval() ms, so a fast drag never builds a backlog. Targets are partial: only the
// joints the user moved are sent, the others stay where the robot has them.
//
// The server's commanded pose streams in (subscribe%target, only when it changes) as
// targetReceived(), so the sliders can follow the robot.
#pragma once

#include <atomic>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <QObject>
#include <QString>
#include <QStringList>

#include "kme/client/client.hpp"
#include "kme/motion.hpp"

class QThread;
class QTimer;

namespace kme::editor {

class LinkWorker;

enum class LinkState { disconnected, connecting, connected, reconnecting };
QString toString(LinkState state);

using SensorValues = std::vector<std::pair<QString, double>>;

// what the server said of its simulator at connect and after each simulator control
struct SimStatus {
  bool simulated = false;  // the sim backend: physics, falls, hands, lying down
  bool simTime = false;    // simulated time (sim or ideal): pause and pace
  bool paused = false;
  double timeFactor = 1;
  bool fallen = false;
  QString backend;
};

enum class SimPlacement { standing, faceUp, faceDown, sideLeft, sideRight };

class RobotLink final : public QObject {
  Q_OBJECT
 public:
  explicit RobotLink(QObject* parent = nullptr);
  ~RobotLink() override;

  LinkState state() const { return state_; }
  bool isConnected() const { return state_ == LinkState::connected; }
  QString endpoint() const { return endpoint_; }
  QString serverRobot() const { return serverRobot_; }

  // the document's joints (wire order of the editor's robot)
  void setJointNames(const std::vector<std::string>& names);
  void connectTo(const QString& host, int port);
  void disconnectFrom();

  // slider targets (partial: unset joints are not sent): only joints whose stiffness is on are
  // sent; returns the joints it will send. Newest wins per joint.
  std::vector<int> setTarget(const kme::PoseValues& values);
  bool isStiff(int joint) const;
  int targetInterval() const { return targetIntervalMs_; }
  void setTargetInterval(int ms) { targetIntervalMs_ = ms; }
  quint64 targetsSent() const { return targetsSent_; }

  void goTo(const kme::PoseValues& values, double seconds);
  void playMotion(const kme::Motion& motion, int from, double scale);
  void stop();
  void setStiffnessAll(bool on);
  void setStiffnessChain(const QString& chain, const std::vector<int>& joints, bool on);
  const std::vector<double>& stiffness() const { return stiffness_; }  // per document joint, NaN unknown
  bool anyStiff() const;
  // reads every joint's stiffness from the server again (stiffnessChanged), after another part of
  // the editor changed it through request() (a recording's limp chains)
  void refreshStiffness();
  static constexpr double measuredPoseHz = 20;  // the measured pose stream (the 3D view's ghost)
  // reads the robot's measured joints; the answer comes as poseReceived(tag, ...)
  void requestPose(int tag);
  void takeControl();
  void pressButton(const QString& name);  // simulate a robot button (tests, demos)
  // a request of another part of the editor (the Behaviour view's upload), run on the link's thread
  // when connected; a failure shows as errorMessage ("The robot refused to <what>: …"); done(ok)
  // then runs in the window's thread (ok false too when not connected)
  void request(std::function<kme::client::Status(kme::client::Connection&)> job, const QString& what,
               std::function<void(bool)> done = {});

  // ---- the simulator (docs/protocol.md: sim_reset, sim_pause, sim_time_factor, sim_hand) ----
  const SimStatus& simStatus() const { return simStatus_; }
  void simReset(SimPlacement placement);
  // lays the simulated robot down (a lying placement) in this pose (document order; unset joints
  // as they are): a stand-up's first pose
  void simReset(SimPlacement placement, const kme::PoseValues& pose);
  void simPause(bool pause);
  void simTimeFactor(double factor);
  // a person's hand pulls these joints (document order) towards their angles; release lets go
  // (no joints: of every joint)
  void simHand(const std::vector<std::pair<int, double>>& joints, double strength = 1.0);
  void simRelease(const std::vector<int>& joints);

 signals:
  void stateChanged(kme::editor::LinkState state, const QString& text);
  void serverInfoChanged(const QString& robot, const QStringList& joints, const QString& version);
  void latencyChanged(double ms);  // < 0: no answer
  void sensorsChanged(const kme::editor::SensorValues& values);
  void poseReceived(int tag, const std::vector<double>& values);  // NaN for joints the server lacks
  void targetReceived(const std::vector<double>& values);         // the commanded pose (NaN: the server lacks it)
  void measuredPoseReceived(const std::vector<double>& values);   // the measured pose, streamed (20 Hz)
  void simStatusChanged(const kme::editor::SimStatus& status);
  void robotFell(double time);                                    // the simulator reports a fall (loop time, s)
  void stiffnessChanged();
  void motionStarted(double seconds);                 // playback or a step has begun
  void progress(int pose, double elapsed, double duration);
  void motionDone(const QString& how);                // completed, stopped, preempted, failed
  void buttonPressed(const QString& name);
  void controlChanged(const QString& holder);         // "you", "none", or another client's id
  void errorMessage(const QString& text);             // the robot refused something, or the link failed
  void infoMessage(const QString& text);
  void eventReceived(const QStringList& fields);  // an event the link does not take itself (behaviour%…)

 private:
  friend class LinkWorker;
  void post(std::function<void(LinkWorker&)> job);
  void applyState(LinkState state, const QString& text);

  QThread* thread_ = nullptr;
  LinkWorker* worker_ = nullptr;
  LinkState state_ = LinkState::disconnected;
  QString endpoint_;
  QString serverRobot_;
  std::vector<std::string> joints_;
  std::vector<double> stiffness_;
  SimStatus simStatus_;

  // the coalescing slot, shared with the worker
  std::mutex targetMutex_;
  std::optional<kme::PoseValues> pendingTarget_;
  std::atomic<int> targetIntervalMs_{20};
  std::atomic<quint64> targetsSent_{0};
  // the window's thread stamps this every 100 ms (steady clock, ms): the worker sends the server's
  // heartbeat only while it is fresh, so a hung window lets the robot hold (docs/protocol.md)
  QTimer* aliveTimer_ = nullptr;
  std::atomic<qint64> guiAliveMs_{0};
};

}  // namespace kme::editor

Q_DECLARE_METATYPE(kme::editor::LinkState)
Q_DECLARE_METATYPE(kme::editor::SimStatus)
