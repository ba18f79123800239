// Online: the editor against a real kme-server (kme::testing::ServerProcess), observed through a
// second kme::client::Connection.
#include <chrono>
#include <cmath>
#include <memory>

#include <QAction>
#include <QCheckBox>
#include <QDoubleSpinBox>
#include <QElapsedTimer>
#include <QLabel>
#include <QFileInfo>
#include <QProcess>
#include <QPushButton>
#include <QRadioButton>
#include <QSettings>
#include <QSignalSpy>
#include <QSlider>
#include <QTableView>
#include <QTableWidget>
#include <QTcpServer>
#include <QTemporaryDir>
#include <QTest>
#include <QToolButton>
#include <QUndoStack>

#include "document.hpp"
#include "file_actions.hpp"
#include "kme/client/client.hpp"
#include "kme/testing/dds.hpp"
#include "kme/testing/fixtures.hpp"
#include "kme/testing/server_process.hpp"
#include <QLabel>
#include <QPlainTextEdit>
#include <QSpinBox>

#include "fleet/fleet_dialog.hpp"
#include "main_window.hpp"
#include "panels/connection_panel.hpp"
#include <QStatusBar>

#include "panels/message_panel.hpp"
#include "panels/playback_panel.hpp"
#include "panels/sensor_panel.hpp"
#include "panels/sync_bar.hpp"
#include "panels/sequence_panel.hpp"
#include "panels/slider_panel.hpp"
#include "panels/stiffness_panel.hpp"
#include "pose_table_model.hpp"
#include "robot_controller.hpp"
#include "robot_link.hpp"
#include "robot_sync.hpp"
#include "test_util.hpp"

namespace kme::editor::test {

namespace {
using namespace std::chrono_literals;
using kme::testing::ServerProcess;

const std::vector<std::string> idealArgs = {"--robot", "nao-rc", "--backend", "ideal"};

bool serverBuilt() { return QFileInfo::exists(QStringLiteral(KME_SERVER_BINARY)); }

std::unique_ptr<MainWindow> editor() {
  auto w = std::make_unique<MainWindow>();
  w->files()->askSave = [](const QString&) { return FileActions::Answer::discard; };
  w->files()->askResampleStep = [](double suggested) { return std::optional<double>(suggested); };
  w->files()->showExportReport = [](const QString&, const QStringList&) {};  // (tests read Messages)
  return w;
}

bool connectEditor(MainWindow& w, int port) {
  w.connectTo(QStringLiteral("127.0.0.1"), port);
  if (!waitFor([&] { return w.link()->isConnected(); }, 10000)) return false;
  if (!w.link()->anyStiff() || w.link()->stiffness().empty()) w.stiffness()->onButton()->click();
  return waitFor([&] { return w.link()->anyStiff(); }, 3000);
}

QAction* action(MainWindow& w, const char* name) {
  return w.findChild<QAction*>(QStringLiteral("action") + QLatin1String(name));
}

void selectRow(MainWindow& w, int row) {
  auto* view = w.sequence()->table();
  view->selectionModel()->setCurrentIndex(view->model()->index(row, 0),
                                          QItemSelectionModel::ClearAndSelect | QItemSelectionModel::Rows);
}

double maxDiff(const std::vector<double>& a, const kme::PoseValues& b) {
  if (a.size() != b.size()) return 1e9;
  double d = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (b[i]) d = std::max(d, std::abs(a[i] - *b[i]));
  return d;
}

struct Observer {
  kme::client::Connection c;
  bool ok = false;
  explicit Observer(int port) { ok = c.connect("127.0.0.1", port, 3s) && c.hello("editor_test observer"); }
  std::vector<double> target() {
    auto t = c.get_target();
    return t ? *t : std::vector<double>();
  }
  std::vector<double> pose() {
    auto t = c.get_pose();
    return t ? *t : std::vector<double>();
  }
  // the server runs nothing (no motion, no goto, no stop still braking the joints: status moving=0)
  // and the measured pose has caught up with the commanded one (the ideal backend's, a cycle later)
  bool atRest() {
    auto s = c.status();
    if (!s || s->moving) return false;
    const auto measured = pose(), commanded = target();
    return !measured.empty() && maxDiff(measured, kme::Pose::full(commanded)) < 1e-9;
  }
  // every joint's applied stiffness is `value` (the server's 0.5-s ramp is over)
  bool stiffnessIs(double value) {
    auto s = c.get_stiffness();
    if (!s || s->empty()) return false;
    for (double v : *s)
      if (v != value) return false;
    return true;
  }
};

// rest pose with these joints changed (clamped to their limits)
std::vector<double> poseWith(const kme::RobotDescription& robot, const std::vector<std::pair<const char*, double>>& changes) {
  auto v = robot.rest_pose();
  for (const auto& [name, value] : changes) {
    const int j = robot.index_of(name);
    if (j >= 0) v[j] = robot.joints[j].clamp(value);
  }
  return v;
}

// a squat-like pose B after a pose A: arms, legs and head all differ
std::pair<std::vector<double>, std::vector<double>> poseAandB(const kme::RobotDescription& robot) {
  auto a = poseWith(robot, {{"LShoulderPitch", 1.4}, {"RShoulderPitch", 1.4}, {"HeadPitch", 0.1}});
  auto b = poseWith(robot, {{"LShoulderPitch", -1.0}, {"RShoulderPitch", 0.5}, {"LElbowRoll", -1.2}, {"RElbowRoll", 1.2},
                            {"LKneePitch", 1.2}, {"RKneePitch", 1.2}, {"LAnklePitch", -0.6}, {"RAnklePitch", -0.6},
                            {"HeadPitch", -0.3}, {"HeadYaw", 0.4}});
  return {a, b};
}

// a drag of one slider: pressed, moved through values, released
void drag(QSlider* slider, const std::vector<int>& values) {
  slider->setSliderDown(true);
  for (int v : values) {
    slider->setValue(v);
    QTest::qWait(15);
  }
  slider->setSliderDown(false);
}

#define NEED_SERVER(s)                                                                      \
  if (!serverBuilt()) QSKIP("kme-server is not built");                                      \
  QVERIFY2((s).ok(), ("kme-server did not start: " + (s).first_line()).c_str())

// a real server (ideal backend), an editor connected to it with stiffness on, an observer client
struct Rig {
  ServerProcess server{idealArgs};
  std::unique_ptr<MainWindow> w = editor();
  std::unique_ptr<Observer> obs;
  bool connect() {
    if (!connectEditor(*w, server.port())) return false;
    obs = std::make_unique<Observer>(server.port());
    return obs->ok;
  }
};
#define START_RIG(r) \
  Rig r;             \
  NEED_SERVER(r.server); \
  QVERIFY(r.connect())
}  // namespace

class OnlineTest : public QObject {
  Q_OBJECT
 private slots:
  void init() {
    clearRecoveryDir();
    QSettings().remove(QStringLiteral("poseTable"));
  }

