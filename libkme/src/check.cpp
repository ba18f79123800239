#include "kme/check.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "kme/interpolation/trajectory.hpp"
#include "kme/numbers.hpp"

namespace kme {

namespace {

constexpr std::array<FindingKind, 8> kAllKinds = {FindingKind::limit,     FindingKind::velocity, FindingKind::acceleration,
                                                  FindingKind::time,      FindingKind::collision, FindingKind::balance,
                                                  FindingKind::zmp,       FindingKind::torque};

// samples per transition for an acceleration peak inside it (the ends are always sampled)
constexpr int kPeakSamples = 48;

std::string pose_label(const Motion& motion, std::size_t p) {
  // readers name unnamed poses "pose N": say that only once
  const std::string number = "pose " + std::to_string(p + 1);
  const auto& name = motion.poses[p].name;
  return number + (name.empty() || name == number ? "" : " '" + name + "'");
}

Finding make(FindingKind kind, const Motion& motion, std::size_t p, std::string message) {
  Finding f;
  f.kind = kind;
  f.pose = static_cast<int>(p);
  f.line = p < motion.poses.size() ? motion.poses[p].source_line : 0;
  f.message = std::move(message);
  return f;
}

// the acceleration of every transition: the kind's peak inside it, and the velocity step at its ends
// (a linear transition starts and stops in one control cycle)
void check_accelerations(const Motion& motion, const RobotDescription& robot, const Trajectory& played,
                         const CheckOptions& o, FindingList& out) {
  const std::size_t n = robot.size();
  std::vector<double> amax(n, 0.0);
  bool any = false;
  for (std::size_t j = 0; j < n; ++j) {
    amax[j] = robot.joints[j].max_acceleration > 0 ? robot.joints[j].max_acceleration
                                                   : (j < o.max_acceleration.size() ? o.max_acceleration[j] : 0.0);
    any = any || amax[j] > 0;
  }
  if (!any || played.segments() == 0) return;
  const double rate = o.rate > 0 && std::isfinite(o.rate) ? o.rate : 100.0;
  std::vector<double> a(n), before(n), after(n);
  // velocity just before the start of segment s (0 before the first: the robot is at rest)
  auto velocity_before = [&](std::size_t s, std::vector<double>& v) {
    if (s == 0) {
      std::fill(v.begin(), v.end(), 0.0);
      return;
    }
    const SegmentInfo& prev = played.segment(s - 1);
    played.derivative(prev.start + prev.duration * (1 - 1e-9), 1, v);
  };
  for (std::size_t s = 0; s < played.segments(); ++s) {
    const SegmentInfo& seg = played.segment(s);
    if (!(seg.duration > 0)) continue;
    // the worst joint of this transition, by its ratio to its limit
    int worst = -1, others = 0;
    double worst_ratio = 1.0, worst_value = 0, worst_time = seg.start;
    bool worst_is_step = false;
    std::vector<bool> over(n, false);
    auto consider = [&](std::size_t j, double value, double t, bool step) {
      if (!(amax[j] > 0)) return;
      const double ratio = std::fabs(value) / amax[j];
      if (ratio <= 1.0) return;
      over[j] = true;
      if (ratio > worst_ratio) {
        worst_ratio = ratio;
        worst = static_cast<int>(j);
        worst_value = std::fabs(value);
        worst_time = t;
        worst_is_step = step;
      }
    };
    // the velocity step at the start (from the previous transition's end velocity) over one cycle
    velocity_before(s, before);
    played.derivative(seg.start, 1, after);
    for (std::size_t j = 0; j < n; ++j) consider(j, (after[j] - before[j]) * rate, seg.start, true);
    // the last transition stops in one cycle too
    if (s + 1 == played.segments()) {
      played.derivative(seg.end() * (1 - 1e-12) - seg.duration * 1e-9, 1, before);
      for (std::size_t j = 0; j < n; ++j) consider(j, before[j] * rate, seg.end(), true);
    }
    // the kind's own acceleration inside the transition
    for (int k = 0; k <= kPeakSamples; ++k) {
      const double r = k == kPeakSamples ? 1 - 1e-9 : static_cast<double>(k) / kPeakSamples;
      const double t = seg.start + seg.duration * r;
      played.derivative(t, 2, a);
      for (std::size_t j = 0; j < n; ++j) consider(j, a[j], t, false);
    }
    if (worst < 0) continue;
    for (std::size_t j = 0; j < n; ++j) others += over[j] && static_cast<int>(j) != worst;
    const auto j = static_cast<std::size_t>(worst);
    const std::size_t p = seg.pose;
    std::string what = pose_label(motion, p) + ": " + robot.joints[j].name + " accelerates at " +
                       format_fixed(worst_value, 0) + " rad/s^2 (max " + format_fixed(amax[j], 0) + ") ";
    if (worst_is_step)
      what += "where its speed changes by " + format_fixed(worst_value / rate, 2) + " rad/s within one control cycle (" +
              format_double(rate) + " Hz) at " + (worst_time >= seg.end() ? "the end" : "the start") + " of its " +
              std::string(to_string(seg.kind)) + " transition";
    else
      what += "inside its " + std::string(to_string(seg.kind)) + " transition";
    if (others > 0) what += "; " + std::to_string(others) + " more joint" + (others > 1 ? "s" : "") + " too";
    Finding f = make(FindingKind::acceleration, motion, p, what);
    f.time = worst_time;
    f.start = seg.start;
    f.end = seg.end();
    f.subject = robot.joints[j].name;
    f.joint = worst;
    f.value = worst_value;
    f.limit = amax[j];
    f.unit = "rad/s^2";
    f.group = "acceleration " + robot.joints[j].name;
    f.summary = robot.joints[j].name + " accelerates past its " + format_fixed(amax[j], 0) + " rad/s^2";
    f.fix = worst_is_step && seg.kind == Interpolation::linear
                ? "use a smooth kind (minimum-jerk, cubic) or a longer transition (kme fix --stretch)"
                : "lengthen the transition (kme fix --stretch)";
    out.add(std::move(f));
  }
}

}  // namespace

std::string_view to_string(FindingKind kind) {
  switch (kind) {
    case FindingKind::limit: return "limit";
    case FindingKind::velocity: return "velocity";
    case FindingKind::acceleration: return "acceleration";
    case FindingKind::time: return "time";
    case FindingKind::collision: return "collision";
    case FindingKind::balance: return "balance";
    case FindingKind::zmp: return "zmp";
    case FindingKind::torque: return "torque";
  }
  return "limit";
}

std::optional<FindingKind> parse_finding_kind(std::string_view name) {
  for (FindingKind k : kAllKinds)
    if (to_string(k) == name) return k;
  return std::nullopt;
}

std::span<const FindingKind> finding_kinds() { return kAllKinds; }

double Finding::excess() const {
  double by = 0;
  switch (kind) {
    case FindingKind::limit: by = std::fabs(value - limit); break;  // beyond the bound
    case FindingKind::velocity:
    case FindingKind::acceleration:
    case FindingKind::torque: by = std::fabs(value) - limit; break;  // magnitudes over their limit
    case FindingKind::time:                                          // too short
    case FindingKind::collision:                                     // clearance below the allowed one
    case FindingKind::balance:                                       // margins: more is safer
    case FindingKind::zmp: by = limit - value; break;
  }
  return by > 0 && std::isfinite(by) ? by : 0.0;
}

std::vector<Finding> check_findings(const Motion& motion, const RobotDescription& robot, const CheckOptions& options) {
  FindingList all;  // kept_per_group 0: every finding whole
  check_findings(motion, robot, options, all);
  return std::move(all.kept());
}

void check_findings(const Motion& motion, const RobotDescription& robot, const CheckOptions& options, FindingList& out) {
  if (motion.joints != robot.joint_names()) return;
  const double rate = options.rate > 0 && std::isfinite(options.rate) ? options.rate : 100.0;
  std::vector<double> reached = options.start_pose ? *options.start_pose : robot.rest_pose();
  // the motion as the robot will play it (the one resolver): each kind's peak speed against each
  // joint's velocity limit (the default one for a joint without a rating)
  std::vector<const SegmentInfo*> segment_of(motion.poses.size(), nullptr);
  Trajectory played;
  const bool resolved = options.check_speed || options.check_acceleration || options.check_times;
  if (resolved) {
    ResolveOptions ro;
    ro.start = options.start_pose;
    ro.approach_scale = 1.0;  // the pose's own time is checked, not the player's ease-in
    played = resolve(motion, joint_limits(robot), ro);
    for (std::size_t s = 0; s < played.segments(); ++s) segment_of[played.segment(s).pose] = &played.segment(s);
  }
  for (std::size_t p = 0; p < motion.poses.size(); ++p) {
    const auto& pose = motion.poses[p];
    const std::string where = pose_label(motion, p);
    const SegmentInfo* seg = segment_of[p];
    auto timed = [&](Finding f) {
      if (seg) {
        f.time = f.start = seg->start;
        f.end = seg->end();
      }
      return f;
    };
    if (options.check_times) {
      Finding f = timed(make(FindingKind::time, motion, p, ""));
      f.unit = "s";
      f.value = std::isfinite(pose.time) ? pose.time : 0.0;
      f.limit = 1.0 / rate;
      f.fix = "give the pose a transition time";
      if (!std::isfinite(pose.time) || pose.time < 0) {
        f.message = where + ": transition time " + format_double(pose.time) + " is not a time";
        f.group = "time";
        f.summary = "the transition time is not a time";
      } else if (pose.time == 0) {
        f.message = where + ": transition time is 0 (the robot is asked to jump)";
        f.group = "zero time";
        f.summary = "transition time 0 (the robot is asked to jump)";
      } else if (pose.time < 1.0 / rate && (p > 0 || options.start_pose)) {  // the first pose's time counts only from somewhere
        f.message = where + ": transition time " + format_double(pose.time) + " s is shorter than one control cycle (" +
                    format_double(1000.0 / rate) + " ms at " + format_double(rate) + " Hz): the robot is asked to jump";
        f.group = "short time";
        f.summary = "transition time shorter than one control cycle (" + format_double(1000.0 / rate) +
                    " ms): the robot is asked to jump";
      }
      if (!f.message.empty()) out.add(std::move(f));
    }

    for (std::size_t j = 0; j < robot.size() && options.check_limits; ++j) {
      if (!pose.values[j]) continue;
      const double v = *pose.values[j];
      const auto& joint = robot.joints[j];
      Finding f = timed(make(FindingKind::limit, motion, p, ""));
      f.subject = joint.name;
      f.joint = static_cast<int>(j);
      f.unit = "rad";
      if (seg) f.time = f.end;  // the pose is reached at the end of its transition
      if (!std::isfinite(v)) {
        f.message = where + ": " + joint.name + " is not a number";
        f.group = "nan " + joint.name;
        f.summary = joint.name + " is not a number";
        f.fix = "give " + joint.name + " a value or leave it unset";
        out.add(std::move(f));
        continue;
      }
      if (!joint.within_limits(v)) {
        f.value = v;
        f.limit = v < joint.min ? joint.min : joint.max;
        const std::string limits = "[" + format_fixed(joint.min, 4) + ", " + format_fixed(joint.max, 4) + "]";
        f.message = where + ": " + joint.name + " = " + format_fixed(v, 4) + " is outside its limits " + limits +
                    "; it will be clamped on the robot";
        f.group = "limits " + joint.name;
        f.summary = joint.name + " is outside its limits " + limits + "; it will be clamped on the robot";
        f.fix = "clamp to the limit (kme fix --clamp)";
        out.add(std::move(f));
      }
    }
    // a transition too fast for a joint's velocity limit at its kind's peak speed
    if (options.check_speed && seg && seg->stretched() && seg->limiting_joint >= 0 && seg->nominal > 0) {
      const auto j = static_cast<std::size_t>(seg->limiting_joint);
      const double vmax = max_velocity(robot.joints[j]);
      const double need = vmax * seg->duration / seg->nominal;
      // from somewhere else to the first pose: a jump between motions
      const bool jump = options.start_pose && p == 0;
      Finding f = timed(make(jump ? FindingKind::time : FindingKind::velocity, motion, p, ""));
      f.message = where + ": " + robot.joints[j].name + " would need " + format_fixed(need, 2) + " rad/s (max " +
                  format_fixed(vmax, 2) + ") at the peak of its " + std::string(to_string(seg->kind)) +
                  " transition; the transition will be stretched from " + format_fixed(seg->nominal, 2) + " to " +
                  format_fixed(seg->duration, 2) + " s";
      if (jump) f.message = "from " + options.start_name + " to " + f.message + " (a jump between motions)";
      if (!jump) {
        f.group = "speed " + robot.joints[j].name;
        f.summary = robot.joints[j].name + " would need more than its " + format_fixed(vmax, 2) +
                    " rad/s; the transitions will be stretched";
      }
      f.subject = robot.joints[j].name;
      f.joint = static_cast<int>(j);
      // a jump: the time given against the time needed; else the speed needed against the limit
      f.unit = jump ? "s" : "rad/s";
      f.value = jump ? seg->nominal : need;
      f.limit = jump ? seg->duration : vmax;
      f.fix = jump ? "give the first pose " + format_fixed(seg->duration, 2) + " s, or end the previous motion nearer to it"
                   : "give the pose " + format_fixed(seg->duration, 2) + " s (kme fix --stretch)";
      out.add(std::move(f));
    }
    for (std::size_t j = 0; j < robot.size(); ++j)
      if (pose.values[j] && std::isfinite(*pose.values[j])) reached[j] = *pose.values[j];
    // joints sharing one motor cannot take different values: the robot follows the dominant one
    for (const auto& c : robot.default_couplings) {
      if (!c.mechanical || !options.check_limits) continue;
      const int dom = c.left_dominant ? c.left : c.right, fol = c.left_dominant ? c.right : c.left;
      const double want = c.kind == CouplingKind::mirrored ? -reached[dom] : reached[dom];
      if (pose.values[fol] && std::fabs(reached[fol] - want) > 0.01) {  // more than sensor noise
        Finding f = timed(make(FindingKind::limit, motion, p, ""));
        f.message = where + ": " + robot.joints[fol].name + " = " + format_fixed(reached[fol], 4) +
                    " but it shares a motor with " + robot.joints[dom].name + " (" + format_fixed(reached[dom], 4) +
                    "); the robot follows " + robot.joints[dom].name;
        f.subject = robot.joints[fol].name;
        f.joint = fol;
        f.unit = "rad";
        f.value = std::fabs(reached[fol] - want);
        f.limit = 0;
        f.fix = "give " + robot.joints[fol].name + " the value of " + robot.joints[dom].name;
        f.group = "motor " + robot.joints[fol].name;
        f.summary = robot.joints[fol].name + " differs from " + robot.joints[dom].name +
                    ", with which it shares one motor; the robot follows " + robot.joints[dom].name;
        out.add(std::move(f));
      }
    }
  }
  if (options.check_acceleration && resolved) check_accelerations(motion, robot, played, options, out);
}

namespace {
FoldedFindings::Place place_of(const Finding& f) { return {f.pose, f.line, f.time, f.value, f.limit, f.excess()}; }
}  // namespace

void FindingList::add(Finding f) {
  if (kept_per_group_ == 0 || f.group.empty()) {
    kept_.push_back(std::move(f));
    return;
  }
  Group& g = groups_[f.group];
  if (g.kept < kept_per_group_) {
    ++g.kept;
    kept_.push_back(std::move(f));
    return;
  }
  const FoldedFindings::Place here = place_of(f);
  if (g.fold == static_cast<std::size_t>(-1)) {
    g.fold = folded_.size();
    FoldedFindings n;
    n.group = f.group;
    n.summary = f.summary;
    n.kind = f.kind;
    n.subject = f.subject;
    n.unit = f.unit;
    n.start = f.start;
    n.end = f.end;
    n.first = n.worst = here;
    folded_.push_back(std::move(n));
  }
  FoldedFindings& fold = folded_[g.fold];
  ++fold.count;
  ++folded_count_;
  fold.start = std::min(fold.start, f.start);
  fold.end = std::max(fold.end, f.end);
  if (here.excess > fold.worst.excess) fold.worst = here;
  fold.poses.push_back(f.pose);
  fold.lines.push_back(f.line);
}

std::string format_amount(double excess, std::string_view unit) {
  if (unit == "m") return format_fixed(excess * 1000, 1) + " mm";
  if (unit == "rad") return format_fixed(excess, 4) + " rad";
  if (unit == "rad/s") return format_fixed(excess, 2) + " rad/s";
  if (unit == "rad/s^2") return format_fixed(excess, 0) + " rad/s^2";
  if (unit == "s") return format_fixed(excess, 3) + " s";
  if (unit == "N m") return format_fixed(excess, 2) + " N m";
  return format_double(excess) + (unit.empty() ? "" : " " + std::string(unit));
}

namespace {

// findings along the trajectory (intervals of samples), each with its own times and details
bool along_the_trajectory(FindingKind k) {
  return k == FindingKind::collision || k == FindingKind::balance || k == FindingKind::zmp || k == FindingKind::torque;
}

std::string place_words(const FoldedFindings::Place& p) {
  return (p.pose >= 0 ? "pose " + std::to_string(p.pose + 1) + ", " : std::string()) + "t=" + format_fixed(p.time, 2) + " s";
}

}  // namespace

std::vector<Finding> group_findings(const std::vector<Finding>& findings, std::size_t min_count) {
  return group_findings(findings, {}, min_count);
}

std::vector<Finding> group_findings(const std::vector<Finding>& findings, const std::vector<FoldedFindings>& folded,
                                    std::size_t min_count) {
  // the members of each group and its folded ones, in one pass (a hash map: linear in the findings)
  struct Group {
    std::vector<std::size_t> members;
    const FoldedFindings* fold = nullptr;
  };
  std::unordered_map<std::string, Group> groups;
  for (std::size_t i = 0; i < findings.size(); ++i)
    if (!findings[i].group.empty()) groups[findings[i].group].members.push_back(i);
  for (const FoldedFindings& f : folded) groups[f.group].fold = &f;
  const std::size_t at_least = std::max<std::size_t>(min_count, 2);
  std::vector<Finding> out;
  for (std::size_t i = 0; i < findings.size(); ++i) {
    const Finding& f = findings[i];
    const Group* group = f.group.empty() ? nullptr : &groups[f.group];
    const std::size_t folds = group && group->fold ? group->fold->count : 0;
    // folded findings cannot be told one by one: a group with any is always told once
    if (!group || (group->members.size() + folds < at_least && folds == 0)) {
      out.push_back(f);
      continue;
    }
    if (group->members.front() != i) continue;  // told at its first place
    Finding g = f;
    g.count = group->members.size() + folds;
    g.folded = folds;
    // the worst of them stands for the group
    FoldedFindings::Place worst = place_of(f);
    auto consider = [&](const FoldedFindings::Place& p) {
      if (p.excess > worst.excess) worst = p;
    };
    // the lines in Diagnostics::grouped's words: "48 poses (lines 7-54): <summary>"
    Diagnostics words;
    for (std::size_t k : group->members) {
      const Finding& m = findings[k];
      if (m.pose >= 0) g.poses.push_back(m.pose);
      g.start = std::min(g.start, m.start);
      g.end = std::max(g.end, m.end);
      consider(place_of(m));
      words.warn("", m.line, m.message, m.group, m.summary);
    }
    if (const FoldedFindings* fold = group->fold) {
      for (int p : fold->poses)
        if (p >= 0) g.poses.push_back(p);
      for (int line : fold->lines) words.warn("", line, "", fold->group, fold->summary);
      g.start = std::min(g.start, fold->start);
      g.end = std::max(g.end, fold->end);
      consider(fold->worst);
    }
    g.value = worst.value;
    g.limit = worst.limit;
    g.time = worst.time;
    const Diagnostics told = words.grouped(2);
    if (!told.all().empty()) g.lines = told.all().front().lines;
    if (along_the_trajectory(f.kind)) {
      // events with their own times: the first in full, then how many more, the next and the worst
      const FoldedFindings::Place next = group->members.size() > 1 ? place_of(findings[group->members[1]]) : group->fold->first;
      g.message = f.message + "; and " + std::to_string(g.count - 1) + " more " + std::string(to_string(f.kind)) +
                  " findings" + (f.subject.empty() ? "" : " of " + f.subject) + " (the first at " + place_words(next) +
                  "; the worst " + format_amount(worst.excess, f.unit) + " at " + place_words(worst) + ")";
    } else if (!told.all().empty()) {
      g.message = told.all().front().message;
    }
    out.push_back(std::move(g));
  }
  return out;
}

Diagnostics check_motion(const Motion& motion, const RobotDescription& robot, const CheckOptions& options) {
  Diagnostics d;
  if (motion.joints != robot.joint_names()) {
    d.error(options.file, 0, "the motion's joints are not those of robot '" + robot.name + "'");
    return d;
  }
  CheckOptions o = options;
  o.check_acceleration = false;
  // folded as Diagnostics folds them (the same count per group): beyond that only lines are kept
  FindingList findings(FindingList::default_kept_per_group);
  check_findings(motion, robot, o, findings);
  // check_motion says nothing of short (but not zero) times: it is what `kme info` lists
  auto said = [](const std::string& group) { return group != "short time"; };
  for (const Finding& f : findings.kept())
    if (said(f.group)) d.warn(options.file, f.line, f.message, f.group, f.summary);
  for (const FoldedFindings& fold : findings.folded())
    if (said(fold.group))
      for (int line : fold.lines) d.warn(options.file, line, "", fold.group, fold.summary);
  return d;
}

std::vector<double> robot_targets(const PoseValues& values, const RobotDescription& robot,
                                  const std::vector<double>& fallback) {
  std::vector<double> out(robot.size());
  for (std::size_t j = 0; j < robot.size(); ++j) {
    double v = j < values.size() && values[j] ? *values[j] : (j < fallback.size() ? fallback[j] : robot.joints[j].rest);
    if (!std::isfinite(v)) v = robot.joints[j].rest;
    out[j] = robot.joints[j].clamp(v);
  }
  return out;
}

}  // namespace kme
