// Robot > Play on Several Robots…: the open motion on several kme-servers at one agreed moment (a
// dance, a demo; docs/protocol.md, Fleets), by kme::client::FleetPlayer, the one kme play uses.
// The addresses are one per line (the connected server first); the motion goes to each server
// whose joints are the motion's, by name and order, at the playback panel's time scale. The
// player runs in a thread of its own: the dialog shows the schedule, each server's start and the
// skew, and Messages gets them too. Stop stops every robot (they hold their poses).
#pragma once

#include <atomic>
#include <memory>
#include <thread>

#include <QDialog>

#include "kme/motion.hpp"

class QLabel;
class QPlainTextEdit;
class QPushButton;
class QSpinBox;

namespace kme::client {
class FleetPlayer;
}

namespace kme::editor {

class MainWindow;

class FleetDialog final : public QDialog {
  Q_OBJECT
 public:
  explicit FleetDialog(MainWindow* window);
  ~FleetDialog() override;

  QPlainTextEdit* addresses() const { return addresses_; }
  QPushButton* playButton() const { return play_; }
  QPushButton* stopButton() const { return stop_; }
  QLabel* status() const { return status_; }
  QSpinBox* domain() const { return domain_; }        // nullptr where the editor has no DDS
  QPushButton* findButton() const { return find_; }   // adds the servers announced on domain()
  bool playing() const { return worker_.joinable() && !finished_; }

 signals:
  void finished(bool completed, const QString& report);

 private:
  void startPlaying();
  void stopPlaying();
  void say(const QString& text, bool error);
  void findServers();

  MainWindow* window_;
  QPlainTextEdit* addresses_;
  QPushButton* play_;
  QPushButton* stop_;
  QLabel* status_;
  QSpinBox* domain_ = nullptr;
  QPushButton* find_ = nullptr;
  std::thread worker_;
  std::atomic<bool> stopRequested_{false};
  std::atomic<bool> finished_{false};
};

// the Robot menu's "Play on Several Robots…" (objectName actionPlayFleet)
QAction* installFleet(MainWindow* window, QMenu* robotMenu);

}  // namespace kme::editor
