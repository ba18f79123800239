// The Behaviour view (issue 21): an open .kbeh as an outline in a dock beside the Curves and
// Messages. Add a node of a kind (after the selected one or inside it), move it up or down, indent
// or outdent it, delete it, each one undo step; a condition or a node's parameters edited in place
// (double-click), read by the one reader and refused with its message; Play uploads the behaviour
// with its motions to the connected kme-server and runs it there (as kme play FILE.kbeh does), the
// node it runs highlighted live; Stop ends it; a motion node's file opens in the pose editor.
// A thin widget: the outline and its edits are BehaviourModel's, the upload kme::client's.
#pragma once

#include <functional>

#include <QDockWidget>

#include "behaviour/behaviour_model.hpp"
#include "file_actions.hpp"

class QAction;
class QLabel;
class QMenu;
class QTreeView;

namespace kme::editor {

class MainWindow;

class BehaviourDock final : public QDockWidget {
  Q_OBJECT
 public:
  explicit BehaviourDock(MainWindow* window);

  BehaviourModel* model() const { return model_; }
  QTreeView* view() const { return view_; }
  QLabel* status() const { return status_; }
  QAction* playAction() const { return play_; }
  QAction* stopAction() const { return stop_; }
  QAction* newAction() const { return new_; }
  QAction* openAction() const { return open_; }
  QAction* saveAction() const { return save_; }
  QAction* saveAsAction() const { return saveAs_; }
  bool running() const { return running_; }

  // ---- hooks, as FileActions has (defaults: dialogs), so tests answer without modal dialogs ----
  std::function<QString(const QString& caption, const QString& filter, bool save, const QString& suggestion)> askPath;
  std::function<FileActions::Answer(const QString& question)> askSave;

  // ---- what the actions do (true: done) ----
  bool maybeSave();  // unsaved changes: save, discard or cancel
  bool newBehaviour();
  bool openPath(const QString& path);  // asks about unsaved changes first
  bool openDialog();
  bool save();
  bool saveAs();
  void play();
  void stop();
  // the selected row's motion in the pose editor (as File > Open does, asking about its unsaved changes)
  bool openMotion(const QModelIndex& index);
  // a node of this kind after the selected one, or inside it; a motion asks for its file
  bool addNode(BehaviourModel::Kind kind, BehaviourModel::Place place);
  QModelIndex current() const;

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;  // the window's close asks first

 private:
  QMenu* kindMenu(const QString& title, BehaviourModel::Place place);
  void select(std::size_t line);
  void say(const QString& text, bool error);
  void onEvent(const QStringList& fields);
  void updateActions();
  void contextMenu(const QPoint& at);

  MainWindow* window_;
  BehaviourModel* model_;
  QTreeView* view_ = nullptr;
  QLabel* status_ = nullptr;
  QAction *new_ = nullptr, *open_ = nullptr, *save_ = nullptr, *saveAs_ = nullptr;
  QAction *play_ = nullptr, *stop_ = nullptr, *up_ = nullptr, *down_ = nullptr, *indent_ = nullptr, *outdent_ = nullptr,
          *delete_ = nullptr, *addCondition_ = nullptr, *openMotion_ = nullptr;
  bool running_ = false;   // a behaviour this view started runs on the server
  bool starting_ = false;  // Play sent, its answer not yet in
  std::string played_;     // the text Play sent: its line numbers are the events'
};

// the dock, tabbed beside the Curves; its file actions in File > Behaviour; its toggle in View
BehaviourDock* installBehaviourView(MainWindow* window);

}  // namespace kme::editor
