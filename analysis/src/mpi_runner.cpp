// The Open MPI rollout runner (mpi_runner.hpp). Only this process's main thread calls MPI
// (MPI_THREAD_FUNNELED); a pool thread runs the rank's rollouts on `jobs` threads meanwhile. No
// blocking MPI call waits on another rank: the main thread polls (MPI_Iprobe, MPI_Test) and keeps a
// deadline per rank, so a silent rank is an error that names it, not a hang.
#include "kme/analysis/mpi_runner.hpp"

#include <mpi.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <mutex>
#include <sstream>
#include <thread>

namespace kme::analysis {
namespace {

using Clock = std::chrono::steady_clock;

// message tags: a worker's results (fingerprint first), rank 0's whole batch, rank 0's sign of life
constexpr int kTagResults = 1, kTagAll = 2, kTagBeat = 3;

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

std::string mpi_error(int rc, const std::string& what) {
  std::array<char, MPI_MAX_ERROR_STRING> text{};
  int len = 0;
  MPI_Error_string(rc, text.data(), &len);
  return what + ": " + std::string(text.data(), static_cast<std::size_t>(len));
}

std::string seconds_text(double s) {
  std::ostringstream o;
  o << s;
  return o.str();
}

// a message in flight: its bytes live until MPI_Test says it is sent
struct Send {
  std::string bytes;
  int to = 0;
  MPI_Request request = MPI_REQUEST_NULL;
};

// sends bytes to `to`; "" or the MPI error
std::string post(std::vector<std::unique_ptr<Send>>& sends, std::string bytes, int to, int tag) {
  auto s = std::make_unique<Send>();
  s->bytes = std::move(bytes);
  s->to = to;
  const int rc = MPI_Isend(s->bytes.data(), static_cast<int>(s->bytes.size()), MPI_BYTE, to, tag, MPI_COMM_WORLD, &s->request);
  if (rc != MPI_SUCCESS) return mpi_error(rc, "sending to rank " + std::to_string(to));
  sends.push_back(std::move(s));
  return {};
}

// drops the sends that completed; "" or the MPI error
std::string reap(std::vector<std::unique_ptr<Send>>& sends) {
  for (auto it = sends.begin(); it != sends.end();) {
    int done = 0;
    const int rc = MPI_Test(&(*it)->request, &done, MPI_STATUS_IGNORE);
    if (rc != MPI_SUCCESS) return mpi_error(rc, "a send");
    it = done ? sends.erase(it) : it + 1;
  }
  return {};
}

// the next message waiting from `from` (MPI_ANY_SOURCE: anyone): false when none; its bytes, sender, tag
bool receive(int from, std::string& bytes, int& source, int& tag, std::string& error) {
  int flag = 0;
  MPI_Status status;
  int rc = MPI_Iprobe(from, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
  if (rc != MPI_SUCCESS) return error = mpi_error(rc, "probing for messages"), false;
  if (!flag) return false;
  int size = 0;
  MPI_Get_count(&status, MPI_BYTE, &size);
  bytes.assign(static_cast<std::size_t>(size), '\0');
  source = status.MPI_SOURCE;
  tag = status.MPI_TAG;
  rc = MPI_Recv(bytes.data(), size, MPI_BYTE, source, tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  if (rc != MPI_SUCCESS) return error = mpi_error(rc, "receiving from rank " + std::to_string(source)), false;
  return true;
}

// this rank's rollouts on a pool thread; the main thread takes the finished indices
class Pool {
 public:
  Pool(std::vector<std::size_t> mine, int jobs, const RolloutFn& rollout, std::vector<RolloutResult>& results)
      : mine_(std::move(mine)), thread_([this, jobs, &rollout, &results] {
          run_indices(
              mine_, jobs, rollout, results,
              [this](std::size_t i) {
                std::lock_guard lock(mutex_);
                finished_.push_back(i);
                changed_.notify_one();
              },
              [this] { return stop_.load(); });
          std::lock_guard lock(mutex_);
          done_ = true;
          changed_.notify_one();
        }) {}
  ~Pool() {
    stop_ = true;
    thread_.join();
  }
  // the indices finished since the last call (waits up to `wait` for one); *all_done: none is left
  std::vector<std::size_t> take(std::chrono::milliseconds wait, bool* all_done) {
    std::unique_lock lock(mutex_);
    changed_.wait_for(lock, wait, [this] { return !finished_.empty() || done_; });
    std::vector<std::size_t> out;
    out.swap(finished_);
    *all_done = done_ && finished_.empty();
    return out;
  }
  std::size_t size() const { return mine_.size(); }

 private:
  std::vector<std::size_t> mine_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::vector<std::size_t> finished_;
  bool done_ = false;
  std::atomic<bool> stop_{false};
  std::thread thread_;  // last: starts once the rest is built
};

std::vector<std::size_t> share_of(int rank, int size, std::size_t count) {
  std::vector<std::size_t> mine;
  for (std::size_t i = static_cast<std::size_t>(rank); i < count; i += static_cast<std::size_t>(size)) mine.push_back(i);
  return mine;
}

std::string header(std::uint64_t fingerprint) { return std::string(reinterpret_cast<const char*>(&fingerprint), sizeof fingerprint); }

}  // namespace

MpiRunner::MpiRunner(int jobs, double timeout) : timeout_(timeout > 0 ? timeout : 300) {
  int provided = 0;
  if (MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS) {
    error_ = "MPI_Init_thread failed";
    return;
  }
  initialized_ = true;
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);  // errors come back as codes, named here
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  if (provided < MPI_THREAD_FUNNELED) error_ = "this MPI does not allow threads beside MPI (MPI_THREAD_FUNNELED)";
  // every rank's host and pid, for the lost-rank message
  std::array<char, 128> me{};
  std::array<char, MPI_MAX_PROCESSOR_NAME> host{};
  int len = 0;
  MPI_Get_processor_name(host.data(), &len);
  std::snprintf(me.data(), me.size(), "host %.*s, pid %ld", len, host.data(), static_cast<long>(::getpid()));
  std::vector<char> all(me.size() * static_cast<std::size_t>(size_));
  int rc = MPI_Allgather(me.data(), static_cast<int>(me.size()), MPI_CHAR, all.data(), static_cast<int>(me.size()), MPI_CHAR,
                         MPI_COMM_WORLD);
  if (rc != MPI_SUCCESS && error_.empty()) error_ = mpi_error(rc, "MPI_Allgather");
  for (int r = 0; r < size_; ++r) names_.emplace_back(all.data() + static_cast<std::size_t>(r) * me.size());
  // threads: this rank's cores, shared with the other ranks on its host
  MPI_Comm local;
  int local_size = 1;
  rc = MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &local);
  if (rc == MPI_SUCCESS) {
    MPI_Comm_size(local, &local_size);
    MPI_Comm_free(&local);
  }
  const int host_cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  jobs_ = jobs > 0 ? jobs : std::max(1, std::min(usable_cores(), host_cores / std::max(1, local_size)));
}

MpiRunner::~MpiRunner() {
  if (initialized_) MPI_Finalize();
}

std::string MpiRunner::name_of(int rank) const {
  const std::string where = rank >= 0 && rank < static_cast<int>(names_.size()) ? " (" + names_[static_cast<std::size_t>(rank)] + ")" : "";
  return "rank " + std::to_string(rank) + where;
}

void MpiRunner::abort(int code) {
  if (initialized_) MPI_Abort(MPI_COMM_WORLD, code);
  std::_Exit(code);
}

std::string MpiRunner::run(std::size_t count, std::uint64_t fingerprint, const RolloutFn& rollout,
                           std::vector<RolloutResult>& results) {
  results.assign(count, {});
  if (!error_.empty()) return error_;
  if (size_ == 1) {
    run_indices(share_of(0, 1, count), jobs_, rollout, results, {}, {});
    return {};
  }
  return rank_ == 0 ? gather(count, fingerprint, rollout, results) : serve(count, fingerprint, rollout, results);
}

// rank 0: its own share, every other rank's results (each owes the indices i % size == rank), then
// the whole batch to each
std::string MpiRunner::gather(std::size_t count, std::uint64_t fingerprint, const RolloutFn& rollout,
                              std::vector<RolloutResult>& results) {
  const auto n = static_cast<std::size_t>(size_);
  std::vector<std::size_t> owed(n, 0), got(n, 0);
  for (std::size_t i = 0; i < count; ++i) ++owed[i % n];
  std::vector<char> filled(count, 0);
  std::vector<Clock::time_point> heard(n, Clock::now());
  const double beat = std::clamp(timeout_ / 10, 0.05, 5.0);
  auto last_beat = Clock::now() - std::chrono::hours(1);
  std::string error;
  {
    Pool pool(share_of(0, size_, count), jobs_, rollout, results);
    bool mine_done = false;
    std::string bytes;
    int source = 0, tag = 0;
    while (error.empty()) {
      for (std::size_t i : pool.take(std::chrono::milliseconds(10), &mine_done)) filled[i] = 1, ++got[0];
      while (error.empty() && receive(MPI_ANY_SOURCE, bytes, source, tag, error)) {
        const auto r = static_cast<std::size_t>(source);
        if (tag != kTagResults || bytes.size() < sizeof fingerprint) continue;
        if (std::memcmp(bytes.data(), &fingerprint, sizeof fingerprint) != 0) {
          error = name_of(source) + " evaluated another batch than rank 0: every rank must run the same kme with the same "
                  "files and options, on hosts that compute alike";
          break;
        }
        heard[r] = Clock::now();
        const bool ok = unpack_results(std::string_view(bytes).substr(sizeof fingerprint), [&](std::size_t i, RolloutResult&& x) {
          if (i >= count || i % n != r || filled[i]) return;
          results[i] = std::move(x);
          filled[i] = 1;
          ++got[r];
        });
        if (!ok) error = name_of(source) + " sent malformed results";
      }
      if (!error.empty()) break;
      // signs of life for the ranks waiting on rank 0
      if (since(last_beat) >= beat) {
        for (int r = 1; r < size_; ++r) {
          MPI_Request request;
          if (MPI_Isend(nullptr, 0, MPI_BYTE, r, kTagBeat, MPI_COMM_WORLD, &request) == MPI_SUCCESS) MPI_Request_free(&request);
        }
        last_beat = Clock::now();
      }
      bool complete = mine_done;
      for (std::size_t r = 1; r < n && error.empty(); ++r) {
        if (got[r] >= owed[r]) continue;
        complete = false;
        if (since(heard[r]) > timeout_)
          error = name_of(static_cast<int>(r)) + " sent no rollout result for " + seconds_text(timeout_) + " s while it owed " +
                  std::to_string(owed[r] - got[r]) + " of this batch's " + std::to_string(count) + ": lost";
      }
      if (complete) break;
    }
  }  // the pool stops and joins here
  if (!error.empty()) return error;
  // the whole batch to every other rank
  std::string all = header(fingerprint);
  for (std::size_t i = 0; i < count; ++i) pack_result(all, i, results[i]);
  std::vector<std::unique_ptr<Send>> sends;
  for (int r = 1; r < size_ && error.empty(); ++r) error = post(sends, all, r, kTagAll);
  const auto started = Clock::now();
  while (error.empty() && !sends.empty()) {
    error = reap(sends);
    if (!error.empty() || sends.empty()) break;
    if (since(started) > timeout_)
      return name_of(sends.front()->to) + " did not take this batch's results within " + seconds_text(timeout_) + " s: lost";
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return error;
}

// a rank other than 0: its share, each result sent to rank 0 when it is done, then the whole batch
// from rank 0
std::string MpiRunner::serve(std::size_t count, std::uint64_t fingerprint, const RolloutFn& rollout,
                             std::vector<RolloutResult>& results) {
  std::string error;
  std::vector<std::unique_ptr<Send>> sends;
  bool have_all = false;
  auto heard = Clock::now();
  {
    Pool pool(share_of(rank_, size_, count), jobs_, rollout, results);
    bool mine_done = false;
    std::string bytes;
    int source = 0, tag = 0;
    while (error.empty()) {
      const auto finished = pool.take(std::chrono::milliseconds(10), &mine_done);
      if (!finished.empty()) {
        std::string message = header(fingerprint);
        for (std::size_t i : finished) pack_result(message, i, results[i]);
        error = post(sends, std::move(message), 0, kTagResults);
      }
      if (error.empty()) error = reap(sends);
      while (error.empty() && !have_all && receive(0, bytes, source, tag, error)) {
        heard = Clock::now();
        if (tag != kTagAll) continue;  // a beat
        if (bytes.size() < sizeof fingerprint || std::memcmp(bytes.data(), &fingerprint, sizeof fingerprint) != 0) {
          error = "rank 0 evaluated another batch than " + name_of(rank_) + ": every rank must run the same kme with the "
                  "same files and options, on hosts that compute alike";
          break;
        }
        if (!unpack_results(std::string_view(bytes).substr(sizeof fingerprint), [&](std::size_t i, RolloutResult&& x) {
              if (i < count) results[i] = std::move(x);
            }))
          error = "rank 0 sent malformed results";
        have_all = true;
      }
      if (!error.empty() || (have_all && mine_done && sends.empty())) break;
      if (since(heard) > timeout_)
        error = name_of(0) + " said nothing for " + seconds_text(timeout_) + " s (" + name_of(rank_) + " waiting): lost";
    }
  }
  return error;
}

}  // namespace kme::analysis
