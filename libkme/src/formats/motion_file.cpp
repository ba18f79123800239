#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "formats_internal.hpp"
#include "kme/formats/format_registry.hpp"
#include "kme/formats/write_loss.hpp"
#include "kme/executor.hpp"
#include "kme/interpolation/resample.hpp"
#include "kme/numbers.hpp"

namespace kme {

namespace fs = std::filesystem;

const std::vector<MotionFormatInfo>& motion_formats() {
  static const std::vector<MotionFormatInfo> formats = [] {
    std::vector<MotionFormatInfo> out;
    for (const auto& codec : motion_format_registry().all()) {
      out.push_back(codec->info());
      out.back().format = MotionFormat(codec->info().name);  // views the codec's own name, which lives on
    }
    return out;
  }();
  return formats;
}

const MotionFormatInfo& format_info(MotionFormat format) {
  static const MotionFormatInfo none;
  const MotionFormatCodec* codec = motion_format_registry().find(format);
  return codec ? codec->info() : none;
}

std::string motion_format_names(bool writable_only) {
  std::string out;
  for (const auto& f : motion_formats())
    if (f.writes || !writable_only) out += (out.empty() ? "" : "|") + f.name;
  return out;
}

std::string motion_file_types(bool writable_only) {
  std::vector<std::string_view> ext;
  for (const auto& f : motion_formats())
    if (f.writes || !writable_only)
      for (const auto& e : f.extensions) ext.push_back(e);
  std::string out;
  for (std::size_t i = 0; i < ext.size(); ++i)
    out += (i == 0 ? "" : i + 1 == ext.size() ? " or " : ", ") + std::string(ext[i]);
  return out;
}

std::vector<std::string> motion_file_patterns(MotionFormat format) {
  std::vector<std::string> out;
  for (const auto& e : format_info(format).extensions) out.push_back("*" + e);
  return out;
}

std::string_view to_string(MotionFormat format) { return format.name(); }

std::optional<MotionFormat> format_from_path(std::string_view path) {
  if (const MotionFormatCodec* codec = motion_format_registry().for_path(path)) return MotionFormat(codec->info().name);
  return std::nullopt;
}

std::optional<MotionFormat> format_from_name(std::string_view name) {
  if (const MotionFormatCodec* codec = motion_format_registry().find(name)) return MotionFormat(codec->info().name);
  return std::nullopt;
}

namespace {

// what every reader says of a transition time no kme-server plays: the pose is kept as read (the
// file loses nothing), and writing it is refused until the time is shortened
void warn_of_long_times(MotionReadResult& read, const std::string& file) {
  if (!read.motion) return;
  const auto& poses = read.motion->poses;
  for (std::size_t p = 0; p < poses.size(); ++p) {
    if (!(poses[p].time > max_transition_time)) continue;
    const std::string what = "pose " + std::to_string(p + 1) + ": transition time " + format_double(poses[p].time) +
                             " s is longer than " + format_double(max_transition_time) +
                             " s, the longest kme-server plays; shorten it before playing or saving (kme scale, or edit the time)";
    read.diagnostics.warn(file, poses[p].source_line, what, "time too long", what);
  }
}

}  // namespace

namespace {

// the length of the UTF-8 sequence at s[i], 0 if it is not one (overlong, surrogate, > U+10FFFF)
std::size_t utf8_length(std::string_view s, std::size_t i) {
  const auto b = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char c = b(i);
  if (c < 0x80) return 1;
  const std::size_t n = c >= 0xC2 && c <= 0xDF ? 2 : c >= 0xE0 && c <= 0xEF ? 3 : c >= 0xF0 && c <= 0xF4 ? 4 : 0;
  if (n == 0 || i + n > s.size()) return 0;
  for (std::size_t k = 1; k < n; ++k)
    if ((b(i + k) & 0xC0) != 0x80) return 0;
  if (n == 3 && ((c == 0xE0 && b(i + 1) < 0xA0) || (c == 0xED && b(i + 1) > 0x9F))) return 0;
  if (n == 4 && ((c == 0xF0 && b(i + 1) < 0x90) || (c == 0xF4 && b(i + 1) > 0x8F))) return 0;
  return n;
}

// text with every byte that is not UTF-8 replaced by U+FFFD; true if any was
bool make_utf8(std::string& text) {
  std::string out;
  bool changed = false;
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t n = utf8_length(text, i);
    if (n == 0) {
      out += "\xEF\xBF\xBD";
      changed = true;
      ++i;
    } else {
      out.append(text, i, n);
      i += n;
    }
  }
  if (changed) text = std::move(out);
  return changed;
}

// the names and the comment a reader kept are UTF-8 for every writer (the native format is JSON),
// said once
void keep_text_utf8(MotionReadResult& read, const std::string& file) {
  if (!read.motion) return;
  int replaced = 0;
  for (Pose& pose : read.motion->poses) replaced += make_utf8(pose.name) ? 1 : 0;
  for (std::string& joint : read.motion->joints) replaced += make_utf8(joint) ? 1 : 0;
  replaced += make_utf8(read.motion->comment) ? 1 : 0;
  if (replaced > 0)
    read.diagnostics.warn(file, 0, std::to_string(replaced) + " names or comments were not UTF-8 text: their other bytes "
                                   "are kept as U+FFFD (save the file as UTF-8 to keep them)");
}

}  // namespace

