// Shared pieces of the format readers and writers (not installed).
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "kme/formats/format_registry.hpp"
#include "kme/formats/motion_file.hpp"

namespace kme::detail {

// text's lines one by one (\n, tolerating \r\n and trailing \0), numbered from 1; nothing is
// collected, so a file of a million empty lines costs no memory
struct TextLine {
  int number = 0;
  std::string_view text;
};
class LineCursor {
 public:
  explicit LineCursor(std::string_view text) : rest_(text) {}
  bool next(TextLine& line);

 private:
  std::string_view rest_;
  int number_ = 0;
  bool done_ = false;
};
// true if the bytes look like text (no NUL or other control bytes except tab)
bool is_text(std::string_view line);

// the line (from 1) of a byte offset in a text, for readers whose parser reports offsets (pugixml's
// offset_debug, a parse error's offset); 0 for a negative offset
class LineIndex {
 public:
  explicit LineIndex(std::string_view text);
  int line_at(std::ptrdiff_t offset) const;

 private:
  std::vector<std::size_t> newlines_;
};

// each format's registration (registry.cpp calls them, in the order kme formats lists them)
void register_native(MotionFormatRegistry& registry);
void register_legacy_kme(MotionFormatRegistry& registry);
void register_csv(MotionFormatRegistry& registry);
void register_runswift_pos(MotionFormatRegistry& registry);
void register_webots_motion(MotionFormatRegistry& registry);
void register_choregraphe(MotionFormatRegistry& registry);  // may register several (Python export, timeline)
void register_bhuman_mof(MotionFormatRegistry& registry);
void register_robotis_action(MotionFormatRegistry& registry);
void register_play_motion2(MotionFormatRegistry& registry);
void register_pypot_move(MotionFormatRegistry& registry);
void register_fcp_slots(MotionFormatRegistry& registry);

// a writer's motion as linear poses, for a format that holds only those (`what`: "a Webots
// motion"): unchanged when it is linear already, else resampled into steps of `period` s with the
// largest deviation said in `out`; that needs the motion's robot, and without it the error goes
// into `out` and the result is false
bool make_linear_for_writing(Motion& motion, const RobotDescription* robot, double period, const std::string& what,
                             WriteResult& out);

// what of a motion a format that holds `holds` loses (the general part of every loss report)
std::vector<std::string> losses_of(const Motion& motion, const FormatHolds& holds);
// an original-format file's times under 0.2 s become 1 s, said once (MotionReadOptions::literal_times)
void apply_original_timing(MotionReadResult& read, const std::string& file);

// a codec made of a fixed information block and two functions (most formats are)
class SimpleCodec : public MotionFormatCodec {
 public:
  using Reader = MotionReadResult (*)(std::string_view, const std::string&, const RobotDescription*,
                                      const MotionReadOptions&);
  using Writer = WriteResult (*)(const Motion&, const RobotDescription*);
  using Inserter = WriteResult (*)(std::string_view, const std::string&, const std::string&, const Motion&,
                                   const RobotDescription*);
  SimpleCodec(MotionFormatInfo info, Reader reader, Writer writer = nullptr, Inserter inserter = nullptr)
      : info_(std::move(info)), reader_(reader), writer_(writer), inserter_(inserter) {
    info_.format = MotionFormat(info_.name);
    info_.writes = writer_ != nullptr;
    info_.replaces_one = inserter_ != nullptr;
  }
  const MotionFormatInfo& info() const override { return info_; }
  MotionReadResult read(std::string_view bytes, const std::string& file, const RobotDescription* robot,
                        const MotionReadOptions& options) const override {
    return reader_(bytes, file, robot, options);
  }
  WriteResult write(const Motion& motion, const RobotDescription* robot) const override {
    return writer_ ? writer_(motion, robot) : MotionFormatCodec::write(motion, robot);
  }
  WriteResult write_into(std::string_view existing, const std::string& file, const std::string& name,
                         const Motion& motion, const RobotDescription* robot) const override {
    return inserter_ ? inserter_(existing, file, name, motion, robot)
                     : MotionFormatCodec::write_into(existing, file, name, motion, robot);
  }

 private:
  MotionFormatInfo info_;
  Reader reader_;
  Writer writer_;
  Inserter inserter_;
};

MotionReadResult read_legacy_kme(std::string_view text, const std::string& file, const RobotDescription* robot);
WriteResult write_legacy_kme(const Motion& motion, const RobotDescription& robot);
MotionReadResult read_native(std::string_view text, const std::string& file, const RobotDescription* robot);
WriteResult write_native(const Motion& motion);
MotionReadResult read_csv(std::string_view text, const std::string& file, const RobotDescription* robot);
WriteResult write_csv(const Motion& motion);
MotionReadResult read_runswift_pos(std::string_view text, const std::string& file, const RobotDescription* robot);

// the motion of a file that holds several (`names`, in file order) that `wanted` names: by name,
// or by its number from 1; "" is the only one. nullopt, with the error said (which it holds, or
// that it holds several and how to choose), when there is no such one
std::optional<std::size_t> choose_motion(const std::vector<std::string>& names, const std::string& wanted,
                                         const std::string& file, Diagnostics& diags);

// the robot a reader reads for: the one given (RobotChoice::given), else the bundled robot `name`
// the format is for, with `choice` and `note` saying so; nullopt when that does not load (said,
// with "say --robot")
std::optional<RobotDescription> given_or_bundled(MotionReadResult& result, const std::string& file,
                                                 const RobotDescription* given, const std::string& name,
                                                 RobotChoice choice, std::string note);

// the robot a B-Human file is read for: the one given, else nao-academics (the Nao's 26 joints,
// both HipYawPitch, wrists and hands, as B-Human drives them); nullopt when that does not load (said)
std::optional<RobotDescription> bhuman_robot_for(MotionReadResult& result, const std::string& file,
                                                 const RobotDescription* given);
void register_bhuman_keyframes(MotionFormatRegistry& registry);

// the bundled robot whose joints are exactly these names, else one that has them all
std::optional<RobotDescription> bundled_robot_with_joints(const std::vector<std::string>& names);

}  // namespace kme::detail
