// The editor's model: the robot, the motion being edited, the slider pose, the couplings, the
// undo history, the file it came from and its autosave. No widgets here: panels are views of it.
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include <QObject>
#include <QString>
#include <QStringList>
#include <QTimer>

#include "kme/interpolation/resample.hpp"
#include "kme/coupling.hpp"
#include "kme/formats/motion_file.hpp"
#include "kme/motion.hpp"
#include "kme/motion_edit.hpp"
#include "kme/robot.hpp"

class QUndoStack;

namespace kme::editor {

class Recovery;
struct RecoveryEntry;

// what opening a file or a robot said: ok, and every diagnostic as "file:line: error: ..."
struct LoadReport {
  bool ok = false;
  QString summary;        // one line for the status bar
  QStringList messages;   // diagnostics, one per line
  bool robotChanged = false;
  QStringList motionsInFile;  // a file of several motions: their names (open(path, name) picks one)
};

// how a motion is exported (paper III.D: the motion or its mirror, nominal or scaled times)
struct ExportOptions {
  bool mirrored = false;
  double timeScale = 1.0;  // times in the file multiplied by this (1 = nominal)
  std::optional<kme::MotionFormat> format;  // default: by the file's extension
  // the original .kme holds linear poses: other kinds are resampled every this many seconds
  double resamplePeriod = kme::default_resample_period;
};

class MotionFindings;

class Document : public QObject {
  Q_OBJECT
 public:
  explicit Document(QObject* parent = nullptr);
  ~Document() override;

  // what `kme check` finds in the motion, and the fixes (motion_findings.hpp)
  MotionFindings* findings() const { return findings_; }

  // ---- robot ----
  const kme::RobotDescription& robot() const { return robot_; }
  // loads a bundled robot by name or a description file by path
  LoadReport loadRobot(const QString& nameOrPath);
  // switches robot; the motion is kept when its joints are the robot's, else a new one starts
  void setRobot(const kme::RobotDescription& robot);
  // the motion moved onto another robot by a joint map (kme::retarget: by joint name, else the
  // bundled map that fits both, as kme retarget) and the editor switched to that robot; the result
  // is a new, unsaved motion (the file it came from is for the other robot). "" or why not; the
  // retarget's report (the map, what was dropped, unset, clamped) into `report`
  QString retargetOnto(const kme::RobotDescription& robot, QStringList* report);

  // ---- motion and file ----
  const kme::Motion& motion() const { return motion_; }
  int poseCount() const { return static_cast<int>(motion_.poses.size()); }
  QString filePath() const { return filePath_; }
  // the motion of a file that holds several (a play_motion2 file, an action file) this one was
  // opened as; "" for a file of one motion
  QString motionInFile() const { return motionInFile_; }
  // Save writes back where it came from: a file of one motion in a format KME writes, or one
  // motion of a file that holds several, which KME writes into (the others kept)
  bool savesInPlace() const;
  QString displayName() const;  // file name or "untitled"
  bool isDirty() const { return dirty_; }
  QUndoStack* undoStack() const { return undo_; }

  void newMotion();
  // motion: in a file of several motions, the one to open (name or number); "" the only one
  LoadReport open(const QString& path, const QString& motion = {});
  // "" or the error; save() needs a path (the caller asks for one when filePath() is empty or
  // savesInPlace() is false); one motion of a file of several is written into it, the rest kept
  QString save();
  // writes the motion to path in its format; `notes` (if given) gets what the file did not hold
  QString saveAs(const QString& path, QStringList* notes = nullptr);
  // writes a transformed copy; the document itself is unchanged. warnings: libkme's notes
  QString exportTo(const QString& path, const ExportOptions& options, QStringList* warnings = nullptr) const;
  kme::Motion exportedMotion(const ExportOptions& options, QString* error = nullptr) const;

  // ---- the slider pose (wire order) ----
  const std::vector<double>& pose() const { return pose_; }
  double jointValue(int joint) const { return pose_.at(joint); }
  // a user edit of one joint (undoable); couplings propagate; merges while a drag is in progress
  void setJoint(int joint, double value);
  void beginDrag();
  void endDrag();
  bool dragging() const { return drag_ != 0; }
  // a user edit of the whole pose (undoable), e.g. a captured pose
  void setPose(const std::vector<double>& values, const QString& text);
  // show pose `row` in the sliders (not an edit: no undo step; unset joints keep their value)
  void loadPoseIntoSliders(int row);
  // show these values in the sliders, e.g. the motion at the curves view's playhead (not an edit;
  // unset joints keep their value)
  void showValues(const kme::PoseValues& values);
  // the sliders take the robot's commanded values (not an edit: no undo step, nothing is sent)
  void followRobot(const std::vector<std::pair<int, double>>& values);
  // the pose for the robot: the slider values (complete, within limits)
  kme::PoseValues sliderValues() const;

