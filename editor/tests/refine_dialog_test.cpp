// editor_refine_test: Simulator ▸ Refine… in the main window (offscreen): kme refine on the open
// motion in a worker thread, the progress signal, the before/after summary and the curves; Apply is
// one undo step that one undo takes back exactly; Cancel ends a run at its next generation and the
// document is untouched until Apply. On the MuJoCo Nao (nao-rc): a lean that falls, which an ankle
// offset holds (the analysis test's fast case), in a few seconds.
#include <QAction>
#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QElapsedTimer>
#include <QLabel>
#include <QLineEdit>
#include <QMenu>
#include <QProgressBar>
#include <QPushButton>
#include <QSignalSpy>
#include <QSpinBox>
#include <QStandardPaths>
#include <QStyleFactory>
#include <QTest>
#include <QUndoStack>

#include "document.hpp"
#include "file_actions.hpp"
#include "kme/analysis/refine.hpp"
#include "main_window.hpp"
#include "refine/refine_curves.hpp"
#include "refine/refine_dialog.hpp"
#include "simulator_menu.hpp"
#include "test_util.hpp"

namespace kme::editor::test {
namespace {

QString leanFile() { return QStringLiteral(KME_EDITOR_TESTDATA "/lean-falls.kmotion"); }

std::unique_ptr<MainWindow> editor() {
  auto w = std::make_unique<MainWindow>();
  w->files()->askSave = [](const QString&) { return FileActions::Answer::discard; };
  installRefine(w.get());
  return w;
}

// Simulator ▸ Refine… on the window's motion: the dialog it opens
RefineDialog* openDialog(MainWindow* w) {
  auto* action = w->findChild<QAction*>(QStringLiteral("actionRefine"));
  if (!action || !w->simulator()->menu()->actions().contains(action)) return nullptr;
  action->trigger();
  return w->findChild<RefineDialog*>();
}

// the fast case: the ankles only, no times, 2 robots
void smallRun(RefineDialog* d, int budget) {
  d->budget()->setValue(budget);
  d->trials()->setValue(2);
  d->seed()->setValue(1);
  d->varyTime()->setChecked(false);
  d->joints()->setText(QStringLiteral("LAnklePitch, RAnklePitch"));
}

bool ended(RefineDialog* d, int ms = 60000) { return waitFor([d] { return !d->running() && d->report(); }, ms); }

}  // namespace

class RefineDialogTest : public QObject {
  Q_OBJECT
 private slots:
  void init() { clearRecoveryDir(); }

