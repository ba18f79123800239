// editor_body_test: the 3D view. Its scene without OpenGL (poses, ghost, presets, picking), the
// dock in the main window (following the document, scrubbing, the balance column, chain
// selection, robots without a model), the simulator menu against a real kme-server on the MuJoCo
// Nao (lying down, the ghost, the fall alert), and, with KME_EDITOR_GL=1 (under Xvfb: ctest runs
// it so), the picture MuJoCo renders into the widget with software OpenGL.
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>

#include <QAction>
#include <QActionGroup>
#include <QApplication>
#include <QElapsedTimer>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QTemporaryDir>
#include <QImage>
#include <QLabel>
#include <QPointer>
#include <QStatusBar>
#include <QStandardPaths>
#include <QStyleFactory>
#include <QTableView>
#include <QSignalSpy>
#include <QTest>
#include <QUndoStack>
#include <QPaintEvent>
#include <QWheelEvent>

#include "body_view/body_dock.hpp"
#include "body_view/cartesian_drag.hpp"
#include "body_view/body_scene.hpp"
#include "body_view/body_view.hpp"
#include "document.hpp"
#include "file_actions.hpp"
#include "kme/body/geometry.hpp"
#include "kme/body/motion_balance.hpp"
#include "kme/client/client.hpp"
#include "kme/formats/motion_file.hpp"
#include "kme/interpolation/trajectory.hpp"
#include "kme/testing/server_process.hpp"
#include "main_window.hpp"
#include "motion_findings.hpp"
#include "curves_view.hpp"
#include "panels/curves_panel.hpp"
#include "panels/connection_panel.hpp"
#include "robot_controller.hpp"
#include "panels/message_panel.hpp"
#include "panels/sequence_panel.hpp"
#include "panels/sensor_panel.hpp"
#include "panels/slider_panel.hpp"
#include "pose_table_model.hpp"
#include "robot_controller.hpp"
#include "robot_link.hpp"
#include "robot_sync.hpp"
#include "simulator_menu.hpp"
#include "body_test_util.hpp"
#include "test_util.hpp"

namespace kme::editor::test {
namespace {

using namespace std::chrono_literals;

kme::RobotDescription nao() { return *kme::find_robot("nao-rc").robot; }

std::unique_ptr<BodyScene> naoScene() {
  std::string error;
  auto s = BodyScene::create(nao(), &error);
  if (!s) qWarning("%s", error.c_str());
  return s;
}

// where a world point appears: (relx, rely) from the bottom left, as MuJoCo's picking wants them
QPointF project(const BodyScene& s, const body::Vec3& p, double aspect) {
  mjtNum head[3], forward[3], up[3];
  mjv_cameraInModel(head, forward, up, s.scene());
  const double right[3] = {forward[1] * up[2] - forward[2] * up[1], forward[2] * up[0] - forward[0] * up[2],
                           forward[0] * up[1] - forward[1] * up[0]};
  double x = 0, y = 0, z = 0;
  for (int k = 0; k < 3; ++k) {
    x += (p[k] - head[k]) * right[k];
    y += (p[k] - head[k]) * up[k];
    z += (p[k] - head[k]) * forward[k];
  }
  const mjvGLCamera& c = s.scene()->camera[0];
  const double halfwidth = 0.5 * aspect * (c.frustum_top - c.frustum_bottom);
  const double sx = x * c.frustum_near / z, sy = y * c.frustum_near / z;
  return {0.5 * ((sx - c.frustum_center) / halfwidth + 1), (sy - c.frustum_bottom) / (c.frustum_top - c.frustum_bottom)};
}

// a .kmotion for nao-rc written into `dir`: the arms thrown up linearly in 0.3 s (an acceleration
// finding), HeadYaw past its limit in pose 3, slow and fine otherwise
QString fastMotion(const QString& dir) {
  const kme::RobotDescription robot = nao();
  auto row = [&](std::initializer_list<std::pair<const char*, double>> set) {
    auto v = robot.rest_pose();
    for (const auto& [name, value] : set) v[static_cast<std::size_t>(robot.index_of(name))] = value;
    QStringList cells;
    for (double x : v) cells << QString::number(x, 'g', 10);
    return cells.join(QStringLiteral(", "));
  };
  QStringList joints;
  for (const auto& j : robot.joints) joints << QStringLiteral("\"%1\"").arg(QString::fromStdString(j.name));
  const QString text =
      QStringLiteral("{\"format\": \"kme-motion\", \"version\": 2, \"robot\": \"nao-rc\", \"joints\": [%1], \"poses\": ["
                     "{\"name\": \"stand\", \"time\": 1, \"interpolation\": \"linear\", \"values\": [%2]},"
                     "{\"name\": \"arms up fast\", \"time\": 0.3, \"interpolation\": \"linear\", \"values\": [%3]},"
                     "{\"name\": \"head too far\", \"time\": 1.5, \"interpolation\": \"minimum-jerk\", \"values\": [%4]},"
                     "{\"name\": \"stand\", \"time\": 1.5, \"interpolation\": \"minimum-jerk\", \"values\": [%2]}]}")
          .arg(joints.join(QStringLiteral(", ")), row({}), row({{"LShoulderPitch", -0.5}, {"RShoulderPitch", -0.5}}),
               row({{"LShoulderPitch", -0.5}, {"RShoulderPitch", -0.5}, {"HeadYaw", 2.5}}));
  const QString path = dir + QStringLiteral("/fast.kmotion");
  QFile f(path);
  if (!f.open(QIODevice::WriteOnly)) return {};
  f.write(text.toUtf8());
  return path;
}

// the bundled squat saved into dir as a motion that starts lying face up, and opened
bool openSquatStartingFaceUp(MainWindow& w, const QTemporaryDir& dir) {
  if (!w.files()->openPath(dataFile(QStringLiteral("motions/squat.kmotion")))) return false;
  kme::Motion m = w.document()->motion();
  m.start = "face-up";
  const QString file = dir.filePath(QStringLiteral("lying-squat.kmotion"));
  return kme::write_motion_file(file.toStdString(), m, &w.document()->robot(), kme::MotionFormat::native).empty() &&
         w.files()->openPath(file);
}

bool glWanted() { return qEnvironmentVariable("KME_EDITOR_GL") == QLatin1String("1"); }

// the editor shown at 1600x1000 and its 3D view's first frame drawn (false: it says why not)
bool showAndDraw(MainWindow& w, BodyDock& dock) {
  w.resize(1600, 1000);
  w.show();
  if (!QTest::qWaitForWindowExposed(&w)) return false;
  if (!waitFor([&] { return dock.view()->framesRendered() > 0 || !dock.view()->glProblem().isEmpty(); }, 10000)) return false;
  if (!dock.view()->glProblem().isEmpty()) qWarning("the 3D view cannot draw: %s", qPrintable(dock.view()->glProblem()));
  return dock.view()->glProblem().isEmpty();
}

// the widgets that get paint events while it watches
class PaintSpy final : public QObject {
 public:
  QList<QPointer<QWidget>> painted;
  QList<QRect> rects;  // what each painted, in its own coordinates
  int layouts = 0;     // layout requests (a widget whose size hint changed)
  bool eventFilter(QObject* watched, QEvent* event) override {
    if (event->type() == QEvent::Paint && watched->isWidgetType()) {
      painted << static_cast<QWidget*>(watched);
      rects << static_cast<QPaintEvent*>(event)->rect();
    }
    layouts += event->type() == QEvent::LayoutRequest;
    return false;
  }
};

}  // namespace

class BodyViewTest : public QObject {
  Q_OBJECT
 private slots:
  void init() { clearRecoveryDir(); }