  void sliderChangesReachTheServerCoalesced() {
    START_RIG(rig);
    auto& w = rig.w;
    auto& obs = *rig.obs;
    w->sliders()->spinBox(0)->setValue(0.5);  // HeadYaw
    QVERIFY(waitFor([&] { auto t = obs.target(); return !t.empty() && std::abs(t[0] - 0.5) < 1e-6; }, 3000));

    // a fast drag: 150 changes, 2 ms apart; the link sends the newest at most every 20 ms
    const quint64 before = w->link()->targetsSent();
    auto* slider = w->sliders()->slider(0);
    QElapsedTimer clock;
    clock.start();
    slider->setSliderDown(true);
    for (int i = 0; i < 150; ++i) {
      slider->setValue(-i * 5);
      QTest::qWait(2);
    }
    slider->setSliderDown(false);
    const double last = -149 * 5 / SliderPanel::sliderScale;
    QVERIFY(waitFor([&] { auto t = obs.target(); return !t.empty() && std::abs(t[0] - last) < 1e-6; }, 3000));
    const quint64 sent = w->link()->targetsSent() - before;
    const quint64 allowed = static_cast<quint64>(clock.elapsed() / w->link()->targetInterval()) + 3;
    QVERIFY2(sent >= 2 && sent <= allowed, qPrintable(QStringLiteral("sent %1 targets, allowed %2").arg(sent).arg(allowed)));
    QVERIFY(sent < 150);
    QCOMPARE(w->document()->undoStack()->count(), 2);  // the spin box edit, and the drag as one step
  }

