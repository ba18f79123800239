// The 3D view as a dock of the main window: the robot's body in the edited pose (the sliders),
// the live robot as a ghost when connected, the centre of mass and the support polygon coloured
// by the margin; camera presets; a click on a body selects its chain's sliders; dragging a body
// poses the robot (CartesianDrag: IK, each drag one undo step), or on the simulator moves a limp
// chain by hand. It also gives the pose table its balance column.
//
// installBodyView(window) is all the main window needs: the editor's core knows nothing of
// MuJoCo, the program links this part when the body layer is built.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <vector>

#include <QDockWidget>

class QAction;
class QMenu;
class QToolBar;

namespace kme::analysis {
class SelfCollision;
}

namespace kme::editor {

class BodyScene;
class BodyView;
class CartesianDrag;
class MainWindow;

class BodyDock final : public QDockWidget {
  Q_OBJECT
 public:
  explicit BodyDock(MainWindow* window);
  ~BodyDock() override;

  BodyView* view() const { return view_; }
  BodyScene* scene() const { return scene_.get(); }
  QAction* ghostAction() const { return ghost_; }
  CartesianDrag* drag() const { return drag_; }
  QAction* keepFeetAction() const { return keepFeet_; }
  QAction* keepComAction() const { return keepCom_; }
  QAction* mirrorAction() const { return mirror_; }
  QAction* handAction() const { return hand_; }
  // Target…: a body at a typed position (root frame), one undo step; "" or why not
  QString reachTarget(const QString& body, const std::array<double, 3>& position, bool keepOrientation);
  // the edited pose shown was last set from the document (for tests)
  const std::vector<double>& shownPose() const { return shown_; }

 private:
  void rebuildScene();
  void showPose();
  std::optional<std::array<double, 2>> lyingIn(int row) const;
  std::optional<std::array<double, 2>> placement() const;  // how the solid robot lies now, if it does
  static double tiltDegrees(const std::array<double, 2>& rollPitch);  // of the torso's up from the vertical
  void showLive(const std::vector<double>& values);
  void refreshInfo();
  void selectBody(int body);

  MainWindow* window_;
  std::unique_ptr<BodyScene> scene_;
  std::unique_ptr<analysis::SelfCollision> collision_;  // the shown pose's colliding bodies, red
  BodyView* view_ = nullptr;
  QToolBar* tools_ = nullptr;
  QAction* ghost_ = nullptr;
  QToolBar* pose_ = nullptr;
  CartesianDrag* drag_ = nullptr;
  QAction *keepFeet_ = nullptr, *keepCom_ = nullptr, *mirror_ = nullptr, *hand_ = nullptr, *letGo_ = nullptr;
  QMenu* lockMenu_ = nullptr;
  void buildPoseTools();
  void fillLockMenu();
  void askTarget();
  std::vector<double> shown_, live_;
  std::optional<std::array<double, 2>> torso_;  // the live robot's roll and pitch (IMU)
  std::optional<std::array<double, 2>> shownTorso_;
  QString chainText_;
  int preset_ = 0;             // BodyScene::Preset last chosen
  bool cameraMoved_ = false;   // by the user since
  void applyPreset(int preset);
};

// creates the dock, puts it right of the window's panels and its toggle into the View menu
BodyDock* installBodyView(MainWindow* window);

}  // namespace kme::editor
