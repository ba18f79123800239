// bench_executor.cpp - cost of Executor::tick against a bare interpolation loop.
//
//   bench_executor [--ticks N] [--reps R] [--write PATH]
//
// builds a 25-joint, 20-pose motion in memory, times N ticks of Executor::tick at dt = 0.01 s
// (looping the motion), and N iterations of a hand-written loop that linearly interpolates 25
// doubles with the same arithmetic but no segment search. each is measured R times; the medians
// are printed and, with --write, put into PATH between the bench:executor markers.
#include <kme/executor.hpp>

#include "report.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <locale>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace {

using kme::bench::build_config;
using kme::bench::compiler;
using kme::bench::cpu_model;
using kme::bench::fixed;
using kme::bench::median;
using kme::bench::today_utc;

constexpr std::size_t kJoints = 25;
constexpr std::size_t kPoses = 20;
constexpr double kDt = 0.01;

const char* const kSection = "executor";  // docs/benchmarks.md's bench:executor markers

volatile double g_sink = 0.0;

// keeps the compiler from dropping or merging the stores to p
inline void escape(void* p) {
#if defined(__GNUC__) || defined(__clang__)
  asm volatile("" : : "g"(p) : "memory");
#else
  static void* volatile keep;
  keep = p;
#endif
}

// a 25-joint, 20-pose motion in .kme text, transition times 0.2 .. 0.4 s
std::string make_motion_text() {
  std::ostringstream out;
  out.imbue(std::locale::classic());
  out.precision(17);
  for (std::size_t k = 0; k < kPoses; ++k) {
    out << "play";
    for (std::size_t j = 0; j < kJoints; ++j) {
      out << '%' << 0.5 * std::sin(0.3 * static_cast<double>(j) + 0.7 * static_cast<double>(k));
    }
    out << '%' << 0.2 + 0.05 * static_cast<double>(k % 5) << '\n';
  }
  return out.str();
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// ns per tick of the executor, restarting the motion from its last pose when it ends
double time_executor(kme::exec::Executor& ex, const double* p0, long ticks, double* out) {
  ex.start(std::size_t{0}, 1.0, p0);
  const auto t0 = std::chrono::steady_clock::now();
  for (long i = 0; i < ticks; ++i) {
    if (!ex.tick(kDt, out)) ex.start(std::size_t{0}, 1.0, out);
    escape(out);
  }
  return seconds_since(t0) * 1e9 / static_cast<double>(ticks);
}

// ns per iteration of a plain lerp of 25 doubles from a to b over span seconds, wrapping around
double time_baseline(const double* a, const double* b, double start, double span, long ticks,
                     double* out) {
  double e = start;
  const auto t0 = std::chrono::steady_clock::now();
  for (long i = 0; i < ticks; ++i) {
    e = e + kDt;
    if (e >= start + span) e = start;
    const double u = (e - start) / span;
    for (std::size_t j = 0; j < kJoints; ++j) out[j] = a[j] + (b[j] - a[j]) * u;
    escape(out);
  }
  return seconds_since(t0) * 1e9 / static_cast<double>(ticks);
}

struct Figures {
  double exec_median, exec_min, exec_max;
  double base_median, base_min, base_max;
  long ticks;
  int reps;
};

// the markdown section (publish_section puts the markers around it)
std::string section(const Figures& f, const std::string& command) {
  std::ostringstream out;
  out << "## Motion executor (`kme::exec::Executor::tick`)\n\n"
      << "One `tick(0.01, out)` of a " << kJoints << "-joint, " << kPoses
      << "-pose motion loaded with `load_text` and replayed in a loop (restarted from its last "
         "pose when it ends), against a baseline in the same process: a hand-written loop that "
         "linearly interpolates "
      << kJoints << " doubles per iteration with the same arithmetic and no segment search. "
      << "Per joint the executor does more than the baseline: it resolves partial poses (a joint left "
         "empty holds its start value), clamps to the joint's limits and evaluates the segment's interpolation "
         "kind (chosen once per tick; a switch per joint cost 43 ns instead of 33 on this machine, 2026-12-24). "
      << "Median of " << f.reps << " runs of " << f.ticks << " ticks each.\n\n"
      << "- date: " << today_utc() << "\n"
      << "- machine: " << std::thread::hardware_concurrency() << " cores (nproc), " << cpu_model()
      << "\n"
      << "- build: " << compiler() << ", " << build_config() << "\n"
      << "- command: `" << command << "` (or `cmake --build build --target bench`)\n\n"
      << "| loop | median ns/tick | min | max |\n"
      << "|---|---:|---:|---:|\n"
      << "| `Executor::tick` | " << fixed(f.exec_median, 2) << " | " << fixed(f.exec_min, 2)
      << " | " << fixed(f.exec_max, 2) << " |\n"
      << "| baseline lerp | " << fixed(f.base_median, 2) << " | " << fixed(f.base_min, 2) << " | "
      << fixed(f.base_max, 2) << " |\n"
      << "| ratio (medians) | " << fixed(f.exec_median / f.base_median, 2) << "× | | |\n";
  return out.str();
}

}  // namespace

