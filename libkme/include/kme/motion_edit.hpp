// Editing operations on a motion as undoable commands, shared by the editor and scripts.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "kme/motion.hpp"

namespace kme {

class MotionCommand {
 public:
  virtual ~MotionCommand() = default;
  // "" if the command can be applied to this motion, else why not
  virtual std::string check(const Motion& motion) const = 0;
  virtual void redo(Motion& motion) = 0;
  virtual void undo(Motion& motion) = 0;
  virtual std::string text() const = 0;  // for menus: "Store pose", "Rename pose 3", ...
  // commands with the same non-negative id may fold into one undo step
  virtual int merge_id() const { return -1; }
  virtual bool merge_with(const MotionCommand& /*next*/) { return false; }
  // the row to select after redo / undo (-1: keep)
  virtual int focus_after_redo() const { return -1; }
  virtual int focus_after_undo() const { return -1; }
};

// store: append a pose at the end of the sequence
std::unique_ptr<MotionCommand> store_pose(Pose pose);
// insert a pose right after `after` (-1 inserts at the front)
std::unique_ptr<MotionCommand> insert_pose(int after, Pose pose);
// replace the values of pose `index`, keeping its name and time
std::unique_ptr<MotionCommand> update_pose(int index, PoseValues values);
std::unique_ptr<MotionCommand> delete_pose(int index);
std::unique_ptr<MotionCommand> swap_poses(int a, int b);
// move pose `index` one place up (towards the start) or down
std::unique_ptr<MotionCommand> move_pose_up(int index);
std::unique_ptr<MotionCommand> move_pose_down(int index);
std::unique_ptr<MotionCommand> rename_pose(int index, std::string name);
// set the transition time; with `merge`, successive retimes of the same pose fold into one undo
// step (a spin box being dragged), without it each is a step of its own
std::unique_ptr<MotionCommand> retime_pose(int index, double time, bool merge = false);
// replace whole poses (name, time, kind, values, handles) at these indices, in one step: a pose
// operation (mirror, copy a side, change a kind) or one move of a drag. With merge_key >= 0 a
// later replace of the same indices with the same key folds into this one (one drag, one step)
std::unique_ptr<MotionCommand> replace_poses(std::vector<std::pair<int, Pose>> poses, std::string text,
                                             int merge_key = -1);
// insert these poses right after `after` (-1: at the front), in one step (paste)
std::unique_ptr<MotionCommand> insert_poses(int after, std::vector<Pose> poses);

// a linear history of commands applied to one motion
class UndoStack {
 public:
  // check, apply and record; returns "" or the reason nothing was done
  std::string push(std::unique_ptr<MotionCommand> command, Motion& motion);
  bool can_undo() const { return index_ > 0; }
  bool can_redo() const { return index_ < commands_.size(); }
  bool undo(Motion& motion);
  bool redo(Motion& motion);
  std::string undo_text() const;
  std::string redo_text() const;
  std::size_t size() const { return commands_.size(); }
  std::size_t index() const { return index_; }
  // saved-state tracking for "unsaved changes"
  void set_clean() { clean_index_ = static_cast<long>(index_); }
  bool is_clean() const { return clean_index_ == static_cast<long>(index_); }
  void clear();

 private:
  std::vector<std::unique_ptr<MotionCommand>> commands_;
  std::size_t index_ = 0;
  long clean_index_ = 0;
  bool merge_allowed_ = false;
};

}  // namespace kme
