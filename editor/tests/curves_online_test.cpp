// Online: the curves view's playhead and partial poses against a real kme-server (ideal backend),
// observed through a second client.
#include <chrono>
#include <cmath>
#include <memory>

#include <QAction>
#include <QApplication>
#include <QElapsedTimer>
#include <QFileInfo>
#include <QLabel>
#include <QMouseEvent>
#include <QRadioButton>
#include <QSettings>
#include <QStatusBar>
#include <QTest>
#include <QUndoStack>

#include "curves_model.hpp"
#include "curves_view.hpp"
#include "document.hpp"
#include "file_actions.hpp"
#include "kme/client/client.hpp"
#include "kme/testing/server_process.hpp"
#include "main_window.hpp"
#include "panels/curves_panel.hpp"
#include "panels/stiffness_panel.hpp"
#include "panels/store_scope_button.hpp"
#include "robot_controller.hpp"
#include "robot_link.hpp"
#include "robot_sync.hpp"
#include "scrubber.hpp"
#include "test_util.hpp"

namespace kme::editor::test {

namespace {
using namespace std::chrono_literals;

struct Connected {
  kme::testing::ServerProcess server{{"--robot", "nao-rc", "--backend", "ideal"}};
  std::unique_ptr<MainWindow> w;
  kme::client::Connection observer;
  bool start() {
    w = std::make_unique<MainWindow>();
    w->files()->askSave = [](const QString&) { return FileActions::Answer::discard; };
    w->resize(1500, 950);
    w->show();
    w->connectTo(QStringLiteral("127.0.0.1"), server.port());
    if (!waitFor([&] { return w->link()->isConnected(); }, 10000)) return false;
    if (!w->link()->anyStiff()) w->stiffness()->onButton()->click();
    if (!waitFor([&] { return w->link()->anyStiff() && w->controller()->sync()->robotKnown(); }, 5000)) return false;
    return observer.connect("127.0.0.1", server.port(), 3s) && observer.hello("curves test observer");
  }
  std::vector<double> target() {
    auto t = observer.get_target();
    return t ? *t : std::vector<double>();
  }
};

#define START(c)                                                                                          \
  if (!QFileInfo::exists(QStringLiteral(KME_SERVER_BINARY))) QSKIP("kme-server is not built");            \
  Connected c;                                                                                            \
  QVERIFY2(c.server.ok(), ("kme-server did not start: " + c.server.first_line()).c_str());                \
  QVERIFY(c.start())

void mouse(QWidget* w, QEvent::Type type, QPointF at) {
  QMouseEvent e(type, at, w->mapToGlobal(at), type == QEvent::MouseMove ? Qt::NoButton : Qt::LeftButton,
                type == QEvent::MouseButtonRelease ? Qt::NoButton : Qt::LeftButton, Qt::NoModifier);
  QApplication::sendEvent(w, &e);
}

double rulerY(CurvesView* v) { return v->mapping().ruler.center().y(); }

// the largest |target - pose| over the joints the pose sets
double distance(const std::vector<double>& target, const kme::PoseValues& pose) {
  if (target.size() != pose.size()) return 1e9;
  double d = 0;
  for (std::size_t j = 0; j < pose.size(); ++j)
    if (pose[j]) d = std::max(d, std::abs(target[j] - *pose[j]));
  return d;
}
}  // namespace

class CurvesOnlineTest : public QObject {
  Q_OBJECT
 private slots:
  void init() {
    clearRecoveryDir();
    QSettings().remove(QStringLiteral("poseTable"));
  }

