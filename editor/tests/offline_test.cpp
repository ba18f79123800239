// Offline: files, sequence edits through the UI actions, undo/redo, export, recovery, any robot.
#include <algorithm>
#include <memory>

#include <QAction>
#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFile>
#include <QLabel>
#include <QFileInfo>
#include <QMimeData>
#include <QPushButton>
#include <QHeaderView>
#include <QMenu>
#include <QScrollArea>
#include <QSettings>
#include <QToolButton>
#include <QSignalSpy>
#include <QSlider>
#include <QSpinBox>
#include <QWheelEvent>
#include <QStatusBar>
#include <QTableView>
#include <QTemporaryDir>
#include <QTest>
#include <QUndoCommand>
#include <QUndoStack>
#include <QDockWidget>
#include <QUndoStack>
#include <QUrl>

#include "document.hpp"
#include "file_actions.hpp"
#include "kme/formats/motion_file.hpp"
#include "kme/transform.hpp"
#include "kme/executor.hpp"
#include "main_window.hpp"
#include "panels/playback_panel.hpp"
#include "panels/status_label.hpp"
#include "panels/sync_bar.hpp"
#include "panels/connection_panel.hpp"
#include "panels/coupling_panel.hpp"
#include "panels/message_panel.hpp"
#include "panels/sequence_panel.hpp"
#include "panels/slider_panel.hpp"
#include "pose_table_model.hpp"
#include "joint_columns.hpp"
#include "recovery.hpp"
#include "robot_link.hpp"
#include "test_util.hpp"

namespace kme::editor::test {

namespace {
kme::Motion readFile(const QString& path, const kme::RobotDescription* robot = nullptr) {
  auto r = kme::read_motion_file(path.toStdString(), robot);
  return r.motion ? *r.motion : kme::Motion{};
}

QAction* action(MainWindow& w, const char* name) {
  auto* a = w.findChild<QAction*>(QStringLiteral("action") + QLatin1String(name));
  if (!a) qFatal("no action %s", name);
  return a;
}

void selectRow(MainWindow& w, int row) {
  auto* view = w.sequence()->table();
  view->selectionModel()->setCurrentIndex(view->model()->index(row, 0),
                                          QItemSelectionModel::ClearAndSelect | QItemSelectionModel::Rows);
}

std::unique_ptr<MainWindow> window() {
  auto w = std::make_unique<MainWindow>();
  w->files()->askSave = [](const QString&) { return FileActions::Answer::discard; };
  w->files()->askResampleStep = [](double suggested) { return std::optional<double>(suggested); };
  w->files()->showExportReport = [](const QString&, const QStringList&) {};  // (tests read Messages)
  return w;
}
}  // namespace

class OfflineTest : public QObject {
  Q_OBJECT
 private slots:
  void init() {
    clearRecoveryDir();
    QSettings().remove(QStringLiteral("poseTable"));  // every test starts with all columns
  }

  // a status text that changes (idle, playing, synced, differing) never moves a button or the
  // pose table under the user's next click (issue 25: the next click landed on the wrong row)
  void noStatusTextMovesAWidget() {
    auto w = window();
    w->resize(1280, 800);
    w->show();
    QVERIFY(QTest::qWaitForWindowExposed(w.get()));
    QVERIFY(w->files()->openPath(dataFile(QStringLiteral("motions/wave.kmotion"))));
    QTest::qWait(50);
    auto* table = w->sequence()->table();
    auto* play = w->findChild<QAction*>(QStringLiteral("actionPlay"));
    QVERIFY(play);
    const auto where = [&](QWidget* widget) { return widget->mapTo(w.get(), QPoint(0, 0)); };
    QWidget* sliders = w->sliders();
    const QPoint tableAt = where(table), slidersAt = where(sliders);
    const QSize tableSize = table->size();
    const QString longText = QStringLiteral("a status that says a great deal more than fits on its line, and then some more, "
                                            "so that a label growing with its text would wrap and push what is below it");
    for (QLabel* label : {static_cast<QLabel*>(w->playback()->stateLabel()), static_cast<QLabel*>(w->syncBar()->stateLabel())}) {
      const int height = label->height();
      static_cast<StatusLabel*>(label)->setStatus(longText);
      QTest::qWait(30);
      QCOMPARE(label->height(), height);
      QCOMPARE(label->toolTip(), longText);  // the whole of it, where a cut one can be read
      QCOMPARE(where(table), tableAt);
      QCOMPARE(table->size(), tableSize);
      QCOMPARE(where(sliders), slidersAt);
      static_cast<StatusLabel*>(label)->setStatus(QStringLiteral("short"));
      QTest::qWait(30);
      QCOMPARE(where(table), tableAt);
    }
  }

  // the connection's latency figure changes each second or so: it lays out nothing (a layout
  // request climbed to the main window, which repainted all its docks for it)
  void aNewLatencyFigureLaysOutNothing() {
    auto w = window();
    w->resize(1280, 800);
    w->show();
    QVERIFY(QTest::qWaitForWindowExposed(w.get()));
    QLabel* latency = w->connection()->latencyLabel();
    const QSize size = latency->size();
    struct LayoutRequests final : QObject {
      int count = 0;
      bool eventFilter(QObject*, QEvent* event) override {
        count += event->type() == QEvent::LayoutRequest;
        return false;
      }
    } requests;
    for (QWidget* p = latency->parentWidget(); p; p = p->parentWidget()) p->installEventFilter(&requests);
    // (the layouts of the window just shown done first: none for a moment)
    QVERIFY(waitFor([&] {
      const int before = requests.count;
      QTest::qWait(30);
      return requests.count == before;
    }));
    requests.count = 0;
    for (const double ms : {0.3, 12.5, 48213.7, -1.0, 0.04}) {
      emit w->link()->latencyChanged(ms);
      QCoreApplication::sendPostedEvents(nullptr, QEvent::LayoutRequest);
      QCoreApplication::processEvents();
    }
    QCOMPARE(latency->text(), QStringLiteral("0.04 ms round trip"));
    QCOMPARE(requests.count, 0);
    QCOMPARE(latency->size(), size);
  }

