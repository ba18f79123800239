// editor_drag_test: Cartesian posing in the 3D view (kme::editor::CartesianDrag): a drag of a foot,
// a hand, the mirror mode, couplings and locks, typed targets, a pose lying on the floor, and the
// drags that reach a connected robot (a real kme-server: ideal, and sim for the hand). Offscreen.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>

#include <QApplication>
#include <QSignalSpy>
#include <QStandardPaths>
#include <QStyleFactory>
#include <QTemporaryDir>
#include <QTest>
#include <QUndoStack>

#include "body_test_util.hpp"
#include "body_view/cartesian_drag.hpp"
#include "document.hpp"
#include "kme/body/geometry.hpp"
#include "kme/formats/motion_file.hpp"
#include "kme/testing/server_process.hpp"
#include "panels/connection_panel.hpp"
#include "robot_link.hpp"
#include "test_util.hpp"

namespace kme::editor::test {

using namespace std::chrono_literals;

class CartesianDragTest : public QObject {
  Q_OBJECT
 private slots:
  void init() { clearRecoveryDir(); }

  void aDragOfAFootIsOneUndoStepAndTheOtherFootStays() {
    BodyDock* dock = nullptr;
    auto w = editorWithView(&dock);
    auto* scene = dock->scene();
    const auto& model = *scene->model();
    const int lfoot = model.body_id("LFoot"), rfoot = model.body_id("RFoot");
    const auto start = w->document()->pose();
    const body::Vec3 l0 = scene->edited().body_position(lfoot), r0 = scene->edited().body_position(rfoot);
    const int steps = w->document()->undoStack()->count();
    // lift the left foot 3 cm and put it 2 cm forward, feet and CoM kept
    dragBody(*dock, lfoot, {0.02, 0, 0.03});
    QCOMPARE(w->document()->undoStack()->count(), steps + 1);
    QVERIFY(dock->drag()->lastResult().error < 0.001);
    // the right foot stays on the ground where it was; the left one went where it was dragged
    QVERIFY(dist(scene->edited().body_position(rfoot), r0) < 0.001);
    QVERIFY(dist(scene->edited().body_position(lfoot), {l0[0] + 0.02, l0[1], l0[2] + 0.03}) < 0.002);
    QVERIFY(scene->balance().margin > 0);  // the CoM over the right sole
    QCOMPARE(scene->balance().support.feet.size(), std::size_t(1));
    // one undo brings the whole drag back
    w->document()->undoStack()->undo();
    QCOMPARE(w->document()->pose(), start);
    w->document()->undoStack()->redo();
    QVERIFY(w->document()->pose() != start);
  }