// an original-format file plays as the original server played it: times under 0.2 s as 1 s
void detail::apply_original_timing(MotionReadResult& read, const std::string& file) {
  if (!read.motion) return;
  std::size_t count = 0;
  int first_line = 0;
  std::string lines;
  for (Pose& pose : read.motion->poses) {
    if (!(pose.time < exec::kme_text::original_short_time)) continue;
    pose.time = exec::kme_text::original_time(pose.time);
    if (count++ == 0) first_line = pose.source_line;
    if (count <= 8) lines += (count > 1 ? ", " : "") + std::to_string(pose.source_line);
    else if (count == 9) lines += ", ...";
  }
  if (count == 0) return;
  const std::string what = std::to_string(count) + (count == 1 ? " pose" : " poses") +
                           " with times under 0.2 s play as 1 s, as the original KME did (line" +
                           (count == 1 ? " " : "s ") + lines + "); --literal-times plays them as written";
  read.diagnostics.warn(file, first_line, what, "original timing", what);
}

double original_transition_time(double seconds) { return exec::kme_text::original_time(seconds); }

MotionReadResult read_motion_text(std::string_view text, MotionFormat format, const std::string& file,
                                  const RobotDescription* robot, const MotionReadOptions& options) {
  const MotionFormatCodec* codec = motion_format_registry().find(format);
  if (!codec) {
    MotionReadResult unknown;
    unknown.diagnostics.error(file, 0, "unknown motion format '" + std::string(format.name()) + "' (use " +
                                           motion_format_names() + "; kme formats lists them)");
    return unknown;
  }
  MotionReadResult read = codec->read(text, file, robot, options);
  keep_text_utf8(read, file);
  warn_of_long_times(read, file);
  return read;
}

namespace {

// the bytes of the motion file at path, read once (a pipe or a FIFO can be read only once); when
// they cannot be read, `failed` says why
struct MotionBytes {
  std::string text;
  std::optional<MotionReadResult> failed;
};

MotionBytes read_motion_bytes(const std::string& path) {
  MotionBytes bytes;
  const auto fail = [&](const std::string& message) {
    bytes.failed.emplace();
    bytes.failed->diagnostics.error(path, 0, message);
    return std::move(bytes);
  };
  std::error_code ec;
  if (fs::is_directory(path, ec)) return fail("is a directory, not a motion file");
  std::ifstream in(path, std::ios::binary);
  if (!in) return fail("cannot open for reading (does it exist? is it readable?)");
  const std::string too_large =
      "file is larger than " + std::to_string(max_motion_file_bytes >> 20) + " MiB; not a motion file";
  // the file's size, when it has one, sizes the buffer once (a pipe or /dev/zero grows in chunks)
  if (auto size = fs::file_size(path, ec); !ec && size > max_motion_file_bytes) {
    return fail(too_large);
  } else if (!ec) {
    bytes.text.reserve(static_cast<std::size_t>(size) + 1);
  }
  // read at most the size limit, plus one byte to notice an oversized file, in chunks so that a
  // small file costs a small buffer
  char chunk[1 << 16];
  while (bytes.text.size() <= max_motion_file_bytes && in.read(chunk, sizeof chunk).gcount() > 0)
    bytes.text.append(chunk, static_cast<std::size_t>(in.gcount()));
  if (bytes.text.size() > max_motion_file_bytes) return fail(too_large);
  return bytes;
}

}  // namespace