  // the defaults are the motion's own goal and start; a run improves the lean; Apply is one undo step
  void refinesTheLeanAndApplyIsOneUndoStep() {
    auto w = editor();
    QVERIFY(w->files()->openPath(leanFile()));
    Document* doc = w->document();
    const kme::Motion original = doc->motion();
    RefineDialog* d = openDialog(w.get());
    QVERIFY(d);
    QVERIFY(d->isVisible());
    QVERIFY2(d->goalChoice()->currentText().contains(QStringLiteral("stay-up")), qPrintable(d->goalChoice()->currentText()));
    QCOMPARE(d->startChoice()->currentText(), QStringLiteral("standing"));
    QVERIFY(!d->applyButton()->isEnabled());
    smallRun(d, 60);
    QSignalSpy progressed(d, &RefineDialog::progressed);
    QCOMPARE(d->start(), QString());
    QVERIFY(d->running());
    QVERIFY(!d->startButton()->isEnabled());
    QVERIFY(d->cancelButton()->isEnabled());
    QVERIFY(ended(d));
    // the progress advanced, generation by generation, up to the rollouts used
    QVERIFY(progressed.count() >= 2);
    QCOMPARE(progressed.first().at(0).toInt(), 1);
    QVERIFY(progressed.last().at(1).toLongLong() > progressed.first().at(1).toLongLong());
    const analysis::RefineReport& r = *d->report();
    QVERIFY2(r.error.empty(), r.error.c_str());
    QVERIFY(r.improved);
    QVERIFY(!r.cancelled);
    QCOMPARE(r.before.success_rate, 0.0);
    QCOMPARE(r.after.success_rate, 1.0);
    QCOMPARE(d->progress()->value(), static_cast<int>(r.rollouts));
    QVERIFY2(d->summary()->text().contains(QStringLiteral("Improved")), qPrintable(d->summary()->text()));
    QVERIFY(d->summary()->text().contains(QStringLiteral("AnklePitch (pose")));
    // the plot shows the joint that changed most, refined over the original
    QVERIFY(d->curves()->hasMotions());
    QVERIFY(d->jointChoice()->isEnabled());
    QVERIFY2(d->jointChoice()->currentText().contains(QStringLiteral("AnklePitch")), qPrintable(d->jointChoice()->currentText()));
    QVERIFY(d->curves()->original().motion() == original);
    QVERIFY(d->curves()->refined().motion() == r.motion);
    // nothing changed until Apply
    QVERIFY(doc->motion() == original);
    QVERIFY(d->applyButton()->isEnabled());
    const int steps = doc->undoStack()->count();
    QCOMPARE(d->apply(), QString());
    QVERIFY(!(doc->motion() == original));
    QCOMPARE(doc->motion().poses.size(), original.poses.size());
    for (std::size_t p = 0; p < original.poses.size(); ++p) QVERIFY(doc->motion().poses[p] == r.motion.poses[p]);
    QCOMPARE(doc->undoStack()->count(), steps + 1);
    QCOMPARE(doc->undoStack()->undoText(), QStringLiteral("Refine in Simulation"));
    // one undo restores the original exactly, redo the refined motion
    doc->undoStack()->undo();
    QVERIFY(doc->motion() == original);
    doc->undoStack()->redo();
    QVERIFY(doc->motion().poses == r.motion.poses);
    QVERIFY(waitFor([w = w.get()] { return !w->findChild<RefineDialog*>(); }));  // closed after Apply
  }

  // Cancel stops a long run at its next generation, with the best so far; the motion is untouched
  void cancelEndsTheRunPromptly() {
    auto w = editor();
    QVERIFY(w->files()->openPath(leanFile()));
    Document* doc = w->document();
    const kme::Motion original = doc->motion();
    RefineDialog* d = openDialog(w.get());
    QVERIFY(d);
    smallRun(d, 100000);
    QSignalSpy progressed(d, &RefineDialog::progressed);
    QCOMPARE(d->start(), QString());
    QVERIFY(waitFor([&] { return progressed.count() >= 1; }, 60000));
    QElapsedTimer timer;
    timer.start();
    d->cancelButton()->click();
    QVERIFY(!d->cancelButton()->isEnabled());
    QVERIFY(ended(d, 20000));
    QVERIFY2(timer.elapsed() < 10000, qPrintable(QString::number(timer.elapsed())));  // one generation: ~0.5 s
    const analysis::RefineReport& r = *d->report();
    QVERIFY2(r.error.empty(), r.error.c_str());
    QVERIFY(r.cancelled);
    QVERIFY(r.rollouts < 1000);
    QVERIFY2(d->status()->text().startsWith(QStringLiteral("Cancelled")), qPrintable(d->status()->text()));
    QVERIFY(d->progress()->value() < d->progress()->maximum());
    QVERIFY(doc->motion() == original);
    QVERIFY(d->startButton()->isEnabled());
    // a cancelled run's best is still there to apply (or says there is nothing)
    if (r.improved) {
      QCOMPARE(d->apply(), QString());
      QVERIFY(doc->motion().poses == r.motion.poses);
    } else {
      QVERIFY(!d->apply().isEmpty());
      QVERIFY(doc->motion() == original);
    }
  }

