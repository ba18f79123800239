// The robot link's worker (robot_link.hpp): it lives in the link's own thread, owns the client
// Connection and does every request, stream and reconnection there; RobotLink, in the GUI thread,
// posts jobs to it and gets its results back as queued calls. Included by robot_link.cpp only.
#pragma once

#include <chrono>
#include <cmath>
#include <functional>
#include <limits>

#include <QElapsedTimer>
#include <QThread>
#include <QTimer>

#include "kme/client/client.hpp"
#include "kme/client/recorder.hpp"
#include "kme/numbers.hpp"
#include "robot_link.hpp"

namespace kme::editor {

using kme::client::Millis;

// lives in the link's thread and owns the Connection; everything here runs in that thread
class LinkWorker final : public QObject {
 public:
  explicit LinkWorker(RobotLink* link) : link_(link) {}

  void start() {
    timer_ = new QTimer(this);
    timer_->setInterval(5);
    connect(timer_, &QTimer::timeout, this, &LinkWorker::tick);
    timer_->start();
  }

  void setJoints(std::vector<std::string> names) {
    joints_ = std::move(names);
    remap();
    // the stream only says what changes: the new joints learn the commanded pose at once
    if (ready() && !serverTarget_.empty()) postTarget();
  }

  void open(const QString& host, int port) {
    conn_.close();
    host_ = host.toStdString();
    port_ = port;
    wanted_ = true;
    report(LinkState::connecting, QStringLiteral("connecting to %1…").arg(endpoint()));
    attempt(false);
  }

  // the last job: no timers may outlive the thread
  void shutdown() {
    wanted_ = false;
    if (conn_.is_open()) conn_.disconnect();
    delete timer_;
    timer_ = nullptr;
  }

  void close() {
    wanted_ = false;
    if (conn_.is_open()) conn_.disconnect();
    report(LinkState::disconnected, QStringLiteral("disconnected from %1").arg(endpoint()));
  }

  void goTo(kme::PoseValues values, double seconds) {
    if (!ready()) return;
    flushTarget();
    auto r = conn_.go_to(toServer(values), seconds);
    if (!r) return failMotion("go to the pose", r.error());
    auto d = *r;
    post([d](RobotLink& l) { emit l.motionStarted(d); });
  }

  void play(kme::Motion motion, int from, double scale) {
    if (!ready()) return;
    flushTarget();
    kme::Motion wire;
    wire.robot = conn_.info().robot;
    wire.joints = conn_.info().joints;
    for (const auto& p : motion.poses) {
      kme::Pose q = p;
      q.values = toServer(p.values);
      wire.poses.push_back(std::move(q));
    }
    if (auto s = conn_.upload_motion(wire); !s) return failMotion("take the motion", s.error());
    auto r = conn_.run_motion(scale, static_cast<std::size_t>(from));
    if (!r) return failMotion("play the motion", r.error());
    auto d = *r;
    post([d](RobotLink& l) { emit l.motionStarted(d); });
  }

  void stop() {
    if (!ready()) return;
    discardTarget();
    if (auto s = conn_.stop(); !s) fail("stop", s.error());
  }

  void stiffness(std::vector<std::string> chains, bool on) {
    if (!ready()) return;
    flushTarget();
    double s = on ? 1.0 : 0.0;
    bool failed = false;
    if (chains.empty()) {
      if (auto r = conn_.stiffness_all(s); !r) failed = (fail("set stiffness", r.error()), true);
    } else {
      for (const auto& c : chains)
        if (auto r = conn_.stiffness_chain(c, s); !r) failed = (fail("set stiffness of " + c, r.error()), true);
    }
    // the server ramps stiffness over 0.5 s: read it back only to correct a refused change
    if (failed && ready()) readStiffness();
  }

  void capture(int tag) {
    if (!ready()) return;
    auto r = conn_.get_pose();
    if (!r) return fail("read the robot's pose", r.error());
    auto values = fromServer(*r);
    post([tag, values](RobotLink& l) { emit l.poseReceived(tag, values); });
  }

  void takeControl() {
    if (!ready()) return;
    if (auto s = conn_.take_control(); !s) return fail("take control", s.error());
    post([](RobotLink& l) { emit l.controlChanged(QStringLiteral("you")); });
  }

  void button(const std::string& name) {
    if (!ready()) return;
    if (auto s = conn_.button(name); !s) fail("press the button", s.error());
  }

  // a simulator control; once the server took it, `done` updates what the editor knows of the
  // simulator (the server's status shows it only from its next cycle on)
  void simulator(const std::function<kme::client::Status(kme::client::Connection&)>& call, const std::string& what,
                 const std::function<void(SimStatus&)>& done) {
    if (!ready()) return;
    flushTarget();
    if (auto s = call(conn_); !s) {
      fail(what, s.error());
      return readSimStatus();
    }
    post([done](RobotLink& l) {
      done(l.simStatus_);
      emit l.simStatusChanged(l.simStatus_);
    });
  }

