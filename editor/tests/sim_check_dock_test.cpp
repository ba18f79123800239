// editor_sim_check_test: "Check in simulation" in the main window (offscreen): the action runs the
// physics check of kme check --sim on the edited motion in a worker thread and the dock shows the
// report; a finding's row selects its pose. On the MuJoCo Nao (nao-rc), a few simulated seconds.
#include <cmath>

#include <QAction>
#include <QApplication>
#include <QComboBox>
#include <QLabel>
#include <QMap>
#include <QMenuBar>
#include <QStandardPaths>
#include <QStyleFactory>
#include <QTableWidget>
#include <QTemporaryDir>
#include "pose_table_model.hpp"
#include "panels/sequence_panel.hpp"
#include <QTest>

#include "document.hpp"
#include "kme/client/client.hpp"
#include "kme/testing/server_process.hpp"
#include "robot_link.hpp"
#include "file_actions.hpp"
#include "kme/analysis/sim_check.hpp"
#include "kme/formats/motion_file.hpp"
#include "main_window.hpp"
#include "sim_check/sim_check_dock.hpp"
#include "test_util.hpp"

namespace kme::editor::test {
namespace {

std::unique_ptr<MainWindow> editor(SimCheckDock** dock) {
  auto w = std::make_unique<MainWindow>();
  w->files()->askSave = [](const QString&) { return FileActions::Answer::discard; };
  *dock = installSimCheck(w.get());
  return w;
}

bool checked(SimCheckDock* dock) { return waitFor([dock] { return !dock->running() && dock->report(); }, 60000); }

}  // namespace

class SimCheckDockTest : public QObject {
  Q_OBJECT
 private slots:
  void init() { clearRecoveryDir(); }

  void theActionIsInTheSimulatorMenuAndChecksTheMotion() {
    SimCheckDock* dock = nullptr;
    auto w = editor(&dock);
    QVERIFY(w->files()->openPath(dataFile(QStringLiteral("motions/bow.kmotion"))));
    QAction* action = w->findChild<QAction*>(QStringLiteral("actionCheckInSimulation"));
    QVERIFY(action);
    bool inMenu = false;
    for (QAction* m : w->menuBar()->actions())
      if (m->menu() && m->text().remove(QLatin1Char('&')) == QLatin1String("Simulator"))
        inMenu = m->menu()->actions().contains(action);
    QVERIFY(inMenu);
    QVERIFY(!dock->report());
    action->trigger();
    QVERIFY(dock->running());  // in a worker: the window goes on
    QVERIFY(!action->isEnabled());
    QVERIFY(checked(dock));
    QVERIFY(action->isEnabled());
    const analysis::SimReport& r = *dock->report();
    QVERIFY2(r.error.empty(), r.error.c_str());
    QVERIFY(!r.fell);
    QVERIFY(r.completed);
    QVERIFY2(dock->summary()->text().contains(QStringLiteral("Stayed up")), qPrintable(dock->summary()->text()));
    QVERIFY(dock->summary()->text().contains(QStringLiteral("nao-rc")));
    QCOMPARE(dock->findings()->rowCount(), 0);
    QCOMPARE(dock->joints()->rowCount(), 22);
    QCOMPARE(dock->joints()->item(0, 0)->text(), QStringLiteral("HeadYaw"));
  }

