// editor_record_test: Record by demonstration in the main window (issue 22), offscreen, against the
// real kme-server on the simulated Nao. The editor records LArm while the test moves it with the
// simulated hand (sim_hand, sent through the editor's own link: the editor holds control), and a
// second connection watches the stiffness. The poses come in as one undo step, a larger tolerance
// gives fewer, the stiffness comes back as it was; a cancelled countdown leaves everything stiff and
// nothing recorded; a joint that never reaches its hold is named and stays limp; a broken
// connection keeps the samples and leaves the arm limp (the server holds); closing the window while
// recording makes the arm stiff before it closes.
#include <QAction>
#include <QApplication>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QPushButton>
#include <QStandardPaths>
#include <QStyleFactory>
#include <QTest>
#include <QToolButton>
#include <QUndoStack>

#include <chrono>
#include <cmath>
#include <memory>

#include "curves_view.hpp"
#include "document.hpp"
#include "file_actions.hpp"
#include "kme/client/client.hpp"
#include "kme/testing/server_process.hpp"
#include "main_window.hpp"
#include "panels/curves_panel.hpp"
#include "panels/message_panel.hpp"
#include "panels/stiffness_panel.hpp"
#include "record/record_bar.hpp"
#include "record/record_controller.hpp"
#include "robot_link.hpp"
#include "test_util.hpp"

namespace kme::editor::test {
namespace {

using namespace std::chrono_literals;
using State = RecordController::State;

// the editor on the simulated Nao, connected and in control, with LArm ticked to record
struct Rig {
  kme::testing::ServerProcess server{{"--robot", "nao-rc", "--backend", "sim"}};
  std::unique_ptr<MainWindow> w;
  RecordUi ui;
  kme::client::Connection watcher;
  std::vector<std::string> wire;
  bool ok = false;

  Rig() {
    if (!server.ok()) return;
    w = std::make_unique<MainWindow>();
    w->files()->askSave = [](const QString&) { return FileActions::Answer::discard; };
    ui = installRecorder(w.get());
    ui.controller->countdownSeconds = 1;
    if (!watcher.connect("127.0.0.1", server.port(), 5s)) return;
    auto hello = watcher.hello("editor_record_test watcher");
    if (!hello) return;
    wire = hello->joints;
    ok = true;
  }
  bool connect() {
    w->connectTo(QStringLiteral("127.0.0.1"), server.port());
    if (!waitFor([&] { return w->link()->isConnected(); }, 10000)) return false;
    w->link()->takeControl();
    const int larm = w->document()->robot().chain_index("LArm");
    w->stiffness()->setRecordChains({larm});
    return waitFor([&] { return ui.controller->unavailableReason().isEmpty(); }, 5000);
  }
  int doc(const char* name) const { return w->document()->robot().index_of(name); }
  int wireIndex(const char* name) const {
    for (std::size_t k = 0; k < wire.size(); ++k)
      if (wire[k] == name) return static_cast<int>(k);
    return -1;
  }
  std::vector<double> stiffness() {
    auto s = watcher.get_stiffness();
    return s ? *s : std::vector<double>();
  }
  double measured(const char* name) {
    auto p = watcher.get_pose();
    return p ? (*p)[static_cast<std::size_t>(wireIndex(name))] : NAN;
  }
  // LArm's stiffness, the largest of its joints
  double armStiffness() {
    const auto s = stiffness();
    double most = -1;
    for (const char* j : {"LShoulderPitch", "LShoulderRoll", "LElbowYaw", "LElbowRoll"})
      if (!s.empty()) most = std::max(most, s[static_cast<std::size_t>(wireIndex(j))]);
    return most;
  }
};

#define NEED_RIG(r) QVERIFY2((r).ok, ("kme-server did not start: " + (r).server.first_line()).c_str())

}  // namespace

class RecordTest : public QObject {
  Q_OBJECT
 private slots:
  void init() { clearRecoveryDir(); }