  void captureStoreInsertUpdateSendAndExport() {
    START_RIG(rig);
    auto& w = rig.w;
    auto& obs = *rig.obs;
    // someone moves the robot (the observer, as a person holding it would)
    auto robot = w->document()->robot();
    kme::PoseValues moved = kme::Pose::full(robot.rest_pose());
    moved[0] = 0.3;
    moved[robot.index_of("LShoulderPitch")] = 0.8;
    QVERIFY(obs.c.take_control());
    QVERIFY(obs.c.go_to(moved, 0.3));
    QVERIFY(waitFor([&] { return maxDiff(obs.pose(), moved) < 1e-3; }, 5000));
    QVERIFY(obs.c.release_control());

    action(*w, "Capture")->trigger();
    QVERIFY(waitFor([&] { return w->document()->poseCount() == 1; }, 3000));
    // the sliders follow the robot again, which stands where it was captured (ideal: measured = commanded)
    QVERIFY(waitFor([&] { return maxDiff(w->document()->pose(), w->document()->motion().poses[0].values) < 1e-9; }, 2000));
    QVERIFY(maxDiff(w->document()->pose(), moved) < 1e-3);
    w->sliders()->spinBox(0)->setValue(-0.4);
    action(*w, "Store")->trigger();
    selectRow(*w, 0);
    QCOMPARE(w->document()->jointValue(0), w->document()->motion().poses[0].values[0].value());
    w->sliders()->spinBox(1)->setValue(0.2);
    action(*w, "Insert")->trigger();
    QCOMPARE(w->document()->poseCount(), 3);
    QCOMPARE(w->document()->motion().poses[1].values[1].value(), 0.2);
    w->sliders()->spinBox(1)->setValue(-0.25);
    action(*w, "Update")->trigger();
    QCOMPARE(w->document()->motion().poses[1].values[1].value(), -0.25);

    // "send selected pose to robot"
    w->sequence()->sendSelectedBox()->setChecked(true);
    selectRow(*w, 2);
    const auto want = w->document()->motion().poses[2].values;
    QVERIFY(waitFor([&] { return maxDiff(obs.target(), want) < 1e-6; }, 5000));

    QTemporaryDir dir;
    const QString out = dir.filePath(QStringLiteral("captured.kme"));
    QVERIFY(w->files()->exportFile(FileActions::ExportKind::originalKme, out));
    auto w2 = editor();
    QVERIFY(w2->files()->openPath(out));
    QVERIFY(maxDifference(w2->document()->motion(), w->document()->motion()) < 1e-6);
  }

  void playContinuousStepAndStop() {
    START_RIG(rig);
    auto& w = rig.w;
    auto& obs = *rig.obs;
    QVERIFY(w->files()->openPath(dataFile(QStringLiteral("motions/wave.kmotion"))));
    const int last = w->document()->poseCount() - 1;

    // continuous, from the first pose, at time scale 0.5: the table cursor follows
    w->playback()->timeScaleBox()->setValue(0.5);
    selectRow(*w, 0);
    QSignalSpy cursor(w->controller(), &RobotController::cursorChanged);
    action(*w, "Play")->trigger();
    QCOMPARE(w->controller()->playing(), RobotController::Playing::motion);
    QVERIFY(waitFor([&] { return w->controller()->playing() == RobotController::Playing::idle; }, 20000));
    QList<int> rows;
    for (const auto& args : cursor) rows << args.at(0).toInt();
    QVERIFY2(rows.size() >= 4, qPrintable(QStringLiteral("cursor rows: %1").arg(rows.size())));
    for (int i = 1; i < rows.size(); ++i) QVERIFY(rows[i] >= rows[i - 1]);
    QCOMPARE(rows.last(), last);
    QCOMPARE(w->sequence()->model()->cursorRow(), last);
    QVERIFY(maxDiff(obs.target(), w->document()->motion().poses[last].values) < 1e-6);

    // step: one transition per click, the selection and the cursor move on
    selectRow(*w, 1);
    action(*w, "Step")->trigger();
    QCOMPARE(w->document()->currentRow(), 2);
    QCOMPARE(w->controller()->cursor(), 2);
    QVERIFY(waitFor([&] { return w->controller()->playing() == RobotController::Playing::idle; }, 5000));
    QVERIFY(waitFor([&] { return maxDiff(obs.pose(), w->document()->motion().poses[2].values) < 1e-3; }, 1000));
    action(*w, "Step")->trigger();
    QCOMPARE(w->document()->currentRow(), 3);
    QVERIFY(waitFor([&] { return w->controller()->playing() == RobotController::Playing::idle; }, 5000));
    QVERIFY(waitFor([&] { return maxDiff(obs.pose(), w->document()->motion().poses[3].values) < 1e-3; }, 1000));

    // stop at any time: the robot holds where it is
    w->playback()->timeScaleBox()->setValue(2.0);
    selectRow(*w, 0);
    action(*w, "Play")->trigger();
    // on the way: the robot has left row 3, where the steps took it
    const auto stepped = w->document()->motion().poses[3].values;
    QVERIFY(waitFor([&] { auto t = obs.target(); return !t.empty() && maxDiff(t, stepped) > 0.05; }, 10000));
    action(*w, "Stop")->trigger();
    QCOMPARE(w->controller()->playing(), RobotController::Playing::idle);
    // said, in the status bar (not "Playing from pose …" any more) and in Messages
    QVERIFY2(w->statusBar()->currentMessage().startsWith(QStringLiteral("Stopped: the robot holds where it was")),
             qPrintable(w->statusBar()->currentMessage()));
    QVERIFY(w->messages()->text().contains(QStringLiteral("Stopped: the robot holds where it was")));
    // the stop has braked the joints to rest
    QVERIFY(waitFor([&] { return obs.atRest(); }, 5000));
    const auto held = obs.pose();
    // holding is the pose not changing: only a window shows it
    QVERIFY(loopTimePasses(obs.c, 0.5));
    QVERIFY(maxDiff(obs.pose(), kme::Pose::full(held)) < 1e-6);
    QVERIFY(maxDiff(held, w->document()->motion().poses[last].values) > 1e-3);  // stopped on the way
  }

