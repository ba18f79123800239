// Helpers the 3D view's tests share (editor_body_test, editor_drag_test): the editor with its
// 3D view, a row selected, a drag made as the mouse makes it.
#pragma once

#include <cmath>
#include <memory>

#include <QCoreApplication>
#include <QItemSelectionModel>
#include <QTableView>

#include "body_view/body_dock.hpp"
#include "body_view/body_scene.hpp"
#include "body_view/body_view.hpp"
#include "file_actions.hpp"
#include "main_window.hpp"
#include "panels/sequence_panel.hpp"

namespace kme::editor::test {

inline std::unique_ptr<MainWindow> editorWithView(BodyDock** dock) {
  auto w = std::make_unique<MainWindow>();
  w->files()->askSave = [](const QString&) { return FileActions::Answer::discard; };
  *dock = installBodyView(w.get());
  return w;
}

inline void selectRow(MainWindow& w, int row) {
  auto* view = w.sequence()->table();
  view->selectionModel()->setCurrentIndex(view->model()->index(row, 0),
                                          QItemSelectionModel::ClearAndSelect | QItemSelectionModel::Rows);
}

// a drag through the view's signals, as the mouse makes it: grab `body` where it is, move the
// grab point by `delta` (world) in `steps`, let go
inline void dragBody(BodyDock& dock, int body, const body::Vec3& delta, int steps = 5) {
  const body::Vec3 p = dock.scene()->edited().body_position(body);
  emit dock.view()->dragStarted(body, p);
  for (int i = 1; i <= steps; ++i) {
    const double f = static_cast<double>(i) / steps;
    emit dock.view()->dragMoved({p[0] + f * delta[0], p[1] + f * delta[1], p[2] + f * delta[2]});
    QCoreApplication::processEvents();  // the drag solves the newest target when the events are handled
  }
  emit dock.view()->dragFinished();
}

inline double dist(const body::Vec3& a, const body::Vec3& b) { return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]); }

}  // namespace kme::editor::test
