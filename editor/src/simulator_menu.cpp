#include "simulator_menu.hpp"

#include <cmath>

#include <QAction>
#include <QActionGroup>
#include <QMenu>

#include "robot_link.hpp"

namespace kme::editor {

SimulatorMenu::SimulatorMenu(RobotLink* link, QWidget* parent)
    : QObject(parent), link_(link), menu_(new QMenu(QStringLiteral("&Simulator"), parent)) {
  menu_->setObjectName(QStringLiteral("simulatorMenu"));
  auto make = [&](const QString& text, const QString& name, const QString& tip) {
    auto* a = menu_->addAction(text);
    a->setObjectName(name);
    a->setToolTip(tip);
    a->setStatusTip(tip);
    return a;
  };
  standUp = make(QStringLiteral("Stand &Up"), QStringLiteral("actionSimStandUp"),
                 QStringLiteral("The simulated robot stands at its rest pose again (what runs stops; stiffness stays)"));
  layFaceUp = make(QStringLiteral("Lay Face U&p"), QStringLiteral("actionSimFaceUp"),
                   QStringLiteral("The simulated robot lies on its back, its joints as they are: design a stand-up"));
  layFaceDown = make(QStringLiteral("Lay Face &Down"), QStringLiteral("actionSimFaceDown"),
                     QStringLiteral("The simulated robot lies on its front, its joints as they are"));
  laySideLeft = make(QStringLiteral("Lay on Its &Left Side"), QStringLiteral("actionSimSideLeft"),
                     QStringLiteral("The simulated robot lies on its left side, its joints as they are"));
  laySideRight = make(QStringLiteral("Lay on Its &Right Side"), QStringLiteral("actionSimSideRight"),
                      QStringLiteral("The simulated robot lies on its right side, its joints as they are"));
  menu_->addSeparator();
  pause = make(QStringLiteral("&Pause"), QStringLiteral("actionSimPause"),
               QStringLiteral("Stop the simulated time: physics and motions stand still"));
  pause->setCheckable(true);
  pause->setShortcut(QKeySequence(QStringLiteral("Ctrl+Shift+Space")));
  auto* paceMenu = menu_->addMenu(QStringLiteral("Slow &Motion"));
  pace = new QActionGroup(this);
  for (double f : {1.0, 0.5, 0.25, 0.1}) {
    auto* a = paceMenu->addAction(f == 1 ? QStringLiteral("Real time") : QStringLiteral("%1× slower").arg(1 / f));
    a->setObjectName(QStringLiteral("actionSimPace%1").arg(static_cast<int>(std::lround(100 * f))));
    a->setCheckable(true);
    a->setData(f);
    a->setChecked(f == 1);
    pace->addAction(a);
  }

  connect(standUp, &QAction::triggered, this, [this] {
    link_->simReset(SimPlacement::standing);
    emit fellChanged(false, {});
    emit message(QStringLiteral("The simulated robot stands at its rest pose again (what ran stopped)."), false);
  });
  const auto lay = [this](SimPlacement how, const QString& where) {
    link_->simReset(how);
    emit message(QStringLiteral("The simulated robot lies %1, its joints as they were.").arg(where), false);
  };
  connect(layFaceUp, &QAction::triggered, this, [lay] { lay(SimPlacement::faceUp, QStringLiteral("face up")); });
  connect(layFaceDown, &QAction::triggered, this, [lay] { lay(SimPlacement::faceDown, QStringLiteral("face down")); });
  connect(laySideLeft, &QAction::triggered, this, [lay] { lay(SimPlacement::sideLeft, QStringLiteral("on its left side")); });
  connect(laySideRight, &QAction::triggered, this, [lay] { lay(SimPlacement::sideRight, QStringLiteral("on its right side")); });
  connect(pause, &QAction::triggered, this, [this](bool on) { link_->simPause(on); });
  connect(pace, &QActionGroup::triggered, this, [this](QAction* a) { link_->simTimeFactor(a->data().toDouble()); });
  connect(link_, &RobotLink::simStatusChanged, this, &SimulatorMenu::onStatus);
  connect(link_, &RobotLink::robotFell, this, [this](double t) {
    emit fellChanged(true, std::isfinite(t) ? QStringLiteral("The robot fell (at %1 s of simulated time). Simulator ▸ Stand Up "
                                                             "puts it back on its feet.")
                                                  .arg(t, 0, 'f', 1)
                                            : QStringLiteral("The robot fell. Simulator ▸ Stand Up puts it back on its feet."));
  });
  onStatus(link_->simStatus());
}

void SimulatorMenu::onStatus(const SimStatus& status) {
  for (QAction* a : {standUp, layFaceUp, layFaceDown, laySideLeft, laySideRight}) a->setEnabled(status.simulated);
  pause->setEnabled(status.simTime);
  pace->setEnabled(status.simTime);
  pause->setChecked(status.paused);
  for (QAction* a : pace->actions())
    if (std::fabs(a->data().toDouble() - status.timeFactor) < 1e-9) a->setChecked(true);
  const QString why = status.simulated ? QString()
                      : status.simTime ? QStringLiteral(" (the ideal backend has no physics)")
                                       : QStringLiteral(" (needs a kme-server with --backend sim)");
  menu_->setToolTip(why);
}

}  // namespace kme::editor
