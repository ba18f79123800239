#include "behaviour/behaviour_dock.hpp"

#include <QAction>
#include <QCloseEvent>
#include <QDir>
#include <QFileDialog>
#include <QFileInfo>
#include <QHeaderView>
#include <QKeyEvent>
#include <QLabel>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>
#include <QPointer>
#include <QToolBar>
#include <QToolButton>
#include <QTreeView>
#include <QVBoxLayout>

#include "kme/formats/motion_file.hpp"
#include "main_window.hpp"
#include "robot_link.hpp"

namespace kme::editor {

namespace {

const QString kFilter = QStringLiteral("KME behaviours (*.kbeh);;All files (*)");

QAction* action(QObject* parent, const QString& text, const QString& name, const QString& tip) {
  auto* a = new QAction(text, parent);
  a->setObjectName(name);
  a->setToolTip(tip);
  return a;
}

}  // namespace

BehaviourDock::BehaviourDock(MainWindow* window)
    : QDockWidget(QStringLiteral("Behaviour"), window), window_(window), model_(new BehaviourModel(this)) {
  setObjectName(QStringLiteral("behaviourDock"));
  // the hooks' defaults: dialogs
  askPath = [this](const QString& caption, const QString& filter, bool save, const QString& suggestion) {
    return save ? QFileDialog::getSaveFileName(this, caption, suggestion, filter)
                : QFileDialog::getOpenFileName(this, caption, suggestion, filter);
  };
  askSave = [this](const QString& question) {
    const auto b = QMessageBox::question(this, QStringLiteral("Unsaved behaviour"), question,
                                         QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel);
    return b == QMessageBox::Save ? FileActions::Answer::save
           : b == QMessageBox::Discard ? FileActions::Answer::discard : FileActions::Answer::cancel;
  };

  // the file actions (also in File > Behaviour)
  new_ = action(this, QStringLiteral("&New Behaviour"), QStringLiteral("actionBehaviourNew"), QStringLiteral("A new behaviour"));
  open_ = action(this, QStringLiteral("&Open Behaviour…"), QStringLiteral("actionBehaviourOpen"),
                 QStringLiteral("Open a behaviour (.kbeh) in the Behaviour view"));
  save_ = action(this, QStringLiteral("&Save Behaviour"), QStringLiteral("actionBehaviourSave"), QStringLiteral("Save the behaviour"));
  saveAs_ = action(this, QStringLiteral("Save Behaviour &As…"), QStringLiteral("actionBehaviourSaveAs"),
                   QStringLiteral("Save the behaviour under another name"));
  connect(new_, &QAction::triggered, this, [this] { newBehaviour(); });
  connect(open_, &QAction::triggered, this, [this] { openDialog(); });
  connect(save_, &QAction::triggered, this, [this] { save(); });
  connect(saveAs_, &QAction::triggered, this, [this] { saveAs(); });

  // the outline's edits
  up_ = action(this, QStringLiteral("Up"), QStringLiteral("actionBehaviourUp"), QStringLiteral("Move the node up among its siblings"));
  down_ = action(this, QStringLiteral("Down"), QStringLiteral("actionBehaviourDown"), QStringLiteral("Move the node down among its siblings"));
  indent_ = action(this, QStringLiteral("Indent"), QStringLiteral("actionBehaviourIndent"),
                   QStringLiteral("Put the node under the sibling above it, as its last child"));
  outdent_ = action(this, QStringLiteral("Outdent"), QStringLiteral("actionBehaviourOutdent"),
                    QStringLiteral("Take the node out of its parent, right after it"));
  delete_ = action(this, QStringLiteral("Delete"), QStringLiteral("actionBehaviourDelete"),
                   QStringLiteral("Delete the node and what is under it (or the named condition)"));
  addCondition_ = action(this, QStringLiteral("Add condition"), QStringLiteral("actionBehaviourAddCondition"),
                         QStringLiteral("A named condition (condition c1: upright), to edit in place"));
  openMotion_ = action(this, QStringLiteral("Open motion"), QStringLiteral("actionBehaviourOpenMotion"),
                       QStringLiteral("Open the motion node's file in the pose editor"));
  connect(up_, &QAction::triggered, this, [this] { model_->moveNode(current(), -1); });
  connect(down_, &QAction::triggered, this, [this] { model_->moveNode(current(), +1); });
  connect(indent_, &QAction::triggered, this, [this] { model_->indentNode(current()); });
  connect(outdent_, &QAction::triggered, this, [this] { model_->outdentNode(current()); });
  connect(delete_, &QAction::triggered, this, [this] { model_->removeRow(current()); });
  connect(addCondition_, &QAction::triggered, this, [this] { model_->addCondition(); });
  connect(openMotion_, &QAction::triggered, this, [this] { openMotion(current()); });

  // Play and Stop: the connected kme-server runs it
  play_ = action(this, QStringLiteral("▶ Play"), QStringLiteral("actionBehaviourPlay"), {});
  stop_ = action(this, QStringLiteral("■ Stop"), QStringLiteral("actionBehaviourStop"),
                 QStringLiteral("End the behaviour on the server (behaviour_stop); the robot holds"));
  connect(play_, &QAction::triggered, this, &BehaviourDock::play);
  connect(stop_, &QAction::triggered, this, &BehaviourDock::stop);

  // the toolbar, the outline, the status line
  auto* bar = new QToolBar;
  bar->setIconSize(QSize(16, 16));
  bar->setToolButtonStyle(Qt::ToolButtonTextOnly);
  for (auto [title, place] : {std::pair{QStringLiteral("Add after"), BehaviourModel::Place::after},
                              std::pair{QStringLiteral("Add inside"), BehaviourModel::Place::child}}) {
    auto* b = new QToolButton;
    b->setText(title);
    b->setObjectName(place == BehaviourModel::Place::after ? QStringLiteral("behaviourAddAfter") : QStringLiteral("behaviourAddInside"));
    b->setToolTip(place == BehaviourModel::Place::after ? QStringLiteral("A node of a kind after the selected one")
                                                        : QStringLiteral("A node of a kind as the selected node's last child (nothing selected: at the top level)"));
    b->setMenu(kindMenu(title, place));
    b->setPopupMode(QToolButton::InstantPopup);
    bar->addWidget(b);
  }
  bar->addActions({up_, down_, indent_, outdent_, delete_});
  bar->addSeparator();
  QAction* undo = model_->undoStack()->createUndoAction(this, QStringLiteral("Undo"));
  QAction* redo = model_->undoStack()->createRedoAction(this, QStringLiteral("Redo"));
  undo->setObjectName(QStringLiteral("actionBehaviourUndo"));
  redo->setObjectName(QStringLiteral("actionBehaviourRedo"));
  bar->addActions({undo, redo});
  bar->addSeparator();
  bar->addActions({play_, stop_});

  view_ = new QTreeView;
  view_->setModel(model_);
  view_->setEditTriggers(QAbstractItemView::DoubleClicked | QAbstractItemView::EditKeyPressed);
  view_->setSelectionMode(QAbstractItemView::SingleSelection);
  view_->setAlternatingRowColors(true);
  view_->setUniformRowHeights(true);
  view_->setContextMenuPolicy(Qt::CustomContextMenu);
  view_->header()->setSectionResizeMode(BehaviourModel::nodeColumn, QHeaderView::ResizeToContents);
  // the parameters as wide as they are, the motion file close beside them
  view_->header()->setSectionResizeMode(BehaviourModel::parametersColumn, QHeaderView::ResizeToContents);
  view_->header()->setStretchLastSection(true);
  view_->installEventFilter(this);  // Delete, Ctrl+Z and Ctrl+Shift+Z act on the behaviour here
  connect(view_, &QWidget::customContextMenuRequested, this, &BehaviourDock::contextMenu);
  connect(view_, &QAbstractItemView::doubleClicked, this, [this](const QModelIndex& i) {
    if (i.column() == BehaviourModel::fileColumn && model_->isMotion(i)) openMotion(i);
  });
  connect(view_->selectionModel(), &QItemSelectionModel::currentChanged, this, [this] { updateActions(); });
  status_ = new QLabel;
  status_->setObjectName(QStringLiteral("behaviourStatus"));
  status_->setWordWrap(true);
  status_->setTextInteractionFlags(Qt::TextSelectableByMouse);

  auto* box = new QWidget;
  auto* layout = new QVBoxLayout(box);
  layout->setContentsMargins(2, 2, 2, 2);
  layout->setSpacing(2);
  layout->addWidget(bar);
  layout->addWidget(view_, 1);
  layout->addWidget(status_);
  setWidget(box);

  // the model's news; the link's state and events
  connect(model_, &BehaviourModel::edited, this, [this](std::size_t line) {
    view_->expandAll();
    select(line);
    say(QStringLiteral("%1%2: %3 nodes, %4 named conditions")
            .arg(model_->source(), model_->modified() ? QStringLiteral(" (modified)") : QString())
            .arg(model_->tree().nodes.size() - 1)
            .arg(model_->tree().condition_names.size()),
        false);
  });
  connect(model_, &BehaviourModel::refused, this, [this](const QString& e) {
    say(QStringLiteral("Refused: ") + e, true);
    window_->showMessage(QStringLiteral("Behaviour: refused: ") + e, true);
  });
  // the tab says when the behaviour has unsaved changes
  connect(model_->undoStack(), &QUndoStack::cleanChanged, this,
          [this](bool clean) { setWindowTitle(clean ? QStringLiteral("Behaviour") : QStringLiteral("Behaviour *")); });
  RobotLink* link = window_->link();
  connect(link, &RobotLink::stateChanged, this, [this](LinkState s) {
    if (s != LinkState::connected && (running_ || starting_)) {
      running_ = starting_ = false;
      model_->setRunningLine(0);
      say(QStringLiteral("The connection ended while the behaviour ran: how it ended is not known"), true);
    }
    updateActions();
  });
  connect(link, &RobotLink::eventReceived, this, &BehaviourDock::onEvent);
  view_->expandAll();
  updateActions();
}

QMenu* BehaviourDock::kindMenu(const QString& title, BehaviourModel::Place place) {
  auto* menu = new QMenu(title, this);
  for (auto kind : behaviour_text::kinds()) {
    const QString name = QString::fromStdString(behaviour_text::kind_name(kind));
    QAction* a = menu->addAction(name, this, [this, kind, place] { addNode(kind, place); });
    a->setObjectName(QStringLiteral("behaviourAdd%1%2")
                         .arg(place == BehaviourModel::Place::after ? QStringLiteral("After") : QStringLiteral("Inside"), name));
    const auto lines = behaviour_text::node_lines(kind, 2, "FILE");
    QString written;
    for (const auto& l : lines) written += (written.isEmpty() ? QString() : QStringLiteral("\n")) + QString::fromStdString(l);
    a->setToolTip(written);
  }
  return menu;
}

QModelIndex BehaviourDock::current() const {
  const QModelIndex i = view_->currentIndex();
  return i.isValid() ? i.siblingAtColumn(0) : i;
}

void BehaviourDock::select(std::size_t line) {
  QModelIndex i = model_->indexOfLine(line);
  // a line that holds nothing now (a node deleted): the row before it
  for (std::size_t l = line; !i.isValid() && l > 1;) i = model_->indexOfLine(--l);
  view_->setCurrentIndex(i);
  if (i.isValid()) view_->scrollTo(i);
  updateActions();
}

void BehaviourDock::say(const QString& text, bool error) {
  status_->setText(text);
  status_->setStyleSheet(error ? QStringLiteral("color: #b00020;") : QString());
}

void BehaviourDock::updateActions() {
  const bool connected = window_->link()->isConnected();
  play_->setEnabled(connected && !running_ && !starting_);
  play_->setToolTip(connected ? QStringLiteral("Upload the behaviour and its motions to the kme-server and run it there "
                                               "(as kme play FILE.kbeh does); the node it runs is highlighted")
                              : QStringLiteral("Not connected: connect to a kme-server (the Connection panel) to play "
                                               "the behaviour on its robot"));
  stop_->setEnabled(connected && (running_ || starting_));
  const bool node = model_->nodeOf(current()) > 0;
  for (QAction* a : {up_, down_, indent_, outdent_}) a->setEnabled(node);
  delete_->setEnabled(node || model_->conditionOf(current()) >= 0);
  openMotion_->setEnabled(model_->isMotion(current()));
}

void BehaviourDock::contextMenu(const QPoint& at) {
  QMenu menu(this);
  menu.addAction(openMotion_);
  QAction* change = menu.addAction(QStringLiteral("Change motion file…"), this, [this] {
    const QModelIndex i = current();
    const QString folder = model_->path().isEmpty() ? QDir::currentPath() : QFileInfo(model_->path()).absolutePath();
    const QString file = askPath(QStringLiteral("Motion for the node"),
                                 QStringLiteral("Motions (%1)").arg(QString::fromStdString(kme::motion_file_types())), false,
                                 model_->motionPath(i));
    if (!file.isEmpty()) model_->setMotionFile(i, QDir(folder).relativeFilePath(file));
  });
  change->setEnabled(model_->isMotion(current()));
  menu.addSeparator();
  menu.addMenu(kindMenu(QStringLiteral("Add after"), BehaviourModel::Place::after));
  menu.addMenu(kindMenu(QStringLiteral("Add inside"), BehaviourModel::Place::child));
  menu.addAction(addCondition_);
  menu.addSeparator();
  menu.addActions({up_, down_, indent_, outdent_, delete_});
  menu.exec(view_->viewport()->mapToGlobal(at));
}

// ---- files ----

bool BehaviourDock::maybeSave() {
  if (!model_->modified()) return true;
  switch (askSave(QStringLiteral("The behaviour %1 has unsaved changes. Save them?").arg(model_->source()))) {
    case FileActions::Answer::save: return save();
    case FileActions::Answer::discard: return true;
    case FileActions::Answer::cancel: return false;
  }
  return false;
}

bool BehaviourDock::newBehaviour() {
  if (!maybeSave()) return false;
  model_->newBehaviour();
  return true;
}

bool BehaviourDock::openPath(const QString& path) {
  if (!maybeSave()) return false;
  QString error;
  if (!model_->load(path, &error)) {
    say(QStringLiteral("Not opened: ") + error, true);
    window_->showMessage(QStringLiteral("%1 was not opened: %2").arg(path, error), true);
    return false;
  }
  show();
  raise();
  return true;
}

bool BehaviourDock::openDialog() {
  const QString path = askPath(QStringLiteral("Open behaviour"), kFilter, false, model_->path());
  return !path.isEmpty() && openPath(path);
}

bool BehaviourDock::save() {
  if (model_->path().isEmpty()) return saveAs();
  QString error;
  if (!model_->save(model_->path(), &error)) return say(error, true), false;
  say(QStringLiteral("Saved %1").arg(model_->path()), false);
  return true;
}

bool BehaviourDock::saveAs() {
  QString path = askPath(QStringLiteral("Save behaviour"), kFilter, true,
                         model_->path().isEmpty() ? QStringLiteral("untitled.kbeh") : model_->path());
  if (path.isEmpty()) return false;
  if (QFileInfo(path).suffix().isEmpty()) path += QStringLiteral(".kbeh");
  QString error;
  if (!model_->save(path, &error)) return say(error, true), false;
  say(QStringLiteral("Saved %1").arg(path), false);
  return true;
}

bool BehaviourDock::openMotion(const QModelIndex& index) {
  const QString path = model_->motionPath(index);
  if (path.isEmpty()) return false;
  if (!QFileInfo::exists(path)) {
    say(QStringLiteral("%1: no such file").arg(path), true);
    return false;
  }
  return window_->files()->openPath(path);
}

bool BehaviourDock::addNode(BehaviourModel::Kind kind, BehaviourModel::Place place) {
  QString motion;
  if (kind == BehaviourModel::Kind::motion) {
    const QString folder = model_->path().isEmpty() ? QDir::currentPath() : QFileInfo(model_->path()).absolutePath();
    const QString file = askPath(QStringLiteral("Motion for the new node"),
                                 QStringLiteral("Motions (%1)").arg(QString::fromStdString(kme::motion_file_types())), false, folder);
    if (file.isEmpty()) return false;
    motion = QDir(folder).relativeFilePath(file);
  }
  return model_->insertNode(current(), place, kind, motion);
}

// ---- Play and Stop ----

void BehaviourDock::play() {
  if (!window_->link()->isConnected() || running_ || starting_) return;
  const std::string text = model_->text();
  const std::string path = (model_->path().isEmpty() ? QDir::current().absoluteFilePath(model_->source()) : model_->path()).toStdString();
  starting_ = true;
  played_ = text;
  updateActions();
  say(QStringLiteral("Uploading %1 and its motions…").arg(model_->source()), false);
  QPointer<BehaviourDock> self(this);
  window_->link()->request([text, path](kme::client::Connection& c) { return uploadAndRun(c, text, path); },
                           QStringLiteral("play the behaviour"), [self](bool ok) {
                             if (!self) return;
                             self->starting_ = false;
                             self->running_ = ok;
                             if (ok) self->say(QStringLiteral("%1 runs on the robot").arg(self->model_->source()), false);
                             else self->say(QStringLiteral("Not played (see Messages)"), true);
                             self->updateActions();
                           });
}

void BehaviourDock::stop() {
  window_->link()->request([](kme::client::Connection& c) { return c.stop_behaviour(); }, QStringLiteral("stop the behaviour"));
}

// event%behaviour%node%<line>%<keyword>, event%behaviour%end%<how>: of the behaviour this view runs
void BehaviourDock::onEvent(const QStringList& fields) {
  if (fields.size() < 3 || fields[0] != QLatin1String("behaviour") || !(running_ || starting_)) return;
  if (fields[1] == QLatin1String("node") && fields.size() >= 4) {
    // highlighted while the outline is the text played (an edit since moves its lines)
    const auto line = static_cast<std::size_t>(fields[2].toULongLong());
    const bool same = model_->text() == played_;
    model_->setRunningLine(same ? line : 0);
    if (const QModelIndex i = model_->indexOfLine(line); same && i.isValid()) view_->scrollTo(i);
    say(QStringLiteral("Running line %1: %2%3")
            .arg(fields[2], fields[3], same ? QString() : QStringLiteral(" (of the text as played; edited since)")),
        false);
  } else if (fields[1] == QLatin1String("end")) {
    running_ = starting_ = false;
    model_->setRunningLine(0);
    const QString text = QStringLiteral("The behaviour %1 %2").arg(model_->source(), fields[2]);
    say(text, fields[2] != QLatin1String("succeeded"));
    window_->showMessage(text, fields[2] == QLatin1String("failed"));
    updateActions();
  }
}

bool BehaviourDock::eventFilter(QObject* watched, QEvent* event) {
  // the outline focused: its keys, before the window's shortcuts (Delete pose, the motion's undo)
  if (watched == view_ && (event->type() == QEvent::ShortcutOverride || event->type() == QEvent::KeyPress)) {
    auto* key = static_cast<QKeyEvent*>(event);
    const bool del = key->matches(QKeySequence::Delete), undo = key->matches(QKeySequence::Undo);
    const bool redo = key->matches(QKeySequence::Redo) || key->keyCombination() == QKeyCombination(Qt::CTRL, Qt::Key_Y);
    if (!del && !undo && !redo) return QDockWidget::eventFilter(watched, event);
    event->accept();
    if (event->type() == QEvent::KeyPress) {
      if (del) model_->removeRow(current());
      else if (undo) model_->undoStack()->undo();
      else model_->undoStack()->redo();
    }
    return true;
  }
  if (watched == window_ && event->type() == QEvent::Close && !maybeSave()) {
    event->ignore();
    return true;
  }
  return QDockWidget::eventFilter(watched, event);
}

BehaviourDock* installBehaviourView(MainWindow* window) {
  auto* dock = new BehaviourDock(window);
  // a tab beside the Curves (the Curves stay in front until a behaviour is opened)
  window->addBottomTab(dock);
  if (QMenu* file = window->menu(QStringLiteral("File"))) {
    auto* sub = new QMenu(QStringLiteral("Be&haviour"), file);
    sub->addActions({dock->newAction(), dock->openAction(), dock->saveAction(), dock->saveAsAction()});
    QAction* before = file->actions().isEmpty() ? nullptr : file->actions().last();  // Quit
    file->insertMenu(before, sub);
    file->insertSeparator(before);
  }
  if (QMenu* view = window->menu(QStringLiteral("View"))) {
    QAction* toggle = dock->toggleViewAction();
    toggle->setText(QStringLiteral("&Behaviour"));
    toggle->setObjectName(QStringLiteral("actionBehaviourDock"));
    view->addAction(toggle);
  }
  window->installEventFilter(dock);
  return dock;
}

}  // namespace kme::editor
