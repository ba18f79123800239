// Shared pieces of the format readers and writers (not installed).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "kme/formats/motion_file.hpp"

namespace kme::detail {

// split text into lines (\n, tolerating \r\n and trailing \0), numbered from 1
struct TextLine {
  int number;
  std::string_view text;
};
std::vector<TextLine> split_lines(std::string_view text);
// true if the bytes look like text (no NUL or other control bytes except tab)
bool is_text(std::string_view line);

MotionReadResult read_legacy_kme(std::string_view text, const std::string& file, const RobotDescription* robot);
WriteResult write_legacy_kme(const Motion& motion, const RobotDescription& robot);
MotionReadResult read_native(std::string_view text, const std::string& file, const RobotDescription* robot);
WriteResult write_native(const Motion& motion);
MotionReadResult read_csv(std::string_view text, const std::string& file, const RobotDescription* robot);
WriteResult write_csv(const Motion& motion);

// the bundled robot whose joints are exactly these names, else one that has them all
std::optional<RobotDescription> bundled_robot_with_joints(const std::vector<std::string>& names);

}  // namespace kme::detail