  // issue 7: play a motion that ends in pose B, then drag one joint: every other commanded joint
  // stays at B's value (the old editor sent the whole slider pose, which still showed pose A)
  void afterPlaybackADragMovesOnlyThatJoint() {
    START_RIG(rig);
    auto& w = rig.w;
    auto& obs = *rig.obs;
    auto* doc = w->document();
    const auto [a, b] = poseAandB(doc->robot());
    doc->setNewPoseTime(0.4);
    doc->storeValues(a, QStringLiteral("A"));
    doc->storeValues(b, QStringLiteral("B"));
    selectRow(*w, 0);
    action(*w, "Play")->trigger();
    QVERIFY(waitFor([&] { return w->controller()->playing() == RobotController::Playing::idle; }, 10000));
    QVERIFY(waitFor([&] { return maxDiff(obs.target(), kme::Pose::full(b)) < 1e-9; }, 3000));
    // the sliders show where the playback ended before the drag
    QVERIFY2(waitFor([&] { return maxDiff(doc->pose(), kme::Pose::full(b)) < 1e-9; }, 5000),
             qPrintable(QStringLiteral("sliders differ from B by %1").arg(maxDiff(doc->pose(), kme::Pose::full(b)))));

    const int yaw = doc->robot().index_of("HeadYaw");
    drag(w->sliders()->slider(yaw), {350, 250, 100, -100, -300});
    QVERIFY(waitFor([&] { auto t = obs.target(); return !t.empty() && std::abs(t[yaw] + 0.3) < 1e-9; }, 3000));
    // another joint sent after the drag's last value would come later: only a window shows none does
    QVERIFY(loopTimePasses(obs.c, 0.2));
    auto expected = b;
    expected[yaw] = -0.3;
    const auto t = obs.target();
    for (std::size_t j = 0; j < b.size(); ++j)
      QVERIFY2(std::abs(t[j] - expected[j]) < 1e-9,
               qPrintable(QStringLiteral("%1 is commanded to %2, B has %3").arg(QString::fromStdString(doc->robot().joints[j].name)).arg(t[j]).arg(expected[j])));
    // the sliders show where the playback ended, and the dragged joint
    QVERIFY2(waitFor([&] { return maxDiff(doc->pose(), kme::Pose::full(expected)) < 1e-9; }, 2000),
             qPrintable(QStringLiteral("sliders differ from B by %1").arg(maxDiff(doc->pose(), kme::Pose::full(expected)))));
    QCOMPARE(w->sliders()->isMarkedDifferent(yaw), false);  // the robot got there: nothing differs
  }

