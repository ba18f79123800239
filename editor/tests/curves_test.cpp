// Offline: the curves view (what it plots is libkme's trajectory; key, handle and kind edits are one
// undo step each, a drag too), scrubbing without a robot, partial poses (store scope, unset
// cells), pose operations (mirror, copy a side, copy/paste between open files), the kind column.
#include <cmath>
#include <memory>

#include <QAction>
#include <QApplication>
#include <QClipboard>
#include <QComboBox>
#include <QFont>
#include <QListWidget>
#include <QMenu>
#include <QMimeData>
#include <QMouseEvent>
#include <QSettings>
#include <QTableView>
#include <QTest>
#include <QTimer>
#include <QUndoStack>

#include "curves_model.hpp"
#include "curves_view.hpp"
#include "document.hpp"
#include "file_actions.hpp"
#include "kme/formats/motion_file.hpp"
#include "kme/interpolation/trajectory.hpp"
#include "kme/transform.hpp"
#include "main_window.hpp"
#include "panels/curves_panel.hpp"
#include "panels/message_panel.hpp"
#include "panels/sequence_panel.hpp"
#include "panels/store_scope_button.hpp"
#include "pose_operations.hpp"
#include "pose_table_model.hpp"
#include "scrubber.hpp"
#include "curves_test_util.hpp"
#include "test_util.hpp"

namespace kme::editor::test {

namespace {
std::unique_ptr<MainWindow> window() {
  auto w = std::make_unique<MainWindow>();
  w->files()->askSave = [](const QString&) { return FileActions::Answer::discard; };
  w->resize(1500, 950);
  return w;
}

int joint(const MainWindow& w, const char* name) { return w.document()->robot().index_of(name); }

// a left-button drag from `from` through `steps` points to `to`
void dragMouse(QWidget* w, QPointF from, QPointF to, int steps = 8, Qt::KeyboardModifiers mods = Qt::NoModifier) {
  mouse(w, QEvent::MouseButtonPress, from, Qt::LeftButton, mods);
  for (int i = 1; i <= steps; ++i) mouse(w, QEvent::MouseMove, from + (to - from) * i / steps, Qt::LeftButton, mods);
  mouse(w, QEvent::MouseButtonRelease, to, Qt::NoButton, mods);
}

kme::Trajectory resolved(const Document& d, double scale = 1.0) {
  kme::ResolveOptions o;
  o.time_scale = scale;
  return kme::resolve(d.motion(), kme::joint_limits(d.robot()), o);
}

// triggers the entry `text` of the next popup menu
void chooseInNextMenu(const QString& text) {
  QTimer::singleShot(50, [text] {
    for (auto* w : QApplication::topLevelWidgets())
      if (auto* menu = qobject_cast<QMenu*>(w); menu && menu->isVisible()) {
        for (auto* a : menu->actions())
          if (a->text() == text) a->trigger();
        menu->close();
      }
  });
}
}  // namespace

class CurvesTest : public QObject {
  Q_OBJECT
 private slots:
  void init() {
    clearRecoveryDir();
    QSettings().remove(QStringLiteral("poseTable"));
  }

  // what is drawn is Trajectory::value, bit for bit, at every painted time (at two time scales)
  void plottedCurveIsTheResolvedTrajectory() {
    auto w = smoothWave();
    auto* view = w->curves()->view();
    for (double scale : {1.0, 2.0}) {
      view->setTimeScale(scale);
      view->grab();
      const auto traj = resolved(*w->document(), scale);
      const auto& shown = view->model().joints();
      QVERIFY(shown.size() >= 3);
      QCOMPARE(view->paintedCurves().size(), shown.size());
      std::vector<double> row(traj.joints());
      for (std::size_t i = 0; i < shown.size(); ++i) {
        const auto& line = view->paintedCurves()[i];
        QVERIFY(line.size() >= 500);  // about one sample per pixel
        for (const auto& p : line) {
          traj.value(p.x(), row);
          QCOMPARE(p.y(), row[shown[i]]);
        }
        QCOMPARE(line.back().x(), view->mapping().t1);
      }
      // keys sit on the curve at the poses' times
      for (const auto& k : view->model().keys()) {
        traj.value(k.time, row);
        QCOMPARE(k.value, row[k.joint]);
        QCOMPARE(k.time, k.pose == 0 ? 0.0 : traj.segment(k.pose - 1).end());
      }
    }
  }