MotionReadResult read_motion_for_robot(const std::string& path, const RobotDescription* given,
                                       const RobotDescription* in_use, std::optional<MotionFormat> format,
                                       const MotionReadOptions& options) {
  const auto ok = [](const MotionReadResult& r) { return r.motion && !r.diagnostics.has_errors(); };
  // 1. the robot the user named
  if (given) return read_motion_file(path, given, format, options);
  if (!format) format = format_from_path(path);
  if (!format) return read_motion_file(path, nullptr, format, options);  // says the type is unknown
  // the file is read once; each robot below reads the same bytes
  auto bytes = read_motion_bytes(path);
  if (bytes.failed) return std::move(*bytes.failed);
  const auto read_for = [&](const RobotDescription* robot) {
    return read_motion_text(bytes.text, *format, path, robot, options);
  };
  // 2. the robot a file names (a native file, a rUNSWift .pos for the Nao V6 ...)
  std::optional<MotionReadResult> own;
  if (format_info(*format).names_robot) {
    own = read_for(nullptr);
    if (own->choice == RobotChoice::named_by_file && ok(*own)) return std::move(*own);
  }
  // 3. the robot in use, when the file fits it
  std::optional<MotionReadResult> for_in_use;
  if (in_use) {
    for_in_use = read_for(in_use);
    if (ok(*for_in_use)) {
      for_in_use->choice = RobotChoice::in_use;
      for_in_use->robot_note = "read for the robot in use, " + in_use->name;
      return std::move(*for_in_use);
    }
  }
  // 4. the file's own match among the bundled robots; when that fails too, the errors for the
  // robot in use are the ones that matter
  if (!own) own = read_for(nullptr);
  if (!ok(*own) && for_in_use && for_in_use->motion) return std::move(*for_in_use);
  return std::move(*own);
}

MotionReadResult read_motion_file(const std::string& path, const RobotDescription* robot,
                                  std::optional<MotionFormat> format, const MotionReadOptions& options) {
  if (!format) format = format_from_path(path);
  if (!format) {
    MotionReadResult result;
    result.diagnostics.error(path, 0, "unknown motion file type (use " + motion_file_types() + ", or name the format)");
    return result;
  }
  auto bytes = read_motion_bytes(path);
  if (bytes.failed) return std::move(*bytes.failed);
  return read_motion_text(bytes.text, *format, path, robot, options);
}

namespace {

// what no robot can play is refused at the point of writing (nothing is written); values this
// robot would clamp are written exactly and said, once per joint when they repeat
Diagnostics check_before_writing(const Motion& motion, const RobotDescription* robot) {
  Diagnostics d;
  const bool robots_joints = robot && motion.joints == robot->joint_names();
  for (std::size_t p = 0; p < motion.poses.size(); ++p) {
    const auto& pose = motion.poses[p];
    const std::string where = "pose " + std::to_string(p + 1);
    if (!std::isfinite(pose.time) || pose.time < 0) {
      d.error("", 0, where + ": transition time " + format_double(pose.time) + " is not a time; nothing written");
      return d;
    }
    if (pose.time > max_transition_time) {
      d.error("", 0, where + ": transition time " + format_double(pose.time) + " s is longer than " +
                         format_double(max_transition_time) + " s, the longest kme-server plays; nothing written");
      return d;
    }
    for (std::size_t j = 0; j < pose.values.size(); ++j) {
      if (!pose.values[j]) continue;
      const std::string name = j < motion.joints.size() ? motion.joints[j] : "joint " + std::to_string(j + 1);
      if (!std::isfinite(*pose.values[j])) {
        d.error("", 0, where + ": " + name + " is " + format_double(*pose.values[j]) + ", not a number; nothing written");
        return d;
      }
      if (!robots_joints || robot->joints[j].within_limits(*pose.values[j])) continue;
      const auto& joint = robot->joints[j];
      const std::string limits = "[" + format_fixed(joint.min, 4) + ", " + format_fixed(joint.max, 4) + "]";
      d.warn("", 0, where + ": " + joint.name + " = " + format_fixed(*pose.values[j], 4) + " is outside its limits " + limits +
                        "; written as it is, the robot will clamp it",
             "write limits " + joint.name, joint.name + " is outside its limits " + limits + "; written as it is, the robot will clamp it");
    }
  }
  return d;
}

WriteResult write_motion_text_unchecked(const Motion& motion, const RobotDescription* robot, MotionFormat format);

}  // namespace

