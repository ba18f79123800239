// kme/analysis/rollout_runner.hpp - who runs a batch of rollouts. `kme robust` and `kme refine` ask
// a runner to evaluate rollouts 0..count-1 (rollout i is (candidate, trial) = (i / K, i % K); each
// rollout draws its robot from its index, never from who runs it) and get the results back in index
// order. ThreadRunner runs them on this process's threads; MpiRunner (mpi_runner.hpp, built only
// with Open MPI) spreads them over the processes mpirun or srun started, every process getting every
// result. So a report depends on the seed only, not on the number of threads or processes.
//
//   kme::analysis::ThreadRunner runner(2);
//   std::vector<RolloutResult> results;
//   std::string error = runner.run(n, fingerprint, [&](std::size_t i) { return rollout_result(simulate(...)); }, results);
//
// docs/refine.md "Beyond one machine: Open MPI".
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "kme/analysis/sim_check.hpp"

namespace kme::analysis {

// what one rollout reports: what kme robust lists per trial and kme refine scores (kept small: it
// crosses processes)
struct RolloutResult {
  bool success = false;       // the goal met
  bool fell = false, completed = false;
  int fall_pose = -1;
  double fall_time = 0;
  double stood_up_time = -1;  // s: upright from then to the end (-1: not upright at the end)
  double height = 0;          // the torso's height at the end, a fraction of standing (0..1)
  double torque = 0;          // the largest peak torque / effort of a joint (0..1)
  double end_error = 0;       // rad
  std::string verdict;        // SimReport::verdict
  std::string error;          // not simulated: why
  bool operator==(const RolloutResult&) const = default;
};
RolloutResult rollout_result(const SimReport& report);

// rollout i, run on whichever thread of whichever process; it must not throw (an error goes into
// RolloutResult::error)
using RolloutFn = std::function<RolloutResult(std::size_t index)>;

class RolloutRunner {
 public:
  virtual ~RolloutRunner() = default;
  // every rollout of 0..count-1 run once, `results` (resized to count) by index on every process.
  // `fingerprint` names the batch and must be the same on every process (a process whose batch
  // differs is an error). Returns "" or why not every result came back (a lost process); then
  // `results` is incomplete.
  virtual std::string run(std::size_t count, std::uint64_t fingerprint, const RolloutFn& rollout,
                          std::vector<RolloutResult>& results) = 0;
  virtual int threads() const = 0;         // per process
  virtual int processes() const { return 1; }
  virtual bool root() const { return true; }  // the process that writes files and prints (rank 0)
};

// this process's threads: each takes the next index until none is left (jobs 0 = every core)
class ThreadRunner final : public RolloutRunner {
 public:
  explicit ThreadRunner(int jobs = 0);
  std::string run(std::size_t count, std::uint64_t fingerprint, const RolloutFn& rollout,
                  std::vector<RolloutResult>& results) override;
  int threads() const override { return jobs_; }

 private:
  int jobs_;
};

// `indices` (from 0..count-1, each once) run by `threads` threads; done(i) after each, on the thread
// that ran it, unless stop() is true before it starts (used by both runners)
void run_indices(const std::vector<std::size_t>& indices, int threads, const RolloutFn& rollout,
                 std::vector<RolloutResult>& results, const std::function<void(std::size_t)>& done,
                 const std::function<bool()>& stop);

// the cores this process may run on (its CPU affinity; at least 1)
int usable_cores();

// results as bytes between processes of one build: (index, result) records appended to `out`;
// unpack calls put(index, result) for each record, false on malformed bytes
void pack_result(std::string& out, std::size_t index, const RolloutResult& result);
bool unpack_results(std::string_view bytes, const std::function<void(std::size_t, RolloutResult&&)>& put);

// a batch's fingerprint: FNV-1a over bytes, chained from `hash`
std::uint64_t fingerprint_bytes(const void* data, std::size_t size, std::uint64_t hash = 0xcbf29ce484222325ull);
std::uint64_t fingerprint_motion(const Motion& motion, std::uint64_t hash = 0xcbf29ce484222325ull);

// the process count mpirun or srun gave this process (OMPI_COMM_WORLD_SIZE, PMIX_SIZE or PMI_SIZE;
// PMIX_RANK alone counts as launched), 0 when it was not started by an MPI launcher
int mpi_launch_size();

}  // namespace kme::analysis