  void sceneShowsTheEditedPoseStandingWithItsMargin() {
    auto s = naoScene();
    QVERIFY(s);
    const auto robot = nao();
    s->setPose(robot.rest_pose());
    body::BodyState alone(s->model());
    QCOMPARE(s->balance().margin, body::standing_balance(alone, robot.rest_pose()).margin);
    QVERIFY(s->balance().margin > 0.03);
    QCOMPARE(s->balance().support.feet.size(), std::size_t(2));
    s->update();
    QVERIFY(s->scene()->ngeom > s->model()->model()->ngeom / 2);
    QCOMPARE(s->ghostEnd() - s->ghostBegin(), 0);
  }

  void ghostOnlyWhereTheLiveRobotDiffers() {
    auto s = naoScene();
    QVERIFY(s);
    const auto robot = nao();
    s->setPose(robot.rest_pose());
    s->setLive(robot.rest_pose());
    QVERIFY(s->hasLive());
    QVERIFY(!s->liveDiffers());
    s->update();
    QCOMPARE(s->ghostEnd() - s->ghostBegin(), 0);
    // the live left arm raised: only its bodies get a ghost, translucent blue
    auto live = robot.rest_pose();
    live[robot.index_of("LShoulderPitch")] = -1.0;
    s->setLive(live);
    QVERIFY(s->liveDiffers());
    s->update();
    QVERIFY(s->ghostEnd() > s->ghostBegin());
    const mjModel* m = s->model()->model();
    const int larm = robot.chain_index("LArm");
    for (int i = s->ghostBegin(); i < s->ghostEnd(); ++i) {
      const mjvGeom& g = s->scene()->geoms[i];
      QCOMPARE(g.objtype, static_cast<int>(mjOBJ_GEOM));
      QCOMPARE(s->model()->chain_of_body(m->geom_bodyid[g.objid]), larm);
      QCOMPARE(g.rgba[3], BodyScene::kGhostColour[3]);
    }
    s->clearLive();
    s->update();
    QCOMPARE(s->ghostEnd() - s->ghostBegin(), 0);
  }

  void aFallenLiveRobotLiesOnTheGround() {
    auto s = naoScene();
    QVERIFY(s);
    const auto robot = nao();
    // on its back: the torso pitched a quarter turn (the IMU's angle.y)
    s->setLive(robot.rest_pose(), std::array<double, 2>{0.0, -M_PI / 2});
    const int root = s->model()->root_body();
    const body::Mat3 r = s->live().body_rotation(root);
    QVERIFY2(std::fabs(r[8]) < 0.05, "the torso's up axis lies flat");
    QVERIFY2(r[6] > 0.95, "and its front faces up");
    double lowest = INFINITY;
    const mjModel* m = s->model()->model();
    for (int g = 0; g < m->ngeom; ++g)
      if (m->geom_bodyid[g] != 0) lowest = std::min(lowest, body::geom_lowest_z(m, s->live().data(), g));
    QVERIFY(std::fabs(lowest) < 1e-6);
    QVERIFY(s->liveDiffers());
    // a small tilt is only the robot standing: drawn on its soles
    s->setLive(robot.rest_pose(), std::array<double, 2>{0.02, 0.03});
    QVERIFY(!s->liveDiffers());
  }

  // MuJoCo's warnings are the editor's messages, not a MUJOCO_LOG.TXT in the working directory
  void mujocoWarningsGoToMessagesNotALogFile() {
    BodyDock* dock = nullptr;
    auto w = editorWithView(&dock);
    QTemporaryDir dir;
    const QString before = QDir::currentPath();
    QDir::setCurrent(dir.path());
    mju_warning("kme test warning 42");
    QDir::setCurrent(before);
    QVERIFY(waitFor([&] { return w->messages()->text().contains(QStringLiteral("MuJoCo: kme test warning 42")); }, 2000));
    QVERIFY(!QFileInfo::exists(dir.filePath(QStringLiteral("MUJOCO_LOG.TXT"))));
  }

  // a stand-up's first pose lies: the 3D view draws it lying as the motion starts (a .kmotion's
  // "start"), or as the Simulation check found each pose; the other poses stand on their soles
  void aLyingPoseIsDrawnLyingNotToppledOverItsFeet() {
    BodyDock* dock = nullptr;
    auto w = editorWithView(&dock);
    QVERIFY(dock->scene());
    QTemporaryDir dir;
    QVERIFY(openSquatStartingFaceUp(*w, dir));
    const int root = dock->scene()->model()->root_body();
    const auto lowest = [&] {
      double z = INFINITY;
      const mjModel* mm = dock->scene()->model()->model();
      for (int g = 0; g < mm->ngeom; ++g)
        if (mm->geom_bodyid[g] != 0) z = std::min(z, body::geom_lowest_z(mm, dock->scene()->edited().data(), g));
      return z;
    };
    selectRow(*w, 0);
    QVERIFY(dock->scene()->lyingShown());
    body::Mat3 r = dock->scene()->edited().body_rotation(root);
    QVERIFY2(std::fabs(r[8]) < 0.05, "pose 1: the torso's up axis lies flat");
    QVERIFY2(r[6] > 0.95, "on its back, the front facing up");
    QVERIFY(std::fabs(lowest()) < 1e-6);
    QVERIFY(!std::isfinite(dock->scene()->balance().margin));  // no support judged
    selectRow(*w, 1);
    QVERIFY(!dock->scene()->lyingShown());
    r = dock->scene()->edited().body_rotation(root);
    QVERIFY2(r[8] > 0.9, "pose 2 stands");
    // what a simulation found: pose 2 lying on its front
    const double nan = std::numeric_limits<double>::quiet_NaN();
    std::vector<char> lying(static_cast<std::size_t>(w->document()->poseCount()), 0);
    std::vector<std::array<double, 2>> angles(lying.size(), {nan, nan});
    lying[1] = 1;
    angles[1] = {0.0, M_PI / 2};
    w->sequence()->model()->setLying(lying, QStringLiteral("starting face up"), angles);
    QVERIFY(dock->scene()->lyingShown());  // redrawn at once
    r = dock->scene()->edited().body_rotation(root);
    QVERIFY2(r[6] < -0.95, "pose 2 on its front, as found");
    QVERIFY(std::fabs(lowest()) < 1e-6);
  }