  void opensBundledMotions_data() {
    QTest::addColumn<QString>("file");
    QTest::newRow("wave") << dataFile(QStringLiteral("motions/wave.kmotion"));
    QTest::newRow("squat") << dataFile(QStringLiteral("motions/squat.kmotion"));
    QTest::newRow("bow") << dataFile(QStringLiteral("motions/bow.kmotion"));
    QTest::newRow("original editor-3-decimals.kme") << legacyFile(QStringLiteral("editor-3-decimals.kme"));
    QTest::newRow("original recorded-10hz.kme") << legacyFile(QStringLiteral("recorded-10hz.kme"));
    QTest::newRow("original script-written.kme") << legacyFile(QStringLiteral("script-written.kme"));
  }
  void opensBundledMotions() {
    QFETCH(QString, file);
    auto w = window();
    QVERIFY2(w->files()->openPath(file), qPrintable(w->messages()->text()));
    auto expected = readFile(file);
    QCOMPARE(w->document()->poseCount(), static_cast<int>(expected.poses.size()));
    QVERIFY(w->document()->poseCount() > 0);
    QCOMPARE(maxDifference(w->document()->motion(), expected), 0.0);
    QCOMPARE(w->sequence()->model()->rowCount(), w->document()->poseCount());
    QVERIFY(w->windowTitle().contains(QFileInfo(file).fileName()));
    QCOMPARE(w->sliders()->sliderCount(), 22);
    QVERIFY(!w->document()->isDirty());
    QCOMPARE(w->findChild<QSpinBox*>(QStringLiteral("port"))->value(), 50000);
  }

  void sequenceEditsThroughActionsAndUndo() {
    auto w = window();
    auto* doc = w->document();
    auto* spin = w->sliders()->spinBox(0);  // HeadYaw
    spin->setValue(0.25);
    action(*w, "Store")->trigger();
    QCOMPARE(doc->poseCount(), 1);
    QCOMPARE(*doc->motion().poses[0].values[0], 0.25);
    spin->setValue(-0.5);
    action(*w, "Store")->trigger();
    QCOMPARE(doc->poseCount(), 2);
    // selecting a row loads it into the sliders
    selectRow(*w, 0);
    QCOMPARE(doc->currentRow(), 0);
    QCOMPARE(doc->jointValue(0), 0.25);
    QCOMPARE(w->sliders()->slider(0)->value(), 250);
    spin->setValue(0.75);
    action(*w, "Insert")->trigger();  // after row 0
    QCOMPARE(doc->poseCount(), 3);
    QCOMPARE(*doc->motion().poses[1].values[0], 0.75);
    QCOMPARE(doc->currentRow(), 1);
    selectRow(*w, 2);
    spin->setValue(1.0);
    action(*w, "Update")->trigger();
    QCOMPARE(*doc->motion().poses[2].values[0], 1.0);
    // swap two selected rows
    auto* view = w->sequence()->table();
    selectRow(*w, 0);
    view->selectionModel()->select(view->model()->index(2, 0), QItemSelectionModel::Select | QItemSelectionModel::Rows);
    action(*w, "Swap")->trigger();
    QCOMPARE(*doc->motion().poses[0].values[0], 1.0);
    QCOMPARE(*doc->motion().poses[2].values[0], 0.25);
    selectRow(*w, 0);
    action(*w, "MoveDown")->trigger();
    QCOMPARE(*doc->motion().poses[1].values[0], 1.0);
    QCOMPARE(doc->currentRow(), 1);
    action(*w, "MoveUp")->trigger();
    QCOMPARE(*doc->motion().poses[0].values[0], 1.0);
    // name and time edited in place (what the table's editor does)
    auto* model = w->sequence()->model();
    QVERIFY(model->setData(model->index(1, PoseTableModel::nameColumn), QStringLiteral("middle")));
    QCOMPARE(doc->motion().poses[1].name, std::string("middle"));
    QVERIFY(model->setData(model->index(1, PoseTableModel::timeColumn), 2.5));
    QCOMPARE(doc->motion().poses[1].time, 2.5);
    QVERIFY(model->setData(model->index(1, PoseTableModel::firstJointColumn + 3), 0.125));
    QCOMPARE(*doc->motion().poses[1].values[3], 0.125);
    selectRow(*w, 2);
    action(*w, "Delete")->trigger();
    QCOMPARE(doc->poseCount(), 2);
    const kme::Motion final = doc->motion();
    QVERIFY(doc->isDirty());

    // undo everything, redo everything
    auto* undo = doc->undoStack();
    while (undo->canUndo()) action(*w, "Undo")->trigger();
    QCOMPARE(doc->poseCount(), 0);
    QVERIFY(!doc->isDirty());
    while (undo->canRedo()) action(*w, "Redo")->trigger();
    QVERIFY(doc->motion() == final);
    QCOMPARE(w->sequence()->model()->rowCount(), 2);
  }

  void sliderDragIsOneUndoStep() {
    auto w = window();
    auto* doc = w->document();
    const int j = doc->robot().index_of("LHipYawPitch");
    const int partner = doc->robot().index_of("RHipYawPitch");
    const double before = doc->jointValue(j);
    auto* slider = w->sliders()->slider(j);
    const int steps = doc->undoStack()->count();
    slider->setSliderDown(true);  // the mouse grabs the handle
    for (int i = 1; i <= 50; ++i) slider->setValue(-i * 10);
    slider->setSliderDown(false);
    QCOMPARE(doc->undoStack()->count(), steps + 1);
    QCOMPARE(doc->jointValue(j), -0.5);
    QCOMPARE(doc->jointValue(partner), -0.5);  // L/R HipYawPitch coupled by default
    QVERIFY(!w->sliders()->slider(partner)->isEnabled());
    doc->undoStack()->undo();
    QCOMPARE(doc->jointValue(j), before);
    QCOMPARE(doc->jointValue(partner), before);
    // a second drag is its own step
    slider->setSliderDown(true);
    slider->setValue(100);
    slider->setSliderDown(false);
    slider->setSliderDown(true);
    slider->setValue(200);
    slider->setSliderDown(false);
    QCOMPARE(doc->undoStack()->count(), steps + 2);
    // the mouse wheel over an unfocused slider scrolls the panel, it does not move the joint
    QCoreApplication::processEvents();
    const double now = doc->jointValue(j);
    QWheelEvent wheel(QPointF(5, 5), slider->mapToGlobal(QPointF(5, 5)), QPoint(), QPoint(0, 120), Qt::NoButton,
                      Qt::NoModifier, Qt::NoScrollPhase, false);
    QApplication::sendEvent(slider, &wheel);
    QCOMPARE(doc->jointValue(j), now);
  }

