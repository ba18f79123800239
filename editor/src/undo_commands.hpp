// QUndoCommands of the editor. Sequence edits wrap libkme's MotionCommands (the edits are
// libkme's, not re-implemented here); slider and coupling edits act on the Document.
#pragma once

#include <memory>
#include <utility>
#include <vector>

#include <QUndoCommand>

#include "kme/coupling.hpp"
#include "kme/motion_edit.hpp"

namespace kme::editor {

class Document;

// ids for QUndoCommand::id(): commands with the same id may merge
enum CommandId : int { setJointId = 1, cartesianDragId = 2, motionCommandBase = 100 };

// one libkme MotionCommand on the document's motion
class MotionUndoCommand final : public QUndoCommand {
 public:
  MotionUndoCommand(Document* document, std::unique_ptr<kme::MotionCommand> command);
  void redo() override;
  void undo() override;
  int id() const override;
  bool mergeWith(const QUndoCommand* other) override;

 private:
  Document* document_;
  std::unique_ptr<kme::MotionCommand> command_;
};

// slider edits of one or more joints; successive edits during one drag merge into one step
class SetJointCommand final : public QUndoCommand {
 public:
  using Values = std::vector<std::pair<int, double>>;  // (joint, value)
  // joint: the joint the user moved (its edit goes to the robot), or -1 for a whole pose the
  // sliders take (a capture: shown, never sent). drag: the document's drag serial (0 = no drag
  // in progress: never merges)
  SetJointCommand(Document* document, int joint, Values before, Values after, int drag, const QString& text);
  void redo() override;
  void undo() override;
  int id() const override { return setJointId; }
  bool mergeWith(const QUndoCommand* other) override;
  int joint() const { return joint_; }
  int drag() const { return drag_; }

 private:
  Document* document_;
  int joint_;
  Values before_, after_;
  int drag_;
};

// a coupling's type or dominant side; switching one on also aligns the follower
class SetCouplingCommand final : public QUndoCommand {
 public:
  SetCouplingCommand(Document* document, int pair, kme::CouplingState before, kme::CouplingState after,
                     SetJointCommand::Values poseBefore, SetJointCommand::Values poseAfter);
  void redo() override;
  void undo() override;

 private:
  Document* document_;
  int pair_;
  kme::CouplingState before_, after_;
  SetJointCommand::Values poseBefore_, poseAfter_;
};

}  // namespace kme::editor
