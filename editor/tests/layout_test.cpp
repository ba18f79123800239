// The workbench's layout (issue 25) with the real 3D view, under Xvfb with software OpenGL: at a
// laptop's 1280x800 and at 1920x1080 the 3D view, the pose table, the Curves and the sliders of
// the chain being posed all get the room a designer needs, and none hides another.
#include <algorithm>
#include <memory>

#include <QApplication>
#include <QDockWidget>
#include <QHeaderView>
#include <QScrollArea>
#include <QScrollBar>
#include <QSlider>
#include <QStandardPaths>
#include <QStyleFactory>
#include <QTableView>
#include <QTest>

#include "body_test_util.hpp"
#include "panels/curves_panel.hpp"
#include "curves_view.hpp"
#include "document.hpp"
#include "panels/slider_panel.hpp"
#include "test_util.hpp"

namespace kme::editor::test {

namespace {
// rows of the table wholly in view
int visibleRows(QTableView* table) {
  int rows = 0;
  for (int r = 0; r < table->model()->rowCount(); ++r) {
    const QRect cell = table->visualRect(table->model()->index(r, 0));
    rows += cell.isValid() && cell.top() >= 0 && cell.bottom() < table->viewport()->height();
  }
  return rows;
}

// the chain with the most joints (a Nao's leg)
int biggestChain(const kme::RobotDescription& robot) {
  int best = -1;
  std::size_t most = 0;
  for (std::size_t c = 0; c < robot.chains.size(); ++c)
    if (robot.chains[c].joints.size() > most) {
      most = robot.chains[c].joints.size();
      best = static_cast<int>(c);
    }
  return best;
}
}  // namespace

class LayoutTest : public QObject {
  Q_OBJECT
 private slots:
  void init() { clearRecoveryDir(); }

  void everyPartHasRoom_data() {
    QTest::addColumn<QSize>("size");
    QTest::newRow("1280x800") << QSize(1280, 800);
    QTest::newRow("1920x1080") << QSize(1920, 1080);
  }
  void everyPartHasRoom() {
    QFETCH(QSize, size);
    BodyDock* dock = nullptr;
    auto w = editorWithView(&dock);
    QVERIFY(w->files()->openPath(dataFile(QStringLiteral("motions/stand-up-from-back.kmotion"))));
    w->resize(size);
    w->show();
    QVERIFY(QTest::qWaitForWindowExposed(w.get()));
    // laid out and drawn: the 3D view has rendered its first frame (or says why it cannot)
    QVERIFY(waitFor([&] { return dock->view()->framesRendered() > 0 || !dock->view()->glProblem().isEmpty(); }, 10000));
    // the window is the size asked for: no part's minimum makes it grow off a laptop's screen
    QCOMPARE(w->size(), size);
    // the 3D view: at least 500x350
    const QSize view = dock->view()->size();
    QVERIFY2(view.width() >= 500 && view.height() >= 350, qPrintable(QStringLiteral("3D view %1x%2").arg(view.width()).arg(view.height())));
    // the pose table: five whole rows at least
    const int rows = visibleRows(w->sequence()->table());
    QVERIFY2(rows >= 5, qPrintable(QStringLiteral("%1 pose rows in view").arg(rows)));
    // the Curves: 200 px of plot at least
    const int curves = w->curves()->view()->height();
    QVERIFY2(curves >= 200, qPrintable(QStringLiteral("the curves %1 px high").arg(curves)));
    qInfo("%dx%d: 3D view %dx%d, %d pose rows in view, the curves %d px high", size.width(), size.height(), view.width(),
          view.height(), rows, curves);
    // the sliders: no sideways scrolling, and every slider of the chain picked (the biggest) in view
    QScrollArea* scroll = w->sliders()->scrollArea();
    QVERIFY2(scroll->horizontalScrollBar()->maximum() == 0,
             qPrintable(QStringLiteral("the sliders scroll sideways by %1 px (panel %2 px, content %3 px)")
                            .arg(scroll->horizontalScrollBar()->maximum())
                            .arg(scroll->viewport()->width())
                            .arg(scroll->widget()->minimumSizeHint().width())));
    const auto& robot = w->document()->robot();
    const int chain = biggestChain(robot);
    QVERIFY(chain >= 0);
    w->sliders()->selectChain(chain);
    QTest::qWait(50);
    const QRect port = scroll->viewport()->rect();
    for (int j : robot.chains[static_cast<std::size_t>(chain)].joints) {
      QSlider* slider = w->sliders()->slider(j);
      const QRect at(slider->mapTo(scroll->viewport(), QPoint(0, 0)), slider->size());
      QVERIFY2(slider->isVisible() && port.contains(at),
               qPrintable(QStringLiteral("the slider of %1 is out of view").arg(QString::fromStdString(robot.joints[j].name))));
    }
    // the robot in the middle: the 3D view between the sliders and the pose sequence
    const int viewX = dock->view()->mapTo(w.get(), QPoint(0, 0)).x();
    QVERIFY(scroll->mapTo(w.get(), QPoint(0, 0)).x() < viewX);
    QVERIFY(viewX < w->sequence()->table()->mapTo(w.get(), QPoint(0, 0)).x());
  }

  // a folded chain stays folded in the next session (per robot); picking it in the 3D view opens it
  void aFoldedChainIsKeptAndOpensWhenPicked() {
    int chain = -1;
    {
      BodyDock* dock = nullptr;
      auto w = editorWithView(&dock);
      chain = biggestChain(w->document()->robot());
      QVERIFY(w->sliders()->isChainOpen(chain));
      w->sliders()->setChainOpen(chain, false);
      QVERIFY(!w->sliders()->slider(w->document()->robot().chains[static_cast<std::size_t>(chain)].joints.front())->isVisibleTo(w.get()));
    }
    BodyDock* dock = nullptr;
    auto w = editorWithView(&dock);
    QVERIFY(!w->sliders()->isChainOpen(chain));
    w->sliders()->selectChain(chain);
    QVERIFY(w->sliders()->isChainOpen(chain));
    w->sliders()->selectChain(-1);
  }
};

}  // namespace kme::editor::test

int main(int argc, char** argv) {
  QStandardPaths::setTestModeEnabled(true);
  QApplication app(argc, argv);
  QApplication::setApplicationName(QStringLiteral("kme-editor-layout-test"));
  QApplication::setOrganizationName(QStringLiteral("kme-test"));
  QApplication::setStyle(QStyleFactory::create(QStringLiteral("Fusion")));
  kme::editor::test::LayoutTest t;
  return QTest::qExec(&t, argc, argv);
}

#include "layout_test.moc"
