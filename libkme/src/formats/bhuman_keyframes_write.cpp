// B-Human keyframeMotionEngine.cfg, written back in place (kme convert --into NAME, the editor's
// Save): a block's ids are enums of B-Human's code, so a fresh file would load nowhere; what a team
// needs is its own file with the edited keyframes where they stand. Each pose of the motion is the
// keyframe it was read from (the blocks the motion plays, in turn); a keyframe's `duration`,
// `interpolationType` and the angles that changed are rewritten in their place, in the unit each
// was written in, and every other byte (phases, conditions, branches, balancing, stiffness,
// comments, the other motions) is kept. A stiffness set in KME that differs from what the file
// gives goes into the keyframe's singleMotorStiffnessChange ("from this keyframe on", B-Human's
// rule and KME's). What it cannot do is refused or said: adding or removing poses (B-Human's blocks
// are shared ids), a block played twice with different edits, kinds B-Human lacks (written as
// SinusMinToMax), a stiffness cleared in KME (B-Human has no "unchanged" to go back to) or between
// B-Human's whole percents (rounded).
#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <numbers>

#include "bhuman_cfg.hpp"
#include "formats_internal.hpp"
#include "kme/numbers.hpp"

namespace kme::detail {

namespace {

using namespace bhuman;

// one replacement of the bytes [begin, end)
struct Edit {
  std::size_t begin, end;
  std::string text;
};

// "41.5": at most `decimals` decimals, no trailing zeros, no "-0"
std::string trimmed(double v, int decimals) {
  std::string s = format_fixed(v, decimals);
  if (s.find('.') != std::string::npos) {
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
  }
  return s == "-0" ? "0" : s;
}

// an angle in the unit of the word it replaces (deg, rad, pi or bare radians); degrees where that
// word was a marker (20000, 10000), as B-Human's files write angles
std::string angle_word(double radians, const std::string& old) {
  const bool marker = old == "20000" || old == "10000";
  // (B-Human reads floats: six decimals of a degree are more than it keeps)
  if (marker || old.ends_with("deg")) return trimmed(radians * 180 / std::numbers::pi, 6) + "deg";
  if (old.ends_with("pi")) return trimmed(radians / std::numbers::pi, 8) + "pi";
  return trimmed(radians, 8) + (old.ends_with("rad") ? "rad" : "");
}

// B-Human's word for a KME kind: Linear or a sine (SinusMinToMax unless the keyframe already says
// SinusZeroToMax, which KME reads as sine); nullopt where B-Human has no such kind
std::optional<std::string> kind_word(Interpolation kind) {
  if (kind == Interpolation::linear) return "Linear";
  if (kind == Interpolation::sine) return "SinusMinToMax";
  return std::nullopt;
}

// the indentation of the line holding byte `at`
std::string indentation_at(std::string_view text, std::size_t at) {
  std::size_t line = text.rfind('\n', at == 0 ? 0 : at - 1);
  line = line == std::string_view::npos ? 0 : line + 1;
  std::size_t end = line;
  while (end < text.size() && (text[end] == ' ' || text[end] == '\t')) ++end;
  return std::string(text.substr(line, end - line));
}

// a field set in keyframe record k: its value replaced, or `name = value;` added as its first line
void set_field(std::string_view text, const Value& k, const char* name, const std::string& value, std::vector<Edit>& edits) {
  if (const Value* v = k.field(name)) {
    edits.push_back({v->begin, v->end, value});
    return;
  }
  // added as the record's last entry, right before its '}' (a real token: never inside a comment
  // or a value); on a line of its own when the '}' has one, indented one step more
  const std::size_t close = k.end - 1;
  const std::size_t line = text.rfind('\n', close == 0 ? 0 : close - 1);
  const std::size_t from = line == std::string_view::npos ? 0 : line + 1;
  const bool alone = line != std::string_view::npos && line >= k.begin &&
                     text.substr(from, close - from).find_first_not_of(" \t") == std::string_view::npos;
  if (alone) edits.push_back({from, from, indentation_at(text, close) + "  " + name + " = " + value + ";\n"});
  else edits.push_back({close, close, std::string(" ") + name + " = " + value + "; "});
}

class InPlaceWriter {
 public:
  InPlaceWriter(std::string_view text, const std::string& file, const Motion& motion, const RobotDescription& robot,
                WriteResult& out)
      : text_(text), file_(file), motion_(motion), robot_(robot), out_(out) {}

  bool write(const std::string& name);

 private:
  bool keyframe(const Value& k, const Pose& now, const Pose& before, std::size_t p);
  void stiffness(const Value& k, const Pose& now, const Pose& before, const std::vector<bool>& off);
  bool angle(const Value& word, const char* joint, const Pose& now, const Pose& before);

