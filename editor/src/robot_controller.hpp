// What the editor does with the robot, between the Document and the RobotLink: Capture Pose
// reads the robot's joints, a robot button stores the pose, the selected pose or the slider pose
// can be sent, and the sequence is played (continuously or one transition per step) with a
// cursor that follows the playback. Slider edits and sliders following the robot: RobotSync.
//
// A whole pose goes to the robot only as a timed transition from the pose it is commanded now
// (goto / motion_run), never as a `set`; when the robot is not where the transition was designed
// to start, that first transition takes at least RobotSync::minimumTransition.
#pragma once

#include <QObject>
#include <QString>

#include "kme/motion.hpp"

namespace kme::editor {

class Document;
class RobotLink;
class RobotSync;

class RobotController final : public QObject {
  Q_OBJECT
 public:
  enum class Playing { idle, motion, step };

  RobotController(Document* document, RobotLink* link, QObject* parent = nullptr);
  RobotSync* sync() const { return sync_; }

  // ---- playback ----
  double timeScale() const { return timeScale_; }
  void setTimeScale(double scale);  // 2 = twice as slow
  Playing playing() const { return playing_; }
  int cursor() const { return cursor_; }  // the pose the playback is at, -1 none
  void play();   // continuously from the selected pose (the first if none)
  void step();   // one transition: from the selected pose to the next one, which is selected
  void stop();   // the robot holds where it is

  // ---- poses ----
  void capturePose();  // robot's joints -> sliders -> a new pose at the end
  bool sendSelected() const { return sendSelected_; }
  void setSendSelected(bool on) { sendSelected_ = on; }
  void sendPose(int row);  // go to this pose in its transition time (scaled, at least the minimum)
  // "Send to robot": the slider pose in goToSeconds() (at least the minimum)
  void sendSliders();
  // "Show robot's pose": the sliders take the robot's commanded pose (one undo step) and follow it
  void showRobotPose();
  double goToSeconds() const { return goToSeconds_; }
  void setGoToSeconds(double seconds);

 signals:
  void cursorChanged(int row);
  void timeScaleChanged(double scale);
  void playingChanged(kme::editor::RobotController::Playing playing);
  void message(const QString& text, bool isError);

 private:
  enum Tag { captureTag = 1, buttonTag = 2 };
  bool needLink(const char* what);
  void setCursor(int row);
  void setPlaying(Playing p);
  void onCurrentRowChanged(int row);
  void onPoseReceived(int tag, const std::vector<double>& values);
  // the time of a transition to `pose` designed to start at `from` (none: -1), from where the robot is
  double approachSeconds(const kme::PoseValues& pose, int from, double designed) const;

  Document* document_;
  RobotLink* link_;
  RobotSync* sync_;
  double timeScale_ = 1.0;
  double goToSeconds_ = 1.5;
  Playing playing_ = Playing::idle;
  int cursor_ = -1;
  bool sendSelected_ = false;
  bool selecting_ = false;  // the controller itself moves the selection (no extra send)
};

}  // namespace kme::editor
