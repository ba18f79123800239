// body_dock.cpp - the 3D view's dock: scene, view, toolbar, and what they follow.
#include "body_dock.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <numbers>
#include <string>

#include <QAction>
#include <QCheckBox>
#include <QComboBox>
#include <QDialog>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGuiApplication>
#include <QMenu>
#include <QTimer>
#include <QToolButton>
#include <QMenuBar>
#include <QToolBar>
#include <QVBoxLayout>

#include "body_scene.hpp"
#include "cartesian_drag.hpp"
#include "body_view.hpp"
#include "document.hpp"
#include "kme/analysis/analysis.hpp"
#include "kme/analysis/fix.hpp"
#include "kme/analysis/self_collision.hpp"
#include "kme/body/motion_balance.hpp"
#include "kme/body/scene.hpp"
#include "kme/interpolation/trajectory.hpp"
#include "main_window.hpp"
#include "motion_findings.hpp"
#include "panels/message_panel.hpp"
#include "panels/sequence_panel.hpp"
#include "robot_controller.hpp"
#include "panels/slider_panel.hpp"
#include "pose_table_model.hpp"
#include "robot_link.hpp"
#include "simulator_menu.hpp"

namespace kme::editor {

namespace {

constexpr double kLiveChange = 1e-4;  // rad: a live pose closer than this to the last is not redrawn

QColor to_qcolor(const std::array<float, 4>& c) { return QColor::fromRgbF(c[0], c[1], c[2]); }

QString support_text(const body::BodyModel& model, const body::Balance& b) {
  QStringList feet;
  for (int f : b.support.feet) feet << QString::fromStdString(model.feet()[static_cast<std::size_t>(f)].name);
  return feet.isEmpty() ? QStringLiteral("no foot on the ground") : feet.join(QStringLiteral(" + "));
}

// the pose table's balance column: every pose as the robot holds it, standing on its soles
PoseTableModel::BalanceProvider balance_provider(body::BodyModelPtr model) {
  return [model](const kme::Motion& motion) {
    std::vector<PoseTableModel::PoseBalance> out;
    const RobotDescription& robot = model->robot();
    if (motion.poses.empty() || motion.joints != robot.joint_names()) return out;
    const Trajectory t = resolve(motion, joint_limits(robot));
    const body::MotionBalance b = body::motion_balance(model, t, 0);
    out.assign(motion.poses.size(), {});
    std::vector<bool> seen(motion.poses.size(), false);
    for (std::size_t s = 0; s < b.poses.size(); ++s) {
      const std::size_t p = b.pose[s];
      if (p >= out.size()) continue;
      out[p] = {b.poses[s].margin, to_qcolor(body::margin_colour(b.poses[s].margin)), support_text(*model, b.poses[s])};
      seen[p] = true;
    }
    for (bool s : seen)
      if (!s) return std::vector<PoseTableModel::PoseBalance>{};
    return out;
  };
}

// kme check's analysis on the body model, for the pose table, the Curves view and the 3D view
MotionFindings::Provider findings_provider(body::BodyModelPtr model) {
  return [model](const kme::Motion& motion) {
    if (motion.joints != model->robot().joint_names()) return std::vector<kme::Finding>{};
    return analysis::analyze(motion, model, {}).findings;
  };
}

// "fix this": kme fix's stretch of one pose's transition and clamp of one pose (to the limits)
MotionFindings::Fixers fixers(body::BodyModelPtr model) {
  MotionFindings::Fixers f;
  auto said = [model](const analysis::FixResult& r, const kme::Motion& motion, QString* what) -> std::optional<kme::Motion> {
    if (r.changes.empty()) return std::nullopt;
    QStringList words;
    for (const auto& c : r.changes) words << QString::fromStdString(analysis::describe(c, motion, model->robot()));
    if (what) *what = words.join(QStringLiteral("; "));
    return r.motion;
  };
  f.stretch = [model, said](const kme::Motion& motion, int pose, QString* what) {
    const auto r = analysis::stretch_pose(motion, model, {}, pose);
    if (r.changes.empty() && what)
      *what = r.unfixed.empty() ? QStringLiteral("pose %1: nothing that stretching fixes").arg(pose + 1)
                                : QStringLiteral("pose %1: stretching does not fix it: %2").arg(pose + 1).arg(QString::fromStdString(r.unfixed[0].message));
    return said(r, motion, what);
  };
  f.clamp = [model, said](const kme::Motion& motion, int pose, QString* what) {
    return said(analysis::clamp(motion, model->robot(), 0.0, pose), motion, what);
  };
  return f;
}

}  // namespace

BodyDock::BodyDock(MainWindow* window) : QDockWidget(QStringLiteral("3D View"), window), window_(window) {
  setObjectName(QStringLiteral("bodyDock"));
  setFeatures(QDockWidget::DockWidgetMovable | QDockWidget::DockWidgetFloatable | QDockWidget::DockWidgetClosable);
  auto* content = new QWidget;
  auto* layout = new QVBoxLayout(content);
  layout->setContentsMargins(2, 2, 2, 2);
  layout->setSpacing(2);
  tools_ = new QToolBar;
  tools_->setIconSize(QSize(16, 16));
  tools_->setToolButtonStyle(Qt::ToolButtonTextOnly);
  auto preset = [this](const QString& text, BodyScene::Preset p, const QString& tip) {
    auto* a = tools_->addAction(text, this, [this, p] { applyPreset(static_cast<int>(p)); });
    a->setToolTip(tip);
    a->setObjectName(QStringLiteral("actionView") + text);
  };
  preset(QStringLiteral("Front"), BodyScene::Preset::front, QStringLiteral("from the front: its left side on your right"));
  preset(QStringLiteral("Side"), BodyScene::Preset::side, QStringLiteral("from its left side"));
  preset(QStringLiteral("Top"), BodyScene::Preset::top, QStringLiteral("from above"));
  preset(QStringLiteral("3/4"), BodyScene::Preset::three_quarter, QStringLiteral("from its front right, a little above"));
  tools_->addSeparator();
  ghost_ = tools_->addAction(QStringLiteral("Live ghost"));
  ghost_->setObjectName(QStringLiteral("actionGhost"));
  ghost_->setCheckable(true);
  ghost_->setChecked(true);
  ghost_->setToolTip(QStringLiteral("show the connected robot's measured pose as a blue ghost"));
  connect(ghost_, &QAction::toggled, this, [this] {
    if (scene_ && !ghost_->isChecked()) scene_->clearLive();
    if (ghost_->isChecked() && !live_.empty()) showLive(live_);
    refreshInfo();
    view_->update();
  });
  layout->addWidget(tools_);
  drag_ = new CartesianDrag(window_->document(), window_->link(), this);
  buildPoseTools();
  layout->addWidget(pose_);
  view_ = new BodyView;
  view_->setToolTip(QStringLiteral("left drag: turn (on the robot: move that body) · right drag: move · wheel: zoom toward the mouse · "
                                   "click a body: its chain's sliders · Shift+drag: turn"));
  layout->addWidget(view_, 1);
  setWidget(content);

  Document* doc = window_->document();
  RobotLink* link = window_->link();
  connect(doc, &Document::poseChanged, this, &BodyDock::showPose);
  // a simulation found poses lying (or an edit made that stale): draw them as found
  connect(window_->sequence()->model(), &PoseTableModel::lyingChanged, this, &BodyDock::showPose);
  connect(doc, &Document::robotChanged, this, &BodyDock::rebuildScene);
  // a playback starts, moves on or ends: how the robot is placed and what the info line says
  connect(window_->controller(), &RobotController::playingChanged, this, &BodyDock::showPose);
  connect(window_->controller(), &RobotController::cursorChanged, this, &BodyDock::showPose);
  // another motion: the robot back in the middle of the view
  connect(doc, &Document::motionReset, this, [this] {
    if (!scene_) return;
    scene_->resetPlacement();
    applyPreset(preset_);
  });
  connect(link, &RobotLink::measuredPoseReceived, this, [this](const std::vector<double>& v) {
    live_ = v;
    if (ghost_->isChecked()) showLive(v);
  });
  connect(link, &RobotLink::sensorsChanged, this, [this](const SensorValues& values) {
    double roll = NAN, pitch = NAN;
    for (const auto& [name, v] : values) {
      if (name == QLatin1String("angle.x")) roll = v;
      if (name == QLatin1String("angle.y")) pitch = v;
    }
    if (std::isfinite(roll) && std::isfinite(pitch)) torso_ = std::array<double, 2>{roll, pitch};
  });
  connect(link, &RobotLink::stateChanged, this, [this](LinkState state) {
    if (state == LinkState::connected) return;
    live_.clear();
    torso_.reset();
    if (scene_) scene_->clearLive();
    view_->setBanner({});
    refreshInfo();
    view_->update();
  });
  connect(window_->simulator(), &SimulatorMenu::fellChanged, this, [this](bool fallen) {
    view_->setBanner(fallen ? QStringLiteral("⚠ The robot fell<br><span style=\"font-weight:normal\">Simulator ▸ Stand Up</span>")
                            : QString());
  });
  connect(view_, &BodyView::bodyClicked, this, &BodyDock::selectBody);
  connect(view_, &BodyView::dragStarted, this, [this](int body, const body::Vec3& p) {
    selectBody(body);
    drag_->begin(body, p);
  });
  connect(view_, &BodyView::dragMoved, drag_, &CartesianDrag::move);
  connect(view_, &BodyView::dragFinished, drag_, &CartesianDrag::finish);
  // the drag's summary stays a moment after it, then the info line is the pose's again
  connect(view_, &BodyView::dragFinished, this, [this] {
    QTimer::singleShot(3000, this, [this] {
      if (drag_->active()) return;
      chainText_.clear();
      refreshInfo();
    });
  });
  connect(drag_, &CartesianDrag::solved, this, [this](const QString& text) {
    chainText_ = text;
    refreshInfo();
  });
  connect(drag_, &CartesianDrag::message, window_, &MainWindow::showMessage);
  connect(link, &RobotLink::simStatusChanged, this, [this](const SimStatus& s) {
    hand_->setEnabled(s.simulated);
    if (!s.simulated && hand_->isChecked()) hand_->setChecked(false);
  });
  connect(view_, &BodyView::viewChanged, this, [this] { cameraMoved_ = true; });
  // a new size keeps the whole robot in view until the user moves the camera
  connect(view_, &BodyView::resized, this, [this] {
    if (!cameraMoved_) applyPreset(preset_);
  });
  connect(window_->sliders(), &SliderPanel::chainSelected, this, [this](int chain) {
    if (!scene_ || scene_->highlightChain() == chain) return;
    scene_->setHighlightChain(chain);
    view_->update();
  });
  rebuildScene();
}

BodyDock::~BodyDock() {
  view_->setScene(nullptr);
  drag_->setScene(nullptr);
}

// the second row: how a drag poses the robot
void BodyDock::buildPoseTools() {
  pose_ = new QToolBar;
  pose_->setToolButtonStyle(Qt::ToolButtonTextOnly);
  auto toggle = [this](const QString& text, const QString& name, bool on, const QString& tip) {
    auto* a = pose_->addAction(text);
    a->setObjectName(name);
    a->setCheckable(true);
    a->setChecked(on);
    a->setToolTip(tip);
    return a;
  };
  keepFeet_ = toggle(QStringLiteral("Feet"), QStringLiteral("actionKeepFeet"), drag_->keepFeet,
                     QStringLiteral("keep feet: while you drag, the feet stay flat where they are (but a foot you drag)"));
  keepCom_ = toggle(QStringLiteral("CoM"), QStringLiteral("actionKeepCom"), drag_->keepCom,
                    QStringLiteral("keep the centre of mass over the feet that stay (implies Feet)"));
  mirror_ = toggle(QStringLiteral("Mirror"), QStringLiteral("actionMirrorDrag"), drag_->mirror,
                   QStringLiteral("mirror mode: the other side follows the dragged chain mirrored"));
  connect(keepFeet_, &QAction::toggled, this, [this](bool on) {
    drag_->keepFeet = on;
    if (!on && keepCom_->isChecked()) keepCom_->setChecked(false);
  });
  connect(keepCom_, &QAction::toggled, this, [this](bool on) {
    drag_->keepCom = on;
    if (on && !keepFeet_->isChecked()) keepFeet_->setChecked(true);
  });
  connect(mirror_, &QAction::toggled, this, [this](bool on) { drag_->mirror = on; });
  auto* lock = new QToolButton;
  lock->setText(QStringLiteral("Lock"));
  lock->setObjectName(QStringLiteral("lockButton"));
  lock->setToolTip(QStringLiteral("chains a drag must not move (a chain whose stiffness is off is locked too)"));
  lock->setPopupMode(QToolButton::InstantPopup);
  lockMenu_ = new QMenu(lock);
  lock->setMenu(lockMenu_);
  pose_->addWidget(lock);
  auto* target = pose_->addAction(QStringLiteral("Target…"), this, &BodyDock::askTarget);
  target->setObjectName(QStringLiteral("actionIkTarget"));
  target->setToolTip(QStringLiteral("put a body at a position you type (metres, the torso's frame)"));
  // the simulator's hand: a toggle, with Let go in its menu
  hand_ = new QAction(QStringLiteral("Hand"), this);
  hand_->setObjectName(QStringLiteral("actionHand"));
  hand_->setCheckable(true);
  hand_->setToolTip(QStringLiteral("the simulator: a drag moves the live robot's limp chain by hand (sim_hand), so you "
                                   "can capture the pose; the arrow: Let go"));
  hand_->setEnabled(false);
  letGo_ = new QAction(QStringLiteral("Let go"), this);
  letGo_->setObjectName(QStringLiteral("actionLetGo"));
  letGo_->setEnabled(false);
  connect(letGo_, &QAction::triggered, this, [this] { drag_->letGo(); });
  auto* handButton = new QToolButton;
  handButton->setDefaultAction(hand_);
  handButton->setPopupMode(QToolButton::MenuButtonPopup);
  auto* handMenu = new QMenu(handButton);
  handMenu->addAction(letGo_);
  handButton->setMenu(handMenu);
  pose_->addWidget(handButton);
  connect(hand_, &QAction::toggled, this, [this](bool on) {
    drag_->handMode = on;
    if (scene_) scene_->setPickLive(on);
    letGo_->setEnabled(on);
    if (!on) drag_->letGo();
  });
}

void BodyDock::fillLockMenu() {
  lockMenu_->clear();
  if (!scene_) return;
  const auto& robot = scene_->model()->robot();
  for (std::size_t c = 0; c < robot.chains.size(); ++c) {
    auto* a = lockMenu_->addAction(QString::fromStdString(robot.chains[c].name));
    a->setCheckable(true);
    a->setChecked(drag_->lockedChains.count(static_cast<int>(c)) > 0);
    connect(a, &QAction::toggled, this, [this, c](bool on) {
      if (on) drag_->lockedChains.insert(static_cast<int>(c));
      else drag_->lockedChains.erase(static_cast<int>(c));
    });
  }
}

QString BodyDock::reachTarget(const QString& body, const std::array<double, 3>& position, bool keepOrientation) {
  const QString why = drag_->reach(body, position, keepOrientation);
  if (why.isEmpty()) {
    chainText_ = QStringLiteral("%1: on target").arg(body);
    refreshInfo();
  }
  return why;
}

void BodyDock::askTarget() {
  if (!scene_) return;
  const auto& model = *scene_->model();
  const mjModel* m = model.model();
  QDialog dialog(this);
  dialog.setWindowTitle(QStringLiteral("Move a body to a position"));
  auto* form = new QFormLayout(&dialog);
  auto* which = new QComboBox;
  for (int b = 1; b < m->nbody; ++b) which->addItem(QString::fromStdString(model.body_name(b)));
  for (int s = 0; s < m->nsite; ++s)
    if (const char* n = mj_id2name(m, mjOBJ_SITE, s)) which->addItem(QString::fromUtf8(n));
  form->addRow(QStringLiteral("Body or site"), which);
  QDoubleSpinBox* xyz[3];
  for (int k = 0; k < 3; ++k) {
    xyz[k] = new QDoubleSpinBox;
    xyz[k]->setRange(-5, 5);
    xyz[k]->setDecimals(3);
    xyz[k]->setSingleStep(0.005);
    xyz[k]->setSuffix(QStringLiteral(" m"));
    form->addRow(QStringLiteral("%1 (torso frame)").arg(QChar('x' + k)), xyz[k]);
  }
  auto fill = [&] {
    const std::string name = which->currentText().toStdString();
    body::Vec3 p{};
    const int b = model.body_id(name), s = model.site_id(name);
    if (b > 0) p = scene_->edited().to_root(scene_->edited().body_position(b));
    else if (s >= 0) p = scene_->edited().to_root(scene_->edited().site_position(s));
    for (int k = 0; k < 3; ++k) xyz[k]->setValue(p[static_cast<std::size_t>(k)]);
  };
  connect(which, &QComboBox::currentIndexChanged, &dialog, fill);
  fill();
  auto* orient = new QCheckBox(QStringLiteral("keep its orientation"));
  form->addRow(orient);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel);
  form->addRow(buttons);
  connect(buttons, &QDialogButtonBox::accepted, &dialog, &QDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, &dialog, &QDialog::reject);
  if (dialog.exec() != QDialog::Accepted) return;
  const QString why = reachTarget(which->currentText(), {xyz[0]->value(), xyz[1]->value(), xyz[2]->value()}, orient->isChecked());
  if (!why.isEmpty()) window_->showMessage(why, true);
}

