#include "undo_commands.hpp"

#include "document.hpp"

namespace kme::editor {

MotionUndoCommand::MotionUndoCommand(Document* document, std::unique_ptr<kme::MotionCommand> command)
    : document_(document), command_(std::move(command)) {
  setText(QString::fromStdString(command_->text()));
}

void MotionUndoCommand::redo() {
  command_->redo(document_->motionForCommands());
  document_->notifyMotionEdited(command_->focus_after_redo());
}

void MotionUndoCommand::undo() {
  command_->undo(document_->motionForCommands());
  document_->notifyMotionEdited(command_->focus_after_undo());
}

int MotionUndoCommand::id() const {
  int m = command_->merge_id();
  return m < 0 ? -1 : motionCommandBase + m;
}

bool MotionUndoCommand::mergeWith(const QUndoCommand* other) {
  auto* next = dynamic_cast<const MotionUndoCommand*>(other);
  if (!next) return false;
  // libkme keeps this command's "before" and takes the newer "after"; the newer command has
  // already been applied to the motion by QUndoStack::push
  return command_->merge_with(*next->command_);
}

JointValuesCommand::JointValuesCommand(Document* document, Origin origin, int joint, Values before, Values after,
                                       int drag, const QString& text)
    : document_(document), origin_(origin), joint_(joint), before_(std::move(before)), after_(std::move(after)),
      drag_(drag) {
  setText(text);
}

// a slider's or a drag's edit moves the robot's joints; a whole pose (capture) only shows
void JointValuesCommand::redo() { document_->applyJointValues(after_, sends()); }
void JointValuesCommand::undo() { document_->applyJointValues(before_, sends()); }

bool JointValuesCommand::mergeWith(const QUndoCommand* other) {
  auto* next = dynamic_cast<const JointValuesCommand*>(other);
  // the same drag: of one slider, or one drag in the 3D view (whatever joints it reaches)
  if (!next || drag_ == 0 || next->origin_ != origin_ || next->drag_ != drag_) return false;
  if (origin_ == Origin::slider && next->joint_ != joint_) return false;
  // keep our "before" of every joint; take the newest "after", adding joints the drag reached
  for (const auto& [j, v] : next->after_) {
    bool found = false;
    for (auto& a : after_)
      if (a.first == j) {
        a.second = v;
        found = true;
      }
    if (!found) after_.emplace_back(j, v);
  }
  for (const auto& [j, v] : next->before_) {
    bool found = false;
    for (const auto& b : before_) found = found || b.first == j;
    if (!found) before_.emplace_back(j, v);
  }
  return true;
}

SetCouplingCommand::SetCouplingCommand(Document* document, int pair, kme::CouplingState before,
                                       kme::CouplingState after, JointValuesCommand::Values poseBefore,
                                       JointValuesCommand::Values poseAfter)
    : document_(document), pair_(pair), before_(before), after_(after), poseBefore_(std::move(poseBefore)),
      poseAfter_(std::move(poseAfter)) {
  setText(QStringLiteral("Change coupling"));
}

void SetCouplingCommand::redo() {
  document_->applyCouplingState(pair_, after_);
  if (!poseAfter_.empty()) document_->applyJointValues(poseAfter_, false);
}

void SetCouplingCommand::undo() {
  document_->applyCouplingState(pair_, before_);
  if (!poseBefore_.empty()) document_->applyJointValues(poseBefore_, false);
}

}  // namespace kme::editor
