#include "cli_common.hpp"

#include <cmath>
#include <iostream>

#include "kme/numbers.hpp"

namespace kme::cli {

void fail(const std::string& message, int code) { throw Failure(message, code); }

int error_exit(const std::string& message, int code) {
  std::string line = message;
  for (auto& c : line)
    if (c == '\n' || c == '\r') c = ' ';
  std::cerr << "kme: " << line << "\n";
  return code;
}

std::string describe(const Diagnostic& d, const std::string& fallback_file) {
  const std::string& file = d.file.empty() ? fallback_file : d.file;
  std::string out;
  if (!file.empty()) {
    out = file;
    if (d.line > 0) out += ":" + std::to_string(d.line);
    out += ": ";
  }
  return out + d.message;
}

void print_warnings(const Diagnostics& diags, const std::string& fallback_file, bool include_errors) {
  for (const auto grouped = diags.grouped(); const auto& d : grouped.all())
    if (d.severity == Severity::warning || include_errors) std::cerr << "warning: " << describe(d, fallback_file) << "\n";
}

std::string error_line(const Diagnostics& diags, const std::string& fallback_file, bool aborting) {
  const Diagnostic* first = nullptr;
  for (const auto& d : diags.all())
    if (d.severity == Severity::error) {
      first = &d;
      break;
    }
  if (!first) return {};
  std::string line = describe(*first, fallback_file);
  // the readers say "; skipped" because they go on; a command that stops at the error did not skip
  constexpr std::string_view skipped = "; skipped";
  if (aborting && line.ends_with(skipped)) line.resize(line.size() - skipped.size());
  if (auto more = diags.error_count() - 1; more > 0)
    line += " (and " + std::to_string(more) + " more error" + (more > 1 ? "s" : "") + ")";
  return line;
}

nlohmann::json to_json(const Diagnostic& d) {
  nlohmann::json j = {{"line", d.line}, {"message", d.message}};
  if (!d.lines.empty()) j["lines"] = d.lines;  // a finding told once for every line it is on
  return j;
}

nlohmann::json to_json(const Diagnostics& diags, bool errors) {
  auto list = nlohmann::json::array();
  for (const auto grouped = diags.grouped(); const auto& d : grouped.all())
    if ((d.severity == Severity::error) == errors) list.push_back(to_json(d));
  return list;
}

std::string human_number(double v) {
  if (!std::isfinite(v)) return format_double(v);
  std::string s = format_fixed(v, 6);
  if (s.find('.') != std::string::npos) {
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
  }
  return s;
}

std::optional<RobotDescription> robot_option(const std::string& name_or_path) {
  if (name_or_path.empty()) return std::nullopt;
  auto loaded = find_robot(name_or_path);
  if (!loaded.robot || loaded.diagnostics.has_errors()) {
    auto line = error_line(loaded.diagnostics, "", false);
    fail(line.empty() ? "cannot load robot '" + name_or_path + "'" : line);
  }
  print_warnings(loaded.diagnostics);
  return std::move(loaded.robot);
}

std::optional<MotionFormat> format_option(const std::string& name, const char* option) {
  if (name.empty()) return std::nullopt;
  auto f = format_from_name(name);
  if (!f) fail(std::string(option) + ": unknown format '" + name + "' (use " + motion_format_names() + ")", exit_usage);
  return f;
}

MotionFormat format_of(const std::string& path, std::optional<MotionFormat> forced, const char* option) {
  if (forced) return *forced;
  if (auto f = format_from_path(path)) return *f;
  fail(path + ": unknown motion file type (use " + motion_file_types() + ", or say " + option + " " + motion_format_names() + ")");
}

void print_losses(const std::string& out, MotionFormat format, const std::vector<std::string>& losses) {
  for (const auto& lost : losses)
    std::cerr << "kme: " << out << " (" << format_info(format).title << ") does not hold " << lost << "\n";
}

CLI::Validator format_validator() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        return format_from_name(s) ? std::string() : "unknown format '" + s + "' (use " + motion_format_names() + ")";
      },
      motion_format_names());
}