void BodyDock::rebuildScene() {
  const RobotDescription& robot = window_->document()->robot();
  view_->setScene(nullptr);
  drag_->setScene(nullptr);
  std::string error;
  scene_ = BodyScene::create(robot, &error);
  auto* table = window_->sequence()->model();
  if (!scene_) {
    const QString why = robot.model_file.empty()
                            ? QStringLiteral("Robot %1 has no body model: its description names no <model> (MJCF or URDF). "
                                             "'kme robot import MODEL.xml' writes a description with one.")
                                  .arg(QString::fromStdString(robot.name))
                            : QStringLiteral("The body model of robot %1 did not load: %2")
                                  .arg(QString::fromStdString(robot.name), QString::fromStdString(error));
    view_->setScene(nullptr, why);
    table->setBalanceProvider({});
    window_->document()->findings()->setProvider({});
    collision_.reset();
    refreshInfo();
    return;
  }
  view_->setScene(scene_.get());
  drag_->setScene(scene_.get());
  drag_->lockedChains.clear();
  fillLockMenu();
  table->setBalanceProvider(balance_provider(scene_->model()));
  collision_ = std::make_unique<analysis::SelfCollision>(scene_->model());
  window_->document()->findings()->setProvider(findings_provider(scene_->model()), fixers(scene_->model()));
  showPose();
  applyPreset(static_cast<int>(BodyScene::Preset::front));
  if (!live_.empty() && ghost_->isChecked() && live_.size() == robot.size()) showLive(live_);
}

