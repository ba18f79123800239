// B-Human keyframeMotionEngine.cfg (read only): the KeyframeMotionEngine's motions of B-Human's code
// releases 2021 on (their get-ups from the front and back, sitting down, the keeper's jumps).
// What B-Human's streaming reader takes (docs/formats.md "B-Human keyframe motions"):
//  - `name = value;` entries; a value is a word (a number, with an optional deg, rad or pi
//    suffix: a bare number is radians; or a name), a record `{ name = value; ... }` or an array
//    `[value, value, ...]`; `//` and `/* */` are comments;
//  - `motions`: per motion, `keyframes`, the list of the blocks it plays in turn;
//  - `keyframeBlock`: per block, `keyframes` (each: `duration` in ms, `interpolationType`, `angles`
//    = {head = [yaw, pitch]; positions = {leftArm, rightArm = [ShoulderPitch, ShoulderRoll,
//    ElbowYaw, ElbowRoll, WristYaw, Hand]; leftLeg, rightLeg = [HipYawPitch, HipRoll, HipPitch,
//    KneePitch, AnklePitch, AnkleRoll]}}) and the block's `interpolationType`.
// KME reads one motion (--motion NAME; the file holds many) as the keyframes of its blocks in turn:
// each a pose of its duration, Linear as linear, SinusMinToMax as sine (the same curve), and
// SinusZeroToMax (an ease-out, no KME kind) as sine, said. 20000 (ignore: the value before) leaves
// a joint unset; 10000 (off) too, said. What KME cannot keep (balancing, branches, wait
// conditions, stiffness, the Cartesian poses) is said once each. A file without `motions` has
// its blocks as its motions. RHipYawPitch is LHipYawPitch's motor, as B-Human sends it.
#include <array>
#include <cmath>
#include <map>
#include <memory>
#include <numbers>
#include <unordered_map>

#include "formats_internal.hpp"
#include "kme/numbers.hpp"

namespace kme::detail {

namespace {

constexpr int kMaxDepth = 64;                 // records and arrays nested deeper are refused
constexpr double kIgnore = 20000, kOff = 10000;  // JointAngles::ignore and ::off
constexpr double kMaxDuration = 3600e3;       // ms: KME's longest transition

// ---- the streaming syntax -------------------------------------------------------------------

struct Field;
struct Value {
  enum class Kind { word, record, array } kind = Kind::word;
  std::string word;
  int line = 0;
  std::vector<Field> fields;  // a record's, in file order
  std::vector<Value> items;   // an array's
  const Value* field(std::string_view name) const;
};
struct Field {
  std::string name;
  Value value;
};
const Value* Value::field(std::string_view name) const {
  for (const Field& f : fields)
    if (f.name == name) return &f.value;
  return nullptr;
}

class Parser {
 public:
  Parser(std::string_view text, const std::string& file, Diagnostics& diags) : text_(text), file_(file), diags_(diags) {}

  // the top level: entries up to the end
  std::optional<Value> file() {
    Value top;
    top.kind = Value::Kind::record;
    top.line = 1;
    if (!entries(top, 0, false)) return std::nullopt;
    return top;
  }

