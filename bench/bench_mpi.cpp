// bench_mpi.cpp - kme robust and kme refine over processes with Open MPI, on this machine.
//
//   bench_mpi [--motion FILE] [--trials N] [--budget B] [--reps R] [--write PATH]
//
// Each run is repeated R times, the runs interleaved, and the fastest wall time kept (the machine is
// shared: the others' load only ever adds).
// Runs the built kme (KME_CLI_BINARY) under the built-in mpirun (KME_MPIRUN) and without it:
// 1. `kme robust FILE --trials N --json`: 1 thread, every core's threads, mpirun -np 1 (bound to a
//    core, as Open MPI does for 1 or 2 ranks), mpirun -np 1 --bind-to none (every core's threads),
//    mpirun -np 2 (a core each). The time per rollout, the speed-ups, and the JSON of every run must
//    be byte-identical.
// 2. `kme refine FILE OUT --budget B --trials-per-candidate 4`: threads only, mpirun -np 1
//    --bind-to none, mpirun -np 2; OUT must be byte-identical.
// 3. mpirun's start-up: one trial with and without mpirun -np 1 and 2.
// --write puts the figures and the scaling model between the bench:mpi markers of docs/benchmarks.md.
#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "report.hpp"

extern char** environ;

namespace {

using kme::bench::fixed;
using Clock = std::chrono::steady_clock;

struct Run {
  std::string label, command;
  double wall = 0, cpu = 0;  // s; cpu: the process and every child it waited for (mpirun: its ranks)
  std::string out;           // stdout
  bool ok = false;
};

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// runs argv to its end, stdout into a file, stderr to /dev/null
Run run(const std::string& label, const std::vector<std::string>& argv, const std::string& out_file) {
  Run r;
  r.label = label;
  for (const auto& a : argv) r.command += (r.command.empty() ? "" : " ") + a;
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, out_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  std::vector<std::string> args = argv;
  std::vector<char*> cargs;
  for (auto& a : args) cargs.push_back(a.data());
  cargs.push_back(nullptr);
  pid_t pid = -1;
  const auto t0 = Clock::now();
  const int rc = posix_spawn(&pid, cargs[0], &actions, nullptr, cargs.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) return r;
  int status = 0;
  rusage usage{};
  wait4(pid, &status, 0, &usage);
  r.wall = std::chrono::duration<double>(Clock::now() - t0).count();
  auto secs = [](const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec); };
  r.cpu = secs(usage.ru_utime) + secs(usage.ru_stime);
  r.ok = WIFEXITED(status) && (WEXITSTATUS(status) == 0 || WEXITSTATUS(status) == 3);  // 3: robust's failed trials
  r.out = slurp(out_file);
  std::printf("%-44s %7.2f s wall %7.2f s CPU%s\n", label.c_str(), r.wall, r.cpu, r.ok ? "" : "  FAILED");
  return r;
}

// each of `jobs` (label, argv, stdout file) run `reps` times, interleaved; the fastest wall time of
// each (and that run's CPU time) kept
struct Job {
  std::string label;
  std::vector<std::string> argv;
  std::string out_file;
};
std::vector<Run> fastest(const std::vector<Job>& jobs, int reps) {
  std::vector<Run> best(jobs.size());
  for (int k = 0; k < reps; ++k)
    for (std::size_t j = 0; j < jobs.size(); ++j) {
      Run r = run(jobs[j].label, jobs[j].argv, jobs[j].out_file);
      if (!r.ok || k == 0 || r.wall < best[j].wall) best[j] = std::move(r);
      if (!best[j].ok) return best;
    }
  return best;
}

std::vector<std::string> mpirun(int n, bool bind, const std::vector<std::string>& kme_args) {
  std::vector<std::string> a = {KME_MPIRUN, "--oversubscribe"};
  if (::geteuid() == 0) a.push_back("--allow-run-as-root");
  a.insert(a.end(), {"-np", std::to_string(n)});
  if (!bind) a.insert(a.end(), {"--bind-to", "none"});
  a.push_back(KME_CLI_BINARY);
  a.insert(a.end(), kme_args.begin(), kme_args.end());
  return a;
}

