#include "record/record_edit.hpp"

#include <cmath>

namespace kme::editor {

namespace {

constexpr int replaceRowsMergeId = 90;  // libkme's own commands use small ids (1, 2)

class ReplaceRows final : public kme::MotionCommand {
 public:
  ReplaceRows(int first, int count, std::vector<kme::Pose> poses, std::string text, bool mergeable)
      : first_(first), count_(count), poses_(std::move(poses)), text_(std::move(text)), mergeable_(mergeable) {}

  std::string check(const kme::Motion& m) const override {
    const int size = static_cast<int>(m.poses.size());
    if (first_ < 0 || count_ < 0 || first_ + count_ > size)
      return text_ + ": rows " + std::to_string(first_ + 1) + "-" + std::to_string(first_ + count_) +
             " are not in the motion (" + std::to_string(size) + " poses)";
    if (poses_.empty() && count_ == 0) return text_ + ": no pose to insert";
    for (const kme::Pose& p : poses_) {
      if (p.values.size() != m.joints.size())
        return text_ + ": a pose of " + std::to_string(p.values.size()) + " joints for a motion of " +
               std::to_string(m.joints.size());
      if (!std::isfinite(p.time) || p.time < 0 || p.time > kme::max_transition_time)
        return text_ + ": a transition time of " + std::to_string(p.time) + " s";
    }
    return {};
  }

  // the rows out (kept for undo), the new poses in
  void redo(kme::Motion& m) override {
    const auto at = m.poses.begin() + first_;
    removed_.assign(at, at + count_);
    m.poses.erase(at, at + count_);
    m.poses.insert(m.poses.begin() + first_, poses_.begin(), poses_.end());
  }
  void undo(kme::Motion& m) override {
    const auto at = m.poses.begin() + first_;
    m.poses.erase(at, at + static_cast<long>(poses_.size()));
    m.poses.insert(m.poses.begin() + first_, removed_.begin(), removed_.end());
  }

  std::string text() const override { return text_; }
  int merge_id() const override { return replaceRowsMergeId; }
  // the next replaces exactly what this one put in: this one keeps the rows before, takes its poses
  bool merge_with(const kme::MotionCommand& next) override {
    auto* other = dynamic_cast<const ReplaceRows*>(&next);
    if (!other || !other->mergeable_ || other->first_ != first_ || other->count_ != static_cast<int>(poses_.size()))
      return false;
    poses_ = other->poses_;
    text_ = other->text_;
    return true;
  }
  int focus_after_redo() const override { return poses_.empty() ? first_ - 1 : first_; }
  int focus_after_undo() const override { return count_ > 0 ? first_ : first_ - 1; }

 private:
  int first_, count_;
  std::vector<kme::Pose> poses_;
  std::vector<kme::Pose> removed_;
  std::string text_;
  bool mergeable_;
};

}  // namespace

std::vector<kme::Pose> recordedPoses(const kme::ReducedMotion& reduced, const std::string& prefix) {
  std::vector<kme::Pose> out = reduced.motion.poses;
  for (std::size_t i = 0; i < out.size(); ++i) {
    out[i].name = prefix + " " + std::to_string(i + 1);
    out[i].source_line = 0;
  }
  return out;
}

std::unique_ptr<kme::MotionCommand> replaceRows(int first, int count, std::vector<kme::Pose> poses, std::string text,
                                                bool mergeable) {
  return std::make_unique<ReplaceRows>(first, count, std::move(poses), std::move(text), mergeable);
}

bool holdsPoses(const kme::Motion& motion, int first, const std::vector<kme::Pose>& poses) {
  if (first < 0 || poses.empty() || first + static_cast<int>(poses.size()) > static_cast<int>(motion.poses.size()))
    return false;
  for (std::size_t i = 0; i < poses.size(); ++i)
    if (!(motion.poses[static_cast<std::size_t>(first) + i] == poses[i])) return false;
  return true;
}

}  // namespace kme::editor