  void couplingDropDowns() {
    auto w = window();
    auto* doc = w->document();
    auto* kind = w->findChild<QComboBox*>(QStringLiteral("coupling_ShoulderRoll"));
    auto* dominant = w->findChild<QComboBox*>(QStringLiteral("dominant_ShoulderRoll"));
    QVERIFY(kind && dominant);
    QCOMPARE(w->findChild<QComboBox*>(QStringLiteral("coupling_HipYawPitch"))->currentText(), QStringLiteral("matching"));
    kind->setCurrentIndex(kind->findText(QStringLiteral("mirrored")));
    dominant->setCurrentIndex(1);  // right leads
    const int l = doc->robot().index_of("LShoulderRoll"), r = doc->robot().index_of("RShoulderRoll");
    w->sliders()->spinBox(r)->setValue(-0.3);
    QCOMPARE(doc->jointValue(l), 0.3);
    QVERIFY(!w->sliders()->spinBox(l)->isEnabled());
    doc->undoStack()->undo();  // the slider move
    doc->undoStack()->undo();  // right leads
    doc->undoStack()->undo();  // mirrored
    QCOMPARE(kind->currentText(), QStringLiteral("none"));
    QVERIFY(w->sliders()->spinBox(l)->isEnabled());
  }

  // couplings are chosen once: kept per user and robot across sessions; all of them in one click
  void couplingsAreKeptAndCoupleAllIsOneStep() {
    {
      auto w = window();
      auto* doc = w->document();
      const int steps = doc->undoStack()->count();
      w->couplings()->coupleAllButton()->click();
      QCOMPARE(doc->undoStack()->count(), steps + 1);  // one undo step
      for (int k = 0; k < w->couplings()->pairCount(); ++k)
        QVERIFY2(w->couplings()->kindBox(k)->currentText() != QLatin1String("none"),
                 qPrintable(w->couplings()->kindBox(k)->objectName()));
      // the mirror map decides: shoulder pitch matches, shoulder roll mirrors
      QCOMPARE(w->findChild<QComboBox*>(QStringLiteral("coupling_ShoulderPitch"))->currentText(), QStringLiteral("matching"));
      QCOMPARE(w->findChild<QComboBox*>(QStringLiteral("coupling_ShoulderRoll"))->currentText(), QStringLiteral("mirrored"));
      doc->undoStack()->undo();
      QCOMPARE(w->findChild<QComboBox*>(QStringLiteral("coupling_ShoulderRoll"))->currentText(), QStringLiteral("none"));
      auto* roll = w->findChild<QComboBox*>(QStringLiteral("coupling_ElbowRoll"));
      roll->setCurrentIndex(roll->findText(QStringLiteral("mirrored")));
    }
    // the next session (a new window) starts with them
    auto w = window();
    QCOMPARE(w->findChild<QComboBox*>(QStringLiteral("coupling_ElbowRoll"))->currentText(), QStringLiteral("mirrored"));
    QCOMPARE(w->findChild<QComboBox*>(QStringLiteral("coupling_ShoulderRoll"))->currentText(), QStringLiteral("none"));
    QCOMPARE(w->document()->undoStack()->count(), 0);  // restoring is no edit
  }

  // the dock layout is kept across a clean quit; View > Reset Layout brings the first one back
  void theLayoutIsKeptAndCanBeReset() {
    {
      auto w = window();
      w->resize(1280, 800);
      w->show();
      QVERIFY(QTest::qWaitForWindowExposed(w.get()));
      auto* curves = w->findChild<QDockWidget*>(QStringLiteral("curvesDock"));
      QVERIFY(curves && curves->isVisible());
      curves->hide();
      QVERIFY(w->close());
    }
    auto w = window();
    w->resize(1280, 800);
    w->show();
    QVERIFY(QTest::qWaitForWindowExposed(w.get()));
    auto* curves = w->findChild<QDockWidget*>(QStringLiteral("curvesDock"));
    QVERIFY2(!curves->isVisible(), "the hidden dock came back hidden");
    auto* messages = w->findChild<QDockWidget*>(QStringLiteral("messagesDock"));
    QVERIFY(messages);
    messages->setFloating(true);
    w->findChild<QAction*>(QStringLiteral("actionResetLayout"))->trigger();
    QVERIFY(curves->isVisible());
    QVERIFY2(!messages->isFloating(), "a floating dock is docked again");
    QVERIFY(!QSettings().contains(QStringLiteral("layout/docks")));
  }

  // a click on the selected row loads it into the sliders again: what the user looks at is what
  // Send to Robot sends
  void reclickingTheSelectedRowReloadsItIntoTheSliders() {
    auto w = window();
    w->resize(1280, 800);
    w->show();
    QVERIFY(QTest::qWaitForWindowExposed(w.get()));
    QVERIFY(w->files()->openPath(dataFile(QStringLiteral("motions/wave.kmotion"))));
    auto* doc = w->document();
    selectRow(*w, 1);
    const int j = doc->robot().index_of("RShoulderPitch");
    const double inRow = *doc->motion().poses[1].values[static_cast<std::size_t>(j)];
    QCOMPARE(doc->jointValue(j), inRow);
    doc->setJoint(j, inRow + 0.3);  // a slider edit: the sliders differ from the row
    QCOMPARE(doc->jointValue(j), inRow + 0.3);
    auto* table = w->sequence()->table();
    const QRect cell = table->visualRect(table->model()->index(1, PoseTableModel::nameColumn));
    QTest::mouseClick(table->viewport(), Qt::LeftButton, Qt::NoModifier, cell.center());
    QCOMPARE(doc->currentRow(), 1);
    QCOMPARE(doc->jointValue(j), inRow);
  }