WriteResult write_motion_text(const Motion& motion, const RobotDescription* robot, MotionFormat format) {
  auto checked = check_before_writing(motion, robot);
  if (checked.has_errors()) {
    WriteResult refused;
    refused.diagnostics = std::move(checked);
    return refused;
  }
  auto written = write_motion_text_unchecked(motion, robot, format);
  checked.append(written.diagnostics);
  written.diagnostics = std::move(checked);
  return written;
}

WriteResult write_motion_into_text(std::string_view existing, const std::string& file, const std::string& name,
                                   const Motion& motion, const RobotDescription* robot, MotionFormat format) {
  WriteResult written;
  written.diagnostics = check_before_writing(motion, robot);
  if (written.diagnostics.has_errors()) return written;
  const MotionFormatCodec* codec = motion_format_registry().find(format);
  if (!codec) {
    written.diagnostics.error(file, 0, "unknown motion format '" + std::string(format.name()) + "'");
    return written;
  }
  auto into = codec->write_into(existing, file, name, motion, robot);
  written.diagnostics.append(into.diagnostics);
  if (written.diagnostics.has_errors()) return written;
  written.text = std::move(into.text);
  written.losses = detail::losses_of(motion, codec->info().holds);
  written.losses.insert(written.losses.end(), into.losses.begin(), into.losses.end());
  return written;
}

namespace {
WriteResult write_motion_text_unchecked(const Motion& motion, const RobotDescription* robot, MotionFormat format) {
  if (const MotionFormatCodec* codec = motion_format_registry().find(format)) {
    WriteResult written = codec->write(motion, robot);
    if (!written.diagnostics.has_errors()) {
      auto general = detail::losses_of(motion, codec->info().holds);
      general.insert(general.end(), written.losses.begin(), written.losses.end());
      written.losses = std::move(general);
    }
    return written;
  }
  WriteResult r;
  r.diagnostics.error("", 0, "unknown motion format '" + std::string(format.name()) + "' (write " +
                                 motion_file_types(true) + "; kme formats lists them)");
  return r;
}
}  // namespace

WriteResult MotionFormatCodec::write(const Motion& /*motion*/, const RobotDescription* /*robot*/) const {
  WriteResult r;
  r.diagnostics.error("", 0, info().replaces_one
                                 ? "KME writes " + info().title + " files only back into an existing one (kme convert "
                                   "--into NAME: that motion rewritten in place); or write " + motion_file_types(true)
                                 : "KME reads " + info().title + " files but does not write them; write " +
                                       motion_file_types(true));
  return r;
}

WriteResult MotionFormatCodec::write_into(std::string_view /*existing*/, const std::string& file,
                                         const std::string& /*name*/, const Motion& /*motion*/,
                                         const RobotDescription* /*robot*/) const {
  WriteResult r;
  r.diagnostics.error(file, 0, "KME does not write one motion into an existing " + info().title +
                                   " file; write to a new file");
  return r;
}

bool detail::make_linear_for_writing(Motion& motion, const RobotDescription* robot, double period,
                                     const std::string& what, WriteResult& out) {
  if (motion.all_linear()) return true;
  if (!robot || motion.joints != robot->joint_names()) {
    out.diagnostics.error("", 0, "the motion has non-linear transitions, which " + what +
                                     " cannot hold; resampling them needs the robot's description (say --robot)");
    return false;
  }
  const Resampled r = resample_linear(motion, joint_limits(*robot), period);
  out.diagnostics.warn("", 0, resample_note(r, motion, *robot, period));
  motion = r.motion;
  return true;
}

