// kme/analysis/robust.hpp - does a motion survive a robot that is not quite the model? N physics
// checks (sim_check.hpp) on randomized robots: the mass and centre of mass of each link, friction,
// each servo's strength and damping, command latency, sensor noise, the start pose. Trials run in
// parallel (each with its own simulator), and the result depends on the seed only, not on the
// number of threads or processes: trial i draws from a generator seeded with (seed, i).
//
//   kme::analysis::RobustOptions o;  o.trials = 100;  o.seed = 7;
//   auto r = kme::analysis::run_trials(motion, body, o);
//   r.success_rate, r.failure_poses, r.parameters (weakest first)
//
// Ranges and their defaults: docs/safety.md "Robustness".
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "kme/analysis/rollout_runner.hpp"
#include "kme/analysis/sim_check.hpp"

namespace kme::analysis {

// each trial draws uniformly within these (0 = that parameter stays as in the model)
struct RobustRanges {
  double mass = 0.10;            // ± fraction, each link's mass and inertia
  double com = 0.05;             // ± fraction of the link's size (its geoms' bounding diameter), per axis
  double friction = 0.20;        // ± fraction, the floor and sole friction (every geom's)
  double strength = 0.10;        // ± fraction, each servo's gain and force limit
  double damping = 0.20;         // ± fraction, each joint's damping
  double latency = 0.020;        // s: 0 .. latency, rounded to whole control cycles
  double position_noise = 0.002; // rad: standard deviation 0 .. this on the measured joint angles
  double imu_noise = 0.02;       // standard deviation 0 .. this on the IMU (m/s², rad/s, rad)
  double jitter = 0.02;          // ± rad, each joint of the start pose
  double lying_tilt = 0.05;      // ± rad: a lying start's torso tilted about the world's x and y
  double drop = 0.02;            // m: a lying start dropped from 0 .. this above the floor
};

struct RobustOptions {
  int trials = 20;
  std::uint64_t seed = 1;
  int jobs = 0;                  // threads; 0 = every core
  RolloutRunner* runner = nullptr;  // who runs the trials (an MPI job's processes); null = this process's `jobs` threads
  RobustRanges ranges;
  SimCheckOptions check;         // the start, rate, settle, end tolerance of every trial
};

// what one trial drew, summed up in one number per parameter (for the weakest-parameter report)
struct TrialParameters {
  double mass = 1;       // total mass scale
  double com_x = 0;      // m: mass-weighted mean offset of the links' centres of mass, x and y of their frames
  double com_y = 0;
  double friction = 1;
  double strength = 1;   // mean servo strength scale
  double damping = 1;    // mean damping scale
  double latency = 0;    // s, as applied (whole cycles)
  double noise = 0;      // rad, the joint angle noise's standard deviation
  double jitter = 0;     // rad, RMS of the start pose's offsets
};
// the names of TrialParameters' fields, in order, and their values
const std::vector<std::string>& trial_parameter_names();
std::vector<double> trial_parameter_values(const TrialParameters& p);

struct TrialResult {
  int trial = 0;
  bool success = false;  // the goal met (RobustOptions::check.goal; by default: stood up from a lying
                         // start, else did not fall, ended, and within the end tolerance of the last pose)
  bool fell = false, completed = false;
  double fall_time = 0;
  int fall_pose = -1;
  double end_error = 0;
  std::string verdict;   // SimReport::verdict, e.g. "did not stand up: torso at 0.056 m, ..."
  bool stood_up = false; // upright at the end, held
  std::string error;     // the simulator did not run: why
  TrialParameters parameters;
};

// a parameter's trials in thirds by its value: the third that failed most against the other two
struct ParameterEffect {
  std::string name;
  std::string worst_third;        // "low", "middle", "high"
  double worst_failure_rate = 0;  // in that third
  double rest_failure_rate = 0;   // in the other trials
  double low = 0, high = 0;       // the range of values drawn
};

struct FailurePose {
  int pose = -1;                  // 0-based pose being played when it fell; -1 = after the motion
  std::string kind;               // "fall", "end_pose" (ended away from the last pose or not at all)
  int count = 0;
};

struct RobustReport {
  std::string error;              // nothing ran: why
  int trials = 0, successes = 0;
  double success_rate = 0;
  std::vector<TrialResult> results;        // by trial
  std::vector<FailurePose> failure_poses;  // most first
  std::vector<ParameterEffect> parameters; // weakest first (largest worst - rest)
  int jobs = 0;                   // threads per process
  int processes = 1;              // the runner's (an MPI job's ranks)
  double wall = 0;                // s
};

// the perturbation trial `trial` of a run with `seed` draws (exposed for tests and the docs)
SimPerturbation draw_perturbation(const body::BodyModel& body, const RobustRanges& ranges, double rate,
                                  std::uint64_t seed, int trial, TrialParameters* summary);

RobustReport run_trials(const Motion& motion, const body::BodyModelPtr& body, const RobustOptions& options);

}  // namespace kme::analysis