  // issue 7: selecting a row shows it in the sliders and never moves the robot; a slider moved then
  // sends only its joint; "Send to robot" moves it as a timed transition
  void selectingARowDoesNotMoveTheRobot() {
    START_RIG(rig);
    auto& w = rig.w;
    auto& obs = *rig.obs;
    auto* doc = w->document();
    const auto [a, b] = poseAandB(doc->robot());
    doc->storeValues(a, QStringLiteral("A"));
    doc->storeValues(b, QStringLiteral("B"));
    const auto start = obs.target();
    QVERIFY(maxDiff(start, kme::Pose::full(b)) > 0.5);

    selectRow(*w, 1);
    QCOMPARE(doc->jointValue(0), b[0]);  // the sliders show the row
    // a send of the row would reach the robot a moment later: only a window shows none does
    QVERIFY(loopTimePasses(obs.c, 0.5));
    QVERIFY(maxDiff(obs.target(), kme::Pose::full(start)) < 1e-12);
    QVERIFY(w->controller()->sync()->differingCount() >= 8);
    const int pitch = doc->robot().index_of("LShoulderPitch");
    QVERIFY(w->sliders()->isMarkedDifferent(pitch));
    QVERIFY(waitFor([&] { return w->syncBar()->stateLabel()->text().contains(QStringLiteral("differ")); }, 1000));

    // one field edited: that joint alone
    const int roll = doc->robot().index_of("LShoulderRoll");
    w->sliders()->spinBox(roll)->setValue(0.6);
    QVERIFY(waitFor([&] { auto t = obs.target(); return !t.empty() && std::abs(t[roll] - 0.6) < 1e-9; }, 3000));
    auto expected = start;
    expected[roll] = 0.6;
    QVERIFY(maxDiff(obs.target(), kme::Pose::full(expected)) < 1e-9);
    QCOMPARE(doc->jointValue(pitch), b[pitch]);  // the loaded row stays in the sliders

    // asked for: the slider pose as a transition of at least a second, never a jump
    QElapsedTimer clock;
    clock.start();
    action(*w, "SendSliders")->trigger();
    auto want = b;
    want[roll] = 0.6;
    // the first commanded pose on the way (it has left where it was): far from the slider pose
    std::vector<double> first;
    QVERIFY(waitFor([&] {
      first = obs.target();
      return !first.empty() && maxDiff(first, kme::Pose::full(expected)) > 1e-9;
    }, 5000));
    QVERIFY2(maxDiff(first, kme::Pose::full(want)) > 0.3, "the robot jumped to the slider pose");
    const bool reached = waitFor([&] { return maxDiff(obs.target(), kme::Pose::full(want)) < 1e-9; }, 5000);
    const auto got = obs.target();
    for (std::size_t j = 0; j < want.size() && !reached; ++j)
      qWarning("%s: commanded %g, slider pose %g", doc->robot().joints[j].name.c_str(), got[j], want[j]);
    QVERIFY2(reached, qPrintable(w->messages()->text()));
    QVERIFY2(clock.elapsed() >= 900, qPrintable(QStringLiteral("reached in %1 ms").arg(clock.elapsed())));
    QVERIFY(waitFor([&] { return w->controller()->sync()->differingCount() == 0; }, 1000));
    QVERIFY(w->syncBar()->stateLabel()->text().contains(QStringLiteral("show the robot")));
  }

  // issue 7: the sliders follow the robot after a stop, and while another client moves it
  void slidersFollowTheRobot() {
    START_RIG(rig);
    auto& w = rig.w;
    auto& obs = *rig.obs;
    QVERIFY(w->files()->openPath(dataFile(QStringLiteral("motions/wave.kmotion"))));
    auto* doc = w->document();
    selectRow(*w, 0);
    // the sliders' moves while the playback is at "ready" (the rest pose, 1 s) or on its way to "raise
    // right arm", counted in the order the robot's events come (however late the test sees them)
    int moved = 0;
    QObject counting;
    QObject::connect(doc, &Document::poseChanged, &counting, [&] {
      if (w->controller()->cursor() <= 1) ++moved;
    });
    action(*w, "Play")->trigger();
    QVERIFY(waitFor([&] { return moved >= 5 || w->controller()->cursor() > 1; }, 10000));
    QVERIFY2(moved >= 5, qPrintable(QStringLiteral("the sliders moved %1 times on the way to pose 2").arg(moved)));
    action(*w, "Stop")->trigger();
    // the stop has braked the joints to rest
    QVERIFY(waitFor([&] { return obs.atRest(); }, 5000));
    const auto held = obs.target();
    QVERIFY(maxDiff(held, doc->motion().poses[1].values) > 0.1);  // stopped on the way
    QVERIFY(waitFor([&] { return maxDiff(doc->pose(), kme::Pose::full(held)) < 1e-9; }, 2000));

    // another client moves the robot: the sliders follow (the editor observes)
    auto other = poseWith(doc->robot(), {{"RShoulderRoll", -0.9}, {"HeadYaw", -0.7}});
    QVERIFY(obs.c.take_control());
    QVERIFY(obs.c.go_to(kme::Pose::full(other), 0.3));
    QVERIFY(waitFor([&] { return maxDiff(doc->pose(), kme::Pose::full(other)) < 1e-9; }, 3000));
    QVERIFY(obs.c.release_control());
  }

