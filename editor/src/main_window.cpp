#include "main_window.hpp"

#include "fleet/fleet_dialog.hpp"

#include <QSettings>
#include <algorithm>
#include <QTableWidget>
#include <QHeaderView>
#include <QDialogButtonBox>
#include <QDialog>
#include <QDesktopServices>
#include <QDir>
#include <QUrl>
#include <QCoreApplication>

#include <cmath>
#include <cstdio>

#include <QAction>
#include <QApplication>
#include <QGuiApplication>
#include <QScreen>
#include <QCloseEvent>
#include <QDockWidget>
#include <QFileInfo>
#include <QGroupBox>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QMimeData>
#include <QStatusBar>
#include <QUndoStack>
#include <QHBoxLayout>
#include <QVBoxLayout>

#include "document.hpp"
#include "kme/formats/motion_file.hpp"
#include "kme/robot.hpp"
#include "file_actions.hpp"
#include "panels/connection_panel.hpp"
#include "panels/curves_panel.hpp"
#include "panels/store_scope_button.hpp"
#include "pose_operations.hpp"
#include "panels/coupling_panel.hpp"
#include "panels/message_panel.hpp"
#include "panels/playback_panel.hpp"
#include "panels/sensor_panel.hpp"
#include "panels/sequence_panel.hpp"
#include "panels/slider_panel.hpp"
#include "panels/stiffness_panel.hpp"
#include "panels/sync_bar.hpp"
#include "robot_controller.hpp"
#include "robot_link.hpp"
#include "simulator_menu.hpp"