  // Try on the simulated robot: the connected sim server's robot lies down in pose 1 (not in its
  // rest pose) and plays the motion; the check of the same start gives the verdict
  void tryLaysTheConnectedRobotDownInPoseOneAndPlays() {
    kme::testing::ServerProcess server({"--robot", "nao-rc", "--backend", "sim"});
    QVERIFY2(server.ok(), server.first_line().c_str());
    SimCheckDock* dock = nullptr;
    auto w = editor(&dock);
    // wave with its first pose's right arm raised forward (the rest pose has it down)
    QTemporaryDir dir;
    QVERIFY(w->files()->openPath(dataFile(QStringLiteral("motions/wave.kmotion"))));
    const kme::RobotDescription nao = w->document()->robot();
    kme::Motion wave = w->document()->motion();
    const auto arm = static_cast<std::size_t>(nao.index_of("RShoulderPitch"));
    wave.poses[0].values[arm] = 0.0;
    const QString file = dir.filePath(QStringLiteral("wave-up.kmotion"));
    QVERIFY(kme::write_motion_file(file.toStdString(), wave, &nao, kme::MotionFormat::native).empty());
    QVERIFY(w->files()->openPath(file));
    QAction* tryAction = w->findChild<QAction*>(QStringLiteral("actionTryInSimulation"));
    QVERIFY(tryAction);
    QVERIFY(!tryAction->isEnabled());  // not connected
    w->connectTo(QStringLiteral("127.0.0.1"), server.port());
    QVERIFY(waitFor([&] { return w->link()->isConnected() && tryAction->isEnabled(); }, 10000));
    dock->startChoice()->setCurrentIndex(1);  // face up, in pose 1
    // pose 1's raised arm, where the rest pose has it down
    const double wanted = analysis::whole_pose(w->document()->motion(), w->document()->robot(), 0)[arm];
    QCOMPARE(wanted, 0.0);
    kme::client::Connection obs;
    QVERIFY(obs.connect("127.0.0.1", server.port()) && obs.hello("observer"));
    // ten times slower: the motion's own ease-in to pose 1 would take the arm there only after
    // seconds, so an arm there at once is the lying pose
    QAction* slow = w->findChild<QAction*>(QStringLiteral("actionSimPace10"));
    QVERIFY(slow);
    slow->trigger();
    // the server took the pace (the link knows it once the server has answered)
    QVERIFY(waitFor([&] { return std::fabs(w->link()->simStatus().timeFactor - 0.1) < 1e-9; }, 5000));
    const auto before = obs.status();
    QVERIFY(before);
    tryAction->trigger();
    // it lies (torso low), with the arm where pose 1 has it while the motion starts: within 0.15 s
    // of the server's own (simulated, ten times slow) clock, long before an ease-in could get there
    bool lay = false, inPose = false;
    double simSeconds = 0;
    QVERIFY2(waitFor([&] {
      if (auto s = obs.sensors())
        for (const auto& [name, value] : *s)
          if (name == "sim.fallen" && value == 1) lay = true;
      if (auto p = obs.get_pose(); p && p->size() > arm && std::fabs((*p)[arm] - wanted) < 0.15) inPose = true;
      if (auto st = obs.status()) simSeconds = st->time - before->time;
      return lay && inPose;
    }, 15000), lay ? "lying, but not in pose 1" : "not lying");
    qInfo("in pose 1, lying, after %.3f s of the robot's clock", simSeconds);
    QVERIFY2(simSeconds >= 0 && simSeconds < 0.15, qPrintable(QStringLiteral("in pose 1 after %1 s of the robot's clock").arg(simSeconds)));
    QVERIFY(checked(dock));
    const QString text = dock->summary()->text();
    QVERIFY2(text.startsWith(QStringLiteral("On the simulated robot: laid face up in pose 1 and played.")), qPrintable(text));
    QVERIFY2(text.contains(QStringLiteral("starting face up")), qPrintable(text));
  }

  // a report of another motion, or of the motion before an edit, is marked out of date
  void anOldReportIsMarkedOutOfDate() {
    SimCheckDock* dock = nullptr;
    auto w = editor(&dock);
    QVERIFY(w->files()->openPath(dataFile(QStringLiteral("motions/bow.kmotion"))));
    dock->checkAction()->trigger();
    QVERIFY(checked(dock));
    QVERIFY(!dock->stale());
    QVERIFY(w->document()->retimePose(0, 1.5).isEmpty());
    QVERIFY(dock->stale());
    QVERIFY2(dock->summary()->text().contains(QStringLiteral("Out of date: the motion was edited since")),
             qPrintable(dock->summary()->text()));
    dock->checkAction()->trigger();
    QVERIFY(checked(dock) && waitFor([&] { return !dock->stale(); }, 60000));
    QVERIFY(w->files()->openPath(dataFile(QStringLiteral("motions/wave.kmotion"))));
    QVERIFY(dock->summary()->text().contains(QStringLiteral("Out of date: another motion was opened")));
  }

  // an ambiguous shortcut fires neither action (Qt says "Ambiguous shortcut overload"): F6 was
  // both Step and Check in simulation
  void everyShortcutBelongsToOneAction() {
    SimCheckDock* dock = nullptr;
    auto w = editor(&dock);
    QMap<QString, QAction*> owner;
    for (QAction* a : w->findChildren<QAction*>())
      for (const QKeySequence& k : a->shortcuts()) {
        const QString key = k.toString();
        QAction* other = owner.value(key, nullptr);
        QVERIFY2(!other || other == a,
                 qPrintable(key + QStringLiteral(": ") + (other ? other->text() : QString()) + QStringLiteral(" and ") + a->text()));
        owner[key] = a;
      }
    QAction* action = w->findChild<QAction*>(QStringLiteral("actionCheckInSimulation"));
    QVERIFY(action);
    QCOMPARE(action->shortcut(), QKeySequence(QStringLiteral("F7")));
  }