  // issue 7: switching stiffness on holds the robot where it is; it never takes the slider pose
  void stiffnessOnMovesNothing() {
    START_RIG(rig);
    auto& w = rig.w;
    auto& obs = *rig.obs;
    auto* doc = w->document();
    w->stiffness()->offButton()->click();
    QVERIFY(waitFor([&] { return !w->link()->anyStiff(); }, 3000));
    QVERIFY(waitFor([&] { return obs.stiffnessIs(0.0); }, 5000));  // the server's ramp down is over
    const auto before = obs.target();
    const int yaw = doc->robot().index_of("HeadYaw");
    w->sliders()->spinBox(yaw)->setValue(before[yaw] + 0.8);  // limp: not sent, the slider differs
    QVERIFY(waitFor([&] { return w->sliders()->isMarkedDifferent(yaw); }, 1000));
    w->stiffness()->onButton()->click();
    QVERIFY(waitFor([&] { return w->link()->anyStiff(); }, 3000));
    QVERIFY(waitFor([&] { return obs.stiffnessIs(1.0); }, 5000));  // the server's ramp up is over
    // a move the switch caused could begin later still: only a window shows none does
    QVERIFY(loopTimePasses(obs.c, 1.0));
    QVERIFY2(maxDiff(obs.target(), kme::Pose::full(before)) < 1e-6, "switching stiffness on moved the robot");
    QCOMPARE(doc->jointValue(yaw), before[yaw] + 0.8);  // the edit is kept, still marked
    QVERIFY(w->sliders()->isMarkedDifferent(yaw));
  }

  // a limp chain says so over its sliders (the Stiffness panel is a tab behind them)
  void aLimpChainSaysSoOverItsSliders() {
    START_RIG(rig);
    auto& w = rig.w;
    const auto& robot = w->document()->robot();
    int arm = -1;
    for (std::size_t c = 0; c < robot.chains.size(); ++c)
      if (robot.chains[c].name == "RArm") arm = static_cast<int>(c);
    QVERIFY(arm >= 0);
    auto* fold = w->sliders()->chainBox(arm)->findChild<QToolButton*>();
    QVERIFY(fold);
    if (!w->link()->anyStiff()) w->stiffness()->onButton()->click();
    QVERIFY(waitFor([&] { return !fold->text().contains(QStringLiteral("limp")); }, 3000));
    w->stiffness()->chainBox(arm)->click();  // RArm off
    QVERIFY2(waitFor([&] { return fold->text().endsWith(QStringLiteral("·  limp")); }, 3000), qPrintable(fold->text()));
    w->stiffness()->chainBox(arm)->click();
    QVERIFY(waitFor([&] { return !fold->text().contains(QStringLiteral("limp")); }, 3000));
  }

  void robotButtonStoresThePose() {
    START_RIG(rig);
    auto& w = rig.w;
    auto& obs = *rig.obs;
    QVERIFY(obs.c.button("chest"));
    QVERIFY(waitFor([&] { return w->document()->poseCount() == 1; }, 3000));
    QVERIFY(w->messages()->text().contains(QStringLiteral("button")));
  }

  void refusedValueIsShown() {
    START_RIG(rig);
    auto& w = rig.w;
    auto& obs = *rig.obs;
    QVERIFY(obs.c.take_control());
    w->sliders()->spinBox(0)->setValue(0.1);
    QVERIFY(waitFor([&] { return w->messages()->text().contains(QStringLiteral("another client controls")); }, 3000));
  }

  // issue 7: the panel showed "held by <id>" forever after the holder let go
  void controlPanelFollowsWhoHoldsControl() {
    START_RIG(rig);
    auto& w = rig.w;
    auto& obs = *rig.obs;
    const QString id = QString::fromStdString(obs.c.info().client_id);
    auto* button = w->connection()->controlButton();
    QVERIFY(obs.c.take_control());
    QVERIFY(waitFor([&] { return button->text().contains(QStringLiteral("held by ") + id); }, 3000));
    QVERIFY(obs.c.release_control());
    QVERIFY2(waitFor([&] { return button->text() == QStringLiteral("Take control"); }, 3000), qPrintable(button->text()));
    QVERIFY(obs.c.take_control());
    QVERIFY(waitFor([&] { return button->text().contains(QStringLiteral("held by ") + id); }, 3000));
    obs.c.disconnect();  // the holder leaves
    QVERIFY2(waitFor([&] { return button->text() == QStringLiteral("Take control"); }, 3000), qPrintable(button->text()));
  }

