// bench_behaviour.cpp - what a behaviour costs per cycle, against the cycle without it.
//
//   bench_behaviour [--ticks N] [--reps R] [--write PATH]
//
// 1. the executor: BehaviourPlayer::tick playing a 25-joint motion in a loop with a condition
//    checked after each round, against Executor::tick playing the same motion alone; and
//    BehaviourPlayer::tick waiting on a condition of the IMU with no motion playing (the walker alone).
// 2. kme-server's loop: a lock-step cycle of the control loop (ideal backend, the Nao, 22 joints)
//    with its snapshot, against the same cycle plus BehaviourHost::step waiting on a joint
//    condition (what kme-server's tick adds).
// Each is the median of R runs; with --write the figures go into PATH between the bench:behaviour
// markers.
#include <kme/executor.hpp>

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

#include "kme/robot.hpp"
#include "kme/runtime/behaviour_host.hpp"
#include "kme/runtime/control_loop.hpp"
#include "kme/runtime/hardware_registry.hpp"
#include "report.hpp"

namespace {

using kme::bench::fixed;
using kme::bench::median;
using Clock = std::chrono::steady_clock;

constexpr std::size_t kJoints = 25;
constexpr double kDt = 0.01;
volatile double g_sink = 0.0;

inline void escape(void* p) { asm volatile("" : : "g"(p) : "memory"); }

double ns_per(Clock::time_point t0, long n) {
  return std::chrono::duration<double>(Clock::now() - t0).count() * 1e9 / static_cast<double>(n);
}

// a 25-joint, 20-pose .kme motion
std::string motion_text() {
  std::ostringstream out;
  out.imbue(std::locale::classic());
  out.precision(17);
  for (int k = 0; k < 20; ++k) {
    out << "play";
    for (std::size_t j = 0; j < kJoints; ++j) out << '%' << 0.5 * std::sin(0.3 * static_cast<double>(j) + 0.7 * k);
    out << '%' << 0.2 + 0.05 * (k % 5) << '\n';
  }
  return out.str();
}

struct Figures {
  double exec_ns = 0, player_ns = 0, runner_ns = 0, cycle_ns = 0, cycle_host_ns = 0, host_ns = 0;
  long ticks = 0, cycles = 0;
  int reps = 0;
};

std::string section(const Figures& f, const std::string& command) {
  std::ostringstream out;
  out << "## Behaviours per cycle (`BehaviourPlayer::tick`, `BehaviourHost::step`)\n\n"
      << "What walking a behaviour (docs/formats.md, *Behaviours*) and checking its conditions costs per cycle, "
         "against the same cycle without it, measured in the same run. Executor: a 25-joint, 20-pose motion "
         "played in a `loop` with `wait until time above 0.01` after each round, against "
         "`Executor::tick` playing the motion alone; the walker alone: `BehaviourPlayer::tick` with no motion "
         "playing, in `wait until not lying face-up` while the robot lies face up (the IMU condition, three "
         "sines and cosines, every tick, never true). kme-server: a lock-step cycle of the control loop on the ideal backend (the Nao, "
         "22 joints) with its snapshot copy, against the same cycle plus `BehaviourHost::step` waiting on a "
         "joint condition. Medians of " << f.reps << " runs of " << f.ticks << " ticks / " << f.cycles
      << " cycles.\n\n"
      << "- date: " << kme::bench::today_utc() << "\n"
      << "- machine: " << std::thread::hardware_concurrency() << " cores (nproc), " << kme::bench::cpu_model() << "\n"
      << "- build: " << kme::bench::compiler() << ", " << kme::bench::build_config() << "\n"
      << "- command: `" << command << "`\n\n"
      << "| cycle | median ns | added by the behaviour |\n"
      << "|---|---:|---:|\n"
      << "| `Executor::tick`, the motion alone (baseline) | " << fixed(f.exec_ns, 1) << " | |\n"
      << "| `BehaviourPlayer::tick`, the motion in a behaviour | " << fixed(f.player_ns, 1) << " | "
      << fixed(f.player_ns - f.exec_ns, 1) << " |\n"
      << "| `BehaviourPlayer::tick`, an IMU condition, no motion | " << fixed(f.runner_ns, 1) << " | "
      << fixed(f.runner_ns, 1) << " |\n"
      << "| control loop cycle + snapshot, idle (baseline) | " << fixed(f.cycle_ns, 0) << " | |\n"
      << "| the same + `BehaviourHost::step` | " << fixed(f.cycle_host_ns, 0) << " | "
      << fixed(f.cycle_host_ns - f.cycle_ns, 0) << " (the step alone: " << fixed(f.host_ns, 1) << ") |\n";
  return out.str();
}

}  // namespace

