// Reading and writing motion files in every format KME knows.
//
// The formats are in the registry (kme/formats/format_registry.hpp), one reader/writer per file
// under libkme/src/formats/; `kme formats` and docs/formats.md list them. motion_formats() is
// what every command line option, message and file dialog asks: names, extensions, titles, what
// KME writes and what each cannot hold.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "kme/diagnostics.hpp"
#include "kme/motion.hpp"
#include "kme/robot.hpp"

namespace kme {

// a motion format, known by its registered name ("kme", "kmotion", "webots" ...); the registry
// has its reader and writer
class MotionFormat {
 public:
  constexpr MotionFormat() = default;
  constexpr explicit MotionFormat(std::string_view name) : name_(name) {}
  constexpr std::string_view name() const { return name_; }
  friend constexpr bool operator==(MotionFormat a, MotionFormat b) { return a.name_ == b.name_; }
  // the two formats KME itself relies on: its own files (autosave, clipboard, bundled motions)
  // and the original KME's (the original protocol, the original editor's files)
  static const MotionFormat native;
  static const MotionFormat legacy_kme;

 private:
  std::string_view name_;
};
inline constexpr MotionFormat MotionFormat::native{"kmotion"};
inline constexpr MotionFormat MotionFormat::legacy_kme{"kme"};

// what a format can hold of a KME motion; the writer's loss report compares a motion with it
struct FormatHolds {
  bool pose_names = false;
  bool comment = false;
  bool goal_and_start = false;  // Motion::goal, Motion::start
  bool partial_poses = false;   // a joint left unset in a pose (else written as the value held)
  bool handles = false;         // Bezier handles
  bool stiffness = false;       // a pose's stiffness (Pose::stiffness)
  std::vector<Interpolation> kinds{Interpolation::linear};  // the kinds it holds
  bool resamples_kinds = false;  // the writer resamples other kinds into these (else they play as linear)
};

struct MotionFormatInfo {
  MotionFormat format;
  std::string name;                     // as --format takes it, and to_string says it: "kme"
  std::vector<std::string> aliases;     // other names it is taken by
  std::vector<std::string> extensions;  // ".kme"; the first is the one KME writes
  std::string title;                    // for people and file dialogs: "Original KME"
  bool writes = false;                  // KME writes it too
  bool names_robot = false;             // its files say which robot they are for
  bool holds_many = false;              // a file may hold several named motions (--motion picks one)
  bool replaces_one = false;            // KME writes one motion into an existing file, keeping the others
  std::string robots;                   // the robots it is for (kme formats)
  std::string loses;                    // what it cannot hold of a KME motion, "" nothing (kme formats, docs/formats.md)
  FormatHolds holds;
};
// every format, in the order the registry has them
const std::vector<MotionFormatInfo>& motion_formats();
// the format's information; a format the registry lacks gets an empty one
const MotionFormatInfo& format_info(MotionFormat format);
// "kme|kmotion|csv|pos" (writable_only: those KME writes), for option help
std::string motion_format_names(bool writable_only = false);
// ".kme, .kmotion, .csv or .pos", for messages and help
std::string motion_file_types(bool writable_only = false);
// "*.kme *.kmotion ..." (file dialogs)
std::vector<std::string> motion_file_patterns(MotionFormat format);

std::string_view to_string(MotionFormat format);
// by file extension (.kme, .kmotion, .csv, .pos ...)
std::optional<MotionFormat> format_from_path(std::string_view path);
// by name or alias as --format takes it: kme, kmotion (or native), csv, pos (or runswift) ...
std::optional<MotionFormat> format_from_name(std::string_view name);

// how the robot a motion was read for was chosen (read_motion_for_robot says the order)
enum class RobotChoice { none, given, named_by_file, in_use, joint_names, value_count };

struct MotionReadResult {
  std::optional<Motion> motion;            // set unless the file could not be read at all
  std::optional<RobotDescription> robot;   // the robot the values were read for, when known
  Diagnostics diagnostics;                 // errors: parts not read; warnings: oddities
  std::string robot_note;                  // how the robot was chosen, e.g. "22 values per pose"
  RobotChoice choice = RobotChoice::none;
  // a file holding several motions (MotionFormatInfo::holds_many): the names of all of them, in
  // file order; `motion` is the one MotionReadOptions::motion named (or the only one)
  std::vector<std::string> motions_in_file;
};

struct MotionReadOptions {
  // original-format (.kme) files: keep transition times as written. By default they play as the
  // original KME server played them: a time under 0.2 s (the original editor's 0) as 1 s, said
  // once per file as a warning (group "original timing"); original_transition_time below
  bool literal_times = false;
  // a file holding several motions: the one to read, by name (or its number from 1); "" reads the
  // only one, and is an error naming them all when there are more
  std::string motion;
  // sampled formats (a pypot move): the samples become linear keyframes whose replay stays within
  // this of every sample, rad (kme/interpolation/reduce.hpp)
  double tolerance = 0.01;
};
// the original rule for one time: under 0.2 s, 1 s (kme-server's original dialect applies it too)
double original_transition_time(double seconds);

// robot: the robot to read values for; nullptr lets the reader choose (the native format names
// its robot, an original .kme file is matched to a bundled robot by its value count)
MotionReadResult read_motion_text(std::string_view text, MotionFormat format, const std::string& file,
                                  const RobotDescription* robot, const MotionReadOptions& options = {});
MotionReadResult read_motion_file(const std::string& path, const RobotDescription* robot,
                                  std::optional<MotionFormat> format = std::nullopt,
                                  const MotionReadOptions& options = {});

// The one rule for the robot a motion file is read for, used by kme, kme-editor and every client
// of kme-server:
//  1. `given`, when the user named a robot (--robot, a description chosen by hand): read for it;
//  2. else the robot a .kmotion file names, when it is a bundled one;
//  3. else `in_use`, the robot the motion is meant for (the editor's, or the one a server drives,
//     known by the joint names of its hello: robot_for_joints), when the file reads for it without
//     errors: a .kme file by its count of values, a .kmotion or .csv by its joint names;
//  4. else the bundled robot with the file's joint names (.kmotion, .csv) or count of values (.kme).
// The file is read once and each robot tried reads the same bytes (a pipe or a FIFO works too).
// A program that then sends the motion to a robot compares joint names, never robot names.
MotionReadResult read_motion_for_robot(const std::string& path, const RobotDescription* given,
                                       const RobotDescription* in_use,
                                       std::optional<MotionFormat> format = std::nullopt,
                                       const MotionReadOptions& options = {});

struct WriteResult {
  std::string text;
  Diagnostics diagnostics;  // warnings (e.g. partial poses filled in for .kme); an error means no text
  // the loss report: what of this motion the file does not hold, one line each ("the names of 6
  // poses"); empty when it holds everything
  std::vector<std::string> losses;
};
// robot may be nullptr for the native format. What no robot plays is an error and nothing is
// written: a transition time over max_transition_time or not a time, a value that is not a
// number. A value outside its joint's limits (robot given, with the motion's joints) is written
// exactly, with a warning (group "write limits JOINT"); clamp_to_limits clamps when asked.
WriteResult write_motion_text(const Motion& motion, const RobotDescription* robot, MotionFormat format);
// `existing`, a file of a format that holds several (MotionFormatInfo::replaces_one), with the
// motion `name` replaced by this one (or added, where the format can), every other byte kept;
// checked and its losses reported as write_motion_text's
WriteResult write_motion_into_text(std::string_view existing, const std::string& file, const std::string& name,
                                   const Motion& motion, const RobotDescription* robot, MotionFormat format);
struct MeasuredLoss;  // kme/formats/write_loss.hpp

// writes atomically (temporary file, then rename); returns "" or the error; losses, when given,
// gets the loss report (WriteResult::losses) and, with a robot, what the written file plays
// differently, measured (kme/formats/write_loss.hpp: its loss_summary line, and all of it in
// `measured` when given)
std::string write_motion_file(const std::string& path, const Motion& motion, const RobotDescription* robot,
                              MotionFormat format, Diagnostics* warnings = nullptr,
                              std::vector<std::string>* losses = nullptr, MeasuredLoss* measured = nullptr);

// the motion `name` of the existing file at path (a format that holds several, MotionFormatInfo::
// replaces_one) replaced by this one, or added, every other byte of the file kept; "" or the error
std::string write_motion_into_file(const std::string& path, const std::string& name, const Motion& motion,
                                   const RobotDescription* robot, MotionFormat format, Diagnostics* warnings = nullptr,
                                   std::vector<std::string>* losses = nullptr, MeasuredLoss* measured = nullptr);

// writes text to path beside it, flushed to disk, then renamed over it: a crash never leaves half
// a file, and a failure leaves the old one; "" or the error ("<path>: ...")
std::string write_file_atomically(const std::string& path, const std::string& text);

// limits on untrusted input
inline constexpr std::size_t max_motion_file_bytes = 64u << 20;
inline constexpr std::size_t max_motion_line_bytes = 64u << 10;
// joint values in one motion (poses x joints): 16 Mi values take 256 MiB in memory; at 100 poses a
// second that is 2 hours of a 22-joint robot. A file of empty CSV cells cannot make 1 GiB of them.
inline constexpr std::size_t max_motion_values = 16u << 20;
inline bool too_many_values(std::size_t poses, std::size_t joints) {
  return joints > 0 && poses > max_motion_values / joints;
}
std::string too_many_values_message(std::size_t joints);  // "more than ... joint values (... poses of N joints)"

}  // namespace kme