  // ---- couplings ----
  const kme::Couplings& couplings() const { return couplings_; }
  void setCoupling(int pair, kme::CouplingState state);  // undoable

  // ---- the sequence (every edit is one undo step; "" or why nothing was done) ----
  int currentRow() const { return currentRow_; }
  void setCurrentRow(int row);
  double newPoseTime() const { return newPoseTime_; }
  void setNewPoseTime(double seconds) { newPoseTime_ = seconds; }
  QString storePose();                 // append the slider pose
  QString storeValues(const std::vector<double>& values, const QString& name);  // append these
  QString insertPose();                // after the current row (at the front if none)
  QString updatePose();                // the current row gets the slider values
  QString deletePose();                // the current row
  QString swapPoses(int a, int b);
  QString movePoseUp();
  QString movePoseDown();
  QString renamePose(int row, const QString& name);
  QString retimePose(int row, double seconds);
  QString setPoseValue(int row, int joint, std::optional<double> value);  // one cell (nullopt: unset)
  QString setPoseKind(int row, kme::Interpolation kind);   // how the transition into `row` travels
  // whole poses at once (mirror, copy a side, a curves-view edit); `merge`: while a drag is in
  // progress (beginDrag), successive replaces of the same rows fold into one undo step
  QString replacePoses(std::vector<std::pair<int, kme::Pose>> poses, const QString& text, bool merge = false);
  QString insertPoses(int after, std::vector<kme::Pose> poses);  // paste: after `after` (-1: front)

  // ---- partial poses ----
  // the joints Store, Insert, Capture and Update write (empty: every joint); the others are left
  // unset by a new pose and as they were by Update (StoreScope keeps it up to date)
  const std::vector<bool>& storeMask() const { return storeMask_; }
  void setStoreMask(std::vector<bool> mask);

  // ---- autosave and recovery ----
  void setAutosaveInterval(int ms);
  int autosaveInterval() const { return autosave_.interval(); }
  Recovery& recovery() { return *recovery_; }
  void autosaveNow();
  LoadReport recover(const RecoveryEntry& entry);

  // ---- used by the undo commands ----
  kme::Motion& motionForCommands() { return motion_; }
  void notifyMotionEdited(int focusRow);
  // undo/redo of slider edits; `moved`: joints the user moved (they go to the robot), else a pose
  // the sliders show (a captured pose, a coupling aligning its follower): nothing is sent
  void applyJointValues(const std::vector<std::pair<int, double>>& values, bool moved);
  void applyCouplingState(int pair, kme::CouplingState state);
  int dragSerial() const { return drag_; }

 signals:
  void robotChanged();
  void motionReset();                        // a new motion replaced the old one
  void motionEdited(int focusRow, bool structural);  // poses changed (structural: added/removed/moved)
  void poseChanged();                        // slider values changed (any reason)
  // the user moved these joints (a slider or field, the coupled partners, undo/redo of that): the
  // robot takes them at once (RobotSync sends them)
  void jointsMoved(const std::vector<int>& joints);
  // these sliders took values that are not sent (a pose from the table, a captured pose, …)
  void jointsLoaded(const std::vector<int>& joints);
  void couplingsChanged();
  void currentRowChanged(int row);
  void dirtyChanged(bool dirty);
  void filePathChanged(const QString& path);
  void message(const QString& text, bool isError);

 private:
  MotionFindings* findings_ = nullptr;
  QString push(std::unique_ptr<kme::MotionCommand> command);
  QString needSelection(const char* what);
  void resetMotion(kme::Motion motion, const QString& path, bool clean);
  void updateDirty();
  void scheduleAutosave();
  kme::Pose makePose(const QString& name) const;
  kme::PoseValues masked(const kme::PoseValues& values, const kme::PoseValues* others) const;
  bool storesNothing();
  QString nextPoseName() const;

  kme::RobotDescription robot_;
  kme::Motion motion_;
  std::optional<kme::Motion> saved_;  // as last saved / opened; nullopt = never (recovered)
  std::optional<kme::MotionFormat> fileFormat_;
  QString filePath_;
  QString motionInFile_;
  QUndoStack* undo_ = nullptr;
  std::vector<double> pose_;
  kme::Couplings couplings_;
  int currentRow_ = -1;
  int shownPoseCount_ = 0;  // pose count last announced (structural edits change it)
  double newPoseTime_ = 1.0;
  std::vector<bool> storeMask_;
  int drag_ = 0;
  int dragCounter_ = 0;
  bool dirty_ = false;
  QTimer autosave_;
  std::unique_ptr<Recovery> recovery_;
};

// joint names as the motion stores them
std::vector<std::string> jointNames(const kme::RobotDescription& robot);

}  // namespace kme::editor