  void stretchedSegmentNamesItsLimitingJoint() {
    auto w = smoothWave();
    const auto& model = w->curves()->view()->model();
    const auto seg = model.segment(0);
    QVERIFY(seg.stretched);
    QCOMPARE(seg.kind, kme::Interpolation::minimum_jerk);
    QCOMPARE(seg.limitingJoint, joint(*w, "RShoulderPitch"));
    QVERIFY(seg.end - seg.start > 0.4 * 1.4);
    QCOMPARE(seg.nominalEnd, 0.4);
    QVERIFY(!model.segment(1).stretched);
    // under the mouse, in words
    auto* view = w->curves()->view();
    const auto m = view->mapping();
    const QString text = view->describe(QPointF(m.x(0.5 * (seg.start + seg.end)), m.plot.center().y()));
    QVERIFY2(text.contains(QStringLiteral("RShoulderPitch would exceed its 8.27 rad/s")), qPrintable(text));
    QVERIFY2(text.contains(QStringLiteral("minimum-jerk, 0.40 s, plays 0.5")), qPrintable(text));
  }

  // a key dragged in value and time: one undo step, later keys stay, undo gives the motion back
  void keyDragIsOneUndoStep() {
    auto w = smoothWave();
    auto* doc = w->document();
    auto* view = w->curves()->view();
    const int rer = joint(*w, "RElbowRoll");
    view->setJoints({rer});
    view->grab();
    const kme::Motion before = doc->motion();
    const int steps = doc->undoStack()->count();
    const auto m = view->mapping();
    const int pose = 3;  // "wave in 1"
    const double t = view->model().keyTime(pose), v = view->model().keyValue(pose, rer);
    const double t4 = view->model().keyTime(pose + 1);
    const QPointF from = m.toScreen(t, v), to = m.toScreen(t + 0.1, v - 0.2);
    dragMouse(view, from, to, 12);
    QCOMPARE(doc->undoStack()->count(), steps + 1);
    QCOMPARE(doc->undoStack()->undoText(), QStringLiteral("Move key RElbowRoll of pose 4"));
    const auto& after = doc->motion();
    QVERIFY(std::abs(*after.poses[pose].values[rer] - (v - 0.2)) < 0.01);
    QVERIFY(std::abs(after.poses[pose].time - (before.poses[pose].time + 0.1)) < 0.01);
    QCOMPARE(after.poses[pose].time + after.poses[pose + 1].time, before.poses[pose].time + before.poses[pose + 1].time);
    QVERIFY(std::abs(view->model().keyTime(pose + 1) - t4) < 1e-9);  // the next key stays
    QCOMPARE(doc->currentRow(), pose);
    doc->undoStack()->undo();
    QVERIFY(doc->motion() == before);
    doc->undoStack()->redo();
    QCOMPARE(*doc->motion().poses[pose].values[rer], *after.poses[pose].values[rer]);

    // Shift: one axis (here mostly vertical: the time stays)
    const kme::Motion before2 = doc->motion();
    view->grab();
    const auto m2 = view->mapping();
    const QPointF k = m2.toScreen(view->model().keyTime(pose), view->model().keyValue(pose, rer));
    dragMouse(view, k, k + QPointF(4, 40), 6, Qt::ShiftModifier);
    QCOMPARE(doc->motion().poses[pose].time, before2.poses[pose].time);
    QVERIFY(*doc->motion().poses[pose].values[rer] < *before2.poses[pose].values[rer] - 0.05);
    // a click without moving is no edit
    const int count = doc->undoStack()->count();
    view->grab();
    const auto m3 = view->mapping();
    const QPointF k3 = m3.toScreen(view->model().keyTime(pose), view->model().keyValue(pose, rer));
    dragMouse(view, k3, k3, 1);
    QCOMPARE(doc->undoStack()->count(), count);
  }