  void aFallIsAFindingThatSelectsItsPose() {
    SimCheckDock* dock = nullptr;
    auto w = editor(&dock);
    Document* doc = w->document();
    QVERIFY(w->files()->openPath(dataFile(QStringLiteral("motions/bow.kmotion"))));
    // bent at the hips with straight legs, leaning forward on the ankles: it falls on its face
    kme::Motion m = doc->motion();
    const kme::RobotDescription robot = doc->robot();
    auto bowed = robot.rest_pose();
    for (const char* n : {"LHipPitch", "RHipPitch"}) bowed[static_cast<std::size_t>(robot.index_of(n))] = -1.5;
    for (const char* n : {"LKneePitch", "RKneePitch"}) bowed[static_cast<std::size_t>(robot.index_of(n))] = 0;
    for (const char* n : {"LAnklePitch", "RAnklePitch"}) bowed[static_cast<std::size_t>(robot.index_of(n))] = -0.6;
    m.poses.resize(3);
    m.poses[0].time = 0.5;
    m.poses[0].values = Pose::full(robot.rest_pose());
    m.poses[1].time = 0.3;
    m.poses[1].values = Pose::full(bowed);
    m.poses[2].time = 1.5;
    m.poses[2].values = Pose::full(bowed);
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("fall.kmotion"));
    const std::string error = kme::write_motion_file(path.toStdString(), m, &robot, kme::MotionFormat::native);
    QVERIFY2(error.empty(), error.c_str());
    QVERIFY(w->files()->openPath(path));
    doc->setCurrentRow(0);
    dock->check();
    QVERIFY(checked(dock));
    const analysis::SimReport& r = *dock->report();
    QVERIFY(r.fell);
    QVERIFY2(dock->summary()->text().contains(QStringLiteral("FELL")), qPrintable(dock->summary()->text()));
    int row = -1;
    for (int i = 0; i < dock->findings()->rowCount(); ++i)
      if (dock->findings()->item(i, 0)->text() == QLatin1String("fall")) row = i;
    QVERIFY(row >= 0);
    QVERIFY(r.fall_pose >= 1);
    QCOMPARE(dock->findings()->item(row, 1)->text(), QString::number(r.fall_pose + 1));
    // a click on it: its pose is the current one
    emit dock->findings()->cellClicked(row, 0);
    QCOMPARE(doc->currentRow(), r.fall_pose);
  }

  void startsFaceUp() {
    SimCheckDock* dock = nullptr;
    auto w = editor(&dock);
    QVERIFY(w->files()->openPath(dataFile(QStringLiteral("motions/bow.kmotion"))));
    dock->startChoice()->setCurrentIndex(1);
    dock->check();
    QVERIFY(checked(dock));
    QCOMPARE(QString::fromStdString(dock->report()->start), QStringLiteral("face up at a pose"));  // in pose 1
    QVERIFY(!dock->report()->started_upright);
    QVERIFY(!dock->report()->fell);
    QVERIFY(dock->summary()->text().contains(QStringLiteral("lying")));
  }

  void aMotionsOwnStartAndGoalAreTheDefaults() {
    // a .kmotion that says it stands up from lying face down: opened, the dock lies it there
    SimCheckDock* dock = nullptr;
    auto w = editor(&dock);
    auto read = kme::read_motion_file(dataFile(QStringLiteral("motions/bow.kmotion")).toStdString(), nullptr);
    QVERIFY(read.motion && read.robot);
    read.motion->start = "face-down";
    read.motion->goal = "stand-up";
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("lying.kmotion"));
    QVERIFY(kme::write_motion_file(path.toStdString(), *read.motion, &*read.robot, kme::MotionFormat::native).empty());
    QVERIFY(w->files()->openPath(path));
    QCOMPARE(dock->startChoice()->currentIndex(), 2);
    dock->check();
    QVERIFY(checked(dock));
    QCOMPARE(dock->report()->goal, analysis::SimGoal::stand_up);
    QVERIFY(!dock->report()->goal_met);
    QVERIFY2(dock->summary()->text().contains(QStringLiteral("DID NOT STAND UP")), qPrintable(dock->summary()->text()));
    // the poses it lay in are marked in the pose table's Margin column, not judged as standing
    auto* model = w->sequence()->model();
    QVERIFY(model->lying(0));
    QCOMPARE(model->data(model->index(0, PoseTableModel::balanceColumn)).toString(), QStringLiteral("lying"));
    QVERIFY(model->data(model->index(0, PoseTableModel::balanceColumn), Qt::ToolTipRole).toString().contains(QStringLiteral("face down")));
    // an edit makes the marks stale: gone
    QVERIFY(model->setData(model->index(0, PoseTableModel::timeColumn), 1.5));
    QVERIFY(!model->lying(0));
  }
};

}  // namespace kme::editor::test

int main(int argc, char** argv) {
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
  QStandardPaths::setTestModeEnabled(true);
  QApplication app(argc, argv);
  QApplication::setApplicationName(QStringLiteral("kme-editor-sim-check-test"));
  QApplication::setOrganizationName(QStringLiteral("kme-test"));
  QApplication::setStyle(QStyleFactory::create(QStringLiteral("Fusion")));
  kme::editor::test::SimCheckDockTest t;
  return QTest::qExec(&t, argc, argv);
}

#include "sim_check_dock_test.moc"
