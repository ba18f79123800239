// Helpers the Curves tests share (curves_test, timeline_test): the smooth wave open with its curves
// laid out, and mouse events as the mouse sends them.
#pragma once

#include <memory>

#include <QApplication>
#include <QMouseEvent>

#include "curves_view.hpp"
#include "file_actions.hpp"
#include "main_window.hpp"
#include "panels/curves_panel.hpp"
#include "test_util.hpp"

namespace kme::editor::test {

// the window (1500x950) with the smooth wave open and its curves view laid out (1000x320) and painted
inline std::unique_ptr<MainWindow> smoothWave() {
  auto w = std::make_unique<MainWindow>();
  w->files()->askSave = [](const QString&) { return FileActions::Answer::discard; };
  w->resize(1500, 950);
  w->files()->openPath(dataFile(QStringLiteral("motions/wave-smooth.kmotion")));
  w->show();
  auto* view = w->curves()->view();
  view->resize(1000, 320);
  view->grab();  // paints
  return w;
}

// one mouse event at `at` (a move carries no button of its own, only those held)
inline void mouse(QWidget* w, QEvent::Type type, QPointF at, Qt::MouseButtons buttons = Qt::LeftButton,
                  Qt::KeyboardModifiers mods = Qt::NoModifier) {
  QMouseEvent e(type, at, w->mapToGlobal(at), type == QEvent::MouseMove ? Qt::NoButton : Qt::LeftButton, buttons, mods);
  QApplication::sendEvent(w, &e);
}

}  // namespace kme::editor::test