  // a value beyond the joint's limits is clamped, the first pose never moves in time
  void keyDragClampsAndKeepsTheFirstPoseAtZero() {
    auto w = smoothWave();
    auto* doc = w->document();
    const auto& model = w->curves()->view()->model();
    const int rsp = joint(*w, "RShoulderPitch");
    auto changes = moveKey(doc->motion(), model, 0, rsp, 0.7, 9.0, true, true);
    QCOMPARE(changes.size(), std::size_t(1));
    QCOMPARE(*changes[0].second.values[rsp], doc->robot().joints[rsp].max);
    QCOMPARE(changes[0].second.time, doc->motion().poses[0].time);
    // the last pose: only its own time; a pose time never below the minimum
    const int last = doc->poseCount() - 1;
    changes = moveKey(doc->motion(), model, last, rsp, -5.0, 0.0, true, false);
    QCOMPARE(changes.size(), std::size_t(1));
    QCOMPARE(changes[0].second.time, minimumPoseTime);
    // RHipYawPitch shares LHipYawPitch's motor: its key moves the dominant, as the robot plays it
    const int rhyp = joint(*w, "RHipYawPitch"), lhyp = joint(*w, "LHipYawPitch");
    changes = moveKey(doc->motion(), model, 0, rhyp, 0.0, -0.3, false, true);
    QCOMPARE(*changes[0].second.values[lhyp], -0.3);
    QVERIFY(changes[0].second.values[rhyp] == doc->motion().poses[0].values[rhyp]);
  }

  // a Bezier handle dragged: explicit handles, the curve changes, one step; undo: default again
  void handleDragIsOneUndoStep() {
    auto w = smoothWave();
    auto* doc = w->document();
    auto* view = w->curves()->view();
    const int rer = joint(*w, "RElbowRoll");
    view->setJoints({rer});
    view->grab();
    const kme::Motion before = doc->motion();
    // the out handle of pose 6 ("wave in 2") is the default (hollow); pose 7 is the bezier one
    CurveHandle h;
    for (const auto& x : view->model().handles())
      if (x.pose == 5 && x.out) h = x;
    QCOMPARE(h.pose, 5);
    QVERIFY(!h.given);
    const double mid = 0.5 * (view->model().keyTime(5) + view->model().keyTime(6));
    const double valueBefore = view->model().value(rer, mid);
    const auto m = view->mapping();
    const int steps = doc->undoStack()->count();
    dragMouse(view, m.toScreen(h.time, h.value), m.toScreen(h.time + 0.05, h.value + 0.4), 10);
    QCOMPARE(doc->undoStack()->count(), steps + 1);
    const auto& given = doc->motion().poses[5].handles.at(rer);
    QVERIFY(given.has_value());
    QVERIFY(std::abs(given->out.dvalue - 0.4) < 0.02);
    QVERIFY(given->out.dt > 0);
    QVERIFY(std::abs(view->model().value(rer, mid) - valueBefore) > 0.01);
    // it draws where the libkme curve is shaped by it: the handle follows the mouse
    bool found = false;
    for (const auto& x : view->model().handles())
      if (x.pose == 5 && x.out) {
        found = x.given;
        QCOMPARE(x.value, x.keyValue + given->out.dvalue);
        QVERIFY(std::abs(x.time - (h.time + 0.05)) < 0.01);
      }
    QVERIFY(found);
    doc->undoStack()->undo();
    QVERIFY(doc->motion() == before);
  }