int main(int argc, char** argv) {
  long ticks = 1000000, cycles = 20000;
  int reps = 9;
  std::string write_path, command = "bench_behaviour";
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    command += " " + arg;
    if (i + 1 < argc && (arg == "--ticks" || arg == "--reps" || arg == "--write" || arg == "--cycles")) {
      const std::string v = argv[++i];
      command += " " + v;
      if (arg == "--ticks") ticks = std::atol(v.c_str());
      if (arg == "--cycles") cycles = std::atol(v.c_str());
      if (arg == "--reps") reps = std::atoi(v.c_str());
      if (arg == "--write") write_path = v;
    } else {
      std::fprintf(stderr, "usage: bench_behaviour [--ticks N] [--cycles N] [--reps R] [--write PATH]\n");
      return 2;
    }
  }
  Figures f;
  f.ticks = ticks;
  f.cycles = cycles;
  f.reps = reps;

  // 1. the executor
  kme::exec::Executor ex(kJoints);
  std::string err;
  if (!ex.load_text("m", motion_text(), &err)) return std::fprintf(stderr, "error: %s\n", err.c_str()), 1;
  kme::exec::BehaviourPlayer player;
  if (!player.load_text("kme-behaviour 1\nloop\n  motion m.kmotion\n  wait until time above 0.01\n", "b.kbeh", ex, &err))
    return std::fprintf(stderr, "error: %s\n", err.c_str()), 1;
  kme::exec::Executor ex2(kJoints);
  ex2.load_text("m", motion_text(), &err);
  kme::exec::BehaviourPlayer waiting;
  if (!waiting.load_text("kme-behaviour 1\nwait until not lying face-up\n", "w.kbeh", ex2, &err))
    return std::fprintf(stderr, "error: %s\n", err.c_str()), 1;
  std::vector<double> pose(kJoints, 0.0), out(kJoints, 0.0);
  kme::exec::Sensors s;
  s.torso_roll = 0.01;
  s.torso_pitch = -1.5;  // lying face up: "not lying face-up" never holds
  s.joints = pose.data();
  std::vector<double> exec_ns, player_ns, runner_ns;
  for (int r = 0; r < reps; ++r) {
    ex.start(std::size_t{0}, 1.0, pose.data());
    auto t0 = Clock::now();
    for (long i = 0; i < ticks; ++i) {
      if (!ex.tick(kDt, out.data())) ex.start(std::size_t{0}, 1.0, out.data());
      escape(out.data());
    }
    exec_ns.push_back(ns_per(t0, ticks));
    player.start(pose.data());
    t0 = Clock::now();
    for (long i = 0; i < ticks; ++i) {
      player.tick(kDt, s, out.data());
      escape(out.data());
    }
    player_ns.push_back(ns_per(t0, ticks));
    waiting.start(pose.data());
    t0 = Clock::now();
    for (long i = 0; i < ticks; ++i) {
      waiting.tick(kDt, s, out.data());
      escape(out.data());
    }
    runner_ns.push_back(ns_per(t0, ticks));
    g_sink = g_sink + out[0];
  }
  f.exec_ns = median(exec_ns);
  f.player_ns = median(player_ns);
  f.runner_ns = median(runner_ns);

  // 2. kme-server's loop, lock-step on the ideal backend
  auto found = kme::find_robot("nao-rc");
  if (!found.robot) return std::fprintf(stderr, "error: robot nao-rc not found\n"), 1;
  kme::server::HardwareRegistry registry;
  kme::server::register_ideal_backend(registry);
  std::vector<double> cycle_ns, cycle_host_ns, host_ns;
  for (int r = 0; r < reps; ++r) {
    kme::server::LoopOptions o;
    o.time_factor = 0;
    kme::server::ControlLoop loop(*found.robot, registry.make("ideal", &err), o);
    if (!loop.start_lock_step(&err)) return std::fprintf(stderr, "error: %s\n", err.c_str()), 1;
    auto t0 = Clock::now();
    for (long i = 0; i < cycles; ++i) {
      loop.step();
      const auto snap = loop.snapshot();
      g_sink = g_sink + snap.time;
    }
    cycle_ns.push_back(ns_per(t0, cycles));
    kme::exec::behaviour::Tree tree;
    kme::exec::behaviour::parse("kme-behaviour 1\nwait until joint HeadYaw above 5\n", "h.kbeh", &tree, &err);
    tree.conditions[0].index = 0;
    kme::server::BehaviourHost host(loop, tree, {});
    host.start(loop.snapshot());
    double in_host = 0;
    t0 = Clock::now();
    for (long i = 0; i < cycles; ++i) {
      loop.step();
      const auto snap = loop.snapshot();
      const auto h0 = Clock::now();
      host.step(snap);
      in_host += std::chrono::duration<double>(Clock::now() - h0).count();
    }
    cycle_host_ns.push_back(ns_per(t0, cycles));
    host_ns.push_back(in_host * 1e9 / static_cast<double>(cycles));
    loop.stop();
  }
  f.cycle_ns = median(cycle_ns);
  f.cycle_host_ns = median(cycle_host_ns);
  f.host_ns = median(host_ns);

  std::printf("Executor::tick %.1f ns, BehaviourPlayer::tick %.1f ns, waiting on the IMU %.1f ns\n",
              f.exec_ns, f.player_ns, f.runner_ns);
  std::printf("loop cycle %.0f ns, with BehaviourHost::step %.0f ns (the step alone %.1f ns)\n", f.cycle_ns,
              f.cycle_host_ns, f.host_ns);
  if (!write_path.empty() && !kme::bench::publish_section("bench_behaviour", write_path, "behaviour", section(f, command)))
    return 1;
  return 0;
}
