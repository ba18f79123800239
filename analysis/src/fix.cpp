// fix.cpp - stretch (bisection on a transition's time, the analysis as the judge) and clamp.
#include "kme/analysis/fix.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <set>

#include "kme/numbers.hpp"

namespace kme::analysis {

namespace {

constexpr double kMillisecond = 0.001;

// a time rounded up to the millisecond the files keep (never shorter than asked)
double round_up_ms(double t) { return std::ceil(t / kMillisecond - 1e-6) * kMillisecond; }

std::string pose_words(const Motion& motion, int p) {
  if (p < 0 || static_cast<std::size_t>(p) >= motion.poses.size()) return "the start";
  const std::string number = "pose " + std::to_string(p + 1);
  const auto& name = motion.poses[static_cast<std::size_t>(p)].name;
  return number + (name.empty() || name == number ? "" : " '" + name + "'");
}

// the analysis restricted to the kinds stretch fixes (peaks only for torque)
class Judge {
 public:
  Judge(const body::BodyModelPtr& model, const RobotDescription& robot, const AnalysisOptions& base,
        const StretchOptions& o)
      : model_(model), robot_(robot), options_(base) {
    options_.kinds.clear();
    for (FindingKind k : o.kinds)
      if (stretchable(k)) options_.kinds.push_back(k);
    options_.torque = TorqueLimit::stall;
    options_.keep_series = false;
  }
  bool empty() const { return options_.kinds.empty(); }
  std::vector<Finding> findings(const Motion& m) const {
    AnalysisReport r = model_ ? analyze(m, model_, options_) : analyze(m, robot_, options_);
    std::vector<Finding> out;
    for (Finding& f : r.findings)
      if (stretchable(f.kind) && std::find(options_.kinds.begin(), options_.kinds.end(), f.kind) != options_.kinds.end())
        out.push_back(std::move(f));
    return out;
  }
  // the worst finding on pose p, or none
  std::optional<Finding> on_pose(const Motion& m, int p) const {
    std::optional<Finding> worst;
    for (Finding& f : findings(m))
      if (f.pose == p && (!worst || f.excess() / std::max(f.limit, 1e-9) > worst->excess() / std::max(worst->limit, 1e-9)))
        worst = std::move(f);
    return worst;
  }