 private:
  bool fail(const std::string& what) {
    diags_.error(file_, line_, what);
    return false;
  }
  void skip() {
    // blanks and comments
    while (pos_ < text_.size()) {
      const char c = text_[pos_];
      if (c == '\n') {
        ++line_;
        ++pos_;
      } else if (c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v' || c == '\0') {
        ++pos_;
      } else if (text_.compare(pos_, 2, "//") == 0) {
        while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
      } else if (text_.compare(pos_, 2, "/*") == 0) {
        pos_ += 2;
        while (pos_ < text_.size() && text_.compare(pos_, 2, "*/") != 0) line_ += text_[pos_++] == '\n';
        pos_ = std::min(text_.size(), pos_ + 2);
      } else {
        return;
      }
    }
  }
  bool at_end() {
    skip();
    return pos_ >= text_.size();
  }
  char peek() {
    skip();
    return pos_ < text_.size() ? text_[pos_] : '\0';
  }
  static bool word_char(char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '.' || c == '-' ||
           c == '+';
  }
  std::optional<std::string> word() {
    skip();
    const std::size_t from = pos_;
    if (pos_ < text_.size() && text_[pos_] == '"') {  // a quoted string
      ++pos_;
      while (pos_ < text_.size() && text_[pos_] != '"' && text_[pos_] != '\n') ++pos_;
      if (pos_ >= text_.size() || text_[pos_] != '"') {
        fail("a string without its closing quote");
        return std::nullopt;
      }
      ++pos_;
      return std::string(text_.substr(from + 1, pos_ - from - 2));
    }
    while (pos_ < text_.size() && word_char(text_[pos_])) ++pos_;
    if (pos_ == from) {
      const char c = pos_ < text_.size() ? text_[pos_] : '\0';
      fail(c ? "unexpected '" + std::string(1, c) + "' (expected a name, a number, '{' or '[')"
             : "the file ends where a value should be");
      return std::nullopt;
    }
    return std::string(text_.substr(from, pos_ - from));
  }
  // `name = value;` up to '}' (inner) or the end (top level)
  bool entries(Value& record, int depth, bool inner) {
    for (;;) {
      const char c = peek();
      if (inner && c == '}') {
        ++pos_;
        return true;
      }
      if (!inner && at_end()) return true;
      if (inner && at_end()) return fail("the file ends inside a record ('}' missing)");
      const int line = line_;
      auto name = word();
      if (!name) return false;
      if (peek() != '=') return fail("'" + excerpt(*name) + "' is not followed by '='");
      ++pos_;
      Value v;
      if (!value(v, depth)) return false;
      if (peek() == ';') ++pos_;
      v.line = v.line ? v.line : line;
      record.fields.push_back(Field{std::move(*name), std::move(v)});
    }
  }
  bool value(Value& v, int depth) {
    if (depth >= kMaxDepth) return fail("records and arrays nested more than 64 deep");
    const char c = peek();
    v.line = line_;
    if (c == '{') {
      ++pos_;
      v.kind = Value::Kind::record;
      return entries(v, depth + 1, true);
    }
    if (c == '[') {
      ++pos_;
      v.kind = Value::Kind::array;
      if (peek() == ']') {
        ++pos_;
        return true;
      }
      for (;;) {
        Value item;
        if (!value(item, depth + 1)) return false;
        v.items.push_back(std::move(item));
        const char next = peek();
        ++pos_;
        if (next == ']') return true;
        if (next != ',') return fail(next ? "expected ',' or ']' in an array, not '" + std::string(1, next) + "'"
                                          : "the file ends inside an array (']' missing)");
        // a comma before the closing bracket, as B-Human's grammar allows
        if (peek() == ']') {
          ++pos_;
          return true;
        }
      }
    }
    auto w = word();
    if (!w) return false;
    v.kind = Value::Kind::word;
    v.word = std::move(*w);
    return true;
  }

  std::string_view text_;
  const std::string& file_;
  Diagnostics& diags_;
  std::size_t pos_ = 0;
  int line_ = 1;
};

// ---- angles ---------------------------------------------------------------------------------

// a number with B-Human's optional unit: deg, rad or pi (times pi); a bare number is radians
std::optional<double> angle_of(const std::string& word) {
  std::string_view w = word;
  double scale = 1;
  if (w.ends_with("deg")) {
    scale = std::numbers::pi / 180;
    w.remove_suffix(3);
  } else if (w.ends_with("rad")) {
    w.remove_suffix(3);
  } else if (w.ends_with("pi")) {
    scale = std::numbers::pi;
    w.remove_suffix(2);
  }
  const auto v = parse_double(w);
  if (!v || !std::isfinite(*v)) return std::nullopt;
  if (*v == kIgnore || *v == kOff) return *v;  // the markers as written, not scaled
  return *v * scale;
}

// the limbs' joints, as KME names them (B-Human's Joints.h order)
const std::array<std::array<const char*, 6>, 4> kLimbs = {{
    {"LShoulderPitch", "LShoulderRoll", "LElbowYaw", "LElbowRoll", "LWristYaw", "LHand"},
    {"RShoulderPitch", "RShoulderRoll", "RElbowYaw", "RElbowRoll", "RWristYaw", "RHand"},
    {"LHipYawPitch", "LHipRoll", "LHipPitch", "LKneePitch", "LAnklePitch", "LAnkleRoll"},
    {"RHipYawPitch", "RHipRoll", "RHipPitch", "RKneePitch", "RAnklePitch", "RAnkleRoll"},
}};
const std::array<const char*, 4> kLimbNames = {"leftArm", "rightArm", "leftLeg", "rightLeg"};

// ---- one motion -----------------------------------------------------------------------------

class MotionBuilder {
 public:
  MotionBuilder(MotionReadResult& result, const std::string& file, const RobotDescription& robot)
      : result_(result), diags_(result.diagnostics), file_(file), robot_(robot) {
    motion_.robot = robot.name;
    motion_.joints = robot.joint_names();
  }

