// The curves view's playhead and the robot: scrubbing shows the motion at the playhead in the
// sliders (not an edit, no undo step) and, when connected with joints stiff and nothing playing,
// sends the stiff joints there as a timed goto from where the robot is, never a jump: the time is at
// least what keeps every joint within kme::default_approach_scale of its velocity limit (the ease-in
// kme play starts a motion with), and at least RobotSync::minimumTransition for the first move of a
// scrub unless the robot already stands at the playhead's pose. While the playhead is dragged the
// gotos are coalesced (one per sendInterval) and the robot follows at that safe speed. Joints the
// motion has not set by the playhead (partial poses) are not sent: they stay where they are.
#pragma once

#include <optional>
#include <vector>

#include <QObject>
#include <QTimer>

#include "kme/interpolation/joint_limits.hpp"
#include "kme/motion.hpp"

namespace kme::editor {

class CurvesModel;
class Document;
class RobotLink;
class RobotController;

// seconds for a transition from `robot` (NaN: unknown) to the set values of `target` with no joint
// faster than approachScale x its velocity limit, and at least `floor`
double scrubSeconds(const std::vector<double>& robot, const kme::PoseValues& target, const kme::JointLimits& limits,
                    double approachScale, double floor);

class Scrubber final : public QObject {
  Q_OBJECT
 public:
  Scrubber(Document* document, RobotLink* link, RobotController* controller, QObject* parent = nullptr);

  static constexpr int sendInterval = 80;       // ms between gotos while the playhead is dragged
  static constexpr double shortestStep = 0.1;   // s: the shortest goto of a scrub

  // the playhead moved to t (final: the scrub ended, e.g. the mouse was released)
  void scrub(const CurvesModel& model, double t, bool final);
  int gotosSent() const { return sent_; }
  double lastSeconds() const { return lastSeconds_; }  // of the newest goto

 signals:
  void message(const QString& text, bool isError);

 private:
  void flush();

  Document* document_;
  RobotLink* link_;
  RobotController* controller_;
  QTimer timer_;
  std::optional<kme::PoseValues> pending_;
  kme::PoseValues lastSent_;
  double pendingTime_ = 0;
  double lastTime_ = 0;
  bool continuing_ = false;  // this scrub has already sent a goto
  bool told_ = false;
  kme::JointLimits limits_;
  int sent_ = 0;
  double lastSeconds_ = 0;
};

}  // namespace kme::editor
