// The main window: composes the panels over the Document, the RobotLink and the
// RobotController, and owns the menus, shortcuts, status bar, drag and drop and the close
// prompt. Logic lives in the objects it composes.
#pragma once

#include <QList>
#include <QByteArray>
#include <vector>
#include <utility>
#include <QDeadlineTimer>
#include <QMainWindow>

#include "editor_actions.hpp"
#include "recovery.hpp"

class QDockWidget;
class QLabel;
class QMenu;

namespace kme::editor {

class Document;
class RobotLink;
class RobotController;
class FileActions;
class SliderPanel;
class CouplingPanel;
class ConnectionPanel;
class StiffnessPanel;
class SensorPanel;
class SequencePanel;
class PlaybackPanel;
class MessagePanel;
class SyncBar;
class SimulatorMenu;
class CurvesPanel;
class PoseOperations;
class StoreScopeButton;
enum class LinkState;

class MainWindow final : public QMainWindow {
  Q_OBJECT
 public:
  explicit MainWindow(QWidget* parent = nullptr);
  // a dock as a tab beside the Curves (which stay in front), or at the bottom without them
  void addBottomTab(QDockWidget* dock);
  // the dock in the middle of the window, between the joint sliders and the pose sequence (the 3D view)
  void addCentreDock(QDockWidget* dock);
  // a menu of the menu bar by its name without the '&' ("View"); nullptr if there is none
  QMenu* menu(const QString& name) const;
  ~MainWindow() override;

  Document* document() const { return document_; }
  RobotLink* link() const { return link_; }
  RobotController* controller() const { return controller_; }
  FileActions* files() const { return files_; }
  const EditorActions& actions() const { return actions_; }
  SliderPanel* sliders() const { return sliders_; }
  CouplingPanel* couplings() const { return couplings_; }
  ConnectionPanel* connection() const { return connection_; }
  StiffnessPanel* stiffness() const { return stiffness_; }
  SensorPanel* sensors() const { return sensors_; }
  SequencePanel* sequence() const { return sequence_; }
  PlaybackPanel* playback() const { return playback_; }
  MessagePanel* messages() const { return messages_; }
  SyncBar* syncBar() const { return syncBar_; }
  SimulatorMenu* simulator() const { return simulator_; }
  CurvesPanel* curves() const { return curves_; }
  PoseOperations* poseOperations() const { return poseOps_; }
  StoreScopeButton* storeScope() const { return storeScope_; }

  void connectTo(const QString& host, int port);
  // offers the autosaves of crashed sessions (called by the constructor)
  void checkRecovery();
  void showMessage(const QString& text, bool isError);
  // the docks, their places and sizes: kept per user between sessions (QSettings "layout"), saved
  // on a clean quit; View > Reset Layout brings back the layout as first shown
  void saveLayout() const;
  // Help > Keyboard shortcuts: every action with a shortcut (name, keys), generated from the actions
  std::vector<std::pair<QString, QString>> shortcutList() const;
  void showShortcuts();
  void resetLayout();
  // README.md of KME's documentation (installed beside the program, or the clone's); "" if none
  static QString documentationPath();

 protected:
  void closeEvent(QCloseEvent* event) override;
  void dragEnterEvent(QDragEnterEvent* event) override;
  void dropEvent(QDropEvent* event) override;
  void showEvent(QShowEvent* event) override;
  void resizeEvent(QResizeEvent* event) override;

 private:
  void buildLayout();
  QDockWidget* makeDock(const QString& title, const char* name, QWidget* content);
  void buildMenus();
  void wire();
  void updateTitle();
  void swapSelected();
  void onLinkState(LinkState state, const QString& text);

  Document* document_;
  RobotLink* link_;
  RobotController* controller_;
  FileActions* files_;
  EditorActions actions_;
  SliderPanel* sliders_ = nullptr;
  CouplingPanel* couplings_ = nullptr;
  ConnectionPanel* connection_ = nullptr;
  StiffnessPanel* stiffness_ = nullptr;
  SensorPanel* sensors_ = nullptr;
  SequencePanel* sequence_ = nullptr;
  PlaybackPanel* playback_ = nullptr;
  MessagePanel* messages_ = nullptr;
  SyncBar* syncBar_ = nullptr;
  SimulatorMenu* simulator_ = nullptr;
  CurvesPanel* curves_ = nullptr;
  PoseOperations* poseOps_ = nullptr;
  StoreScopeButton* storeScope_ = nullptr;
  bool sized_ = false;
  bool restored_ = false;     // the user's layout of the last session was restored
  QDeadlineTimer settling_;   // the first moments after the first show: its size may still change
  void applyDefaultSizes();
  static constexpr int layoutVersion = 2;  // of saveState: 2 since the 3D view sits in the middle
  QByteArray defaultLayout_;
  QLabel* linkStatus_ = nullptr;
  QLabel* fileStatus_ = nullptr;
  QList<RecoveryEntry> orphans_;
};

}  // namespace kme::editor