  void presetsFrameTheWholeRobot() {
    auto s = naoScene();
    QVERIFY(s);
    const mjModel* m = s->model()->model();
    for (double aspect : {0.35, 1.0, 1.8}) {
      for (auto preset : {BodyScene::Preset::front, BodyScene::Preset::side, BodyScene::Preset::top,
                          BodyScene::Preset::three_quarter}) {
        s->setPreset(preset, aspect);
        s->update();
        for (int b = 1; b < m->nbody; ++b) {
          const QPointF p = project(*s, s->edited().body_position(b), aspect);
          QVERIFY2(p.x() > 0.02 && p.x() < 0.98 && p.y() > 0.02 && p.y() < 0.98,
                   qPrintable(QStringLiteral("body %1 at %2, %3 (preset %4, aspect %5)")
                                  .arg(QString::fromStdString(s->model()->body_name(b)))
                                  .arg(p.x())
                                  .arg(p.y())
                                  .arg(static_cast<int>(preset))
                                  .arg(aspect)));
        }
      }
    }
    // from the front the robot faces you: its left hand on the right of the picture
    s->setPreset(BodyScene::Preset::front, 1.0);
    s->update();
    const int lhand = s->model()->body_id("LWrist");
    const int rhand = s->model()->body_id("RWrist");
    QVERIFY(lhand > 0 && rhand > 0);
    QVERIFY(project(*s, s->edited().body_position(lhand), 1.0).x() > 0.5);
    QVERIFY(project(*s, s->edited().body_position(rhand), 1.0).x() < 0.5);
  }

  void picksTheBodyUnderTheMouseAndDragsOnTheViewPlane() {
    auto s = naoScene();
    QVERIFY(s);
    s->setPreset(BodyScene::Preset::front, 1.0);
    s->update();
    const int head = s->model()->body_id("Head");
    QVERIFY(head > 0);
    // the middle of the head's sphere, 62 mm above the head body's origin (at the neck joint)
    body::Vec3 middle = s->edited().body_position(head);
    middle[2] += 0.062;
    const QPointF at = project(*s, middle, 1.0);
    const auto picked = s->pick(at.x(), at.y(), 1.0);
    QCOMPARE(picked.body, head);
    // nothing but sky above the head
    QCOMPARE(s->pick(at.x(), 0.99, 1.0).body, -1);
    // a point on the view plane through the grab point projects back to the mouse
    const body::Vec3 q = s->onViewPlane(0.3, 0.6, 1.0, picked.point);
    const QPointF back = project(*s, q, 1.0);
    QVERIFY(std::fabs(back.x() - 0.3) < 1e-6 && std::fabs(back.y() - 0.6) < 1e-6);
  }

  void theDockFollowsTheSlidersAndTheScrubbedPose() {
    BodyDock* dock = nullptr;
    auto w = editorWithView(&dock);
    QVERIFY(dock->scene());
    QVERIFY(w->files()->openPath(dataFile(QStringLiteral("motions/squat.kmotion"))));
    // scrubbing the pose table: the row's pose in 3D at once
    selectRow(*w, 1);
    const auto& pose = w->document()->motion().poses[1];
    for (std::size_t j = 0; j < pose.values.size(); ++j)
      if (pose.values[j]) QCOMPARE(dock->shownPose()[j], *pose.values[j]);
    QCOMPARE(dock->scene()->edited().pose()[w->document()->robot().index_of("LKneePitch")], *pose.values[9]);
    // a slider moves the 3D pose too
    const int hy = w->document()->robot().index_of("HeadYaw");
    w->document()->setJoint(hy, 0.5);
    QCOMPARE(dock->shownPose()[hy], 0.5);
    // the pose table's margins: the body layer's motion_balance
    auto* model = w->sequence()->model();
    QVERIFY(model->hasBalance());
    QVERIFY(!w->sequence()->table()->isColumnHidden(PoseTableModel::balanceColumn));
    const auto& robot = w->document()->robot();
    const auto b = body::motion_balance(dock->scene()->model(), resolve(w->document()->motion(), joint_limits(robot)), 0);
    QCOMPARE(model->balance().size(), b.poses.size());
    for (int row = 0; row < model->rowCount(); ++row) {
      const QString shown = model->data(model->index(row, PoseTableModel::balanceColumn)).toString();
      QCOMPARE(shown, QString::number(1000 * b.poses[static_cast<std::size_t>(row)].margin, 'f', 0));
      QVERIFY(model->data(model->index(row, PoseTableModel::balanceColumn), Qt::ToolTipRole).toString().contains("LFoot"));
    }
    // an edit of a pose recomputes its margin
    const double before = model->balance()[1].margin;
    QVERIFY(w->document()->setPoseValue(1, robot.index_of("LShoulderPitch"), -1.5).isEmpty());
    QVERIFY(model->balance()[1].margin != before);
  }

  void aClickOnABodySelectsItsChainsSliders() {
    BodyDock* dock = nullptr;
    auto w = editorWithView(&dock);
    const auto& robot = w->document()->robot();
    const int knee = dock->scene()->model()->body_id("LTibia");
    QVERIFY(knee > 0);
    emit dock->view()->bodyClicked(knee);
    QCOMPARE(w->sliders()->selectedChain(), robot.chain_index("LLeg"));
    QCOMPARE(dock->scene()->highlightChain(), robot.chain_index("LLeg"));
    dock->scene()->update();
    bool tinted = false;
    for (int i = 0; i < dock->scene()->scene()->ngeom; ++i) tinted = tinted || dock->scene()->scene()->geoms[i].emission > 0.3f;
    QVERIFY(tinted);
    emit dock->view()->bodyClicked(-1);  // the ground: nothing selected
    QCOMPARE(w->sliders()->selectedChain(), -1);
  }

  // kme check's findings on the pose rows (a mark, the messages), and "fix this": one undo step each
  void findingsMarkThePoseRowsAndFixThemInOneUndoStep() {
    BodyDock* dock = nullptr;
    auto w = editorWithView(&dock);
    QTemporaryDir dir;
    QVERIFY(w->files()->openPath(fastMotion(dir.path())));
    auto* findings = w->document()->findings();
    QVERIFY(findings->available());
    findings->refreshNow();
    auto* model = w->sequence()->model();
    const auto name = [&](int row, int role) { return model->data(model->index(row, PoseTableModel::nameColumn), role); };
    // pose 2 (row 1): the speed step of the linear arms; pose 3: HeadYaw beyond its limit
    QVERIFY(findings->canStretch(1));
    QVERIFY(!findings->canClamp(1));
    QVERIFY(findings->canClamp(2));
    QVERIFY(!name(1, Qt::DecorationRole).isNull());
    QVERIFY2(name(1, Qt::ToolTipRole).toString().contains(QStringLiteral("acceleration: pose 2 'arms up fast': LShoulderPitch accelerates")),
             qPrintable(name(1, Qt::ToolTipRole).toString()));
    QVERIFY(name(2, Qt::ToolTipRole).toString().contains(QStringLiteral("HeadYaw")));
    QVERIFY(name(0, Qt::DecorationRole).isNull());  // the first pose is fine
    // stretch: pose 2's time only, longer, one undo step; its findings gone
    auto* undo = w->document()->undoStack();
    const int steps = undo->count();
    const kme::Motion before = w->document()->motion();
    QCOMPARE(findings->stretchPose(1), QString());
    QCOMPARE(undo->count(), steps + 1);
    QVERIFY(undo->text(undo->index() - 1).startsWith(QStringLiteral("Stretch pose 2: pose 2 'arms up fast': time 0.300 s -> ")));
    const kme::Motion& after = w->document()->motion();
    QVERIFY(after.poses[1].time > 0.6);
    for (int p : {0, 2, 3}) QVERIFY(after.poses[static_cast<std::size_t>(p)] == before.poses[static_cast<std::size_t>(p)]);
    QVERIFY(!findings->canStretch(1));
    QVERIFY(name(1, Qt::DecorationRole).isNull());
    // clamp: pose 3's HeadYaw at its limit
    QCOMPARE(findings->clampPose(2), QString());
    QCOMPARE(undo->count(), steps + 2);
    const int yaw = w->document()->robot().index_of("HeadYaw");
    QCOMPARE(*w->document()->motion().poses[2].values[static_cast<std::size_t>(yaw)], w->document()->robot().joints[static_cast<std::size_t>(yaw)].max);
    QVERIFY(!findings->canClamp(2));
    // each undone alone
    undo->undo();
    QCOMPARE(*w->document()->motion().poses[2].values[static_cast<std::size_t>(yaw)], 2.5);
    QVERIFY(w->document()->motion().poses[1].time > 0.6);
    undo->undo();
    QCOMPARE(w->document()->motion().poses[1].time, 0.3);
    findings->refreshNow();
    QVERIFY(findings->canStretch(1));
    // nothing to fix where nothing is found
    QVERIFY(!findings->stretchPose(0).isEmpty());
    QCOMPARE(undo->index(), steps);
  }

