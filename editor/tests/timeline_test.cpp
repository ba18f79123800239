// Offline: the Curves view as the timeline (issue 25): the pose sequence as blocks on the curves'
// time axis (one per pose, the ease-in before pose 1 its own block at negative times), a click on
// a block selects its pose, a drag of its end retimes it in one undo step, and the findings lane
// merges what kme check finds into bars that name their kinds (no red wall over the curves).
#include <cmath>
#include <memory>

#include <QApplication>
#include <QMouseEvent>
#include <QSettings>
#include <QTest>
#include <QUndoStack>

#include "curves_lanes.hpp"
#include "curves_model.hpp"
#include "curves_view.hpp"
#include "document.hpp"
#include "file_actions.hpp"
#include "main_window.hpp"
#include "panels/curves_panel.hpp"
#include "curves_test_util.hpp"
#include "test_util.hpp"

namespace kme::editor::test {

namespace {
kme::Finding finding(kme::FindingKind kind, double start, double end, const char* message) {
  kme::Finding f;
  f.kind = kind;
  f.pose = 1;
  f.start = start;
  f.end = end;
  f.time = 0.5 * (start + end);
  f.message = message;
  return f;
}
}  // namespace

class TimelineTest : public QObject {
  Q_OBJECT
 private slots:
  void init() {
    clearRecoveryDir();
    QSettings().remove(QStringLiteral("poseTable"));
  }

  // a block per pose on the curves' axis; pose 1's is the ease-in, before 0, as long as its time
  void everyPoseIsABlockAndTheEaseInComesBeforePoseOne() {
    auto w = smoothWave();
    auto* view = w->curves()->view();
    const auto& model = view->model();
    const auto blocks = poseBlocks(model);
    QCOMPARE(static_cast<int>(blocks.size()), model.poseCount());
    const double first = w->document()->motion().poses[0].time;
    QVERIFY(first > 0);
    QVERIFY(blocks[0].easeIn());
    QCOMPARE(blocks[0].start, -first);
    QCOMPARE(blocks[0].end, 0.0);
    for (int k = 1; k < model.poseCount(); ++k) {
      QCOMPARE(blocks[k].pose, k);
      QCOMPARE(blocks[k].start, model.keyTime(k - 1));
      QCOMPARE(blocks[k].end, model.keyTime(k));
    }
    // the whole timeline, ease-in included, is in view once fitted
    const auto m = view->mapping();
    QVERIFY(m.t0 < -first);
    QVERIFY(m.t1 > model.duration());
    QVERIFY(blockDetail(model, blocks[0]).startsWith(QStringLiteral("ease-in ≥ ")));
    QVERIFY(blockTitle(model, blocks[2]).startsWith(QStringLiteral("3 ")));
    QVERIFY(blockDetail(model, blocks[2]).contains(QStringLiteral(" s · ")));
    // at time scale 2 the ease-in is twice as long, as the curves
    view->setTimeScale(2.0);
    QCOMPARE(poseBlocks(view->model())[0].start, -2 * first);
    view->setTimeScale(1.0);
    // the ease-in's block says what it is
    const QString text = view->describe(QPointF(m.x(-first / 2), m.blocks.top() + 6));
    QVERIFY2(text.contains(QStringLiteral("ease-in")), qPrintable(text));
  }