std::optional<RobotDescription> detail::given_or_bundled(MotionReadResult& result, const std::string& file,
                                                         const RobotDescription* given, const std::string& name,
                                                         RobotChoice choice, std::string note) {
  if (given) {
    result.choice = RobotChoice::given;
    return *given;
  }
  auto found = find_robot(name);
  if (!found.robot) {
    result.diagnostics.error(file, 0, "the bundled robot " + name + " does not load; say --robot");
    return std::nullopt;
  }
  result.choice = choice;
  result.robot_note = std::move(note);
  return std::move(found.robot);
}

std::vector<std::string> detail::losses_of(const Motion& motion, const FormatHolds& holds) {
  std::vector<std::string> out;
  std::size_t named = 0, partial = 0, handled = 0, other_kind = 0, stiffened = 0;
  for (std::size_t p = 0; p < motion.poses.size(); ++p) {
    const Pose& pose = motion.poses[p];
    // (a reader of a format without names calls its poses "pose N": nothing to lose)
    named += pose.name.empty() || pose.name == "pose " + std::to_string(p + 1) ? 0 : 1;
    partial += pose.complete() ? 0 : 1;
    handled += pose.has_handles() ? 1 : 0;
    stiffened += pose.has_stiffness() ? 1 : 0;
    other_kind += std::find(holds.kinds.begin(), holds.kinds.end(), pose.interpolation) == holds.kinds.end() ? 1 : 0;
  }
  const auto poses = [](std::size_t n) { return std::to_string(n) + (n == 1 ? " pose" : " poses"); };
  if (!holds.pose_names && named > 0) out.push_back("the names of " + poses(named));
  if (!holds.comment && !motion.comment.empty()) out.push_back("the comment");
  if (!holds.goal_and_start && (!motion.goal.empty() || !motion.start.empty()))
    out.push_back("the goal and start (" + (motion.goal.empty() ? "-" : motion.goal) + ", " +
                  (motion.start.empty() ? "-" : motion.start) + ")");
  if (!holds.partial_poses && partial > 0)
    out.push_back("unset joints in " + poses(partial) + " (written as the values they hold)");
  if (!holds.handles && handled > 0) out.push_back("the Bezier handles of " + poses(handled));
  if (!holds.stiffness && stiffened > 0) out.push_back("the stiffness of " + poses(stiffened));
  // (every writer that resamples makes linear steps: make_linear_for_writing)
  if (other_kind > 0)
    out.push_back("the interpolation of " + poses(other_kind) +
                  (holds.resamples_kinds ? " (resampled into linear steps)" : " (they play as linear)"));
  return out;
}

namespace {
// what the bytes written play differently from the motion, into the loss report (when asked for and
// the robot known: playing needs its limits)
void measure_into(const Motion& motion, const WriteResult& written, MotionFormat format, const RobotDescription* robot,
                  const std::string& name, std::vector<std::string>* losses, MeasuredLoss* measured) {
  if ((!losses && !measured) || !robot) return;
  MeasuredLoss m = measure_written_loss(motion, written.text, format, *robot, name);
  if (losses)
    if (auto line = loss_summary(m, motion); !line.empty()) losses->push_back(std::move(line));
  if (measured) *measured = std::move(m);
}
}  // namespace

std::string write_motion_file(const std::string& path, const Motion& motion, const RobotDescription* robot,
                              MotionFormat format, Diagnostics* warnings, std::vector<std::string>* losses,
                              MeasuredLoss* measured) {
  // a file of several motions is written fresh: over an existing one it would lose the others
  std::error_code ec;
  if (format_info(format).holds_many && fs::exists(path, ec))
    return path + ": exists, and a " + format_info(format).title +
           " holds several motions; KME writes a fresh file with this one only, which would replace all of them. "
           "Write to a new file" +
           (format_info(format).replaces_one ? ", or name the one motion to replace or add (kme convert --into NAME)"
                                             : std::string());
  auto written = write_motion_text(motion, robot, format);
  if (warnings) warnings->append(written.diagnostics);
  if (losses) *losses = written.losses;
  if (written.diagnostics.has_errors()) {
    for (const auto& d : written.diagnostics.all())
      if (d.severity == Severity::error) return path + ": " + d.message;
  }
  measure_into(motion, written, format, robot, {}, losses, measured);
  return write_file_atomically(path, written.text);
}