  // a stand-up's first pose lies on its back: a drag poses it as it lies, not as if it stood on its
  // soles. Every body off the dragged chain stays where it is, and nothing is pushed into the floor.
  void aDragOnALyingPoseKeepsTheBodiesOnTheFloorInPlace() {
    BodyDock* dock = nullptr;
    auto w = editorWithView(&dock);
    QVERIFY(w->files()->openPath(dataFile(QStringLiteral("motions/stand-up-from-back.kmotion"))));
    selectRow(*w, 0);
    auto* scene = dock->scene();
    QVERIFY(scene->lyingShown());
    const auto& model = *scene->model();
    const auto& robot = w->document()->robot();
    const int nbody = model.model()->nbody;
    const auto where = [&] {
      std::vector<body::Vec3> p;
      for (int b = 0; b < nbody; ++b) p.push_back(scene->edited().body_position(b));
      return p;
    };
    const auto lowest = [&] {
      double z = INFINITY;
      const mjModel* mm = model.model();
      for (int g = 0; g < mm->ngeom; ++g)
        if (mm->geom_bodyid[g] != 0) z = std::min(z, body::geom_lowest_z(mm, scene->edited().data(), g));
      return z;
    };
    // what the old rule did: the feet kept as if standing, the CoM over them; both are on by default
    QVERIFY(dock->drag()->keepFeet && dock->drag()->keepCom);
    // the chains on the floor (the legs, at least) are locked for a drag of the left hand
    const auto options = dock->drag()->optionsFor(model.body_id("LWrist"));
    QVERIFY(!options.keep_feet && !options.keep_com);
    const auto chainLocked = [&](const char* name) {
      for (int j : robot.chains[static_cast<std::size_t>(robot.chain_index(name))].joints)
        if (!options.locked[static_cast<std::size_t>(j)]) return false;
      return true;
    };
    QVERIFY(chainLocked("LLeg") && chainLocked("RLeg"));
    QVERIFY(!chainLocked("LArm"));
    const auto start = w->document()->pose();
    const auto before = where();
    const auto moves = [&](const char* chain, int b) {
      for (int c = model.chain_of_body(b); c >= 0;) return c == robot.chain_index(chain);
      return false;
    };
    // the left hand (its arm straight along the body) 4 cm up and 3 cm towards the shoulder
    const int wrist = model.body_id("LWrist");
    const body::Vec3 w0 = before[static_cast<std::size_t>(wrist)];
    const body::Vec3 s0 = before[static_cast<std::size_t>(model.body_id("LShoulder"))];
    const double along = std::hypot(s0[0] - w0[0], s0[1] - w0[1]);
    const body::Vec3 delta{0.03 * (s0[0] - w0[0]) / along, 0.03 * (s0[1] - w0[1]) / along, 0.04};
    dragBody(*dock, wrist, delta);
    QVERIFY(dock->drag()->posedLying());
    QVERIFY2(dock->drag()->lastResult().error < 0.002, qPrintable(QString::number(dock->drag()->lastResult().error)));
    QVERIFY(scene->lyingShown());
    QVERIFY(dist(scene->edited().body_position(wrist), {w0[0] + delta[0], w0[1] + delta[1], w0[2] + delta[2]}) < 0.003);
    int changed = 0;
    for (std::size_t j = 0; j < robot.size(); ++j) {
      if (robot.joints[j].chain == "LArm") changed += w->document()->pose()[j] != start[j];
      else QCOMPARE(w->document()->pose()[j], start[j]);
    }
    QVERIFY(changed >= 1);
    const auto after = where();
    for (int b = 1; b < nbody; ++b)
      if (!moves("LArm", b))
        QVERIFY2(dist(after[static_cast<std::size_t>(b)], before[static_cast<std::size_t>(b)]) < 0.001, model.body_name(b).c_str());
    QVERIFY(std::fabs(lowest()) < 1e-6);
    // pushed 20 cm into the floor the hand stops at it: the robot is not lifted off its back
    const auto pushed = where();
    dragBody(*dock, wrist, {0, 0, -0.2});
    QVERIFY(dock->drag()->stoppedAtFloor());
    QVERIFY(dock->drag()->lastResult().error > 0.05);
    const auto down = where();
    for (int b = 1; b < nbody; ++b)
      if (!moves("LArm", b))
        QVERIFY2(dist(down[static_cast<std::size_t>(b)], pushed[static_cast<std::size_t>(b)]) < 0.0015, model.body_name(b).c_str());
    QVERIFY(lowest() > -0.0015);
    // the left foot (the leg straight) lifted 5 cm: the torso, the arms and the head stay
    const int foot = model.body_id("LFoot");
    const auto legStart = where();
    const body::Vec3 f0 = legStart[static_cast<std::size_t>(foot)];
    // (the foot swings about the hip: 5 cm up brings it L (1 - cos a) nearer, sin a = 0.05 / L)
    const body::Vec3 h0 = legStart[static_cast<std::size_t>(model.body_id("LHip"))];
    const double leg = std::hypot(h0[0] - f0[0], h0[1] - f0[1]);
    const double nearer = leg * (1 - std::cos(std::asin(0.05 / leg)));
    const body::Vec3 lift{nearer * (h0[0] - f0[0]) / leg, nearer * (h0[1] - f0[1]) / leg, 0.05};
    dragBody(*dock, foot, lift);
    QVERIFY2(dock->drag()->lastResult().error < 0.002, qPrintable(QString::number(dock->drag()->lastResult().error)));
    QVERIFY(dist(scene->edited().body_position(foot), {f0[0] + lift[0], f0[1] + lift[1], f0[2] + lift[2]}) < 0.003);
    const auto legAfter = where();
    for (int b = 1; b < nbody; ++b)
      if (!moves("LLeg", b) && !moves("RLeg", b))
        QVERIFY2(dist(legAfter[static_cast<std::size_t>(b)], legStart[static_cast<std::size_t>(b)]) < 0.001, model.body_name(b).c_str());
    // three drags, three undo steps, back to the pose as it was
    for (int k = 0; k < 3; ++k) w->document()->undoStack()->undo();
    QCOMPARE(w->document()->pose(), start);
  }