  // blocks: keyframeBlock's records by name
  bool block(const std::string& name, const std::unordered_map<std::string_view, const Value*>& blocks, int line) {
    const auto found = blocks.find(name);
    const Value* b = found == blocks.end() ? nullptr : found->second;
    if (!b || b->kind != Value::Kind::record) {
      diags_.error(file_, line, "no keyframe block '" + excerpt(name) + "' in keyframeBlock");
      return false;
    }
    const std::string kind = word_of(b->field("interpolationType"), "Linear");
    if (const Value* s = b->field("baseLimbStiffness"); s && s->kind == Value::Kind::array && !s->items.empty())
      stiffness_ = stiffness_ ? stiffness_ : s->line;
    if (const Value* ks = b->field("keyframes"); ks && ks->kind == Value::Kind::array) {
      for (const Value& k : ks->items)
        if (!keyframe(name, k, kind)) return false;
    }
    return true;
  }

  void said_once(int line, int& first, int& count) {
    if (!first) first = line;
    ++count;
  }

  void finish(const std::string& motion_name) {
    warn(branches_, branch_count_, "keyframe branches (keyframeBranches) not kept: KME plays the keyframes in turn");
    warn(waits_, wait_count_, "wait conditions (waitConditions) not kept: each keyframe lasts its duration");
    warn(balance_, balance_count_,
         "balancing (balanceWithJoints, goalCom) not kept: B-Human balances the robot on its joints during these "
         "keyframes, KME plays the angles as they are");
    warn(compensation_, compensation_count_, "joint compensation (jointCompensation) not kept");
    warn(poses_, poses_count_, "Cartesian poses (robotPoses) not kept: only the joint angles are read");
    warn(breakup_, breakup_count_,
         "torso ranges (torsoAngleBreakUpStart, torsoAngleBreakUpEnd) not kept: B-Human abandons the try when the "
         "torso leaves them, KME plays on");
    warn(zero_to_max_, zero_to_max_count_,
         "keyframes with SinusZeroToMax (an ease-out only, which KME has no kind for) played as sine (ease in and "
         "out): the same poses at the same times, a different way between them");
    warn(off_, off_count_,
         "joint values 10000 (off: the joint unstiffened) left unset: KME has no per-pose off, so such a joint holds "
         "where it is, stiff");
    if (stiffness_)
      diags_.warn(file_, stiffness_, "stiffness (baseLimbStiffness, singleMotorStiffnessChange) not kept: KME plays at "
                                     "the stiffness the editor or kme-server sets");
    if (hyp_differs_)
      diags_.warn(file_, hyp_differs_, "rightLeg's HipYawPitch differs from leftLeg's: one motor drives both, and B-Human "
                                       "sends only the left one; KME keeps that one");
    std::string dropped;
    for (const auto& limb : kLimbs)
      for (const char* j : limb)
        if (robot_.index_of(j) < 0 && !(std::string_view(j) == "RHipYawPitch" && robot_.index_of("LHipYawPitch") >= 0))
          dropped += (dropped.empty() ? "" : ", ") + std::string(j);
    for (const char* j : {"HeadYaw", "HeadPitch"})
      if (robot_.index_of(j) < 0) dropped += (dropped.empty() ? "" : ", ") + std::string(j);
    if (!dropped.empty()) diags_.warn(file_, 0, "robot " + robot_.name + " has no " + dropped + ": those values are not kept");
    if (motion_.poses.empty()) {
      diags_.error(file_, 0, "motion '" + excerpt(motion_name) + "' has no keyframes");
      return;
    }
    result_.motion = std::move(motion_);
  }

