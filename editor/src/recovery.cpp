#include "recovery.hpp"

#include <algorithm>

#include <QCoreApplication>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QJsonDocument>
#include <QJsonObject>
#include <QLockFile>
#include <QStandardPaths>
#include <QUuid>

#include "kme/formats/motion_file.hpp"

namespace kme::editor {

QString RecoveryEntry::describe() const {
  QString name = originalPath.isEmpty() ? QStringLiteral("untitled motion") : QFileInfo(originalPath).fileName();
  return QStringLiteral("%1 (%2, %3 poses), autosaved %4")
      .arg(name, robot)
      .arg(poses)
      .arg(saved.toLocalTime().toString(QStringLiteral("yyyy-MM-dd hh:mm:ss")));
}

Recovery::Recovery(QString dir)
    : dir_(std::move(dir)), session_(QUuid::createUuid().toString(QUuid::WithoutBraces).left(13)) {}

Recovery::~Recovery() = default;

QString Recovery::defaultDir() {
  return QStandardPaths::writableLocation(QStandardPaths::AppDataLocation) + QStringLiteral("/recovery");
}

QString Recovery::base() const { return dir_ + QLatin1Char('/') + session_; }
QString Recovery::sessionMotionFile() const { return base() + QStringLiteral(".kmotion"); }
bool Recovery::hasAutosave() const { return QFile::exists(sessionMotionFile()); }

QString Recovery::write(const kme::Motion& motion, const kme::RobotDescription& robot,
                        const QString& originalPath) {
  if (!QDir().mkpath(dir_)) return QStringLiteral("cannot create the recovery folder %1").arg(dir_);
  if (!lock_) {
    lock_ = std::make_unique<QLockFile>(base() + QStringLiteral(".lock"));
    lock_->setStaleLockTime(0);  // stale only when the process is gone, however long it runs
    if (!lock_->tryLock(0)) {
      lock_.reset();
      return QStringLiteral("cannot lock the recovery file in %1").arg(dir_);
    }
  }
  auto error = kme::write_motion_file(sessionMotionFile().toStdString(), motion, &robot, kme::MotionFormat::native);
  if (!error.empty()) return QString::fromStdString(error);
  QJsonObject meta;
  meta[QStringLiteral("original")] = originalPath;
  // a bundled robot by name, another one by its description file
  auto bundled = kme::bundled_robot_names();
  bool isBundled = std::find(bundled.begin(), bundled.end(), robot.name) != bundled.end();
  meta[QStringLiteral("robot")] =
      isBundled || robot.source_file.empty() ? QString::fromStdString(robot.name) : QString::fromStdString(robot.source_file);
  meta[QStringLiteral("saved")] = QDateTime::currentDateTimeUtc().toString(Qt::ISODate);
  meta[QStringLiteral("poses")] = static_cast<int>(motion.poses.size());
  QFile f(base() + QStringLiteral(".json"));
  if (!f.open(QIODevice::WriteOnly | QIODevice::Truncate)) return f.errorString();
  f.write(QJsonDocument(meta).toJson());
  return {};
}

void Recovery::remove() {
  QFile::remove(sessionMotionFile());
  QFile::remove(base() + QStringLiteral(".json"));
  if (lock_) lock_->unlock();
  lock_.reset();
}

void Recovery::abandon() {
  if (lock_) lock_->unlock();
  lock_.reset();
  // a new session id: this object no longer owns the files it leaves behind
  session_ = QUuid::createUuid().toString(QUuid::WithoutBraces).left(13);
}

QList<RecoveryEntry> Recovery::orphans(const QString& dir) {
  QList<RecoveryEntry> out;
  QDir d(dir);
  for (const auto& info : d.entryInfoList({QStringLiteral("*.kmotion")}, QDir::Files)) {
    const QString stem = d.filePath(info.completeBaseName());
    QLockFile probe(stem + QStringLiteral(".lock"));
    probe.setStaleLockTime(0);
    if (!probe.tryLock(0)) continue;  // its session is alive
    probe.unlock();
    RecoveryEntry e;
    e.motionFile = info.absoluteFilePath();
    QFile f(stem + QStringLiteral(".json"));
    if (f.open(QIODevice::ReadOnly)) {
      auto meta = QJsonDocument::fromJson(f.readAll()).object();
      e.originalPath = meta.value(QStringLiteral("original")).toString();
      e.robot = meta.value(QStringLiteral("robot")).toString();
      e.saved = QDateTime::fromString(meta.value(QStringLiteral("saved")).toString(), Qt::ISODate);
      e.poses = meta.value(QStringLiteral("poses")).toInt();
    }
    if (!e.saved.isValid()) e.saved = info.lastModified();
    out.push_back(e);
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.saved > b.saved; });
  return out;
}

void Recovery::discard(const RecoveryEntry& entry) {
  QFileInfo info(entry.motionFile);
  const QString stem = info.absolutePath() + QLatin1Char('/') + info.completeBaseName();
  QFile::remove(entry.motionFile);
  QFile::remove(stem + QStringLiteral(".json"));
  QFile::remove(stem + QStringLiteral(".lock"));
}

}  // namespace kme::editor