  // the button says why it cannot record; then LArm recorded while the hand waves it, one undo step
  void recordsTheLimpArmAsPosesInOneUndoStep() {
    Rig r;
    NEED_RIG(r);
    QAction* record = r.ui.action;
    QVERIFY(!record->isEnabled());
    QVERIFY2(record->toolTip().contains(QStringLiteral("Connect")), qPrintable(record->toolTip()));
    auto* button = r.w->findChild<QToolButton*>(QStringLiteral("recordButton"));
    QVERIFY(button);
    QCOMPARE(button->defaultAction(), record);
    QVERIFY(r.w->files()->openPath(dataFile(QStringLiteral("motions/bow.kmotion"))));
    Document* d = r.w->document();
    const kme::Motion original = d->motion();
    const int poses = d->poseCount();
    d->setCurrentRow(1);
    QVERIFY(r.connect());
    QVERIFY(record->isEnabled());
    const auto before = r.stiffness();
    QVERIFY(!before.empty());
    QVERIFY(r.armStiffness() > 0.9);

    // the countdown, then limp; Stop while recording
    record->trigger();
    QCOMPARE(r.ui.controller->state(), State::countdown);
    QVERIFY2(record->text().startsWith(QStringLiteral("Cancel")), qPrintable(record->text()));
    QVERIFY(!r.ui.bar->isHidden());
    QVERIFY2(r.ui.bar->label()->text().contains(QStringLiteral("Recording LArm in 1")), qPrintable(r.ui.bar->label()->text()));
    QVERIFY(waitFor([&] { return r.ui.controller->state() == State::recording; }, 5000));
    QVERIFY2(record->text().contains(QStringLiteral("Stop")), qPrintable(record->text()));
    QVERIFY(waitFor([&] { return r.armStiffness() == 0.0; }, 3000));
    // the hand swings the shoulder down and up again in 1.5 s
    const int pitch = r.doc("LShoulderPitch");
    const double from = r.measured("LShoulderPitch");
    QVERIFY(std::isfinite(from));
    QElapsedTimer clock;
    clock.start();
    while (clock.elapsed() < 1700) {
      const double t = std::min(1.5, clock.elapsed() / 1000.0);
      r.w->link()->simHand({{pitch, from - 0.7 * std::sin(M_PI * t / 1.5)}});
      QTest::qWait(20);
    }
    // the live trace: the recorded joints plotted, their samples drawn
    CurvesView* view = r.w->curves()->view();
    QVERIFY(waitFor([&] { return !view->trace().empty() && view->trace().front().second.size() > 20; }, 2000));
    QCOMPARE(r.w->curves()->shownJoints().size(), std::size_t(4));
    const std::size_t samples = r.ui.controller->samples().times.size();
    QVERIFY2(samples >= 50, qPrintable(QString::number(samples)));
    record->trigger();
    QVERIFY(waitFor([&] { return r.ui.controller->state() == State::idle; }, 15000));

    // one undo step inserted the poses after the selected row, LArm only
    const int k = d->poseCount() - poses;
    QVERIFY2(k >= 3, qPrintable(QString::number(k)));
    QCOMPARE(r.ui.controller->firstRow(), 2);
    QCOMPARE(QString::fromStdString(d->motion().poses[2].name), QStringLiteral("rec 1"));
    QVERIFY(d->motion().poses[2].values[static_cast<std::size_t>(pitch)].has_value());
    QVERIFY(!d->motion().poses[2].values[static_cast<std::size_t>(r.doc("RShoulderPitch"))].has_value());
    QVERIFY(r.ui.controller->resultApplies());
    QVERIFY(r.ui.bar->isVisibleTo(r.w.get()));
    QVERIFY(!view->trace().empty() || waitFor([&] { return !view->trace().empty(); }, 1000));
    const QString said = r.w->messages()->text();
    for (const char* text : {"Recording LArm at 50 Hz", "stiff again", "samples in", "keyframes within 0.010 rad"})
      QVERIFY2(said.contains(QLatin1String(text)), qPrintable(said));

    // the stiffness back as it was (the server ramps it), the arm held where the hand left it
    QVERIFY(waitFor([&] { return r.stiffness() == before; }, 5000));

    // the tolerance re-reduces the kept samples: each change one step, fewer poses when larger
    QUndoStack* undo = d->undoStack();
    const int steps = undo->index();
    QVERIFY(r.ui.controller->setTolerance(0.002).isEmpty());
    const int fine = d->poseCount() - poses;
    r.ui.bar->toleranceBox()->setValue(0.2);
    QCOMPARE(undo->index(), steps + 2);  // the spin box's change, a step of its own at once
    // another right after it (an arrow held, the wheel: less than 0.6 s apart) folds into that step
    r.ui.bar->toleranceBox()->setValue(0.21);
    QCOMPARE(undo->index(), steps + 2);
    QCOMPARE(r.ui.controller->tolerance(), 0.21);
    QVERIFY(r.ui.controller->setTolerance(0.1).isEmpty());
    const int coarse = d->poseCount() - poses;
    QVERIFY2(coarse < fine, qPrintable(QStringLiteral("%1 vs %2").arg(coarse).arg(fine)));
    qInfo("%d samples: %d poses within 0.01 rad, %d within 0.002, %d within 0.1", int(samples), k, fine, coarse);
    QCOMPARE(undo->index(), steps + 3);
    QVERIFY(r.ui.controller->resultApplies());
    // a change right after another (a spin box held) folds into it
    QVERIFY(r.ui.controller->setTolerance(0.15, true).isEmpty());
    QCOMPARE(undo->index(), steps + 3);
    QVERIFY(r.ui.controller->resultApplies());
    // undone: the tolerances, then the recording: the motion exactly as it was
    for (int i = 0; i < 3; ++i) undo->undo();
    QCOMPARE(d->poseCount() - poses, k);
    undo->undo();
    QVERIFY(d->motion() == original);
    QVERIFY(!r.ui.controller->resultApplies());
    // the samples are kept: a new tolerance inserts them again (one step)
    QVERIFY(r.ui.controller->setTolerance(0.05).isEmpty());
    QVERIFY(d->poseCount() > poses);
    undo->undo();
    QVERIFY(d->motion() == original);
    r.ui.bar->doneButton()->click();
    QVERIFY(!r.ui.controller->hasRecording());
    QVERIFY(r.ui.bar->isHidden());
  }

