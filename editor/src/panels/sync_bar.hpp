// Above the sliders: do they show the robot? "Sliders show the robot's commanded pose", or how
// many differ from it; under it Send to robot (in the go-to time) and Show robot's pose.
#pragma once

#include <QWidget>

#include "panels/status_label.hpp"

class QDoubleSpinBox;
class QGridLayout;
class QLabel;

namespace kme::editor {

class RobotSync;
class RobotController;
struct EditorActions;

class SyncBar final : public QWidget {
  Q_OBJECT
 public:
  SyncBar(RobotController* controller, const EditorActions& actions, QWidget* parent = nullptr);
  QLabel* stateLabel() const { return state_; }
  QDoubleSpinBox* goToTimeBox() const { return time_; }
  // a widget at the right of the state line (the store scope)
  void setCornerWidget(QWidget* widget);

 private:
  void refresh();

  RobotController* controller_;
  RobotSync* sync_;
  QGridLayout* grid_;
  StatusLabel* state_;
  QDoubleSpinBox* time_;
};

}  // namespace kme::editor