  // stiff and connected: the playhead sends a timed goto from where the robot is, at no more than
  // the ease-in's fraction of each joint's velocity limit, and the robot gets to the motion at t
  void scrubMovesAStiffRobotAtTheApproachSpeed() {
    START(c);
    auto& w = c.w;
    QVERIFY(w->files()->openPath(dataFile(QStringLiteral("motions/wave-smooth.kmotion"))));
    auto* view = w->curves()->view();
    view->resize(1000, 320);
    view->grab();
    const auto& model = view->model();
    const auto limits = kme::joint_limits(w->document()->robot());
    const auto start = c.target();
    QVERIFY(!start.empty());
    const double t = model.keyTime(2);  // the arm raised
    const auto goal = model.poseAt(t);
    QVERIFY(distance(start, goal) > 1.0);
    const int steps = w->document()->undoStack()->count();
    const double x = view->mapping().x(t);
    mouse(view, QEvent::MouseButtonPress, QPointF(x, rulerY(view)));
    mouse(view, QEvent::MouseButtonRelease, QPointF(x, rulerY(view)));
    auto* scrubber = w->curves()->scrubber();
    QCOMPARE(scrubber->gotosSent(), 1);
    const auto goalAtPlayhead = model.poseAt(view->playhead());
    const double expected = scrubSeconds(start, goalAtPlayhead, limits, kme::default_approach_scale, RobotSync::minimumTransition);
    QCOMPARE(scrubber->lastSeconds(), expected);
    QVERIFY(scrubber->lastSeconds() >= RobotSync::minimumTransition);
    QCOMPARE(w->document()->undoStack()->count(), steps);  // not an edit
    // watch it go: no jump, no joint faster than the approach speed (measured over >= 100 ms)
    QElapsedTimer clock;
    clock.start();
    std::vector<std::pair<double, std::vector<double>>> seen;
    seen.emplace_back(0.0, start);
    while (clock.elapsed() < 6000) {
      auto now = c.target();
      if (now.empty()) continue;
      const double at = clock.elapsed() / 1000.0;
      if (at - seen.back().first >= 0.1) seen.emplace_back(at, now);
      if (distance(now, goalAtPlayhead) < 1e-6) break;
      QTest::qWait(10);
    }
    QVERIFY2(distance(c.target(), goalAtPlayhead) < 1e-6, "the robot did not get to the motion at the playhead");
    QVERIFY(clock.elapsed() / 1000.0 > 0.8 * expected);
    QVERIFY(seen.size() >= 5);
    for (std::size_t i = 1; i < seen.size(); ++i) {
      const double dt = seen[i].first - seen[i - 1].first;
      for (std::size_t j = 0; j < limits.size(); ++j) {
        const double speed = std::abs(seen[i].second[j] - seen[i - 1].second[j]) / dt;
        QVERIFY2(speed <= kme::default_approach_scale * limits.vmax[j] * 1.3 + 0.05,
                 qPrintable(QStringLiteral("joint %1 at %2 rad/s").arg(j).arg(speed)));
      }
    }
    // a drag of the playhead: gotos coalesced, the robot ends at the motion where it was released
    const int before = scrubber->gotosSent();
    const double t1 = model.keyTime(4), t2 = model.keyTime(6);
    mouse(view, QEvent::MouseButtonPress, QPointF(view->mapping().x(t1), rulerY(view)));
    const int moves = 20;
    for (int i = 1; i <= moves; ++i) {
      mouse(view, QEvent::MouseMove, QPointF(view->mapping().x(t1 + (t2 - t1) * i / moves), rulerY(view)));
      QTest::qWait(15);
    }
    mouse(view, QEvent::MouseButtonRelease, QPointF(view->mapping().x(t2), rulerY(view)));
    const int sent = scrubber->gotosSent() - before;
    QVERIFY2(sent >= 2 && sent < moves, qPrintable(QStringLiteral("%1 gotos for %2 moves").arg(sent).arg(moves)));
    const auto end = model.poseAt(view->playhead());
    QVERIFY(waitFor([&] { return distance(c.target(), end) < 1e-6; }, 6000));
  }

  // limp: the playhead moves only the sliders
  void scrubWithALimpRobotMovesOnlyTheSliders() {
    START(c);
    auto& w = c.w;
    QVERIFY(w->files()->openPath(dataFile(QStringLiteral("motions/wave-smooth.kmotion"))));
    w->stiffness()->offButton()->click();
    QVERIFY(waitFor([&] { return !w->link()->anyStiff(); }, 3000));
    auto* view = w->curves()->view();
    view->resize(1000, 320);
    const auto before = c.target();
    const double t = view->model().keyTime(2);
    mouse(view, QEvent::MouseButtonPress, QPointF(view->mapping().x(t), rulerY(view)));
    mouse(view, QEvent::MouseButtonRelease, QPointF(view->mapping().x(t), rulerY(view)));
    QCOMPARE(w->curves()->scrubber()->gotosSent(), 0);
    const int rsp = w->document()->robot().index_of("RShoulderPitch");
    QCOMPARE(w->document()->jointValue(rsp), *view->model().poseAt(view->playhead())[rsp]);
    // a send would reach the robot a moment later: only a window shows none does
    QVERIFY(loopTimePasses(c.observer, 0.3));
    QCOMPARE(c.target(), before);
  }