  // a segment's kind from the kind strip's menu: one undo step; the pose table shows it
  void kindFromTheCurvesAndTheTable() {
    auto w = smoothWave();
    auto* doc = w->document();
    auto* view = w->curves()->view();
    const auto m = view->mapping();
    const auto seg = view->model().segment(1);  // into pose 3, spline
    QCOMPARE(seg.kind, kme::Interpolation::spline);
    const int steps = doc->undoStack()->count();
    chooseInNextMenu(QStringLiteral("sine"));
    mouse(view, QEvent::MouseButtonPress, QPointF(m.x(0.5 * (seg.start + seg.end)), m.blocks.bottom() - 8));
    mouse(view, QEvent::MouseButtonRelease, QPointF(m.x(0.5 * (seg.start + seg.end)), m.blocks.bottom() - 8), Qt::NoButton);
    QCOMPARE(doc->motion().poses[2].interpolation, kme::Interpolation::sine);
    QCOMPARE(doc->undoStack()->count(), steps + 1);
    QCOMPARE(view->model().segment(1).kind, kme::Interpolation::sine);
    auto* model = w->sequence()->model();
    QCOMPARE(model->data(model->index(2, PoseTableModel::kindColumn)).toString(), QStringLiteral("sine"));
    // the table's kind column takes names and the combo box's numbers
    QVERIFY(model->setData(model->index(2, PoseTableModel::kindColumn), QStringLiteral("cubic")));
    QCOMPARE(doc->motion().poses[2].interpolation, kme::Interpolation::cubic);
    QVERIFY(model->setData(model->index(2, PoseTableModel::kindColumn), static_cast<int>(kme::Interpolation::bezier)));
    QCOMPARE(doc->motion().poses[2].interpolation, kme::Interpolation::bezier);
    QVERIFY(!model->setData(model->index(2, PoseTableModel::kindColumn), QStringLiteral("wobbly")));
    QCOMPARE(doc->undoStack()->count(), steps + 3);
    doc->undoStack()->undo();
    doc->undoStack()->undo();
    doc->undoStack()->undo();
    QCOMPARE(doc->motion().poses[2].interpolation, kme::Interpolation::spline);
    // the view's own editor of the column: a combo box of every kind
    auto* table = w->sequence()->table();
    table->edit(model->index(1, PoseTableModel::kindColumn));
    auto* box = table->findChild<QComboBox*>(QStringLiteral("kindEditor"));
    QVERIFY(box);
    QCOMPARE(box->count(), 6);
    QCOMPARE(box->currentText(), QStringLiteral("minimum-jerk"));
  }

  // offline, the playhead only moves the sliders (no undo step); unset joints keep their value
  void scrubOfflineShowsThePoseInTheSliders() {
    auto w = smoothWave();
    auto* doc = w->document();
    auto* view = w->curves()->view();
    const int lknee = joint(*w, "LKneePitch"), rer = joint(*w, "RElbowRoll");
    const int steps = doc->undoStack()->count();
    const auto m = view->mapping();
    const double t = view->model().keyTime(3) - 0.1;
    mouse(view, QEvent::MouseButtonPress, QPointF(m.x(t), m.ruler.center().y()));
    mouse(view, QEvent::MouseButtonRelease, QPointF(m.x(t), m.ruler.center().y()), Qt::NoButton);
    QVERIFY(std::abs(view->playhead() - t) < 0.01);
    const auto traj = resolved(*doc);
    std::vector<double> row(traj.joints());
    traj.value(view->playhead(), row);
    QCOMPARE(doc->jointValue(rer), row[rer]);
    QCOMPARE(doc->jointValue(lknee), row[lknee]);  // set by the first pose
    QCOMPARE(doc->undoStack()->count(), steps);
    QCOMPARE(w->curves()->scrubber()->gotosSent(), 0);
    // a motion whose poses leave a joint unset: its slider keeps the user's value
    doc->newMotion();
    doc->setJoint(lknee, 0.4);
    const int rarm = doc->robot().chain_index("RArm");
    w->storeScope()->setChosenChains({QStringLiteral("RArm")});
    doc->storePose();
    doc->setJoint(rer, 1.2);
    doc->storePose();
    QVERIFY(!doc->motion().poses[0].values[lknee]);
    doc->setJoint(lknee, 0.7);
    view->setPlayhead(0);
    mouse(view, QEvent::MouseButtonPress, QPointF(view->mapping().x(0.5), view->mapping().ruler.center().y()));
    mouse(view, QEvent::MouseButtonRelease, QPointF(view->mapping().x(0.5), view->mapping().ruler.center().y()), Qt::NoButton);
    QCOMPARE(doc->jointValue(lknee), 0.7);
    const auto pose = view->model().poseAt(0.5);
    QVERIFY(!pose[lknee]);
    for (int j : doc->robot().chains[rarm].joints) QVERIFY(pose[j]);
  }

