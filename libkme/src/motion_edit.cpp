#include "kme/motion_edit.hpp"

#include <cmath>
#include <utility>

#include "kme/numbers.hpp"

namespace kme {

namespace {

std::string check_index(const Motion& m, int index, const char* what) {
  if (index < 0 || index >= static_cast<int>(m.poses.size()))
    return std::string(what) + ": there is no pose " + std::to_string(index + 1) + " (the motion has " +
           std::to_string(m.poses.size()) + ")";
  return {};
}

std::string check_values(const Motion& m, const PoseValues& values, const char* what) {
  if (values.size() != m.joints.size())
    return std::string(what) + ": the pose has " + std::to_string(values.size()) + " values, the motion has " +
           std::to_string(m.joints.size()) + " joints";
  for (std::size_t i = 0; i < values.size(); ++i)
    if (values[i] && !std::isfinite(*values[i]))
      return std::string(what) + ": joint '" + m.joints[i] + "' is not a finite number";
  return {};
}

std::string check_time(double time, const char* what) {
  if (!std::isfinite(time) || time < 0) return std::string(what) + ": the transition time must be a number >= 0";
  return {};
}

class InsertPose final : public MotionCommand {
 public:
  InsertPose(int after, Pose pose, bool append) : after_(after), pose_(std::move(pose)), append_(append) {}
  std::string check(const Motion& m) const override {
    const char* what = append_ ? "store pose" : "insert pose";
    if (!append_ && (after_ < -1 || after_ >= static_cast<int>(m.poses.size())))
      return std::string(what) + ": cannot insert after pose " + std::to_string(after_ + 1);
    if (auto e = check_values(m, pose_.values, what); !e.empty()) return e;
    return check_time(pose_.time, what);
  }
  void redo(Motion& m) override {
    at_ = append_ ? static_cast<int>(m.poses.size()) : after_ + 1;
    m.poses.insert(m.poses.begin() + at_, pose_);
  }
  void undo(Motion& m) override { m.poses.erase(m.poses.begin() + at_); }
  std::string text() const override { return append_ ? "Store pose" : "Insert pose"; }
  int focus_after_redo() const override { return at_; }
  int focus_after_undo() const override { return at_ - 1; }

 private:
  int after_;
  Pose pose_;
  bool append_;
  int at_ = 0;
};

class UpdatePose final : public MotionCommand {
 public:
  UpdatePose(int index, PoseValues values) : index_(index), values_(std::move(values)) {}
  std::string check(const Motion& m) const override {
    if (auto e = check_index(m, index_, "update pose"); !e.empty()) return e;
    return check_values(m, values_, "update pose");
  }
  void redo(Motion& m) override { std::swap(m.poses[index_].values, values_); }
  void undo(Motion& m) override { std::swap(m.poses[index_].values, values_); }
  std::string text() const override { return "Update pose " + std::to_string(index_ + 1); }
  int focus_after_redo() const override { return index_; }
  int focus_after_undo() const override { return index_; }

 private:
  int index_;
  PoseValues values_;
};

class DeletePose final : public MotionCommand {
 public:
  explicit DeletePose(int index) : index_(index) {}
  std::string check(const Motion& m) const override { return check_index(m, index_, "delete pose"); }
  void redo(Motion& m) override {
    removed_ = std::move(m.poses[index_]);
    m.poses.erase(m.poses.begin() + index_);
  }
  void undo(Motion& m) override { m.poses.insert(m.poses.begin() + index_, removed_); }
  std::string text() const override { return "Delete pose " + std::to_string(index_ + 1); }
  int focus_after_redo() const override { return index_ > 0 ? index_ - 1 : 0; }
  int focus_after_undo() const override { return index_; }

 private:
  int index_;
  Pose removed_;
};

class SwapPoses final : public MotionCommand {
 public:
  SwapPoses(int a, int b, std::string label) : a_(a), b_(b), label_(std::move(label)) {}
  std::string check(const Motion& m) const override {
    if (auto e = check_index(m, a_, "swap poses"); !e.empty()) return e;
    return check_index(m, b_, "swap poses");
  }
  void redo(Motion& m) override { std::swap(m.poses[a_], m.poses[b_]); }
  void undo(Motion& m) override { std::swap(m.poses[a_], m.poses[b_]); }
  std::string text() const override { return label_; }
  int focus_after_redo() const override { return b_; }
  int focus_after_undo() const override { return a_; }

