// Robustness trials: the physics check (sim_check.cpp) on randomized robots, in parallel. Each
// trial draws its robot from its own generator, seeded from (seed, trial), in a fixed order, and
// its result lands in its own slot (rollout_runner.hpp): the report is the same whatever the number
// of threads or processes.
#include "kme/analysis/robust.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <numeric>

#include <mujoco/mujoco.h>

#include "sim_check_hardware.hpp"

namespace kme::analysis {
namespace {

// one generator per trial: splitmix64 of the seed, then of the trial index
std::uint64_t trial_seed(std::uint64_t seed, int trial) {
  detail::Random a(seed);
  detail::Random b(a.next() ^ (0xD1B54A32D192ED03ull * (static_cast<std::uint64_t>(trial) + 1)));
  return b.next();
}

// a link's size: the diameter of its largest geom's bounding sphere (0 without geoms)
double link_size(const mjModel* m, int b) {
  double r = 0;
  for (int g = 0; g < m->ngeom; ++g)
    if (m->geom_bodyid[g] == b) r = std::max(r, m->geom_rbound[g]);
  return 2 * r;
}

}  // namespace

const std::vector<std::string>& trial_parameter_names() {
  static const std::vector<std::string> names = {"mass",     "com_x",   "com_y",   "friction", "strength",
                                                 "damping",  "latency", "noise",   "jitter"};
  return names;
}

std::vector<double> trial_parameter_values(const TrialParameters& p) {
  return {p.mass, p.com_x, p.com_y, p.friction, p.strength, p.damping, p.latency, p.noise, p.jitter};
}

SimPerturbation draw_perturbation(const body::BodyModel& body, const RobustRanges& g, double rate,
                                  std::uint64_t seed, int trial, TrialParameters* summary) {
  const mjModel* m = body.model();
  detail::Random rng(trial_seed(seed, trial));
  SimPerturbation p;
  TrialParameters s;
  // links: mass, then the centre of mass offset per axis
  const auto nb = static_cast<std::size_t>(m->nbody);
  p.body_mass.assign(nb, 1.0);
  p.body_com.assign(nb, {0, 0, 0});
  double mass = 0, scaled = 0, cx = 0, cy = 0;
  for (int b = 1; b < m->nbody; ++b) {
    const auto i = static_cast<std::size_t>(b);
    p.body_mass[i] = 1.0 + rng.uniform(-g.mass, g.mass);
    const double size = link_size(m, b);
    for (auto& c : p.body_com[i]) c = rng.uniform(-g.com, g.com) * size;
    mass += m->body_mass[b];
    scaled += m->body_mass[b] * p.body_mass[i];
    cx += m->body_mass[b] * p.body_com[i][0];
    cy += m->body_mass[b] * p.body_com[i][1];
  }
  s.mass = mass > 0 ? scaled / mass : 1.0;
  s.com_x = mass > 0 ? cx / mass : 0.0;
  s.com_y = mass > 0 ? cy / mass : 0.0;
  p.friction = s.friction = 1.0 + rng.uniform(-g.friction, g.friction);
  // servos
  const std::size_t n = body.joint_count();
  p.servo_strength.resize(n);
  p.servo_damping.resize(n);
  for (std::size_t j = 0; j < n; ++j) {
    p.servo_strength[j] = 1.0 + rng.uniform(-g.strength, g.strength);
    p.servo_damping[j] = 1.0 + rng.uniform(-g.damping, g.damping);
  }
  s.strength = n ? std::accumulate(p.servo_strength.begin(), p.servo_strength.end(), 0.0) / static_cast<double>(n) : 1.0;
  s.damping = n ? std::accumulate(p.servo_damping.begin(), p.servo_damping.end(), 0.0) / static_cast<double>(n) : 1.0;
  // timing and sensors
  p.latency_cycles = static_cast<int>(std::llround(rng.uniform(0.0, g.latency) * rate));
  s.latency = static_cast<double>(p.latency_cycles) / rate;
  p.position_noise = s.noise = rng.uniform(0.0, g.position_noise);
  p.imu_noise = rng.uniform(0.0, g.imu_noise);
  p.noise_seed = rng.next();
  // the start pose
  p.start_offset.resize(n);
  double sq = 0;
  for (std::size_t j = 0; j < n; ++j) {
    p.start_offset[j] = rng.uniform(-g.jitter, g.jitter);
    sq += p.start_offset[j] * p.start_offset[j];
  }
  s.jitter = n ? std::sqrt(sq / static_cast<double>(n)) : 0.0;
  // a lying start's torso (used only when the start lies)
  p.start_roll = rng.uniform(-g.lying_tilt, g.lying_tilt);
  p.start_pitch = rng.uniform(-g.lying_tilt, g.lying_tilt);
  p.start_drop = rng.uniform(0.0, g.drop);
  if (summary) *summary = s;
  return p;
}

RobustReport run_trials(const Motion& motion, const body::BodyModelPtr& body, const RobustOptions& o) {
  RobustReport r;
  const auto wall_start = std::chrono::steady_clock::now();
  if (!body) {
    r.error = "no physics model";
    return r;
  }
  if (o.trials < 1) {
    r.error = "no trials";
    return r;
  }
  r.trials = o.trials;
  r.results.resize(static_cast<std::size_t>(o.trials));
  SimCheckOptions check = o.check;
  check.stop_at_fall = true;  // a fall decides the trial
  check.keep_series = false;
  check.goal = resolve_goal(check.goal, check.start, true);

  // the runner runs every trial (this process's threads, or every process of an MPI job); trial i
  // draws from (seed, i) wherever it runs
  ThreadRunner threads(o.jobs);
  RolloutRunner& runner = o.runner ? *o.runner : threads;
  r.jobs = std::clamp(runner.threads(), 1, o.trials);
  r.processes = runner.processes();
  std::vector<RolloutResult> rollouts;
  std::uint64_t batch = fingerprint_bytes(&o.seed, sizeof o.seed);  // the seed, the ranges, the timing, the motion
  batch = fingerprint_bytes(&o.ranges, sizeof o.ranges, batch);
  for (const double v : {check.rate, check.settle}) batch = fingerprint_bytes(&v, sizeof v, batch);
  batch = fingerprint_motion(motion, batch);
  const std::string lost = runner.run(
      r.results.size(), batch,
      [&](std::size_t i) {
        const SimPerturbation p = draw_perturbation(*body, o.ranges, check.rate, o.seed, static_cast<int>(i), nullptr);
        return rollout_result(simulate(motion, body, check, &p));
      },
      rollouts);
  if (!lost.empty()) {
    r.error = lost;
    return r;
  }
  for (std::size_t i = 0; i < r.results.size(); ++i) {
    TrialResult& t = r.results[i];
    const RolloutResult& s = rollouts[i];
    t.trial = static_cast<int>(i);
    draw_perturbation(*body, o.ranges, check.rate, o.seed, t.trial, &t.parameters);  // its summary, drawn again
    t.error = s.error;
    t.fell = s.fell;
    t.completed = s.completed;
    t.fall_time = s.fall_time;
    t.fall_pose = s.fall_pose;
    t.end_error = s.end_error;
    t.success = s.success;
    t.verdict = s.verdict;
    t.stood_up = s.stood_up_time >= 0;
  }
  for (const auto& t : r.results)
    if (!t.error.empty()) {
      r.error = "trial " + std::to_string(t.trial + 1) + ": " + t.error;
      return r;
    }

  // the success rate, where failures start
  std::map<std::pair<int, std::string>, int> where;
  for (const auto& t : r.results) {
    if (t.success) {
      ++r.successes;
      continue;
    }
    if (t.fell)
      ++where[{t.fall_pose, "fall"}];
    else
      ++where[{-1, check.goal == SimGoal::stand_up ? "stand_up" : "end_pose"}];
  }
  r.success_rate = static_cast<double>(r.successes) / static_cast<double>(r.trials);
  for (const auto& [key, count] : where) r.failure_poses.push_back({key.first, key.second, count});
  std::stable_sort(r.failure_poses.begin(), r.failure_poses.end(),
                   [](const FailurePose& a, const FailurePose& b) { return a.count > b.count; });

  // the weakest parameters: per parameter, the trials in thirds by its value (ties by trial)
  const auto& names = trial_parameter_names();
  std::vector<std::vector<double>> values;
  for (const auto& t : r.results) values.push_back(trial_parameter_values(t.parameters));
  const auto count = static_cast<std::size_t>(r.trials);
  for (std::size_t k = 0; k < names.size() && count >= 3; ++k) {
    std::vector<std::size_t> order(count);
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return values[a][k] < values[b][k]; });
    ParameterEffect e;
    e.name = names[k];
    e.low = values[order.front()][k];
    e.high = values[order.back()][k];
    if (e.high == e.low) continue;  // not varied
    const char* third_names[3] = {"low", "middle", "high"};
    int failed_total = 0;
    for (const auto& t : r.results) failed_total += t.success ? 0 : 1;
    // the ends first, so a tie goes to an extreme
    for (int third : {0, 2, 1}) {
      const std::size_t from = count * static_cast<std::size_t>(third) / 3, to = count * static_cast<std::size_t>(third + 1) / 3;
      int failed = 0;
      for (std::size_t i = from; i < to; ++i) failed += r.results[order[i]].success ? 0 : 1;
      const double in = to > from ? static_cast<double>(failed) / static_cast<double>(to - from) : 0.0;
      const std::size_t others = count - (to - from);
      const double rest = others ? static_cast<double>(failed_total - failed) / static_cast<double>(others) : 0.0;
      if (e.worst_third.empty() || in - rest > e.worst_failure_rate - e.rest_failure_rate) {
        e.worst_third = third_names[third];
        e.worst_failure_rate = in;
        e.rest_failure_rate = rest;
      }
    }
    r.parameters.push_back(e);
  }
  std::stable_sort(r.parameters.begin(), r.parameters.end(), [](const ParameterEffect& a, const ParameterEffect& b) {
    return a.worst_failure_rate - a.rest_failure_rate > b.worst_failure_rate - b.rest_failure_rate;
  });
  r.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return r;
}

}  // namespace kme::analysis