  // issue 7: a server driving an original KME config (robot "naoRC", no bundled robot of that
  // name) is matched by the joint names of its hello: no complaint, and a .kme file plays on it
  void aServerWhoseRobotIsAnOriginalConfigIsMatchedByJointNames() {
    ServerProcess server({"--robot", kme::testing::legacy_fixture("naoRC.xml"), "--backend", "ideal"});
    NEED_SERVER(server);
    auto w = editor();
    QVERIFY(connectEditor(*w, server.port()));
    QCOMPARE(w->link()->serverRobot(), QStringLiteral("naoRC"));
    QVERIFY2(!w->messages()->text().contains(QStringLiteral("drives robot")), qPrintable(w->messages()->text()));
    QVERIFY(w->files()->openPath(legacyFile(QStringLiteral("editor-3-decimals.kme"))));
    QCOMPARE(QString::fromStdString(w->document()->robot().name), QStringLiteral("nao-rc"));
    Observer obs(server.port());
    QVERIFY(obs.ok);
    w->playback()->timeScaleBox()->setValue(0.25);
    selectRow(*w, 0);
    action(*w, "Play")->trigger();
    QVERIFY(waitFor([&] { return w->controller()->playing() == RobotController::Playing::idle; }, 20000));
    const int last = w->document()->poseCount() - 1;
    QVERIFY(maxDiff(obs.target(), w->document()->motion().poses[last].values) < 1e-6);
  }

  void sensorsUpdateWithTheSimulator() {
    ServerProcess server({"--robot", "nao-rc", "--backend", "sim"});
    NEED_SERVER(server);
    auto w = editor();
    w->connectTo(QStringLiteral("127.0.0.1"), server.port());
    QVERIFY(waitFor([&] { return w->link()->isConnected(); }, 10000));
    QVERIFY(waitFor([&] { return w->sensors()->updates() >= 3 && w->sensors()->table()->rowCount() > 5; }, 5000));
    QVERIFY(!w->sensors()->table()->findItems(QStringLiteral("accel.z"), Qt::MatchExactly).isEmpty());
  }

  void reconnectsAfterTheServerRestarts() {
    if (!serverBuilt()) QSKIP("kme-server is not built");
    QTcpServer probe;
    QVERIFY(probe.listen(QHostAddress::LocalHost, 0));
    const int port = probe.serverPort();
    probe.close();
    auto start = [&](QProcess& p) {
      p.start(QStringLiteral(KME_SERVER_BINARY), {QStringLiteral("--robot"), QStringLiteral("nao-rc"), QStringLiteral("--backend"),
                                                  QStringLiteral("ideal"), QStringLiteral("--port"), QString::number(port),
                                                  QStringLiteral("--port-tries"), QStringLiteral("1")});
      return p.waitForStarted() && waitFor([&] { return p.canReadLine() || p.state() != QProcess::Running; }, 10000) &&
             p.readLine().startsWith("listening on");
    };
    QProcess first;
    QVERIFY(start(first));
    auto w = editor();
    QVERIFY(connectEditor(*w, port));
    first.terminate();
    QVERIFY(first.waitForFinished(5000));
    QVERIFY(waitFor([&] { return w->link()->state() == LinkState::reconnecting; }, 5000));
    QVERIFY(w->messages()->text().contains(QStringLiteral("is gone")));
    QProcess second;
    QVERIFY(start(second));
    QVERIFY(waitFor([&] { return w->link()->isConnected(); }, 10000));
    if (!w->link()->anyStiff()) w->stiffness()->onButton()->click();
    QVERIFY(waitFor([&] { return w->link()->anyStiff(); }, 3000));
    Observer obs(port);
    QVERIFY(obs.ok);
    w->sliders()->spinBox(0)->setValue(-0.6);
    QVERIFY(waitFor([&] { auto t = obs.target(); return !t.empty() && std::abs(t[0] + 0.6) < 1e-6; }, 3000));
    second.terminate();
    second.waitForFinished(5000);
  }

