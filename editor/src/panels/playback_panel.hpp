// Play (continuously from the selected pose), Step (one transition per click), Stop (the robot
// holds), and the global time scale for playback.
#pragma once

#include <QWidget>

#include "panels/status_label.hpp"

class QDoubleSpinBox;
class QLabel;

namespace kme::editor {



class Document;
class RobotController;
struct EditorActions;

class PlaybackPanel final : public QWidget {
  Q_OBJECT
 public:
  PlaybackPanel(Document* document, RobotController* controller, const EditorActions& actions, QWidget* parent = nullptr);
  QDoubleSpinBox* timeScaleBox() const { return scale_; }
  QLabel* stateLabel() const { return state_; }

 private:
  void refresh();
  QString idleText(int poses) const;

  Document* document_;
  RobotController* controller_;
  QDoubleSpinBox* scale_;
  StatusLabel* state_;
};

}  // namespace kme::editor