  // Help > Keyboard shortcuts lists every shortcut there is, from the actions themselves
  void theShortcutListHasEveryShortcut() {
    auto w = window();
    const auto list = w->shortcutList();
    int withKeys = 0;
    for (QAction* a : w->findChildren<QAction*>()) withKeys += !a->shortcuts().isEmpty();
    QVERIFY(withKeys > 12);  // more than the twelve the old list had
    for (QAction* a : w->findChildren<QAction*>()) {
      if (a->shortcuts().isEmpty()) continue;
      const QString keys = a->shortcut().toString(QKeySequence::NativeText);
      const bool listed = std::any_of(list.begin(), list.end(), [&](const auto& row) { return row.second.contains(keys); });
      QVERIFY2(listed, qPrintable(a->text() + QStringLiteral(" ") + keys));
    }
  }

  // Help has the shortcuts, the documentation (the clone's README from a build) and About
  void helpLeadsToTheDocumentation() {
    auto w = window();
    for (const char* name : {"Shortcuts", "Documentation", "About"}) QVERIFY2(w->findChild<QAction*>(QStringLiteral("action") + QLatin1String(name)), name);
    const QString readme = MainWindow::documentationPath();
    QVERIFY2(readme.endsWith(QStringLiteral("/README.md")) && QFileInfo::exists(readme), qPrintable(readme));
    QFile file(readme);
    QVERIFY(file.open(QIODevice::ReadOnly));
    QVERIFY(file.readAll().contains("kme-editor"));
  }

  // a step with a long name keeps the Edit menu narrow: cut in the menu, whole in the tooltip
  void aLongUndoTextIsCutInTheMenu() {
    auto w = window();
    QVERIFY(w->files()->openPath(dataFile(QStringLiteral("motions/wave.kmotion"))));
    // (a step's text as a fix writes it: every joint it moved)
    w->document()->undoStack()->push(new QUndoCommand(QStringLiteral("fix: stretch ") + QString(300, QLatin1Char('x'))));
    auto* undo = w->findChild<QAction*>(QStringLiteral("actionUndo"));
    QVERIFY(undo);
    QVERIFY2(undo->text().size() <= 60, qPrintable(undo->text()));
    QVERIFY(undo->toolTip().size() > 60);
  }

  void keyboardShortcuts() {
    auto w = window();
    w->show();
    QVERIFY(QTest::qWaitForWindowActive(w.get()));
    QTest::keyClick(w.get(), Qt::Key_Return, Qt::ControlModifier);
    QCOMPARE(w->document()->poseCount(), 1);
    QTest::keyClick(w.get(), Qt::Key_I, Qt::ControlModifier);
    QCOMPARE(w->document()->poseCount(), 2);
    w->sliders()->spinBox(0)->setValue(0.4);
    QTest::keyClick(w.get(), Qt::Key_U, Qt::ControlModifier);
    QCOMPARE(*w->document()->motion().poses[w->document()->currentRow()].values[0], 0.4);
    QCOMPARE(action(*w, "Play")->shortcut(), QKeySequence(Qt::Key_F5));
    QCOMPARE(action(*w, "Step")->shortcut(), QKeySequence(Qt::Key_F6));
    QCOMPARE(action(*w, "Stop")->shortcut(), QKeySequence(Qt::Key_Escape));
    QVERIFY(!action(*w, "Capture")->shortcut().isEmpty());
  }

  void exportKmeAndReopen() {
    QTemporaryDir dir;
    auto w = window();
    QVERIFY(w->files()->openPath(dataFile(QStringLiteral("motions/wave.kmotion"))));
    const QString out = dir.filePath(QStringLiteral("wave.kme"));
    QVERIFY(w->files()->exportFile(FileActions::ExportKind::originalKme, out));
    auto w2 = window();
    QVERIFY(w2->files()->openPath(out));
    QVERIFY(maxDifference(w2->document()->motion(), w->document()->motion()) < 1e-6);
    QCOMPARE(w2->document()->robot().name, std::string("nao-rc"));
    // save as and re-open in the native format keeps names and times exactly
    QVERIFY(w->files()->saveTo(dir.filePath(QStringLiteral("copy.kmotion"))));
    QVERIFY(!w->document()->isDirty());
    auto copy = readFile(dir.filePath(QStringLiteral("copy.kmotion")));
    QVERIFY(copy == w->document()->motion());
  }

  // the original .kme export of a smooth motion asks for the resampling step and reports in its
  // own dialog what the file does not hold (the step, the deviation, the pose names)
  void exportKmeAsksTheStepAndReportsTheLoss() {
    QTemporaryDir dir;
    auto w = window();
    QVERIFY(w->files()->openPath(dataFile(QStringLiteral("motions/wave-smooth.kmotion"))));
    QVERIFY(!w->document()->motion().all_linear());
    double suggested = 0;
    w->files()->askResampleStep = [&](double s) {
      suggested = s;
      return std::optional<double>(0.4);
    };
    QString title;
    QStringList report;
    w->files()->showExportReport = [&](const QString& t, const QStringList& lines) {
      title = t;
      report = lines;
    };
    const QString out = dir.filePath(QStringLiteral("smooth.kme"));
    QVERIFY(w->files()->exportFile(FileActions::ExportKind::originalKme, out));
    QCOMPARE(suggested, 0.2);
    QCOMPARE(title, QStringLiteral("Export as original KME"));
    const QString all = report.join(QLatin1Char('\n'));
    QVERIFY2(all.contains(QStringLiteral("resampled every 400 ms")) && all.contains(QStringLiteral("largest deviation")), qPrintable(all));
    QVERIFY2(all.contains(QStringLiteral("does not hold the names")), qPrintable(all));
    // as kme convert --resample-ms 400 writes it: 8 poses became 10
    QCOMPARE(readFile(out, &w->document()->robot()).poses.size(), std::size_t{10});
    // cancelled: nothing written
    w->files()->askResampleStep = [](double) { return std::optional<double>(); };
    QVERIFY(!w->files()->exportFile(FileActions::ExportKind::originalKme, dir.filePath(QStringLiteral("not.kme"))));
    QVERIFY(!QFileInfo::exists(dir.filePath(QStringLiteral("not.kme"))));
  }