  // Cancel during the countdown: nothing goes limp, nothing is recorded or inserted
  void cancelledCountdownLeavesEverythingStiff() {
    Rig r;
    NEED_RIG(r);
    r.ui.controller->countdownSeconds = 3;
    QVERIFY(r.connect());
    Document* d = r.w->document();
    const int steps = d->undoStack()->index();
    const auto before = r.stiffness();
    r.ui.action->trigger();
    QCOMPARE(r.ui.controller->state(), State::countdown);
    QCOMPARE(r.ui.action->text(), QStringLiteral("Cancel (3)"));
    QVERIFY(waitFor([&] { return r.ui.controller->countdownLeft() == 2; }, 2000));
    QCOMPARE(r.ui.action->text(), QStringLiteral("Cancel (2)"));
    r.ui.action->trigger();
    QCOMPARE(r.ui.controller->state(), State::idle);
    // the countdown would have ended 2 s after the cancel: only a window past that shows nothing goes limp
    QVERIFY(loopTimePasses(r.watcher, 3.0));
    QCOMPARE(r.ui.controller->state(), State::idle);
    QCOMPARE(r.stiffness(), before);
    QVERIFY(r.armStiffness() > 0.9);
    QVERIFY(!r.ui.controller->hasRecording());
    QCOMPARE(d->undoStack()->index(), steps);
    QVERIFY(r.ui.bar->isHidden());
    QVERIFY2(r.w->messages()->text().contains(QStringLiteral("cancelled")), qPrintable(r.w->messages()->text()));
  }

