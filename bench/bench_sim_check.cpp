// bench_sim_check.cpp - the physics check and the robustness trials on the bundled Nao.
//
//   bench_sim_check [--motion FILE] [--reps R] [--trials N] [--write PATH]
//
// 1. `kme check --sim` (kme::analysis::simulate: kme-server's control loop in lock-step with the
//    sim backend, plus the measurements): simulated seconds per wall second and per CPU second,
//    against bare mj_step calls on the same model and state in the same run (no control, no
//    measurements); medians of R runs.
// 2. `kme robust --trials N` (kme::analysis::run_trials): wall time with 1 thread and with every
//    core, and the speed-up; the two reports must be identical (determinism).
// --write puts the figures between the bench:sim-check markers of docs/benchmarks.md.
#include <time.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <mujoco/mujoco.h>

#include "kme/analysis/robust.hpp"
#include "kme/analysis/sim_check.hpp"
#include "kme/formats/motion_file.hpp"
#include "kme/sim/mujoco_sim.hpp"
#include "report.hpp"

namespace {

using namespace kme;
using kme::bench::fixed;
using kme::bench::median;
using Clock = std::chrono::steady_clock;

const char* const kSection = "sim-check";

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

double cpu_now() {  // this thread's CPU time, s
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

double process_cpu_now() {  // every thread's, s
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

struct Speed {
  double wall = 0, cpu = 0;  // simulated seconds per wall / CPU second
};

// bare mj_step on a copy of the simulator's model and standing state, `seconds` simulated
Speed bare_steps(const sim::MujocoSim& s, double seconds) {
  mjModel* m = mj_copyModel(nullptr, s.model());
  mjData* d = mj_makeData(m);
  mj_copyData(d, m, s.data());
  const long steps = static_cast<long>(seconds / m->opt.timestep);
  const auto t0 = Clock::now();
  const double c0 = cpu_now();
  for (long i = 0; i < steps; ++i) mj_step(m, d);
  const double cpu = cpu_now() - c0, wall = seconds_since(t0);
  const double simulated = static_cast<double>(steps) * m->opt.timestep;
  mj_deleteData(d);
  mj_deleteModel(m);
  return {simulated / wall, simulated / cpu};
}

std::string jobs_row(const char* what, double wall, double cpu, double base_wall) {
  std::ostringstream o;
  o << "| " << what << " | " << fixed(wall, 2) << " | " << fixed(cpu, 2) << " | " << fixed(base_wall / wall, 2) << "× |\n";
  return o.str();
}

}  // namespace

int main(int argc, char** argv) {
  int reps = 5, trials = 100;
  std::string motion_path = "data/motions/bow.kmotion", write_path, command = argv[0];
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    command += " " + arg;
    if (i + 1 < argc && (arg == "--motion" || arg == "--reps" || arg == "--trials" || arg == "--write")) {
      const std::string v = argv[++i];
      command += " " + v;
      if (arg == "--motion") motion_path = v;
      if (arg == "--reps") reps = std::atoi(v.c_str());
      if (arg == "--trials") trials = std::atoi(v.c_str());
      if (arg == "--write") write_path = v;
    } else {
      std::fprintf(stderr, "usage: %s [--motion FILE] [--reps R] [--trials N] [--write PATH]\n", argv[0]);
      return 2;
    }
  }
  if (reps <= 0 || trials <= 0) {
    std::fprintf(stderr, "error: --reps and --trials must be positive\n");
    return 2;
  }
  const auto read = read_motion_file(motion_path, nullptr);
  if (!read.motion || !read.robot || read.diagnostics.has_errors()) {
    std::fprintf(stderr, "bench_sim_check: cannot read %s: %s\n", motion_path.c_str(), read.diagnostics.to_string().c_str());
    return 1;
  }
  std::string error;
  const auto body = body::BodyModel::load(*read.robot, &error);
  const auto sim = body ? sim::MujocoSim::load(body, &error) : nullptr;
  if (!sim) {
    std::fprintf(stderr, "bench_sim_check: %s\n", error.c_str());
    return 1;
  }
  const auto started = Clock::now();
  const std::string load_before = kme::bench::load_average();

  // 1. one physics check against bare mj_step, alternating
  analysis::SimCheckOptions o;  // standing, 100 Hz, 1 s settle
  std::vector<double> check_wall, check_cpu, bare_wall, bare_cpu;
  double simulated = 0;
  std::size_t cycles = 0;
  for (int r = 0; r < reps; ++r) {
    const auto t0 = Clock::now();
    const double c0 = cpu_now();
    const analysis::SimReport rep = analysis::simulate(*read.motion, body, o);
    const double cpu = cpu_now() - c0, wall = seconds_since(t0);
    if (!rep.error.empty()) {
      std::fprintf(stderr, "bench_sim_check: %s\n", rep.error.c_str());
      return 1;
    }
    simulated = rep.simulated;
    cycles = rep.cycles;
    check_wall.push_back(rep.simulated / wall);
    check_cpu.push_back(rep.simulated / cpu);
    const Speed b = bare_steps(*sim, rep.simulated);
    bare_wall.push_back(b.wall);
    bare_cpu.push_back(b.cpu);
  }
  const double cw = median(check_wall), cc = median(check_cpu), bw = median(bare_wall), bc = median(bare_cpu);
  std::printf("check --sim: %.1f simulated s per wall s (%.1f per CPU s); bare mj_step: %.1f (%.1f per CPU s)\n", cw, cc, bw,
              bc);

  // 2. robustness trials, 1 thread and every core
  analysis::RobustOptions ro;
  ro.trials = trials;
  ro.seed = 1;
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  struct Run {
    int jobs;
    double wall, cpu;
    analysis::RobustReport report;
  };
  std::vector<Run> runs;
  for (int jobs : {1, cores}) {
    ro.jobs = jobs;
    const double c0 = process_cpu_now();
    const auto t0 = Clock::now();
    analysis::RobustReport rep = analysis::run_trials(*read.motion, body, ro);
    const double wall = seconds_since(t0), cpu = process_cpu_now() - c0;
    if (!rep.error.empty()) {
      std::fprintf(stderr, "bench_sim_check: %s\n", rep.error.c_str());
      return 1;
    }
    std::printf("robust --trials %d --jobs %d: %.2f s wall, %.2f s CPU, %d successes\n", trials, jobs, wall, cpu, rep.successes);
    runs.push_back({jobs, wall, cpu, std::move(rep)});
  }
  bool same = runs[0].report.successes == runs[1].report.successes;
  for (std::size_t i = 0; same && i < runs[0].report.results.size(); ++i)
    same = runs[0].report.results[i].end_error == runs[1].report.results[i].end_error &&
           runs[0].report.results[i].success == runs[1].report.results[i].success;
  if (!same) {
    std::fprintf(stderr, "bench_sim_check: the reports with 1 and %d threads differ\n", cores);
    return 1;
  }

  if (!write_path.empty()) {
    std::ostringstream out;
    out << "## Physics check and robustness trials (`bench/bench_sim_check.cpp`)\n\n"
        << "`kme check --sim` and `kme robust` ([safety.md](safety.md)) on the bundled Nao: `" << motion_path << "` ("
        << read.robot->name << ", " << read.motion->poses.size() << " poses), kme-server's control loop at 100 Hz in "
        << "lock-step with its sim backend (MuJoCo, 2 ms steps). The baseline is measured in the same run.\n\n"
        << "- date: " << kme::bench::today_utc(true) << "\n"
        << "- machine: " << std::thread::hardware_concurrency() << " cores (nproc), " << kme::bench::cpu_model()
        << "; load average " << load_before << " at the start, " << kme::bench::load_average()
        << " at the end (shared machine: other engineers' builds and tests ran at the same time)\n"
        << "- build: " << kme::bench::compiler() << ", " << kme::bench::build_config() << "\n"
        << "- command: `" << command << "` (or `cmake --build build --target bench-sim-check`); "
        << fixed(seconds_since(started), 1) << " s\n\n"
        << "**One physics check** (`analysis::simulate`, what `kme check --sim` runs): " << fixed(simulated, 2)
        << " s simulated (" << cycles << " control cycles: the motion, then 1 s standing), median of " << reps
        << " runs, against bare `mj_step` for as long on a copy of the same model and standing state (no control "
           "loop, no measurements).\n\n"
        << "| | simulated s per wall s | per CPU s | / bare `mj_step` (CPU) |\n|---|---:|---:|---:|\n"
        << "| bare `mj_step` (baseline) | " << fixed(bw, 1) << " | " << fixed(bc, 1) << " | 1.00× |\n"
        << "| `kme check --sim` (loop, follower, sim backend, tracking, torques, contacts and slip) | " << fixed(cw, 1)
        << " | " << fixed(cc, 1) << " | " << fixed(cc / bc, 2) << "× |\n\n"
        << "Both run many times faster than real time (1 simulated s per wall s); on the shared machine the wall "
           "figure also counts waiting for a core, the CPU figure does not.\n\n"
        << "**Robustness trials** (`analysis::run_trials`, what `kme robust --trials " << trials
        << "` runs; default ranges, seed 1, " << runs[0].report.successes << " of " << trials
        << " succeeded): each trial loads its own simulator and stops 0.5 s after a fall. The reports with 1 and "
        << cores << " threads were identical.\n\n"
        << "| threads | wall s | CPU s (all threads) | speed-up over 1 thread |\n|---|---:|---:|---:|\n"
        << jobs_row("1 (`--jobs 1`)", runs[0].wall, runs[0].cpu, runs[0].wall)
        << jobs_row((std::to_string(cores) + " (every core, the default)").c_str(), runs[1].wall, runs[1].cpu, runs[0].wall)
        << "\nThe speed-up is bounded by the cores the other work on the machine left free while it ran (see the load "
           "average above); the trials share nothing but the read-only body model.\n";
    if (!kme::bench::publish_section("bench_sim_check", write_path, kSection, out.str())) return 1;
  }
  return 0;
}
