// The sliders and the robot while connected (editor/README.md, "Sliders and the robot").
//
// The sliders are the pose being edited; the robot's commanded pose streams in from the server.
// Every joint either follows the robot (its slider shows the commanded value, updated as it
// changes: after a playback, a step, a stop, a capture, another client's command, a limp joint
// moved by hand) or is held: its slider shows a value the robot does not have (yet):
//  - a joint the user moved is sent at once, alone (a `set` of that joint and its coupled
//    partners; every other joint stays where the robot has it), and held until the robot gets
//    there (never while the slider is being dragged);
//  - a pose loaded from the table or captured is shown, not sent: the joints where it differs are
//    held until the user sends it (sendSliders, as a timed transition) or lets the sliders follow
//    the robot again (release).
// Nothing here ever sends a whole pose as a `set`.
#pragma once

#include <vector>

#include <QObject>

#include "kme/motion.hpp"

namespace kme::editor {

class Document;
class RobotLink;

class RobotSync final : public QObject {
  Q_OBJECT
 public:
  RobotSync(Document* document, RobotLink* link, QObject* parent = nullptr);

  // the shortest whole-pose transition the editor sends (s): the robot may be anywhere
  static constexpr double minimumTransition = 1.0;

  bool robotKnown() const;                        // connected and the commanded pose arrived
  double robotValue(int joint) const;             // commanded value, NaN when unknown
  const std::vector<double>& robotValues() const { return robot_; }
  bool isHeld(int joint) const;                   // the slider does not follow the robot
  bool differs(int joint) const;                  // the slider shows another value than the robot
  int differingCount() const;
  // the largest |robot - pose| over the joints `pose` sets (0 when the robot is unknown)
  double distanceTo(const kme::PoseValues& pose) const;

  // every slider follows the robot again (at once when its pose is known)
  void release();
  // the robot goes to the slider pose in `seconds` (at least minimumTransition), stiff joints only
  void sendSliders(double seconds);
  // the robot goes to the set values of `pose` in `seconds` (a timed goto), stiff joints only; they
  // are held until it gets there
  void sendPose(const kme::PoseValues& pose, double seconds);

 signals:
  void changed();  // robot values or held joints changed: redraw marks

 private:
  void onTarget(const std::vector<double>& values);
  void onMoved(const std::vector<int>& joints);
  void onLoaded(const std::vector<int>& joints);
  void reset();
  void follow();

  Document* document_;
  RobotLink* link_;
  std::vector<double> robot_;  // by document joint, NaN unknown
  std::vector<bool> held_;
};

}  // namespace kme::editor
