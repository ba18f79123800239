#include "editor_actions.hpp"

#include "kme/formats/motion_file.hpp"

#include <QAction>
#include <QKeySequence>

namespace kme::editor {

namespace {
QAction* make(QObject* parent, const char* name, const QString& text, const QList<QKeySequence>& keys,
              const QString& tip) {
  auto* a = new QAction(text, parent);
  a->setObjectName(QStringLiteral("action") + QLatin1String(name));
  a->setShortcuts(keys);
  QString full = tip.isEmpty() ? QString(text).remove(QLatin1Char('&')) : tip;
  if (!keys.isEmpty()) full += QStringLiteral("  [%1]").arg(keys.first().toString(QKeySequence::NativeText));
  a->setToolTip(full);
  a->setStatusTip(full);
  a->setShortcutContext(Qt::WindowShortcut);
  return a;
}
}  // namespace

EditorActions createEditorActions(QObject* p) {
  EditorActions a;
  a.newFile = make(p, "New", QStringLiteral("&New"), {QKeySequence::New}, {});
  a.open = make(p, "Open", QStringLiteral("&Open…"), {QKeySequence::Open}, QStringLiteral("Open a motion: %1").arg(QString::fromStdString(kme::motion_file_types())));
  a.save = make(p, "Save", QStringLiteral("&Save"), {QKeySequence::Save}, {});
  a.saveAs = make(p, "SaveAs", QStringLiteral("Save &As…"), {QKeySequence(QStringLiteral("Ctrl+Shift+S"))}, {});
  a.exportKme = make(p, "ExportKme", QStringLiteral("Export as original &KME (.kme)…"), {},
                     QStringLiteral("Write the motion in the original KME format (play%v1%…%t lines)"));
  a.exportMirrored = make(p, "ExportMirrored", QStringLiteral("Export &mirrored…"), {},
                          QStringLiteral("Write the motion mirrored in the sagittal plane (left and right exchanged)"));
  a.exportScaled = make(p, "ExportScaled", QStringLiteral("Export &time-scaled…"), {},
                        QStringLiteral("Write the motion with its times multiplied by a factor"));
  a.exportExecutor = make(p, "ExportExecutor", QStringLiteral("Export for the &executor (.kmx)…"), {},
                          QStringLiteral("Write the motion for the executor your robot controller embeds (as kme compile)"));
  a.robotFile = make(p, "RobotFile", QStringLiteral("Robot description &file…"), {},
                     QStringLiteral("Use a robot description (.xml) from a file"));
  a.quit = make(p, "Quit", QStringLiteral("&Quit"), {QKeySequence::Quit}, {});

  a.store = make(p, "Store", QStringLiteral("Store Pose"), {QKeySequence(QStringLiteral("Ctrl+Return")), QKeySequence(QStringLiteral("Ctrl+Enter"))},
                 QStringLiteral("Append the slider pose at the end of the sequence"));
  a.insert = make(p, "Insert", QStringLiteral("Insert Pose"), {QKeySequence(QStringLiteral("Ctrl+I"))},
                  QStringLiteral("Insert the slider pose right after the selected pose"));
  a.update = make(p, "Update", QStringLiteral("Update Pose"), {QKeySequence(QStringLiteral("Ctrl+U"))},
                  QStringLiteral("Give the selected pose the slider values"));
  a.capture = make(p, "Capture", QStringLiteral("Capture Pose"), {QKeySequence(QStringLiteral("Ctrl+Shift+C"))},
                   QStringLiteral("Read the robot's current joints into the sliders and store them as a new pose"));
  a.remove = make(p, "Delete", QStringLiteral("Delete"), {QKeySequence::Delete}, QStringLiteral("Delete the selected pose"));
  a.swap = make(p, "Swap", QStringLiteral("Swap"), {}, QStringLiteral("Swap the two selected poses (or the selected one with the next)"));
  a.up = make(p, "MoveUp", QStringLiteral("Move Up"), {QKeySequence(QStringLiteral("Ctrl+Up"))}, QStringLiteral("Move the selected pose one place up"));
  a.down = make(p, "MoveDown", QStringLiteral("Move Down"), {QKeySequence(QStringLiteral("Ctrl+Down"))},
                QStringLiteral("Move the selected pose one place down"));
  a.mirrorPoses = make(p, "MirrorPoses", QStringLiteral("&Mirror Poses"), {QKeySequence(QStringLiteral("Ctrl+M"))},
                       QStringLiteral("Mirror the selected poses in place (left and right exchanged)"));
  a.leftToRight = make(p, "LeftToRight", QStringLiteral("Copy &Left Side onto Right"), {},
                       QStringLiteral("In the selected poses, the robot's right joints take the left ones' values, mirrored"));
  a.rightToLeft = make(p, "RightToLeft", QStringLiteral("Copy &Right Side onto Left"), {},
                       QStringLiteral("In the selected poses, the robot's left joints take the right ones' values, mirrored"));
  a.copyPoses = make(p, "CopyPoses", QStringLiteral("&Copy Poses"), {QKeySequence::Copy},
                     QStringLiteral("Copy the selected poses to the clipboard (paste them into any open motion)"));
  a.pastePoses = make(p, "PastePoses", QStringLiteral("&Paste Poses"), {QKeySequence::Paste},
                      QStringLiteral("Insert the poses of the clipboard after the selected pose (joints matched by name)"));
  a.storeStiffness = make(p, "StoreStiffness", QStringLiteral("Store Robot's S&tiffness in Poses"), {},
                          QStringLiteral("The selected poses set the stiffness the robot has now (the Stiffness panel's), "
                                         "from the transition into each on: e.g. limp arms during a stand-up"));
  a.clearStiffness = make(p, "ClearStiffness", QStringLiteral("Clear Pose Stiffness"), {},
                          QStringLiteral("The selected poses no longer set a stiffness"));

  a.play = make(p, "Play", QStringLiteral("▶ Play"), {QKeySequence(Qt::Key_F5)},
                QStringLiteral("Play the sequence on the robot from the selected pose"));
  a.step = make(p, "Step", QStringLiteral("▶| Step"), {QKeySequence(Qt::Key_F6)},
                QStringLiteral("Play one transition: from the selected pose to the next"));
  a.stop = make(p, "Stop", QStringLiteral("■ Stop"), {QKeySequence(Qt::Key_Escape), QKeySequence(Qt::Key_F8)},
                QStringLiteral("Stop: the robot holds the pose it has reached"));
  a.sendSliders = make(p, "SendSliders", QStringLiteral("Send to Robot"), {QKeySequence(QStringLiteral("Ctrl+G"))},
                       QStringLiteral("Move the robot to the slider pose, as a timed transition from where it is"));
  a.showRobot = make(p, "ShowRobot", QStringLiteral("Show Robot's Pose"), {QKeySequence(QStringLiteral("Ctrl+Shift+G"))},
                     QStringLiteral("The sliders take the robot's commanded pose and follow it again (nothing moves)"));
  return a;
}

}  // namespace kme::editor
