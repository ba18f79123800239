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
// a joint unset; 10000 (off) too, with the joint limp (stiffness 0) in that pose until its next
// value. Stiffness (0..100, as 0..1) is kept as B-Human sets it: a block's baseLimbStiffness
// (head, lArm, rArm, lLeg, rLeg; -1 keeps) from its first keyframe on, a keyframe's
// singleMotorStiffnessChange [{joint; s}] from that keyframe on. What KME cannot keep (balancing,
// branches, wait conditions, the Cartesian poses) is said once each. A file without `motions` has
// its blocks as its motions. RHipYawPitch is LHipYawPitch's motor, as B-Human sends it.
#include <array>
#include <cmath>
#include <map>
#include <memory>
#include <numbers>

#include "bhuman_cfg.hpp"
#include "formats_internal.hpp"
#include "kme/numbers.hpp"

namespace kme::detail {

namespace {

using namespace bhuman;

// ---- one motion -----------------------------------------------------------------------------

class MotionBuilder {
 public:
  MotionBuilder(MotionReadResult& result, const std::string& file, const RobotDescription& robot)
      : result_(result), diags_(result.diagnostics), file_(file), robot_(robot) {
    motion_.robot = robot.name;
    motion_.joints = robot.joint_names();
  }

  // blocks: keyframeBlock's records by name
  bool block(const std::string& name, const BlocksByName& blocks, int line) {
    const auto found = blocks.find(name);
    const Value* b = found == blocks.end() ? nullptr : found->second;
    if (!b || b->kind != Value::Kind::record) {
      diags_.error(file_, line, "no keyframe block '" + excerpt(name) + "' in keyframeBlock");
      return false;
    }
    const std::string kind = word_of(b->field("interpolationType"), "Linear");
    if (const Value* s = b->field("baseLimbStiffness"); s && s->kind == Value::Kind::array && !s->items.empty())
      if (!base_stiffness(*s)) return false;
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
         "joint values 10000 (off: the joint unstiffened): the joint is limp (stiffness 0) in that keyframe and its "
         "value unset; its next value stiffens it again");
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
  // a stiffness 0..100 (B-Human's int), or -1 where keep is allowed; an error otherwise
  std::optional<int> stiffness_of(const Value& v, bool keep_allowed) {
    const auto x = v.kind == Value::Kind::word ? parse_double(v.word) : std::nullopt;
    if (x && std::trunc(*x) == *x && ((*x >= 0 && *x <= 100) || (keep_allowed && *x == -1))) return static_cast<int>(*x);
    diags_.error(file_, v.line, "stiffness '" + excerpt(v.word) + "' is not a whole number 0..100" +
                                    (keep_allowed ? std::string(" or -1 (keep)") : std::string()));
    return std::nullopt;
  }
  // baseLimbStiffness [head, lArm, rArm, lLeg, rLeg]: for the block's first keyframe
  bool base_stiffness(const Value& s) {
    if (s.items.size() != 5) {
      diags_.error(file_, s.line, "baseLimbStiffness has " + std::to_string(s.items.size()) +
                                      " values; B-Human's has 5 (head, lArm, rArm, lLeg, rLeg)");
      return false;
    }
    std::array<int, 5> base{};
    for (std::size_t i = 0; i < 5; ++i) {
      const auto v = stiffness_of(s.items[i], true);
      if (!v) return false;
      base[i] = *v;
    }
    pending_base_ = base;
    return true;
  }
  // stiffness joint j takes from this keyframe on
  void stiffen(PoseStiffness& out, int j, double value) {
    if (j < 0) return;
    out[static_cast<std::size_t>(j)] = value;
    set_stiffness_[static_cast<std::size_t>(j)] = value;
  }
  // what a keyframe changes: its block's base stiffness (first keyframe), its single motor changes,
  // joints off (limp) and joints off before that have a value again
  bool keyframe_stiffness(Pose& pose, const Value& k) {
    PoseStiffness out(robot_.size(), std::nullopt);
    if (pending_base_) {
      for (const char* j : {"HeadYaw", "HeadPitch"})
        if ((*pending_base_)[0] >= 0) stiffen(out, robot_.index_of(j), (*pending_base_)[0] / 100.0);
      for (std::size_t l = 0; l < kLimbs.size(); ++l)
        for (const char* j : kLimbs[l])
          if ((*pending_base_)[l + 1] >= 0) stiffen(out, robot_.index_of(j), (*pending_base_)[l + 1] / 100.0);
      pending_base_.reset();
    }
    if (const Value* changes = k.field("singleMotorStiffnessChange"); changes && changes->kind == Value::Kind::array)
      for (const Value& c : changes->items) {
        const Value* joint = c.kind == Value::Kind::record ? c.field("joint") : nullptr;
        const Value* value = c.kind == Value::Kind::record ? c.field("s") : nullptr;
        if (!joint || !value || joint->kind != Value::Kind::word) {
          diags_.error(file_, c.line, "a singleMotorStiffnessChange entry is not { joint = NAME; s = 0..100; }");
          return false;
        }
        const auto v = stiffness_of(*value, false);
        if (!v) return false;
        // B-Human's joint names (lShoulderPitch, headYaw) are KME's with a small first letter
        std::string name = joint->word;
        if (!name.empty() && name[0] >= 'a' && name[0] <= 'z') name[0] = static_cast<char>(name[0] - 'a' + 'A');
        const int j = robot_.index_of(name);
        if (j < 0) {
          // a Nao joint this robot lacks is said with the values; another name is a mistake
          bool nao = name == "HeadYaw" || name == "HeadPitch";
          for (const auto& limb : kLimbs)
            for (const char* n : limb) nao = nao || name == n;
          if (!nao)
            diags_.warn(file_, joint->line, "singleMotorStiffnessChange: '" + excerpt(joint->word) +
                                                "' is not a joint of B-Human's Nao; not kept");
          continue;
        }
        stiffen(out, j, *v / 100.0);
      }
    for (std::size_t j = 0; j < robot_.size(); ++j) {
      if (off_here_[j]) {
        out[j] = 0.0;
        off_now_[j] = true;
      } else if (off_now_[j] && pose.values[j]) {
        if (!out[j]) out[j] = set_stiffness_[j].value_or(1.0);
        off_now_[j] = false;
      }
      off_here_[j] = false;
    }
    const int l = robot_.index_of("LHipYawPitch"), r = robot_.index_of("RHipYawPitch");
    if (l >= 0 && r >= 0) out[static_cast<std::size_t>(r)] = out[static_cast<std::size_t>(l)];
    for (const auto& v : out)
      if (v) {
        pose.stiffness = std::move(out);
        break;
      }
    return true;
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
      if (const int j = robot_.index_of(joint); j >= 0) off_here_[static_cast<std::size_t>(j)] = true;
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
    if (diags_.has_errors() || !keyframe_stiffness(pose, k)) return false;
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
  int off_ = 0, off_count_ = 0, hyp_differs_ = 0, breakup_ = 0, breakup_count_ = 0;
  // stiffness: a block's base for its first keyframe; per joint what was set last, off now, off in
  // the keyframe being read
  std::optional<std::array<int, 5>> pending_base_;
  std::vector<std::optional<double>> set_stiffness_ = std::vector<std::optional<double>>(robot_.size());
  std::vector<bool> off_now_ = std::vector<bool>(robot_.size()), off_here_ = std::vector<bool>(robot_.size());
};

MotionReadResult read_keyframes(std::string_view text, const std::string& file, const RobotDescription* robot,
                                const MotionReadOptions& options) {
  MotionReadResult result;
  Diagnostics& diags = result.diagnostics;
  const auto top = parse_cfg(text, file, diags);
  if (!top) return result;
  const Value* blocks = keyframe_blocks(*top, file, diags);
  if (!blocks) return result;
  // the motions and the blocks each plays; without `motions`, every block is one
  const std::vector<PlayedMotion> played = played_motions(*top, *blocks);
  for (const auto& m : played) result.motions_in_file.push_back(m.name);
  const auto chosen = choose_motion(result.motions_in_file, options.motion, file, diags);
  if (!chosen) return result;
  auto for_robot = bhuman_robot_for(result, file, robot);
  if (!for_robot) return result;
  const std::string& name = result.motions_in_file[*chosen];
  const BlocksByName by_name = blocks_by_name(*blocks);
  MotionBuilder builder(result, file, *for_robot);
  for (const std::string& id : played[*chosen].blocks)
    if (!builder.block(id, by_name, played[*chosen].line)) return result;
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

// bhuman_keyframes_write.cpp
WriteResult write_bhuman_keyframes_into(std::string_view existing, const std::string& file, const std::string& name,
                                        const Motion& motion, const RobotDescription* robot);

void register_bhuman_keyframes(MotionFormatRegistry& registry) {
  MotionFormatInfo info;
  info.name = "bhuman-keyframes";
  info.aliases = {"keyframe-motion-engine", "keyframemotionengine"};
  info.extensions = {".cfg"};
  info.title = "B-Human keyframe motions (keyframeMotionEngine.cfg)";
  info.robots = "Nao (nao-academics by default, the 26 joints B-Human drives; nao-v6 and nao-rc read it too)";
  info.loses = "one motion of the file (--motion NAME) as its blocks' keyframes in turn: balancing, branches, wait "
               "conditions, Cartesian poses and SinusZeroToMax's ease-out are not kept. Written only back into its own "
               "file (--into NAME): each keyframe's duration, kind and changed angles in place, every other byte kept; "
               "no poses added or removed, kinds other than Linear and sine written as SinusMinToMax, a stiffness in whole percents "
               "as singleMotorStiffnessChange, a cleared one not";
  info.holds_many = true;
  info.holds.partial_poses = true;  // 20000: ignore
  info.holds.stiffness = true;      // read; written as singleMotorStiffnessChange
  info.holds.pose_names = true;     // the blocks' (not written: B-Human's names are ids)
  // the writer says itself what it writes as SinusMinToMax
  info.holds.kinds = {all_interpolations, all_interpolations + std::size(all_interpolations)};
  registry.add(std::make_unique<SimpleCodec>(std::move(info), read_keyframes, nullptr, write_bhuman_keyframes_into));
}

}  // namespace kme::detail