  // Discard while a run is in progress stops it, then closes; the motion as it was
  void discardDuringARunStopsItAndCloses() {
    auto w = editor();
    QVERIFY(w->files()->openPath(leanFile()));
    const kme::Motion original = w->document()->motion();
    RefineDialog* d = openDialog(w.get());
    QVERIFY(d);
    smallRun(d, 100000);
    QSignalSpy progressed(d, &RefineDialog::progressed);
    QCOMPARE(d->start(), QString());
    QVERIFY(waitFor([&] { return progressed.count() >= 1; }, 60000));
    d->discardButton()->click();
    QVERIFY(waitFor([w = w.get()] { return !w->findChild<RefineDialog*>(); }, 20000));
    QVERIFY(w->document()->motion() == original);
  }

  // bad input says what is wrong and runs nothing (or ends at once with the library's reason)
  void badInputIsSaid() {
    auto w = editor();
    QVERIFY(w->files()->openPath(leanFile()));
    RefineDialog* d = openDialog(w.get());
    QVERIFY(d);
    d->startChoice()->setCurrentText(QStringLiteral("sideways"));
    const QString why = d->start();
    QVERIFY2(why.contains(QStringLiteral("not a start")), qPrintable(why));
    QVERIFY(!d->running());
    QCOMPARE(d->status()->text(), why);
    d->startChoice()->setCurrentText(QStringLiteral("face-down@9"));
    QVERIFY(d->start().contains(QStringLiteral("1 to 3")));
    d->startChoice()->setCurrentText(QStringLiteral("standing"));
    smallRun(d, 60);
    d->joints()->setText(QStringLiteral("Tail"));
    QCOMPARE(d->start(), QString());
    QVERIFY(ended(d));
    QVERIFY2(d->status()->text().contains(QStringLiteral("'Tail' is not a joint")), qPrintable(d->status()->text()));
    QVERIFY(!d->applyButton()->isEnabled());
  }

};

// KME_REFINE_SCREENSHOT=FILE.png: the dialog after a short run on the front stand-up, grabbed
// (run under xvfb-run with QT_QPA_PLATFORM=xcb for the real look; docs/refine.md's picture). Not
// a test: main runs it only when asked, so no run of the suite skips anything
class RefineScreenshot : public QObject {
  Q_OBJECT
 private slots:
  void screenshot() {
    const QString path = qEnvironmentVariable("KME_REFINE_SCREENSHOT");
    auto w = editor();
    w->resize(1280, 800);
    w->show();
    QVERIFY(w->files()->openPath(dataFile(QStringLiteral("motions/stand-up-from-front.kmotion"))));
    RefineDialog* d = openDialog(w.get());
    QVERIFY(d);
    d->budget()->setValue(qEnvironmentVariableIntValue("KME_REFINE_BUDGET") > 0 ? qEnvironmentVariableIntValue("KME_REFINE_BUDGET") : 120);
    d->trials()->setValue(4);
    QCOMPARE(d->start(), QString());
    QVERIFY(ended(d, 170000));
    // the report's new text laid out before the grab (its layout requests are posted events)
    QCoreApplication::sendPostedEvents(nullptr, QEvent::LayoutRequest);
    QVERIFY(d->grab().save(path));
    if (!qEnvironmentVariableIsEmpty("KME_REFINE_SCREENSHOT_WINDOW")) {
      QVERIFY(w->grab().save(qEnvironmentVariable("KME_REFINE_SCREENSHOT_WINDOW")));
    }
  }
};

}  // namespace kme::editor::test

int main(int argc, char** argv) {
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
  QStandardPaths::setTestModeEnabled(true);
  QApplication app(argc, argv);
  QApplication::setApplicationName(QStringLiteral("kme-editor-refine-test"));
  QApplication::setOrganizationName(QStringLiteral("kme-test"));
  QApplication::setStyle(QStyleFactory::create(QStringLiteral("Fusion")));
  if (!qEnvironmentVariableIsEmpty("KME_REFINE_SCREENSHOT")) {
    kme::editor::test::RefineScreenshot shot;
    return QTest::qExec(&shot, argc, argv);
  }
  kme::editor::test::RefineDialogTest t;
  return QTest::qExec(&t, argc, argv);
}

#include "refine_dialog_test.moc"