 private:
  static std::string word_of(const Value* v, const std::string& fallback) {
    return v && v->kind == Value::Kind::word ? v->word : fallback;
  }
  static bool non_empty(const Value* v) {
    if (!v) return false;
    if (v->kind == Value::Kind::array) return !v->items.empty();
    if (v->kind == Value::Kind::record)
      for (const Field& f : v->fields)
        if (non_empty(&f.value)) return true;
    return false;
  }
  void warn(int line, int count, const std::string& what) {
    if (count) diags_.warn(file_, line, std::to_string(count) + (count == 1 ? " keyframe: " : " keyframes: ") + what);
  }
  void set(Pose& pose, const char* joint, const Value& v, int& hyp_line) {
    const auto a = v.kind == Value::Kind::word ? angle_of(v.word) : std::nullopt;
    if (!a) {
      diags_.error(file_, v.line, "'" + excerpt(v.word) + "' is not an angle (a number, with deg, rad or pi)");
      return;
    }
    if (*a == kIgnore) return;
    if (*a == kOff) {
      said_once(v.line, off_, off_count_);
      return;
    }
    // the right HipYawPitch is the left one's motor: B-Human sends the left one's value
    if (std::string_view(joint) == "RHipYawPitch") {
      const int l = robot_.index_of("LHipYawPitch"), r = robot_.index_of("RHipYawPitch");
      const auto& left = l >= 0 ? pose.values[static_cast<std::size_t>(l)] : std::optional<double>();
      if (left && std::abs(*left - *a) > 1e-9) hyp_line = hyp_line ? hyp_line : v.line;
      if (r >= 0) pose.values[static_cast<std::size_t>(r)] = left ? *left : *a;
      return;
    }
    const int j = robot_.index_of(joint);
    if (j >= 0) pose.values[static_cast<std::size_t>(j)] = *a;
  }
  bool keyframe(const std::string& block, const Value& k, const std::string& block_kind) {
    if (k.kind != Value::Kind::record) {
      diags_.error(file_, k.line, "a keyframe of block '" + excerpt(block) + "' is not a record { ... }");
      return false;
    }
    Pose pose;
    pose.values.resize(robot_.size());
    pose.name = block + " " + std::to_string(++index_in_block_[block]);
    // duration (ms) and kind
    double ms = 2000;
    if (const Value* d = k.field("duration")) {
      const auto v = d->kind == Value::Kind::word ? parse_double(d->word) : std::nullopt;
      if (!v || !std::isfinite(*v) || *v < 0 || *v > kMaxDuration) {
        diags_.error(file_, d->line, "duration '" + excerpt(d->word) + "' is not a time in ms from 0 to 3600000");
        return false;
      }
      ms = *v;
    }
    pose.time = ms / 1000;
    std::string kind = word_of(k.field("interpolationType"), "Default");
    if (kind == "Default") kind = block_kind;
    if (kind == "Linear") pose.interpolation = Interpolation::linear;
    else if (kind == "SinusMinToMax") pose.interpolation = Interpolation::sine;
    else if (kind == "SinusZeroToMax") {
      pose.interpolation = Interpolation::sine;
      said_once(k.line, zero_to_max_, zero_to_max_count_);
    } else {
      diags_.error(file_, k.field("interpolationType") ? k.field("interpolationType")->line : k.line,
                   "interpolationType '" + excerpt(kind) + "' (B-Human has Linear, SinusMinToMax, SinusZeroToMax, Default)");
      return false;
    }
    // what KME does not keep
    if (non_empty(k.field("keyframeBranches"))) said_once(k.line, branches_, branch_count_);
    if (non_empty(k.field("waitConditions"))) said_once(k.line, waits_, wait_count_);
    if (non_empty(k.field("balanceWithJoints"))) said_once(k.line, balance_, balance_count_);
    if (non_empty(k.field("jointCompensation"))) said_once(k.line, compensation_, compensation_count_);
    if (non_empty(k.field("robotPoses"))) said_once(k.line, poses_, poses_count_);
    if (non_empty(k.field("singleMotorStiffnessChange"))) stiffness_ = stiffness_ ? stiffness_ : k.line;
    if (k.field("torsoAngleBreakUpStart") || k.field("torsoAngleBreakUpEnd")) said_once(k.line, breakup_, breakup_count_);
    // the angles
    const Value* angles = k.field("angles");
    if (angles && angles->kind == Value::Kind::record) {
      if (const Value* head = angles->field("head"); head && head->kind == Value::Kind::array) {
        const char* names[2] = {"HeadYaw", "HeadPitch"};
        int unused = 0;
        for (std::size_t i = 0; i < head->items.size() && i < 2; ++i) set(pose, names[i], head->items[i], unused);
      }
      if (const Value* positions = angles->field("positions"); positions && positions->kind == Value::Kind::record)
        for (std::size_t l = 0; l < kLimbs.size(); ++l) {
          const Value* limb = positions->field(kLimbNames[l]);
          if (!limb || limb->kind != Value::Kind::array) continue;
          if (limb->items.size() != 6) {
            diags_.error(file_, limb->line, std::string(kLimbNames[l]) + " has " + std::to_string(limb->items.size()) +
                                                " values; B-Human's limbs have 6");
            return false;
          }
          for (std::size_t i = 0; i < 6; ++i) set(pose, kLimbs[l][i], limb->items[i], hyp_differs_);
        }
    }
    if (diags_.has_errors()) return false;
    motion_.poses.push_back(std::move(pose));
    return true;
  }