  // Store / Insert / Update of one chain: the others unset (empty cells) or kept
  void partialPosesOfChosenChains() {
    auto w = window();
    auto* doc = w->document();
    const auto& robot = doc->robot();
    auto* scope = w->storeScope();
    QCOMPARE(scope->text(), QStringLiteral("Store: all joints ▾"));
    const int hy = robot.index_of("HeadYaw"), lsp = robot.index_of("LShoulderPitch");
    doc->storePose();
    QVERIFY(doc->motion().poses[0].complete());
    scope->setChosenChains({QStringLiteral("Head")});
    QCOMPARE(scope->text(), QStringLiteral("Store: Head ▾"));
    doc->setJoint(hy, 0.5);
    doc->storePose();
    const auto& p = doc->motion().poses[1];
    QVERIFY(p.values[hy] && *p.values[hy] == 0.5);
    QVERIFY(!p.values[lsp]);
    auto* model = w->sequence()->model();
    const int col = model->columnOf(lsp);
    QCOMPARE(model->data(model->index(1, col)).toString(), QString());
    QVERIFY(model->data(model->index(1, col), Qt::ToolTipRole).toString().contains(QStringLiteral("not set")));
    QVERIFY(model->data(model->index(1, col), Qt::BackgroundRole).isValid());
    // Update with the scope Head: the head takes the sliders, the arm stays as the pose has it
    doc->setCurrentRow(0);
    doc->setJoint(hy, -0.25);
    doc->setJoint(lsp, 0.9);
    const double before = *doc->motion().poses[0].values[lsp];
    doc->updatePose();
    QCOMPARE(*doc->motion().poses[0].values[hy], -0.25);
    QCOMPARE(*doc->motion().poses[0].values[lsp], before);
    // an emptied cell unsets a joint; typing a value sets it again; each one step
    const int steps = doc->undoStack()->count();
    QVERIFY(model->setData(model->index(0, model->columnOf(hy)), QString()));
    QVERIFY(!doc->motion().poses[0].values[hy]);
    QVERIFY(model->setData(model->index(0, model->columnOf(hy)), QStringLiteral("0.125")));
    QCOMPARE(*doc->motion().poses[0].values[hy], 0.125);
    QCOMPARE(doc->undoStack()->count(), steps + 2);
    // no chain chosen: nothing is stored, and the user is told
    scope->setChosenChains({});
    QCOMPARE(doc->storePose().isEmpty(), false);
    QCOMPARE(doc->poseCount(), 2);
    // stiff joints offline: every joint (the robot's stiffness is unknown)
    scope->setScope(StoreScopeButton::Scope::stiff);
    QVERIFY(scope->text().contains(QStringLiteral("offline: all")));
    doc->storePose();
    QVERIFY(doc->motion().poses[2].complete());
  }

