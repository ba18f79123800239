// Record by demonstration in the editor (issue 22), over the RobotLink: a countdown, the chosen
// chains limp, the server's stamped samples kept as they come, and on Stop the hold rule of
// `kme record` (kme::client's recording steps, each run on the link's thread): stiffness comes back
// only once every recorded joint is within 0.1 rad of where the robot holds it, else it waits,
// saying which joint, and after 10 s leaves it limp. The samples become poses after the selected
// row (kme::client::recorded_motion: the first reached in 1 s, within the tolerance, within the
// limits) as one undo step; a new tolerance re-reduces the kept samples and replaces them, one step.
//
//   idle → countdown (cancel: nothing happened) → starting → recording → stopping → idle
//
// A recording is never lost: the samples stay until the next recording, whatever the end (a broken
// connection, a refused insert, a joint left limp).
#pragma once

#include <QElapsedTimer>
#include <QObject>
#include <QPointF>
#include <QString>
#include <QTimer>

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "kme/client/recorder.hpp"
#include "kme/interpolation/reduce.hpp"
#include "kme/motion.hpp"

namespace kme::editor {

class Document;
class RobotLink;
class RobotController;

class RecordController final : public QObject {
  Q_OBJECT
 public:
  enum class State { idle, countdown, starting, recording, stopping };

  // controller: playback (none while recording); may be null
  RecordController(Document* document, RobotLink* link, RobotController* controller, QObject* parent = nullptr);

  State state() const { return state_; }
  bool busy() const { return state_ != State::idle; }
  // the chains to record (the document robot's chain indices)
  void setChains(std::vector<int> chains);
  const std::vector<int>& chains() const { return chains_; }
  QString chainNames() const;  // "LArm", "LArm and RArm"
  QString recordingChains() const { return chainText_; }  // of the recording under way or last made
  // "" when Record can start, else why not (for the button's tool tip)
  QString unavailableReason() const;

  double rate = 50;             // Hz, on the server's clock
  int countdownSeconds = 3;
  double holdTolerance = 0.1;   // rad (the anchors' leader/follower rule, as kme record)
  int holdTimeoutMs = 10000;    // then the joint stays limp and is named

  // the button: Record (starts the countdown), Cancel during it, Stop while recording
  void toggle();
  void record();
  void cancel();  // the countdown: nothing was sent
  void stop();    // the recording: the hold rule, stiffness back, the poses
  int countdownLeft() const { return countdownLeft_; }
  double elapsed() const;  // s of the recording so far (the server's clock)

  // ---- the recording and its poses ----
  bool hasRecording() const { return !samples_.times.empty(); }
  const kme::JointSamples& samples() const { return samples_; }  // document order, NaN not recorded
  const std::vector<int>& recordedJoints() const { return recorded_; }
  double tolerance() const { return tolerance_; }
  // re-reduces the samples within `rad` and replaces the recorded poses (or inserts them again when
  // they were edited or undone since), one undo step; `merge`: folds into the previous tolerance
  // change (a spin box being dragged). "" or why nothing was done
  QString setTolerance(double rad, bool merge = false);
  // the recorded poses are in the motion as inserted (the tolerance replaces them)
  bool resultApplies() const;
  int firstRow() const { return first_; }
  int poseCount() const { return static_cast<int>(inserted_.size()); }
  const kme::ReducedMotion& reduced() const { return reduced_; }
  // the row the recording goes after (the selected one, else the last; -1: an empty motion)
  int insertionRow() const;
  // the samples for the Curves view: per recorded joint (wire index) its (time, value) points, the
  // first sample at `firstAt` (where the first recorded pose is, or will be, reached)
  std::vector<std::pair<int, std::vector<QPointF>>> trace(double firstAt) const;
  void discard();  // the Recording bar's Done: the samples go (the poses stay)
  QString summary() const;  // "LArm: 96 samples in 1.9 s → 7 poses within 0.01 rad (largest …)"

 signals:
  void stateChanged(kme::editor::RecordController::State state);
  void availabilityChanged();
  void countdownChanged(int left);
  void samplesAdded();
  void resultChanged();
  void status(const QString& text);                  // the status bar
  void message(const QString& text, bool isError);   // Messages (and the status bar)

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;  // closing the window while recording

 private:
  struct Session;  // what the link's thread learnt at the start (shared with its jobs)
  void setState(State s);
  void tick();
  void begin();
  void onBegun(bool ok);
  void onEvent(const QStringList& fields);
  void onSamplesStopped(bool ok);
  void checkHold();
  void onHold(bool ok, bool held, const std::string& joint, double offBy);
  void restore();
  void finish(const QString& how, bool error);
  QString insertResult();

  Document* document_;
  RobotLink* link_;
  RobotController* robot_;
  State state_ = State::idle;
  std::vector<int> chains_;
  QString holder_ = QStringLiteral("none");  // who controls the robot
  QTimer countdown_, holdTimer_;
  int countdownLeft_ = 0;
  int run_ = 0;  // the recording's serial: a job's answer for an older one is ignored
  bool collecting_ = false, stopWanted_ = false, closeAfter_ = false;
  QElapsedTimer holdClock_, lastSaid_;
  std::string waitingFor_;
  std::shared_ptr<Session> session_;
  std::vector<int> recorded_;          // document joints
  kme::JointSamples samples_;
  double tolerance_ = 0.01;
  kme::ReducedMotion reduced_;
  std::vector<kme::Pose> inserted_;    // the recorded poses as they were put in
  int first_ = -1;                     // their first row
  int toleranceStep_ = -1;             // the undo index after the last tolerance change (merges)
  QString chainText_;
};

}  // namespace kme::editor