void BodyDock::applyPreset(int preset) {
  preset_ = preset;
  cameraMoved_ = false;
  if (!scene_) return;
  scene_->setPreset(static_cast<BodyScene::Preset>(preset), view_->aspect(), view_->infoShare());
  view_->update();
}

// how the robot lies in pose `row`: as the Simulation check found it, else, for the first pose of
// a motion that starts lying in it (its .kmotion "start"), as kme-server lays it down
std::optional<std::array<double, 2>> BodyDock::lyingIn(int row) const {
  if (auto found = window_->sequence()->model()->lyingAngles(row)) return found;
  const std::string& start = window_->document()->motion().start;
  if (row != 0) return std::nullopt;
  constexpr double quarter = std::numbers::pi / 2;
  const std::array<std::array<double, 2>, 4> angles = {{{0, -quarter}, {0, quarter}, {-quarter, 0}, {quarter, 0}}};
  for (std::size_t k = 0; k < kme::lying_start_words.size(); ++k) {
    const std::string_view word = kme::lying_start_words[k];
    if (start == word || start == std::string(word) + "@1") return angles[k];
  }
  return std::nullopt;
}

// while the robot plays, the sliders (and so the solid robot) follow its commanded pose: it is
// placed as the robot's IMU has its torso (on the ground, tilted so, when tilted past 15 degrees;
// else standing and judged on its feet), not as the row selected before the playback would lie
std::optional<std::array<double, 2>> BodyDock::placement() const {
  if (window_->controller()->playing() == RobotController::Playing::idle) return lyingIn(window_->document()->currentRow());
  if (!torso_) return std::nullopt;
  return tiltDegrees(*torso_) > 15 ? torso_ : std::nullopt;
}

