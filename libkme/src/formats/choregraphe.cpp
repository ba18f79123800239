// Choregraphe motions (read only): the Python export of a timeline ("choregraphe-py", .py), and
// the timeline itself in a behaviour (.xar), an animation (.anim) or a QiSDK animation (.qianim).
// docs/formats.md "Choregraphe motions" says what is read; in short:
//  - every one gives keys per joint, each joint at its own times. KME makes a pose at every time
//    some joint has a key. Between two of its own keys a joint gets the value and handles of its
//    own Bezier curve cut there, so KME plays each joint's curve as ALMotion does; before its
//    first key it is unset (KME holds it where the robot is, then moves it in the segment ending
//    at its first key, where ALMotion moves it from the start: said), after its last it is unset
//    (it holds, as in ALMotion);
//  - a handle is Choregraphe's [type, dTime, dAngle], KME's Handle exactly; a key without one
//    (a timeline key with no <Tangent>, an angle of the simplified export) gets Choregraphe's
//    bezier_auto handles, computed as libqicore's timeline computes them;
//  - the robot: the one given, else the bundled Nao with these NAOqi joints; RHipYawPitch is
//    LHipYawPitch's motor (whichever a file gives, both get it).
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <pugixml.hpp>
#include <span>
#include <unordered_map>

#include "formats_internal.hpp"
#include "kme/interpolation/bezier.hpp"
#include "kme/numbers.hpp"

namespace kme::detail {

namespace {

constexpr double kMerge = 1e-6;       // s: key times closer than this are one pose
constexpr double kLargest = 1e6;      // s, rad: a larger time, value or handle is not a motion
constexpr double kAlpha = 1.0 / 3.0;  // bezier_auto: a handle is a third of its gap
constexpr double kDegree = std::numbers::pi / 180.0;
// keys in one file (each takes 64 bytes until the motion is made)
constexpr std::size_t kMaxKeys = max_motion_values / 4;

// ---- one joint's keys, as every Choregraphe format gives them ---------------------------------

// where a key's handle on one side comes from
enum class Side : unsigned char { given, automatic, linear, constant };

struct Key {
  double time = 0;   // s from the start
  double value = 0;  // rad (hands 0..1)
  Handle in, out;    // s, rad, relative to the key
  Side in_side = Side::automatic, out_side = Side::automatic;
  int line = 0;
};

struct Track {
  std::string joint;
  int line = 0;           // where the file names the joint
  std::vector<Key> keys;  // by time, each more than kMerge after the one before
};

bool plausible(double x) { return std::isfinite(x) && std::abs(x) <= kLargest; }

// Choregraphe's handles for the sides without one: bezier_auto as libqicore's timeline computes it
// (a third of the gap, sloped as the neighbours lie, cut so as never to overshoot them; flat at a
// turn and at the ends, none beyond the first and last key), linear (at the neighbour) and
// constant (flat: KME has no step; the reader says so)
void resolve_tangents(std::vector<Key>& keys) {
  const std::size_t n = keys.size();
  for (std::size_t i = 0; i < n; ++i) {
    Key& k = keys[i];
    const Key* prev = i > 0 ? &keys[i - 1] : nullptr;
    const Key* next = i + 1 < n ? &keys[i + 1] : nullptr;
    const double gap_in = prev ? k.time - prev->time : 0.0, gap_out = next ? next->time - k.time : 0.0;
    const double rise_in = prev ? k.value - prev->value : 0.0, rise_out = next ? next->value - k.value : 0.0;
    double beta = 0.0;
    if (prev && next && (k.value < next->value || k.value < prev->value) &&
        (k.value > next->value || k.value > prev->value)) {
      beta = (next->value - prev->value) / (next->time - prev->time);
      if (const double h = kAlpha * gap_out * beta; std::abs(h) > std::abs(rise_out)) beta *= rise_out / h;
      if (const double h = kAlpha * gap_in * beta; std::abs(h) > std::abs(rise_in)) beta *= rise_in / h;
    }
    auto side = [&](Side s, Handle& h, double gap, double rise, double sign) {
      if (s == Side::automatic) h = {sign * kAlpha * gap, sign * kAlpha * gap * beta};
      if (s == Side::linear) h = {sign * kAlpha * gap, sign * kAlpha * rise};
      if (s == Side::constant) h = {sign * kAlpha * gap, 0.0};
    };
    side(k.in_side, k.in, gap_in, rise_in, -1.0);
    side(k.out_side, k.out, gap_out, rise_out, +1.0);
  }
}

struct Point {
  double x, y;
};
Point lerp(Point a, Point b, double t) { return {a.x + (b.x - a.x) * t, a.y + (b.y - a.y) * t}; }
// the polar form of the cubic with control points p at (a, b, c): its pieces' control points
Point blossom(const std::array<Point, 4>& p, double a, double b, double c) {
  const Point q0 = lerp(p[0], p[1], a), q1 = lerp(p[1], p[2], a), q2 = lerp(p[2], p[3], a);
  return lerp(lerp(q0, q1, b), lerp(q1, q2, b), c);
}

// the segment a -> b cut at the times `at` (increasing, strictly between): the keys there, and a's
// out and b's in handle made those of the pieces next to them. The curve is the one KME plays for
// the handles (kernel::Bezier::normalize), so the pieces play exactly as the whole did.
std::vector<Key> cut_segment(Key& a, Key& b, std::span<const double> at) {
  const double span = b.time - a.time;
  double h[kernel::Bezier::size];
  kernel::Bezier::normalize(span, a.out.dt, a.out.dvalue, b.in.dt, b.in.dvalue, h);
  const std::array<Point, 4> p = {{{0, a.value}, {h[0], a.value + h[2]}, {h[1], b.value + h[3]}, {1, b.value}}};
  std::vector<Key> cuts(at.size());
  std::vector<double> u(at.size() + 2, 0.0);
  u.back() = 1.0;
  for (std::size_t k = 0; k < at.size(); ++k) {
    u[k + 1] = kernel::Bezier::solve(h[0], h[1], std::clamp((at[k] - a.time) / span, 0.0, 1.0));
    cuts[k].time = at[k];
  }
  for (std::size_t k = 0; k + 1 < u.size(); ++k) {
    Key& left = k == 0 ? a : cuts[k - 1];
    Key& right = k == at.size() ? b : cuts[k];
    const double u0 = u[k], u1 = u[k + 1];
    const Point q0 = blossom(p, u0, u0, u0), q1 = blossom(p, u0, u0, u1);
    const Point q2 = blossom(p, u0, u1, u1), q3 = blossom(p, u1, u1, u1);
    left.out = {(q1.x - q0.x) * span, q1.y - q0.y};
    right.in = {(q2.x - q3.x) * span, q2.y - q3.y};
    if (&right != &b) right.value = q3.y;
    left.out_side = right.in_side = Side::given;
  }
  return cuts;
}

bool same_keys(const Track& a, const Track& b) {
  if (a.keys.size() != b.keys.size()) return false;
  for (std::size_t i = 0; i < a.keys.size(); ++i)
    if (std::abs(a.keys[i].time - b.keys[i].time) > kMerge || std::abs(a.keys[i].value - b.keys[i].value) > 1e-6)
      return false;
  return true;
}

std::string some_names(const std::vector<std::string>& names) {
  std::string out;
  for (std::size_t i = 0; i < names.size() && i < 4; ++i) out += (i ? ", " : "") + excerpt(names[i]);
  return out + (names.size() > 4 ? ", ..." : "");
}

// a file's errors of one kind per line or key: the first 100 whole, the rest counted, so that a
// file of a million bad lines costs no more than a hundred (finish() says how many more)
class Errors {
 public:
  Errors(const std::string& file, Diagnostics& diags) : file_(file), diags_(diags) {}
  void operator()(int line, std::string message) {
    if (count_++ < kKept) diags_.error(file_, line, std::move(message));
  }
  void finish() {
    if (count_ > kKept)
      diags_.error(file_, 0,
                   std::to_string(count_ - kKept) + " more errors like the ones above; fix those and read again");
  }