  // the Curves view marks each finding's interval as a red bar in its findings lane over the plot,
  // not as red shading over the curves (issue 25's "red wall")
  void theCurvesViewMarksTheFindingsInItsLane() {
    BodyDock* dock = nullptr;
    auto w = editorWithView(&dock);
    QTemporaryDir dir;
    QVERIFY(w->files()->openPath(fastMotion(dir.path())));
    w->document()->findings()->refreshNow();
    QVERIFY(!w->document()->findings()->all().empty());
    // a Curves view of the window's document on its own, at a known size
    CurvesView curves(w->document());
    curves.resize(900, 400);
    curves.setJoints({0, 2});  // HeadYaw, LShoulderPitch
    curves.fit();
    QVERIFY(curves.model().poseCount() == 4);
    auto* view = &curves;
    // pixels of the findings' red (226, 60, 48) in the lane, and red laid over the white plot
    auto count = [&](int& inLane, int& inPlot) {
      QCoreApplication::processEvents();
      const QImage image = view->grab().toImage();
      const auto m = view->mapping();
      inLane = inPlot = 0;
      for (int y = 0; y < image.height(); ++y)
        for (int x = 0; x < image.width(); ++x) {
          const QColor c = image.pixelColor(x, y);
          if (m.findings.contains(QPointF(x, y)))
            inLane += std::abs(c.red() - 226) < 6 && std::abs(c.green() - 60) < 6 && std::abs(c.blue() - 48) < 6;
          else if (m.plot.contains(QPointF(x, y)))
            inPlot += c.red() >= 235 && c.green() > 140 && c.green() < 235 && std::abs(c.green() - c.blue()) < 14;
        }
    };
    int lane = 0, plot = 0, plainLane = 0, plainPlot = 0;
    count(lane, plot);
    // without findings, no bar
    w->document()->findings()->setProvider({});
    count(plainLane, plainPlot);
    qInfo("curves: %d lane pixels of findings, %d without; %d tinted plot pixels, %d without", lane, plainLane, plot,
          plainPlot);
    QCOMPARE(plainLane, 0);
    QVERIFY2(lane >= 6 * 12, qPrintable(QStringLiteral("%1 lane pixels").arg(lane)));  // at least one bar, seen
    QCOMPARE(plot, plainPlot);  // the curves are not shaded
  }

  // the 3D view draws the bodies that collide in the edited pose red
  void collidingBodiesAreRedInTheThreeDView() {
    BodyDock* dock = nullptr;
    auto w = editorWithView(&dock);
    const auto& robot = w->document()->robot();
    auto v = robot.rest_pose();
    for (const auto& [joint, value] : std::initializer_list<std::pair<const char*, double>>{
             {"LShoulderPitch", 0}, {"RShoulderPitch", 0}, {"LShoulderRoll", -0.3}, {"RShoulderRoll", 0.3}, {"LElbowYaw", 0},
             {"RElbowYaw", 0}, {"LElbowRoll", -1.5}, {"RElbowRoll", 1.5}})
      v[static_cast<std::size_t>(robot.index_of(joint))] = value;
    w->document()->setPose(v, QStringLiteral("arms crossed"));
    const auto& red = dock->scene()->alertBodies();
    QVERIFY(!red.empty());
    bool wrist = false;
    for (int b : red) wrist = wrist || dock->scene()->model()->body_name(b).find("Wrist") != std::string::npos;
    QVERIFY(wrist);
    dock->scene()->update();
    int drawn = 0;
    for (int i = 0; i < dock->scene()->scene()->ngeom; ++i)
      drawn += dock->scene()->scene()->geoms[i].rgba[0] == BodyScene::kAlertColour[0] &&
               dock->scene()->scene()->geoms[i].rgba[1] == BodyScene::kAlertColour[1];
    QVERIFY(drawn > 0);
    w->document()->setPose(robot.rest_pose(), QStringLiteral("rest"));
    QVERIFY(dock->scene()->alertBodies().empty());
  }

  void aRobotWithoutAModelSaysSoAndHidesTheMargins() {
    BodyDock* dock = nullptr;
    auto w = editorWithView(&dock);
    QVERIFY(w->files()->chooseRobot(QStringLiteral("so101")));  // an arm with no physics model
    QVERIFY(!dock->scene());
    QVERIFY(!w->sequence()->model()->hasBalance());
    QVERIFY(w->sequence()->table()->isColumnHidden(PoseTableModel::balanceColumn));
    QVERIFY(w->files()->chooseRobot(QStringLiteral("nao-v6")));
    QVERIFY(dock->scene());
    QCOMPARE(dock->scene()->model()->robot().name, std::string("nao-v6"));
    QVERIFY(w->sequence()->model()->hasBalance());
  }