  // lying down in a pose (wire order on the way out)
  void layDown(kme::client::SimPlacement how, const kme::PoseValues& pose) {
    const auto wire = toServer(pose);
    simulator([how, wire](kme::client::Connection& c) { return c.sim_reset(how, wire); }, "lay the robot down",
              [](SimStatus& s) { s.fallen = true; });
  }

  void hand(std::vector<std::pair<std::string, double>> joints, double strength) {
    if (!ready()) return;
    for (const auto& [name, angle] : joints)
      if (auto s = conn_.sim_hand(name, angle, strength); !s) return fail("hold " + name + " by hand", s.error());
  }

  void call(const std::function<kme::client::Status(kme::client::Connection&)>& job, const std::string& what,
            const std::function<void(bool)>& done) {
    bool ok = false;
    if (ready()) {
      flushTarget();
      const auto s = job(conn_);
      if (!(ok = s.ok())) fail(what, s.error());
    }
    if (done) post([done, ok](RobotLink&) { done(ok); });
  }

  void release(std::vector<std::string> joints) {
    if (!ready()) return;
    for (const auto& name : joints)
      if (auto s = conn_.sim_release(name); !s) return fail("let go of " + name, s.error());
  }

  void refreshStiffness() {
    if (ready()) readStiffness();
  }

 private:
  using Clock = std::chrono::steady_clock;

  void post(std::function<void(RobotLink&)> f) {
    QMetaObject::invokeMethod(link_, [l = link_, f = std::move(f)] { f(*l); }, Qt::QueuedConnection);
  }
  void report(LinkState s, const QString& text) {
    post([s, text](RobotLink& l) { l.applyState(s, text); });
  }
  void message(const QString& text, bool error) {
    post([text, error](RobotLink& l) {
      if (error) emit l.errorMessage(text);
      else emit l.infoMessage(text);
    });
  }
  QString endpoint() const { return QStringLiteral("%1:%2").arg(QString::fromStdString(host_)).arg(port_); }
  bool ready() const { return conn_.is_open() && connected_; }

  void fail(const std::string& what, const kme::client::Error& e) {
    if (e.kind == kme::client::Error::Kind::lost) return lost(e.message());
    QString text;
    if (e.kind == kme::client::Error::Kind::server && e.code == 403)
      text = QStringLiteral("The robot refused to %1: another client controls it. Press \"Take control\".")
                 .arg(QString::fromStdString(what));
    else if (e.kind == kme::client::Error::Kind::server)
      text = QStringLiteral("The robot refused to %1: %2").arg(QString::fromStdString(what), QString::fromStdString(e.message()));
    else
      text = QStringLiteral("Could not %1: %2").arg(QString::fromStdString(what), QString::fromStdString(e.message()));
    message(text, true);
  }

  // a playback or step that did not start: the controller must not wait for its end
  void failMotion(const std::string& what, const kme::client::Error& e) {
    fail(what, e);
    post([](RobotLink& l) { emit l.motionDone(QStringLiteral("failed")); });
  }

  void lost(const std::string& why) {
    conn_.close();
    connected_ = false;
    if (!wanted_) return;
    lastAttempt_ = Clock::now();
    report(LinkState::reconnecting,
           QStringLiteral("The server at %1 is gone (%2); reconnecting every second…")
               .arg(endpoint(), QString::fromStdString(why)));
  }

  // one connection attempt; `retry`: a reconnection after a loss (quiet about refusals)
  void attempt(bool retry) {
    lastAttempt_ = Clock::now();
    connected_ = false;
    auto c = conn_.connect(host_, port_, Millis(retry ? 1000 : 3000));
    if (!c) {
      if (!retry) {
        wanted_ = false;
        report(LinkState::disconnected, QStringLiteral("Cannot connect to %1: %2")
                                            .arg(endpoint(), QString::fromStdString(c.error().message())));
      }
      return;
    }
    conn_.set_automatic_heartbeat(false);  // tick() sends it while the window is alive
    auto hello = conn_.hello("kme-editor", Millis(3000));
    if (!hello) {
      conn_.close();
      if (!retry) {
        wanted_ = false;
        report(LinkState::disconnected, QStringLiteral("%1 did not greet as a kme-server: %2")
                                            .arg(endpoint(), QString::fromStdString(hello.error().message())));
      }
      return;
    }
    connected_ = true;
    remap();
    discardTarget();
    QStringList joints;
    for (const auto& j : hello->joints) joints << QString::fromStdString(j);
    QString robot = QString::fromStdString(hello->robot), version = QString::fromStdString(hello->server_version);
    post([robot, joints, version](RobotLink& l) {
      l.serverRobot_ = robot;
      emit l.serverInfoChanged(robot, joints, version);
    });
    if (auto s = conn_.subscribe_sensors(5); !s && s.error().kind != kme::client::Error::Kind::server)
      return fail("subscribe to sensors", s.error());
    // the commanded pose, for sliders that follow the robot (protocol version 2)
    serverTarget_.clear();
    if (auto s = conn_.subscribe_target(targetHz); !s) {
      if (s.error().kind != kme::client::Error::Kind::server) return fail("subscribe to the commanded pose", s.error());
      message(QStringLiteral("This kme-server does not stream its commanded pose (protocol version %1): the sliders "
                             "will not follow the robot")
                  .arg(conn_.info().protocol_version),
              true);
    }
    // the measured pose, for the 3D view's ghost of the live robot
    if (auto s = conn_.subscribe_pose(measuredHz); !s && s.error().kind != kme::client::Error::Kind::server)
      return fail("subscribe to the measured pose", s.error());
    readSimStatus();
    readStiffness();
    if (auto holder = conn_.control()) {
      QString h = QString::fromStdString(*holder);
      post([h](RobotLink& l) { emit l.controlChanged(h); });
    }
    dropped_ = conn_.dropped_errors();
    report(LinkState::connected, QStringLiteral("Connected to %1 (robot %2, server %3)").arg(endpoint(), robot, version));
    ping();
  }

