// kme/analysis/refine.hpp - `kme refine`: a hand-made motion as the seed of a search in simulation.
// CMA-ES (cmaes.hpp) varies each transition's time and each pose's joint offsets (mirrored pairs
// together) and scores every candidate on the same K randomized robots of `kme robust` (common
// random numbers: trial i of every candidate draws from (seed, i)). The best motion found is
// returned, never worse on those trials than the seed. Deterministic for a seed, whatever `jobs` or
// the runner (trials.runner: the processes of an MPI job, rollout_runner.hpp).
//
//   kme::analysis::RefineOptions o;  o.check.start.kind = SimStart::Kind::face_down;
//   o.check.goal = SimGoal::stand_up;  o.budget = 2000;  o.trials = 8;
//   auto r = kme::analysis::refine(motion, body, o);
//   r.motion (the refined motion), r.before / r.after, r.joint_changes, r.pose_changes
//
// The decision variables, the objective and the bounds: docs/refine.md.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "kme/analysis/robust.hpp"

namespace kme::analysis {

// after each generation: what has been evaluated and the best so far
struct RefineProgress {
  int generation = 0;
  long candidates = 0, rollouts = 0, rejected = 0;
  double best_score = 0, best_success_rate = 0, seed_success_rate = 0;
};

struct RefineOptions {
  // K (trials.trials), the robots' seed (trials.seed), jobs or runner, ranges, and the sim check with
  // its start and goal (automatic resolved as kme robust does)
  RobustOptions trials;
  long budget = 1000;                 // rollouts (simulated trials) in all, the seed's included
  std::uint64_t seed = 1;             // CMA-ES's generator (trials.seed seeds the robots)
  bool vary_time = true, vary_joints = true;
  bool asymmetric = false;            // each joint its own offset; else mirrored pairs move together
  std::vector<std::string> joints;    // offsets only for these (empty: every joint a pose sets)
  double min_time_scale = 0.5, max_time_scale = 2.0;  // per transition, of its seed time
  double max_offset = 0.3;            // rad, per joint and pose (and within the joint's limits)
  double sigma = 0.3;                 // CMA-ES's initial step, as a fraction of each bound
  int lambda = 0;                     // population; 0 = 4 + floor(3 ln n)
  bool check_collisions = true;       // reject candidates where body pairs collide that do not in the seed
  std::function<void(const RefineProgress&)> progress;  // after each generation (optional)
  // asked before each generation (optional): true stops the search there, the best so far is the
  // result (RefineReport::cancelled). Only between generations, so a cancelled search is the same
  // as one with the budget of the generations it ran. Under an MPI runner it must answer alike on
  // every rank (the editor, its one user, runs no MPI)
  std::function<bool()> cancelled;
};

// one motion on the K trials
struct RefineScore {
  double score = 0;          // lower is better: (1 - success rate) + 1e-3 * secondary (docs/refine.md)
  int trials = 0, successes = 0;
  double success_rate = 0;
  double upright_time = -1;  // s: mean time to upright of the trials that stood up (-1: none)
  double peak_torque = 0;    // mean over the trials of the largest peak torque / effort of a joint
  double fall_time = -1;     // s: mean fall time of the trials that fell (-1: none)
};

// the largest change of one joint over the poses, or of one pose over the joints
struct RefineJointChange {
  std::string joint;
  int pose = -1;             // 0-based, where it is largest
  double before = 0, after = 0;
};
struct RefinePoseChange {
  int pose = -1;
  double time_before = 0, time_after = 0;
  std::string joint;         // its largest joint change ("" = none)
  double joint_change = 0;   // rad, signed
};

struct RefineReport {
  std::string error;         // nothing refined: why
  Motion motion;             // the best motion found (the seed when nothing beat it)
  SimGoal goal = SimGoal::stand_up;
  RefineScore before, after;
  int variables = 0, time_variables = 0, joint_variables = 0, lambda = 0, generations = 0;
  long candidates = 0, rollouts = 0, rejected = 0;
  // of the rejected: with more limit, speed or time findings than the seed; colliding pairs it has not
  long rejected_kinematic = 0, rejected_collision = 0;
  bool improved = false;
  bool cancelled = false;    // RefineOptions::cancelled stopped it before the budget was spent
  std::vector<RefineJointChange> joint_changes;  // joints that changed, largest first
  std::vector<RefinePoseChange> pose_changes;    // by pose
  double wall = 0;           // s
  int jobs = 0;              // threads per process
  int processes = 1;         // the runner's (an MPI job's ranks; RefineOptions::trials.runner)
};

RefineReport refine(const Motion& motion, const body::BodyModelPtr& body, const RefineOptions& options);

}  // namespace kme::analysis