// refine's JSON without what depends on how it ran
std::string without_run(const std::string& json) {
  std::istringstream in(json);
  std::string line, out;
  while (std::getline(in, line))
    if (line.find("\"wall\"") == std::string::npos && line.find("\"jobs\"") == std::string::npos &&
        line.find("\"processes\"") == std::string::npos && line.find("\"out\"") == std::string::npos)
      out += line + "\n";
  return out;
}

// a table row: wall, CPU, the speed-ups over `base` and `one`, and the CPU it took more than `one`
std::string row(const Run& r, const Run& base, const Run& one) {
  std::ostringstream o;
  o << "| " << r.label << " | " << fixed(r.wall, 2) << " | " << fixed(r.cpu, 2) << " | " << fixed(base.wall / r.wall, 2)
    << "× | " << fixed(one.wall / r.wall, 2) << "× | " << (r.cpu >= one.cpu ? "+" : "") << fixed(100 * (r.cpu / one.cpu - 1), 0)
    << " % |\n";
  return o.str();
}

}  // namespace

int main(int argc, char** argv) {
  int trials = 100, budget = 200, reps = 3;
  std::string motion = "data/motions/stand-up-from-front.kmotion", write_path, command = argv[0];
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    command += " " + arg;
    if (i + 1 < argc && (arg == "--motion" || arg == "--trials" || arg == "--budget" || arg == "--reps" || arg == "--write")) {
      const std::string v = argv[++i];
      command += " " + v;
      if (arg == "--motion") motion = v;
      if (arg == "--trials") trials = std::atoi(v.c_str());
      if (arg == "--budget") budget = std::atoi(v.c_str());
      if (arg == "--reps") reps = std::atoi(v.c_str());
      if (arg == "--write") write_path = v;
    } else {
      std::fprintf(stderr, "usage: %s [--motion FILE] [--trials N] [--budget B] [--reps R] [--write PATH]\n", argv[0]);
      return 2;
    }
  }
  if (trials < 2 || budget < 10 || reps < 1) {
    std::fprintf(stderr, "bench_mpi: --trials must be at least 2, --budget at least 10, --reps at least 1\n");
    return 2;
  }
  if (std::string(KME_MPIRUN).empty()) {
    std::fprintf(stderr, "bench_mpi: mpirun was not found when this was configured (Debian: openmpi-bin)\n");
    return 1;
  }
  const auto dir = std::filesystem::temp_directory_path() / ("kme_bench_mpi_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  auto file = [&](const std::string& name) { return (dir / name).string(); };
  const auto started = Clock::now();
  const std::string load_before = kme::bench::load_average();
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));

  // 1. kme robust
  const std::vector<std::string> robust = {"robust", motion, "--trials", std::to_string(trials), "--json"};
  std::vector<std::string> plain = {KME_CLI_BINARY};
  plain.insert(plain.end(), robust.begin(), robust.end());
  auto one_thread = plain;
  one_thread.insert(one_thread.end(), {"--jobs", "1"});
  const std::vector<Run> rs = fastest(
      {{"1 process, 1 thread (`--jobs 1`)", one_thread, file("r1.json")},
       {"1 process, " + std::to_string(cores) + " threads (no mpirun)", plain, file("r2.json")},
       {"`mpirun -np 1` (bound to a core: 1 thread)", mpirun(1, true, robust), file("r3.json")},
       {"`mpirun -np 1 --bind-to none` (" + std::to_string(cores) + " threads)", mpirun(1, false, robust), file("r4.json")},
       {"`mpirun -np 2` (a core and 1 thread each)", mpirun(2, true, robust), file("r5.json")}},
      reps);
  for (const auto& r : rs)
    if (!r.ok || r.out != rs[0].out) {
      std::fprintf(stderr, "bench_mpi: %s: %s\n", r.label.c_str(), r.ok ? "its JSON differs from 1 thread's" : "failed");
      return 1;
    }

  // 2. kme refine
  const std::vector<std::string> refine_base = {"refine", motion, "", "--budget", std::to_string(budget), "--trials-per-candidate",
                                                "4", "--seed", "1", "--json", "--quiet"};
  auto refine_to = [&](const std::string& out) {
    auto a = refine_base;
    a[2] = file(out);
    return a;
  };
  std::vector<std::string> refine_plain = {KME_CLI_BINARY};
  const auto f1 = refine_to("f1.kmotion");
  refine_plain.insert(refine_plain.end(), f1.begin(), f1.end());
  const std::vector<Run> fs = fastest(
      {{"1 process, " + std::to_string(cores) + " threads (no mpirun)", refine_plain, file("f1.json")},
       {"`mpirun -np 1 --bind-to none` (" + std::to_string(cores) + " threads)", mpirun(1, false, refine_to("f2.kmotion")),
        file("f2.json")},
       {"`mpirun -np 2` (a core and 1 thread each)", mpirun(2, true, refine_to("f3.kmotion")), file("f3.json")}},
      reps);
  const std::string out1 = slurp(file("f1.kmotion"));
  for (std::size_t k = 0; k < fs.size(); ++k)
    if (!fs[k].ok || slurp(file("f" + std::to_string(k + 1) + ".kmotion")) != out1 || without_run(fs[k].out) != without_run(fs[0].out)) {
      std::fprintf(stderr, "bench_mpi: refine, %s: %s\n", fs[k].label.c_str(), fs[k].ok ? "its OUT or report differs" : "failed");
      return 1;
    }
  long rollouts = 0, generations = 0;
  for (const char* key : {"\"rollouts\": ", "\"generations\": "}) {
    const auto at = fs[0].out.find(key);
    const long v = at == std::string::npos ? 0 : std::atol(fs[0].out.c_str() + at + std::string(key).size());
    (key[1] == 'r' ? rollouts : generations) = v;
  }

  // 3. mpirun's start-up: one trial on one thread, with and without it
  const std::vector<std::string> one = {"robust", motion, "--trials", "1", "--jobs", "1", "--json"};
  std::vector<std::string> one_plain = {KME_CLI_BINARY};
  one_plain.insert(one_plain.end(), one.begin(), one.end());
  const std::vector<Run> ss = fastest({{"1 trial, no mpirun", one_plain, file("s1.json")},
                                       {"1 trial, `mpirun -np 1`", mpirun(1, true, one), file("s2.json")},
                                       {"1 trial, `mpirun -np 2`", mpirun(2, true, one), file("s3.json")}},
                                      reps);
  std::filesystem::remove_all(dir);
  for (const auto& r : ss)
    if (!r.ok) return 1;

  // the model: CPU s per rollout on one core, mpirun's start-up
  const double per_rollout = rs[0].cpu / trials, per_rollout_wall = rs[0].wall / trials;
  const double startup = std::max(0.0, ss[1].wall - ss[0].wall), startup2 = std::max(0.0, ss[2].wall - ss[0].wall);
  const std::size_t cut = motion.find_last_of('/');
  const std::string name = cut == std::string::npos ? motion : motion.substr(cut + 1);
  std::printf("one rollout of %s: %.3f s CPU (%.3f s wall) on one core; mpirun's start-up about %.2f s\n", name.c_str(),
              per_rollout, per_rollout_wall, startup);
  if (write_path.empty()) return 0;
  auto cost = [&](double n, double slots) { return n * per_rollout / slots + startup; };
  auto human = [](double s) {
    return s < 120 ? fixed(s, 0) + " s" : s < 7200 ? fixed(s / 60, 0) + " min" : fixed(s / 3600, 1) + " h";
  };
  std::ostringstream o;
  o << "## Rollouts over processes with Open MPI (`bench/bench_mpi.cpp`)\n\n"
    << "`kme robust` and `kme refine` under `mpirun` ([refine.md](refine.md#beyond-one-machine-open-mpi)) against the "
       "same without it, on `" << motion << "` (the Nao lying face down, goal stand-up, 1 s settle). Every run's "
       "report (and refine's OUT) was byte-identical to the 1-thread run's.\n\n"
    << "- date: " << kme::bench::today_utc(true) << "\n"
    << "- machine: " << cores << " cores (nproc), " << kme::bench::cpu_model() << "; load average " << load_before
    << " at the start, " << kme::bench::load_average()
    << " at the end (shared machine: other engineers' builds and simulations ran at the same time, so wall times "
       "carry their load; CPU times do not)\n"
    << "- build: " << kme::bench::compiler() << ", " << kme::bench::build_config() << ", Open MPI's `" << KME_MPIRUN << "`\n"
    << "- each run " << reps << " times, interleaved; the fastest wall time kept, with that run's CPU time (the rank "
       "processes' and mpirun's)\n"
    << "- command: `" << command << "` (or `cmake --build build --target bench-mpi`); "
    << fixed(std::chrono::duration<double>(Clock::now() - started).count(), 0) << " s\n\n"
    << "**`kme robust --trials " << trials << "`**: one rollout costs " << fixed(per_rollout, 3) << " s of CPU ("
    << fixed(per_rollout_wall, 3) << " s of wall time on one thread).\n\n"
    << "| run | wall s | CPU s | speed-up over `mpirun -np 1` | over 1 thread | CPU over 1 thread |\n"
       "|---|---:|---:|---:|---:|---:|\n";
  for (const auto& r : rs) o << row(r, rs[2], rs[0]);
  o << "\nOpen MPI binds each of 1 or 2 ranks to a core, so `mpirun -np 1` runs one thread (kme's default --jobs "
       "is the cores a rank may use); `--bind-to none` gives the rank every core. mpirun's start-up (launching the "
       "ranks, MPI_Init, their exchange of hosts), one trial with `mpirun -np 1` and `-np 2` against without: "
    << fixed(startup, 2) << " s and " << fixed(startup2, 2) << " s (fastest of " << reps << ").\n\n"
    << "**`kme refine --budget " << budget << " --trials-per-candidate 4`** (" << rollouts << " rollouts in " << generations
    << " generations; the kinematic and collision checks of every candidate run on every rank, between the "
       "generations' rollouts):\n\n"
    << "| run | wall s | CPU s | speed-up over `mpirun -np 1 --bind-to none` | over no mpirun | CPU over no mpirun |\n"
       "|---|---:|---:|---:|---:|---:|\n";
  for (const auto& r : fs) o << row(r, fs[1], fs[0]);
  // what the second rank repeats: the candidates' checks (and its own start-up)
  const double serial = std::max(0.0, fs[2].cpu - fs[1].cpu);
  o << "\nThe 2 ranks' CPU exceeds 1 rank's by " << fixed(serial, 2) << " s: what every rank repeats (the candidates' "
       "kinematic and collision checks, loading the model). Of 1 rank's " << fixed(fs[1].cpu, 2) << " s, the rollouts take about "
    << fixed(static_cast<double>(rollouts) * per_rollout, 2) << " s (" << rollouts << " × " << fixed(per_rollout, 3)
    << " s).\n";
  o << "\nA speed-up needs cores nobody else uses. When the load average above is near or over the " << cores
    << " cores, the runs shared them with the others' work, and the wall times show it. The CPU columns do not "
       "depend on the load: on idle cores, P processes × c threads finish in about CPU / (P × c).\n";
  o << "\n**What 1,000 and 10,000 trials cost** (the model: trials × " << fixed(per_rollout, 3)
    << " s / (processes × threads) + start-up; `kme robust`, or `kme refine --budget` alike for its rollouts, which add "
       "per generation the candidates' checks and the wait for the generation's slowest rollout):\n\n"
    << "| cores in all | 1,000 trials | 10,000 trials |\n|---|---:|---:|\n";
  for (int slots : {1, cores, 64, 256})
    o << "| " << slots << (slots == cores ? " (this machine)" : slots > cores ? " (e.g. `mpirun -np " + std::to_string(slots) + "`)" : "")
      << " | " << human(cost(1000, slots)) << " | " << human(cost(10000, slots)) << " |\n";
  o << "\nWith more cores than a batch has rollouts (kme refine: λ × K per generation) the rest wait; a cluster pays "
       "off for `kme robust` with many trials and for `kme refine` with large K.\n";
  return kme::bench::publish_section("bench_mpi", write_path, "mpi", o.str()) ? 0 : 1;
}