 private:
  static constexpr std::size_t kKept = 100;
  const std::string& file_;
  Diagnostics& diags_;
  std::size_t count_ = 0;
};

// ---- keys per joint -> a motion of poses -----------------------------------------------------

struct Shape {
  std::string joints_from;  // for the robot note: "the joints of its names.append lines"
  double fps = 0;           // > 0: poses are named "frame N" at this rate from start_frame
  long long start_frame = 0;
};

// the robot: the one given, else the bundled one with these joints (less RHipYawPitch, which is
// LHipYawPitch's motor); false after saying why there is none
bool choose_robot(const std::vector<Track>& tracks, const RobotDescription* robot, const std::string& file,
                  const Shape& shape, MotionReadResult& result) {
  if (robot) {
    result.robot = *robot;
    result.choice = RobotChoice::given;
    return true;
  }
  std::vector<std::string> names, but_rhyp;
  for (const auto& t : tracks) {
    names.push_back(t.joint);
    if (t.joint != "RHipYawPitch") but_rhyp.push_back(t.joint);
  }
  result.robot = bundled_robot_with_joints(names);
  if (!result.robot && but_rhyp.size() < names.size() && !but_rhyp.empty())
    result.robot = bundled_robot_with_joints(but_rhyp);
  if (!result.robot) {
    result.diagnostics.error(file, tracks.front().line,
                             "no bundled robot has the joints of this motion (" + some_names(names) +
                                 "); say --robot (a description with these NAOqi joint names)");
    return false;
  }
  result.choice = RobotChoice::joint_names;
  result.robot_note = shape.joints_from;
  return true;
}

// one motor drives both HipYawPitch joints: whichever the file gives, both get it (the robot
// plays LHipYawPitch's when they differ, said); joints the robot lacks are dropped, said once
void fit_to_robot(std::vector<Track>& tracks, const RobotDescription& r, const std::string& file, Diagnostics& diags) {
  auto find = [&](std::string_view name) {
    for (auto& t : tracks)
      if (t.joint == name) return &t;
    return static_cast<Track*>(nullptr);
  };
  const bool robot_l = r.index_of("LHipYawPitch") >= 0, robot_r = r.index_of("RHipYawPitch") >= 0;
  Track* left = find("LHipYawPitch");
  Track* right = find("RHipYawPitch");
  if (left && right && robot_l && !same_keys(*left, *right))
    diags.warn(file, right->line,
               "RHipYawPitch's keys differ from LHipYawPitch's (line " + std::to_string(left->line) +
                   "); one motor drives both, and robot " + r.name + " plays LHipYawPitch's");
  if (left && !right && robot_r) {
    Track copy = *left;
    copy.joint = "RHipYawPitch";
    tracks.push_back(std::move(copy));
  } else if (right && !left && robot_l) {
    Track copy = *right;
    copy.joint = "LHipYawPitch";
    tracks.push_back(std::move(copy));
  }
  std::vector<std::string> dropped;
  const bool rhyp_is_lhyp = robot_l && !robot_r;
  std::erase_if(tracks, [&](const Track& t) {
    if (r.index_of(t.joint) >= 0) return false;
    if (!(t.joint == "RHipYawPitch" && rhyp_is_lhyp)) dropped.push_back(t.joint);
    return true;
  });
  if (!dropped.empty())
    diags.warn(file, 0,
               "robot " + r.name + " has no " + some_names(dropped) +
                   (dropped.size() > 4 ? " (" + std::to_string(dropped.size()) + " joints)" : "") + ": " +
                   (dropped.size() > 1 ? "those joints are" : "that joint is") + " not kept");
}

// the poses' times: every key's, those within kMerge of the first of a run made one
std::vector<double> pose_times(const std::vector<Track>& tracks) {
  std::vector<double> all;
  for (const auto& t : tracks)
    for (const auto& k : t.keys) all.push_back(k.time);
  std::sort(all.begin(), all.end());
  std::vector<double> times;
  for (double t : all)
    if (times.empty() || t - times.back() > kMerge) times.push_back(t);
  return times;
}

// one joint's keys into the poses at `times` (joint j): at its keys, and between two of them on its
// own curve (cut_segment); before its first key and after its last the joint stays unset
void place_track(Track& track, std::size_t j, const std::vector<double>& times, Motion& motion) {
  auto set = [&](std::size_t p, const Key& k) {
    Pose& pose = motion.poses[p];
    pose.values[j] = k.value;
    pose.handles[j] = JointHandles{k.in, k.out};
    if (k.line > 0 && (pose.source_line == 0 || k.line < pose.source_line)) pose.source_line = k.line;
  };
  std::vector<std::size_t> at(track.keys.size());
  for (std::size_t i = 0; i < at.size(); ++i)
    at[i] =
        static_cast<std::size_t>(std::upper_bound(times.begin(), times.end(), track.keys[i].time) - times.begin()) - 1;
  for (std::size_t i = 0; i + 1 < at.size(); ++i) {
    if (at[i + 1] - at[i] < 2) continue;
    const std::span<const double> inner(times.data() + at[i] + 1, at[i + 1] - at[i] - 1);
    const auto cuts = cut_segment(track.keys[i], track.keys[i + 1], inner);
    for (std::size_t c = 0; c < cuts.size(); ++c) set(at[i] + 1 + c, cuts[c]);
  }
  for (std::size_t i = 0; i < at.size(); ++i) set(at[i], track.keys[i]);
}

// joints whose first key comes after the first pose play differently from the start, said once
void say_late_joints(const std::vector<Track>& tracks, double first, const RobotDescription& r, const std::string& file,
                     Diagnostics& diags) {
  const Track* latest = nullptr;
  std::size_t late = 0;
  for (const auto& t : tracks) {
    // a copied RHipYawPitch is LHipYawPitch's motor: counted once
    if (t.keys.front().time - first <= kMerge || (t.joint == "RHipYawPitch" && r.index_of("LHipYawPitch") >= 0))
      continue;
    ++late;
    if (!latest || t.keys.front().time > latest->keys.front().time) latest = &t;
  }
  if (!latest) return;
  diags.warn(file, latest->keys.front().line > 0 ? latest->keys.front().line : latest->line,
             std::to_string(late) + (late > 1 ? " joints have" : " joint has") + " a first key after the first pose (" +
                 latest->joint + " at " + format_double(latest->keys.front().time) +
                 " s): KME holds such a joint where the robot is until the pose before its first key and moves it "
                 "there in that one segment; ALMotion moves it from the start all the way to its first key");
}

// keys per joint -> poses at the union of their times (place_track), for the robot chosen
void build_motion(std::vector<Track> tracks, const std::string& file, const RobotDescription* robot, const Shape& shape,
                  MotionReadResult& result) {
  auto& diags = result.diagnostics;
  if (tracks.empty()) {
    if (!diags.has_errors()) diags.error(file, 0, "no joint has keys: nothing to read");
    return;
  }
  if (!choose_robot(tracks, robot, file, shape, result)) return;
  const RobotDescription& r = *result.robot;
  fit_to_robot(tracks, r, file, diags);
  const std::vector<double> times = pose_times(tracks);
  if (tracks.empty() || too_many_values(times.size(), r.size())) {
    diags.error(file, 0,
                tracks.empty() ? "robot " + r.name + " has none of this motion's joints; say --robot"
                               : too_many_values_message(r.size()) + "; not read");
    result.robot.reset();
    return;
  }
  Motion motion;
  motion.robot = r.name;
  motion.joints = r.joint_names();
  motion.poses.resize(times.size());
  for (std::size_t p = 0; p < times.size(); ++p) {
    Pose& pose = motion.poses[p];
    // the gap to the pose before, to the nanosecond (0.16, not 0.16000000000000003)
    pose.time = std::round((times[p] - (p ? times[p - 1] : 0.0)) * 1e9) / 1e9;
    pose.name = shape.fps > 0 ? "frame " + std::to_string(std::llround(times[p] * shape.fps) + shape.start_frame)
                              : "pose " + std::to_string(p + 1);
    pose.interpolation = Interpolation::bezier;
    pose.values.assign(r.size(), std::nullopt);
    pose.handles.assign(r.size(), std::nullopt);
  }
  for (auto& track : tracks) place_track(track, static_cast<std::size_t>(r.index_of(track.joint)), times, motion);
  say_late_joints(tracks, times.front(), r, file, diags);
  result.motion = std::move(motion);
}

// ---- the Python export -----------------------------------------------------------------------

// a statement's text, read from left to right
class Scanner {
 public:
  explicit Scanner(std::string_view text) : s_(text) {}
  void skip() {
    while (pos_ < s_.size() && (s_[pos_] == ' ' || s_[pos_] == '\t')) ++pos_;
  }
  bool eat(char c) {
    skip();
    if (pos_ >= s_.size() || s_[pos_] != c) return false;
    ++pos_;
    return true;
  }
  bool eat(std::string_view word) {
    skip();
    if (s_.substr(pos_, word.size()) != word) return false;
    pos_ += word.size();
    return true;
  }
  bool at_end() {
    skip();
    return pos_ >= s_.size();
  }
  // a Python number literal: [+-]digits[.digits][(e|E)[+-]digits]
  std::optional<double> number() {
    skip();
    const std::size_t from = pos_;
    std::size_t i = pos_, digits = 0;
    auto digit = [&](std::size_t k) { return k < s_.size() && s_[k] >= '0' && s_[k] <= '9'; };
    if (i < s_.size() && (s_[i] == '+' || s_[i] == '-')) ++i;
    while (digit(i)) ++i, ++digits;
    if (i < s_.size() && s_[i] == '.') {
      ++i;
      while (digit(i)) ++i, ++digits;
    }
    if (digits == 0) return std::nullopt;
    if (i < s_.size() && (s_[i] == 'e' || s_[i] == 'E')) {
      std::size_t k = i + 1;
      if (k < s_.size() && (s_[k] == '+' || s_[k] == '-')) ++k;
      if (!digit(k)) return std::nullopt;
      while (digit(k)) ++k;
      i = k;
    }
    pos_ = i;
    return parse_double(s_.substr(from, i - from));
  }
  // "at column 12 ('abc')" for messages
  std::string where() {
    skip();
    return "at column " + std::to_string(pos_ + 1) +
           (pos_ < s_.size() ? " ('" + excerpt(s_.substr(pos_), 12) + "')" : std::string(" (the end)"));
  }
  std::string_view rest() const { return s_.substr(pos_); }
  // the next character continues a name ("keysX")
  bool word_goes_on() const {
    if (pos_ >= s_.size()) return false;
    const char c = s_[pos_];
    return c == '_' || (c >= '0' && c <= '9') || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z');
  }