  void theSimulatorMenuLaysTheRobotDownAndTheFallIsShown() {
    if (!QFileInfo::exists(QStringLiteral(KME_SERVER_BINARY))) QSKIP("kme-server is not built");
    kme::testing::ServerProcess server({"--robot", "nao-rc", "--backend", "sim"});
    QVERIFY2(server.ok(), server.first_line().c_str());
    BodyDock* dock = nullptr;
    auto w = editorWithView(&dock);
    auto* sim = w->simulator();
    QVERIFY(!sim->layFaceUp->isEnabled());
    w->connectTo(QStringLiteral("127.0.0.1"), server.port());
    QVERIFY(waitFor([&] { return w->link()->isConnected() && sim->layFaceUp->isEnabled(); }, 10000));
    QVERIFY(sim->pause->isEnabled());
    QVERIFY(waitFor([&] { return dock->scene()->hasLive(); }, 5000));
    // lying on its back: the ghost lies too (from the IMU's angles)
    sim->layFaceUp->trigger();
    QVERIFY(w->messages()->text().contains(QStringLiteral("The simulated robot lies face up")));  // not silent
    const int root = dock->scene()->model()->root_body();
    QVERIFY(waitFor([&] { return std::fabs(dock->scene()->live().body_rotation(root)[8]) < 0.3; }, 8000));
    QVERIFY(dock->view()->bannerText().isEmpty());  // lying down on request is no fall
    // pause and pace reach the server
    kme::client::Connection observer;
    QVERIFY(observer.connect("127.0.0.1", server.port(), 3s) && observer.hello("observer"));
    sim->pause->trigger();
    QVERIFY(waitFor([&] { auto st = observer.status(); return st && st->paused; }, 5000));
    QVERIFY(waitFor([&] { return sim->pause->isChecked(); }, 3000));
    sim->pause->trigger();
    for (QAction* a : sim->pace->actions())
      if (a->data().toDouble() == 0.5) a->trigger();
    QVERIFY(waitFor([&] { auto st = observer.status(); return st && !st->paused && st->time_factor == 0.5; }, 5000));
    // standing, then limp: it falls, and the editor says so
    sim->standUp->trigger();
    QVERIFY(w->messages()->text().contains(QStringLiteral("The simulated robot stands at its rest pose again")));
    QVERIFY(waitFor([&] { return std::fabs(dock->scene()->live().body_rotation(root)[8]) > 0.9; }, 8000));
    // another client taking control is said too
    QVERIFY(observer.take_control());
    QVERIFY(waitFor([&] { return w->messages()->text().contains(QStringLiteral("took control of the robot")); }, 5000));
    QVERIFY(observer.take_control());
    QVERIFY(observer.stiffness_all(0));
    QVERIFY(waitFor([&] { return dock->view()->bannerText().contains(QStringLiteral("fell")); }, 15000));
    QVERIFY(w->messages()->findChild<QWidget*>() != nullptr);
    sim->standUp->trigger();  // the editor stands it up again: the alert goes
    QVERIFY(dock->view()->bannerText().isEmpty());
  }

  // while the robot plays, the solid robot is the commanded pose placed as the robot's IMU has it
  // (here standing: judged on its feet), not lying as the row selected before (pose 1 of a motion
  // that starts face up); the info line says what plays; idle again, the row's placement is back
  void whilePlayingTheRobotIsPlacedAsItIsNotAsTheSelectedRowLies() {
    if (!QFileInfo::exists(QStringLiteral(KME_SERVER_BINARY))) QSKIP("kme-server is not built");
    kme::testing::ServerProcess server({"--robot", "nao-rc", "--backend", "sim"});
    QVERIFY2(server.ok(), server.first_line().c_str());
    BodyDock* dock = nullptr;
    auto w = editorWithView(&dock);
    QTemporaryDir dir;
    QVERIFY(openSquatStartingFaceUp(*w, dir));
    selectRow(*w, 0);
    QVERIFY(dock->scene()->lyingShown());
    w->connectTo(QStringLiteral("127.0.0.1"), server.port());
    QVERIFY(waitFor([&] { return w->link()->isConnected() && dock->scene()->hasLive() && w->link()->anyStiff(); }, 10000));
    selectRow(*w, 0);
    w->controller()->play();
    QVERIFY(waitFor([&] { return w->controller()->playing() == RobotController::Playing::motion && !dock->scene()->lyingShown(); }, 5000));
    QVERIFY2(dock->view()->infoText().contains(QStringLiteral("Playing pose")), qPrintable(dock->view()->infoText()));
    QVERIFY(dock->view()->infoText().contains(QStringLiteral("Margin")));
    const int root = dock->scene()->model()->root_body();
    QVERIFY2(dock->scene()->edited().body_rotation(root)[8] > 0.9, "standing, as the robot is");
    // the motion ends (or is stopped): pose 1 is drawn as the motion starts again once selected
    w->controller()->stop();
    QVERIFY(waitFor([&] { return w->controller()->playing() == RobotController::Playing::idle; }, 5000));
    selectRow(*w, 0);
    QVERIFY(dock->scene()->lyingShown());
    QVERIFY(!dock->view()->infoText().contains(QStringLiteral("Playing")));
  }

  // the wheel zooms toward the point under the cursor, which stays under it (Blender's zoom to the
  // mouse position): on the robot the point picked, elsewhere the view plane's through the lookat
  void zoomingAtAPointOffCentreMovesTheLookatTowardIt() {
    auto s = naoScene();
    QVERIFY(s);
    s->setPreset(BodyScene::Preset::front, 1.0);
    s->update();
    const auto lookat = [&] { return body::Vec3{s->camera().lookat[0], s->camera().lookat[1], s->camera().lookat[2]}; };
    // the left hand, right of the middle of the picture
    const QPointF at = project(*s, s->edited().body_position(s->model()->body_id("LWrist")), 1.0);
    QVERIFY(at.x() > 0.6);
    const auto picked = s->pick(at.x(), at.y(), 1.0);
    QVERIFY(picked.body > 0);
    const body::Vec3 l0 = lookat();
    const double d0 = s->camera().distance;
    s->zoomAt(at.x(), at.y(), 1.0, 2);  // two notches up
    s->update();
    QVERIFY2(s->camera().distance < 0.8 * d0, qPrintable(QStringLiteral("%1 -> %2").arg(d0).arg(s->camera().distance)));
    QVERIFY(dist(lookat(), picked.point) < dist(l0, picked.point) - 0.02);
    const auto near = [](const QPointF& a, const QPointF& b) { return std::hypot(a.x() - b.x(), a.y() - b.y()) < 2e-3; };
    QPointF now = project(*s, picked.point, 1.0);
    QVERIFY2(near(now, at), qPrintable(QStringLiteral("(%1, %2) went to (%3, %4)").arg(at.x()).arg(at.y()).arg(now.x()).arg(now.y())));
    // two notches down: back where it was
    s->zoomAt(at.x(), at.y(), 1.0, -2);
    s->update();
    QVERIFY(std::fabs(s->camera().distance - d0) < 1e-6 && dist(lookat(), l0) < 1e-3);
    // on nothing (the sky at the top right): toward the view plane's point there, which stays under the cursor
    const QPointF sky(0.85, 0.95);
    QCOMPARE(s->pick(sky.x(), sky.y(), 1.0).body, -1);
    const body::Vec3 q = s->onViewPlane(sky.x(), sky.y(), 1.0, l0);
    s->zoomAt(sky.x(), sky.y(), 1.0, 1);
    s->update();
    QVERIFY(s->camera().distance < d0 && dist(lookat(), q) < dist(l0, q));
    now = project(*s, q, 1.0);
    QVERIFY2(near(now, sky), qPrintable(QStringLiteral("(%1, %2)").arg(now.x()).arg(now.y())));
  }