  // what kind of robot this is (a simulator?) and how its simulated time runs
  void readSimStatus() {
    auto st = conn_.status();
    if (!st) return;
    const bool simulated = st->fields.count("fallen") > 0;
    const bool simTime = st->fields.count("paused") > 0 && (st->backend == "sim" || st->backend == "ideal");
    SimStatus status{simulated, simTime, st->paused, st->time_factor, st->fallen, QString::fromStdString(st->backend)};
    post([status](RobotLink& l) {
      l.simStatus_ = status;
      emit l.simStatusChanged(status);
    });
  }

  void readStiffness() {
    auto r = conn_.get_stiffness();
    if (!r) return fail("read the stiffness", r.error());
    auto values = fromServer(*r);
    post([values](RobotLink& l) {
      l.stiffness_ = values;
      emit l.stiffnessChanged();
    });
  }

  void ping() {
    lastPing_ = Clock::now();
    auto r = conn_.ping(Millis(2000));
    if (!r && r.error().kind == kme::client::Error::Kind::lost) return lost(r.error().message());
    double ms = r ? *r : -1.0;
    post([ms](RobotLink& l) { emit l.latencyChanged(ms); });
  }

  void tick() {
    if (!conn_.is_open() || !connected_) {
      if (wanted_ && Clock::now() - lastAttempt_ > std::chrono::seconds(1)) attempt(true);
      return;
    }
    // the heartbeat goes out only while the window's thread is alive (it stamps guiAliveMs_)
    const auto nowMs = std::chrono::duration_cast<Millis>(Clock::now().time_since_epoch()).count();
    if (nowMs - link_->guiAliveMs_.load() < 300)
      if (auto h = conn_.heartbeat(); !h) return lost(h.error().message());
    auto events = conn_.poll_events(Millis(0));
    if (!events) return lost(events.error().message());
    for (const auto& m : *events) handle(m);
    if (!conn_.is_open()) return;
    auto now = Clock::now();
    if (now - lastSend_ >= Millis(link_->targetIntervalMs_.load())) sendTarget();
    if (conn_.dropped_errors() != dropped_) {
      dropped_ = conn_.dropped_errors();
      if (const auto& e = conn_.last_dropped_error()) fail("take a slider value", *e);
    }
    if (now - lastPing_ >= std::chrono::seconds(1)) ping();
  }

