// B-Human .mof motion nets (read only): the special actions of B-Human's code releases 2014-2019
// for the Nao (sitDown.mof, stand.mof, playDead.mof; replaced by the KeyframeMotionEngine in 2021).
// What B-Human's MofCompiler and SpecialActions module take (docs/formats.md "B-Human .mof"):
//  - whitespace separates; a line whose first word starts with '"' or '//' is a comment;
//  - `motion_id = NAME`, `label NAME`, `transition REQUEST MOTION LABEL` build a graph: each
//    transition jumps to a label (of this motion or another) when REQUEST is asked for
//    (`allMotions`: always; `extern start`: leave the special action);
//  - `stiffness` + 26 values 0..100 ('*' the default) + an interpolation time in ms;
//  - a data line: 26 joint values in degrees (-210..210; '*' ignore: left to the previous
//    request, '-' off: unstiffened) in the columns `HY HP LSP LSR LEY LER LWY LH RSP RSR REY RER
//    RWY RH LHYP LHR LHP LKP LAP LAR RHYP RHR RHP RKP RAP RAR`, then Int (bit 0: blend linearly
//    from the previous line, else jump; bit 1: deShake the arms) and Dur (ms, > 0). The first line
//    blends from wherever the robot is, as KME's first pose does.
// KME reads the data lines in file order as one motion: interpolating lines are linear poses of
// Dur; a jump is a 0 s pose (played at the joints' speed limits) then a hold of Dur. Each value,
// the hands' too, goes through B-Human's degrees-to-radians conversion: B-Human then sends a hand's
// value to the robot as its opening (0 closed .. 1 open), which is KME's hand value. Labels name the
// pose after them. A stiffness line's values (0..100, as 0..1) are the stiffness of the next pose on;
// a '-' (off) cell makes its joint limp (stiffness 0) for that pose, and its next value stiffens it
// again (to what the stiffness lines last said, else 1). What KME cannot keep (transitions and
// their repeats, the stiffness lines' ramp times, B-Human's default stiffness '*', deShake) is said
// once each. RHipYawPitch is LHipYawPitch's motor on every Nao, as B-Human sends it.
#include <array>
#include <cmath>
#include <filesystem>
#include <map>
#include <numbers>

#include "formats_internal.hpp"
#include "kme/numbers.hpp"

namespace kme::detail {

namespace {

// B-Human's columns (the header comment of every .mof), as KME names the joints
constexpr std::array<const char*, 26> kColumns = {
    "HeadYaw",      "HeadPitch",    "LShoulderPitch", "LShoulderRoll", "LElbowYaw",    "LElbowRoll",  "LWristYaw",
    "LHand",        "RShoulderPitch", "RShoulderRoll", "RElbowYaw",   "RElbowRoll",   "RWristYaw",   "RHand",
    "LHipYawPitch", "LHipRoll",     "LHipPitch",      "LKneePitch",    "LAnklePitch",  "LAnkleRoll",  "RHipYawPitch",
    "RHipRoll",     "RHipPitch",    "RKneePitch",     "RAnklePitch",   "RAnkleRoll"};
constexpr std::array<const char*, 26> kShort = {"HY",  "HP",   "LSP", "LSR", "LEY", "LER", "LWY", "LH",  "RSP",
                                                "RSR", "REY",  "RER", "RWY", "RH",  "LHYP", "LHR", "LHP", "LKP",
                                                "LAP", "LAR",  "RHYP", "RHR", "RHP", "RKP", "RAP", "RAR"};
constexpr std::size_t kLhyp = 14, kRhyp = 20;          // the HipYawPitch columns
constexpr std::size_t kFields = kColumns.size() + 2;  // the joints, Int, Dur
constexpr double kMaxDegrees = 210;                    // MofCompiler's range (of the whole degrees)
constexpr std::size_t kCompilerBytes = 128000;         // MofCompiler reads this much of a file
constexpr std::size_t kMaxComment = 4096;              // bytes of comment lines kept
constexpr std::size_t kMaxName = 256;                  // labels one pose is named by, joined (bytes)
constexpr int kMaxReportedErrors = 100;

bool space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

// the words of a line, as sscanf's %s splits them
std::vector<std::string_view> words_of(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && space(line[i])) ++i;
    const std::size_t from = i;
    while (i < line.size() && !space(line[i])) ++i;
    if (i > from) out.push_back(line.substr(from, i - from));
  }
  return out;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && space(s.front())) s.remove_prefix(1);
  while (!s.empty() && space(s.back())) s.remove_suffix(1);
  return s;
}