  // a preset keeps a band at the top clear of the robot (the info lines over the picture): every
  // geom's top below it, the robot still whole in the rest, from every side
  void aPresetKeepsTheTopBandClearForTheInfoLines() {
    auto s = naoScene();
    QVERIFY(s);
    const mjModel* m = s->model()->model();
    constexpr double band = 0.25;
    for (auto preset : {BodyScene::Preset::front, BodyScene::Preset::side, BodyScene::Preset::three_quarter}) {
      s->setPreset(preset, 1.6, band);
      s->update();
      double highest = 0, lowest = 1;
      for (int g = 0; g < m->ngeom; ++g) {
        if (m->geom_bodyid[g] == 0) continue;
        const mjtNum* c = s->edited().data()->geom_xpos + 3 * g;
        highest = std::max(highest, project(*s, {c[0], c[1], c[2] + m->geom_rbound[g]}, 1.6).y());
        lowest = std::min(lowest, project(*s, {c[0], c[1], c[2] - m->geom_rbound[g]}, 1.6).y());
      }
      QVERIFY2(highest < 1 - band && lowest > 0.0,
               qPrintable(QStringLiteral("preset %1: from %2 to %3").arg(static_cast<int>(preset)).arg(lowest).arg(highest)));
    }
  }

  // the view's wheel: up (away from you) closer, toward the mouse; the camera counts as moved
  void theWheelUpZoomsInTowardTheMouse() {
    auto s = naoScene();
    QVERIFY(s);
    BodyView view;
    view.setScene(s.get());
    view.resize(400, 300);
    s->setPreset(BodyScene::Preset::front, view.aspect());
    s->update();
    const QPointF at = project(*s, s->edited().body_position(s->model()->body_id("RWrist")), view.aspect());
    const QPointF pos(at.x() * view.width(), (1 - at.y()) * view.height());
    const auto picked = s->pick(at.x(), at.y(), view.aspect());
    QVERIFY(picked.body > 0);
    const double d0 = s->camera().distance;
    QSignalSpy changed(&view, &BodyView::viewChanged);
    QWheelEvent up(pos, view.mapToGlobal(pos), QPoint(), QPoint(0, 120), Qt::NoButton, Qt::NoModifier, Qt::NoScrollPhase, false);
    QCoreApplication::sendEvent(&view, &up);
    s->update();
    QVERIFY(s->camera().distance < d0);
    QCOMPARE(changed.count(), 1);
    const QPointF now = project(*s, picked.point, view.aspect());
    QVERIFY(std::hypot(now.x() - at.x(), now.y() - at.y()) < 2e-3);
    QWheelEvent down(pos, view.mapToGlobal(pos), QPoint(), QPoint(0, -240), Qt::NoButton, Qt::NoModifier, Qt::NoScrollPhase, false);
    QCoreApplication::sendEvent(&view, &down);
    QVERIFY(s->camera().distance > d0);
  }

  // the body under the mouse (the one a drag would grab) is lit; none while a button is down; the
  // mouse leaving the view clears it
  void hoverLightsTheBodyADragWouldGrabAndLeavingClearsIt() {
    auto s = naoScene();
    QVERIFY(s);
    BodyView view;
    view.setScene(s.get());
    view.resize(400, 400);
    s->setPreset(BodyScene::Preset::front, view.aspect());
    s->update();
    const int head = s->model()->body_id("Head");
    body::Vec3 middle = s->edited().body_position(head);
    middle[2] += 0.062;  // the middle of the head's sphere
    const QPointF at = project(*s, middle, 1.0);
    const QPointF pos(at.x() * view.width(), (1 - at.y()) * view.height());
    QSignalSpy hovered(&view, &BodyView::hoverChanged);
    auto mouse = [&](QEvent::Type type, const QPointF& p, Qt::MouseButton button, Qt::MouseButtons buttons) {
      QMouseEvent e(type, p, view.mapToGlobal(p), button, buttons, Qt::NoModifier);
      QCoreApplication::sendEvent(&view, &e);
    };
    mouse(QEvent::MouseMove, pos, Qt::NoButton, Qt::NoButton);
    QCOMPARE(s->hoverBody(), -1);  // picked a moment later (throttled), not at each move
    QTRY_COMPARE(s->hoverBody(), head);
    QCOMPARE(hovered.last().at(0).toInt(), head);
    // drawn lit: the head's geoms, and no other body's
    s->update();
    const mjModel* m = s->model()->model();
    int lit = 0;
    for (int i = 0; i < s->ghostBegin(); ++i) {
      const mjvGeom& g = s->scene()->geoms[i];
      if (g.objtype != mjOBJ_GEOM || g.objid < 0) continue;
      const bool isHead = m->geom_bodyid[g.objid] == head;
      QCOMPARE(g.emission == BodyScene::kHoverEmission, isHead);
      lit += isHead;
    }
    QVERIFY(lit > 0);
    // pressed (a drag of the head begins): no hover while the button is down
    mouse(QEvent::MouseButtonPress, pos, Qt::LeftButton, Qt::LeftButton);
    QCOMPARE(s->hoverBody(), -1);
    mouse(QEvent::MouseMove, pos + QPointF(30, 0), Qt::NoButton, Qt::LeftButton);
    // a hover would be picked 40 ms (BodyView::kHoverMs) after the move: only a window shows none is
    QTest::qWait(100);
    QCOMPARE(s->hoverBody(), -1);
    // let go over the head: lit again
    mouse(QEvent::MouseMove, pos, Qt::NoButton, Qt::LeftButton);
    mouse(QEvent::MouseButtonRelease, pos, Qt::LeftButton, Qt::NoButton);
    QTRY_COMPARE(s->hoverBody(), head);
    // over the sky: nothing lit
    mouse(QEvent::MouseMove, QPointF(pos.x(), 3), Qt::NoButton, Qt::NoButton);
    QTRY_COMPARE(s->hoverBody(), -1);
    // back on the head, then the mouse leaves the view: cleared at once
    mouse(QEvent::MouseMove, pos, Qt::NoButton, Qt::NoButton);
    QTRY_COMPARE(s->hoverBody(), head);
    QEvent leave(QEvent::Leave);
    QCoreApplication::sendEvent(&view, &leave);
    QCOMPARE(s->hoverBody(), -1);
    QCOMPARE(hovered.last().at(0).toInt(), -1);
    s->update();
    for (int i = 0; i < s->scene()->ngeom; ++i) QVERIFY(s->scene()->geoms[i].emission != BodyScene::kHoverEmission);
  }

  // with the simulator's hand (the live robot picked) the hover lights the ghost's body, or the
  // edited one where the live body is in the same place (no ghost there)
  void theHandsHoverLightsTheLiveRobot() {
    auto s = naoScene();
    QVERIFY(s);
    const auto robot = nao();
    auto live = robot.rest_pose();
    live[robot.index_of("LShoulderPitch")] = -1.0;  // the live left arm raised
    s->setLive(live);
    s->setPickLive(true);
    const mjModel* m = s->model()->model();
    const auto lit = [&](int body, int from, int to) {
      int n = 0;
      for (int i = from; i < to; ++i) {
        const mjvGeom& g = s->scene()->geoms[i];
        n += g.objtype == mjOBJ_GEOM && g.objid >= 0 && m->geom_bodyid[g.objid] == body && g.emission == BodyScene::kHoverEmission;
      }
      return n;
    };
    const int hand = s->model()->body_id("LWrist"), head = s->model()->body_id("Head");
    s->setHoverBody(hand);
    s->update();
    QVERIFY(lit(hand, s->ghostBegin(), s->ghostEnd()) > 0);
    QCOMPARE(lit(hand, 0, s->ghostBegin()), 0);
    s->setHoverBody(head);  // the live head is where the edited one is
    s->update();
    QVERIFY(lit(head, 0, s->ghostBegin()) > 0);
    s->setPickLive(false);  // posing: the edited arm
    s->setHoverBody(hand);
    s->update();
    QVERIFY(lit(hand, 0, s->ghostBegin()) > 0);
    QCOMPARE(lit(hand, s->ghostBegin(), s->ghostEnd()), 0);
  }