  // Save As into a format that holds less says what it lost in the dialog; Save again does not ask
  void saveAsAnotherFormatReportsTheLoss() {
    QTemporaryDir dir;
    auto w = window();
    QVERIFY(w->files()->openPath(dataFile(QStringLiteral("motions/wave.kmotion"))));
    const QString out = dir.filePath(QStringLiteral("wave.motion"));  // Webots: no pose names
    w->files()->askPath = [&](const QString&, const QString&, bool, const QString&) { return out; };
    QStringList report;
    int shown = 0;
    w->files()->showExportReport = [&](const QString&, const QStringList& lines) {
      report = lines;
      ++shown;
    };
    QVERIFY(w->files()->saveAs());
    QCOMPARE(shown, 1);
    QVERIFY2(report.join(QLatin1Char('\n')).contains(QStringLiteral("does not hold")), qPrintable(report.join(QLatin1Char('\n'))));
    QVERIFY(w->files()->save());  // the same file again: said in Messages only
    QCOMPARE(shown, 1);
  }

  // a Nao motion opened while the editor is on the OP3: the editor switches to the Nao and offers
  // the retarget; File > Retarget onto > op3 moves it there by the bundled map, a new motion
  void aMotionForAnotherRobotIsOfferedTheRetarget() {
    auto w = window();
    QVERIFY(w->files()->chooseRobot(QStringLiteral("op3")));
    QStringList lines;
    connect(w->files(), &FileActions::messageLines, w.get(), [&](const QStringList& l, bool) { lines << l; });
    QVERIFY(w->files()->openPath(dataFile(QStringLiteral("motions/wave.kmotion"))));
    QCOMPARE(QString::fromStdString(w->document()->robot().name), QStringLiteral("nao-rc"));
    QVERIFY2(lines.join(QLatin1Char('\n')).contains(QStringLiteral("wave.kmotion is a motion for nao-rc; the editor was on op3. "
                                                                   "File > Retarget onto > op3")),
             qPrintable(lines.join(QLatin1Char('\n'))));
    lines.clear();
    QVERIFY(w->files()->retargetOnto(QStringLiteral("op3")));
    QCOMPARE(QString::fromStdString(w->document()->robot().name), QStringLiteral("op3"));
    QCOMPARE(w->document()->motion().joints, w->document()->robot().joint_names());
    QCOMPARE(w->document()->poseCount(), 9);
    QVERIFY(w->document()->filePath().isEmpty());  // the Nao's file is not written over by Save
    QVERIFY(w->document()->isDirty());
    const QString all = lines.join(QLatin1Char('\n'));
    QVERIFY2(all.contains(QStringLiteral("nao-to-op3.map (bundled)")), qPrintable(all));
    QVERIFY2(all.contains(QStringLiteral("dropped (robot op3 has no such joint): LElbowYaw")), qPrintable(all));
    // a raised right arm on the Nao (ShoulderPitch below 90 deg) is one on the OP3 (r_sho_pitch above 0)
    const auto& op3 = w->document()->robot();
    bool raised = false;
    for (const auto& pose : w->document()->motion().poses)
      if (const auto& v = pose.values[static_cast<std::size_t>(op3.index_of("r_sho_pitch"))]; v && *v > 0.5) raised = true;
    QVERIFY(raised);
  }

  // a format that cannot hold the curves: the report says how far the file plays from the motion,
  // measured by reading it back (kme/formats/write_loss.hpp), at which joint and pose
  void saveAsReportsHowMuchTheFilePlaysDifferently() {
    QTemporaryDir dir;
    auto w = window();
    QVERIFY(w->files()->openPath(dataFile(QStringLiteral("motions/wave-smooth.kmotion"))));
    const QString out = dir.filePath(QStringLiteral("smooth.motion"));
    w->files()->askPath = [&](const QString&, const QString&, bool, const QString&) { return out; };
    QStringList report;
    w->files()->showExportReport = [&](const QString&, const QStringList& lines) { report = lines; };
    QVERIFY(w->files()->saveAs());
    const QString all = report.join(QLatin1Char('\n'));
    QVERIFY2(all.contains(QStringLiteral("smooth.motion (Webots motion) does not hold the motion exactly as it plays: up to ")),
             qPrintable(all));
    QVERIFY2(all.contains(QStringLiteral(" rad (")) && all.contains(QStringLiteral(" at pose ")), qPrintable(all));
  }

  // File > Export > for the executor: the .kmx kme compile writes, loaded by the executor itself
  void exportForTheExecutor() {
    auto w = window();
    QVERIFY(w->files()->openPath(dataFile(QStringLiteral("motions/wave.kmotion"))));
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("wave.kmx"));
    QVERIFY2(w->files()->exportExecutor(path), qPrintable(w->messages()->text()));
    kme::exec::Executor ex(w->document()->robot().size());
    std::string error;
    QVERIFY2(ex.load_file("wave", path.toStdString(), &error), error.c_str());
    QCOMPARE(ex.pose_count(0), static_cast<std::size_t>(w->document()->poseCount()));
    QVERIFY(w->findChild<QAction*>(QStringLiteral("actionExportExecutor")));
  }

  void mirroredAndTimeScaledExport() {
    QTemporaryDir dir;
    auto w = window();
    QVERIFY(w->files()->openPath(dataFile(QStringLiteral("motions/wave.kmotion"))));
    const auto& robot = w->document()->robot();
    const auto expected = kme::mirror(w->document()->motion(), robot);
    QVERIFY(w->files()->exportFile(FileActions::ExportKind::mirrored, dir.filePath(QStringLiteral("m.kmotion"))));
    QVERIFY(readFile(dir.filePath(QStringLiteral("m.kmotion"))) == expected);
    QVERIFY(w->files()->exportFile(FileActions::ExportKind::mirrored, dir.filePath(QStringLiteral("m.kme"))));
    QVERIFY(maxDifference(readFile(dir.filePath(QStringLiteral("m.kme")), &robot), expected) < 1e-6);
    // scaled times written into the file, or the nominal ones
    w->files()->askTimeScale = [](double) { return std::optional<double>(2.0); };
    QVERIFY(w->files()->exportFile(FileActions::ExportKind::timeScaled, dir.filePath(QStringLiteral("s.kme"))));
    auto scaled = readFile(dir.filePath(QStringLiteral("s.kme")), &robot);
    QVERIFY(maxDifference(scaled, kme::scale_time(w->document()->motion(), 2.0)) < 1e-6);
    QVERIFY(w->files()->exportFile(FileActions::ExportKind::timeScaled, dir.filePath(QStringLiteral("n.kme")), 1.0));
    QVERIFY(maxDifference(readFile(dir.filePath(QStringLiteral("n.kme")), &robot), w->document()->motion()) < 1e-6);
    QVERIFY(!w->document()->isDirty());  // exporting leaves the document as it is
  }