  void aHandDragMovesTheArmAloneWhereItCan() {
    BodyDock* dock = nullptr;
    auto w = editorWithView(&dock);
    const auto& robot = w->document()->robot();
    const auto start = w->document()->pose();
    QSignalSpy sent(w->document(), &Document::jointsMoved);
    dragBody(*dock, dock->scene()->model()->body_id("LWrist"), {0.03, 0.0, 0.05});
    QVERIFY(dock->drag()->lastResult().error < 0.001);
    const int larm = robot.chain_index("LArm");
    // only the arm's joints go to the robot (as a slider's would)
    QVERIFY(sent.count() > 0);
    for (const auto& args : sent)
      for (int j : args.at(0).value<std::vector<int>>())
        QCOMPARE(robot.joints[static_cast<std::size_t>(j)].chain, robot.chains[static_cast<std::size_t>(larm)].name);
    int moved = 0;
    for (std::size_t j = 0; j < robot.size(); ++j) {
      if (robot.joints[j].chain == robot.chains[static_cast<std::size_t>(larm)].name) {
        moved += w->document()->pose()[j] != start[j];
        continue;
      }
      QCOMPARE(w->document()->pose()[j], start[j]);  // the legs and the other arm stay
    }
    QVERIFY(moved >= 2);
    // and only the arm's joints were edited (so only they go to a robot): the undo step holds them
    w->document()->undoStack()->undo();
    QCOMPARE(w->document()->pose(), start);
  }

  void mirrorModeMovesTheOtherSideMirrored() {
    BodyDock* dock = nullptr;
    auto w = editorWithView(&dock);
    dock->mirrorAction()->setChecked(true);
    dock->keepComAction()->setChecked(false);
    dock->keepFeetAction()->setChecked(false);
    const auto& robot = w->document()->robot();
    dragBody(*dock, dock->scene()->model()->body_id("LWrist"), {0.03, 0.02, 0.05});
    const auto& pose = w->document()->pose();
    int checked = 0;
    for (int j : robot.chains[static_cast<std::size_t>(robot.chain_index("LArm"))].joints) {
      const int p = robot.mirror_index[static_cast<std::size_t>(j)];
      QCOMPARE(pose[static_cast<std::size_t>(p)], robot.joints[static_cast<std::size_t>(j)].mirror_sign * pose[static_cast<std::size_t>(j)]);
      ++checked;
    }
    QVERIFY(checked >= 4);
    QVERIFY(dock->drag()->lastResult().error < 0.001);
  }