  // fault suite (issue 12): the server is killed (SIGKILL) with the editor connected after its
  // sliders moved the robot, and a new one starts; the editor reconnects and commands nothing:
  // the new robot stays exactly where it started
  void serverKilledTheEditorReconnectsWithoutMovingTheRobot() {
    if (!serverBuilt()) QSKIP("kme-server is not built");
    QTcpServer probe;
    QVERIFY(probe.listen(QHostAddress::LocalHost, 0));
    const int port = probe.serverPort();
    probe.close();
    auto start = [&](QProcess& p) {
      p.start(QStringLiteral(KME_SERVER_BINARY), {QStringLiteral("--robot"), QStringLiteral("nao-rc"), QStringLiteral("--backend"),
                                                  QStringLiteral("ideal"), QStringLiteral("--port"), QString::number(port),
                                                  QStringLiteral("--port-tries"), QStringLiteral("1")});
      return p.waitForStarted() && waitFor([&] { return p.canReadLine() || p.state() != QProcess::Running; }, 10000) &&
             p.readLine().startsWith("listening on");
    };
    QProcess first;
    QVERIFY(start(first));
    auto w = editor();
    QVERIFY(connectEditor(*w, port));
    if (!w->link()->anyStiff()) w->stiffness()->onButton()->click();
    QVERIFY(waitFor([&] { return w->link()->anyStiff(); }, 3000));
    {
      Observer obs(port);
      QVERIFY(obs.ok);
      w->sliders()->spinBox(0)->setValue(-0.6);
      QVERIFY(waitFor([&] { auto t = obs.target(); return !t.empty() && std::abs(t[0] + 0.6) < 1e-6; }, 3000));
    }
    first.kill();  // SIGKILL: no goodbye
    QVERIFY(first.waitForFinished(5000));
    QVERIFY(waitFor([&] { return w->link()->state() == LinkState::reconnecting; }, 5000));
    QProcess second;
    QVERIFY(start(second));
    Observer obs(port);
    QVERIFY(obs.ok);
    const auto started = obs.target();
    QVERIFY(!started.empty());
    QVERIFY(waitFor([&] { return w->link()->isConnected(); }, 10000));
    // the first events are in: the sliders follow the new robot's commanded pose
    QVERIFY(waitFor([&] { return maxDiff(w->document()->pose(), kme::Pose::full(started)) < 1e-9; }, 5000));
    // a command the reconnection caused could come later still: only a window shows none does
    QVERIFY(loopTimePasses(obs.c, 1.5));
    QCOMPARE(obs.target(), started);
    QCOMPARE(obs.c.control().value(), std::string("none"));  // it did not even take control
    second.terminate();
    second.waitForFinished(5000);
  }

  // Robot > Play on Several Robots…: the open motion starts on the connected server and another at
  // one agreed moment (kme::client::FleetPlayer); the dialog and Messages say each start and the skew
  void playOnSeveralRobotsStartsThemTogether() {
    START_RIG(rig);
    ServerProcess second{idealArgs};
    NEED_SERVER(second);
    auto& w = rig.w;
    QVERIFY(w->files()->openPath(dataFile(QStringLiteral("motions/wave.kmotion"))));
    auto* action = w->findChild<QAction*>(QStringLiteral("actionPlayFleet"));
    QVERIFY(action);
    action->trigger();
    auto* dialog = w->findChild<FleetDialog*>(QStringLiteral("fleetDialog"));
    QVERIFY(dialog);
    // the connected server is there already; one more
    QVERIFY(dialog->addresses()->toPlainText().contains(QString::number(rig.server.port())));
    dialog->addresses()->appendPlainText(QStringLiteral("127.0.0.1:%1").arg(second.port()));
    bool completed = false;
    QString report;
    QObject::connect(dialog, &FleetDialog::finished, [&](bool ok, const QString& text) {
      completed = ok;
      report = text;
    });
    QTest::mouseClick(dialog->playButton(), Qt::LeftButton);
    QVERIFY(waitFor([&] { return !report.isEmpty(); }, 30000));
    QVERIFY2(completed, qPrintable(report));
    QVERIFY2(report.contains(QStringLiteral("completed on 2 servers")), qPrintable(report));
    QVERIFY2(report.contains(QStringLiteral("start skew")), qPrintable(report));
    // both robots ended where the motion does
    Observer other(second.port());
    QVERIFY(other.ok);
    const auto a = rig.obs->target(), b = other.target();
    QCOMPARE(a.size(), b.size());
    for (std::size_t j = 0; j < a.size(); ++j) QVERIFY(std::abs(a[j] - b[j]) < 1e-6);
    // tools/fleet-screenshot.sh: the dialog as it is now
    if (const char* shot = std::getenv("KME_FLEET_SCREENSHOT")) QVERIFY(dialog->grab().save(QString::fromLocal8Bit(shot)));
    // servers found by their DDS announcement (an editor built with DDS has the row)
    if (QSpinBox* domain = dialog->domain()) {
      kme::testing::dds_on_loopback_only();
      const int d = kme::testing::private_dds_domain();
      ServerProcess announced{{"--robot", "nao-rc", "--backend", "ideal", "--dds", "--domain", std::to_string(d)}};
      NEED_SERVER(announced);
      domain->setValue(d);
      QTest::mouseClick(dialog->findButton(), Qt::LeftButton);
      QVERIFY2(dialog->addresses()->toPlainText().contains(QStringLiteral("127.0.0.1:%1").arg(announced.port())),
               qPrintable(dialog->addresses()->toPlainText() + " / " + dialog->status()->text()));
      QVERIFY2(dialog->status()->text().contains(QStringLiteral("found 1 servers")), qPrintable(dialog->status()->text()));
    }
    dialog->close();
  }
};

int runOnlineTests(int argc, char** argv) {
  OnlineTest t;
  return runTestClass(t, argc, argv);
}

}  // namespace kme::editor::test

#include "online_test.moc"