  void recoversAfterCrash() {
    auto crashed = window();
    QVERIFY(crashed->files()->openPath(dataFile(QStringLiteral("motions/wave.kmotion"))));
    crashed->document()->setAutosaveInterval(50);
    action(*crashed, "Store")->trigger();
    const kme::Motion unsaved = crashed->document()->motion();
    QVERIFY(waitFor([&] { return crashed->document()->recovery().hasAutosave(); }, 3000));
    QVERIFY(QFile::exists(crashed->document()->recovery().sessionMotionFile()));
    crashed->document()->recovery().abandon();  // the process "dies": files stay, the lock goes
    crashed.reset();

    auto w = window();
    QVERIFY(w->messages()->recoveryOffered());
    QVERIFY(w->messages()->findChild<QLabel*>() != nullptr);
    w->messages()->recoverButton()->click();
    QVERIFY(w->document()->motion() == unsaved);
    QVERIFY(w->document()->isDirty());
    QCOMPARE(QFileInfo(w->document()->filePath()).fileName(), QStringLiteral("wave.kmotion"));
    QVERIFY(!w->messages()->recoveryOffered());
    QVERIFY(w->messages()->text().contains(QStringLiteral("Recovered")));
    // the recovered work is this session's now: a third editor is not offered it
    auto third = window();
    QVERIFY(!third->messages()->recoveryOffered());
  }

  void anyRobot() {
    QTemporaryDir dir;
    auto w = window();
    QVERIFY(w->files()->chooseRobot(writeArmRobot(dir)));
    QCOMPARE(w->document()->robot().size(), std::size_t(6));
    QCOMPARE(w->sliders()->sliderCount(), 6);
    QCOMPARE(w->sliders()->findChildren<QSlider*>().size(), 6);
    QCOMPARE(w->couplings()->pairCount(), 0);
    action(*w, "Store")->trigger();
    QCOMPARE(w->document()->motion().poses[0].values.size(), std::size_t(6));
    QCOMPARE(w->sequence()->model()->columnCount(), PoseTableModel::firstJointColumn + 6);
    for (const char* name : {"nao-academics", "nao-v6", "nao-rc"}) {
      QVERIFY(w->files()->chooseRobot(QLatin1String(name)));
      auto found = kme::find_robot(name);
      QCOMPARE(w->sliders()->sliderCount(), static_cast<int>(found.robot->size()));
    }
    // the slider area scrolls instead of growing the window
    QVERIFY(w->sliders()->findChild<QScrollArea*>() != nullptr);
  }

  void badFileShowsDiagnostics() {
    QTemporaryDir dir;
    const QString bad = dir.filePath(QStringLiteral("bad.kme"));
    QFile f(bad);
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write("play%1%2%oops\n");
    f.close();
    auto w = window();
    QVERIFY(!w->files()->openPath(bad));
    const QString text = w->messages()->text();
    QVERIFY2(text.contains(QStringLiteral("bad.kme:1")), qPrintable(text));
    QVERIFY(w->statusBar()->currentMessage().contains(QStringLiteral("Cannot open bad.kme")));
    QCOMPARE(w->document()->poseCount(), 0);
  }

  void unsavedChangesPrompt() {
    QTemporaryDir dir;
    auto w = window();
    action(*w, "Store")->trigger();
    int asked = 0;
    w->files()->askSave = [&](const QString&) {
      ++asked;
      return FileActions::Answer::cancel;
    };
    QVERIFY(!w->files()->openPath(dataFile(QStringLiteral("motions/bow.kmotion"))));
    QCOMPARE(asked, 1);
    QCOMPARE(w->document()->poseCount(), 1);
    w->files()->askSave = [](const QString&) { return FileActions::Answer::save; };
    w->files()->askPath = [&](const QString&, const QString&, bool, const QString&) { return dir.filePath(QStringLiteral("kept")); };
    QVERIFY(w->files()->openPath(dataFile(QStringLiteral("motions/bow.kmotion"))));
    QVERIFY(QFile::exists(dir.filePath(QStringLiteral("kept.kmotion"))));
    QCOMPARE(readFile(dir.filePath(QStringLiteral("kept.kmotion"))).poses.size(), std::size_t(1));
  }

  void aMotionFromAFormatKmeOnlyReadsIsSavedAsAKmotionBesideIt() {
    QTemporaryDir dir;
    const QString pos = dir.filePath(QStringLiteral("getup.mof"));
    {
      QFile f(pos);
      QVERIFY(f.open(QIODevice::WriteOnly));
      // B-Human (KME reads it only): 26 angles in degrees, Int 1 (linear), then ms
      const QByteArray row = "0 0 90 10 0 0 0 0 90 -10 0 0 0 0 0 0 -25 50 -25 0 0 0 -25 50 -25 0 1 ";
      f.write("motion_id = getup\nlabel start\n" + row + "800\n" + row + "500\n" + row + "500\n");
    }
    auto w = window();
    QVERIFY(w->files()->openPath(pos));
    QString suggested;
    w->files()->askPath = [&](const QString&, const QString&, bool save, const QString& suggestion) {
      suggested = suggestion;
      return save ? suggestion : QString();
    };
    QVERIFY(w->files()->save());  // Save, not Save As: it cannot write a .pos, so it asks
    QCOMPARE(suggested, dir.filePath(QStringLiteral("getup.kmotion")));
    QVERIFY(QFile::exists(dir.filePath(QStringLiteral("getup.kmotion"))));
    QCOMPARE(readFile(dir.filePath(QStringLiteral("getup.kmotion"))).poses.size(), std::size_t(3));
  }