  MotionReadResult& result_;
  Diagnostics& diags_;
  const std::string& file_;
  const RobotDescription& robot_;
  Motion motion_;
  std::map<std::string, int> index_in_block_;
  int branches_ = 0, branch_count_ = 0, waits_ = 0, wait_count_ = 0, balance_ = 0, balance_count_ = 0;
  int compensation_ = 0, compensation_count_ = 0, poses_ = 0, poses_count_ = 0, zero_to_max_ = 0, zero_to_max_count_ = 0;
  int off_ = 0, off_count_ = 0, stiffness_ = 0, hyp_differs_ = 0, breakup_ = 0, breakup_count_ = 0;
};

MotionReadResult read_keyframes(std::string_view text, const std::string& file, const RobotDescription* robot,
                                const MotionReadOptions& options) {
  MotionReadResult result;
  Diagnostics& diags = result.diagnostics;
  Parser parser(text, file, diags);
  const auto top = parser.file();
  if (!top) return result;
  const Value* blocks = top->field("keyframeBlock");
  if (!blocks || blocks->kind != Value::Kind::record) {
    diags.error(file, 0, "no keyframeBlock record: not a B-Human keyframeMotionEngine.cfg");
    return result;
  }
  // the motions and the blocks each plays; without `motions`, every block is one
  std::vector<std::pair<std::vector<std::string>, int>> played;
  if (const Value* motions = top->field("motions"); motions && motions->kind == Value::Kind::record) {
    for (const Field& m : motions->fields) {
      std::vector<std::string> list;
      if (const Value* ks = m.value.field("keyframes"); ks && ks->kind == Value::Kind::array)
        for (const Value& id : ks->items)
          if (id.kind == Value::Kind::word) list.push_back(id.word);
      result.motions_in_file.push_back(m.name);
      played.emplace_back(std::move(list), m.value.line);
    }
  } else {
    for (const Field& b : blocks->fields) {
      result.motions_in_file.push_back(b.name);
      played.push_back({{b.name}, b.value.line});
    }
  }
  const auto chosen = choose_motion(result.motions_in_file, options.motion, file, diags);
  if (!chosen) return result;
  auto for_robot = bhuman_robot_for(result, file, robot);
  if (!for_robot) return result;
  const std::string& name = result.motions_in_file[*chosen];
  // the blocks by name (a motion may play thousands: no search per block), the first of a name
  std::unordered_map<std::string_view, const Value*> by_name;
  for (const Field& b : blocks->fields) by_name.emplace(b.name, &b.value);
  MotionBuilder builder(result, file, *for_robot);
  for (const std::string& id : played[*chosen].first)
    if (!builder.block(id, by_name, played[*chosen].second)) return result;
  if (const Value* motions = top->field("motions")) {
    const Value* m = motions->field(name);
    const Value* next = m ? m->field("startAsNextPhaseMotion") : nullptr;
    if (next && next->kind == Value::Kind::array && !next->items.empty())
      diags.warn(file, next->line, "motion '" + excerpt(name) + "' goes on to another motion on a condition "
                                   "(startAsNextPhaseMotion): not kept, KME reads this one alone");
    const Value* out = m ? m->field("balanceOut") : nullptr;
    if (out && out->kind == Value::Kind::word && out->word == "true")
      diags.warn(file, out->line, "motion '" + excerpt(name) + "' ends balancing out (balanceOut): not kept, KME ends "
                                  "on the last keyframe as it is");
  }
  if (const Value* tries = top->field("maxTryCounter"); tries && tries->kind == Value::Kind::word) {
    diags.warn(file, tries->line, "maxTryCounter (B-Human tries a get-up again, up to " + excerpt(tries->word) +
                                      " times) not kept: a .kbeh behaviour's retry does that in KME");
  }
  builder.finish(name);
  if (result.motion) result.robot = std::move(for_robot);
  return result;
}

}  // namespace

void register_bhuman_keyframes(MotionFormatRegistry& registry) {
  MotionFormatInfo info;
  info.name = "bhuman-keyframes";
  info.aliases = {"keyframe-motion-engine", "keyframemotionengine"};
  info.extensions = {".cfg"};
  info.title = "B-Human keyframe motions (keyframeMotionEngine.cfg)";
  info.robots = "Nao (nao-academics by default, the 26 joints B-Human drives; nao-v6 and nao-rc read it too)";
  info.loses = "read only; one motion of the file (--motion NAME) as its blocks' keyframes in turn: balancing, branches, "
               "wait conditions, stiffness, Cartesian poses and SinusZeroToMax's ease-out are not kept";
  info.holds_many = true;
  registry.add(std::make_unique<SimpleCodec>(std::move(info), read_keyframes));
}

}  // namespace kme::detail
