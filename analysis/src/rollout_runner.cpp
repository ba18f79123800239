// The rollout runner seam (rollout_runner.hpp): the threads-only runner, what one rollout reports,
// and its bytes between processes. Every result lands in its index's slot, whoever computed it.
#include "kme/analysis/rollout_runner.hpp"

#include <sched.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <cstring>
#include <thread>

namespace kme::analysis {

RolloutResult rollout_result(const SimReport& s) {
  RolloutResult r;
  r.error = s.error;
  r.success = s.error.empty() && s.goal_met;
  r.fell = s.fell;
  r.completed = s.completed;
  r.fall_pose = s.fall_pose;
  r.fall_time = s.fall_time;
  r.stood_up_time = s.ended_upright ? s.stood_up_time : -1;  // also after falling back: only the end decides
  r.height = s.standing_height > 0 ? std::clamp(s.torso_height / s.standing_height, 0.0, 1.0) : 0.0;
  r.end_error = s.end_error;
  for (const auto& j : s.joints)
    if (j.effort > 0) r.torque = std::max(r.torque, std::min(1.0, j.peak_torque / j.effort));
  r.verdict = s.verdict;
  return r;
}

int usable_cores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0 && CPU_COUNT(&set) > 0) return CPU_COUNT(&set);
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

ThreadRunner::ThreadRunner(int jobs)
    : jobs_(jobs > 0 ? jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()))) {}

void run_indices(const std::vector<std::size_t>& indices, int threads, const RolloutFn& rollout,
                 std::vector<RolloutResult>& results, const std::function<void(std::size_t)>& done,
                 const std::function<bool()>& stop) {
  std::atomic<std::size_t> next{0};
  auto work = [&] {
    for (std::size_t k = next++; k < indices.size(); k = next++) {
      if (stop && stop()) return;
      const std::size_t i = indices[k];
      results[i] = rollout(i);
      if (done) done(i);
    }
  };
  const int n = std::clamp(threads, 1, static_cast<int>(std::max<std::size_t>(1, indices.size())));
  std::vector<std::thread> pool;
  for (int t = 1; t < n; ++t) pool.emplace_back(work);
  work();
  for (auto& th : pool) th.join();
}

std::string ThreadRunner::run(std::size_t count, std::uint64_t, const RolloutFn& rollout, std::vector<RolloutResult>& results) {
  results.assign(count, {});
  std::vector<std::size_t> all(count);
  for (std::size_t i = 0; i < count; ++i) all[i] = i;
  run_indices(all, jobs_, rollout, results, {}, {});
  return {};
}

// ---- bytes: fixed-size fields in this machine's representation (one build on every host) ----

namespace {

template <class T>
void put_raw(std::string& out, const T& v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof v);
}
void put_text(std::string& out, const std::string& s) {
  put_raw(out, static_cast<std::uint32_t>(s.size()));
  out += s;
}

struct Reader {
  std::string_view in;
  bool ok = true;
  template <class T>
  T raw() {
    T v{};
    if (in.size() < sizeof v) {
      ok = false;
      return v;
    }
    std::memcpy(&v, in.data(), sizeof v);
    in.remove_prefix(sizeof v);
    return v;
  }
  std::string text() {
    const auto n = raw<std::uint32_t>();
    if (!ok || in.size() < n) {
      ok = false;
      return {};
    }
    std::string s(in.substr(0, n));
    in.remove_prefix(n);
    return s;
  }
};

}  // namespace

void pack_result(std::string& out, std::size_t index, const RolloutResult& r) {
  put_raw(out, static_cast<std::uint64_t>(index));
  const std::uint8_t flags = (r.success ? 1 : 0) | (r.fell ? 2 : 0) | (r.completed ? 4 : 0);
  put_raw(out, flags);
  put_raw(out, static_cast<std::int32_t>(r.fall_pose));
  for (double v : {r.fall_time, r.stood_up_time, r.height, r.torque, r.end_error}) put_raw(out, v);
  put_text(out, r.verdict);
  put_text(out, r.error);
}

bool unpack_results(std::string_view bytes, const std::function<void(std::size_t, RolloutResult&&)>& put) {
  Reader in{bytes};
  while (in.ok && !in.in.empty()) {
    RolloutResult r;
    const auto index = in.raw<std::uint64_t>();
    const auto flags = in.raw<std::uint8_t>();
    r.success = flags & 1;
    r.fell = flags & 2;
    r.completed = flags & 4;
    r.fall_pose = in.raw<std::int32_t>();
    for (double* v : {&r.fall_time, &r.stood_up_time, &r.height, &r.torque, &r.end_error}) *v = in.raw<double>();
    r.verdict = in.text();
    r.error = in.text();
    if (!in.ok) break;
    put(static_cast<std::size_t>(index), std::move(r));
  }
  return in.ok;
}

std::uint64_t fingerprint_bytes(const void* data, std::size_t size, std::uint64_t hash) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < size; ++i) hash = (hash ^ p[i]) * 0x100000001b3ull;
  return hash;
}

std::uint64_t fingerprint_motion(const Motion& motion, std::uint64_t hash) {
  for (const auto& pose : motion.poses) {
    hash = fingerprint_bytes(&pose.time, sizeof pose.time, hash);
    for (const auto& v : pose.values) {
      const double x = v ? *v : -1e300;
      hash = fingerprint_bytes(&x, sizeof x, hash);
    }
  }
  return hash;
}

int mpi_launch_size() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"})
    if (const char* v = std::getenv(name); v && *v) return std::max(1, std::atoi(v));
  if (const char* v = std::getenv("PMIX_RANK"); v && *v) {
    const char* n = std::getenv("SLURM_STEP_NUM_TASKS");
    return n && *n ? std::max(1, std::atoi(n)) : 1;
  }
  return 0;
}

}  // namespace kme::analysis