  void aFileOfSeveralMotionsAsksWhichOneToOpen() {
    const QString file = QStringLiteral(KME_FIXTURES_DIR "/foreign/two-motions.yaml");
    auto w = window();
    QStringList offered;
    w->files()->askMotion = [&](const QString&, const QStringList& motions) {
      offered = motions;
      return QString();  // cancelled: nothing opened
    };
    QVERIFY(!w->files()->openPath(file));
    QCOMPARE(offered, (QStringList{QStringLiteral("wave"), QStringLiteral("reach")}));
    QCOMPARE(w->document()->poseCount(), 0);
    w->files()->askMotion = [&](const QString&, const QStringList&) { return QStringLiteral("wave"); };
    QVERIFY(w->files()->openPath(file));
    QCOMPARE(w->document()->poseCount(), 3);
    QCOMPARE(w->document()->motionInFile(), QStringLiteral("wave"));
  }

  // Save writes the motion back into the file it was one of, the others kept as they were
  void saveWritesOneMotionBackIntoAFileOfSeveral() {
    QTemporaryDir dir;
    const QString file = dir.filePath(QStringLiteral("robot_motions.yaml"));
    QVERIFY(QFile::copy(QStringLiteral(KME_FIXTURES_DIR "/foreign/two-motions.yaml"), file));
    QFile::setPermissions(file, QFile::ReadOwner | QFile::WriteOwner);
    const auto text = [&] {
      QFile f(file);
      f.open(QIODevice::ReadOnly);
      return QString::fromUtf8(f.readAll());
    };
    const QString reach = text().mid(text().indexOf(QStringLiteral("      reach:")));
    auto w = window();
    w->files()->askMotion = [&](const QString&, const QStringList&) { return QStringLiteral("wave"); };
    QVERIFY(w->files()->openPath(file));
    QVERIFY(w->document()->savesInPlace());
    QVERIFY(w->document()->retimePose(0, 1.5).isEmpty());
    bool askedForPath = false;
    w->files()->askPath = [&](const QString&, const QString&, bool, const QString&) {
      askedForPath = true;
      return QString();
    };
    QVERIFY(w->files()->save());
    QVERIFY(!askedForPath);  // Save, not Save As
    QVERIFY(!w->document()->isDirty());
    QVERIFY2(text().contains(QStringLiteral("times_from_start: [1.5, 2.7, 4.2]")), qPrintable(text()));
    QVERIFY(text().endsWith(reach));
    QCOMPARE(w->document()->filePath(), QFileInfo(file).absoluteFilePath());
  }

  // a B-Human get-up is saved back into its keyframeMotionEngine.cfg: the keyframe rewritten in place
  void saveWritesABHumanMotionBackInPlace() {
    QTemporaryDir dir;
    const QString file = dir.filePath(QStringLiteral("keyframeMotionEngine.cfg"));
    QVERIFY(QFile::copy(QStringLiteral(KME_FIXTURES_DIR "/foreign/get-ups.cfg"), file));
    QFile::setPermissions(file, QFile::ReadOwner | QFile::WriteOwner);
    auto w = window();
    w->files()->askMotion = [&](const QString&, const QStringList&) { return QStringLiteral("back"); };
    QVERIFY(w->files()->openPath(file));
    QVERIFY(w->document()->savesInPlace());
    QVERIFY(w->document()->retimePose(0, 0.5).isEmpty());
    w->files()->askPath = [&](const QString&, const QString&, bool, const QString&) { return QString(); };
    QVERIFY(w->files()->save());
    QVERIFY(!w->document()->isDirty());
    QFile f(file);
    QVERIFY(f.open(QIODevice::ReadOnly));
    const QString now = QString::fromUtf8(f.readAll());
    QVERIFY2(now.contains(QStringLiteral("        duration = 500;\n        interpolationType = Default;")), qPrintable(now));
    QVERIFY(now.contains(QStringLiteral("duration = 600;")));
  }

  void dropAFileToOpenIt() {
    auto w = window();
    QMimeData mime;
    mime.setUrls({QUrl::fromLocalFile(dataFile(QStringLiteral("motions/squat.kmotion")))});
    QDragEnterEvent enter(QPoint(10, 10), Qt::CopyAction, &mime, Qt::LeftButton, Qt::NoModifier);
    QApplication::sendEvent(w.get(), &enter);
    QVERIFY(enter.isAccepted());
    QDropEvent drop(QPointF(10, 10), Qt::CopyAction, &mime, Qt::LeftButton, Qt::NoModifier);
    QApplication::sendEvent(w.get(), &drop);
    QCOMPARE(QFileInfo(w->document()->filePath()).fileName(), QStringLiteral("squat.kmotion"));
    // an .xml: a robot description chooses the robot, an FC Portugal slot behavior opens as a motion
    const auto dropFile = [&](const QString& file) {
      QMimeData m;
      m.setUrls({QUrl::fromLocalFile(file)});
      QDragEnterEvent e(QPoint(10, 10), Qt::CopyAction, &m, Qt::LeftButton, Qt::NoModifier);
      QApplication::sendEvent(w.get(), &e);
      QVERIFY(e.isAccepted());
      QDropEvent d(QPointF(10, 10), Qt::CopyAction, &m, Qt::LeftButton, Qt::NoModifier);
      QApplication::sendEvent(w.get(), &d);
    };
    w->files()->askSave = [](const QString&) { return FileActions::Answer::discard; };
    dropFile(QStringLiteral(KME_DATA_DIR "/robots/nao-academics.robot.xml"));
    QCOMPARE(w->document()->robot().name, std::string("nao-academics"));
    dropFile(QStringLiteral(KME_FIXTURES_DIR "/foreign/crouch.xml"));
    QCOMPARE(QFileInfo(w->document()->filePath()).fileName(), QStringLiteral("crouch.xml"));
    QCOMPARE(w->document()->poseCount(), 3);
  }

  void recentFiles() {
    auto w = window();
    QVERIFY(w->files()->openPath(dataFile(QStringLiteral("motions/bow.kmotion"))));
    QVERIFY(w->files()->openPath(dataFile(QStringLiteral("motions/wave.kmotion"))));
    auto recent = w->files()->recentFiles();
    QVERIFY(recent.size() >= 2);
    QCOMPARE(QFileInfo(recent[0]).fileName(), QStringLiteral("wave.kmotion"));
    QCOMPARE(QFileInfo(recent[1]).fileName(), QStringLiteral("bow.kmotion"));
  }