 private:
  body::BodyModelPtr model_;
  const RobotDescription& robot_;
  AnalysisOptions options_;
};

std::string finding_detail(const Finding& f) {
  std::string unit = f.unit == "rad/s^2" ? " rad/s^2" : f.unit.empty() ? "" : " " + f.unit;
  const int digits = f.unit == "rad/s^2" ? 0 : 2;
  return std::string(to_string(f.kind)) + ": " + (f.subject.empty() ? "" : f.subject + " ") +
         format_fixed(std::fabs(f.value), digits) + unit + ", max " + format_fixed(f.limit, digits) + unit;
}

// bisects the time of `poses` (one factor for all): the shortest (within tolerance, rounded up to
// a millisecond) with no finding on pose `judged`; false when even max_factor does not help (the
// motion is left as it was)
bool stretch_poses(Motion& m, const std::vector<int>& poses, int judged, const Judge& judge, const StretchOptions& o,
                   const Finding& found, std::vector<FixChange>& changes) {
  std::vector<double> original;
  for (int p : poses) {
    const double t = m.poses[static_cast<std::size_t>(p)].time;
    if (!(t > 0) || !std::isfinite(t)) return false;
    original.push_back(t);
  }
  auto set = [&](double factor, bool round) {
    for (std::size_t i = 0; i < poses.size(); ++i) {
      const double t = std::min(max_transition_time, original[i] * factor);
      m.poses[static_cast<std::size_t>(poses[i])].time = round ? std::min(max_transition_time, round_up_ms(t)) : t;
    }
  };
  auto ok = [&](double factor, bool round = false) {
    set(factor, round);
    return !judge.on_pose(m, judged);
  };
  const double longest = std::min(o.max_factor, max_transition_time / *std::max_element(original.begin(), original.end()));
  if (!(longest > 1) || !ok(longest)) {
    set(1, false);
    return false;
  }
  double lo = 1, hi = longest;
  const double shortest = *std::min_element(original.begin(), original.end());
  while (hi - lo > std::max(kMillisecond / 2 / shortest, o.tolerance)) {
    const double mid = std::sqrt(lo * hi);  // the factor bisected geometrically
    (ok(mid) ? hi : lo) = mid;
  }
  // rounded up to the millisecond; a rounding that breaks it again takes the next millisecond
  double factor = hi;
  while (!ok(factor, true) && factor < longest) factor = std::min(longest, factor + kMillisecond / shortest);
  set(factor, true);
  for (std::size_t i = 0; i < poses.size(); ++i)
    changes.push_back({poses[i], -1, original[i], m.poses[static_cast<std::size_t>(poses[i])].time, found.kind,
                       finding_detail(found)});
  return true;
}

FixResult run_stretch(const Motion& motion, const body::BodyModelPtr& model, const RobotDescription& robot,
                      const AnalysisOptions& analysis, const StretchOptions& o, int only_pose) {
  FixResult out;
  out.motion = motion;
  const Judge judge(model, robot, analysis, o);
  if (judge.empty() || motion.joints != robot.joint_names()) return out;
  std::set<int> given_up;
  // earliest first: stretching a transition changes the speeds its neighbours start and end with
  for (std::size_t round = 0; round < 2 * motion.poses.size() + 2; ++round) {
    std::optional<Finding> next;
    for (Finding& f : judge.findings(out.motion))
      if (f.pose >= 0 && !given_up.count(f.pose) && (only_pose < 0 || f.pose == only_pose)) {
        next = std::move(f);
        break;  // sorted by time
      }
    if (!next) break;
    const int p = next->pose;
    // that transition; else (a speed step between two transitions) it and the one before
    if (!stretch_poses(out.motion, {p}, p, judge, o, *next, out.changes) &&
        (p == 0 || !stretch_poses(out.motion, {p - 1, p}, p, judge, o, *next, out.changes)))
      given_up.insert(p);
  }
  // the same transition stretched in two rounds is one change
  std::vector<FixChange> merged;
  for (const FixChange& c : out.changes) {
    auto same = std::find_if(merged.begin(), merged.end(), [&](const FixChange& m) { return m.pose == c.pose && m.joint == c.joint; });
    if (same == merged.end())
      merged.push_back(c);
    else
      same->after = c.after;
  }
  std::sort(merged.begin(), merged.end(), [](const FixChange& a, const FixChange& b) { return a.pose < b.pose; });
  out.changes = std::move(merged);
  for (Finding& f : judge.findings(out.motion))
    if (only_pose < 0 || f.pose == only_pose) out.unfixed.push_back(std::move(f));
  return out;
}

}  // namespace

bool stretchable(FindingKind kind) {
  return kind == FindingKind::velocity || kind == FindingKind::acceleration || kind == FindingKind::torque;
}

FixResult stretch(const Motion& motion, const body::BodyModelPtr& model, const AnalysisOptions& analysis,
                  const StretchOptions& options) {
  return run_stretch(motion, model, model->robot(), analysis, options, -1);
}

FixResult stretch(const Motion& motion, const RobotDescription& robot, const AnalysisOptions& analysis,
                  const StretchOptions& options) {
  body::BodyModelPtr model;
  if (!robot.model_file.empty()) model = body::BodyModel::load(robot, nullptr);
  return run_stretch(motion, model, robot, analysis, options, -1);
}

FixResult stretch_pose(const Motion& motion, const body::BodyModelPtr& model, const AnalysisOptions& analysis, int pose,
                       const StretchOptions& options) {
  if (pose < 0 || static_cast<std::size_t>(pose) >= motion.poses.size()) return {motion, {}, {}};
  return run_stretch(motion, model, model->robot(), analysis, options, pose);
}

FixResult clamp(const Motion& motion, const RobotDescription& robot, double margin, int only_pose) {
  FixResult out;
  out.motion = motion;
  if (motion.joints != robot.joint_names()) return out;
  margin = std::isfinite(margin) ? std::max(0.0, margin) : 0.0;
  // a joint sharing a motor follows its dominant joint (check's `limit` finding): as the robot plays it
  std::vector<std::pair<int, int>> followers;  // (follower, dominant), with the sign
  std::vector<double> signs;
  for (const auto& c : robot.default_couplings)
    if (c.mechanical) {
      followers.emplace_back(c.left_dominant ? c.right : c.left, c.left_dominant ? c.left : c.right);
      signs.push_back(c.kind == CouplingKind::mirrored ? -1.0 : 1.0);
    }
  for (std::size_t p = 0; p < out.motion.poses.size(); ++p) {
    if (only_pose >= 0 && static_cast<int>(p) != only_pose) continue;
    auto& values = out.motion.poses[p].values;
    for (std::size_t j = 0; j < robot.size() && j < values.size(); ++j) {
      auto& value = values[j];
      if (!value || !std::isfinite(*value)) continue;
      const Joint& joint = robot.joints[j];
      double lo = joint.min + margin, hi = joint.max - margin;
      if (lo > hi) lo = hi = (joint.min + joint.max) / 2;
      const double to = std::clamp(*value, lo, hi);
      if (to == *value) continue;
      const bool outside = !joint.within_limits(*value);
      out.changes.push_back({static_cast<int>(p), static_cast<int>(j), *value, to, FindingKind::limit,
                             std::string(outside ? "outside" : "within " + format_double(margin) + " rad of") +
                                 " its limits [" + format_fixed(joint.min, 4) + ", " + format_fixed(joint.max, 4) + "]"});
      value = to;
    }
    for (std::size_t c = 0; c < followers.size(); ++c) {
      const auto [fol, dom] = followers[c];
      const auto f = static_cast<std::size_t>(fol), d = static_cast<std::size_t>(dom);
      if (f >= values.size() || d >= values.size() || !values[f] || !values[d]) continue;
      const double want = signs[c] * *values[d];
      if (std::fabs(*values[f] - want) <= 0.01) continue;  // as check: more than sensor noise
      out.changes.push_back({static_cast<int>(p), fol, *values[f], want, FindingKind::limit,
                             "shares a motor with " + robot.joints[d].name + ", which the robot follows"});
      values[f] = want;
    }
  }
  return out;
}

std::string describe(const FixChange& c, const Motion& motion, const RobotDescription& robot) {
  const std::string where = pose_words(motion, c.pose);
  if (c.joint < 0)
    return where + ": time " + format_fixed(c.before, 3) + " s -> " + format_fixed(c.after, 3) + " s (" + c.detail + ")";
  const std::string name = static_cast<std::size_t>(c.joint) < robot.size() ? robot.joints[static_cast<std::size_t>(c.joint)].name : "?";
  return where + ": " + name + " " + format_fixed(c.before, 4) + " -> " + format_fixed(c.after, 4) + " rad (" + c.detail + ")";
}

}  // namespace kme::analysis
