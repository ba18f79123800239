#include "panels/playback_panel.hpp"

#include "panels/status_label.hpp"

#include <QAction>
#include <QDoubleSpinBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QToolButton>

#include "document.hpp"
#include "kme/interpolation/trajectory.hpp"
#include "editor_actions.hpp"
#include "panels/flow_layout.hpp"
#include "robot_controller.hpp"

namespace kme::editor {

PlaybackPanel::PlaybackPanel(Document* document, RobotController* controller, const EditorActions& a, QWidget* parent)
    : QWidget(parent), document_(document), controller_(controller) {
  auto* layout = new FlowLayout(this, 4);
  layout->setContentsMargins(4, 2, 4, 2);
  auto* title = new QLabel(QStringLiteral("Playback:"));
  title->setStyleSheet(QStringLiteral("font-weight: bold;"));
  title->setMinimumHeight(28);
  layout->addWidget(title);
  for (QAction* action : {a.play, a.step, a.stop}) {
    auto* b = new QToolButton;
    b->setDefaultAction(action);
    b->setToolButtonStyle(Qt::ToolButtonTextOnly);
    b->setMinimumSize(84, 28);
    layout->addWidget(b);
  }
  auto* scaleBox = new QWidget;
  auto* scaleLayout = new QHBoxLayout(scaleBox);
  scaleLayout->setContentsMargins(12, 0, 12, 0);
  scaleLayout->addWidget(new QLabel(QStringLiteral("time scale")));
  scale_ = new QDoubleSpinBox;
  scale_->setObjectName(QStringLiteral("timeScale"));
  scale_->setRange(0.1, 10.0);
  scale_->setDecimals(2);
  scale_->setSingleStep(0.1);
  scale_->setValue(controller_->timeScale());
  scale_->setPrefix(QStringLiteral("× "));
  scale_->setToolTip(QStringLiteral("every transition time is multiplied by this when playing: 2 = twice as slow"));
  scaleLayout->addWidget(scale_);
  layout->addWidget(scaleBox);
  // one line of room for the longest it says, whatever it says: the buttons and the table stay put
  state_ = new StatusLabel(1, 60);
  state_->setObjectName(QStringLiteral("playbackState"));
  layout->addWidget(state_);

  connect(scale_, &QDoubleSpinBox::valueChanged, this, [this](double v) {
    controller_->setTimeScale(v);
    refresh();
  });
  connect(controller_, &RobotController::cursorChanged, this, &PlaybackPanel::refresh);
  connect(controller_, &RobotController::playingChanged, this, &PlaybackPanel::refresh);
  connect(document_, &Document::motionEdited, this, &PlaybackPanel::refresh);
  connect(document_, &Document::motionReset, this, &PlaybackPanel::refresh);
  refresh();
}

// the motion's length on the Curves view's axis (from pose 1, as played at this time scale:
// velocity limits stretch segments), then the time pose 1 takes from wherever the robot is
QString PlaybackPanel::idleText(int poses) const {
  const kme::Motion& m = document_->motion();
  if (poses == 0 || m.joints != document_->robot().joint_names()) return QStringLiteral("idle — %1 poses").arg(poses);
  kme::ResolveOptions options;
  options.time_scale = controller_->timeScale();
  const kme::Trajectory played = kme::resolve(m, kme::joint_limits(document_->robot()), options);
  const double reach = m.poses.front().time * controller_->timeScale();
  return QStringLiteral("idle — %1 poses, %2 s from pose 1 (%3)")
      .arg(poses)
      .arg(played.duration(), 0, 'f', 2)
      .arg(reach > 0 ? QStringLiteral("+%1 s to reach it").arg(reach, 0, 'f', 2)
                     : QStringLiteral("reached at the joints' speed"));
}

void PlaybackPanel::refresh() {
  const int n = document_->poseCount();
  const int at = controller_->cursor();
  const QString where = at >= 0 ? QStringLiteral("pose %1 of %2").arg(at + 1).arg(n) : QStringLiteral("%1 poses").arg(n);
  switch (controller_->playing()) {
    case RobotController::Playing::motion: state_->setStatus(QStringLiteral("playing… ") + where); break;
    case RobotController::Playing::step: state_->setStatus(QStringLiteral("stepping to ") + where); break;
    case RobotController::Playing::idle:
      state_->setStatus(idleText(n) + (at >= 0 ? QStringLiteral(" — cursor at pose %1").arg(at + 1) : QString()));
      break;
  }
}

}  // namespace kme::editor
