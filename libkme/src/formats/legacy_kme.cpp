// The original KME motion format: one pose per line, play%v1%...%vN%t.
//
// The text is cut into poses by the executor's kme_text functions, so that this reader and the
// embeddable executor take every file alike (docs/formats.md, "Reading .kme"): a byte order mark,
// CRLF, trailing NUL, blank lines and comments, poses glued on one line, any word (or none) before
// the first %, a trailing %, [+-] signs, exponents, bare integers, and poses without a time (1 s
// assumed, as a warning). A pose that cannot be read is reported with its line and skipped; the
// rest is read. Poses become numbers and numbers poses as they come: nothing is collected.
#include <algorithm>
#include <cmath>

#include "formats_internal.hpp"
#include "kme/executor.hpp"
#include "kme/interpolation/resample.hpp"
#include "kme/numbers.hpp"

namespace kme::detail {

namespace {

namespace text = kme::exec::kme_text;

// the reader's state: records become numbers, numbers become poses as they come
class LegacyReader {
 public:
  LegacyReader(MotionReadResult& result, const std::string& file, const RobotDescription* robot)
      : result_(result), diags_(result.diagnostics), file_(file), given_(robot) {}

  // false when nothing after this record can be read
  bool record(const text::Record& r);
  void finish();
  bool robot_failed() const { return robot_known_ && !chosen_; }

 private:
  bool numbers_of(int line, const text::Record& r);  // into numbers_; false (reported) if one is bad
  bool choose_robot(int line);                         // by the first good record when none was given
  bool add_pose(int line);
  void error(int line, std::string message) {
    if (++errors_ <= max_reported_errors) diags_.error(file_, line, std::move(message));
  }

