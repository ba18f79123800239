// Autosave files for crash recovery. Each editor session writes <dir>/<session>.kmotion (the
// motion, native format) and <session>.json (which file, which robot, when) and holds
// <session>.lock while it runs. A session that ended without cleaning up (a crash) leaves files
// whose lock is stale or gone: those are offered for recovery by the next editor.
#pragma once

#include <memory>

#include <QDateTime>
#include <QList>
#include <QString>

#include "kme/motion.hpp"
#include "kme/robot.hpp"

class QLockFile;

namespace kme::editor {

struct RecoveryEntry {
  QString motionFile;    // the autosaved motion (.kmotion)
  QString originalPath;  // the file being edited, "" if untitled
  QString robot;         // bundled robot name or description file path
  QDateTime saved;
  int poses = 0;
  QString describe() const;  // "wave.kmotion (nao-rc, 7 poses), autosaved 12:03:10"
};

class Recovery {
 public:
  // dir: default QStandardPaths::AppDataLocation + "/recovery"
  explicit Recovery(QString dir = defaultDir());
  ~Recovery();
  Recovery(const Recovery&) = delete;
  Recovery& operator=(const Recovery&) = delete;

  static QString defaultDir();
  QString dir() const { return dir_; }
  QString sessionMotionFile() const;

  // this session's autosave; "" or the error
  QString write(const kme::Motion& motion, const kme::RobotDescription& robot, const QString& originalPath);
  bool hasAutosave() const;
  void remove();   // saved or closed cleanly: nothing to recover
  void abandon();  // tests: behave as if the process had crashed (files stay, the lock goes)

  // autosaves of sessions that are gone (crashed), newest first
  static QList<RecoveryEntry> orphans(const QString& dir = defaultDir());
  static void discard(const RecoveryEntry& entry);

 private:
  QString base() const;
  QString dir_;
  QString session_;
  std::unique_ptr<QLockFile> lock_;
};

}  // namespace kme::editor