  void handle(const kme::protocol::Message& m) {
    const auto kind = kme::client::event_kind(m);
    if (auto p = kme::client::as_progress(m)) {
      auto e = *p;
      post([e](RobotLink& l) { emit l.progress(e.pose, e.elapsed, e.duration); });
    } else if (auto how = kme::client::as_done(m)) {
      QString h = QString::fromStdString(*how);
      post([h](RobotLink& l) { emit l.motionDone(h); });
    } else if (auto target = kme::client::as_joint_values(m, "target")) {
      if (target->size() != conn_.info().joints.size()) return;
      serverTarget_ = std::move(*target);
      postTarget();
    } else if (kind == "sensors") {
      auto values = kme::client::parse_named_values(m.fields, 1);
      if (!values) return;
      SensorValues out;
      for (const auto& [k, v] : *values) out.emplace_back(QString::fromStdString(k), v);
      post([out](RobotLink& l) { emit l.sensorsChanged(out); });
    } else if (auto measured = kme::client::as_joint_values(m, "pose")) {
      if (measured->size() != conn_.info().joints.size()) return;
      auto values = fromServer(*measured);
      post([values](RobotLink& l) { emit l.measuredPoseReceived(values); });
    } else if (auto stamped = kme::client::as_stamped_pose(m)) {
      // a recording's samples (record/) go on as eventReceived; the 3D view's ghost follows them too,
      // at the measured stream's rate
      if (stamped->values.size() == conn_.info().joints.size() &&
          Clock::now() - lastStamped_ >= Millis(static_cast<int>(1000 / RobotLink::measuredPoseHz))) {
        lastStamped_ = Clock::now();
        auto values = fromServer(stamped->values);
        post([values](RobotLink& l) { emit l.measuredPoseReceived(values); });
      }
      QStringList fields;
      for (const auto& f : m.fields) fields << QString::fromStdString(f);
      post([fields](RobotLink& l) { emit l.eventReceived(fields); });
    } else if (kind == "fell") {
      const double t = m.fields.size() > 1 ? kme::parse_double(m.fields[1]).value_or(NAN) : NAN;
      post([t](RobotLink& l) {
        l.simStatus_.fallen = true;
        emit l.robotFell(t);
      });
    } else if (kind == "button") {
      QString name = m.fields.size() > 1 ? QString::fromStdString(m.fields[1]) : QString();
      post([name](RobotLink& l) { emit l.buttonPressed(name); });
    } else if (auto holder = kme::client::as_control(m)) {
      // lost: taken from us; holder: another client took it; free: nobody holds it now
      QString h = QString::fromStdString(*holder);
      if (m.fields[1] == "lost")
        message(QStringLiteral("Client %1 took control of the robot; press \"Take control\" to get it back.").arg(h), true);
      else if (m.fields[1] == "holder")
        message(QStringLiteral("Client %1 took control of the robot.").arg(h), false);
      else
        message(QStringLiteral("Nobody controls the robot now (the client in control let go or left)."), false);
      post([h](RobotLink& l) { emit l.controlChanged(h); });
    } else if (!kind.empty()) {
      QStringList fields;
      for (const auto& f : m.fields) fields << QString::fromStdString(f);
      post([fields](RobotLink& l) { emit l.eventReceived(fields); });
    }
  }

  // the newest slider target, if one is waiting
  void sendTarget() {
    std::optional<kme::PoseValues> target;
    {
      std::lock_guard lock(link_->targetMutex_);
      target.swap(link_->pendingTarget_);
    }
    if (!target) return;
    lastSend_ = Clock::now();
    auto s = conn_.send_target(toServer(*target));
    if (!s) return fail("take a slider value", s.error());
    ++link_->targetsSent_;
  }
  void flushTarget() { sendTarget(); }
  void discardTarget() {
    std::lock_guard lock(link_->targetMutex_);
    link_->pendingTarget_.reset();
  }

  void postTarget() {
    auto values = fromServer(serverTarget_);
    post([values](RobotLink& l) { emit l.targetReceived(values); });
  }

  void remap() {
    toServer_.clear();
    if (!connected_) return;
    const auto& server = conn_.info().joints;
    for (const auto& name : joints_) {
      int k = -1;
      for (std::size_t i = 0; i < server.size(); ++i)
        if (server[i] == name) k = static_cast<int>(i);
      toServer_.push_back(k);
    }
  }
  kme::PoseValues toServer(const kme::PoseValues& values) const {
    kme::PoseValues out(conn_.info().joints.size());
    for (std::size_t j = 0; j < values.size() && j < toServer_.size(); ++j)
      if (toServer_[j] >= 0) out[toServer_[j]] = values[j];
    return out;
  }
  std::vector<double> fromServer(const std::vector<double>& values) const {
    std::vector<double> out(joints_.size(), std::numeric_limits<double>::quiet_NaN());
    for (std::size_t j = 0; j < out.size() && j < toServer_.size(); ++j)
      if (toServer_[j] >= 0 && toServer_[j] < static_cast<int>(values.size())) out[j] = values[toServer_[j]];
    return out;
  }

  RobotLink* link_;
  QTimer* timer_ = nullptr;
  kme::client::Connection conn_;
  std::string host_;
  int port_ = 0;
  bool wanted_ = false;     // the user wants a connection (reconnect after a loss)
  bool connected_ = false;  // hello done
  std::vector<std::string> joints_;
  std::vector<int> toServer_;  // document joint -> server index, -1 absent
  std::vector<double> serverTarget_;  // the last commanded pose streamed (server order)
  static constexpr double targetHz = 25;  // sliders follow a playback smoothly enough
  static constexpr double measuredHz = RobotLink::measuredPoseHz;  // the 3D view's ghost of the live robot
  std::uint64_t dropped_ = 0;
  Clock::time_point lastAttempt_{}, lastPing_{}, lastSend_{};
  Clock::time_point lastStamped_{};  // the last stamped sample the ghost took
};

}  // namespace kme::editor
