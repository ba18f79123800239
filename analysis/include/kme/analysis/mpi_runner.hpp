// kme/analysis/mpi_runner.hpp - rollouts spread over the processes of an Open MPI job (mpirun -np N,
// or srun under Slurm). Built only with Open MPI (KME_WITH_MPI, target kme_analysis_mpi).
//
// Every process runs the same analysis (the same CMA-ES, the same candidates); a batch's rollout i
// runs on rank i % N, on that rank's threads, and every rank gets every result back (rank 0
// collects them, then sends the whole batch to each). A rank that sends no result for `timeout`
// seconds while it owes some, or a rank 0 that says nothing for as long, is lost: run() returns an
// error naming it (rank, host, pid) and the caller ends the job with abort(). A rank that dies is
// noticed by mpirun, which ends the job and names it. docs/refine.md "Beyond one machine: Open MPI".
//
//   kme::analysis::MpiRunner mpi(jobs, 300);   // MPI_Init_thread here, MPI_Finalize in ~MpiRunner
//   if (!mpi.error().empty()) ...
//   options.runner = &mpi;  ...  if (mpi.root()) print the report
#pragma once

#include <string>
#include <vector>

#include "kme/analysis/rollout_runner.hpp"

namespace kme::analysis {

class MpiRunner final : public RolloutRunner {
 public:
  // jobs: threads per rank (0 = this rank's cores shared with the other ranks on its host);
  // timeout: s a rank may stay silent while it owes results
  MpiRunner(int jobs, double timeout);
  ~MpiRunner() override;  // MPI_Finalize (unless aborted)
  MpiRunner(const MpiRunner&) = delete;
  MpiRunner& operator=(const MpiRunner&) = delete;

  const std::string& error() const { return error_; }  // MPI did not start: why
  std::string run(std::size_t count, std::uint64_t fingerprint, const RolloutFn& rollout,
                  std::vector<RolloutResult>& results) override;
  int threads() const override { return jobs_; }
  int processes() const override { return size_; }
  bool root() const override { return rank_ == 0; }
  int rank() const { return rank_; }
  // "rank 2 (host node7, pid 4242)"
  std::string name_of(int rank) const;
  // MPI_Abort: every process of the job ends with `code`
  [[noreturn]] void abort(int code);

 private:
  std::string gather(std::size_t count, std::uint64_t fingerprint, const RolloutFn& rollout, std::vector<RolloutResult>& results);
  std::string serve(std::size_t count, std::uint64_t fingerprint, const RolloutFn& rollout, std::vector<RolloutResult>& results);

  std::string error_;
  bool initialized_ = false;
  int rank_ = 0, size_ = 1, jobs_ = 1;
  double timeout_ = 300;
  std::vector<std::string> names_;  // "host, pid" per rank
};

}  // namespace kme::analysis
