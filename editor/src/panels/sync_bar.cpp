#include "panels/sync_bar.hpp"

#include <QAction>
#include <QDoubleSpinBox>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QToolButton>

#include "editor_actions.hpp"
#include "panels/status_label.hpp"
#include "robot_controller.hpp"
#include "robot_sync.hpp"

namespace kme::editor {

SyncBar::SyncBar(RobotController* controller, const EditorActions& a, QWidget* parent)
    : QWidget(parent), controller_(controller), sync_(controller->sync()) {
  // the state on its own line (a side panel is narrow), the buttons under it
  grid_ = new QGridLayout(this);
  grid_->setContentsMargins(6, 0, 6, 0);
  grid_->setVerticalSpacing(2);
  state_ = new StatusLabel(2);  // a narrow panel wraps it onto its two lines, never more
  state_->setObjectName(QStringLiteral("syncState"));
  grid_->addWidget(state_, 0, 0);
  auto* buttons = new QHBoxLayout;
  buttons->setContentsMargins(0, 0, 0, 0);
  for (QAction* action : {a.sendSliders, a.showRobot}) {
    auto* b = new QToolButton;
    b->setDefaultAction(action);
    b->setToolButtonStyle(Qt::ToolButtonTextOnly);
    buttons->addWidget(b);
    if (action == a.sendSliders) {
      buttons->addWidget(new QLabel(QStringLiteral("in")));
      time_ = new QDoubleSpinBox;
      time_->setObjectName(QStringLiteral("goToTime"));
      time_->setRange(RobotSync::minimumTransition, 60.0);
      time_->setDecimals(1);
      time_->setSingleStep(0.5);
      time_->setSuffix(QStringLiteral(" s"));
      time_->setValue(controller_->goToSeconds());
      time_->setToolTip(QStringLiteral("how long Send to robot takes (the server may stretch it to its velocity limits)"));
      buttons->addWidget(time_);
    }
  }
  buttons->addStretch(1);
  grid_->addLayout(buttons, 1, 0, 1, 2);
  grid_->setColumnStretch(0, 1);
  connect(time_, &QDoubleSpinBox::valueChanged, controller_, &RobotController::setGoToSeconds);
  connect(sync_, &RobotSync::changed, this, &SyncBar::refresh);
  refresh();
}

void SyncBar::setCornerWidget(QWidget* widget) { grid_->addWidget(widget, 0, 1, Qt::AlignTop | Qt::AlignRight); }

void SyncBar::refresh() {
  QString text, colour;
  if (!sync_->robotKnown()) {
    text = QStringLiteral("Not connected: the sliders are the pose being edited");
    colour = QStringLiteral("#707070");
  } else if (const int n = sync_->differingCount(); n == 0) {
    text = QStringLiteral("● The sliders show the robot's commanded pose");
    colour = QStringLiteral("#108030");
  } else {
    text = QStringLiteral("▲ %1 %2 from the robot (tinted; ▴ marks the robot): a slider you move sends only its joint")
               .arg(n)
               .arg(n == 1 ? QStringLiteral("slider differs") : QStringLiteral("sliders differ"));
    colour = QStringLiteral("#B05000");
  }
  if (state_->text() == text) return;
  state_->setStatus(text);
  state_->setStyleSheet(QStringLiteral("color: %1; font-weight: bold;").arg(colour));
}

}  // namespace kme::editor