double BodyDock::tiltDegrees(const std::array<double, 2>& rollPitch) {
  const double upright = std::cos(rollPitch[0]) * std::cos(rollPitch[1]);  // the torso's up . the world's up
  return std::acos(std::clamp(upright, -1.0, 1.0)) * 180 / std::numbers::pi;
}

void BodyDock::showPose() {
  if (!scene_) return;
  shown_ = window_->document()->pose();
  scene_->setPose(shown_, placement());
  // the bodies that collide in this pose are drawn red (the CoM and polygon turn red outside)
  std::vector<int> colliding;
  if (collision_) {
    std::vector<analysis::BodyContact> contacts;
    collision_->find(scene_->edited(), 0.0, contacts);
    for (const auto& c : contacts)
      for (int b : {c.body1, c.body2})
        if (std::find(colliding.begin(), colliding.end(), b) == colliding.end()) colliding.push_back(b);
  }
  scene_->setAlertBodies(std::move(colliding));
  refreshInfo();
  view_->update();
}

void BodyDock::showLive(const std::vector<double>& values) {
  if (!scene_ || values.size() != scene_->model()->robot().size()) return;
  // an idle robot streams the same pose: no new picture
  if (scene_->hasLive()) {
    const std::vector<double> now = scene_->live().pose();
    bool same = now.size() == values.size() && torso_.has_value() == shownTorso_.has_value();
    for (std::size_t j = 0; same && j < values.size(); ++j)
      same = !std::isfinite(values[j]) || std::fabs(values[j] - now[j]) < kLiveChange;
    for (std::size_t k = 0; same && torso_ && k < 2; ++k) same = std::fabs((*torso_)[k] - (*shownTorso_)[k]) < 0.01;
    if (same) return;
  }
  shownTorso_ = torso_;
  scene_->setLive(values, torso_);
  refreshInfo();
  view_->update();
}