  // a joint never close enough to its hold: the wait says which, then it stays limp (never a jump),
  // and the recording still becomes poses
  void aJointBeyondItsHoldIsNamedAndStaysLimp() {
    Rig r;
    NEED_RIG(r);
    r.ui.controller->countdownSeconds = 0;
    // a limp joint's hold follows it unless it moves faster than its speed limit: a tolerance below
    // zero stands for a hand that never lets the arm rest
    r.ui.controller->holdTolerance = -1.0;
    r.ui.controller->holdTimeoutMs = 600;
    QVERIFY(r.connect());
    const int poses = r.w->document()->poseCount();
    r.ui.action->trigger();
    QVERIFY(waitFor([&] { return r.ui.controller->state() == State::recording; }, 5000));
    const int pitch = r.doc("LShoulderPitch");
    for (int k = 0; k < 10; ++k) {
      r.w->link()->simHand({{pitch, k % 2 ? -1.0 : 1.0}});
      QTest::qWait(40);
    }
    r.ui.action->trigger();
    QVERIFY(waitFor([&] { return r.ui.controller->state() == State::idle; }, 8000));
    const QString said = r.w->messages()->text();
    QVERIFY2(said.contains(QStringLiteral("Waiting for L")) && said.contains(QStringLiteral("before it is made stiff again")),
             qPrintable(said));
    QVERIFY2(said.contains(QStringLiteral("stays limp")), qPrintable(said));
    QVERIFY(r.w->document()->poseCount() > poses);
    // a joint made stiff again would ramp up over 0.5 s: only a window shows none is
    QVERIFY(loopTimePasses(r.watcher, 0.7));
    QCOMPARE(r.armStiffness(), 0.0);
  }

  // the connection broken while recording: kme-server holds, the arm stays limp (no jump), the
  // samples so far become poses and Messages say what to do
  void aBrokenConnectionKeepsTheSamplesAndLeavesTheArmLimp() {
    Rig r;
    NEED_RIG(r);
    r.ui.controller->countdownSeconds = 0;
    QVERIFY(r.connect());
    const int poses = r.w->document()->poseCount();
    r.ui.action->trigger();
    QVERIFY(waitFor([&] { return r.ui.controller->state() == State::recording; }, 5000));
    QVERIFY(waitFor([&] { return r.ui.controller->samples().times.size() > 20; }, 3000));
    r.w->link()->disconnectFrom();
    QVERIFY(waitFor([&] { return r.ui.controller->state() == State::idle; }, 5000));
    QVERIFY(r.ui.controller->hasRecording());
    QVERIFY(r.w->document()->poseCount() > poses);
    QVERIFY2(r.w->messages()->text().contains(QStringLiteral("The connection broke while recording LArm")),
             qPrintable(r.w->messages()->text()));
    // the server has seen the editor go: nobody controls the robot
    QVERIFY(waitFor([&] { auto holder = r.watcher.control(); return holder && *holder == "none"; }, 5000));
    // its hold making the arm stiff would ramp up over 0.5 s: only a window shows it does not
    QVERIFY(loopTimePasses(r.watcher, 0.7));
    QCOMPARE(r.armStiffness(), 0.0);
    QVERIFY(!r.ui.action->isEnabled());
  }

  // closing the window while recording: the arm is made stiff where it is held, then it closes
  void closingWhileRecordingGivesTheStiffnessBackFirst() {
    Rig r;
    NEED_RIG(r);
    r.ui.controller->countdownSeconds = 0;
    QVERIFY(r.connect());
    r.w->show();
    QVERIFY(QTest::qWaitForWindowExposed(r.w.get()));
    const auto before = r.stiffness();
    r.ui.action->trigger();
    QVERIFY(waitFor([&] { return r.ui.controller->state() == State::recording; }, 5000));
    QVERIFY(waitFor([&] { return r.armStiffness() == 0.0; }, 3000));
    QVERIFY(waitFor([&] { return r.ui.controller->samples().times.size() > 10; }, 3000));  // samples to insert
    QVERIFY(!r.w->close());
    QVERIFY(r.w->isVisible());
    QVERIFY(waitFor([&] { return !r.w->isVisible(); }, 15000));
    QCOMPARE(r.ui.controller->state(), State::idle);
    QVERIFY(r.ui.controller->hasRecording());  // its poses were inserted: the close asked to save them
    QVERIFY(waitFor([&] { return r.stiffness() == before; }, 5000));
  }
};

}  // namespace kme::editor::test

int main(int argc, char** argv) {
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
  QStandardPaths::setTestModeEnabled(true);
  QApplication app(argc, argv);
  QApplication::setApplicationName(QStringLiteral("kme-editor-record-test"));
  QApplication::setOrganizationName(QStringLiteral("kme-test"));
  QApplication::setStyle(QStyleFactory::create(QStringLiteral("Fusion")));
  kme::editor::test::RecordTest t;
  return QTest::qExec(&t, argc, argv);
}

#include "record_test.moc"