// one joint cell of a data line: a number of degrees, '*' (ignore) or '-' (off); the compiled
// values 20000 and 10000, which MofCompiler takes as written, mean the same
enum class CellKind { degrees, ignore, off };
struct Cell {
  CellKind kind = CellKind::ignore;
  double degrees = 0;
};

// "1 200": the numbers B-Human reads with %i and then as a float; nullopt if not a number
std::optional<double> number_of(std::string_view word) {
  const auto x = parse_double(word);
  if (!x || !std::isfinite(*x)) return std::nullopt;
  return x;
}

std::string plural(std::size_t n, const std::string& one, const std::string& many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

// the reader's state, one line at a time
class MofReader {
 public:
  MofReader(MotionReadResult& result, const std::string& file, const RobotDescription& robot);
  void line(const TextLine& l);
  void finish();
  bool stopped() const { return stopped_; }

 private:
  void comment(std::string_view text);
  void motion_id(int line, const std::vector<std::string_view>& w);
  void label(int line, const std::vector<std::string_view>& w);
  void transition(int line, const std::vector<std::string_view>& w);
  void stiffness(int line, const std::vector<std::string_view>& w);
  void data(int line, const std::vector<std::string_view>& w);
  bool cells_of(int line, const std::vector<std::string_view>& w, std::array<Cell, kColumns.size()>& cells);
  std::optional<long long> int_of(int line, std::string_view word);
  std::optional<double> dur_of(int line, std::string_view word);
  PoseValues values_of(int line, const std::array<Cell, kColumns.size()>& cells);
  PoseStiffness stiffness_of(const std::array<Cell, kColumns.size()>& cells);
  void reachable(int line);
  bool add(Pose pose);
  void error(int line, std::string message) {
    if (++errors_ <= kMaxReportedErrors) diags_.error(file_, line, std::move(message));
  }
  // "line 7" of the first of a kind, counted
  struct Seen {
    std::size_t count = 0;
    int first = 0;
    void at(int line) {
      if (count++ == 0) first = line;
    }
  };

  MotionReadResult& result_;
  Diagnostics& diags_;
  const std::string& file_;
  const RobotDescription& robot_;
  Motion motion_;
  std::array<int, kColumns.size()> target_{};  // the robot's joint for each column, -1 none
  int lhyp_ = -1, rhyp_ = -1;                  // the robot's HipYawPitch joints
  std::string name_;                           // the motion's name: motion_id, else the file's stem
  std::string pending_labels_;                 // labels waiting for the next pose to name
  std::map<std::string, std::pair<int, std::size_t>, std::less<>> labels_;  // name -> line, data lines before
  std::size_t data_lines_ = 0;
  bool labelled_ = false, left_ = false;  // a label seen; an `allMotions` transition left the motion
  int left_line_ = 0;
  Seen stiffness_, transitions_, off_, deshake_, jumps_, odd_int_, hyp_differs_, unreachable_;
  // stiffness per column: the last stiffness line's (for the next data line), what the lines set
  // so far (a joint off comes back to it), and the joints off now
  std::array<std::optional<double>, kColumns.size()> line_stiffness_{}, set_stiffness_{};
  std::array<bool, kColumns.size()> off_now_{};
  bool stiffness_pending_ = false;
  std::string unreachable_why_;
  int errors_ = 0;
  bool stopped_ = false, comment_full_ = false;
};

MofReader::MofReader(MotionReadResult& result, const std::string& file, const RobotDescription& robot)
    : result_(result), diags_(result.diagnostics), file_(file), robot_(robot) {
  motion_.robot = robot.name;
  motion_.joints = robot.joint_names();
  for (std::size_t c = 0; c < kColumns.size(); ++c) target_[c] = robot.index_of(kColumns[c]);
  lhyp_ = robot.index_of("LHipYawPitch");
  rhyp_ = robot.index_of("RHipYawPitch");
  name_ = std::filesystem::path(file).stem().string();
}

void MofReader::line(const TextLine& l) {
  if (l.text.size() > max_motion_line_bytes || !is_text(l.text)) {
    error(l.number, "not a text line; skipped (is this a B-Human .mof file?)");
    return;
  }
  const auto w = words_of(l.text);
  if (w.empty()) return;
  if (w[0].starts_with('"') || w[0].starts_with("//")) return comment(l.text);
  if (w[0] == "motion_id") return motion_id(l.number, w);
  if (w[0] == "label") return label(l.number, w);
  if (w[0] == "transition") return transition(l.number, w);
  if (w[0] == "stiffness") return stiffness(l.number, w);
  data(l.number, w);
}

// comment lines become the motion's comment, less the column header
void MofReader::comment(std::string_view text) {
  text = trim(text);
  text.remove_prefix(text.starts_with('"') ? 1 : 2);
  text = trim(text);
  const auto w = words_of(text);
  const bool header = w.size() >= 2 && (w.front() == "HY" || w.front() == "_HY_") && w.back() == "Dur";
  if (text.empty() || header || comment_full_) return;
  if (motion_.comment.size() + text.size() + 1 > kMaxComment) {
    comment_full_ = true;
    diags_.warn(file_, 0, "comment lines beyond the first " + std::to_string(kMaxComment) +
                              " bytes are not kept in the motion's comment");
    return;
  }
  if (!motion_.comment.empty()) motion_.comment += '\n';
  motion_.comment += text;
}

void MofReader::motion_id(int line, const std::vector<std::string_view>& w) {
  if (w.size() != 3 || w[1] != "=") {
    error(line, "expected 'motion_id = NAME' (spaces around '='); skipped");
    return;
  }
  name_ = std::string(w[2]);
}

void MofReader::label(int line, const std::vector<std::string_view>& w) {
  if (w.size() != 2) {
    error(line, "expected 'label NAME' (one word); skipped");
    return;
  }
  labelled_ = true;
  left_ = false;
  labels_.insert_or_assign(std::string(w[1]), std::make_pair(line, data_lines_));
  if (pending_labels_.size() < kMaxName) pending_labels_ += (pending_labels_.empty() ? "" : ", ") + std::string(w[1]);
}

// not kept; a transition back to a label of this motion repeats the lines between, said
void MofReader::transition(int line, const std::vector<std::string_view>& w) {
  if (w.size() != 4) {
    error(line, "expected 'transition REQUEST MOTION LABEL'; skipped");
    return;
  }
  transitions_.at(line);
  const bool always = w[1] == "allMotions";
  if (always) left_ = true, left_line_ = line;
  const auto back = labels_.find(w[3]);
  if (w[2] != name_ || back == labels_.end()) return;
  const auto [label_line, before] = back->second;
  const std::size_t between = data_lines_ - before;
  const std::string when = always ? "always (until another motion takes over)" : "while " + std::string(w[1]) + " is requested";
  const std::string what =
      between == 0 ? "B-Human holds the pose reached there " + when + "; KME ends the motion there"
                   : "B-Human repeats the " + plural(between, "data line", "data lines") + " after it " + when +
                         "; KME plays them once";
  diags_.warn(file_, line,
              "'transition " + std::string(w[1]) + " " + std::string(w[2]) + " " + std::string(w[3]) +
                  "' loops back to label " + std::string(w[3]) + " (line " + std::to_string(label_line) + "): " + what,
              "mof repeat", "a transition loops back: B-Human repeats those lines, KME plays them once");
}

// checked as MofCompiler checks it; the stiffness of the next data line on ('*' and -1: as it is)
void MofReader::stiffness(int line, const std::vector<std::string_view>& w) {
  if (w.size() != kColumns.size() + 2) {
    error(line, "a stiffness line has " + std::to_string(w.size() - 1) + " values; expected 26 stiffnesses (0..100 or "
                "'*') and a time in ms; skipped");
    return;
  }
  for (std::size_t c = 0; c < kColumns.size(); ++c) {
    const std::string_view v = w[c + 1];
    const auto x = number_of(v);
    if (v == "*" || v == "-1" || (x && std::trunc(*x) >= 0 && std::trunc(*x) <= 100)) continue;
    error(line, std::string("stiffness of ") + kColumns[c] + " (" + kShort[c] + "): '" + excerpt(v) +
                    "' is not 0..100 or '*'; skipped");
    return;
  }
  if (const auto t = number_of(w.back()); !t || *t < 0) {
    error(line, "the stiffness line's time '" + excerpt(w.back()) + "' is not a number of ms; skipped");
    return;
  }
  reachable(line);
  stiffness_.at(line);
  for (std::size_t c = 0; c < kColumns.size(); ++c) {
    const std::string_view v = w[c + 1];
    line_stiffness_[c] = v == "*" || v == "-1" ? std::nullopt : std::optional<double>(std::trunc(*number_of(v)) / 100.0);
    if (line_stiffness_[c]) set_stiffness_[c] = line_stiffness_[c];
  }
  stiffness_pending_ = true;
}

// a data line (or a line of no kind B-Human knows, by its count of words)
void MofReader::data(int line, const std::vector<std::string_view>& w) {
  if (w.size() != kFields) {
    error(line, std::to_string(w.size()) + " values; a data line has 28: 26 joint values (degrees, '*' or '-'), Int "
                "and Dur (ms); skipped");
    return;
  }
  std::array<Cell, kColumns.size()> cells;
  if (!cells_of(line, w, cells)) return;
  const auto mode = int_of(line, w[kColumns.size()]);
  if (!mode) return;
  const auto dur = dur_of(line, w[kColumns.size() + 1]);
  if (!dur) return;
  reachable(line);
  ++data_lines_;
  if ((*mode & 2) != 0) deshake_.at(line);
  if (*mode < 0 || *mode > 3) odd_int_.at(line);
  Pose pose;
  pose.source_line = line;
  pose.name = std::move(pending_labels_);
  pending_labels_.clear();
  pose.values = values_of(line, cells);
  pose.stiffness = stiffness_of(cells);
  if ((*mode & 1) != 0) {
    pose.time = *dur / 1000.0;
    add(std::move(pose));
    return;
  }
  // a jump: there at once (as fast as the joints go), then held for Dur
  jumps_.at(line);
  pose.time = 0;
  Pose hold = pose;
  hold.name.clear();
  hold.stiffness.clear();  // set with the jump
  hold.time = *dur / 1000.0;
  if (add(std::move(pose))) add(std::move(hold));
}

bool MofReader::cells_of(int line, const std::vector<std::string_view>& w, std::array<Cell, kColumns.size()>& cells) {
  for (std::size_t c = 0; c < kColumns.size(); ++c) {
    const std::string_view v = w[c];
    const std::string where = std::string(kColumns[c]) + " (" + kShort[c] + "): '" + excerpt(v) + "'";
    if (v == "*" || v == "20000") {
      cells[c] = {CellKind::ignore, 0};
      continue;
    }
    if (v == "-" || v == "10000") {
      cells[c] = {CellKind::off, 0};
      continue;
    }
    const auto x = number_of(v);
    if (!x) {
      error(line, where + " is not a number of degrees, '*' (ignore) or '-' (off); line skipped");
      return false;
    }
    if (std::abs(std::trunc(*x)) > kMaxDegrees) {
      error(line, where + " is outside -210..210 degrees, which B-Human refuses; line skipped");
      return false;
    }
    cells[c] = {CellKind::degrees, *x};
  }
  return true;
}

// Int: a whole number whose bit 0 says interpolate and bit 1 deShake (B-Human reads it with %i)
std::optional<long long> MofReader::int_of(int line, std::string_view word) {
  const auto x = number_of(word);
  if (!x || std::abs(*x) > 2147483647.0) {
    error(line, "Int '" + excerpt(word) + "' is not a whole number (1 interpolate, 0 jump, +2 deShake); line skipped");
    return std::nullopt;
  }
  return static_cast<long long>(std::trunc(*x));
}

// Dur: whole milliseconds (B-Human truncates), at least 1
std::optional<double> MofReader::dur_of(int line, std::string_view word) {
  const auto x = number_of(word);
  if (!x) {
    error(line, "Dur '" + excerpt(word) + "' is not a number of ms; line skipped");
    return std::nullopt;
  }
  if (std::trunc(*x) <= 0) {
    error(line, "Dur " + excerpt(word) + ": a data line lasts at least 1 ms (B-Human refuses 0 and less); line skipped");
    return std::nullopt;
  }
  return std::trunc(*x);
}

// the cells in the robot's order, in radians; '*' and '-' unset; RHipYawPitch is LHipYawPitch's motor
PoseValues MofReader::values_of(int line, const std::array<Cell, kColumns.size()>& cells) {
  PoseValues values(motion_.joints.size(), std::nullopt);
  for (std::size_t c = 0; c < kColumns.size(); ++c) {
    if (cells[c].kind == CellKind::off) off_.at(line);
    if (cells[c].kind != CellKind::degrees || target_[c] < 0) continue;
    values[static_cast<std::size_t>(target_[c])] = cells[c].degrees * std::numbers::pi / 180.0;
  }
  const Cell& l = cells[kLhyp];
  const Cell& r = cells[kRhyp];
  if (l.kind == CellKind::degrees && r.kind == CellKind::degrees && std::abs(l.degrees - r.degrees) > 1e-9)
    hyp_differs_.at(line);
  if (lhyp_ >= 0 && rhyp_ >= 0)
    values[static_cast<std::size_t>(rhyp_)] = values[static_cast<std::size_t>(lhyp_)];
  return values;
}

// the stiffness a data line changes: a stiffness line just before it, joints off ('-': limp), and
// joints off before that have a value again; empty when it changes none
PoseStiffness MofReader::stiffness_of(const std::array<Cell, kColumns.size()>& cells) {
  PoseStiffness out(motion_.joints.size(), std::nullopt);
  bool any = false;
  for (std::size_t c = 0; c < kColumns.size(); ++c) {
    std::optional<double> s;
    if (cells[c].kind == CellKind::off) s = 0.0;
    else if (stiffness_pending_ && line_stiffness_[c]) s = line_stiffness_[c];
    else if (off_now_[c] && cells[c].kind == CellKind::degrees) s = set_stiffness_[c].value_or(1.0);
    if (cells[c].kind != CellKind::ignore) off_now_[c] = cells[c].kind == CellKind::off;
    if (!s || target_[c] < 0) continue;
    out[static_cast<std::size_t>(target_[c])] = s;
    any = true;
  }
  stiffness_pending_ = false;
  if (lhyp_ >= 0 && rhyp_ >= 0) out[static_cast<std::size_t>(rhyp_)] = out[static_cast<std::size_t>(lhyp_)];
  if (!any) out.clear();
  return out;
}

// a line B-Human never plays is read all the same, said once
void MofReader::reachable(int line) {
  if (labelled_ && !left_) return;
  if (unreachable_.count == 0)
    unreachable_why_ = !labelled_ ? "comes before the first label, which B-Human's compiler refuses ('label start' "
                                    "begins a motion)"
                                  : "follows the 'transition allMotions' on line " + std::to_string(left_line_) +
                                        " with no label between";
  unreachable_.at(line);
}

bool MofReader::add(Pose pose) {
  if (too_many_values(motion_.poses.size() + 1, motion_.joints.size())) {
    diags_.error(file_, pose.source_line, too_many_values_message(motion_.joints.size()) + "; the rest of the file was not read");
    stopped_ = true;
    return false;
  }
  motion_.poses.push_back(std::move(pose));
  return true;
}

// what could not be kept, once each, then the motion
void MofReader::finish() {
  const auto warn = [&](const Seen& s, const std::string& what) {
    if (s.count > 0) diags_.warn(file_, s.first, what);
  };
  if (errors_ > kMaxReportedErrors)
    diags_.error(file_, 0, std::to_string(errors_ - kMaxReportedErrors) + " more lines could not be read (not shown)");
  if (motion_.poses.empty() && !diags_.has_errors())
    diags_.error(file_, 0, "no poses: a .mof data line has 26 joint values in degrees ('*' ignore, '-' off), then Int "
                           "(1 interpolate, 0 jump) and Dur in ms");
  warn(unreachable_, plural(unreachable_.count, "line", "lines") + " that B-Human never plays (the first " +
                         unreachable_why_ + "); KME reads them in file order");
  warn(transitions_, plural(transitions_.count, "transition", "transitions") +
                         " not kept: a .mof is a motion net (labels and transitions between them); KME reads its data "
                         "lines in file order as one motion, each label naming the pose after it");
  warn(stiffness_, plural(stiffness_.count, "stiffness line", "stiffness lines") +
                       " kept as the stiffness of the pose after each, but not their ramp times: kme-server ramps a "
                       "stiffness change at its own rate; '*' (B-Human's default stiffness) leaves a joint's stiffness as it is");
  warn(off_, plural(off_.count, "joint value", "joint values") +
                 " '-' (off): the joint is limp (stiffness 0) in that pose and its value unset; its next value stiffens "
                 "it again");
  warn(jumps_, plural(jumps_.count, "jump line", "jump lines") +
                   " (Int bit 0 clear): each is a 0 s pose, which KME plays as fast as the joints' speed limits allow "
                   "(B-Human commands it at once), then the same pose held for its Dur");
  warn(deshake_, plural(deshake_.count, "line", "lines") +
                     " with deShake (Int bit 1) not kept: B-Human then unstiffens arm joints at random to shake them "
                     "loose; KME plays the poses as they are");
  warn(odd_int_, plural(odd_int_.count, "line has an Int", "lines have an Int") +
                     " outside 0..3: B-Human uses only its bits 0 (interpolate) and 1 (deShake), and so does KME");
  warn(hyp_differs_, plural(hyp_differs_.count, "line gives", "lines give") +
                         " RHipYawPitch (RHYP) another value than LHipYawPitch (LHYP): one motor drives both, and "
                         "B-Human sends only LHipYawPitch's value; KME keeps that one");
  std::string dropped;
  for (std::size_t c = 0; c < kColumns.size(); ++c)
    if (target_[c] < 0 && !(c == kRhyp && lhyp_ >= 0)) dropped += (dropped.empty() ? "" : ", ") + std::string(kColumns[c]);
  if (!dropped.empty() && !motion_.poses.empty())
    diags_.warn(file_, 0, "robot " + robot_.name + " has no " + dropped + ": those columns are not kept");
  result_.motion = std::move(motion_);
}

MotionReadResult read_mof(std::string_view text, const std::string& file, const RobotDescription* robot,
                          const MotionReadOptions&) {
  MotionReadResult result;
  auto chosen = bhuman_robot_for(result, file, robot);
  if (!chosen) return result;
  bool any = false;
  for (const char* c : kColumns) any = any || chosen->index_of(c) >= 0;
  if (!any) {
    result.diagnostics.error(file, 0, "robot " + chosen->name + " has none of the Nao joints a .mof drives; say "
                                      "--robot nao-academics, nao-v6 or nao-rc");
    return result;
  }
  if (text.size() > kCompilerBytes)
    result.diagnostics.warn(file, 0, "the file is " + std::to_string(text.size()) + " bytes; B-Human's compiler reads "
                                     "only its first 128000 (KME reads it all)");
  MofReader reader(result, file, *chosen);
  LineCursor lines(text);
  TextLine line;
  while (!reader.stopped() && lines.next(line)) reader.line(line);
  reader.finish();
  result.robot = std::move(chosen);
  return result;
}

}  // namespace

std::optional<RobotDescription> bhuman_robot_for(MotionReadResult& result, const std::string& file,
                                                 const RobotDescription* given) {
  return given_or_bundled(result, file, given, "nao-academics", RobotChoice::value_count,
                          "a B-Human file drives the Nao's 26 joints, those of nao-academics (both HipYawPitch, "
                          "wrists and hands)");
}

void register_bhuman_mof(MotionFormatRegistry& registry) {
  MotionFormatInfo info;
  info.name = "mof";
  info.aliases = {"bhuman-mof"};
  info.extensions = {".mof"};
  info.title = "B-Human motion net (.mof)";
  info.robots = "Nao (nao-academics by default, whose 26 joints are its 26 columns; nao-v6 and nao-rc read it too)";
  info.loses = "read only; its transitions (a motion net, read in file order), the stiffness lines' ramp times and "
               "deShake are not kept";
  registry.add(std::make_unique<SimpleCodec>(std::move(info), read_mof));
}

}  // namespace kme::detail
