// Cartesian posing in the 3D view: dragging a body (a hand, a foot, the torso) or typing a target
// poses the robot by damped least-squares IK on its model (kme::body::IkSolver). The dragged
// chain moves alone where it can; where it cannot reach, or the CoM would leave the feet, the
// whole body helps, with
//   - keep feet: the feet stay where they are (but the one dragged), the body rides on them;
//   - keep CoM: the centre of mass stays over the polygon of the feet that stay;
//   - locked chains: the ones chosen, and while connected every chain whose stiffness is off;
//   - ties: the document's active couplings, and in mirror mode the dragged chain's mirror
//     partners (drag the left foot, the right one follows mirrored).
// A pose drawn lying (a stand-up's start, or where a simulation found the robot lying) is posed as
// it lies: the torso stays as it lies, the chains with a body on the floor stay where they are
// (unless the drag is of them, or tied to it), and no drag pushes a body into the floor (it would
// lift the robot off the bodies that carry it): the drag stops at the floor.
// Each drag is one undo step (a JointValuesCommand that merges while the drag lasts); the moved
// joints go to the robot as a slider's do (only stiff ones). In hand mode (the simulator) a drag
// moves the live robot's limp chain with the protocol's sim_hand instead, and edits nothing.
#pragma once

#include <optional>
#include <set>
#include <vector>

#include <QObject>
#include <QString>

#include "kme/body/ik.hpp"

class QTimer;

namespace kme::editor {

class BodyScene;
class Document;
class RobotLink;

class CartesianDrag final : public QObject {
  Q_OBJECT
 public:
  CartesianDrag(Document* document, RobotLink* link, QObject* parent = nullptr);
  ~CartesianDrag() override;

  // the scene whose model and poses the drags use (nullptr: none); a new model makes a new solver
  void setScene(BodyScene* scene);

  bool keepFeet = true;
  bool keepCom = true;
  bool mirror = false;
  std::set<int> lockedChains;  // chosen by the user
  bool handMode = false;       // the simulator: move the live robot's limp chain by hand

  // a drag of `body`, grabbed at `point` (world, on the pose shown); moves until finish()
  void begin(int body, const body::Vec3& point);
  void move(const body::Vec3& target);  // where the grab point should go (world)
  void finish();
  bool active() const { return body_ >= 0; }

  // one typed target: body (or site) `name` at `position` (root frame, m), optionally keeping
  // its orientation; one undo step. "" or why nothing was done
  QString reach(const QString& name, const body::Vec3& position, bool keepOrientation);

  // the hand lets go of every joint it holds (hand mode)
  void letGo();

  // what the last solve did, for the view's info line
  const body::IkResult& lastResult() const { return last_; }
  // the last solve needed the whole body (the dragged chain alone could not do it)
  bool usedWholeBody() const { return wholeBody_; }
  // the options a drag of `body` gets now (locks, ties, free feet), for tests and the info line
  body::IkOptions optionsFor(int body) const;
  // the last solve was of a pose drawn lying (feet and CoM do not apply), and stopped at the floor
  bool posedLying() const { return lying_; }
  bool stoppedAtFloor() const { return atFloor_; }

 signals:
  void solved(const QString& summary);  // after each step: "LFoot 0.4 mm off, margin 31 mm"
  void message(const QString& text, bool isError);

 private:
  void solveNow();
  body::IkResult solveTarget(const body::IkTarget& target);
  std::vector<bool> lockedJoints() const;
  bool lyingNow() const;
  // chains (indices) with a body within the contact tolerance of the floor, the pose as drawn
  std::vector<int> chainsOnFloor() const;
  // the pose as it lies (root as at the start), its lowest point's height (m; 0 = on the floor)
  double lowestAsLying(const std::vector<double>& pose) const;
  // a lying drag's result pulled back towards the start, just enough to keep every body above the floor
  void keepAboveFloor(body::IkResult& result, const body::IkTarget& target);
  void applyEdit(const std::vector<double>& pose);

  Document* document_;
  RobotLink* link_;
  BodyScene* scene_ = nullptr;
  std::unique_ptr<body::IkSolver> solver_;
  body::BodyModelPtr model_;
  QTimer* pending_ = nullptr;  // coalesces mouse moves: the newest target is solved
  // the drag in progress
  int body_ = -1;
  body::Vec3 local_{};                 // grab point in the body's frame
  std::vector<double> start_;          // description values at the start
  std::optional<body::Quat> keepQuat_; // the body's orientation to keep (a foot), root frame
  body::Vec3 target_{};                // newest target, root frame
  std::optional<body::Vec3> rootPos_;  // the start placement's root (to turn world into root frame)
  body::Quat rootQuat_{1, 0, 0, 0};
  int serial_ = 0;
  std::vector<int> handJoints_;        // joints the hand holds
  body::IkResult last_;
  bool wholeBody_ = false;
  bool lying_ = false, atFloor_ = false;
};

}  // namespace kme::editor
