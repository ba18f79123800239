#include "pose_operations.hpp"

#include <algorithm>
#include <cmath>

#include <QApplication>
#include <QClipboard>
#include <QMimeData>

#include "document.hpp"
#include "kme/formats/motion_file.hpp"
#include "kme/transform.hpp"

namespace kme::editor {

namespace {
// the motion with only these poses
kme::Motion subMotion(const kme::Motion& motion, const QList<int>& rows) {
  kme::Motion out = motion;
  out.poses.clear();
  for (int r : rows) out.poses.push_back(motion.poses[r]);
  return out;
}
}  // namespace

QMimeData* posesToMime(const kme::Motion& motion, const kme::RobotDescription& robot, const QList<int>& rows,
                       QString* error) {
  for (int r : rows)
    if (r < 0 || r >= static_cast<int>(motion.poses.size())) {
      if (error) *error = QStringLiteral("there is no pose %1").arg(r + 1);
      return nullptr;
    }
  if (rows.isEmpty()) {
    if (error) *error = QStringLiteral("no pose selected");
    return nullptr;
  }
  auto sub = subMotion(motion, rows);
  sub.robot = robot.name;
  sub.comment = "poses copied in kme-editor";
  auto written = kme::write_motion_text(sub, &robot, kme::MotionFormat::native);
  if (written.diagnostics.has_errors()) {
    if (error) *error = QString::fromStdString(written.diagnostics.first_error());
    return nullptr;
  }
  auto* data = new QMimeData;
  const QByteArray text = QByteArray::fromStdString(written.text);
  data->setData(QString::fromLatin1(posesMimeType), text);
  data->setText(QString::fromUtf8(text));
  return data;
}

PastedPoses posesFromMime(const QMimeData* data, const kme::RobotDescription& robot) {
  PastedPoses out;
  if (!data) {
    out.error = QStringLiteral("the clipboard is empty");
    return out;
  }
  QByteArray bytes = data->data(QString::fromLatin1(posesMimeType));
  if (bytes.isEmpty() && data->hasText()) bytes = data->text().toUtf8();
  if (bytes.trimmed().isEmpty()) {
    out.error = QStringLiteral("the clipboard holds no poses (copy poses in kme-editor first)");
    return out;
  }
  // the document names its robot; its joints are matched to ours by name
  auto read = kme::read_motion_text(bytes.toStdString(), kme::MotionFormat::native, "clipboard", nullptr);
  if (!read.motion || read.diagnostics.has_errors()) {
    out.error = QStringLiteral("the clipboard holds no KME poses: %1")
                    .arg(QString::fromStdString(read.diagnostics.first_error()));
    return out;
  }
  const auto& from = *read.motion;
  std::vector<int> map(from.joints.size(), -1);  // source joint -> ours
  int matched = 0;
  QStringList dropped;
  for (std::size_t i = 0; i < from.joints.size(); ++i) {
    map[i] = robot.index_of(from.joints[i]);
    if (map[i] >= 0) ++matched;
    else dropped << QString::fromStdString(from.joints[i]);
  }
  if (matched == 0) {
    out.error = QStringLiteral("the copied poses are of robot %1: none of their joints is one of %2's")
                    .arg(QString::fromStdString(from.robot.empty() ? std::string("?") : from.robot),
                         QString::fromStdString(robot.name));
    return out;
  }
  for (const auto& p : from.poses) {
    kme::Pose pose;
    pose.name = p.name;
    pose.time = p.time;
    pose.interpolation = p.interpolation;
    pose.values.assign(robot.size(), std::nullopt);
    if (!p.handles.empty()) pose.handles.assign(robot.size(), std::nullopt);
    if (!p.stiffness.empty()) pose.stiffness.assign(robot.size(), std::nullopt);
    for (std::size_t i = 0; i < from.joints.size(); ++i) {
      if (map[i] < 0) continue;
      if (i < p.values.size()) pose.values[map[i]] = p.values[i];
      if (i < p.handles.size()) pose.handles[map[i]] = p.handles[i];
      if (i < p.stiffness.size()) pose.stiffness[map[i]] = p.stiffness[i];
    }
    out.poses.push_back(std::move(pose));
  }
  if (!dropped.isEmpty())
    out.note = QStringLiteral("left out %1 joint(s) robot %2 does not have: %3")
                   .arg(dropped.size())
                   .arg(QString::fromStdString(robot.name), dropped.join(QStringLiteral(", ")));
  return out;
}

PoseOperations::PoseOperations(Document* document, QObject* parent) : QObject(parent), document_(document) {}

QString PoseOperations::fail(const QString& why) {
  emit message(why, true);
  return why;
}

QList<int> PoseOperations::targetRows(const QList<int>& rows, const char* what) {
  QList<int> out = rows;
  if (out.isEmpty() && document_->currentRow() >= 0) out << document_->currentRow();
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  if (out.isEmpty()) fail(QStringLiteral("%1: select poses in the sequence first").arg(QLatin1String(what)));
  return out;
}

QString PoseOperations::apply(const QList<int>& rows, const kme::Motion& changed, const QString& text) {
  std::vector<std::pair<int, kme::Pose>> poses;
  for (int i = 0; i < rows.size(); ++i) poses.emplace_back(rows[i], changed.poses[i]);
  return document_->replacePoses(std::move(poses), text);
}

QString PoseOperations::mirror(const QList<int>& selected) {
  const auto rows = targetRows(selected, "Mirror");
  if (rows.isEmpty()) return QStringLiteral("no pose selected");
  std::string error;
  auto mirrored = kme::mirror(subMotion(document_->motion(), rows), document_->robot(), &error);
  if (!error.empty()) return fail(QString::fromStdString(error));
  return apply(rows, mirrored, rows.size() == 1 ? QStringLiteral("Mirror pose %1").arg(rows.first() + 1)
                                                : QStringLiteral("Mirror %1 poses").arg(rows.size()));
}

QString PoseOperations::copySide(const QList<int>& selected, bool fromLeft) {
  const auto rows = targetRows(selected, fromLeft ? "Copy left to right" : "Copy right to left");
  if (rows.isEmpty()) return QStringLiteral("no pose selected");
  std::string error;
  auto copied = kme::copy_side(subMotion(document_->motion(), rows), document_->robot(), fromLeft, &error);
  if (!error.empty()) return fail(QString::fromStdString(error));
  const QString what = fromLeft ? QStringLiteral("Left side onto right") : QStringLiteral("Right side onto left");
  return apply(rows, copied, rows.size() == 1 ? QStringLiteral("%1 in pose %2").arg(what).arg(rows.first() + 1)
                                              : QStringLiteral("%1 in %2 poses").arg(what).arg(rows.size()));
}

QString PoseOperations::copy(const QList<int>& selected) {
  const auto rows = targetRows(selected, "Copy poses");
  if (rows.isEmpty()) return QStringLiteral("no pose selected");
  QString error;
  auto* data = posesToMime(document_->motion(), document_->robot(), rows, &error);
  if (!data) return fail(QStringLiteral("Copy poses: %1").arg(error));
  QApplication::clipboard()->setMimeData(data);
  emit message(QStringLiteral("Copied %1 pose(s) to the clipboard").arg(rows.size()), false);
  return {};
}

QString PoseOperations::storeStiffness(const QList<int>& rows, const std::vector<double>& stiffness) {
  return setStiffness(rows, &stiffness);
}

QString PoseOperations::clearStiffness(const QList<int>& rows) { return setStiffness(rows, nullptr); }

QString PoseOperations::setStiffness(const QList<int>& selected, const std::vector<double>* given) {
  const bool clear = !given;
  const std::vector<double> none;
  const std::vector<double>& stiffness = given ? *given : none;
  const auto rows = targetRows(selected, clear ? "Clear stiffness" : "Store stiffness");
  if (rows.isEmpty()) return QStringLiteral("no pose selected");
  const auto& motion = document_->motion();
  if (!clear && stiffness.size() != motion.joints.size())
    return fail(QStringLiteral("Store stiffness: the robot's stiffness is not known (connect to the robot first)"));
  kme::Motion changed = subMotion(motion, rows);
  int set = 0;
  for (auto& pose : changed.poses) {
    pose.stiffness.clear();
    if (clear) continue;
    pose.stiffness.assign(motion.joints.size(), std::nullopt);
    for (std::size_t j = 0; j < stiffness.size(); ++j)
      if (std::isfinite(stiffness[j])) pose.stiffness[j] = std::clamp(stiffness[j], 0.0, 1.0), ++set;
  }
  if (!clear && set == 0) return fail(QStringLiteral("Store stiffness: the robot reports no stiffness yet"));
  const QString where = rows.size() == 1 ? QStringLiteral("pose %1").arg(rows.first() + 1) : QStringLiteral("%1 poses").arg(rows.size());
  const QString text = clear ? QStringLiteral("Clear stiffness of %1").arg(where) : QStringLiteral("Stiffness into %1").arg(where);
  if (auto why = apply(rows, changed, text); !why.isEmpty()) return fail(why);
  emit message(clear ? QStringLiteral("%1 no longer sets a stiffness").arg(where)
                     : QStringLiteral("%1 now sets the robot's stiffness from the transition into it on (kme-server ramps "
                                      "to it when it plays)").arg(where),
               false);
  return {};
}

QString PoseOperations::paste() {
  auto pasted = posesFromMime(QApplication::clipboard()->mimeData(), document_->robot());
  if (!pasted.error.isEmpty()) return fail(QStringLiteral("Paste poses: %1").arg(pasted.error));
  const int after = document_->currentRow() >= 0 ? document_->currentRow() : document_->poseCount() - 1;
  const int count = static_cast<int>(pasted.poses.size());
  if (auto why = document_->insertPoses(after, std::move(pasted.poses)); !why.isEmpty()) return why;
  emit message(QStringLiteral("Pasted %1 pose(s) after pose %2%3")
                   .arg(count)
                   .arg(after + 1)
                   .arg(pasted.note.isEmpty() ? QString() : QStringLiteral("; ") + pasted.note),
               false);
  return {};
}

}  // namespace kme::editor