  // connected to an idle robot the editor repaints nothing (in a window with an OpenGL view every
  // repaint is composed with OpenGL, on a software rasteriser a dear one): with OpenGL (under Xvfb)
  // the 3D view draws no frame; on the offscreen platform the window without it; either way no
  // widget paints but the latency figure when the round trip moves by a quarter
  void anIdleConnectedEditorRepaintsNothing() {
    if (!QFileInfo::exists(QStringLiteral(KME_SERVER_BINARY))) QSKIP("kme-server is not built");
    kme::testing::ServerProcess server({"--robot", "nao-rc", "--backend", "ideal"});
    QVERIFY2(server.ok(), server.first_line().c_str());
    BodyDock* dock = nullptr;
    std::unique_ptr<MainWindow> w;
    if (glWanted()) {
      w = editorWithView(&dock);
    } else {
      w = std::make_unique<MainWindow>();  // (Qt cannot compose an OpenGL widget offscreen)
      w->files()->askSave = [](const QString&) { return FileActions::Answer::discard; };
    }
    QVERIFY(w->files()->openPath(dataFile(QStringLiteral("motions/wave.kmotion"))));
    w->resize(1280, 800);
    w->show();
    QVERIFY(QTest::qWaitForWindowExposed(w.get()));
    w->connectTo(QStringLiteral("127.0.0.1"), server.port());
    QLabel* latency = w->connection()->latencyLabel();
    QVERIFY(waitFor([&] { return w->link()->isConnected() && latency->text().contains(QStringLiteral("round trip")); }, 10000));
    if (dock) QVERIFY(waitFor([&] { return dock->scene()->hasLive() && dock->view()->framesRendered() > 0; }, 10000));
    // the streams' first values in: the commanded pose (the sliders), the sensors, the stiffness
    QVERIFY(waitFor([&] {
      return w->controller()->sync()->robotKnown() && w->sensors()->updates() > 0 && !w->link()->stiffness().empty() &&
             std::isfinite(w->link()->stiffness().front());
    }, 10000));
    // and a measured pose after the sensors: the 3D view's ghost has the IMU's torso as well
    QSignalSpy measured(w->link(), &RobotLink::measuredPoseReceived);
    QVERIFY(waitFor([&] { return measured.count() > 0; }, 5000));
    // the first values' labels laid out and painted (nothing for 0.3 s: a slow build, e.g. with the
    // sanitizers, is still at it here), and the message cleared and painted, before the window watched
    PaintSpy settled;
    qApp->installEventFilter(&settled);
    QVERIFY(waitFor([&] {
      const qsizetype before = settled.painted.size() + settled.layouts;
      QTest::qWait(300);
      return settled.painted.size() + settled.layouts == before;
    }, 10000));
    w->statusBar()->clearMessage();
    w->statusBar()->update();  // (painted even when there was no message to clear)
    QVERIFY(waitFor([&] { return settled.painted.contains(w->statusBar()); }, 5000));
    qApp->removeEventFilter(&settled);
    PaintSpy spy;
    qApp->installEventFilter(&spy);
    const quint64 frames = dock ? dock->view()->framesRendered() : 0;
    // repainting nothing is no paint event coming: only a window shows it
    QTest::qWait(3000);
    qApp->removeEventFilter(&spy);
    if (dock) QCOMPARE(dock->view()->framesRendered(), frames);
    // (the latency's figure, and what is behind it: a new figure lays out nothing, so no panel or
    // dock repaints for it)
    for (qsizetype i = 0; i < spy.painted.size(); ++i) {
      const QPointer<QWidget>& p = spy.painted[i];
      const bool behindLatency = p && p->isAncestorOf(latency) &&
                                 QRect(latency->mapTo(p.data(), QPoint(0, 0)), latency->size()).contains(spy.rects[i]);
      QVERIFY2(p && (p == latency || behindLatency),
               qPrintable(QStringLiteral("%1 '%2' repainted %3x%4+%5+%6 while idle")
                              .arg(p ? p->metaObject()->className() : "?", p ? p->objectName() : QString())
                              .arg(spy.rects[i].width()).arg(spy.rects[i].height()).arg(spy.rects[i].x()).arg(spy.rects[i].y())));
    }
    QCOMPARE(spy.layouts, 0);  // nothing laid out again
    // and it is live: the robot moved by another client shows in the sliders
    const int hy = w->document()->robot().index_of("HeadYaw");
    kme::client::Connection mover;
    QVERIFY(mover.connect("127.0.0.1", server.port(), 3s) && mover.hello("mover"));
    QVERIFY(mover.take_control() && mover.stiffness_all(1));
    kme::PoseValues moved(w->document()->robot().size());
    moved[static_cast<std::size_t>(hy)] = 0.6;
    QVERIFY(mover.go_to(moved, 0.3));
    QVERIFY(waitFor([&] { return std::fabs(w->controller()->sync()->robotValue(hy) - 0.6) < 0.02; }, 5000));
    if (dock) QVERIFY(waitFor([&] { return std::fabs(dock->scene()->live().pose()[static_cast<std::size_t>(hy)] - 0.6) < 0.02; }, 5000));
  }