  void couplingsAndLockedChainsApplyToADrag() {
    BodyDock* dock = nullptr;
    auto w = editorWithView(&dock);
    auto* doc = w->document();
    const auto& robot = doc->robot();
    // ShoulderPitch coupled (matching, left leads)
    int pair = -1;
    for (std::size_t k = 0; k < doc->couplings().pairs().size(); ++k)
      if (doc->couplings().pairs()[k].left == robot.index_of("LShoulderPitch")) pair = static_cast<int>(k);
    QVERIFY(pair >= 0);
    doc->setCoupling(pair, {kme::CouplingKind::matching, true});
    dragBody(*dock, dock->scene()->model()->body_id("LWrist"), {0.04, 0, 0.06});
    QCOMPARE(doc->pose()[robot.index_of("RShoulderPitch")], doc->pose()[robot.index_of("LShoulderPitch")]);
    // the left arm locked: a drag of its hand moves none of its joints
    const auto before = doc->pose();
    dock->drag()->lockedChains.insert(robot.chain_index("LArm"));
    dragBody(*dock, dock->scene()->model()->body_id("LWrist"), {0.0, 0.03, 0.03});
    for (int j : robot.chains[static_cast<std::size_t>(robot.chain_index("LArm"))].joints)
      QCOMPARE(doc->pose()[static_cast<std::size_t>(j)], before[static_cast<std::size_t>(j)]);
  }

  void aTypedTargetIsOneStepAndSaysWhenItIsOutOfReach() {
    BodyDock* dock = nullptr;
    auto w = editorWithView(&dock);
    auto* scene = dock->scene();
    const int tip = scene->model()->site_id("r_hand_tip");
    body::Vec3 p = scene->edited().to_root(scene->edited().site_position(tip));
    p[0] += 0.03;
    p[2] += 0.04;
    // the target is in the torso's frame as it is now: where that is on the ground (the feet stay)
    const body::Vec3 world = scene->edited().from_root(p);
    const int steps = w->document()->undoStack()->count();
    QCOMPARE(dock->reachTarget(QStringLiteral("r_hand_tip"), p, false), QString());
    QCOMPARE(w->document()->undoStack()->count(), steps + 1);
    QVERIFY(dist(scene->edited().site_position(tip), world) < 0.001);
    const QString far = dock->reachTarget(QStringLiteral("r_hand_tip"), {1.0, -1.0, 0.0}, false);
    QVERIFY2(far.contains(QStringLiteral("cannot reach")), qPrintable(far));
    QVERIFY(dock->reachTarget(QStringLiteral("NoSuchBody"), p, false).contains(QStringLiteral("no body or site")));
  }

  void aDragMovesTheConnectedRobotsStiffJointsOnly() {
    if (!QFileInfo::exists(QStringLiteral(KME_SERVER_BINARY))) QSKIP("kme-server is not built");
    kme::testing::ServerProcess server({"--robot", "nao-rc", "--backend", "ideal"});
    QVERIFY2(server.ok(), server.first_line().c_str());
    BodyDock* dock = nullptr;
    auto w = editorWithView(&dock);
    w->connectTo(QStringLiteral("127.0.0.1"), server.port());
    QVERIFY(waitFor([&] { return w->link()->isConnected() && w->link()->stiffness().size() == w->document()->robot().size(); }, 10000));
    const auto& robot = w->document()->robot();
    // the right arm limp: a drag cannot move it (the hand's, not the IK's)
    w->link()->setStiffnessAll(true);
    const int rarm = robot.chain_index("RArm");
    w->link()->setStiffnessChain(QStringLiteral("RArm"), robot.chains[static_cast<std::size_t>(rarm)].joints, false);
    QVERIFY(waitFor([&] { return !w->link()->isStiff(robot.index_of("RShoulderPitch")) && w->link()->isStiff(0); }, 5000));
    const auto before = w->document()->pose();
    dock->keepFeetAction()->setChecked(false);
    dock->keepComAction()->setChecked(false);
    dragBody(*dock, dock->scene()->model()->body_id("RWrist"), {0.04, 0, 0.04});
    for (int j : robot.chains[static_cast<std::size_t>(rarm)].joints)
      QCOMPARE(w->document()->pose()[static_cast<std::size_t>(j)], before[static_cast<std::size_t>(j)]);
    // the left arm's drag reaches the robot
    dragBody(*dock, dock->scene()->model()->body_id("LWrist"), {0.04, 0, 0.05});
    const int lsp = robot.index_of("LShoulderPitch");
    QVERIFY(w->document()->pose()[lsp] != before[lsp]);
    kme::client::Connection observer;
    QVERIFY(observer.connect("127.0.0.1", server.port(), 3s) && observer.hello("observer"));
    QVERIFY(waitFor([&] {
      auto t = observer.get_target();
      return t && std::fabs((*t)[lsp] - w->document()->pose()[lsp]) < 1e-6;
    }, 8000));
  }