 private:
  int a_, b_;
  std::string label_;
};

class RenamePose final : public MotionCommand {
 public:
  RenamePose(int index, std::string name) : index_(index), name_(std::move(name)) {}
  std::string check(const Motion& m) const override { return check_index(m, index_, "rename pose"); }
  void redo(Motion& m) override { std::swap(m.poses[index_].name, name_); }
  void undo(Motion& m) override { std::swap(m.poses[index_].name, name_); }
  std::string text() const override { return "Rename pose " + std::to_string(index_ + 1); }
  int focus_after_redo() const override { return index_; }
  int focus_after_undo() const override { return index_; }

 private:
  int index_;
  std::string name_;
};

class RetimePose final : public MotionCommand {
 public:
  RetimePose(int index, double time, bool merge) : index_(index), time_(time), merge_(merge) {}
  std::string check(const Motion& m) const override {
    if (auto e = check_index(m, index_, "retime pose"); !e.empty()) return e;
    return check_time(time_, "retime pose");
  }
  void redo(Motion& m) override {
    old_ = m.poses[index_].time;
    m.poses[index_].time = time_;
  }
  void undo(Motion& m) override { m.poses[index_].time = old_; }
  std::string text() const override { return "Set time of pose " + std::to_string(index_ + 1); }
  int merge_id() const override { return merge_ ? 1 : -1; }
  bool merge_with(const MotionCommand& next) override {
    auto* other = dynamic_cast<const RetimePose*>(&next);
    if (!other || other->index_ != index_ || !other->merge_) return false;
    time_ = other->time_;  // keep our old_ so one undo restores the original time
    return true;
  }
  int focus_after_redo() const override { return index_; }
  int focus_after_undo() const override { return index_; }

 private:
  int index_;
  double time_;
  bool merge_;
  double old_ = 0;
};

std::string check_pose(const Motion& m, const Pose& pose, const char* what) {
  if (auto e = check_values(m, pose.values, what); !e.empty()) return e;
  if (!pose.handles.empty() && pose.handles.size() != m.joints.size())
    return std::string(what) + ": the pose has handles for " + std::to_string(pose.handles.size()) +
           " joints, the motion has " + std::to_string(m.joints.size());
  if (!pose.stiffness.empty() && pose.stiffness.size() != m.joints.size())
    return std::string(what) + ": the pose has stiffness for " + std::to_string(pose.stiffness.size()) +
           " joints, the motion has " + std::to_string(m.joints.size());
  for (std::size_t j = 0; j < pose.stiffness.size(); ++j)
    if (pose.stiffness[j] && !(*pose.stiffness[j] >= 0 && *pose.stiffness[j] <= 1))
      return std::string(what) + ": the stiffness of joint '" + m.joints[j] + "' is not a number 0..1";
  return check_time(pose.time, what);
}

class ReplacePoses final : public MotionCommand {
 public:
  ReplacePoses(std::vector<std::pair<int, Pose>> poses, std::string text, int merge_key)
      : poses_(std::move(poses)), text_(std::move(text)), merge_key_(merge_key) {}
  std::string check(const Motion& m) const override {
    if (poses_.empty()) return text_ + ": no pose to change";
    for (std::size_t i = 0; i < poses_.size(); ++i) {
      if (auto e = check_index(m, poses_[i].first, text_.c_str()); !e.empty()) return e;
      for (std::size_t k = 0; k < i; ++k)
        if (poses_[k].first == poses_[i].first)
          return text_ + ": pose " + std::to_string(poses_[i].first + 1) + " is given twice";
      if (auto e = check_pose(m, poses_[i].second, text_.c_str()); !e.empty()) return e;
    }
    return {};
  }
  void redo(Motion& m) override {
    for (auto& [index, pose] : poses_) std::swap(m.poses[index], pose);
  }
  void undo(Motion& m) override { redo(m); }
  std::string text() const override { return text_; }
  int merge_id() const override { return merge_key_ >= 0 ? 2 : -1; }
  bool merge_with(const MotionCommand& next) override {
    auto* other = dynamic_cast<const ReplacePoses*>(&next);
    if (!other || other->merge_key_ != merge_key_ || merge_key_ < 0 || other->poses_.size() != poses_.size())
      return false;
    for (std::size_t i = 0; i < poses_.size(); ++i)
      if (other->poses_[i].first != poses_[i].first) return false;
    // both have been applied: this one holds the poses before the drag, the motion the newest;
    // nothing to take over (undo swaps ours back in)
    return true;
  }
  int focus_after_redo() const override { return poses_.front().first; }
  int focus_after_undo() const override { return poses_.front().first; }