std::string write_motion_into_file(const std::string& path, const std::string& name, const Motion& motion,
                                   const RobotDescription* robot, MotionFormat format, Diagnostics* warnings,
                                   std::vector<std::string>* losses, MeasuredLoss* measured) {
  // the file as it is now: the motions kept come from its bytes
  auto bytes = read_motion_bytes(path);
  if (bytes.failed) return bytes.failed->diagnostics.first_error();
  auto written = write_motion_into_text(bytes.text, path, name, motion, robot, format);
  if (warnings) warnings->append(written.diagnostics);
  if (losses) *losses = written.losses;
  if (written.diagnostics.has_errors()) return written.diagnostics.first_error();
  measure_into(motion, written, format, robot, name, losses, measured);
  return write_file_atomically(path, written.text);
}

std::string write_file_atomically(const std::string& path, const std::string& text) {
  // write beside the target, flush to disk, then rename over it: a crash never leaves half a file
  auto target = fs::path(path);
  auto tmp = target;
  tmp += ".kme-tmp-" + std::to_string(::getpid());
  {
    std::FILE* f = std::fopen(tmp.c_str(), "wb");
    if (!f) return path + ": cannot open for writing (check the folder exists and is writable)";
    bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
    ok = std::fflush(f) == 0 && ok;
    ok = ::fsync(fileno(f)) == 0 && ok;
    ok = std::fclose(f) == 0 && ok;
    if (!ok) {
      std::remove(tmp.c_str());
      return path + ": writing failed (disk full?)";
    }
  }
  std::error_code ec;
  fs::rename(tmp, target, ec);
  if (ec) {
    std::remove(tmp.c_str());
    return path + ": cannot replace the file: " + ec.message();
  }
  return {};
}

std::string too_many_values_message(std::size_t joints) {
  return "the motion holds more than " + std::to_string(max_motion_values) + " joint values (" +
         std::to_string(joints == 0 ? 0 : max_motion_values / joints) + " poses of " + std::to_string(joints) +
         " joints), the most KME reads; split it";
}

namespace detail {

bool LineCursor::next(TextLine& out) {
  if (done_ || rest_.empty()) return false;
  auto end = rest_.find('\n');
  auto line = rest_.substr(0, end);
  if (end == std::string_view::npos) {
    done_ = true;
  } else {
    rest_.remove_prefix(end + 1);
  }
  // tolerate CRLF and the NUL the original server appended after each line
  while (!line.empty() && (line.back() == '\r' || line.back() == '\0')) line.remove_suffix(1);
  while (!line.empty() && line.front() == '\0') line.remove_prefix(1);
  out = {++number_, line};
  return true;
}

LineIndex::LineIndex(std::string_view text) {
  for (std::size_t i = text.find('\n'); i != std::string_view::npos; i = text.find('\n', i + 1)) newlines_.push_back(i);
}

int LineIndex::line_at(std::ptrdiff_t offset) const {
  if (offset < 0) return 0;
  return 1 + static_cast<int>(std::lower_bound(newlines_.begin(), newlines_.end(), static_cast<std::size_t>(offset)) -
                              newlines_.begin());
}

bool is_text(std::string_view line) {
  for (unsigned char c : line)
    if ((c < 0x20 && c != '\t') || c == 0x7f) return false;
  return true;
}

std::optional<RobotDescription> bundled_robot_with_joints(const std::vector<std::string>& names) {
  std::optional<RobotDescription> superset;
  auto robots = bundled_robot_names();
  std::stable_partition(robots.begin(), robots.end(), [](const std::string& n) { return n == "nao-rc"; });
  for (const auto& name : robots) {
    auto loaded = find_robot(name);
    if (!loaded.robot) continue;
    auto joints = loaded.robot->joint_names();
    if (joints == names) return loaded.robot;
    bool all = true;
    for (const auto& n : names) all = all && loaded.robot->index_of(n) >= 0;
    if (all && !superset) superset = loaded.robot;
  }
  return superset;
}

}  // namespace detail
}  // namespace kme