namespace {
// an old spelling still taken: listed apart in --help, and said when used
void old_spelling(CLI::Option* option, std::string now) {
  option->group("Old spellings (still taken; they will go)");
  option->description("now " + now);
  option->option_text(" ");
  option->each([now = std::move(now), name = option->get_name()](const std::string&) {
    std::cerr << "kme: " << name << " is " << now << " now; the old spelling will go\n";
  });
}
}  // namespace

CLI::Option* add_format_option(CLI::App* sub, std::string* format, bool with_from) {
  auto* option = sub->add_option("--format", *format,
                                 "input format " + motion_format_names() +
                                     " (default: by the file's extension; 'kme formats' lists them)")
                     ->check(format_validator())
                     ->option_text("FORMAT");
  // --from named the input format before --format did (where it does not name a pose)
  if (with_from) old_spelling(sub->add_option("--from", *format)->check(format_validator()), "--format");
  return option;
}

CLI::Option* add_out_format_option(CLI::App* sub, std::string* format) {
  auto* option = sub->add_option("--out-format", *format,
                                 "output format " + motion_format_names(true) + " (default: by OUT's extension)")
                     ->check(format_validator())
                     ->option_text("FORMAT");
  old_spelling(sub->add_option("--to", *format)->check(format_validator()), "--out-format");
  return option;
}

CLI::Option* add_time_scale_option(CLI::App* sub, double* scale, TimeScaleOld old, const std::string& what) {
  auto* option = sub->add_option("--time-scale", *scale,
                                 what + "every transition time multiplied by F, the editor's time scale (2: twice as "
                                        "slow, 0.5: twice as fast; default 1)")
                     ->check(positive_factor_validator())
                     ->option_text("F>0");
  if (old == TimeScaleOld::speed) {
    // --speed F played F times as fast: the time scale 1/F
    auto* speed = sub->add_option_function<double>("--speed", [scale](double f) { *scale = 1.0 / f; })
                      ->check(positive_factor_validator());
    old_spelling(speed, "--time-scale 1/F");
  } else if (old == TimeScaleOld::scale) {
    old_spelling(sub->add_option("--scale", *scale)->check(positive_factor_validator()), "--time-scale");
  }
  return option;
}

CLI::Validator positive_factor_validator() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        auto v = parse_double(s);
        if (!v || !std::isfinite(*v) || *v <= 0) return "must be a finite number > 0, not '" + excerpt(s) + "'";
        return {};
      },
      "FACTOR>0");
}

MotionReadOptions& read_options() {
  static MotionReadOptions options;
  return options;
}

LoadedMotion load_motion(const std::string& path, const std::optional<RobotDescription>& robot,
                         std::optional<MotionFormat> forced_format) {
  LoadedMotion out;
  out.format = format_of(path, forced_format, "--format");
  out.read = read_motion_for_robot(path, robot ? &*robot : nullptr, nullptr, out.format, read_options());
  if (robot) {
    out.robot_note = "given with --robot";
  } else if (!out.read.robot_note.empty()) {
    out.robot_note = out.read.robot_note;
  } else if (out.read.robot) {
    out.robot_note = "named by the file";
  } else if (out.read.motion && !out.read.motion->robot.empty()) {
    out.robot_note = "named by the file, but not a bundled robot; say --robot";
  } else if (out.read.motion) {
    out.robot_note = "no bundled robot matches; say --robot";
  }
  return out;
}

std::string pad(std::string s, std::size_t width) {
  if (s.size() < width) s.append(width - s.size(), ' ');
  return s;
}

std::string pad_left(std::string s, std::size_t width) {
  if (s.size() < width) s.insert(0, width - s.size(), ' ');
  return s;
}

}  // namespace kme::cli
