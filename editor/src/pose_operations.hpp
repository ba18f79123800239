// Pose operations on the selected poses, each one undo step: mirror them in place, copy the robot's
// left side onto its right (or back), copy them to the clipboard and paste poses (from this or
// another editor, even of another robot: joints are matched by name) after the current one.
//
// The clipboard holds the poses as a .kmotion document (docs/formats.md) under the MIME type
// application/x-kme-poses, and the same text as text/plain (readable, pasteable into a file).
#pragma once

#include <QList>
#include <QObject>
#include <QString>

#include "kme/motion.hpp"
#include "kme/robot.hpp"

class QMimeData;

namespace kme::editor {

class Document;

inline constexpr char posesMimeType[] = "application/x-kme-poses";

// the poses `rows` of the motion as clipboard data; nullptr and `error` set when it cannot be
QMimeData* posesToMime(const kme::Motion& motion, const kme::RobotDescription& robot, const QList<int>& rows,
                       QString* error);

struct PastedPoses {
  std::vector<kme::Pose> poses;  // in the robot's joints; joints the source lacks are unset
  QString error;                 // nothing to paste, and why
  QString note;                  // what was left out (joints the robot lacks), "" if nothing
};
// the poses of clipboard data (application/x-kme-poses, or text/plain holding a .kmotion document)
PastedPoses posesFromMime(const QMimeData* data, const kme::RobotDescription& robot);

class PoseOperations final : public QObject {
  Q_OBJECT
 public:
  explicit PoseOperations(Document* document, QObject* parent = nullptr);
  // "" or why nothing was done; rows empty: the current pose
  QString mirror(const QList<int>& rows);
  QString copySide(const QList<int>& rows, bool fromLeft);
  QString copy(const QList<int>& rows);
  QString paste();  // after the current pose (at the end when none is selected)
  // the poses' stiffness (docs/formats.md, "Stiffness per pose"): set to `stiffness` (per joint,
  // NaN: not set; empty: not known, refused), or cleared
  QString storeStiffness(const QList<int>& rows, const std::vector<double>& stiffness);
  QString clearStiffness(const QList<int>& rows);

 signals:
  void message(const QString& text, bool isError);

 private:
  QList<int> targetRows(const QList<int>& rows, const char* what);
  QString apply(const QList<int>& rows, const kme::Motion& changed, const QString& text);
  QString fail(const QString& why);
  QString setStiffness(const QList<int>& rows, const std::vector<double>* stiffness);

  Document* document_;
};

}  // namespace kme::editor
