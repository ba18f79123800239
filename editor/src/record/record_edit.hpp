// The edits a recording makes, without widgets: the reduced recording as poses of the document's
// motion, and one libkme MotionCommand that replaces a run of rows by other poses (the insert of a
// recording replaces none; a new tolerance replaces the recorded ones), one undo step either way.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "kme/interpolation/reduce.hpp"
#include "kme/motion.hpp"
#include "kme/motion_edit.hpp"

namespace kme::editor {

// the keyframes of a reduced recording as the poses to insert, named "<prefix> 1", "<prefix> 2", …
std::vector<kme::Pose> recordedPoses(const kme::ReducedMotion& reduced, const std::string& prefix);

// replace `count` poses from row `first` (count 0: insert before `first`) by `poses`. With
// `mergeable`, a later replace of exactly the rows this one leaves folds into it (a spin box dragged)
std::unique_ptr<kme::MotionCommand> replaceRows(int first, int count, std::vector<kme::Pose> poses, std::string text,
                                                bool mergeable = false);

// whether the motion still holds `poses` at row `first`, as inserted (no edit or undo since)
bool holdsPoses(const kme::Motion& motion, int first, const std::vector<kme::Pose>& poses);

}  // namespace kme::editor
