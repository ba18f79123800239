// Shared pieces of the kme command line tool: exit codes, messages, loading robots and motions.
#pragma once

#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "kme/diagnostics.hpp"
#include "kme/formats/motion_file.hpp"
#include "kme/robot.hpp"

namespace kme::cli {

// exit codes of every subcommand (also in `kme --help`)
enum Exit : int {
  exit_ok = 0,        // done
  exit_failure = 1,   // an input could not be read, an output not written
  exit_usage = 2,     // the command line is wrong
  exit_findings = 3,  // `kme check` found something to look at
};

// ends a command: main prints "kme: <message>" as one line on stderr and exits with `code`
struct Failure : std::runtime_error {
  int code;
  explicit Failure(const std::string& message, int code = exit_failure) : std::runtime_error(message), code(code) {}
};
[[noreturn]] void fail(const std::string& message, int code = exit_failure);
// prints "kme: <message>" as one line on stderr and returns `code` (for commands that print output first)
int error_exit(const std::string& message, int code = exit_failure);

// "file:line: message", "file: message" or "message" (fallback_file when the diagnostic names none)
std::string describe(const Diagnostic& d, const std::string& fallback_file = "");
// "warning: file:line: message" on stderr, for every diagnostic given (errors too, e.g. --keep-going);
// findings of one kind in many poses are told once ("48 poses (lines 7-54): ...")
void print_warnings(const Diagnostics& diags, const std::string& fallback_file = "", bool include_errors = false);
// the first error as one line, "(and N more errors)" appended when there are more; "" if none
std::string error_line(const Diagnostics& diags, const std::string& fallback_file = "", bool aborting = true);
// {"line": N, "message": "..."}, and "lines": [...] for a finding told once for many lines
nlohmann::json to_json(const Diagnostic& d);
nlohmann::json to_json(const Diagnostics& diags, bool errors);  // the errors, or the warnings

// a number for people: up to 6 decimals, no trailing zeros ("4.7", "0.1", "12")
std::string human_number(double v);
// table cells: pad on the right / on the left to `width`
std::string pad(std::string s, std::size_t width);
std::string pad_left(std::string s, std::size_t width);

// --robot: a bundled name or a description file; nullopt when `name_or_path` is empty.
// Fails with the description's first error; prints its warnings.
std::optional<RobotDescription> robot_option(const std::string& name_or_path);

// motion formats by name for --to / --from (kme, kmotion, csv)
std::optional<MotionFormat> format_option(const std::string& name, const char* option);
// the format of `path`: `forced` if set, else by extension; fails naming the file and `option`
MotionFormat format_of(const std::string& path, std::optional<MotionFormat> forced, const char* option);
CLI::Validator format_validator();
// a writer's loss report on stderr: "kme: OUT (Webots motion) does not hold the comment", a line each
void print_losses(const std::string& out, MotionFormat format, const std::vector<std::string>& losses);
// the output format, --out-format FORMAT (--to, its old spelling, still taken with a note)
CLI::Option* add_out_format_option(CLI::App* sub, std::string* format);
// the paper's time-scale factor, --time-scale F in every command (every transition time times F);
// the old spellings still taken with a note: --speed F (= --time-scale 1/F) or --scale F
enum class TimeScaleOld { none, speed, scale };
CLI::Option* add_time_scale_option(CLI::App* sub, double* scale, TimeScaleOld old, const std::string& what = "");
// the input format option of every command that reads a motion file, one spelling everywhere:
// --format NAME (overrides the extension). with_from: --from is taken too, the name it had in
// check, info, convert, fix and robust (not where --from means a pose)
CLI::Option* add_format_option(CLI::App* sub, std::string* format, bool with_from = true);
CLI::Validator positive_factor_validator();

struct LoadedMotion {
  MotionReadResult read;  // motion, robot, diagnostics
  MotionFormat format = MotionFormat::legacy_kme;
  std::string robot_note;  // how the robot was chosen
  const RobotDescription* robot() const { return read.robot ? &*read.robot : nullptr; }
};
// how every command reads motion files (kme --literal-times: original-format times as written)
MotionReadOptions& read_options();
// read a motion for `robot` (nullopt: the reader chooses); an unknown type fails
LoadedMotion load_motion(const std::string& path, const std::optional<RobotDescription>& robot,
                         std::optional<MotionFormat> forced_format);

// a subcommand and what it runs once the command line parsed
struct Command {
  CLI::App* app;
  std::function<int()> run;
};
void add_file_commands(CLI::App& app, std::vector<Command>& commands);   // info, check, convert, mirror, scale
void add_robot_commands(CLI::App& app, std::vector<Command>& commands);  // robots, robot
void add_retarget_command(CLI::App& app, std::vector<Command>& commands);  // retarget (commands_retarget.cpp)
void add_check_command(CLI::App& app, std::vector<Command>& commands);   // check (commands_check.cpp)
void add_fix_command(CLI::App& app, std::vector<Command>& commands);     // fix (commands_fix.cpp, with the analysis)

}  // namespace kme::cli