void BodyDock::refreshInfo() {
  if (!scene_) {
    view_->setInfo({});
    return;
  }
  const body::Balance& b = scene_->balance();
  QString text;
  const auto* controller = window_->controller();
  const bool playing = controller->playing() != RobotController::Playing::idle;
  if (playing && controller->cursor() >= 0)
    text = QStringLiteral("<b>%1 pose %2 of %3</b> <span style=\"color:#606060\">(as commanded)</span><br>")
               .arg(controller->playing() == RobotController::Playing::motion ? QStringLiteral("Playing") : QStringLiteral("Stepping to"))
               .arg(controller->cursor() + 1)
               .arg(window_->document()->poseCount());
  if (scene_->lyingShown() && playing && torso_) {
    text += QStringLiteral("<b>Tilted %1°</b> <span style=\"color:#606060\">(as the robot's IMU has it; no support judged)</span>")
                .arg(tiltDegrees(*torso_), 0, 'f', 0);
  } else if (scene_->lyingShown()) {
    text += QStringLiteral("<b>Lying</b> <span style=\"color:#606060\">(%1; no support judged)</span>")
                .arg(window_->sequence()->model()->lyingAngles(window_->document()->currentRow())
                         ? QStringLiteral("as the simulation check found it")
                         : QStringLiteral("as the motion starts"));
  } else if (!scene_->model()->feet().empty()) {
    const QColor c = to_qcolor(body::margin_colour(b.margin)).darker(140);
    const QString margin = std::isfinite(b.margin) ? QStringLiteral("%1%2 mm").arg(b.margin >= 0 ? "+" : "").arg(1000 * b.margin, 0, 'f', 0)
                                                   : QStringLiteral("no support");
    text += QStringLiteral("Margin <b style=\"color:%1\">%2</b> <span style=\"color:#606060\">(%3)</span>")
               .arg(c.name(), margin, support_text(*scene_->model(), b));
  }
  if (scene_->hasLive())
    text += scene_->liveDiffers()
                ? QStringLiteral("<br><span style=\"color:#2060D0\">■</span> live robot, where it differs")
                : QStringLiteral("<br><span style=\"color:#2060D0\">■</span> live robot: as shown");
  if (!chainText_.isEmpty()) text += QStringLiteral("<br>") + chainText_;
  view_->setInfo(text);
}