int main(int argc, char** argv) {
  // options
  long ticks = 2000000;
  int reps = 15;
  std::string write_path;
  std::string command = argv[0];
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    command += " " + arg;
    if (i + 1 < argc && (arg == "--ticks" || arg == "--reps" || arg == "--write")) {
      const std::string value = argv[++i];
      command += " " + value;
      if (arg == "--ticks") ticks = std::atol(value.c_str());
      if (arg == "--reps") reps = std::atoi(value.c_str());
      if (arg == "--write") write_path = value;
    } else {
      std::fprintf(stderr, "usage: %s [--ticks N] [--reps R] [--write PATH]\n", argv[0]);
      return 2;
    }
  }
  if (ticks <= 0 || reps <= 0) {
    std::fprintf(stderr, "error: --ticks and --reps must be positive\n");
    return 2;
  }

  // the motion, a current pose and the baseline's two poses
  kme::exec::Executor ex(kJoints);
  std::string error;
  if (!ex.load_text("bench", make_motion_text(), &error)) {
    std::fprintf(stderr, "error: %s\n", error.c_str());
    return 1;
  }
  std::vector<double> p0(kJoints, 0.0), out(kJoints, 0.0);
  const double* a = ex.pose(0, 0);
  const double* b = ex.pose(0, 1);
  const double span = ex.pose_time(0, 1);

  // warm up, then alternate the two loops so both see the same machine state
  time_executor(ex, p0.data(), ticks / 10 + 1, out.data());
  time_baseline(a, b, 0.0, span, ticks / 10 + 1, out.data());
  std::vector<double> exec_ns, base_ns;
  for (int r = 0; r < reps; ++r) {
    exec_ns.push_back(time_executor(ex, p0.data(), ticks, out.data()));
    g_sink = g_sink + out[r % kJoints];
    base_ns.push_back(time_baseline(a, b, 0.0, span, ticks, out.data()));
    g_sink = g_sink + out[r % kJoints];
  }

  // report
  const Figures f{median(exec_ns),
                  *std::min_element(exec_ns.begin(), exec_ns.end()),
                  *std::max_element(exec_ns.begin(), exec_ns.end()),
                  median(base_ns),
                  *std::min_element(base_ns.begin(), base_ns.end()),
                  *std::max_element(base_ns.begin(), base_ns.end()),
                  ticks,
                  reps};
  std::printf("Executor::tick  (%zu joints, %zu poses): median %.2f ns/tick (min %.2f, max %.2f)\n",
              kJoints, kPoses, f.exec_median, f.exec_min, f.exec_max);
  std::printf("baseline lerp   (%zu joints):            median %.2f ns/tick (min %.2f, max %.2f)\n",
              kJoints, f.base_median, f.base_min, f.base_max);
  std::printf("ratio executor / baseline: %.2f  (%d runs of %ld ticks)\n",
              f.exec_median / f.base_median, reps, ticks);
  if (!write_path.empty() && !kme::bench::publish_section("bench_executor", write_path, kSection, section(f, command)))
    return 1;
  return 0;
}