  void mirrorAndCopySidesOfSelectedPoses() {
    auto w = smoothWave();
    auto* doc = w->document();
    const auto& robot = doc->robot();
    const kme::Motion before = doc->motion();
    auto* table = w->sequence()->table();
    auto select = [&](std::initializer_list<int> rows) {
      table->clearSelection();
      for (int r : rows)
        table->selectionModel()->select(table->model()->index(r, 0), QItemSelectionModel::Select | QItemSelectionModel::Rows);
    };
    select({1, 6});
    const int steps = doc->undoStack()->index();
    w->findChild<QAction*>(QStringLiteral("actionMirrorPoses"))->trigger();
    QCOMPARE(doc->undoStack()->index(), steps + 1);
    QCOMPARE(doc->undoStack()->undoText(), QStringLiteral("Mirror 2 poses"));
    const auto mirrored = kme::mirror(before, robot);
    for (int r = 0; r < doc->poseCount(); ++r) QVERIFY(doc->motion().poses[r] == (r == 1 || r == 6 ? mirrored : before).poses[r]);
    doc->undoStack()->undo();
    QVERIFY(doc->motion() == before);
    // the left side onto the right of pose 1 (the ready pose): every right joint is its partner's
    select({0});
    w->findChild<QAction*>(QStringLiteral("actionLeftToRight"))->trigger();
    const auto copied = kme::copy_side(before, robot, true);
    QVERIFY(doc->motion().poses[0] == copied.poses[0]);
    QCOMPARE(*doc->motion().poses[0].values[robot.index_of("RShoulderRoll")], -0.2);
    QVERIFY(doc->motion().poses[1] == before.poses[1]);
    w->findChild<QAction*>(QStringLiteral("actionRightToLeft"))->trigger();
    QCOMPARE(doc->undoStack()->index(), steps + 2);
    doc->undoStack()->undo();
    doc->undoStack()->undo();
    QVERIFY(doc->motion() == before);
    // nothing selected: said, nothing done
    table->clearSelection();
    doc->setCurrentRow(-1);
    QVERIFY(!w->poseOperations()->mirror({}).isEmpty());
    QCOMPARE(doc->undoStack()->index(), steps);
  }

  // the robot's stiffness stored in the selected poses (one undo step), shown in italics, cleared
  void storeAndClearPoseStiffness() {
    auto w = smoothWave();
    auto* doc = w->document();
    const kme::Motion before = doc->motion();
    const int steps = doc->undoStack()->count();
    // offline the robot's stiffness is not known: said, nothing done
    doc->setCurrentRow(1);
    w->findChild<QAction*>(QStringLiteral("actionStoreStiffness"))->trigger();
    QVERIFY2(w->messages()->text().contains(QStringLiteral("connect to the robot first")), qPrintable(w->messages()->text()));
    QCOMPARE(doc->undoStack()->count(), steps);
    // what the robot reports (NaN: not known) goes into the pose
    std::vector<double> stiffness(doc->robot().size(), std::nan(""));
    stiffness[2] = 0.25;
    stiffness[3] = 1.5;  // clamped
    QVERIFY(w->poseOperations()->storeStiffness({1}, stiffness).isEmpty());
    QCOMPARE(doc->undoStack()->count(), steps + 1);
    const auto& pose = doc->motion().poses[1];
    QVERIFY(pose.has_stiffness());
    QCOMPARE(*pose.stiffness[2], 0.25);
    QCOMPARE(*pose.stiffness[3], 1.0);
    QVERIFY(!pose.stiffness[0]);
    QVERIFY(doc->motion().poses[1].values == before.poses[1].values);
    auto* model = w->sequence()->model();
    const int column = model->columnOf(2);
    QVERIFY(column >= 0);
    QVERIFY(model->data(model->index(1, column), Qt::FontRole).value<QFont>().italic());
    QVERIFY(model->data(model->index(1, column), Qt::ToolTipRole).toString().contains(QStringLiteral("stiffness 0.25")));
    QVERIFY(!model->data(model->index(0, column), Qt::FontRole).value<QFont>().italic());
    // cleared, then both undone
    QVERIFY(w->poseOperations()->clearStiffness({1}).isEmpty());
    QVERIFY(!doc->motion().poses[1].has_stiffness());
    doc->undoStack()->undo();
    QVERIFY(doc->motion().poses[1].has_stiffness());
    doc->undoStack()->undo();
    QVERIFY(doc->motion() == before);
  }

