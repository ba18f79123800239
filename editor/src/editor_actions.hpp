// The editor's actions (menus, tool buttons and keyboard shortcuts share them).
#pragma once

#include <QObject>

class QAction;

namespace kme::editor {

struct EditorActions {
  // file
  QAction* newFile = nullptr;
  QAction* open = nullptr;
  QAction* save = nullptr;
  QAction* saveAs = nullptr;
  QAction* exportKme = nullptr;
  QAction* exportMirrored = nullptr;
  QAction* exportScaled = nullptr;
  QAction* exportExecutor = nullptr;
  QAction* robotFile = nullptr;
  QAction* quit = nullptr;
  // sequence
  QAction* store = nullptr;
  QAction* insert = nullptr;
  QAction* update = nullptr;
  QAction* capture = nullptr;
  QAction* remove = nullptr;
  QAction* swap = nullptr;
  QAction* up = nullptr;
  QAction* down = nullptr;
  // pose operations on the selected poses (pose_operations.hpp)
  QAction* mirrorPoses = nullptr;
  QAction* leftToRight = nullptr;
  QAction* rightToLeft = nullptr;
  QAction* copyPoses = nullptr;
  QAction* pastePoses = nullptr;
  QAction* storeStiffness = nullptr;  // the robot's stiffness into the selected poses
  QAction* clearStiffness = nullptr;
  // playback
  QAction* play = nullptr;
  QAction* step = nullptr;
  QAction* stop = nullptr;
  // sliders and robot
  QAction* sendSliders = nullptr;
  QAction* showRobot = nullptr;
};

// creates every action (text, shortcut, tool tip, objectName "action<Name>") as children of parent
EditorActions createEditorActions(QObject* parent);

}  // namespace kme::editor