  // a motion of right-arm poses played: the head the user moved stays where it is
  void playLeavesUnsetJointsAlone() {
    START(c);
    auto& w = c.w;
    auto* doc = w->document();
    const auto& robot = doc->robot();
    const int hy = robot.index_of("HeadYaw"), rsp = robot.index_of("RShoulderPitch");
    doc->setJoint(hy, 0.3);  // a slider: sent alone
    QVERIFY(waitFor([&] { auto t = c.target(); return !t.empty() && std::abs(t[hy] - 0.3) < 1e-9; }, 3000));
    w->storeScope()->setChosenChains({QStringLiteral("RArm")});
    doc->setJoint(rsp, 0.5);
    doc->storePose();
    doc->setJoint(rsp, -0.5);
    doc->storePose();
    QVERIFY(!doc->motion().poses[0].values[hy]);
    doc->setCurrentRow(0);
    w->findChild<QAction*>(QStringLiteral("actionPlay"))->trigger();
    QCOMPARE(w->controller()->playing(), RobotController::Playing::motion);
    bool headStill = true;
    QVERIFY(waitFor([&] {
      auto t = c.target();
      if (!t.empty()) headStill = headStill && std::abs(t[hy] - 0.3) < 1e-9;
      return w->controller()->playing() == RobotController::Playing::idle;
    }, 15000));
    QVERIFY(headStill);
    const auto t = c.target();
    QVERIFY(std::abs(t[rsp] + 0.5) < 1e-9);
    QVERIFY(std::abs(t[hy] - 0.3) < 1e-9);
  }

  // a playback from pose 1: the playhead crosses pose 1's ease-in block (before 0 s) and then the
  // motion; a Stop late in it says the pose it was moving into (the cursor, not the selected row)
  void thePlayheadCrossesTheEaseInAndStopSaysWhereItWas() {
    START(c);
    auto& w = c.w;
    QVERIFY(w->files()->openPath(dataFile(QStringLiteral("motions/wave-smooth.kmotion"))));
    auto* view = w->curves()->view();
    QVERIFY(view->model().easeIn() > 0.5);
    w->document()->setCurrentRow(0);
    w->findChild<QAction*>(QStringLiteral("actionPlay"))->trigger();
    QVERIFY(waitFor([&] { return view->playhead() < -0.05; }, 5000));
    QVERIFY(view->playhead() >= -view->model().easeIn());
    QVERIFY2(w->curves()->statusLine()->text().contains(QStringLiteral("the ease-in to pose 1")),
             qPrintable(QStringLiteral("%1 at %2").arg(w->curves()->statusLine()->text()).arg(view->playhead())));
    QVERIFY(waitFor([&] { return view->playhead() > 0.05; }, 10000));
    QVERIFY(waitFor([&] { return w->controller()->cursor() >= 3; }, 10000));
    QCOMPARE(w->document()->currentRow(), 0);  // the selection stays where the playback started
    w->findChild<QAction*>(QStringLiteral("actionStop"))->trigger();
    const QString said = w->statusBar()->currentMessage();
    QVERIFY2(said.contains(QStringLiteral("moving into pose %1 of").arg(w->controller()->cursor() + 1)) &&
                 !said.contains(QStringLiteral("moving into pose 1 of")),
             qPrintable(said));
  }

  // Store with the scope "stiff joints": a limp chain is left unset
  void storeTheStiffChainsOnly() {
    START(c);
    auto& w = c.w;
    auto* doc = w->document();
    const auto& robot = doc->robot();
    const int larm = robot.chain_index("LArm");
    w->link()->setStiffnessChain(QStringLiteral("LArm"), robot.chains[larm].joints, false);
    QVERIFY(waitFor([&] { return !w->link()->isStiff(robot.chains[larm].joints.front()); }, 3000));
    w->storeScope()->setScope(StoreScopeButton::Scope::stiff);
    QCOMPARE(w->storeScope()->text(), QStringLiteral("Store: stiff joints (%1) ▾").arg(robot.size() - robot.chains[larm].joints.size()));
    doc->storePose();
    const auto& p = doc->motion().poses.at(0);
    for (std::size_t j = 0; j < robot.size(); ++j) {
      const bool inLArm = robot.joints[j].chain == "LArm";
      QCOMPARE(p.values[j].has_value(), !inLArm);
    }
  }
};

int runCurvesOnlineTests(int argc, char** argv) {
  CurvesOnlineTest t;
  return runTestClass(t, argc, argv);
}

}  // namespace kme::editor::test

#include "curves_online_test.moc"