  // copy in one open file, paste in another (of another robot: joints matched by name)
  void copyPastePosesBetweenOpenFiles() {
    auto a = smoothWave();
    auto b = window();
    QVERIFY(b->files()->chooseRobot(QStringLiteral("nao-v6")));
    b->document()->storePose();
    auto* table = a->sequence()->table();
    table->selectionModel()->select(table->model()->index(1, 0), QItemSelectionModel::ClearAndSelect | QItemSelectionModel::Rows);
    table->selectionModel()->select(table->model()->index(6, 0), QItemSelectionModel::Select | QItemSelectionModel::Rows);
    a->findChild<QAction*>(QStringLiteral("actionCopyPoses"))->trigger();
    const QMimeData* data = QApplication::clipboard()->mimeData();
    QVERIFY(data && data->hasFormat(QString::fromLatin1(posesMimeType)));
    QVERIFY(data->text().contains(QStringLiteral("\"kme-motion\"")));
    auto* doc = b->document();
    doc->setCurrentRow(0);
    const int steps = doc->undoStack()->count();
    b->findChild<QAction*>(QStringLiteral("actionPastePoses"))->trigger();
    QCOMPARE(doc->poseCount(), 3);
    QCOMPARE(doc->undoStack()->count(), steps + 1);
    QCOMPARE(doc->undoStack()->undoText(), QStringLiteral("Paste 2 poses"));
    QVERIFY2(b->messages()->text().contains(QStringLiteral("left out 1 joint(s) robot nao-v6 does not have: RHipYawPitch")),
             qPrintable(b->messages()->text()));
    const auto& src = a->document()->motion();
    const auto& v6 = doc->robot();
    const auto& rc = a->document()->robot();
    for (int k : {0, 1}) {
      const auto& pasted = doc->motion().poses[1 + k];
      const auto& orig = src.poses[k == 0 ? 1 : 6];
      QCOMPARE(pasted.name, orig.name);
      QCOMPARE(pasted.time, orig.time);
      QCOMPARE(pasted.interpolation, orig.interpolation);
      for (std::size_t j = 0; j < rc.size(); ++j) {
        const int there = v6.index_of(rc.joints[j].name);
        if (rc.joints[j].name == "RHipYawPitch") {  // the V6 has one motor for both: no such joint
          QCOMPARE(there, -1);
          continue;
        }
        QVERIFY(there >= 0);
        QVERIFY(pasted.values[there] == orig.values[j]);
        if (!orig.handles.empty()) QVERIFY(pasted.handles[there] == orig.handles[j]);
      }
    }
    // v6 joints nao-rc lacks stay unset
    QVERIFY(!doc->motion().poses[1].values[v6.index_of("LWristYaw")]);
    QCOMPARE(doc->currentRow(), 1);
    doc->undoStack()->undo();
    QCOMPARE(doc->poseCount(), 1);
    // text that is no KME document: said, nothing pasted
    QApplication::clipboard()->setText(QStringLiteral("hello"));
    QVERIFY(b->poseOperations()->paste().contains(QStringLiteral("no KME poses")));
    QCOMPARE(doc->poseCount(), 1);
  }

  // the scrubber's time rule: the farthest joint at approach x its limit, at least the floor
  void scrubSecondsKeepTheApproachSpeed() {
    kme::JointLimits limits;
    limits.vmax = {2.0, 4.0, 1.0};
    limits.min = {-9, -9, -9};
    limits.max = {9, 9, 9};
    const std::vector<double> robot = {0.0, 0.0, NAN};
    kme::PoseValues target = {1.0, 1.0, 5.0};
    QCOMPARE(scrubSeconds(robot, target, limits, 0.5, 0.1), 1.0);  // joint 0: 1 rad at 1 rad/s
    target[0] = std::nullopt;
    QCOMPARE(scrubSeconds(robot, target, limits, 0.5, 0.1), 0.5);
    QCOMPARE(scrubSeconds(robot, target, limits, 0.5, 2.0), 2.0);
  }
};

int runCurvesTests(int argc, char** argv) {
  CurvesTest t;
  return runTestClass(t, argc, argv);
}

}  // namespace kme::editor::test

#include "curves_test.moc"
