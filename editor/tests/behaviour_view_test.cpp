// editor_behaviour_test: the Behaviour view (issue 21) in the main window, offscreen. The bundled
// get-up as an outline: nodes added, moved, indented, deleted, and undone back to the identical
// text; a condition edited in place and a bad one refused with the reader's message; unsaved
// changes asked about; a motion opened in the pose editor. Online, on a real kme-server (ideal
// backend): Play runs a two-motion behaviour, the highlighted node follows its events, the end is
// reported; Stop ends one that waits.
#include <QAction>
#include <QApplication>
#include <QLabel>
#include <QLineEdit>
#include <QStandardPaths>
#include <QStyleFactory>
#include <QTest>
#include <QTreeView>

#include <fstream>
#include <sstream>
#include <vector>

#include "behaviour/behaviour_dock.hpp"
#include "document.hpp"
#include "file_actions.hpp"
#include "kme/testing/server_process.hpp"
#include "main_window.hpp"
#include "panels/message_panel.hpp"
#include "robot_link.hpp"
#include "test_util.hpp"

namespace kme::editor::test {
namespace {

using Kind = BehaviourModel::Kind;
using Place = BehaviourModel::Place;

std::unique_ptr<MainWindow> editor(BehaviourDock** dock) {
  auto w = std::make_unique<MainWindow>();
  w->files()->askSave = [](const QString&) { return FileActions::Answer::discard; };
  *dock = installBehaviourView(w.get());
  (*dock)->askSave = [](const QString&) { return FileActions::Answer::discard; };
  return w;
}

std::string fileText(const QString& path) {
  std::ifstream in(path.toStdString(), std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

QString fixture(const QString& name) { return QStringLiteral(KME_EDITOR_TESTS_DIR "/behaviours/") + name; }

}  // namespace

class BehaviourViewTest : public QObject {
  Q_OBJECT
 private slots:
  void init() { clearRecoveryDir(); }

  // the outline of get-up; add, move, indent, outdent, delete; undo gives back the identical text
  void editsUndoBackToTheIdenticalText() {
    BehaviourDock* dock = nullptr;
    auto w = editor(&dock);
    const QString path = dataFile(QStringLiteral("behaviours/get-up.kbeh"));
    QVERIFY(dock->openPath(path));
    BehaviourModel* m = dock->model();
    const std::string original = fileText(path);
    QCOMPARE(m->text(), original);
    QVERIFY(!m->modified());
    // two named conditions, then retry at the top level; choose under it with three branches
    QCOMPARE(m->rowCount(), 3);
    QCOMPARE(m->index(0, 0).data().toString(), QStringLiteral("condition on-back"));
    QCOMPARE(m->index(0, 1).data().toString(), QStringLiteral("lying face-up within 45deg"));
    const QModelIndex retry = m->index(2, 0);
    QCOMPARE(retry.data().toString(), QStringLiteral("retry"));
    QCOMPARE(m->rowCount(retry), 2);
    const QModelIndex choose = m->index(0, 0, retry);
    QCOMPARE(m->rowCount(choose), 3);
    const QModelIndex motion = m->index(0, BehaviourModel::fileColumn, m->index(0, 0, choose));
    QCOMPARE(motion.data().toString(), QStringLiteral("../motions/stand-up-from-back.kmotion"));
    QVERIFY(dock->view()->isExpanded(choose));

    // a stop after the wait until (line 16), then a repeat inside retry, moved up twice
    dock->view()->setCurrentIndex(m->indexOfLine(16));
    QVERIFY(dock->addNode(Kind::stop, Place::after));
    QCOMPARE(m->index(2, 0, retry).data().toString(), QStringLiteral("stop"));
    QCOMPARE(dock->current(), m->indexOfLine(17));  // the new node is selected
    QVERIFY(m->insertNode(retry, Place::child, Kind::repeat));
    QVERIFY(m->text().find("  stop\n  repeat 2\n    wait 1\n") != std::string::npos);
    QVERIFY(m->moveNode(m->indexOfLine(18), -1));
    QVERIFY(m->moveNode(m->indexOfLine(17), -1));
    QCOMPARE(m->index(1, 0, retry).data().toString(), QStringLiteral("repeat"));
    // the wait until into the repeat, and out again; the otherwise branch deleted
    QVERIFY(m->indentNode(m->indexOfLine(18)));
    QCOMPARE(m->rowCount(m->indexOfLine(16)), 2);
    QVERIFY(m->outdentNode(m->indexOfLine(18)));
    QVERIFY(m->removeRow(m->indexOfLine(13)));
    QCOMPARE(m->rowCount(m->index(0, 0, m->index(2, 0))), 2);
    QVERIFY(m->modified());
    QCOMPARE(dock->windowTitle(), QStringLiteral("Behaviour *"));
    const std::string edited = m->text();
    // refused: moving the first node up, deleting the only top-level node (the reader's message)
    const int steps = m->undoStack()->count();
    QVERIFY(!m->moveNode(m->indexOfLine(7), -1));
    QVERIFY(!m->removeRow(m->indexOfLine(7)));
    QVERIFY2(m->lastError().contains(QStringLiteral("the behaviour has no nodes")), qPrintable(m->lastError()));
    QVERIFY2(dock->status()->text().contains(QStringLiteral("the behaviour has no nodes")), qPrintable(dock->status()->text()));
    QCOMPARE(m->undoStack()->count(), steps);
    QCOMPARE(m->text(), edited);
    // the outline's keys: Delete and Ctrl+Z act on the behaviour, not on the pose editor
    QVERIFY(w->files()->openPath(dataFile(QStringLiteral("motions/bow.kmotion"))));
    w->document()->setCurrentRow(0);  // the window's Delete would delete this pose
    w->show();
    QVERIFY(QTest::qWaitForWindowExposed(w.get()));
    dock->view()->setFocus();
    dock->view()->setCurrentIndex(m->indexOfLine(16));
    const int poses = w->document()->poseCount();
    QCOMPARE(poses, 4);
    QTest::keyClick(dock->view(), Qt::Key_Delete);
    const std::string deleted = m->text();
    QVERIFY(deleted != edited);
    QCOMPARE(w->document()->poseCount(), poses);
    QTest::keyClick(dock->view(), Qt::Key_Z, Qt::ControlModifier);
    QCOMPARE(m->text(), edited);
    // every step undone: the very text of the file; redone: the edited one, the deletion last
    while (m->undoStack()->canUndo()) m->undoStack()->undo();
    QCOMPARE(m->text(), original);
    QVERIFY(!m->modified());
    QCOMPARE(dock->windowTitle(), QStringLiteral("Behaviour"));
    while (m->undoStack()->canRedo()) m->undoStack()->redo();
    QCOMPARE(m->text(), deleted);
  }

  // a condition edited in place (double-click the cell): a good one taken, a bad one refused with
  // the reader's message and the tree unchanged
  void conditionsAreEditedInPlace() {
    BehaviourDock* dock = nullptr;
    auto w = editor(&dock);
    w->show();
    QVERIFY(QTest::qWaitForWindowExposed(w.get()));
    QVERIFY(dock->openPath(dataFile(QStringLiteral("behaviours/get-up.kbeh"))));
    BehaviourModel* m = dock->model();
    const std::string original = m->text();
    const auto editCell = [&](std::size_t line, const QString& text) {
      const QModelIndex cell = m->indexOfLine(line, BehaviourModel::parametersColumn);
      dock->view()->setCurrentIndex(cell);
      dock->view()->edit(cell);
      // the open editor (one closed before may not be deleted yet)
      QLineEdit* editor = nullptr;
      for (auto* e : dock->view()->viewport()->findChildren<QLineEdit*>())
        if (e->isVisible()) editor = e;
      if (!editor) return false;
      editor->setText(text);
      QTest::keyClick(editor, Qt::Key_Return);
      QApplication::processEvents();
      return true;
    };
    QVERIFY(editCell(16, QStringLiteral("uprigth timeout 2")));
    QCOMPARE(m->text(), original);
    QCOMPARE(m->undoStack()->count(), 0);
    QCOMPARE(m->lastError(), QStringLiteral("get-up.kbeh:16: no condition named 'uprigth' (define it with 'condition uprigth: ...')"));
    QVERIFY2(dock->status()->text().contains(m->lastError()), qPrintable(dock->status()->text()));
    QVERIFY(w->messages()->text().contains(QStringLiteral("no condition named 'uprigth'")));
    // a good one: the line rewritten, its indentation kept; a named condition's test too
    QVERIFY(editCell(16, QStringLiteral("upright within 10deg timeout 3")));
    QVERIFY(m->text().find("\n  wait until upright within 10deg timeout 3\n") != std::string::npos);
    QVERIFY(editCell(5, QStringLiteral("lying face-up within 30deg")));
    QVERIFY(m->text().find("\ncondition on-back: lying face-up within 30deg\n") != std::string::npos);
    QVERIFY(editCell(5, QStringLiteral("lying face-sideways")));
    QVERIFY2(m->lastError().startsWith(QStringLiteral("get-up.kbeh:5: lying 'face-sideways'")), qPrintable(m->lastError()));
    QCOMPARE(m->undoStack()->count(), 2);
    // a motion's speed
    QVERIFY(editCell(10, QStringLiteral("speed 0.5")));
    QVERIFY(m->text().find("motion ../motions/stand-up-from-back.kmotion speed 0.5\n") != std::string::npos);
    while (m->undoStack()->canUndo()) m->undoStack()->undo();
    QCOMPARE(m->text(), original);
  }

  // unsaved changes are asked about on open and on closing the window; Play needs a connection;
  // a motion node's file opens in the pose editor
  void asksAboutUnsavedChangesAndOpensMotions() {
    BehaviourDock* dock = nullptr;
    auto w = editor(&dock);
    QVERIFY(!dock->playAction()->isEnabled());
    QVERIFY(dock->playAction()->toolTip().contains(QStringLiteral("Not connected")));
    const QString path = dataFile(QStringLiteral("behaviours/get-up.kbeh"));
    QVERIFY(dock->openPath(path));
    QVERIFY(dock->model()->insertNode({}, Place::child, Kind::wait));
    int asked = 0;
    dock->askSave = [&](const QString& q) {
      ++asked;
      return q.contains(QStringLiteral("get-up.kbeh")) ? FileActions::Answer::cancel : FileActions::Answer::save;
    };
    QVERIFY(!dock->openPath(fixture(QStringLiteral("two-motions.kbeh"))));
    QVERIFY(!w->close());
    QCOMPARE(asked, 2);
    QVERIFY(dock->model()->modified());
    QVERIFY(dock->model()->text().find("\nwait 1\n") != std::string::npos);
    // Save As elsewhere writes the text, its motions rewritten to name the same files from there
    const QString before = dock->model()->motionPath(dock->model()->indexOfLine(10));
    QVERIFY(before.endsWith(QStringLiteral("data/motions/stand-up-from-back.kmotion")));
    QTemporaryDir dir;
    const QString copy = dir.filePath(QStringLiteral("copy.kbeh"));
    dock->askPath = [&](const QString&, const QString&, bool, const QString&) { return copy; };
    QVERIFY(dock->saveAs());
    QVERIFY(!dock->model()->modified());
    QCOMPARE(fileText(copy), dock->model()->text());
    QCOMPARE(dock->model()->motionPath(dock->model()->indexOfLine(10)), before);
    QVERIFY(dock->model()->text().find("motion ../motions/") == std::string::npos);
    // the motion node's file, through File > Open's path
    QVERIFY(dock->openPath(path));
    const QModelIndex file = dock->model()->indexOfLine(10, BehaviourModel::fileColumn);
    QVERIFY(dock->openMotion(file));
    QVERIFY2(w->document()->filePath().endsWith(QStringLiteral("motions/stand-up-from-back.kmotion")),
             qPrintable(w->document()->filePath()));
  }

  // Play on a real server: the highlighted node follows the events, the end is reported
  void playsOnTheServerAndHighlightsTheRunningNode() {
    kme::testing::ServerProcess server({"--robot", "nao-rc", "--backend", "ideal"});
    QVERIFY2(server.ok(), server.first_line().c_str());
    BehaviourDock* dock = nullptr;
    auto w = editor(&dock);
    QVERIFY(dock->openPath(fixture(QStringLiteral("two-motions.kbeh"))));
    w->connectTo(QStringLiteral("127.0.0.1"), server.port());
    QVERIFY(waitFor([&] { return w->link()->isConnected() && dock->playAction()->isEnabled(); }, 10000));
    std::vector<std::size_t> seen;
    QObject::connect(dock->model(), &QAbstractItemModel::dataChanged, dock, [&] {
      const std::size_t line = dock->model()->runningLine();
      if (line && (seen.empty() || seen.back() != line)) seen.push_back(line);
      // the highlighted row is the running node's
      if (line) QVERIFY(dock->model()->indexOfLine(line).data(Qt::BackgroundRole).isValid());
    });
    dock->playAction()->trigger();
    QVERIFY(!dock->playAction()->isEnabled());
    QVERIFY(waitFor([&] { return !seen.empty(); }, 10000));
    QVERIFY(dock->stopAction()->isEnabled());
    QVERIFY(waitFor([&] { return !dock->running(); }, 20000));
    QCOMPARE(seen, (std::vector<std::size_t>{4, 5, 6}));
    QCOMPARE(dock->model()->runningLine(), std::size_t(0));
    QVERIFY2(dock->status()->text().contains(QStringLiteral("two-motions.kbeh succeeded")), qPrintable(dock->status()->text()));
    QVERIFY(w->messages()->text().contains(QStringLiteral("The behaviour two-motions.kbeh succeeded")));
    QVERIFY(dock->playAction()->isEnabled());
  }

  // Stop ends a behaviour that waits (the edited, unsaved text is what plays)
  void stopEndsTheBehaviour() {
    kme::testing::ServerProcess server({"--robot", "nao-rc", "--backend", "ideal"});
    QVERIFY2(server.ok(), server.first_line().c_str());
    BehaviourDock* dock = nullptr;
    auto w = editor(&dock);
    QVERIFY(dock->openPath(fixture(QStringLiteral("two-motions.kbeh"))));
    QVERIFY(dock->model()->setLine(5, QStringLiteral("wait 60")));
    w->connectTo(QStringLiteral("127.0.0.1"), server.port());
    QVERIFY(waitFor([&] { return w->link()->isConnected() && dock->playAction()->isEnabled(); }, 10000));
    dock->play();
    QVERIFY(waitFor([&] { return dock->model()->runningLine() == 5; }, 10000));
    dock->stopAction()->trigger();
    QVERIFY(waitFor([&] { return !dock->running(); }, 5000));
    QVERIFY2(dock->status()->text().contains(QStringLiteral("stopped")), qPrintable(dock->status()->text()));
    QCOMPARE(dock->model()->runningLine(), std::size_t(0));
  }
};

}  // namespace kme::editor::test

int main(int argc, char** argv) {
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
  QStandardPaths::setTestModeEnabled(true);
  QApplication app(argc, argv);
  QApplication::setApplicationName(QStringLiteral("kme-editor-behaviour-test"));
  QApplication::setOrganizationName(QStringLiteral("kme-test"));
  QApplication::setStyle(QStyleFactory::create(QStringLiteral("Fusion")));
  kme::editor::test::BehaviourViewTest t;
  return QTest::qExec(&t, argc, argv);
}

#include "behaviour_view_test.moc"