  std::string_view text_;
  const std::string& file_;
  const Motion& motion_;
  const RobotDescription& robot_;
  WriteResult& out_;
  std::vector<Edit> edits_;
  int other_kinds_ = 0, rounded_ = 0, cleared_ = 0, rounded_stiffness_ = 0;
  int unoff_ = 0, unwritten_ = 0;  // poses: a joint off given a value; a changed angle without its word
};

bool InPlaceWriter::write(const std::string& name) {
  Diagnostics& diags = out_.diagnostics;
  const auto top = parse_cfg(text_, file_, diags);
  if (!top) return false;
  const Value* blocks = keyframe_blocks(*top, file_, diags);
  if (!blocks) return false;
  const std::vector<PlayedMotion> played = played_motions(*top, *blocks);
  const auto it = std::find_if(played.begin(), played.end(), [&](const PlayedMotion& m) { return m.name == name; });
  if (it == played.end()) {
    std::string names;
    for (const auto& m : played) names += (names.empty() ? "" : ", ") + m.name;
    diags.error(file_, 0, "motion '" + excerpt(name) + "' is not in the file (it holds " + names +
                              "): KME rewrites a B-Human motion's keyframes in place and cannot add one (its blocks "
                              "are ids of B-Human's code)");
    return false;
  }
  // the motion as the file has it now, for this robot: what changed is what gets written
  MotionReadOptions o;
  o.motion = name;
  auto before = read_motion_text(text_, MotionFormat("bhuman-keyframes"), file_, &robot_, o);
  if (!before.motion) {
    diags.append(before.diagnostics);
    return false;
  }
  // its keyframes in play order
  const BlocksByName by_name = blocks_by_name(*blocks);
  std::vector<std::pair<const Value*, std::string>> keyframes;
  for (const std::string& id : it->blocks) {
    const auto found = by_name.find(id);
    const Value* ks = found != by_name.end() ? found->second->field("keyframes") : nullptr;
    if (ks && ks->kind == Value::Kind::array)
      for (const Value& k : ks->items) keyframes.emplace_back(&k, id);
  }
  if (keyframes.size() != before.motion->poses.size() || motion_.poses.size() != keyframes.size()) {
    diags.error(file_, it->line, "the motion has " + std::to_string(motion_.poses.size()) + " poses and motion '" +
                                     excerpt(name) + "' in the file " + std::to_string(keyframes.size()) +
                                     " keyframes: KME writes the keyframes back in place and cannot add or remove "
                                     "any (B-Human's blocks are shared ids); add keyframes in the file, then edit them here");
    return false;
  }
  // a block played twice is one set of keyframes: both plays must say the same
  std::map<const Value*, std::size_t> first_pose;
  std::size_t edited = 0;  // keyframes rewritten
  for (std::size_t p = 0; p < keyframes.size(); ++p) {
    const auto [at, fresh] = first_pose.emplace(keyframes[p].first, p);
    if (!fresh) {
      const Pose& a = motion_.poses[at->second];
      const Pose& b = motion_.poses[p];
      if (a.values != b.values || a.time != b.time || a.interpolation != b.interpolation ||
          !same_stiffness(a.stiffness, b.stiffness)) {
        diags.error(file_, keyframes[p].first->line,
                    "poses " + std::to_string(at->second + 1) + " and " + std::to_string(p + 1) + " are one keyframe of block '" +
                        excerpt(keyframes[p].second) + "', which the motion plays twice, and differ; make them the same");
        return false;
      }
      continue;
    }
    const std::size_t edits = edits_.size();
    if (!keyframe(*keyframes[p].first, motion_.poses[p], before.motion->poses[p], p)) return false;
    edited += edits_.size() > edits ? 1 : 0;
  }
  // blocks other motions play too change for them
  for (const auto& m : played) {
    if (m.name == name) continue;
    for (const std::string& id : m.blocks)
      if (std::find(it->blocks.begin(), it->blocks.end(), id) != it->blocks.end() && !edits_.empty()) {
        diags.warn(file_, m.line, "block '" + excerpt(id) + "' is played by motion '" + excerpt(m.name) +
                                      "' too: the edit changes it there as well");
        break;
      }
  }
  diags.warn(file_, it->line, "motion '" + name + "': " + std::to_string(edited) + " of its " +
                                  std::to_string(first_pose.size()) + " keyframes rewritten in place; every other byte of the "
                                  "file kept");
  // the file with the edits, from the last to the first
  std::sort(edits_.begin(), edits_.end(), [](const Edit& a, const Edit& b) { return a.begin > b.begin; });
  std::string text(text_);
  for (const Edit& e : edits_) text.replace(e.begin, e.end - e.begin, e.text);
  out_.text = std::move(text);
  const auto poses = [](int n) { return std::to_string(n) + (n == 1 ? " pose" : " poses"); };
  if (other_kinds_ > 0)
    out_.losses.push_back("the interpolation of " + poses(other_kinds_) +
                          " (B-Human has Linear and sines: written as SinusMinToMax, the nearest ease)");
  if (rounded_ > 0) out_.losses.push_back("exact times (" + poses(rounded_) + " rounded to whole milliseconds)");
  if (cleared_ > 0)
    out_.losses.push_back("the stiffness of " + poses(cleared_) + " where it was cleared or its joint is off (10000) "
                          "in the keyframe (B-Human keeps the one set before, an off joint is limp: the file's is kept)");
  if (unoff_ > 0)
    out_.losses.push_back("the limp joints of " + poses(unoff_) + ": a joint off (10000) there was given a value, so "
                          "B-Human drives it again at the stiffness set before");
  if (unwritten_ > 0)
    out_.losses.push_back("changed angles in " + poses(unwritten_) +
                          " whose keyframe has no word for them (a head or limb list missing or short)");
  if (rounded_stiffness_ > 0)
    out_.losses.push_back("exact stiffness (" + poses(rounded_stiffness_) + " rounded to B-Human's whole percents)");
  return true;
}

bool InPlaceWriter::keyframe(const Value& k, const Pose& now, const Pose& before, std::size_t p) {
  if (k.kind != Value::Kind::record) return true;  // the reader refused it already
  // the duration, in whole ms
  if (now.time != before.time) {
    const double ms = std::round(now.time * 1000);
    if (!(ms >= 0 && ms <= kMaxDuration)) {
      out_.diagnostics.error(file_, k.line, "pose " + std::to_string(p + 1) + ": a time of " + format_double(now.time) +
                                                " s; a keyframe lasts 0 to 3600 s");
      return false;
    }
    if (std::abs(ms - now.time * 1000) > 1e-6) ++rounded_;
    set_field(text_, k, "duration", format_double(ms), edits_);
  }
  // the kind, where it plays differently from what the keyframe says now
  if (now.interpolation != before.interpolation) {
    auto word = kind_word(now.interpolation);
    if (!word) {
      ++other_kinds_;
      word = "SinusMinToMax";
    }
    if (*word != "SinusMinToMax" || before.interpolation != Interpolation::sine) set_field(text_, k, "interpolationType", *word, edits_);
  }
  // the angles that changed, each in its own place
  const Value* angles = k.field("angles");
  if (!angles || angles->kind != Value::Kind::record) {
    stiffness(k, now, before, std::vector<bool>(robot_.size(), false));
    for (std::size_t j = 0; j < now.values.size(); ++j)
      if (now.values[j] != before.values[j]) {
        out_.diagnostics.error(file_, k.line, "pose " + std::to_string(p + 1) + ": its keyframe has no angles record, so KME "
                                                  "cannot write " + robot_.joints[j].name + " in place; add `angles` in the file");
        return false;
      }
    return true;
  }
  // one walk over the angle words: each rewritten where it changed; which joints have a word, and
  // which are off (10000: limp in this keyframe whatever its stiffness says)
  std::vector<bool> worded(robot_.size(), false), off(robot_.size(), false);
  bool unoff = false, unwritten = false;
  const auto words = [&](const Value* list, const char* const* names, std::size_t count) {
    if (!list || list->kind != Value::Kind::array) return;
    for (std::size_t i = 0; i < list->items.size() && i < count; ++i) {
      if (const int j = robot_.index_of(names[i]); j >= 0) {
        worded[static_cast<std::size_t>(j)] = true;
        off[static_cast<std::size_t>(j)] = angle_of(list->items[i].word) == kOff;
      }
      unoff = angle(list->items[i], names[i], now, before) || unoff;
    }
  };
  words(angles->field("head"), kHead.data(), kHead.size());
  if (const Value* positions = angles->field("positions"); positions && positions->kind == Value::Kind::record)
    for (std::size_t l = 0; l < kLimbs.size(); ++l) words(positions->field(kLimbNames[l]), kLimbs[l].data(), 6);
  // a changed angle with no word to hold it
  for (std::size_t j = 0; j < robot_.size(); ++j) {
    const auto& v = now.values[j];
    const auto& was = before.values[j];
    const bool same = v == was || (v && was && std::abs(*v - *was) < 1e-12);
    if (!worded[j] && !same && robot_.joints[j].name != "RHipYawPitch") unwritten = true;
  }
  unoff_ += unoff ? 1 : 0;
  unwritten_ += unwritten ? 1 : 0;
  stiffness(k, now, before, off);
  return true;
}

// the stiffness the pose sets that the file does not give it: into the keyframe's
// singleMotorStiffnessChange (B-Human's names: KME's with a small first letter; 0..100)
void InPlaceWriter::stiffness(const Value& k, const Pose& now, const Pose& before, const std::vector<bool>& off) {
  const auto at = [](const PoseStiffness& s, std::size_t j) { return j < s.size() ? s[j] : std::optional<double>(); };
  std::vector<std::pair<std::string, int>> changes;  // B-Human joint name, 0..100
  bool cleared = false, rounded = false;
  for (std::size_t j = 0; j < robot_.size(); ++j) {
    const auto v = at(now.stiffness, j), was = at(before.stiffness, j);
    if (v == was) continue;
    if (robot_.joints[j].name == "RHipYawPitch") {
      // the left one's motor: written with LHipYawPitch; a value of its own is lost
      const int l = robot_.index_of("LHipYawPitch");
      if (l < 0 || at(now.stiffness, static_cast<std::size_t>(l)) != v) cleared = true;
      continue;
    }
    if (!v || off[j]) {
      cleared = true;
      continue;
    }
    const double percent = std::round(*v * 100);
    rounded = rounded || std::abs(percent - *v * 100) > 1e-9;
    if (was && std::abs(*was * 100 - percent) < 1e-9) continue;  // the same whole percent
    std::string name = robot_.joints[j].name;
    name[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(name[0])));
    changes.emplace_back(std::move(name), static_cast<int>(percent));
  }
  cleared_ += cleared ? 1 : 0;
  rounded_stiffness_ += rounded ? 1 : 0;
  if (changes.empty()) return;
  // the entries already there stay (those changed take the new value), the others follow
  std::vector<std::pair<std::string, std::string>> entries;
  const Value* list = k.field("singleMotorStiffnessChange");
  if (list && list->kind == Value::Kind::array)
    for (const Value& e : list->items) {
      const Value* joint = e.kind == Value::Kind::record ? e.field("joint") : nullptr;
      const Value* s = e.kind == Value::Kind::record ? e.field("s") : nullptr;
      if (joint && s) entries.emplace_back(joint->word, s->word);
    }
  for (const auto& change : changes) {
    // every entry of that joint (B-Human applies them in turn: the last one wins)
    bool found = false;
    for (auto& e : entries)
      if (e.first == change.first) e.second = std::to_string(change.second), found = true;
    if (!found) entries.emplace_back(change.first, std::to_string(change.second));
  }
  std::string text = "[";
  for (std::size_t i = 0; i < entries.size(); ++i)
    text += (i ? ", " : "") + std::string("{joint = ") + entries[i].first + "; s = " + entries[i].second + ";}";
  text += "]";
  if (list && list->kind == Value::Kind::array) edits_.push_back({list->begin, list->end, text});
  else set_field(text_, k, "singleMotorStiffnessChange", text, edits_);
}

// a changed angle rewritten in its word; true when that gives a joint off (10000) a value
bool InPlaceWriter::angle(const Value& word, const char* joint, const Pose& now, const Pose& before) {
  if (word.kind != Value::Kind::word) return false;
  // B-Human drives both HipYawPitch from the left one's value: the right follows it
  const std::string_view name = joint;
  const int j = robot_.index_of(name == "RHipYawPitch" ? "LHipYawPitch" : joint);
  if (j < 0) return false;  // a joint this robot lacks: as written
  const auto& v = now.values[static_cast<std::size_t>(j)];
  const auto& was = before.values[static_cast<std::size_t>(j)];
  if (v == was || (v && was && std::abs(*v - *was) < 1e-12)) return false;
  edits_.push_back({word.begin, word.end, v ? angle_word(*v, word.word) : std::string("20000")});
  return v && angle_of(word.word) == kOff;
}

}  // namespace

WriteResult write_bhuman_keyframes_into(std::string_view existing, const std::string& file, const std::string& name,
                                        const Motion& motion, const RobotDescription* robot) {
  WriteResult out;
  if (!robot || motion.joints != robot->joint_names()) {
    out.diagnostics.error(file, 0, "writing into a B-Human file needs the motion's robot (a Nao: say --robot)");
    return out;
  }
  for (std::size_t p = 0; p < motion.poses.size(); ++p)
    if (motion.poses[p].values.size() != robot->size() || motion.poses[p].stiffness.size() > robot->size()) {
      out.diagnostics.error(file, 0, "pose " + std::to_string(p + 1) + " has " + std::to_string(motion.poses[p].values.size()) +
                                         " values for the robot's " + std::to_string(robot->size()) + " joints");
      return out;
    }
  InPlaceWriter writer(existing, file, motion, *robot, out);
  if (!writer.write(name)) out.text.clear();
  return out;
}

}  // namespace kme::detail