  // a click on a block selects its pose (the table and the sliders follow); a drag of its end
  // retimes the pose, later poses follow, one undo step
  void aBlockSelectsItsPoseAndItsEndRetimesIt() {
    auto w = smoothWave();
    auto* doc = w->document();
    auto* view = w->curves()->view();
    const auto m = view->mapping();
    const auto& model = view->model();
    const double mid = 0.5 * (model.keyTime(2) + model.keyTime(3));
    mouse(view, QEvent::MouseButtonPress, QPointF(m.x(mid), m.blocks.top() + 6));
    mouse(view, QEvent::MouseButtonRelease, QPointF(m.x(mid), m.blocks.top() + 6), Qt::NoButton);
    QCOMPARE(doc->currentRow(), 3);
    for (std::size_t j = 0; j < doc->pose().size(); ++j)
      if (doc->motion().poses[3].values[j]) QCOMPARE(doc->pose()[j], *doc->motion().poses[3].values[j]);

    const kme::Motion before = doc->motion();
    const int steps = doc->undoStack()->count();
    const double end2 = model.keyTime(2), end3 = model.keyTime(3);
    const QPointF from(m.x(end2), m.blocks.center().y());
    QCOMPARE(hitTest(model, m, from, view->playhead()).kind, CurvesHit::Kind::blockEdge);
    const QPointF to(m.x(end2 + 0.30), from.y());
    mouse(view, QEvent::MouseButtonPress, from);
    for (int i = 1; i <= 6; ++i) mouse(view, QEvent::MouseMove, from + (to - from) * i / 6);
    mouse(view, QEvent::MouseButtonRelease, to, Qt::NoButton);
    QCOMPARE(doc->undoStack()->count(), steps + 1);
    QVERIFY2(std::abs(doc->motion().poses[2].time - (before.poses[2].time + 0.30)) < 0.011,
             qPrintable(QStringLiteral("%1 -> %2, segment stretched %3").arg(before.poses[2].time).arg(doc->motion().poses[2].time).arg(model.segment(1).stretched)));
    QCOMPARE(doc->motion().poses[3].time, before.poses[3].time);  // later poses keep their times...
    QVERIFY(std::abs(view->model().keyTime(3) - (end3 + 0.30)) < 0.011);  // ... and move along
    doc->undoStack()->undo();
    QVERIFY(doc->motion() == before);
  }

  // overlapping findings are one bar naming their kinds; an apart one its own bar; a finding of no
  // time none; the lane's text lists the findings under the mouse
  void findingsMergeIntoBarsThatNameTheirKinds() {
    const auto m = CurvesMapping::layout(QSizeF(1000, 300), 0, 10, -1, 1);
    std::vector<kme::Finding> all{finding(kme::FindingKind::torque, 1.0, 2.0, "torque at RKneePitch"),
                                  finding(kme::FindingKind::torque, 1.5, 2.5, "torque at LKneePitch"),
                                  finding(kme::FindingKind::zmp, 2.4, 3.0, "ZMP outside the support"),
                                  finding(kme::FindingKind::balance, 6.0, 6.0, "balance margin"),
                                  finding(kme::FindingKind::limit, 8.0, 8.0, "over its limit")};
    all.push_back(finding(kme::FindingKind::collision, 4.0, 5.0, "no time"));
    all.back().pose = -1;
    const auto bars = findingBars(all, m);
    QCOMPARE(bars.size(), std::size_t(3));
    QCOMPARE(bars[0].kinds, QStringList({QStringLiteral("torque"), QStringLiteral("zmp")}));
    QCOMPARE(bars[0].findings.size(), std::size_t(3));
    QCOMPARE(bars[0].x0, m.x(1.0));
    QCOMPARE(bars[0].x1, m.x(3.0));
    QVERIFY(bars[1].x1 - bars[1].x0 >= 6.0);  // an instant, seen
    QCOMPARE(bars[2].kinds, QStringList({QStringLiteral("limit")}));
    const QString under = describeFindingsAt(all, m, m.x(1.7));
    QVERIFY(under.contains(QStringLiteral("RKneePitch")) && under.contains(QStringLiteral("LKneePitch")));
    QVERIFY(!under.contains(QStringLiteral("ZMP")));
    QVERIFY(describeFindingsAt(all, m, m.x(4.5)).isEmpty());
    // zoomed out so far that all of them touch: one bar
    const auto far = CurvesMapping::layout(QSizeF(200, 300), 0, 2000, -1, 1);
    QCOMPARE(findingBars(all, far).size(), std::size_t(1));
  }
};

int runTimelineTests(int argc, char** argv) {
  TimelineTest t;
  return runTestClass(t, argc, argv);
}

}  // namespace kme::editor::test

#include "timeline_test.moc"