 private:
  std::string_view s_;
  std::size_t pos_ = 0;
};

// the lists the export builds, one entry per append in file order; an entry that is not read
// (said) keeps its place, so that the others still pair up
template <class T>
struct Entry {
  T value{};
  int line = 0;
  bool ok = true;
};
struct PyLists {
  std::vector<Entry<std::string>> names;
  std::vector<Entry<std::vector<double>>> times;
  std::vector<Entry<std::vector<Key>>> keys;
  std::size_t numbers = 0;  // times and keys read, at most 2 x kMaxKeys
  int other_types = 0, other_type_line = 0;
  bool too_many() const { return numbers > 2 * kMaxKeys; }
};

// "[1.0, 2.0]" -> the numbers; "" or what is wrong
std::string parse_times(Scanner& s, std::vector<double>& out, PyLists& lists) {
  if (!s.eat('[')) return "expected '[' " + s.where();
  if (s.eat(']')) return "";
  while (true) {
    const auto x = s.number();
    if (!x) return "expected a time in seconds " + s.where();
    if (++lists.numbers > 2 * kMaxKeys) return "more than " + std::to_string(kMaxKeys) + " keys, the most KME reads";
    out.push_back(*x);
    if (s.eat(']')) return "";
    if (!s.eat(',')) return "expected ',' or ']' " + s.where();
    if (s.eat(']')) return "";
  }
}

// "[3, dt, da]" -> the handle; "" or what is wrong
std::string parse_handle(Scanner& s, Handle& h, PyLists& lists, int line) {
  std::optional<double> type, dt, da;
  if (!s.eat('[') || !(type = s.number()) || !s.eat(',') || !(dt = s.number()) || !s.eat(',') || !(da = s.number()) ||
      !s.eat(']'))
    return "expected a handle [type, dtime, dangle] " + s.where();
  if (*type != 3.0 && lists.other_types++ == 0) lists.other_type_line = line;
  h = {*dt, *da};
  return "";
}

// "[a, [a, [3, dt, da], [3, dt, da]], ...]" -> the keys; "" or what is wrong
std::string parse_keys(Scanner& s, std::vector<Key>& out, PyLists& lists, int line) {
  if (!s.eat('[')) return "expected '[' " + s.where();
  if (s.eat(']')) return "";
  while (true) {
    if (++lists.numbers > 2 * kMaxKeys) return "more than " + std::to_string(kMaxKeys) + " keys, the most KME reads";
    Key k;
    k.line = line;
    std::optional<double> angle;
    if (s.eat('[')) {
      if (!(angle = s.number()) || !s.eat(','))
        return "expected a key [angle, [type, dtime, dangle], [...]] " + s.where();
      if (auto e = parse_handle(s, k.in, lists, line); !e.empty()) return e;
      if (!s.eat(',')) return "expected ',' before the second handle " + s.where();
      if (auto e = parse_handle(s, k.out, lists, line); !e.empty()) return e;
      if (!s.eat(']')) return "expected ']' after a key's two handles " + s.where();
      k.in_side = k.out_side = Side::given;
    } else if (!(angle = s.number())) {
      return "expected an angle or a key [angle, [type, dtime, dangle], [type, dtime, dangle]] " + s.where();
    }
    k.value = *angle;
    out.push_back(k);
    if (s.eat(']')) return "";
    if (!s.eat(',')) return "expected ',' or ']' " + s.where();
    if (s.eat(']')) return "";
  }
}

// X.append(...) of one of the three lists, its entry added (not ok when wrong); "" or what is wrong
std::string parse_append(Scanner& s, std::string_view list, PyLists& lists, int line) {
  std::string error;
  bool* ok = nullptr;
  if (list == "names") {
    lists.names.push_back({"", line, true});
    ok = &lists.names.back().ok;
    s.skip();
    const std::string_view rest = s.rest();
    const char quote = rest.empty() ? '\0' : rest.front();
    const std::size_t end = quote == '"' || quote == '\'' ? rest.find(quote, 1) : std::string_view::npos;
    if (end == std::string_view::npos || end == 1) {
      error = "expected a joint name in quotes " + s.where();
    } else {
      lists.names.back().value = std::string(rest.substr(1, end - 1));
      s = Scanner(rest.substr(end + 1));
    }
  } else if (list == "times") {
    lists.times.push_back({{}, line, true});
    ok = &lists.times.back().ok;
    error = parse_times(s, lists.times.back().value, lists);
  } else {
    lists.keys.push_back({{}, line, true});
    ok = &lists.keys.back().ok;
    error = parse_keys(s, lists.keys.back().value, lists, line);
  }
  if (error.empty() && (!s.eat(')') || !s.at_end())) error = "expected ')' and the end of the line " + s.where();
  *ok = error.empty();
  return error;
}

// lines of the export KME has no use for: the imports, the proxy and its call, try/except, and
// the DAInamite course's def/return around the lists
bool ignored_line(std::string_view t) {
  for (std::string_view start : {"from ", "import ", "try:", "except", "print", "pass", "def ", "return"})
    if (t.starts_with(start)) return true;
  return t.find("ALProxy(") != std::string_view::npos || t.find(".angleInterpolation") != std::string_view::npos;
}

// the text before a comment ('#' outside quotes), and how many brackets it leaves open
std::string_view code_of(std::string_view line, int& open) {
  char quote = 0;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quote) {
      if (c == quote) quote = 0;
    } else if (c == '"' || c == '\'') {
      quote = c;
    } else if (c == '#') {
      return line.substr(0, i);
    } else if (c == '(' || c == '[') {
      ++open;
    } else if (c == ')' || c == ']') {
      --open;
    }
  }
  return line;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

// one statement (the lines of a bracket left open joined): what it adds to the lists
void read_statement(std::string_view text, int line, PyLists& lists, const std::string& file, Diagnostics& diags,
                    Errors& error) {
  const std::string_view t = trim(text);
  if (t.empty() || ignored_line(t)) return;
  for (std::string_view list : {"names", "times", "keys"}) {
    Scanner s(t);
    if (!s.eat(list) || s.word_goes_on()) continue;
    if (s.eat('=')) {
      if (!(s.eat("list()") || (s.eat('[') && s.eat(']'))) || !s.at_end()) break;
      const bool had = list == "names"   ? !lists.names.empty()
                       : list == "times" ? !lists.times.empty()
                                         : !lists.keys.empty();
      if (had)
        diags.warn(file, line,
                   std::string(list) + " is made anew: Python forgets what was appended before; KME reads it all");
      return;
    }
    if (!s.eat(".append") || !s.eat('(')) break;
    if (auto fault = parse_append(s, list, lists, line); !fault.empty())
      error(line, std::string(list) + ".append: " + fault +
                      (lists.too_many() ? "; the rest of the file is not read" : "; this joint is skipped"));
    return;
  }
  diags.warn(file, line,
             "'" + excerpt(t) + "' is not a line of a Choregraphe export (names, times or keys .append); ignored",
             "choregraphe-py other", "lines that are not part of a Choregraphe export, ignored");
}

// joint i's three lists -> its track; false when they do not make one (said, unless said already)
bool make_track(const PyLists& lists, std::size_t i, Errors& error, Track& track) {
  const auto& name = lists.names[i];
  const auto& times = lists.times[i];
  const auto& keys = lists.keys[i];
  if (!name.ok || !times.ok || !keys.ok) return false;
  const std::string who = excerpt(name.value) + " (names.append at line " + std::to_string(name.line) + ")";
  if (times.value.size() != keys.value.size() || keys.value.empty()) {
    error(keys.line, who + ": " + std::to_string(times.value.size()) + " times (line " + std::to_string(times.line) +
                         ") and " + std::to_string(keys.value.size()) +
                         " keys; each key needs its time; joint skipped");
    return false;
  }
  track.joint = name.value;
  track.line = name.line;
  track.keys = keys.value;
  for (std::size_t k = 0; k < track.keys.size(); ++k) {
    Key& key = track.keys[k];
    key.time = times.value[k];
    const std::string which = who + ": key " + std::to_string(k + 1) + ": ";
    if (!plausible(key.time) || key.time < 0 || (k > 0 && key.time - track.keys[k - 1].time <= kMerge)) {
      error(times.line, which + "time " + format_double(key.time) + " s is not " +
                            (k > 0 ? "after the one before (" + format_double(track.keys[k - 1].time) + " s)"
                                   : std::string("a time from the start")) +
                            "; times increase, in seconds from the start; joint skipped");
      return false;
    }
    if (!plausible(key.value) || !plausible(key.in.dt) || !plausible(key.in.dvalue) || !plausible(key.out.dt) ||
        !plausible(key.out.dvalue)) {
      error(keys.line, which + "an angle or handle is not a number of at most 1e6; joint skipped");
      return false;
    }
  }
  return true;
}

// the lists -> one track per joint; none (said) when they do not pair up
std::vector<Track> tracks_of(const PyLists& lists, const std::string& file, Diagnostics& diags, Errors& error) {
  if (lists.names.empty()) {
    if (!diags.has_errors())
      diags.error(file, 0, "no names.append(\"JOINT\") lines: is this a Choregraphe Python export?");
    return {};
  }
  // the three lists pair up by place, as ALMotion takes them
  const std::size_t count = std::min({lists.names.size(), lists.times.size(), lists.keys.size()});
  if (lists.names.size() != count || lists.times.size() != count || lists.keys.size() != count) {
    const int at = count < lists.names.size()   ? lists.names[count].line
                   : count < lists.times.size() ? lists.times[count].line
                                                : lists.keys[count].line;
    diags.error(file, at,
                std::to_string(lists.names.size()) + " names, " + std::to_string(lists.times.size()) + " times and " +
                    std::to_string(lists.keys.size()) +
                    " keys lists: each joint needs one names.append, one times.append and one keys.append, "
                    "and joint " +
                    std::to_string(count + 1) + " lacks one, so they do not pair up; not read");
    return {};
  }
  if (lists.other_types > 0)
    diags.warn(file, lists.other_type_line,
               std::to_string(lists.other_types) + " handle" + (lists.other_types > 1 ? "s have" : " has") +
                   " a type other than 3 (Choregraphe's); read as the Bezier handle [dtime, dangle] given");
  std::vector<Track> tracks;
  std::unordered_map<std::string, int> named;  // joint -> the line of its names.append
  for (std::size_t i = 0; i < count; ++i) {
    Track track;
    if (!make_track(lists, i, error, track)) continue;
    if (const auto [twin, first] = named.emplace(track.joint, track.line); !first) {
      error(track.line, excerpt(track.joint) + " again (first at line " + std::to_string(twin->second) +
                            "); each joint has one list of keys; this one skipped");
      continue;
    }
    resolve_tangents(track.keys);
    tracks.push_back(std::move(track));
  }
  return tracks;
}

MotionReadResult read_python(std::string_view text, const std::string& file, const RobotDescription* robot,
                             const MotionReadOptions&) {
  MotionReadResult result;
  auto& diags = result.diagnostics;
  if (text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3);
  PyLists lists;
  Errors error(file, diags);
  LineCursor lines(text);
  TextLine line;
  std::string statement;  // a statement over several lines (a bracket left open), joined
  int open = 0, first = 0;
  while (!lists.too_many() && lines.next(line)) {
    if (!is_text(line.text)) {
      error(line.number, "not a text line; skipped");
      continue;
    }
    const std::string_view code = code_of(line.text, open);
    if (open <= 0 && statement.empty()) {
      read_statement(code, line.number, lists, file, diags, error);
    } else {
      if (statement.empty()) first = line.number;
      statement.append(code).push_back(' ');
      if (open <= 0) {
        read_statement(statement, first, lists, file, diags, error);
        statement.clear();
      }
    }
    open = std::max(open, 0);
  }
  if (!statement.empty() && !lists.too_many())
    diags.error(file, first, "a bracket opened here is never closed; the statement is not read");
  auto tracks = lists.too_many() ? std::vector<Track>{} : tracks_of(lists, file, diags, error);
  lists = {};
  error.finish();
  if (!tracks.empty()) build_motion(std::move(tracks), file, robot, {"the joints of its names.append lines"}, result);
  return result;
}

// ---- the timeline: .xar, .anim, .qianim ------------------------------------------------------

// one timeline of a file: its curves and where its frame rate and range are said
struct Timeline {
  pugi::xml_node curves;  // <ActuatorList> (xar, anim) or <Animation> (qianim)
  pugi::xml_node clock;   // the element with fps, start_frame, end_frame
  std::string label;      // the box's name (xar), "animation" otherwise
};

// the frame rate and the range Choregraphe plays (a .qianim: each curve its own rate, from frame 0)
struct Clock {
  double fps = 25;
  long long start = 0;
  std::optional<double> end;  // s after the start: where the timeline stops
};

// the rate every curve of a .qianim has, 0 when they differ (poses are then named by number)
double shared_rate(pugi::xml_node curves) {
  std::optional<double> rate;
  for (auto c : curves.children("ActuatorCurve")) {
    const auto f = parse_double(c.attribute("fps").value());
    if (!f || (rate && *rate != *f)) return 0;
    rate = f;
  }
  return rate.value_or(0);
}

class TimelineReader {
 public:
  TimelineReader(std::string_view text, const std::string& file, Diagnostics& diags)
      : text_(text), file_(file), diags_(diags), error_(file, diags) {
    for (std::size_t i = text.find('\n'); i != std::string_view::npos; i = text.find('\n', i + 1))
      newlines_.push_back(i);
  }
  void read(const RobotDescription* robot, const MotionReadOptions& options, MotionReadResult& result);

