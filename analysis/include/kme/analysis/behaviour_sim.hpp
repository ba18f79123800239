// The physics check of a behaviour: `kme check FILE.kbeh --sim`. The behaviour runs on kme-server's
// control loop over the simulated robot, in lock-step, as kme-server would run it: each cycle the
// executor's BehaviourRunner (the one walker of behaviours) reads the torso's roll and pitch and the
// joints, and the motions it asks for go to the loop as plans (run_motion), stiffness to the loop.
// The report says which nodes ran, when each ended and how, and where the robot is at the end.
#pragma once

#include <string>
#include <vector>

#include "kme/analysis/robust.hpp"
#include "kme/analysis/sim_check.hpp"
#include "kme/behaviour_file.hpp"
#include "kme/body/model.hpp"

namespace kme::analysis {

struct BehaviourNodeRun {
  int node = -1;                 // in the tree
  std::size_t line = 0;          // in the file
  std::string what;              // "motion stand-up-from-front.kmotion", "wait until …", "choose"
  double ended = 0;              // s since the behaviour began
  bool ok = false;
};

struct BehaviourSimReport {
  std::string error;             // not simulated (no model, a motion that cannot play, …)
  std::string start;             // where the robot began ("face up")
  std::string status;            // "succeeded", "failed", "still running after N s"
  bool succeeded = false;        // the behaviour succeeded
  bool ended_upright = false;    // upright at the end (SimCheckOptions' thresholds)
  std::string posture;           // at the end
  double ended = 0;              // s: when the behaviour ended (or the limit)
  double simulated = 0;          // s simulated in all (the end + settle)
  double torso_height = 0, standing_height = 0;
  int falls = 0;                 // up, then down (as the physics check counts a fall)
  std::vector<BehaviourNodeRun> runs;  // every node that ended, in order
  std::string verdict;           // one line
};

// limit: the longest simulated run, s (a behaviour that loops forever ends there, still running)
BehaviourSimReport simulate_behaviour(const LoadedBehaviour& behaviour, const body::BodyModelPtr& body,
                                      const SimCheckOptions& options, double limit = 60.0,
                                      const SimPerturbation* perturbation = nullptr);

// kme robust FILE.kbeh: the behaviour on `options.trials` randomized robots (trial i draws what
// kme robust's trial i draws: draw_perturbation(seed, i)), in parallel threads; a trial succeeds
// when the behaviour succeeded and the robot is upright at the end
struct BehaviourTrial {
  int trial = 0;
  bool success = false;
  std::string status, posture, error;
  int falls = 0;
  double ended = 0;
};
struct BehaviourRobustReport {
  std::string error;
  int trials = 0, successes = 0, jobs = 1;
  double success_rate = 0, wall = 0;
  std::vector<BehaviourTrial> results;  // by trial
};
BehaviourRobustReport robust_behaviour(const LoadedBehaviour& behaviour, const body::BodyModelPtr& body,
                                       const RobustOptions& options, double limit = 60.0);

}  // namespace kme::analysis