 private:
  std::vector<std::pair<int, Pose>> poses_;  // after redo: the poses before it (swapped)
  std::string text_;
  int merge_key_;
};

class InsertPoses final : public MotionCommand {
 public:
  InsertPoses(int after, std::vector<Pose> poses) : after_(after), poses_(std::move(poses)) {}
  std::string check(const Motion& m) const override {
    if (poses_.empty()) return "paste poses: no pose to insert";
    if (after_ < -1 || after_ >= static_cast<int>(m.poses.size()))
      return "paste poses: cannot insert after pose " + std::to_string(after_ + 1);
    for (const auto& p : poses_)
      if (auto e = check_pose(m, p, "paste poses"); !e.empty()) return e;
    return {};
  }
  void redo(Motion& m) override { m.poses.insert(m.poses.begin() + after_ + 1, poses_.begin(), poses_.end()); }
  void undo(Motion& m) override {
    m.poses.erase(m.poses.begin() + after_ + 1, m.poses.begin() + after_ + 1 + static_cast<long>(poses_.size()));
  }
  std::string text() const override {
    return poses_.size() == 1 ? "Paste pose" : "Paste " + std::to_string(poses_.size()) + " poses";
  }
  int focus_after_redo() const override { return after_ + 1; }
  int focus_after_undo() const override { return after_; }

 private:
  int after_;
  std::vector<Pose> poses_;
};

}  // namespace

std::unique_ptr<MotionCommand> store_pose(Pose pose) { return std::make_unique<InsertPose>(-1, std::move(pose), true); }
std::unique_ptr<MotionCommand> insert_pose(int after, Pose pose) {
  return std::make_unique<InsertPose>(after, std::move(pose), false);
}
std::unique_ptr<MotionCommand> update_pose(int index, PoseValues values) {
  return std::make_unique<UpdatePose>(index, std::move(values));
}
std::unique_ptr<MotionCommand> delete_pose(int index) { return std::make_unique<DeletePose>(index); }
std::unique_ptr<MotionCommand> swap_poses(int a, int b) {
  return std::make_unique<SwapPoses>(a, b, "Swap poses " + std::to_string(a + 1) + " and " + std::to_string(b + 1));
}
std::unique_ptr<MotionCommand> move_pose_up(int index) {
  return std::make_unique<SwapPoses>(index, index - 1, "Move pose " + std::to_string(index + 1) + " up");
}
std::unique_ptr<MotionCommand> move_pose_down(int index) {
  return std::make_unique<SwapPoses>(index, index + 1, "Move pose " + std::to_string(index + 1) + " down");
}
std::unique_ptr<MotionCommand> rename_pose(int index, std::string name) {
  return std::make_unique<RenamePose>(index, std::move(name));
}
std::unique_ptr<MotionCommand> retime_pose(int index, double time, bool merge) {
  return std::make_unique<RetimePose>(index, time, merge);
}
std::unique_ptr<MotionCommand> replace_poses(std::vector<std::pair<int, Pose>> poses, std::string text, int merge_key) {
  return std::make_unique<ReplacePoses>(std::move(poses), std::move(text), merge_key);
}
std::unique_ptr<MotionCommand> insert_poses(int after, std::vector<Pose> poses) {
  return std::make_unique<InsertPoses>(after, std::move(poses));
}

std::string UndoStack::push(std::unique_ptr<MotionCommand> command, Motion& motion) {
  if (!command) return "no command";
  if (auto why = command->check(motion); !why.empty()) return why;
  // fold into the previous step when both say so (a drag of the time spin box)
  if (merge_allowed_ && index_ > 0 && index_ == commands_.size() && command->merge_id() >= 0 &&
      commands_[index_ - 1]->merge_id() == command->merge_id() && !is_clean()) {
    auto& last = commands_[index_ - 1];
    MotionCommand& next = *command;
    next.redo(motion);
    if (last->merge_with(next)) return {};
    next.undo(motion);
  }
  commands_.erase(commands_.begin() + static_cast<long>(index_), commands_.end());
  if (clean_index_ > static_cast<long>(index_)) clean_index_ = -1;  // the saved state can no longer be reached
  command->redo(motion);
  commands_.push_back(std::move(command));
  index_ = commands_.size();
  merge_allowed_ = true;
  return {};
}

bool UndoStack::undo(Motion& motion) {
  if (!can_undo()) return false;
  commands_[--index_]->undo(motion);
  merge_allowed_ = false;
  return true;
}

bool UndoStack::redo(Motion& motion) {
  if (!can_redo()) return false;
  commands_[index_++]->redo(motion);
  merge_allowed_ = false;
  return true;
}

std::string UndoStack::undo_text() const { return can_undo() ? commands_[index_ - 1]->text() : std::string(); }
std::string UndoStack::redo_text() const { return can_redo() ? commands_[index_]->text() : std::string(); }

void UndoStack::clear() {
  commands_.clear();
  index_ = 0;
  clean_index_ = 0;
  merge_allowed_ = false;
}

}  // namespace kme