namespace kme::editor {

namespace {
QGroupBox* group(const QString& title, QWidget* content) {
  auto* box = new QGroupBox(title);
  box->setObjectName(QStringLiteral("group") + QString(title).remove(QLatin1Char(' ')));
  box->setStyleSheet(QStringLiteral("QGroupBox { font-weight: bold; } QGroupBox > * { font-weight: normal; }"));
  auto* l = new QVBoxLayout(box);
  l->setContentsMargins(2, 2, 2, 2);
  l->addWidget(content);
  return box;
}

// `top` over `main`, which gets the room
QWidget* stacked(QWidget* top, QWidget* main, int spacing) {
  auto* w = new QWidget;
  auto* l = new QVBoxLayout(w);
  l->setContentsMargins(0, 0, 0, 0);
  l->setSpacing(spacing);
  l->addWidget(top);
  l->addWidget(main, 1);
  return w;
}
}  // namespace

MainWindow::MainWindow(QWidget* parent)
    : QMainWindow(parent),
      document_(new Document(this)),
      link_(new RobotLink(this)),
      controller_(new RobotController(document_, link_, this)),
      files_(new FileActions(document_, this)),
      actions_(createEditorActions(this)) {
  setObjectName(QStringLiteral("kmeEditor"));
  link_->setJointNames(document_->robot().joint_names());
  buildLayout();
  buildMenus();
  wire();
  setAcceptDrops(true);
  const QRect screen = QGuiApplication::primaryScreen() ? QGuiApplication::primaryScreen()->availableGeometry() : QRect(0, 0, 1600, 1000);
  resize(std::min(1600, screen.width()), std::min(1000, screen.height()));
  updateTitle();
  onLinkState(LinkState::disconnected, {});
  checkRecovery();
}

MainWindow::~MainWindow() = default;

QDockWidget* MainWindow::makeDock(const QString& title, const char* name, QWidget* content) {
  auto* dock = new QDockWidget(title, this);
  dock->setObjectName(QLatin1String(name));
  dock->setWidget(content);
  return dock;
}

void MainWindow::buildLayout() {
  // The workbench (issue 25): the joint sliders at the left (the connection and stiffness a tab
  // behind them), the 3D robot beside them in the middle, the pose sequence at the right, and
  // along the bottom the Curves, the time line, with Messages, Sensors and the Simulation check
  // as tabs. Every part is a dock the user can move, hide or float; the layout is kept.
  connection_ = new ConnectionPanel(link_);
  stiffness_ = new StiffnessPanel(document_, link_);
  sensors_ = new SensorPanel(link_);
  auto* robotSide = new QWidget;
  auto* robotLayout = new QVBoxLayout(robotSide);
  robotLayout->setContentsMargins(4, 4, 4, 4);
  robotLayout->addWidget(group(QStringLiteral("Connection"), connection_));
  robotLayout->addWidget(group(QStringLiteral("Stiffness"), stiffness_));
  robotLayout->addStretch(1);

  sliders_ = new SliderPanel(document_);
  sliders_->setSync(controller_->sync());
  couplings_ = new CouplingPanel(document_);
  sliders_->setCentreWidget(couplings_);
  syncBar_ = new SyncBar(controller_, actions_);
  // which joints a stored pose holds (partial poses) sits over the sliders it takes
  storeScope_ = new StoreScopeButton(document_, link_);
  syncBar_->setCornerWidget(storeScope_);
  auto* joints = stacked(syncBar_, sliders_, 2);
  joints->setMinimumWidth(300);

  sequence_ = new SequencePanel(document_, actions_);
  playback_ = new PlaybackPanel(document_, controller_, actions_);
  auto* sequence = group(QStringLiteral("Pose sequence"), stacked(playback_, sequence_, 0));
  sequence->setMinimumWidth(320);
  setCentralWidget(sequence);

  setDockNestingEnabled(true);
  setCorner(Qt::BottomLeftCorner, Qt::BottomDockWidgetArea);
  setCorner(Qt::BottomRightCorner, Qt::BottomDockWidgetArea);
  auto* jointsDock = makeDock(QStringLiteral("Joints"), "jointsDock", joints);
  addDockWidget(Qt::LeftDockWidgetArea, jointsDock);
  auto* robotDock = makeDock(QStringLiteral("Robot"), "robotDock", robotSide);
  tabifyDockWidget(jointsDock, robotDock);
  jointsDock->raise();

  // the curves of the selected joints (issue 8), in front; messages and sensors as tabs beside
  curves_ = new CurvesPanel(document_, link_, controller_);
  auto* curvesDock = makeDock(QStringLiteral("Curves"), "curvesDock", curves_);
  addDockWidget(Qt::BottomDockWidgetArea, curvesDock);
  messages_ = new MessagePanel;
  tabifyDockWidget(curvesDock, makeDock(QStringLiteral("Messages"), "messagesDock", messages_));
  tabifyDockWidget(curvesDock, makeDock(QStringLiteral("Sensors"), "sensorsDock", sensors_));
  curvesDock->raise();
  poseOps_ = new PoseOperations(document_, this);

  linkStatus_ = new QLabel;
  fileStatus_ = new QLabel;
  statusBar()->addPermanentWidget(fileStatus_);
  statusBar()->addPermanentWidget(linkStatus_);
}

void MainWindow::addCentreDock(QDockWidget* dock) {
  // beside the joint sliders, between them and the pose sequence
  if (auto* joints = findChild<QDockWidget*>(QStringLiteral("jointsDock"))) {
    // (a tabbed dock cannot be split: Qt would add the dock as one more tab; so the tabs behind
    // the sliders leave, the split is made, and they come back)
    const QList<QDockWidget*> behind = tabifiedDockWidgets(joints);
    for (QDockWidget* d : behind) removeDockWidget(d);
    splitDockWidget(joints, dock, Qt::Horizontal);
    for (QDockWidget* d : behind) {
      tabifyDockWidget(joints, d);
      d->show();
    }
    joints->raise();
  } else {
    addDockWidget(Qt::LeftDockWidgetArea, dock);
  }
}

QMenu* MainWindow::menu(const QString& name) const {
  for (QAction* a : menuBar()->actions())
    if (a->menu() && a->text().remove(QLatin1Char('&')) == name) return a->menu();
  return nullptr;
}

void MainWindow::buildMenus() {
  auto& a = actions_;
  auto* file = menuBar()->addMenu(QStringLiteral("&File"));
  file->addAction(a.newFile);
  file->addAction(a.open);
  auto* recent = file->addMenu(QStringLiteral("Open &Recent"));
  connect(recent, &QMenu::aboutToShow, this, [this, recent] { files_->fillRecentMenu(recent); });
  file->addAction(a.save);
  file->addAction(a.saveAs);
  file->addSeparator();
  auto* exportMenu = file->addMenu(QStringLiteral("&Export"));
  exportMenu->addAction(a.exportKme);
  exportMenu->addAction(a.exportMirrored);
  exportMenu->addAction(a.exportScaled);
  exportMenu->addAction(a.exportExecutor);
  file->addSeparator();
  auto* robots = file->addMenu(QStringLiteral("Ro&bot description"));
  connect(robots, &QMenu::aboutToShow, this, [this, robots] {
    files_->fillRobotMenu(robots);
    robots->addSeparator();
    robots->addAction(actions_.robotFile);
  });
  auto* retarget = file->addMenu(QStringLiteral("Re&target onto"));
  connect(retarget, &QMenu::aboutToShow, this, [this, retarget] { files_->fillRetargetMenu(retarget); });
  file->addSeparator();
  file->addAction(a.quit);

  auto* edit = menuBar()->addMenu(QStringLiteral("&Edit"));
  auto* undo = document_->undoStack()->createUndoAction(this, QStringLiteral("&Undo"));
  undo->setShortcut(QKeySequence::Undo);
  undo->setObjectName(QStringLiteral("actionUndo"));
  auto* redo = document_->undoStack()->createRedoAction(this, QStringLiteral("&Redo"));
  redo->setShortcuts({QKeySequence::Redo, QKeySequence(QStringLiteral("Ctrl+Y"))});
  redo->setObjectName(QStringLiteral("actionRedo"));
  // a long step's name (a fix that names every joint it moved) is cut in the menu, whole in the
  // tooltip: the Edit menu was 800 px wide
  const auto shorten = [](QAction* action, const QString& prefix, const QString& step) {
    const QString full = step.isEmpty() ? prefix : prefix + QLatin1Char(' ') + step;
    action->setToolTip(QString(full).remove(QLatin1Char('&')));
    action->setText(full.size() > 60 ? full.left(58) + QStringLiteral("…") : full);
  };
  connect(document_->undoStack(), &QUndoStack::undoTextChanged, undo,
          [undo, shorten](const QString& step) { shorten(undo, QStringLiteral("&Undo"), step); });
  connect(document_->undoStack(), &QUndoStack::redoTextChanged, redo,
          [redo, shorten](const QString& step) { shorten(redo, QStringLiteral("&Redo"), step); });
  edit->addAction(undo);
  edit->addAction(redo);
  edit->addSeparator();
  for (QAction* x : {a.store, a.insert, a.update, a.capture}) edit->addAction(x);
  edit->addSeparator();
  for (QAction* x : {a.remove, a.swap, a.up, a.down}) edit->addAction(x);
  edit->addSeparator();
  for (QAction* x : {a.copyPoses, a.pastePoses, a.mirrorPoses, a.leftToRight, a.rightToLeft}) edit->addAction(x);
  edit->addSeparator();
  for (QAction* x : {a.storeStiffness, a.clearStiffness}) edit->addAction(x);

  auto* robot = menuBar()->addMenu(QStringLiteral("&Robot"));
  for (QAction* x : {a.play, a.step, a.stop}) robot->addAction(x);
  robot->addSeparator();
  for (QAction* x : {a.sendSliders, a.showRobot}) robot->addAction(x);
  installFleet(this, robot);

  simulator_ = new SimulatorMenu(link_, this);
  menuBar()->addMenu(simulator_->menu());
  auto* view = menuBar()->addMenu(QStringLiteral("&View"));
  for (auto* d : findChildren<QDockWidget*>()) {
    QAction* toggle = d->toggleViewAction();
    toggle->setObjectName(QStringLiteral("action") + d->objectName());
    view->addAction(toggle);
  }
  view->addSeparator();
  auto* reset = view->addAction(QStringLiteral("&Reset Layout"), this, &MainWindow::resetLayout);
  reset->setObjectName(QStringLiteral("actionResetLayout"));
  reset->setToolTip(QStringLiteral("the docks as the editor first showed them (the layout is kept between sessions)"));

  auto* help = menuBar()->addMenu(QStringLiteral("&Help"));
  auto* keys = help->addAction(QStringLiteral("Keyboard shortcuts"), this, &MainWindow::showShortcuts);
  keys->setObjectName(QStringLiteral("actionShortcuts"));
  auto* docs = help->addAction(QStringLiteral("&Documentation"), this, [this] {
    const QString readme = documentationPath();
    if (readme.isEmpty() || !QDesktopServices::openUrl(QUrl::fromLocalFile(readme)))
      showMessage(readme.isEmpty() ? QStringLiteral("The documentation is not installed beside this program: it is README.md and docs/ of KME's source")
                                   : QStringLiteral("No program opens %1 here: read it in any text viewer").arg(readme),
                  true);
  });
  docs->setObjectName(QStringLiteral("actionDocumentation"));
  help->addSeparator();
  auto* about = help->addAction(QStringLiteral("&About KME"), this, [this] {
    const QString readme = documentationPath();
    QMessageBox::about(this, QStringLiteral("About KME"),
                       QStringLiteral("<b>KME Motion Editor %1</b><p>Design motion patterns for robots with many joints: "
                                      "sliders laid out like the robot, the pose sequence, its curves over time, the 3D "
                                      "body, and play on a real or simulated robot through kme-server.</p>"
                                      "<p>A new implementation of the Kouretes Motion Editor (Pierris and Lagoudakis).</p>"
                                      "<p>Qt %2%3</p>")
                           .arg(QStringLiteral(KME_VERSION), QString::fromLatin1(qVersion()),
                                readme.isEmpty() ? QString() : QStringLiteral("<br>Documentation: %1").arg(readme.toHtmlEscaped())));
  });
  about->setObjectName(QStringLiteral("actionAbout"));
}

void MainWindow::wire() {
  auto& a = actions_;
  connect(a.newFile, &QAction::triggered, files_, &FileActions::newFile);
  connect(a.open, &QAction::triggered, files_, &FileActions::openDialog);
  connect(a.save, &QAction::triggered, files_, &FileActions::save);
  connect(a.saveAs, &QAction::triggered, files_, &FileActions::saveAs);
  connect(a.exportKme, &QAction::triggered, this, [this] { files_->exportFile(FileActions::ExportKind::originalKme); });
  connect(a.exportMirrored, &QAction::triggered, this, [this] { files_->exportFile(FileActions::ExportKind::mirrored); });
  connect(a.exportScaled, &QAction::triggered, this, [this] { files_->exportFile(FileActions::ExportKind::timeScaled); });
  connect(a.exportExecutor, &QAction::triggered, this, [this] { files_->exportExecutor(); });
  connect(a.robotFile, &QAction::triggered, files_, &FileActions::chooseRobotFile);
  connect(a.quit, &QAction::triggered, this, &QWidget::close);
  connect(a.store, &QAction::triggered, document_, &Document::storePose);
  connect(a.insert, &QAction::triggered, document_, &Document::insertPose);
  connect(a.update, &QAction::triggered, document_, &Document::updatePose);
  connect(a.remove, &QAction::triggered, document_, &Document::deletePose);
  connect(a.up, &QAction::triggered, document_, &Document::movePoseUp);
  connect(a.down, &QAction::triggered, document_, &Document::movePoseDown);
  connect(a.swap, &QAction::triggered, this, &MainWindow::swapSelected);
  connect(a.capture, &QAction::triggered, controller_, &RobotController::capturePose);
  connect(a.mirrorPoses, &QAction::triggered, this, [this] { poseOps_->mirror(sequence_->selectedRows()); });
  connect(a.leftToRight, &QAction::triggered, this, [this] { poseOps_->copySide(sequence_->selectedRows(), true); });
  connect(a.rightToLeft, &QAction::triggered, this, [this] { poseOps_->copySide(sequence_->selectedRows(), false); });
  connect(a.copyPoses, &QAction::triggered, this, [this] { poseOps_->copy(sequence_->selectedRows()); });
  connect(a.pastePoses, &QAction::triggered, poseOps_, &PoseOperations::paste);
  connect(a.storeStiffness, &QAction::triggered, this, [this] {
    poseOps_->storeStiffness(sequence_->selectedRows(), link_->isConnected() ? link_->stiffness() : std::vector<double>());
  });
  connect(a.clearStiffness, &QAction::triggered, this, [this] { poseOps_->clearStiffness(sequence_->selectedRows()); });
  connect(poseOps_, &PoseOperations::message, this, &MainWindow::showMessage);
  connect(curves_, &CurvesPanel::message, this, &MainWindow::showMessage);
  connect(a.play, &QAction::triggered, controller_, &RobotController::play);
  connect(a.step, &QAction::triggered, controller_, &RobotController::step);
  connect(a.stop, &QAction::triggered, controller_, &RobotController::stop);
  connect(a.sendSliders, &QAction::triggered, controller_, &RobotController::sendSliders);
  connect(a.showRobot, &QAction::triggered, controller_, &RobotController::showRobotPose);

  files_->playbackScale = [this] { return controller_->timeScale(); };
  connect(files_, &FileActions::message, this, &MainWindow::showMessage);
  connect(files_, &FileActions::messageLines, messages_, &MessagePanel::addLines);
  connect(files_, &FileActions::status, this, [this](const QString& t) { statusBar()->showMessage(t, 8000); });

  connect(document_, &Document::message, this, &MainWindow::showMessage);
  connect(document_, &Document::dirtyChanged, this, &MainWindow::updateTitle);
  connect(document_, &Document::filePathChanged, this, &MainWindow::updateTitle);
  connect(document_, &Document::motionEdited, this, &MainWindow::updateTitle);
  connect(document_, &Document::motionReset, this, &MainWindow::updateTitle);
  connect(document_, &Document::robotChanged, this, [this] {
    link_->setJointNames(document_->robot().joint_names());
    updateTitle();
  });

  connect(link_, &RobotLink::stateChanged, this, &MainWindow::onLinkState);
  // a limp chain says so over its sliders (the Stiffness panel is a tab behind them)
  const auto markLimp = [this] {
    const auto& robot = document_->robot();
    const auto& stiffness = link_->stiffness();
    for (std::size_t c = 0; c < robot.chains.size(); ++c) {
      int limp = 0, known = 0;
      for (int j : robot.chains[c].joints) {
        const double s = static_cast<std::size_t>(j) < stiffness.size() ? stiffness[static_cast<std::size_t>(j)] : NAN;
        if (std::isnan(s)) continue;
        ++known;
        limp += s < 0.05;
      }
      const QString note = !link_->isConnected() || known == 0 || limp == 0 ? QString()
                           : limp == known                                   ? QStringLiteral("limp")
                                                                             : QStringLiteral("partly limp");
      sliders_->setChainNote(static_cast<int>(c), note);
    }
  };
  connect(link_, &RobotLink::stiffnessChanged, this, markLimp);
  connect(link_, &RobotLink::stateChanged, this, markLimp);
  connect(document_, &Document::robotChanged, this, markLimp);
  connect(link_, &RobotLink::errorMessage, this, [this](const QString& t) { showMessage(t, true); });
  connect(link_, &RobotLink::infoMessage, this, [this](const QString& t) { showMessage(t, false); });
  connect(link_, &RobotLink::serverInfoChanged, this, [this](const QString& robot, const QStringList& joints) {
    // the one rule: the server's robot is known by its joint names, in wire order, never by its name
    const auto& mine = document_->robot();
    std::vector<std::string> names;
    for (const auto& j : joints) names.push_back(j.toStdString());
    if (names != mine.joint_names())
      showMessage(QStringLiteral("The server drives robot %1 (%2 joints), whose joints are not those of %3, the robot "
                                 "the editor edits: joints are matched by name. Choose File > Robot description to "
                                 "edit for the server's robot.")
                      .arg(robot).arg(joints.size()).arg(QString::fromStdString(mine.name)),
                  true);
  });
  connect(simulator_, &SimulatorMenu::fellChanged, this, [this](bool fallen, const QString& text) {
    if (fallen) showMessage(text, true);
  });
  connect(controller_, &RobotController::message, this, &MainWindow::showMessage);
  connect(simulator_, &SimulatorMenu::message, this, &MainWindow::showMessage);
  connect(controller_, &RobotController::cursorChanged, sequence_, &SequencePanel::setCursorRow);
  connect(sequence_, &SequencePanel::sendSelectedToggled, controller_, &RobotController::setSendSelected);

  connect(messages_, &MessagePanel::recoverRequested, this, [this] {
    if (orphans_.isEmpty() || !files_->maybeSave()) return;
    auto entry = orphans_.takeFirst();
    auto r = document_->recover(entry);
    showMessage(r.summary, !r.ok);
    messages_->addLines(r.messages, !r.ok);
    messages_->hideRecovery();
    if (!orphans_.isEmpty()) messages_->offerRecovery(orphans_.first().describe());
  });
  connect(messages_, &MessagePanel::discardRequested, this, [this] {
    if (orphans_.isEmpty()) return;
    Recovery::discard(orphans_.takeFirst());
    messages_->hideRecovery();
    if (!orphans_.isEmpty()) messages_->offerRecovery(orphans_.first().describe());
  });
}

QString MainWindow::documentationPath() {
  // installed: <prefix>/share/doc/kme/README.md beside <prefix>/bin; in a build: the clone's README
  // (the build folder anywhere under the clone)
  const QDir bin(QCoreApplication::applicationDirPath());
  if (const QString installed = bin.absoluteFilePath(QStringLiteral("../share/doc/kme/README.md")); QFileInfo::exists(installed))
    return QDir::cleanPath(installed);
  for (QDir d = bin; !d.isRoot(); d.cdUp())
    if (QFileInfo::exists(d.filePath(QStringLiteral("README.md"))) && QFileInfo::exists(d.filePath(QStringLiteral("data/robots"))))
      return d.filePath(QStringLiteral("README.md"));
  return {};
}

void MainWindow::connectTo(const QString& host, int port) {
  connection_->setEndpoint(host, port);
  link_->connectTo(host, port);
  onLinkState(link_->state(), {});
}

void MainWindow::checkRecovery() {
  orphans_ = Recovery::orphans();
  if (orphans_.isEmpty()) return;
  messages_->offerRecovery(orphans_.first().describe());
  if (auto* dock = findChild<QDockWidget*>(QStringLiteral("messagesDock"))) dock->raise();
  statusBar()->showMessage(QStringLiteral("Unsaved work from a crashed session can be recovered (see Messages)"), 15000);
}

void MainWindow::showMessage(const QString& text, bool isError) {
  if (text.isEmpty()) return;
  messages_->add(text, isError);
  // errors also go to stderr, for whoever started the editor from a terminal or a script
  if (isError) std::fprintf(stderr, "kme-editor: %s\n", text.toLocal8Bit().constData());
  statusBar()->showMessage(text, isError ? 15000 : 6000);
}

void MainWindow::updateTitle() {
  setWindowTitle(QStringLiteral("%1[*] — %2 — KME Motion Editor")
                     .arg(document_->displayName(), QString::fromStdString(document_->robot().name)));
  setWindowModified(document_->isDirty());
  fileStatus_->setText(QStringLiteral("%1%2  ·  robot %3 (%4 joints)  ·  %5 poses")
                           .arg(document_->displayName(), document_->isDirty() ? QStringLiteral(" (modified)") : QString(),
                                QString::fromStdString(document_->robot().name))
                           .arg(document_->robot().size())
                           .arg(document_->poseCount()));
}

void MainWindow::onLinkState(LinkState state, const QString& text) {
  const bool connected = state == LinkState::connected;
  for (QAction* x : {actions_.capture, actions_.play, actions_.step, actions_.stop, actions_.sendSliders, actions_.showRobot})
    x->setEnabled(connected);
  QString where = link_->endpoint().isEmpty() ? QString() : QStringLiteral(" ") + link_->endpoint();
  linkStatus_->setText(QStringLiteral("  ●  %1%2  ").arg(toString(state), connected ? where : QString()));
  linkStatus_->setStyleSheet(connected ? QStringLiteral("color: #108030;") : state == LinkState::disconnected ? QString() : QStringLiteral("color: #C03010;"));
  if (!text.isEmpty()) showMessage(text, state == LinkState::reconnecting || (state == LinkState::disconnected && text.startsWith(QLatin1String("Cannot"))));
  updateTitle();
}

void MainWindow::swapSelected() {
  const auto rows = sequence_->selectedRows();
  if (rows.size() == 2) {
    document_->swapPoses(rows[0], rows[1]);
  } else if (document_->currentRow() >= 0 && document_->currentRow() + 1 < document_->poseCount()) {
    document_->swapPoses(document_->currentRow(), document_->currentRow() + 1);
  } else {
    showMessage(QStringLiteral("Swap: select two poses (Ctrl+click), or one pose that has a next one"), true);
  }
}

void MainWindow::addBottomTab(QDockWidget* dock) {
  if (auto* curves = findChild<QDockWidget*>(QStringLiteral("curvesDock"))) {
    tabifyDockWidget(curves, dock);
    curves->raise();
  } else {
    addDockWidget(Qt::BottomDockWidgetArea, dock);
  }
}

void MainWindow::showEvent(QShowEvent* event) {
  QMainWindow::showEvent(event);
  if (sized_) return;
  sized_ = true;
  applyDefaultSizes();
  // the keyboard starts on the pose table (arrows walk the poses), not in a field whose blinking
  // cursor would repaint an idle window twice a second
  sequence_->table()->setFocus(Qt::OtherFocusReason);
  // the user's own layout from the last session
  QSettings settings;
  if (const QByteArray state = settings.value(QStringLiteral("layout/docks")).toByteArray(); !state.isEmpty())
    restored_ = restoreState(state, layoutVersion);  // (a layout of an older editor is refused by its version)
  // the window system may still give the window its size (-geometry, a tiling window manager)
  settling_.setRemainingTime(1500);
}

void MainWindow::resizeEvent(QResizeEvent* event) {
  QMainWindow::resizeEvent(event);
  if (sized_ && !restored_ && !settling_.hasExpired()) applyDefaultSizes();
}

void MainWindow::applyDefaultSizes() {
  // at 1280x800: the sliders 340 px, the 3D view 530 and the pose sequence the rest (410), the
  // time line a third of the height; a larger screen gives the 3D view and the curves the most
  auto* joints = findChild<QDockWidget*>(QStringLiteral("jointsDock"));
  auto* curves = findChild<QDockWidget*>(QStringLiteral("curvesDock"));
  auto* centre = findChild<QDockWidget*>(QStringLiteral("bodyDock"));
  const int w = width(), h = height();
  const int jointsWidth = std::clamp(w / 4, 340, 460);
  if (centre) resizeDocks({joints, centre}, {jointsWidth, std::clamp(w * 42 / 100, 530, 1000)}, Qt::Horizontal);
  else if (joints) resizeDocks({joints}, {jointsWidth}, Qt::Horizontal);
  if (curves) resizeDocks({curves}, {std::clamp(h * 34 / 100, 272, 420)}, Qt::Vertical);
  layout()->activate();
  // the layout as built, for View > Reset Layout
  defaultLayout_ = saveState(layoutVersion);
}

std::vector<std::pair<QString, QString>> MainWindow::shortcutList() const {
  // every action with a shortcut, from the actions themselves (none is forgotten), by name
  std::vector<std::pair<QString, QString>> out;
  for (QAction* a : findChildren<QAction*>()) {
    if (a->shortcuts().isEmpty()) continue;
    QStringList keys;
    for (const QKeySequence& k : a->shortcuts()) keys << k.toString(QKeySequence::NativeText);
    const QString name = a->text().remove(QLatin1Char('&')).remove(QStringLiteral("…")).trimmed();
    const std::pair<QString, QString> row{name, keys.join(QStringLiteral(", "))};
    if (std::find(out.begin(), out.end(), row) == out.end()) out.push_back(row);
  }
  std::sort(out.begin(), out.end());
  return out;
}

void MainWindow::showShortcuts() {
  QDialog dialog(this);
  dialog.setWindowTitle(QStringLiteral("Keyboard shortcuts"));
  auto* layout = new QVBoxLayout(&dialog);
  const auto list = shortcutList();
  auto* table = new QTableWidget(static_cast<int>(list.size()), 2, &dialog);
  table->setHorizontalHeaderLabels({QStringLiteral("Action"), QStringLiteral("Keys")});
  table->verticalHeader()->hide();
  table->setEditTriggers(QAbstractItemView::NoEditTriggers);
  for (std::size_t i = 0; i < list.size(); ++i) {
    table->setItem(static_cast<int>(i), 0, new QTableWidgetItem(list[i].first));
    table->setItem(static_cast<int>(i), 1, new QTableWidgetItem(list[i].second));
  }
  table->resizeColumnsToContents();
  table->horizontalHeader()->setStretchLastSection(true);
  layout->addWidget(table);
  auto* close = new QDialogButtonBox(QDialogButtonBox::Close, &dialog);
  connect(close, &QDialogButtonBox::rejected, &dialog, &QDialog::reject);
  layout->addWidget(close);
  dialog.resize(460, 520);
  dialog.exec();
}

void MainWindow::saveLayout() const {
  QSettings settings;
  settings.setValue(QStringLiteral("layout/docks"), saveState(layoutVersion));
}

void MainWindow::resetLayout() {
  if (defaultLayout_.isEmpty()) return;
  restoreState(defaultLayout_, layoutVersion);  // (floating, visibility, places and sizes of every dock)
  QSettings().remove(QStringLiteral("layout"));
  showMessage(QStringLiteral("The layout is back as the editor first showed it."), false);
}

void MainWindow::closeEvent(QCloseEvent* event) {
  if (!files_->maybeSave()) return event->ignore();
  if (sized_) saveLayout();  // the docks, their sizes and places, for the next session
  event->accept();
}

void MainWindow::dragEnterEvent(QDragEnterEvent* event) {
  const auto urls = event->mimeData()->urls();
  if (!urls.isEmpty() && urls.first().isLocalFile()) {
    // a motion file of any format KME reads (libkme's one table), or a robot description (.xml)
    const QString path = urls.first().toLocalFile();
    if (kme::format_from_path(path.toStdString()) || path.endsWith(QLatin1String(".xml"), Qt::CaseInsensitive))
      event->acceptProposedAction();
  }
}

void MainWindow::dropEvent(QDropEvent* event) {
  const QString path = event->mimeData()->urls().first().toLocalFile();
  event->acceptProposedAction();
  // an .xml is a robot description when it loads as one, else a motion (an FC Portugal slot behavior)
  if (path.endsWith(QLatin1String(".xml"), Qt::CaseInsensitive) && kme::find_robot(path.toStdString()).robot)
    files_->chooseRobot(path);
  else
    files_->openPath(path);
}

}  // namespace kme::editor