void BodyDock::selectBody(int body) {
  if (!scene_) return;
  const int chain = body > 0 ? scene_->model()->chain_of_body(body) : -1;
  const auto& robot = scene_->model()->robot();
  chainText_ = chain >= 0 ? QStringLiteral("chain <b>%1</b> (%2)")
                                .arg(QString::fromStdString(robot.chains[static_cast<std::size_t>(chain)].name),
                                     QString::fromStdString(scene_->model()->body_name(body)))
                          : QString();
  scene_->setHighlightChain(chain);
  window_->sliders()->selectChain(chain);
  refreshInfo();
  view_->update();
}

namespace {
// MuJoCo's warnings (an OpenGL error, a model problem) go to the editor's Messages, not into a
// MUJOCO_LOG.TXT in the user's working directory; from any thread (the Simulation check runs
// MuJoCo in a worker), queued to the window's thread
std::atomic<MainWindow*> g_warnings_to{nullptr};
void forward_mujoco_warning(const char* text) {
  MainWindow* window = g_warnings_to.load();
  if (!window) return;
  const QString line = QStringLiteral("MuJoCo: %1").arg(QString::fromUtf8(text).trimmed());
  QMetaObject::invokeMethod(window, [window, line] { window->messages()->add(line, false); }, Qt::QueuedConnection);
}
}  // namespace

BodyDock* installBodyView(MainWindow* window) {
  g_warnings_to.store(window);
  mju_user_warning = forward_mujoco_warning;
  QObject::connect(window, &QObject::destroyed, [window] {
    MainWindow* expected = window;
    g_warnings_to.compare_exchange_strong(expected, nullptr);
  });
  auto* dock = new BodyDock(window);
  window->addCentreDock(dock);
  // its toggle in the View menu (made here if the window has none yet)
  QMenu* view = window->menu(QStringLiteral("View"));
  if (!view) {
    view = new QMenu(QStringLiteral("&View"), window);
    QMenu* help = window->menu(QStringLiteral("Help"));
    window->menuBar()->insertMenu(help ? help->menuAction() : nullptr, view);
  }
  QAction* toggle = dock->toggleViewAction();
  toggle->setText(QStringLiteral("&3D View"));
  toggle->setShortcut(QKeySequence(QStringLiteral("F3")));
  toggle->setObjectName(QStringLiteral("action3DView"));
  view->addAction(toggle);
  return dock;
}

}  // namespace kme::editor