  void rendersTheRobotWithSoftwareOpenGL() {
    if (!glWanted()) QSKIP("set KME_EDITOR_GL=1 and run under Xvfb (ctest does: editor_body_gl_test)");
    BodyDock* dock = nullptr;
    auto w = editorWithView(&dock);
    QVERIFY(showAndDraw(*w, *dock));
    QImage image = dock->view()->grabFramebuffer();
    QVERIFY(!image.isNull());
    // the white robot in the middle, dark sky around it
    int bright = 0, dark = 0;
    for (int y = 0; y < image.height(); y += 4)
      for (int x = 0; x < image.width(); x += 4) {
        const QColor c = image.pixelColor(x, y);
        bright += c.lightness() > 200;
        dark += c.lightness() < 40;
      }
    const int samples = (image.width() / 4) * (image.height() / 4);
    QVERIFY2(bright > samples / 50, qPrintable(QStringLiteral("%1 bright of %2").arg(bright).arg(samples)));
    QVERIFY2(dark > samples / 10, qPrintable(QStringLiteral("%1 dark of %2").arg(dark).arg(samples)));
    // the ghost: blue where the live arm is
    auto live = w->document()->robot().rest_pose();
    live[w->document()->robot().index_of("LShoulderPitch")] = -1.2;
    dock->scene()->setLive(live);
    const quint64 frames = dock->view()->framesRendered();
    dock->view()->update();
    QVERIFY(waitFor([&] { return dock->view()->framesRendered() > frames; }, 5000));
    image = dock->view()->grabFramebuffer();
    int blue = 0;
    for (int y = 0; y < image.height(); y += 2)
      for (int x = 0; x < image.width(); x += 2) {
        const QColor c = image.pixelColor(x, y);
        blue += c.blue() > 120 && c.blue() > c.red() + 50 && c.blue() > c.green() + 20;
      }
    QVERIFY2(blue > 30, qPrintable(QStringLiteral("%1 blue pixels").arg(blue)));
    // frames on demand: an idle view draws nothing
    const quint64 idle = dock->view()->framesRendered();
    // drawing nothing is the count not changing: only a window shows it
    QTest::qWait(300);
    QCOMPARE(dock->view()->framesRendered(), idle);
    // floated and docked again (Qt makes the view a new OpenGL context each time), and resized
    // smaller: still the robot, not a black picture (MuJoCo's objects were the old context's)
    const auto brightShare = [&] {
      const QImage picture = dock->view()->grabFramebuffer();
      int lit = 0, all = 0;
      for (int y = 0; y < picture.height(); y += 4)
        for (int x = 0; x < picture.width(); x += 4, ++all) lit += picture.pixelColor(x, y).lightness() > 200;
      return all > 0 ? static_cast<double>(lit) / all : 0.0;
    };
    for (bool floating : {true, false}) {
      dock->setFloating(floating);
      if (floating) dock->resize(500, 400);
      const quint64 before = dock->view()->framesRendered();
      dock->view()->update();
      QVERIFY(waitFor([&] { return dock->view()->framesRendered() > before; }, 5000));
      QVERIFY2(brightShare() > 0.02, floating ? "floating: the 3D view is blank" : "docked again: the 3D view is blank");
    }
    // hidden and shown again (View > 3D View twice): a new frame, not a blank one
    dock->hide();
    QCoreApplication::processEvents();
    dock->show();
    const quint64 hidden = dock->view()->framesRendered();
    QVERIFY(waitFor([&] { return dock->view()->framesRendered() > hidden; }, 5000));
    QVERIFY2(brightShare() > 0.02, "shown again: the 3D view is blank");
  }

  // the picture is an OpenGL window's: the lines over it are painted into its frame, and the mouse
  // goes through it to the view (a hover as the window system delivers it: to the top-level window)
  void theWindowShowsTheLabelsAndLetsTheMouseThroughWithSoftwareOpenGL() {
    if (!glWanted()) QSKIP("set KME_EDITOR_GL=1 and run under Xvfb (ctest does: editor_body_gl_test)");
    BodyDock* dock = nullptr;
    auto w = editorWithView(&dock);
    QVERIFY(showAndDraw(*w, *dock));
    BodyView* view = dock->view();
    // the fall banner: red at the bottom middle of the frame
    const auto bannerRed = [&] {
      const QImage image = view->grabFramebuffer();
      int red = 0;
      for (int y = image.height() * 3 / 4; y < image.height(); ++y)
        for (int x = image.width() / 4; x < image.width() * 3 / 4; ++x) {
          const QColor c = image.pixelColor(x, y);
          red += c.red() > 150 && c.green() < 60 && c.blue() < 60;
        }
      return red;
    };
    QCOMPARE(bannerRed(), 0);
    view->setBanner(QStringLiteral("The robot fell"));
    QVERIFY2(bannerRed() > 500, qPrintable(QStringLiteral("%1 red pixels").arg(bannerRed())));
    view->setBanner({});
    QCOMPARE(bannerRed(), 0);
    // the info line: the frame's top left differs with it and without it
    const QString info = view->infoText();
    QVERIFY(!info.isEmpty());
    const QImage with = view->grabFramebuffer();
    view->setInfo({});
    const QImage without = view->grabFramebuffer();
    view->setInfo(info);
    int differ = 0;
    for (int y = 0; y < 40; ++y)
      for (int x = 0; x < 200; ++x) differ += with.pixel(x, y) != without.pixel(x, y);
    QVERIFY2(differ > 1000, qPrintable(QStringLiteral("%1 pixels differ").arg(differ)));
    // a mouse move over the head, delivered to the top-level window, reaches the view: its hover
    BodyScene* s = dock->scene();
    const int head = s->model()->body_id("Head");
    s->update();
    body::Vec3 middle = s->edited().body_position(head);
    middle[2] += 0.062;  // the middle of the head's sphere
    const QPointF at = project(*s, middle, view->aspect());
    const QPoint pos(static_cast<int>(at.x() * view->width()), static_cast<int>((1 - at.y()) * view->height()));
    QSignalSpy hovered(view, &BodyView::hoverChanged);
    QTest::mouseMove(w->windowHandle(), view->mapTo(w.get(), pos));
    QTRY_COMPARE(s->hoverBody(), head);
    QCOMPARE(hovered.last().at(0).toInt(), head);
    // what reaches the OpenGL window itself (a window system that does not let it through) is the
    // view's too: over the sky, then the head again
    QWindow* gl = view->glWindow();
    QVERIFY(gl);
    QTest::mouseMove(gl, QPoint(pos.x(), 3));
    QTRY_COMPARE(s->hoverBody(), -1);
    QTest::mouseMove(gl, pos);
    QTRY_COMPARE(s->hoverBody(), head);
  }
};

}  // namespace kme::editor::test

int main(int argc, char** argv) {
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM") && qEnvironmentVariable("KME_EDITOR_GL") != QLatin1String("1"))
    qputenv("QT_QPA_PLATFORM", "offscreen");
  QStandardPaths::setTestModeEnabled(true);
  QApplication app(argc, argv);
  QApplication::setApplicationName(QStringLiteral("kme-editor-body-test"));
  QApplication::setOrganizationName(QStringLiteral("kme-test"));
  QApplication::setStyle(QStyleFactory::create(QStringLiteral("Fusion")));
  kme::editor::test::BodyViewTest t;
  // without a GL display (the offscreen run), run every test but the rendering ones (...WithSoftwareOpenGL),
  // which editor_body_gl_test runs under Xvfb: no skipped test in either run
  if (argc == 1 && !kme::editor::test::glWanted()) {
    QStringList args{QString::fromLocal8Bit(argv[0])};
    const QMetaObject* meta = t.metaObject();
    for (int i = meta->methodOffset(); i < meta->methodCount(); ++i) {
      const QMetaMethod m = meta->method(i);
      const QString name = QString::fromLatin1(m.name());
      if (m.methodType() != QMetaMethod::Slot || m.access() != QMetaMethod::Private || m.parameterCount() != 0) continue;
      if (name.startsWith(QLatin1String("init")) || name.startsWith(QLatin1String("cleanup"))) continue;
      if (name.endsWith(QLatin1String("_data")) || name.endsWith(QLatin1String("WithSoftwareOpenGL"))) continue;
      args << name;
    }
    return QTest::qExec(&t, args);
  }
  return QTest::qExec(&t, argc, argv);
}

#include "body_view_test.moc"
