// What the editor does with the robot, between the Document and the RobotLink: slider edits go
// to the robot (when stiff), Capture Pose reads the robot's joints, a robot button stores the
// pose, the selected pose can be sent, and the sequence is played (continuously or one
// transition per step) with a cursor that follows the playback.
#pragma once

#include <QObject>
#include <QString>

namespace kme::editor {

class Document;
class RobotLink;

class RobotController final : public QObject {
  Q_OBJECT
 public:
  enum class Playing { idle, motion, step };

  RobotController(Document* document, RobotLink* link, QObject* parent = nullptr);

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
  void sendPose(int row);  // go to this pose in its transition time (scaled)
  // stiffness switched on: the robot takes the slider pose (in 1 s) so the sliders stay true
  void syncAfterStiffness();

 signals:
  void cursorChanged(int row);
  void playingChanged(kme::editor::RobotController::Playing playing);
  void message(const QString& text, bool isError);

 private:
  enum Tag { captureTag = 1, buttonTag = 2 };
  bool needLink(const char* what);
  void setCursor(int row);
  void setPlaying(Playing p);
  void onCurrentRowChanged(int row);
  void onPoseReceived(int tag, const std::vector<double>& values);

  Document* document_;
  RobotLink* link_;
  double timeScale_ = 1.0;
  Playing playing_ = Playing::idle;
  int cursor_ = -1;
  bool sendSelected_ = false;
  bool selecting_ = false;  // the controller itself moves the selection (no extra send)
};

}  // namespace kme::editor
