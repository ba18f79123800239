#include "document.hpp"
#include "motion_findings.hpp"

#include <algorithm>
#include <cmath>

#include <QFileInfo>
#include <QUndoStack>

#include "kme/retarget.hpp"
#include "kme/transform.hpp"
#include "recovery.hpp"
#include "undo_commands.hpp"

namespace kme::editor {

std::vector<std::string> jointNames(const kme::RobotDescription& robot) { return robot.joint_names(); }

namespace {
QStringList diagnosticLines(const kme::Diagnostics& d) {
  QStringList out;
  for (const auto& item : d.all()) out << QString::fromStdString(item.to_string());
  return out;
}
}  // namespace

Document::Document(QObject* parent) : QObject(parent), undo_(new QUndoStack(this)), recovery_(new Recovery) {
  autosave_.setSingleShot(true);
  autosave_.setInterval(10000);
  connect(&autosave_, &QTimer::timeout, this, &Document::autosaveNow);
  findings_ = new MotionFindings(this);
  auto loaded = kme::find_robot("nao-rc");
  if (loaded.robot) {
    robot_ = std::move(*loaded.robot);
  } else {
    // no bundled robots found: a one-joint stand-in so the editor still opens
    kme::Joint j;
    j.name = "joint";
    j.min = -1;
    j.max = 1;
    j.chain = "chain 1";
    robot_.name = "none";
    robot_.joints = {j};
    robot_.layout = {0};
    robot_.chains = {kme::Chain{"chain 1", {}, "centre", 0, {0}}};
    robot_.mirror_index = {0};
  }
  couplings_ = kme::Couplings(robot_);
  pose_ = robot_.rest_pose();
  couplings_.apply_all(robot_, pose_);
  newMotion();
}

Document::~Document() {
  // closing normally: the user saved or chose to discard; nothing to recover
  recovery_->remove();
}

QString Document::displayName() const {
  return filePath_.isEmpty() ? QStringLiteral("untitled") : QFileInfo(filePath_).fileName();
}

// ---- robot ----------------------------------------------------------------------------------

LoadReport Document::loadRobot(const QString& nameOrPath) {
  LoadReport r;
  auto loaded = kme::find_robot(nameOrPath.toStdString());
  r.messages = diagnosticLines(loaded.diagnostics);
  if (!loaded.robot) {
    r.summary = QStringLiteral("Cannot load robot %1: %2")
                    .arg(nameOrPath, QString::fromStdString(loaded.diagnostics.first_error()));
    return r;
  }
  setRobot(*loaded.robot);
  r.ok = true;
  r.robotChanged = true;
  r.summary = QStringLiteral("Robot %1 (%2 joints)").arg(QString::fromStdString(robot_.name)).arg(robot_.size());
  return r;
}

void Document::setRobot(const kme::RobotDescription& robot) {
  robot_ = robot;
  couplings_ = kme::Couplings(robot_);
  pose_ = robot_.rest_pose();
  couplings_.apply_all(robot_, pose_);
  undo_->clear();
  if (motion_.joints != robot_.joint_names()) resetMotion({}, {}, true);
  emit robotChanged();
  emit couplingsChanged();
  emit poseChanged();
}

// ---- file -----------------------------------------------------------------------------------

void Document::resetMotion(kme::Motion motion, const QString& path, bool clean) {
  if (motion.joints.empty()) {
    motion.joints = robot_.joint_names();
    motion.robot = robot_.name;
  }
  motion_ = std::move(motion);
  saved_ = clean ? std::optional<kme::Motion>(motion_) : std::nullopt;
  filePath_ = path;
  fileFormat_ = path.isEmpty() ? std::nullopt : kme::format_from_path(path.toStdString());
  undo_->clear();
  currentRow_ = -1;
  shownPoseCount_ = poseCount();
  emit motionReset();
  emit filePathChanged(filePath_);
  emit currentRowChanged(currentRow_);
  updateDirty();
}

void Document::newMotion() { resetMotion({}, {}, true); }

QString Document::retargetOnto(const kme::RobotDescription& robot, QStringList* report) {
  auto chosen = kme::choose_joint_map(motion_.joints, robot);
  if (!chosen.map) return QString::fromStdString(chosen.error);
  auto result = kme::retarget(motion_, robot, *chosen.map);
  if (!result.motion) return QString::fromStdString(result.diagnostics.first_error());
  if (report) {
    if (!chosen.file.empty())
      *report << QStringLiteral("joint map: %1%2").arg(QString::fromStdString(chosen.file),
                                                     chosen.bundled ? QStringLiteral(" (bundled)") : QString());
    for (const auto& line : result.report) *report << QString::fromStdString(line);
  }
  setRobot(robot);
  resetMotion(std::move(*result.motion), {}, false);
  motionInFile_.clear();
  return {};
}

LoadReport Document::open(const QString& path, const QString& motion) {
  LoadReport r;
  const std::string file = path.toStdString();
  auto format = kme::format_from_path(file);
  if (!format) {
    r.summary = QStringLiteral("%1: unknown file type (use %2)").arg(path, QString::fromStdString(kme::motion_file_types()));
    r.messages << r.summary;
    return r;
  }
  // libkme's one rule for the robot of a file, with the editor's robot as the robot in use
  kme::MotionReadOptions options;
  options.motion = motion.toStdString();
  kme::MotionReadResult read = kme::read_motion_for_robot(file, nullptr, &robot_, format, options);
  r.messages = diagnosticLines(read.diagnostics);
  for (const auto& name : read.motions_in_file) r.motionsInFile << QString::fromStdString(name);
  if (!read.motion || read.diagnostics.has_errors()) {
    r.summary = QStringLiteral("Cannot open %1: %2")
                    .arg(QFileInfo(path).fileName(), QString::fromStdString(read.diagnostics.first_error()));
    return r;
  }
  if (read.robot && read.robot->joint_names() != robot_.joint_names()) {
    setRobot(*read.robot);
    r.robotChanged = true;
  } else if (read.robot && read.robot->name != robot_.name) {
    setRobot(*read.robot);
    r.robotChanged = true;
  }
  resetMotion(std::move(*read.motion), QFileInfo(path).absoluteFilePath(), true);
  // the motion of a file of several, by its name there (Save writes it back into the file)
  motionInFile_.clear();
  if (kme::format_info(*format).holds_many && !read.motions_in_file.empty()) {
    const auto& names = read.motions_in_file;
    const std::string wanted = motion.toStdString();
    if (wanted.empty()) motionInFile_ = QString::fromStdString(names.front());
    else if (std::find(names.begin(), names.end(), wanted) != names.end()) motionInFile_ = motion;
    else if (bool ok = false; motion.toULongLong(&ok), ok && motion.toULongLong() >= 1 && motion.toULongLong() <= names.size())
      motionInFile_ = QString::fromStdString(names[motion.toULongLong() - 1]);
  }
  recovery_->remove();
  r.ok = true;
  r.summary = QStringLiteral("Opened %1: %2 poses for robot %3%4%5")
                  .arg(displayName())
                  .arg(poseCount())
                  .arg(QString::fromStdString(robot_.name),
                       r.robotChanged ? QStringLiteral(" (the editor switched to the file's robot)") : QString(),
                       read.diagnostics.warning_count() ? QStringLiteral(", %1 warnings").arg(read.diagnostics.warning_count())
                                                         : QString());
  if (!read.robot_note.empty()) r.messages << QString::fromStdString(read.robot_note);
  return r;
}

namespace {
// one line of a writer's loss report, for Messages
QString lossLine(const QString& path, kme::MotionFormat format, const std::string& lost) {
  return QStringLiteral("%1 (%2) does not hold %3")
      .arg(QFileInfo(path).fileName(), QString::fromStdString(kme::format_info(format).title), QString::fromStdString(lost));
}
}  // namespace

bool Document::savesInPlace() const {
  if (filePath_.isEmpty()) return false;
  const auto format = kme::format_from_path(filePath_.toStdString());
  if (!format) return false;
  // a file of several motions is written back one motion at a time (B-Human's only so)
  if (kme::format_info(*format).holds_many) return kme::format_info(*format).replaces_one && !motionInFile_.isEmpty();
  return kme::format_info(*format).writes;
}

QString Document::save() {
  if (filePath_.isEmpty()) return QStringLiteral("the motion has no file name yet: use Save As");
  if (!motionInFile_.isEmpty() && savesInPlace()) {
    // one motion of a file of several: written into it, the others kept as they are
    const auto format = kme::format_from_path(filePath_.toStdString());
    kme::Diagnostics warnings;
    std::vector<std::string> losses;
    auto error = kme::write_motion_into_file(filePath_.toStdString(), motionInFile_.toStdString(), motion_, &robot_,
                                             *format, &warnings, &losses);
    if (!error.empty()) return QString::fromStdString(error);
    for (const auto& w : warnings.all()) emit message(QString::fromStdString(w.to_string()), false);
    for (const auto& lost : losses) emit message(lossLine(filePath_, *format, lost), false);
    saved_ = motion_;
    undo_->setClean();
    recovery_->remove();
    updateDirty();
    return {};
  }
  return saveAs(filePath_);
}

QString Document::saveAs(const QString& path, QStringList* notes) {
  auto format = kme::format_from_path(path.toStdString());
  if (!format)
    return QStringLiteral("%1: unknown file type (use %2)").arg(path, QString::fromStdString(kme::motion_file_types(true)));
  kme::Diagnostics warnings;
  std::vector<std::string> losses;
  auto error = kme::write_motion_file(path.toStdString(), motion_, &robot_, *format, &warnings, &losses);
  if (!error.empty()) return QString::fromStdString(error);
  QStringList lines;
  for (const auto& w : warnings.all()) lines << QString::fromStdString(w.to_string());
  for (const auto& lost : losses) lines << lossLine(path, *format, lost);
  for (const QString& line : lines) emit message(line, false);
  if (notes) *notes = lines;
  filePath_ = QFileInfo(path).absoluteFilePath();
  fileFormat_ = format;
  motionInFile_.clear();  // a fresh file of this one motion
  saved_ = motion_;
  undo_->setClean();
  recovery_->remove();
  emit filePathChanged(filePath_);
  updateDirty();
  return {};
}

kme::Motion Document::exportedMotion(const ExportOptions& options, QString* error) const {
  kme::Motion m = motion_;
  if (options.mirrored) {
    std::string why;
    m = kme::mirror(m, robot_, &why);
    if (!why.empty() && error) *error = QString::fromStdString(why);
  }
  if (options.timeScale != 1.0) m = kme::scale_time(m, options.timeScale);
  return m;
}

QString Document::exportTo(const QString& path, const ExportOptions& options, QStringList* warnings) const {
  auto format = options.format ? options.format : kme::format_from_path(path.toStdString());
  if (!format) return QStringLiteral("%1: unknown file type (use %2)").arg(path, QString::fromStdString(kme::motion_file_types()));
  if (!(options.timeScale > 0) || !std::isfinite(options.timeScale)) return QStringLiteral("the time scale must be > 0");
  QString error;
  auto m = exportedMotion(options, &error);
  if (!error.isEmpty()) return error;
  kme::Diagnostics w;
  // the step chosen (kme convert --resample-ms): the writer would resample at the default one
  // (the writer resamples at the default step itself, and the loss report then measures the file
  // against the motion as designed)
  if (*format == kme::MotionFormat::legacy_kme && m.joints == robot_.joint_names() &&
      options.resamplePeriod != kme::default_resample_period)
    m = kme::linear_poses(m, robot_, options.resamplePeriod, w);
  std::vector<std::string> losses;
  auto e = kme::write_motion_file(path.toStdString(), m, &robot_, *format, &w, &losses);
  if (warnings) {
    *warnings = diagnosticLines(w);
    for (const auto& lost : losses) warnings->append(lossLine(path, *format, lost));
  }
  return QString::fromStdString(e);
}

// ---- slider pose ----------------------------------------------------------------------------

void Document::setJoint(int joint, double value) {
  if (joint < 0 || joint >= static_cast<int>(pose_.size()) || !std::isfinite(value)) return;
  value = robot_.joints[joint].clamp(value);
  std::vector<double> next = pose_;
  auto followers = couplings_.set_joint(robot_, next, joint, value);
  JointValuesCommand::Values before{{joint, pose_[joint]}}, after{{joint, next[joint]}};
  for (int f : followers) {
    before.emplace_back(f, pose_[f]);
    after.emplace_back(f, next[f]);
  }
  if (before == after) return;
  const QString name = QString::fromStdString(robot_.joints[joint].name);
  undo_->push(new JointValuesCommand(this, JointValuesCommand::Origin::slider, joint, before, after, drag_,
                                      QStringLiteral("Move %1").arg(name)));
}

void Document::beginDrag() { drag_ = ++dragCounter_; }
void Document::endDrag() { drag_ = 0; }

void Document::setPose(const std::vector<double>& values, const QString& text) {
  if (values.size() != pose_.size()) return;
  JointValuesCommand::Values before, after;
  for (std::size_t j = 0; j < values.size(); ++j) {
    if (!std::isfinite(values[j]) || values[j] == pose_[j]) continue;
    before.emplace_back(static_cast<int>(j), pose_[j]);
    after.emplace_back(static_cast<int>(j), robot_.joints[j].clamp(values[j]));
  }
  if (after.empty()) return;
  undo_->push(new JointValuesCommand(this, JointValuesCommand::Origin::shownPose, -1, before, after, 0, text));
}

void Document::applyJointValues(const std::vector<std::pair<int, double>>& values, bool moved) {
  std::vector<int> joints;
  for (const auto& [j, v] : values) {
    pose_.at(j) = v;
    joints.push_back(j);
  }
  emit poseChanged();
  if (moved) emit jointsMoved(joints);
  else emit jointsLoaded(joints);
}

void Document::loadPoseIntoSliders(int row) {
  if (row < 0 || row >= poseCount()) return;
  showValues(motion_.poses[row].values);
}

void Document::showValues(const kme::PoseValues& values) {
  std::vector<int> joints;
  for (std::size_t j = 0; j < pose_.size() && j < values.size(); ++j)
    if (values[j] && std::isfinite(*values[j])) {
      pose_[j] = robot_.joints[j].clamp(*values[j]);
      joints.push_back(static_cast<int>(j));
    }
  emit poseChanged();
  emit jointsLoaded(joints);
}

void Document::followRobot(const std::vector<std::pair<int, double>>& values) {
  bool changed = false;
  for (const auto& [j, v] : values)
    if (j >= 0 && j < static_cast<int>(pose_.size()) && std::isfinite(v) && pose_[j] != v) {
      pose_[j] = v;
      changed = true;
    }
  if (changed) emit poseChanged();
}

kme::PoseValues Document::sliderValues() const {
  kme::PoseValues v;
  for (std::size_t j = 0; j < pose_.size(); ++j) v.push_back(robot_.joints[j].clamp(pose_[j]));
  return v;
}

// ---- couplings ------------------------------------------------------------------------------

void Document::setCoupling(int pair, kme::CouplingState state) {
  if (pair < 0 || pair >= static_cast<int>(couplings_.pairs().size())) return;
  auto before = couplings_.state(pair);
  if (before.kind == state.kind && before.left_dominant == state.left_dominant) return;
  // switching a coupling on aligns the follower with the dominant joint
  kme::Couplings next = couplings_;
  next.set_state(pair, state);
  std::vector<double> values = pose_;
  const auto& p = couplings_.pairs()[pair];
  int dominant = state.left_dominant ? p.left : p.right;
  next.set_joint(robot_, values, dominant, values[dominant]);
  JointValuesCommand::Values poseBefore, poseAfter;
  for (int j : {p.left, p.right})
    if (values[j] != pose_[j]) {
      poseBefore.emplace_back(j, pose_[j]);
      poseAfter.emplace_back(j, values[j]);
    }
  undo_->push(new SetCouplingCommand(this, pair, before, state, poseBefore, poseAfter));
}

void Document::applyCouplingState(int pair, kme::CouplingState state) {
  couplings_.set_state(pair, state);
  emit couplingsChanged();
}

// ---- sequence -------------------------------------------------------------------------------

void Document::setCurrentRow(int row) {
  if (row < -1 || row >= poseCount()) row = -1;
  if (row == currentRow_) return;
  currentRow_ = row;
  emit currentRowChanged(row);
}

QString Document::push(std::unique_ptr<kme::MotionCommand> command) {
  if (auto why = command->check(motion_); !why.empty()) {
    emit message(QString::fromStdString(why), true);
    return QString::fromStdString(why);
  }
  undo_->push(new MotionUndoCommand(this, std::move(command)));
  return {};
}

void Document::notifyMotionEdited(int focusRow) {
  bool structural = poseCount() != shownPoseCount_;
  shownPoseCount_ = poseCount();
  if (currentRow_ >= poseCount()) currentRow_ = poseCount() - 1;
  emit motionEdited(focusRow, structural);
  if (focusRow >= 0) setCurrentRow(std::min(focusRow, poseCount() - 1));
  updateDirty();
}

QString Document::nextPoseName() const {
  // "pose N" with N one more than the largest used
  int n = poseCount() + 1;
  for (const auto& p : motion_.poses) {
    if (p.name.rfind("pose ", 0) == 0) {
      bool ok = false;
      int k = QString::fromStdString(p.name.substr(5)).toInt(&ok);
      if (ok && k >= n) n = k + 1;
    }
  }
  return QStringLiteral("pose %1").arg(n);
}

kme::PoseValues Document::masked(const kme::PoseValues& values, const kme::PoseValues* others) const {
  if (storeMask_.size() != values.size()) return values;
  kme::PoseValues out = values;
  for (std::size_t j = 0; j < out.size(); ++j)
    if (!storeMask_[j]) out[j] = others && j < others->size() ? (*others)[j] : std::nullopt;
  return out;
}

void Document::setStoreMask(std::vector<bool> mask) {
  if (mask.size() != robot_.size() || std::find(mask.begin(), mask.end(), false) == mask.end()) mask.clear();
  storeMask_ = std::move(mask);
}

bool Document::storesNothing() {
  if (storeMask_.empty() || std::find(storeMask_.begin(), storeMask_.end(), true) != storeMask_.end()) return false;
  emit message(QStringLiteral("The store scope has no joints: choose chains (Store: menu) or all joints"), true);
  return true;
}

kme::Pose Document::makePose(const QString& name) const {
  kme::Pose p;
  p.name = (name.isEmpty() ? nextPoseName() : name).toStdString();
  p.time = newPoseTime_;
  p.values = masked(sliderValues(), nullptr);
  return p;
}

QString Document::storePose() {
  if (storesNothing()) return QStringLiteral("nothing to store");
  return push(kme::store_pose(makePose({})));
}

QString Document::storeValues(const std::vector<double>& values, const QString& name) {
  if (storesNothing()) return QStringLiteral("nothing to store");
  auto p = makePose(name);
  p.values = masked(kme::Pose::full(values), nullptr);
  return push(kme::store_pose(std::move(p)));
}

QString Document::insertPose() {
  if (storesNothing()) return QStringLiteral("nothing to store");
  return push(kme::insert_pose(currentRow_, makePose({})));
}

QString Document::needSelection(const char* what) {
  if (currentRow_ >= 0 && currentRow_ < poseCount()) return {};
  QString why = QStringLiteral("%1: select a pose in the sequence first").arg(QLatin1String(what));
  emit message(why, true);
  return why;
}

QString Document::updatePose() {
  if (auto why = needSelection("Update pose"); !why.isEmpty()) return why;
  if (storesNothing()) return QStringLiteral("nothing to store");
  return push(kme::update_pose(currentRow_, masked(sliderValues(), &motion_.poses[currentRow_].values)));
}

QString Document::deletePose() {
  if (auto why = needSelection("Delete pose"); !why.isEmpty()) return why;
  return push(kme::delete_pose(currentRow_));
}

QString Document::swapPoses(int a, int b) { return push(kme::swap_poses(a, b)); }

QString Document::movePoseUp() {
  if (auto why = needSelection("Move up"); !why.isEmpty()) return why;
  if (currentRow_ == 0) return QStringLiteral("the first pose cannot move up");
  return push(kme::move_pose_up(currentRow_));
}

QString Document::movePoseDown() {
  if (auto why = needSelection("Move down"); !why.isEmpty()) return why;
  if (currentRow_ == poseCount() - 1) return QStringLiteral("the last pose cannot move down");
  return push(kme::move_pose_down(currentRow_));
}
QString Document::renamePose(int row, const QString& name) { return push(kme::rename_pose(row, name.toStdString())); }
QString Document::retimePose(int row, double seconds) { return push(kme::retime_pose(row, seconds)); }

QString Document::setPoseValue(int row, int joint, std::optional<double> value) {
  if (row < 0 || row >= poseCount() || joint < 0 || joint >= static_cast<int>(robot_.size()))
    return QStringLiteral("no such cell");
  auto values = motion_.poses[row].values;
  if (values.at(joint) == value) return {};
  values.at(joint) = value;
  return push(kme::update_pose(row, values));
}

QString Document::setPoseKind(int row, kme::Interpolation kind) {
  if (row < 0 || row >= poseCount()) return QStringLiteral("no such pose");
  if (motion_.poses[row].interpolation == kind) return {};
  kme::Pose pose = motion_.poses[row];
  pose.interpolation = kind;
  return replacePoses({{row, std::move(pose)}}, QStringLiteral("Pose %1: %2 transition")
                                                    .arg(row + 1)
                                                    .arg(QString::fromStdString(std::string(kme::to_string(kind)))));
}

QString Document::replacePoses(std::vector<std::pair<int, kme::Pose>> poses, const QString& text, bool merge) {
  return push(kme::replace_poses(std::move(poses), text.toStdString(), merge && drag_ != 0 ? drag_ : -1));
}

QString Document::insertPoses(int after, std::vector<kme::Pose> poses) {
  return push(kme::insert_poses(after, std::move(poses)));
}

// ---- dirty state and autosave ---------------------------------------------------------------

void Document::updateDirty() {
  bool dirty = !saved_ || !(motion_ == *saved_);
  if (dirty) scheduleAutosave();
  else if (recovery_->hasAutosave()) recovery_->remove();  // back to the saved state
  if (dirty == dirty_) return;
  dirty_ = dirty;
  emit dirtyChanged(dirty_);
}

void Document::setAutosaveInterval(int ms) { autosave_.setInterval(ms); }

void Document::scheduleAutosave() {
  if (!autosave_.isActive()) autosave_.start();
}

void Document::autosaveNow() {
  autosave_.stop();
  if (!dirty_) return;
  auto error = recovery_->write(motion_, robot_, filePath_);
  if (!error.isEmpty()) emit message(QStringLiteral("Autosave failed: %1").arg(error), true);
}

LoadReport Document::recover(const RecoveryEntry& entry) {
  LoadReport r;
  if (!entry.robot.isEmpty() && QString::fromStdString(robot_.name) != entry.robot) {
    auto robotReport = loadRobot(entry.robot);
    r.messages << robotReport.messages;
    r.robotChanged = robotReport.ok;
  }
  auto read = kme::read_motion_file(entry.motionFile.toStdString(), &robot_, kme::MotionFormat::native);
  r.messages << diagnosticLines(read.diagnostics);
  if (!read.motion || read.diagnostics.has_errors()) {
    r.summary = QStringLiteral("Cannot recover %1: %2")
                    .arg(entry.motionFile, QString::fromStdString(read.diagnostics.first_error()));
    return r;
  }
  // the recovered motion is unsaved work: dirty until saved
  resetMotion(std::move(*read.motion), entry.originalPath, false);
  Recovery::discard(entry);
  autosaveNow();  // this session owns the work now
  r.ok = true;
  r.summary = QStringLiteral("Recovered %1: save it to keep it").arg(entry.describe());
  return r;
}

}  // namespace kme::editor
