// kme refine: CMA-ES (cmaes.cpp) over a motion's transition times and joint offsets, every candidate
// scored on the same K randomized robots (robust.cpp's draw_perturbation with one seed: common
// random numbers). Each (candidate, trial) rollout lands in its own slot (rollout_runner.hpp), so
// the result does not depend on the number of threads or processes. The objective and the bounds:
// docs/refine.md.
#include "kme/analysis/refine.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>

#include "kme/analysis/analysis.hpp"
#include "kme/analysis/cmaes.hpp"
#include "kme/check.hpp"

namespace kme::analysis {
namespace {

// one decision variable, in [-1, 1] (0 = the seed): a transition's time, or a joint offset of one
// pose (a mirrored pair: both joints, the partner signed as the mirror map says)
struct Variable {
  bool time = false;
  int pose = -1;
  std::vector<std::pair<int, double>> joints;  // joint index, sign
};

// the joint that moves with `j` (and its sign), or -1: the motor it shares, else its mirror partner
std::pair<int, double> partner_of(const RobotDescription& robot, int j, bool asymmetric) {
  for (const auto& c : robot.default_couplings) {
    if (!c.mechanical) continue;
    const double sign = c.kind == CouplingKind::mirrored ? -1.0 : 1.0;
    if (c.left == j) return {c.right, sign};
    if (c.right == j) return {c.left, sign};
  }
  if (asymmetric || j >= static_cast<int>(robot.mirror_index.size())) return {-1, 0};
  const int m = robot.mirror_index[static_cast<std::size_t>(j)];
  if (m < 0 || m == j) return {-1, 0};
  return {m, static_cast<double>(robot.joints[static_cast<std::size_t>(j)].mirror_sign)};
}

bool wanted(const RobotDescription& robot, int j, const std::vector<std::string>& names) {
  return names.empty() || std::find(names.begin(), names.end(), robot.joints[static_cast<std::size_t>(j)].name) != names.end();
}

// the variables: per pose its time, then its joint groups; a lying start's first pose is where the
// robot lies, so it is left alone
std::vector<Variable> make_variables(const Motion& motion, const RobotDescription& robot, const RefineOptions& o) {
  std::vector<Variable> vars;
  const int first = o.trials.check.start.lying() ? 1 : 0;
  for (int p = first; p < static_cast<int>(motion.poses.size()); ++p) {
    if (o.vary_time) vars.push_back({true, p, {}});
    if (!o.vary_joints) continue;
    const auto& values = motion.poses[static_cast<std::size_t>(p)].values;
    std::vector<char> taken(values.size(), 0);
    for (int j = 0; j < static_cast<int>(values.size()); ++j) {
      if (taken[static_cast<std::size_t>(j)] || !values[static_cast<std::size_t>(j)] || !wanted(robot, j, o.joints)) continue;
      taken[static_cast<std::size_t>(j)] = 1;
      // a joint that is its own mirror with the sign turned (HeadYaw) stays as it is in a mirrored
      // search: any offset would turn the motion to one side
      const auto ju = static_cast<std::size_t>(j);
      if (!o.asymmetric && ju < robot.mirror_index.size() && robot.mirror_index[ju] == j && robot.joints[ju].mirror_sign < 0)
        continue;
      Variable v{false, p, {{j, 1.0}}};
      const auto [m, sign] = partner_of(robot, j, o.asymmetric);
      if (m >= 0 && m < static_cast<int>(values.size()) && !taken[static_cast<std::size_t>(m)] &&
          values[static_cast<std::size_t>(m)]) {
        v.joints.push_back({m, sign});
        taken[static_cast<std::size_t>(m)] = 1;
      }
      vars.push_back(std::move(v));
    }
  }
  return vars;
}

// the peak speed of a unit move in unit time, by interpolation (linear 1, cubic 1.5, ...)
double peak_speed_factor(Interpolation kind) {
  switch (kind) {
    case Interpolation::linear: return 1.0;
    case Interpolation::minimum_jerk: return 1.875;
    case Interpolation::sine: return std::numbers::pi / 2;
    default: return 1.5;
  }
}

// s: the time pose p's transition needs at the joints' velocity limits (0: unknown or pose 0)
std::vector<double> needed_times(const Motion& motion, const RobotDescription& robot) {
  std::vector<double> need(motion.poses.size(), 0.0);
  std::vector<double> held = robot.rest_pose();
  for (std::size_t p = 0; p < motion.poses.size(); ++p) {
    const auto& pose = motion.poses[p];
    for (std::size_t j = 0; j < pose.values.size() && j < held.size(); ++j) {
      if (!pose.values[j]) continue;
      const double vmax = robot.joints[j].max_velocity;
      if (p > 0 && vmax > 0) need[p] = std::max(need[p], std::fabs(*pose.values[j] - held[j]) * peak_speed_factor(pose.interpolation) / vmax);
      held[j] = *pose.values[j];
    }
  }
  return need;
}

// the candidate x applied to the seed: times scaled (never below what the speeds need, unless the
// seed already was: then never below the seed), offsets added within the joints' limits
Motion apply(const Motion& seed, const RobotDescription& robot, const std::vector<Variable>& vars, const Eigen::VectorXd& x,
             const RefineOptions& o, const std::vector<double>& seed_need) {
  Motion m = seed;
  for (std::size_t i = 0; i < vars.size(); ++i) {
    const Variable& v = vars[i];
    auto& pose = m.poses[static_cast<std::size_t>(v.pose)];
    if (v.time) {
      pose.time *= x(static_cast<Eigen::Index>(i)) >= 0 ? std::pow(o.max_time_scale, x(static_cast<Eigen::Index>(i)))
                                                        : std::pow(o.min_time_scale, -x(static_cast<Eigen::Index>(i)));
      continue;
    }
    for (const auto& [j, sign] : v.joints) {
      auto& value = pose.values[static_cast<std::size_t>(j)];
      *value = robot.joints[static_cast<std::size_t>(j)].clamp(*value + sign * o.max_offset * x(static_cast<Eigen::Index>(i)));
    }
  }
  const std::vector<double> need = needed_times(m, robot);
  for (std::size_t p = 0; p < m.poses.size(); ++p) {
    const double original = seed.poses[p].time;
    const double floor = original + 1e-12 >= seed_need[p] ? need[p] : std::min(need[p], original);
    double& t = m.poses[p].time;
    t = std::max(t, floor);
    if (t != original) t = std::max(0.001, std::ceil(t * 1000 - 1e-9) / 1000);  // the millisecond files keep
  }
  return m;
}

// the kinematic findings (limits, speeds, times) and the body pairs that collide
struct Kinematics {
  std::size_t findings = 0;
  std::vector<std::string> pairs;  // the body pairs that collide, sorted
};
Kinematics kinematics(const Motion& m, const body::BodyModelPtr& body, const RefineOptions& o) {
  Kinematics k;
  CheckOptions c;
  c.rate = o.trials.check.rate;
  k.findings = check_findings(m, body->robot(), c).size();
  if (o.check_collisions) {
    AnalysisOptions a;
    a.check.rate = o.trials.check.rate;
    a.kinds = {FindingKind::collision};
    for (const auto& f : analyze(m, body, a).findings) k.pairs.push_back(f.subject);
    std::sort(k.pairs.begin(), k.pairs.end());
    k.pairs.erase(std::unique(k.pairs.begin(), k.pairs.end()), k.pairs.end());
  }
  return k;
}

// how many body pairs collide in `k` that do not in the seed
std::size_t new_pairs(const Kinematics& k, const Kinematics& seed) {
  std::size_t n = 0;
  for (const auto& p : k.pairs) n += std::binary_search(seed.pairs.begin(), seed.pairs.end(), p) ? 0 : 1;
  return n;
}

// a trial's secondary cost in [0, 1]: successes below 0.5 (faster, less torque), failures above
// (nearer to success); docs/refine.md
double secondary(const RolloutResult& r, SimGoal goal, double horizon, double tolerance) {
  const double late = horizon > 0 ? std::min(1.0, r.fall_time / horizon) : 0.0;  // a later fall is nearer
  if (goal == SimGoal::stand_up) {
    if (r.success) return 0.5 * (0.8 * std::min(1.0, std::max(0.0, r.stood_up_time) / horizon) + 0.2 * r.torque);
    const double progress = r.fell ? std::max(r.height, 0.75 + 0.25 * late) : r.height;
    return 0.5 + 0.5 * (1 - progress);
  }
  if (r.success) {
    const double end = goal == SimGoal::end_pose && tolerance > 0 ? std::min(1.0, r.end_error / tolerance) : 0.0;
    return 0.5 * (0.5 * r.torque + 0.5 * end);
  }
  if (r.fell) return 0.5 + 0.5 * (1 - late);
  return 0.5 + 0.25 * std::min(1.0, r.end_error);
}

RefineScore score_of(const std::vector<RolloutResult>& rs, SimGoal goal, double horizon, double tolerance) {
  RefineScore s;
  s.trials = static_cast<int>(rs.size());
  double sec = 0, up = 0, fall = 0;
  int ups = 0, falls = 0;
  for (const auto& r : rs) {
    s.successes += r.success ? 1 : 0;
    sec += secondary(r, goal, horizon, tolerance);
    s.peak_torque += r.torque;
    if (r.success && r.stood_up_time >= 0) up += r.stood_up_time, ++ups;
    if (r.fell) fall += r.fall_time, ++falls;
  }
  const double k = std::max(1, s.trials);
  s.success_rate = s.successes / k;
  s.peak_torque /= k;
  s.upright_time = ups ? up / ups : -1;
  s.fall_time = falls ? fall / falls : -1;
  s.score = (1 - s.success_rate) + 1e-3 * sec / k;
  return s;
}

// the rollouts of every candidate on every trial, by the runner: rollout i is candidate i / K on
// trial i % K; "" or why not every result came back
std::string simulate_all(const std::vector<const Motion*>& motions, const body::BodyModelPtr& body, const SimCheckOptions& check,
                         const std::vector<SimPerturbation>& robots, RolloutRunner& runner,
                         std::vector<std::vector<RolloutResult>>& out) {
  const std::size_t k = robots.size();
  std::uint64_t batch = fingerprint_bytes(&k, sizeof k);
  for (const auto& p : robots) batch = fingerprint_bytes(&p.noise_seed, sizeof p.noise_seed, batch);  // drawn from the seed
  for (const Motion* m : motions) batch = fingerprint_motion(*m, batch);
  std::vector<RolloutResult> flat;
  const std::string error = runner.run(
      motions.size() * k, batch, [&](std::size_t i) { return rollout_result(simulate(*motions[i / k], body, check, &robots[i % k])); },
      flat);
  out.assign(motions.size(), std::vector<RolloutResult>(k));
  if (!error.empty()) return error;
  for (std::size_t i = 0; i < flat.size(); ++i) out[i / k][i % k] = std::move(flat[i]);
  return {};
}

// the largest change per joint (over the poses) and per pose (over the joints)
void describe_changes(const Motion& before, const Motion& after, RefineReport& r) {
  const std::size_t joints = before.joints.size();
  std::vector<RefineJointChange> per_joint(joints);
  for (std::size_t p = 0; p < before.poses.size(); ++p) {
    const auto &a = before.poses[p], &b = after.poses[p];
    RefinePoseChange pc{static_cast<int>(p), a.time, b.time, "", 0};
    for (std::size_t j = 0; j < joints && j < a.values.size(); ++j) {
      if (!a.values[j] || !b.values[j]) continue;
      const double d = *b.values[j] - *a.values[j];
      if (std::fabs(d) > std::fabs(pc.joint_change)) pc.joint_change = d, pc.joint = before.joints[j];
      auto& jc = per_joint[j];
      if (std::fabs(d) > std::fabs(jc.after - jc.before)) jc = {before.joints[j], static_cast<int>(p), *a.values[j], *b.values[j]};
    }
    r.pose_changes.push_back(pc);
  }
  for (auto& jc : per_joint)
    if (!jc.joint.empty()) r.joint_changes.push_back(jc);
  std::stable_sort(r.joint_changes.begin(), r.joint_changes.end(), [](const auto& x, const auto& y) {
    return std::fabs(x.after - x.before) > std::fabs(y.after - y.before);
  });
}

std::string validate(const Motion& motion, const body::BodyModelPtr& body, const RefineOptions& o) {
  if (!body) return "no physics model";
  if (motion.poses.empty()) return "the motion has no poses";
  if (motion.joints != body->robot().joint_names()) return "the motion's joints are not those of robot '" + body->robot().name + "'";
  if (o.trials.trials < 1) return "no trials per candidate (give at least 1)";
  if (o.budget < 2L * o.trials.trials)
    return "a budget of " + std::to_string(o.budget) + " rollouts is less than two candidates of " +
           std::to_string(o.trials.trials) + " trials (raise --budget or lower --trials-per-candidate)";
  if (!(o.min_time_scale > 0 && o.min_time_scale <= 1 && o.max_time_scale >= 1)) return "time bounds must hold 1 (0 < min <= 1 <= max)";
  if (!(o.max_offset >= 0)) return "the joint offset bound must be >= 0";
  for (const auto& name : o.joints)
    if (body->robot().index_of(name) < 0) return "--joints: '" + name + "' is not a joint of robot '" + body->robot().name + "'";
  return {};
}

}  // namespace

RefineReport refine(const Motion& motion, const body::BodyModelPtr& body, const RefineOptions& o) {
  RefineReport r;
  const auto wall_start = std::chrono::steady_clock::now();
  r.motion = motion;
  r.error = validate(motion, body, o);
  if (!r.error.empty()) return r;
  const RobotDescription& robot = body->robot();

  // the trials: one sim check, K robots drawn once (every candidate sees the same)
  SimCheckOptions check = o.trials.check;
  check.stop_at_fall = true;
  check.keep_series = false;
  check.goal = resolve_goal(check.goal, check.start, true);
  r.goal = check.goal;
  std::vector<SimPerturbation> robots;
  for (int i = 0; i < o.trials.trials; ++i)
    robots.push_back(draw_perturbation(*body, o.trials.ranges, check.rate, o.trials.seed, i, nullptr));
  ThreadRunner threads(o.trials.jobs);
  RolloutRunner& runner = o.trials.runner ? *o.trials.runner : threads;
  r.jobs = runner.threads();
  r.processes = runner.processes();
  const double horizon = o.max_time_scale * motion.duration() + check.settle;

  // the variables
  const std::vector<Variable> vars = make_variables(motion, robot, o);
  r.variables = static_cast<int>(vars.size());
  for (const auto& v : vars) (v.time ? r.time_variables : r.joint_variables) += 1;
  if (vars.empty()) {
    r.error = "nothing to vary (see --vary and --joints)";
    return r;
  }

  // the seed, on the same trials
  const std::vector<double> seed_need = needed_times(motion, robot);
  const Kinematics seed_kin = kinematics(motion, body, o);
  std::vector<std::vector<RolloutResult>> seed_results;
  if (const std::string lost = simulate_all({&motion}, body, check, robots, runner, seed_results); !lost.empty()) {
    r.error = "not simulated: " + lost;
    return r;
  }
  const auto& seed_rollouts = seed_results.front();
  for (const auto& t : seed_rollouts)
    if (!t.error.empty()) {
      r.error = "not simulated: " + t.error;
      return r;
    }
  r.before = score_of(seed_rollouts, check.goal, horizon, check.end_tolerance);
  r.after = r.before;
  r.rollouts = o.trials.trials;
  r.candidates = 1;

  // CMA-ES in [-1, 1]^n from the seed
  const auto n = static_cast<Eigen::Index>(vars.size());
  CmaesOptions co;
  co.sigma = o.sigma;
  co.seed = o.seed;
  co.lambda = o.lambda;
  co.lower = Eigen::VectorXd::Constant(n, -1.0);
  co.upper = Eigen::VectorXd::Constant(n, 1.0);
  Cmaes es(Eigen::VectorXd::Zero(n), co);
  r.lambda = es.lambda();
  const long k = o.trials.trials;
  const long max_generations = o.budget / k + 1;  // rejected candidates cost no rollout: bound the loop
  while (r.rollouts + es.lambda() * k <= o.budget && r.generations < max_generations) {
    // stopped from outside: the best so far, between generations only (deterministic)
    if (o.cancelled && o.cancelled()) {
      r.cancelled = true;
      break;
    }
    const auto& xs = es.ask();
    std::vector<Motion> motions;
    std::vector<double> values(xs.size());
    std::vector<const Motion*> simulated;
    std::vector<std::size_t> which;
    for (std::size_t c = 0; c < xs.size(); ++c) motions.push_back(apply(motion, robot, vars, xs[c], o, seed_need));
    // the kinematic checks first: a candidate worse there than the seed is not simulated
    for (std::size_t c = 0; c < xs.size(); ++c) {
      const Kinematics kin = kinematics(motions[c], body, o);
      const std::size_t pairs = new_pairs(kin, seed_kin);
      const std::size_t excess = (kin.findings > seed_kin.findings ? kin.findings - seed_kin.findings : 0) + pairs;
      if (excess > 0) {
        values[c] = 2.0 + 0.01 * static_cast<double>(excess);
        ++r.rejected;
        r.rejected_kinematic += kin.findings > seed_kin.findings ? 1 : 0;
        r.rejected_collision += pairs > 0 ? 1 : 0;
        continue;
      }
      simulated.push_back(&motions[c]);
      which.push_back(c);
    }
    std::vector<std::vector<RolloutResult>> results;
    if (const std::string lost = simulate_all(simulated, body, check, robots, runner, results); !lost.empty()) {
      r.error = "not simulated: " + lost;
      return r;
    }
    for (std::size_t s = 0; s < results.size(); ++s) {
      const RefineScore score = score_of(results[s], check.goal, horizon, check.end_tolerance);
      values[which[s]] = score.score;
      if (score.score < r.after.score) {
        r.after = score;
        r.motion = motions[which[s]];
        r.improved = true;
      }
    }
    r.rollouts += static_cast<long>(simulated.size()) * k;
    r.candidates += static_cast<long>(xs.size());
    es.tell(values);
    ++r.generations;
    if (o.progress)
      o.progress({r.generations, r.candidates, r.rollouts, r.rejected, r.after.score, r.after.success_rate, r.before.success_rate});
  }
  describe_changes(motion, r.motion, r);
  r.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return r;
}

}  // namespace kme::analysis