  void theHandMovesTheSimulatedRobotsLimpArm() {
    if (!QFileInfo::exists(QStringLiteral(KME_SERVER_BINARY))) QSKIP("kme-server is not built");
    kme::testing::ServerProcess server({"--robot", "nao-rc", "--backend", "sim"});
    QVERIFY2(server.ok(), server.first_line().c_str());
    BodyDock* dock = nullptr;
    auto w = editorWithView(&dock);
    w->connectTo(QStringLiteral("127.0.0.1"), server.port());
    QVERIFY(waitFor([&] { return w->link()->isConnected() && dock->handAction()->isEnabled(); }, 10000));
    QVERIFY(waitFor([&] { return dock->scene()->hasLive(); }, 5000));
    const auto& robot = w->document()->robot();
    const int larm = robot.chain_index("LArm");
    w->link()->setStiffnessChain(QStringLiteral("LArm"), robot.chains[static_cast<std::size_t>(larm)].joints, false);
    // the server has LArm limp: its stiffness ramps down in 0.5 s
    kme::client::Connection observer;
    QVERIFY(observer.connect("127.0.0.1", server.port(), 3s) && observer.hello("observer"));
    const auto& wire = observer.info().joints;
    QVERIFY(waitFor([&] {
      const auto stiffness = observer.get_stiffness();
      if (!stiffness || stiffness->size() != wire.size()) return false;
      for (int j : robot.chains[static_cast<std::size_t>(larm)].joints) {
        const auto at = std::find(wire.begin(), wire.end(), robot.joints[static_cast<std::size_t>(j)].name);
        if (at == wire.end() || (*stiffness)[static_cast<std::size_t>(at - wire.begin())] != 0.0) return false;
      }
      return true;
    }, 5000));
    dock->handAction()->setChecked(true);
    const int steps = w->document()->undoStack()->count();
    const int lsp = robot.index_of("LShoulderPitch");
    const double was = dock->scene()->live().pose()[static_cast<std::size_t>(lsp)];
    // the hand lifts the limp left arm forward
    auto* scene = dock->scene();
    const int wrist = scene->model()->body_id("LWrist");
    const body::Vec3 p = scene->live().body_position(wrist);
    emit dock->view()->dragStarted(wrist, p);
    emit dock->view()->dragMoved({p[0] + 0.08, p[1], p[2] + 0.12});
    QCoreApplication::processEvents();
    emit dock->view()->dragFinished();
    QVERIFY2(waitFor([&] { return std::fabs(dock->scene()->live().pose()[static_cast<std::size_t>(lsp)] - was) > 0.3; }, 10000),
             qPrintable(QStringLiteral("LShoulderPitch %1 -> %2").arg(was).arg(dock->scene()->live().pose()[static_cast<std::size_t>(lsp)])));
    QCOMPARE(w->document()->undoStack()->count(), steps);  // the hand edits nothing
    dock->handAction()->setChecked(false);  // lets go
  }

};

}  // namespace kme::editor::test

int main(int argc, char** argv) {
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
  QStandardPaths::setTestModeEnabled(true);
  QApplication app(argc, argv);
  QApplication::setApplicationName(QStringLiteral("kme-editor-drag-test"));
  QApplication::setOrganizationName(QStringLiteral("kme-test"));
  QApplication::setStyle(QStyleFactory::create(QStringLiteral("Fusion")));
  kme::editor::test::CartesianDragTest t;
  return QTest::qExec(&t, argc, argv);
}

#include "cartesian_drag_test.moc"