  // issue 7: only joints the user moves go to the robot; a pose the sliders show (a table row, a
  // capture, its undo) is never sent
  void slidersMovedOrLoaded() {
    auto w = window();
    auto* doc = w->document();
    QSignalSpy moved(doc, &Document::jointsMoved);
    QSignalSpy loaded(doc, &Document::jointsLoaded);
    const int yaw = doc->robot().index_of("HeadYaw");
    doc->setJoint(yaw, 0.3);
    QCOMPARE(moved.count(), 1);
    QCOMPARE(moved.takeFirst().at(0).value<std::vector<int>>(), std::vector<int>{yaw});
    // a coupled pair moves together: both joints, nothing else
    const int lhyp = doc->robot().index_of("LHipYawPitch"), rhyp = doc->robot().index_of("RHipYawPitch");
    doc->setJoint(lhyp, -0.2);
    QCOMPARE(moved.count(), 1);
    auto pair = moved.takeFirst().at(0).value<std::vector<int>>();
    std::sort(pair.begin(), pair.end());
    QCOMPARE(pair, (std::vector<int>{std::min(lhyp, rhyp), std::max(lhyp, rhyp)}));

    auto whole = doc->pose();
    for (double& v : whole) v = v * 0.5 + 0.05;
    doc->setPose(whole, QStringLiteral("Capture pose"));  // a captured pose: shown, not sent
    doc->undoStack()->undo();
    doc->storePose();  // selects the new row, which loads it
    doc->loadPoseIntoSliders(0);
    QCOMPARE(moved.count(), 0);
    QCOMPARE(loaded.count(), 4);
    doc->undoStack()->undo();  // the store
    doc->undoStack()->undo();  // the hip drag: it moves back, as the user asked
    QCOMPARE(moved.count(), 1);
  }

  // issue 7: the user picks and orders the joint columns (remembered per robot), and the joints
  // that move stand out
  void poseTableColumnsArePickedOrderedAndRemembered() {
    auto w = window();
    QVERIFY(w->files()->openPath(dataFile(QStringLiteral("motions/wave.kmotion"))));
    auto* doc = w->document();
    auto* model = w->sequence()->model();
    auto* columns = model->columns();
    const auto& robot = doc->robot();
    const int rsp = robot.index_of("RShoulderPitch"), rer = robot.index_of("RElbowRoll"), knee = robot.index_of("LKneePitch");
    QCOMPARE(model->columnCount(), PoseTableModel::firstJointColumn + static_cast<int>(robot.size()));
    QCOMPARE(model->jointOf(PoseTableModel::firstJointColumn), 0);  // wire order at first

    // the joints that move: bold, tinted headers; the values a pose changes: tinted cells
    QVERIFY(columns->moves(rsp));
    QVERIFY(!columns->moves(knee));
    QVERIFY(model->headerData(model->columnOf(rsp), Qt::Horizontal, Qt::FontRole).value<QFont>().bold());
    QVERIFY(!model->headerData(model->columnOf(knee), Qt::Horizontal, Qt::FontRole).isValid());
    QVERIFY(model->data(model->index(1, model->columnOf(rsp)), Qt::BackgroundRole).isValid());
    QVERIFY(!model->data(model->index(1, model->columnOf(knee)), Qt::BackgroundRole).isValid());
    QVERIFY(!model->data(model->index(0, model->columnOf(rsp)), Qt::BackgroundRole).isValid());

    // only the joints that move: wave moves the right arm
    columns->setMovingOnly(true);
    QCOMPARE(model->columnCount(), PoseTableModel::firstJointColumn + 4);
    QCOMPARE(model->columnOf(knee), -1);
    QVERIFY(w->sequence()->columnsButton()->text().contains(QStringLiteral("4/22")));

    // a header dragged to the front: RElbowRoll first, and editing its cells edits RElbowRoll
    auto* header = w->sequence()->table()->horizontalHeader();
    header->moveSection(model->columnOf(rer), PoseTableModel::firstJointColumn);
    QCOMPARE(model->jointOf(PoseTableModel::firstJointColumn), rer);
    QCOMPARE(model->jointOf(PoseTableModel::firstJointColumn + 1), rsp);
    QCOMPARE(header->visualIndex(PoseTableModel::firstJointColumn), PoseTableModel::firstJointColumn);  // the model holds the order
    QVERIFY(model->setData(model->index(2, PoseTableModel::firstJointColumn), 0.7));
    QCOMPARE(doc->motion().poses[2].values[rer].value(), 0.7);
    // a joint hidden from the menu
    QMenu menu;
    w->sequence()->fillColumnsMenu(&menu);
    QAction* hide = nullptr;
    for (auto* a : menu.actions())
      if (a->text().startsWith(QStringLiteral("RShoulderRoll"))) hide = a;
    QVERIFY(hide && hide->isChecked() && hide->text().contains(QStringLiteral("moves")));
    hide->trigger();
    QCOMPARE(model->columnCount(), PoseTableModel::firstJointColumn + 3);

    // remembered for this robot: another window shows the same columns
    const std::vector<int> shown = columns->visible();
    auto again = window();
    QVERIFY(again->files()->openPath(dataFile(QStringLiteral("motions/wave.kmotion"))));
    QCOMPARE(again->sequence()->model()->columns()->visible(), shown);
    // ... and not for another robot
    QVERIFY(again->files()->chooseRobot(QStringLiteral("nao-v6")));
    QCOMPARE(again->sequence()->model()->columnCount(),
             PoseTableModel::firstJointColumn + static_cast<int>(again->document()->robot().size()));
    QVERIFY(again->files()->chooseRobot(QStringLiteral("nao-rc")));
    QCOMPARE(again->sequence()->model()->columns()->chosen(), columns->chosen());
    // a new motion: nothing moves yet, so every picked joint shows
    QCOMPARE(again->sequence()->model()->columns()->visible(), columns->chosen());

    columns->resetOrder();
    QCOMPARE(model->columnCount(), PoseTableModel::firstJointColumn + static_cast<int>(robot.size()));
    QCOMPARE(model->jointOf(PoseTableModel::firstJointColumn + 3), 3);
  }
};

int runOfflineTests(int argc, char** argv) {
  OfflineTest t;
  return runTestClass(t, argc, argv);
}

}  // namespace kme::editor::test

#include "offline_test.moc"