 private:
  int line_at(std::ptrdiff_t offset) const {
    if (offset < 0) return 0;
    return 1 + static_cast<int>(std::lower_bound(newlines_.begin(), newlines_.end(), static_cast<std::size_t>(offset)) -
                                newlines_.begin());
  }
  int line_of(pugi::xml_node node) const { return line_at(node.offset_debug()); }
  std::vector<Timeline> find_timelines(pugi::xml_node root);
  std::optional<std::size_t> choose(const std::vector<Timeline>& timelines, const std::string& wanted);
  std::optional<Clock> clock_of(pugi::xml_node clock);
  std::vector<Track> read_tracks(pugi::xml_node curves, const Clock& clock);
  std::optional<Track> read_curve(pugi::xml_node curve, const Clock& clock);
  std::optional<double> unit_scale(pugi::xml_node curve, const std::string& joint);
  bool read_key(pugi::xml_node node, const Clock& clock, double scale, Key& key);
  void keep_played(Track& track, const Clock& clock);
  void say_left_out(const Clock& clock);

  std::string_view text_;
  const std::string& file_;
  Diagnostics& diags_;
  Errors error_;  // of a key or a curve
  std::vector<std::size_t> newlines_;
  bool qianim_ = false;
  // what is left out, said once each: how many, and the line of the first
  std::vector<std::string> muted_;
  int muted_line_ = 0, constants_ = 0, constant_line_ = 0, duplicates_ = 0, duplicate_line_ = 0;
  int before_start_ = 0, before_line_ = 0, after_end_ = 0, after_line_ = 0;
};

// the timelines with curves, in file order (iteratively: a file nested a million deep is no risk)
std::vector<Timeline> TimelineReader::find_timelines(pugi::xml_node root) {
  std::vector<Timeline> found;
  if (qianim_) {
    if (root.child("ActuatorCurve")) found.push_back({root, root, "animation"});
    return found;
  }
  struct Walker : pugi::xml_tree_walker {
    std::vector<pugi::xml_node> lists;
    bool for_each(pugi::xml_node& node) override {
      if (std::string_view(node.name()) == "ActuatorList" && node.child("ActuatorCurve")) lists.push_back(node);
      return true;
    }
  } walker;
  root.traverse(walker);
  for (auto list : walker.lists) {
    std::string label = std::string_view(root.name()) == "Animation" ? "animation" : "";
    // its box: two levels up in Choregraphe's files (Box > Timeline > ActuatorList); a few more
    // are looked at, never a hostile file's million
    auto up = list.parent();
    for (int level = 0; up && label.empty() && level < 8; ++level, up = up.parent())
      if (std::string_view(up.name()) == "Box") label = up.attribute("name").value();
    if (label.empty()) label = "timeline " + std::to_string(found.size() + 1);
    found.push_back({list, list.parent(), label});
  }
  // a name said before (Choregraphe names every new box "Timeline") gets its number
  std::unordered_map<std::string, int> said;
  for (std::size_t i = 0; i < found.size(); ++i)
    if (said[found[i].label]++ > 0) found[i].label += " (" + std::to_string(i + 1) + ")";
  return found;
}

// the timeline `wanted` names (its label or its number from 1), else the only one; nullopt (said)
std::optional<std::size_t> TimelineReader::choose(const std::vector<Timeline>& timelines, const std::string& wanted) {
  if (timelines.size() == 1 && wanted.empty()) return 0;
  const auto named =
      std::find_if(timelines.begin(), timelines.end(), [&](const Timeline& t) { return t.label == wanted; });
  if (!wanted.empty() && named != timelines.end()) return static_cast<std::size_t>(named - timelines.begin());
  if (const auto number = parse_integer(wanted, 1, static_cast<long long>(timelines.size())))
    return static_cast<std::size_t>(*number - 1);
  std::string list;
  for (std::size_t i = 0; i < timelines.size() && i < 20; ++i) list += (i ? ", " : "") + timelines[i].label;
  diags_.error(file_, 0,
               (wanted.empty() ? "this file holds " : "no timeline '" + excerpt(wanted) + "'; the file holds ") +
                   std::to_string(timelines.size()) + " timeline" + (timelines.size() > 1 ? "s" : "") +
                   " with motion: " + list + (timelines.size() > 20 ? ", ..." : "") +
                   "; say which with --motion NAME (or its number from 1)");
  return std::nullopt;
}

// fps, start_frame and end_frame of a <Timeline> or an .anim's <Animation>; nullopt (said) when
// they are not numbers or Choregraphe plays nothing
std::optional<Clock> TimelineReader::clock_of(pugi::xml_node clock) {
  if (qianim_) return Clock{};
  const auto rate = parse_integer(clock.attribute("fps").as_string("25"), 1, 100000);
  const auto from = parse_integer(clock.attribute("start_frame").as_string("0"), -1000000000, 1000000000);
  const auto to = parse_integer(clock.attribute("end_frame").as_string("-1"), -1000000000, 1000000000);
  if (!rate || !from || !to) {
    diags_.error(file_, line_of(clock),
                 "<" + std::string(clock.name()) +
                     ">: fps (1 to 100000), start_frame and end_frame are whole numbers; not read");
    return std::nullopt;
  }
  if (*to >= 1 && *to <= *from) {
    diags_.error(file_, line_of(clock),
                 "end_frame " + std::to_string(*to) + " is not after start_frame " + std::to_string(*from) +
                     ": Choregraphe plays nothing of it");
    return std::nullopt;
  }
  // end_frame -1 (or 0): to the last key
  return Clock{double(*rate), *from,
               *to >= 1 ? std::optional<double>(double(*to - *from) / double(*rate)) : std::nullopt};
}

// the unit's factor to KME's: degrees to rad; percent (hands 0..1), radian, dimensionless and
// meter as they are; nullopt (said) for a .qianim unit libalmath refuses
std::optional<double> TimelineReader::unit_scale(pugi::xml_node curve, const std::string& joint) {
  const std::string_view unit = curve.attribute("unit").value();
  const bool hand = joint == "LHand" || joint == "RHand";
  if (qianim_) {
    if (unit == "degree") return kDegree;
    if (unit == "radian" || unit == "dimensionless" || unit == "meter") return 1.0;
    error_(line_of(curve),
           joint + ": unit '" + excerpt(unit) + "' is not degree, radian, dimensionless or meter; curve skipped");
    return std::nullopt;
  }
  if (unit == "1") return 1.0;
  if (unit == "0") return kDegree;
  if (unit != "None" && !unit.empty())
    diags_.warn(file_, line_of(curve),
                joint + ": unit '" + excerpt(unit) +
                    "' is neither 0 (degree) nor 1 (percent); "
                    "read as Choregraphe reads it: degrees, a hand 0..1");
  return hand ? 1.0 : kDegree;
}

// one <Key>: frame, value and tangents; false (said) when it is not one Choregraphe plays
bool TimelineReader::read_key(pugi::xml_node node, const Clock& clock, double scale, Key& key) {
  key.line = line_of(node);
  const double fps = clock.fps;
  const auto start = double(clock.start);
  const auto frame = parse_double(node.attribute("frame").value());
  const auto value = parse_double(node.attribute("value").value());
  // a timeline's frames are whole (libqicore keeps them as int); a .qianim's from 0
  if (!frame || (qianim_ ? *frame < 0 : *frame != std::floor(*frame)) || !plausible((*frame - start) / fps)) {
    error_(key.line, std::string("a <Key> needs a frame, ") + (qianim_ ? "a number from 0" : "a whole number") +
                         " within 1e6 s of the start; key skipped");
    return false;
  }
  if (!value || !plausible(*value * scale)) {
    error_(key.line, "a <Key>'s value '" + excerpt(node.attribute("value").value()) +
                         "' is not a number of at most 1e6; key skipped");
    return false;
  }
  key.time = (*frame - start) / fps;
  key.value = *value * scale;
  int count = 0;
  for (auto t : node.children("Tangent")) {
    ++count;
    const std::string_view side = t.attribute("side").value(), type = t.attribute("interpType").value();
    const bool left = side == "left";
    if (!left && side != "right") {
      error_(line_of(t), "a <Tangent>'s side is 'left' or 'right', not '" + excerpt(side) + "'; key skipped");
      return false;
    }
    Side kind = Side::given;
    if (!qianim_ && type == "linear")
      kind = Side::linear;
    else if (!qianim_ && type == "constant")
      kind = Side::constant;
    else if (!qianim_ && type != "bezier") {
      error_(line_of(t), "a <Tangent>'s interpType is bezier, linear or constant, not '" + excerpt(type) +
                             "' (Choregraphe refuses the key); key skipped");
      return false;
    }
    if (kind == Side::constant && constants_++ == 0) constant_line_ = line_of(t);
    Handle h;
    if (kind == Side::given) {
      const auto x = parse_double(t.attribute("abscissaParam").value());
      const auto y = parse_double(t.attribute("ordinateParam").value());
      if (!x || !y || !plausible(*x / fps) || !plausible(*y * scale)) {
        error_(line_of(t),
               "a <Tangent> needs abscissaParam (frames) and ordinateParam, numbers of at most "
               "1e6; key skipped");
        return false;
      }
      h = {*x / fps, *y * scale};
    }
    (left ? key.in : key.out) = h;
    (left ? key.in_side : key.out_side) = kind;
  }
  if (!qianim_ && count != 0 && (count != 2 || key.in_side == Side::automatic || key.out_side == Side::automatic)) {
    error_(key.line,
           "a <Key> has no <Tangent> or two, a left and a right (Choregraphe refuses the key); "
           "key skipped");
    return false;
  }
  return true;
}

// one <ActuatorCurve> -> its track, keys in s from the start and rad; nullopt when muted or
// unreadable (said)
std::optional<Track> TimelineReader::read_curve(pugi::xml_node curve, const Clock& clock) {
  Track track;
  track.joint = curve.attribute("actuator").value();
  track.line = line_of(curve);
  if (track.joint.empty()) {
    error_(track.line, "an <ActuatorCurve> without an actuator (the joint it moves); curve skipped");
    return std::nullopt;
  }
  const std::string_view mute = curve.attribute("mute").value();
  if (mute == "1" || mute == "true") {
    if (muted_.empty()) muted_line_ = track.line;
    muted_.push_back(track.joint);
    return std::nullopt;
  }
  const auto scale = unit_scale(curve, track.joint);
  if (!scale) return std::nullopt;
  for (auto node : curve.children("Key")) {
    Key key;
    if (read_key(node, clock, *scale, key)) track.keys.push_back(key);
  }
  // by frame; a frame said twice is the first one's (Choregraphe keeps one key a frame)
  std::stable_sort(track.keys.begin(), track.keys.end(), [](const Key& a, const Key& b) { return a.time < b.time; });
  const auto twin = std::unique(track.keys.begin(), track.keys.end(), [&](const Key& a, const Key& b) {
    if (b.time - a.time > kMerge) return false;
    if (duplicates_++ == 0) duplicate_line_ = b.line;
    return true;
  });
  track.keys.erase(twin, track.keys.end());
  // the tangents of all its keys, as Choregraphe computes them before it plays a range of them
  resolve_tangents(track.keys);
  keep_played(track, clock);
  if (track.keys.empty()) return std::nullopt;
  return track;
}

// the keys Choregraphe plays: from start_frame on, and to end_frame, where it stops the motion (a
// segment across it is cut there)
void TimelineReader::keep_played(Track& track, const Clock& clock) {
  auto& keys = track.keys;
  const auto first = std::find_if(keys.begin(), keys.end(), [](const Key& k) { return k.time >= -kMerge; });
  if (first != keys.begin() && before_start_++ == 0) before_line_ = keys.front().line;
  keys.erase(keys.begin(), first);
  if (!clock.end) return;
  const double end = *clock.end;
  auto past = std::find_if(keys.begin(), keys.end(), [&](const Key& k) { return k.time > end + kMerge; });
  if (past == keys.end()) return;
  if (after_end_++ == 0) after_line_ = past->line;
  if (past != keys.begin() && past[-1].time < end - kMerge) {
    const double at[] = {end};
    Key cut = cut_segment(past[-1], *past, at).front();
    cut.line = past->line;
    *past++ = cut;
  }
  keys.erase(past, keys.end());
}

// the curves of one timeline, each joint once
std::vector<Track> TimelineReader::read_tracks(pugi::xml_node curves, const Clock& clock) {
  std::vector<Track> tracks;
  std::unordered_map<std::string, int> seen;  // joint -> the line of its curve
  for (auto curve : curves.children("ActuatorCurve")) {
    Clock own = clock;
    if (qianim_) {
      const auto f = parse_double(curve.attribute("fps").value());
      if (!f || !(*f > 0) || *f > 100000) {
        error_(line_of(curve), "an <ActuatorCurve> of a .qianim needs its fps, above 0; curve skipped");
        continue;
      }
      own.fps = *f;
    }
    auto track = read_curve(curve, own);
    if (!track) continue;
    if (const auto [twin, first] = seen.emplace(track->joint, track->line); !first) {
      error_(track->line, excerpt(track->joint) + " has a second curve (the first at line " +
                              std::to_string(twin->second) + "); this one skipped");
      continue;
    }
    tracks.push_back(std::move(*track));
  }
  return tracks;
}

// what Choregraphe does not play, or KME cannot, said once each
void TimelineReader::say_left_out(const Clock& clock) {
  auto count = [](int n, const char* one, const char* many) { return std::to_string(n) + " " + (n > 1 ? many : one); };
  if (!muted_.empty())
    diags_.warn(file_, muted_line_,
                count(int(muted_.size()), "muted curve", "muted curves") + " (" + some_names(muted_) +
                    ") not read, as Choregraphe does not play them");
  if (constants_ > 0)
    diags_.warn(file_, constant_line_,
                count(constants_, "constant tangent", "constant tangents") +
                    ": Choregraphe steps there, KME has no step and eases (a flat handle a third "
                    "of the gap)");
  if (duplicates_ > 0)
    diags_.warn(file_, duplicate_line_,
                count(duplicates_, "key", "keys") + " at a frame its curve has a key at already; the first is read");
  if (before_start_ > 0)
    diags_.warn(file_, before_line_,
                count(before_start_, "curve has", "curves have") + " keys before start_frame " +
                    std::to_string(clock.start) + ": not read, as Choregraphe plays from start_frame");
  if (after_end_ > 0)
    diags_.warn(file_, after_line_,
                count(after_end_, "curve has", "curves have") +
                    " keys after end_frame: cut there, where Choregraphe stops the motion");
}

void TimelineReader::read(const RobotDescription* robot, const MotionReadOptions& options, MotionReadResult& result) {
  pugi::xml_document doc;
  const auto parsed = doc.load_buffer(text_.data(), text_.size(), pugi::parse_default, pugi::encoding_auto);
  if (!parsed) {
    diags_.error(file_, line_at(parsed.offset),
                 std::string("not well-formed XML: ") + parsed.description() +
                     "; is this a Choregraphe .xar, .anim or .qianim file?");
    return;
  }
  const pugi::xml_node root = doc.document_element();
  const std::string_view root_name = root.name(), version = root.attribute("typeVersion").value();
  qianim_ = root_name == "Animation" && root.attribute("typeVersion");
  if (qianim_ && version != "2.0") {
    diags_.error(file_, line_of(root),
                 "a .qianim animation of typeVersion '" + excerpt(version) + "': KME reads 2.0, the one QiSDK plays");
    return;
  }
  if (root_name != "ChoregrapheProject" && root_name != "Animation")
    diags_.warn(file_, line_of(root),
                "the root element is <" + excerpt(root_name) +
                    ">, not <ChoregrapheProject> (.xar) or <Animation> (.anim, .qianim); "
                    "its timelines are read");
  const auto timelines = find_timelines(root);
  for (const auto& t : timelines) result.motions_in_file.push_back(t.label);
  if (timelines.empty()) {
    diags_.error(file_, line_of(root),
                 "no timeline with motion: no <ActuatorCurve> in an <ActuatorList>" +
                     std::string(qianim_ ? " (a .qianim has them under <Animation>)" : ""));
    return;
  }
  const auto chosen = choose(timelines, options.motion);
  if (!chosen) return;
  const Timeline& t = timelines[*chosen];
  const auto clock = clock_of(t.clock);
  if (!clock) return;
  auto tracks = read_tracks(t.curves, *clock);
  error_.finish();
  say_left_out(*clock);
  const Shape shape{"the joints of its curves", qianim_ ? shared_rate(t.curves) : clock->fps, clock->start};
  build_motion(std::move(tracks), file_, robot, shape, result);
}

MotionReadResult read_timeline(std::string_view bytes, const std::string& file, const RobotDescription* robot,
                               const MotionReadOptions& options) {
  MotionReadResult result;
  TimelineReader reader(bytes, file, result.diagnostics);
  reader.read(robot, options, result);
  return result;
}

MotionFormatInfo info_of(std::string name, std::vector<std::string> extensions, std::string title, std::string loses) {
  MotionFormatInfo info;
  info.name = std::move(name);
  info.extensions = std::move(extensions);
  info.title = std::move(title);
  info.robots = "NAO (NAOqi joint names: the bundled Nao that has them; hands 0..1; Pepper's joints with --robot)";
  info.loses = std::move(loses);
  info.holds.partial_poses = true;
  info.holds.handles = true;
  info.holds.kinds = {Interpolation::bezier};
  return info;
}

}  // namespace

void register_choregraphe(MotionFormatRegistry& registry) {
  const std::string sparse = "keys are per joint: KME poses at the union of their times";
  registry.add(std::make_unique<SimpleCodec>(
      info_of("choregraphe-py", {".py"}, "Choregraphe Python export", "read only; " + sparse), read_python));
  auto timeline = info_of("choregraphe", {".xar", ".anim"}, "Choregraphe timeline",
                          "read only; " + sparse +
                              "; constant tangents (steps) ease; muted curves, behaviour layers "
                              "and labels are not read");
  timeline.aliases = {"xar"};
  timeline.holds_many = true;
  registry.add(std::make_unique<SimpleCodec>(std::move(timeline), read_timeline));
  registry.add(std::make_unique<SimpleCodec>(info_of("qianim", {".qianim"}, "Choregraphe animation (qianim)",
                                                     "read only; " + sparse + "; labels are not read"),
                                             read_timeline));
}

}  // namespace kme::detail
