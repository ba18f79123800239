// The Simulator menu: stand the simulated robot up, lay it face up or face down (to design a
// stand-up), pause / resume, slow motion; and the alert when the simulator reports a fall. Its
// actions are enabled while the editor is connected to a server that can do them (sim backend;
// pause and pace also on ideal).
#pragma once

#include <QObject>

class QAction;
class QActionGroup;
class QMenu;
class QWidget;

namespace kme::editor {

class RobotLink;
struct SimStatus;

class SimulatorMenu final : public QObject {
  Q_OBJECT
 public:
  SimulatorMenu(RobotLink* link, QWidget* parent);
  QMenu* menu() const { return menu_; }

  QAction* standUp = nullptr;
  QAction* layFaceUp = nullptr;
  QAction* layFaceDown = nullptr;
  QAction* laySideLeft = nullptr;
  QAction* laySideRight = nullptr;
  QAction* pause = nullptr;  // checkable
  QActionGroup* pace = nullptr;  // 1x, 1/2, 1/4, 1/10 (data: the time factor)

 signals:
  // the simulator reported a fall (the window shows it); cleared: the robot stands again
  void fellChanged(bool fallen, const QString& text);
  // what an action did ("The simulated robot lies face up"), for the status bar and Messages
  void message(const QString& text, bool isError);

 private:
  void onStatus(const SimStatus& status);

  RobotLink* link_;
  QMenu* menu_;
};

}  // namespace kme::editor
