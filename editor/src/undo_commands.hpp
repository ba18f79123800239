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

// edits of joint values, the one command of the sliders and the 3D view's drags: successive
// edits of one drag merge into one step
class JointValuesCommand final : public QUndoCommand {
 public:
  using Values = std::vector<std::pair<int, double>>;  // (joint, value)
  // who edits: a slider (its joint, sent to the robot), a Cartesian drag in the 3D view (the
  // joints it moved, sent), or a whole pose the sliders take (a capture: shown, never sent)
  enum class Origin { slider, cartesianDrag, shownPose };
  // joint: the slider's joint (else -1). drag: the document's or the 3D view's drag serial
  // (0 = no drag in progress: never merges)
  JointValuesCommand(Document* document, Origin origin, int joint, Values before, Values after, int drag,
                     const QString& text);
  void redo() override;
  void undo() override;
  int id() const override { return origin_ == Origin::cartesianDrag ? cartesianDragId : setJointId; }
  bool mergeWith(const QUndoCommand* other) override;
  int joint() const { return joint_; }
  int drag() const { return drag_; }

 private:
  bool sends() const { return origin_ != Origin::shownPose; }
  Document* document_;
  Origin origin_;
  int joint_;
  Values before_, after_;
  int drag_;
};

// a coupling's type or dominant side; switching one on also aligns the follower
class SetCouplingCommand final : public QUndoCommand {
 public:
  SetCouplingCommand(Document* document, int pair, kme::CouplingState before, kme::CouplingState after,
                     JointValuesCommand::Values poseBefore, JointValuesCommand::Values poseAfter);
  void redo() override;
  void undo() override;

 private:
  Document* document_;
  int pair_;
  kme::CouplingState before_, after_;
  JointValuesCommand::Values poseBefore_, poseAfter_;
};

}  // namespace kme::editor