  static constexpr int max_reported_errors = 100;
  MotionReadResult& result_;
  Diagnostics& diags_;
  const std::string& file_;
  const RobotDescription* given_;
  std::optional<RobotDescription> chosen_;
  bool robot_known_ = false;
  Motion motion_;
  std::vector<double> numbers_;  // of the record being read, reused
  std::size_t records_ = 0, good_records_ = 0, wrong_count_ = 0;
  int errors_ = 0;
};

bool LegacyReader::numbers_of(int line, const text::Record& r) {
  switch (r.prefix) {
    case text::Prefix::play:
      break;
    case text::Prefix::other_word:
      diags_.warn(file_, line,
                  (r.word.empty() ? std::string("no prefix before the first %") : "unknown prefix '" + excerpt(r.word) + "'") +
                      " (expected play%); read as play%",
                  "prefix", "not the play% prefix; read as play%");
      break;
    case text::Prefix::none:
      diags_.warn(file_, line, "no play% prefix; read as a pose", "prefix", "not the play% prefix; read as play%");
      break;
    case text::Prefix::not_a_pose:
      error(line, "'" + excerpt(r.text) + "' is not a pose (expected play%v1%...%vN%time); skipped");
      return false;
  }
  numbers_.clear();
  std::string_view fields = r.fields;
  const std::size_t count = text::field_count(fields);
  for (std::size_t field = 1; field <= count; ++field) {
    const std::string_view piece = text::next_field(&fields);
    const std::string n = std::to_string(field);
    double value = 0;
    switch (kme::exec::detail::parse_number(piece, &value)) {
      case kme::exec::detail::NumberStatus::ok:
        numbers_.push_back(value);
        continue;
      case kme::exec::detail::NumberStatus::not_a_number:
        if (piece.empty()) error(line, "field " + n + " is empty (two % in a row); skipped");
        else error(line, "field " + n + " ('" + excerpt(piece) + "') is not a number; skipped");
        return false;
      case kme::exec::detail::NumberStatus::not_finite:
        error(line, "field " + n + " is " + excerpt(piece) + ", not a finite number; skipped");
        return false;
      case kme::exec::detail::NumberStatus::out_of_range:
        error(line, "field " + n + " ('" + excerpt(piece) + "') is too large, not a finite number; skipped");
        return false;
    }
  }
  return true;
}
bool LegacyReader::choose_robot(int line) {
  robot_known_ = true;
  if (given_) {
    chosen_ = *given_;
    result_.choice = RobotChoice::given;
  } else {
    // values + time first, then values alone; the paper's robot (nao-rc) wins ties
    const std::size_t n = numbers_.size();
    auto names = bundled_robot_names();
    std::stable_partition(names.begin(), names.end(), [](const std::string& name) { return name == "nao-rc"; });
    std::vector<RobotDescription> candidates;
    for (const auto& name : names)
      if (auto loaded = find_robot(name); loaded.robot) candidates.push_back(std::move(*loaded.robot));
    for (std::size_t with_time : {1u, 0u}) {
      for (const auto& candidate : candidates)
        if (!chosen_ && candidate.size() + with_time == n) chosen_ = candidate;
    }
    if (!chosen_) {
      diags_.error(file_, line, std::to_string(n) + " numbers per pose match no bundled robot; say which robot with --robot");
      return false;
    }
    result_.robot_note = "robot " + chosen_->name + " chosen for " + std::to_string(n) + " numbers per pose";
    result_.choice = RobotChoice::value_count;
  }
  motion_.robot = chosen_->name;
  motion_.joints = chosen_->joint_names();
  return true;
}

bool LegacyReader::add_pose(int line) {
  const std::size_t joints = motion_.joints.size();
  if (too_many_values(motion_.poses.size() + 1, joints)) {
    diags_.error(file_, line, too_many_values_message(joints) + "; the rest of the file was not read");
    return false;
  }
  Pose pose;
  pose.source_line = line;
  pose.name = "pose " + std::to_string(motion_.poses.size() + 1);
  const auto timing = text::timing(numbers_.size(), joints);
  if (timing == text::Timing::with_time) {
    pose.time = numbers_.back();
  } else if (timing == text::Timing::without_time) {
    pose.time = text::default_time;
    const std::string what = "no transition time after the " + std::to_string(joints) + " values; 1 s assumed";
    diags_.warn(file_, line, what, "no time", what);
  } else {
    ++wrong_count_;
    error(line, "has " + std::to_string(numbers_.size()) + " numbers, expected " + std::to_string(joints) +
                    " joint values and a time for robot " + motion_.robot + "; skipped");
    return true;
  }
  if (pose.time < 0) {
    error(line, "transition time " + format_double(pose.time) + " is negative; skipped");
    return true;
  }
  pose.values.assign(numbers_.begin(), numbers_.begin() + static_cast<std::ptrdiff_t>(joints));
  motion_.poses.push_back(std::move(pose));
  return true;
}

bool LegacyReader::record(const text::Record& r) {
  ++records_;
  const int line = static_cast<int>(r.line);
  if (r.text.size() > text::max_pose_bytes) {
    error(line, "a pose of " + std::to_string(r.text.size()) + " bytes (limit " + std::to_string(text::max_pose_bytes) +
                    "); skipped");
    return true;
  }
  if (!is_text(r.text)) {
    // binary data: nothing after it can be trusted
    diags_.error(file_, line, "binary data, not a .kme text file; the rest of the file was not read");
    return false;
  }
  if (!numbers_of(line, r)) return true;
  ++good_records_;
  if (!robot_known_ && !choose_robot(line)) return false;
  return add_pose(line);
}

void LegacyReader::finish() {
  if (errors_ > max_reported_errors)
    diags_.error(file_, 0, std::to_string(errors_ - max_reported_errors) + " more lines could not be read (not shown)");
  if (wrong_count_ > 0 && wrong_count_ == good_records_)
    diags_.error(file_, 0, "no line has the value count of robot " + motion_.robot + " (" +
                               std::to_string(motion_.joints.size()) +
                               " values + time); is this file for another robot? say --robot");
  if (records_ == 0) diags_.error(file_, 0, "the file holds no poses (a .kme file is one pose per line: play%v1%...%vN%time)");
  if (!robot_known_ && given_) {
    chosen_ = *given_, motion_.robot = given_->name, motion_.joints = given_->joint_names();
    result_.choice = RobotChoice::given;
  }
  diags_.sort_by_line();
  result_.motion = std::move(motion_);
  result_.robot = std::move(chosen_);
}

}  // namespace

MotionReadResult read_legacy_kme(std::string_view input, const std::string& file, const RobotDescription* robot) {
  MotionReadResult result;
  LegacyReader reader(result, file, robot);
  text::for_each_record(input, [&](const text::Record& r) { return reader.record(r); });
  if (!reader.robot_failed()) reader.finish();
  else result.diagnostics.sort_by_line();
  return result;
}

WriteResult write_legacy_kme(const Motion& motion, const RobotDescription& robot) {
  WriteResult out;
  if (motion.joints != robot.joint_names()) {
    out.diagnostics.error("", 0, "the motion's joints are not those of robot '" + robot.name +
                                     "'; a .kme file has no joint names, so it must be written for its robot");
    return out;
  }
  // the original executor knows linear poses only: other kinds are resampled (kme/interpolation/resample.hpp)
  if (!motion.all_linear()) {
    Diagnostics notes;
    const Motion linear = linear_poses(motion, robot, default_resample_period, notes);
    out = write_legacy_kme(linear, robot);
    for (const Diagnostic& d : notes.all()) out.diagnostics.warn(d.file, d.line, d.message);
    return out;
  }
  // a .kme pose is complete: unset joints take the value reached so far (the rest pose at first)
  // about 9 bytes a value: the text grows once instead of doubling through a copy of itself
  out.text.reserve(out.text.size() + motion.poses.size() * (motion.joints.size() + 1) * 9);
  std::vector<double> reached = robot.rest_pose();
  for (std::size_t p = 0; p < motion.poses.size(); ++p) {
    const auto& pose = motion.poses[p];
    std::string line = "play";
    bool filled = false;
    for (std::size_t j = 0; j < robot.size(); ++j) {
      if (pose.values[j]) reached[j] = *pose.values[j];
      else filled = true;
      if (!std::isfinite(reached[j]) || !std::isfinite(pose.time)) {
        out.diagnostics.error("", 0, "pose " + std::to_string(p + 1) + " holds a value that is not a number");
        return out;
      }
      line += "%" + format_plain(reached[j]);
    }
    line += "%" + format_plain(pose.time) + "\n";
    if (filled)
      out.diagnostics.warn("", 0, "pose " + std::to_string(p + 1) +
                                      " is partial; .kme needs every joint, so unset joints hold their previous value");
    out.text += line;
  }
  // written as they are, and played as the original KME plays them
  const auto short_times = std::count_if(motion.poses.begin(), motion.poses.end(), [](const Pose& p) {
    return original_transition_time(p.time) != p.time;
  });
  if (short_times > 0)
    out.losses.push_back("times under 0.2 s as they are (" + std::to_string(short_times) +
                         (short_times == 1 ? " pose" : " poses") +
                         "): the original KME plays each as 1 s, and so does KME unless read with --literal-times");
  return out;
}

void register_legacy_kme(MotionFormatRegistry& registry) {
  MotionFormatInfo info;
  info.name = "kme";
  info.aliases = {"original", "legacy"};
  info.extensions = {".kme"};
  info.title = "Original KME";
  info.robots = "any robot: values in its description's joint order, the robot known by their count";
  info.loses =
      "interpolation kinds other than linear (resampled into linear steps of at least 200 ms), Bezier handles, "
      "unset joints (filled in), pose names, the comment, goal and start, stiffness; times under 0.2 s play as 1 s";
  info.holds.resamples_kinds = true;
  registry.add(std::make_unique<SimpleCodec>(
      std::move(info),
      [](std::string_view bytes, const std::string& file, const RobotDescription* robot, const MotionReadOptions& options) {
        MotionReadResult read = read_legacy_kme(bytes, file, robot);
        if (!options.literal_times) apply_original_timing(read, file);
        return read;
      },
      [](const Motion& motion, const RobotDescription* robot) {
        if (robot) return write_legacy_kme(motion, *robot);
        WriteResult r;
        r.diagnostics.error("", 0, "writing a .kme file needs the robot description (its joint order)");
        return r;
      }));
}

}  // namespace kme::detail
