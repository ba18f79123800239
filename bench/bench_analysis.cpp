// bench_analysis.cpp - the cost of `kme check`'s analysis (kme::analysis::analyze) on the bundled
// Nao: a 10 s motion sampled at 100 Hz, the whole analysis and each of its parts, against bare
// mj_forward calls on the same samples (the same model, the same qpos) in the same run.
//
//   bench_analysis [--reps R] [--write PATH]
//
// Medians of R repetitions of each, CPU time of this thread (and wall time beside it: the machine
// is shared); --write puts the figures between the bench:analysis markers of docs/benchmarks.md.
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <mujoco/mujoco.h>

#include "kme/analysis/analysis.hpp"
#include "kme/body/balance.hpp"
#include "kme/body/state.hpp"
#include "kme/interpolation/trajectory.hpp"
#include "report.hpp"

namespace {

using namespace kme;
using kme::bench::fixed;
using kme::bench::median;
using Clock = std::chrono::steady_clock;

const char* const kSection = "analysis";
constexpr double kRate = 100;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
double cpu_now() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// 10 s on the Nao: squats and arm swings, minimum-jerk, 1 s a pose (within the limits, slow enough
// to be clean but for what the analysis finds in it: the work is the same either way)
Motion ten_seconds(const RobotDescription& robot) {
  Motion m;
  m.robot = robot.name;
  m.joints = robot.joint_names();
  auto with = [&](std::initializer_list<std::pair<const char*, double>> set) {
    auto v = robot.rest_pose();
    for (const auto& [name, value] : set) v[static_cast<std::size_t>(robot.index_of(name))] = value;
    return v;
  };
  const std::vector<std::vector<double>> cycle = {
      robot.rest_pose(),
      with({{"LShoulderPitch", 0.2}, {"RShoulderPitch", 0.2}}),
      with({{"LHipPitch", -0.8}, {"LKneePitch", 1.6}, {"LAnklePitch", -0.8}, {"RHipPitch", -0.8}, {"RKneePitch", 1.6},
            {"RAnklePitch", -0.8}, {"LShoulderPitch", 0.4}, {"RShoulderPitch", 0.4}}),
      with({{"RShoulderPitch", -1.0}, {"RShoulderRoll", -0.6}, {"HeadYaw", -0.5}}),
      with({{"LShoulderPitch", -1.0}, {"LShoulderRoll", 0.6}, {"HeadYaw", 0.5}}),
  };
  for (int p = 0; p < 11; ++p) {
    Pose pose;
    pose.name = "p" + std::to_string(p + 1);
    pose.time = 1.0;
    pose.interpolation = Interpolation::minimum_jerk;
    pose.values = Pose::full(cycle[static_cast<std::size_t>(p) % cycle.size()]);
    m.poses.push_back(std::move(pose));
  }
  return m;  // the first pose's time is not played: 10 transitions of 1 s
}

struct Timing {
  double cpu = 0, wall = 0;  // s, medians
  std::size_t findings = 0;
};

template <class F>
Timing time_reps(int reps, F&& f) {
  std::vector<double> cpu, wall;
  std::size_t findings = 0;
  for (int r = 0; r < reps; ++r) {
    const auto w0 = Clock::now();
    const double c0 = cpu_now();
    findings = f();
    cpu.push_back(cpu_now() - c0);
    wall.push_back(seconds_since(w0));
  }
  return {median(cpu), median(wall), findings};
}

}  // namespace

int main(int argc, char** argv) {
  int reps = 9;
  std::string write_path, command = argv[0];
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    command += " " + arg;
    if (i + 1 < argc && (arg == "--reps" || arg == "--write")) {
      const std::string v = argv[++i];
      command += " " + v;
      if (arg == "--reps") reps = std::atoi(v.c_str());
      if (arg == "--write") write_path = v;
    } else {
      std::fprintf(stderr, "usage: %s [--reps R] [--write PATH]\n", argv[0]);
      return 2;
    }
  }
  if (reps <= 0) {
    std::fprintf(stderr, "error: --reps must be positive\n");
    return 2;
  }
  const auto found = find_robot("nao-rc");
  if (!found.robot) {
    std::fprintf(stderr, "bench_analysis: the bundled robot nao-rc is not found\n");
    return 1;
  }
  std::string error;
  const auto model = body::BodyModel::load(*found.robot, &error);
  if (!model) {
    std::fprintf(stderr, "bench_analysis: %s\n", error.c_str());
    return 1;
  }
  const RobotDescription& robot = model->robot();
  const Motion motion = ten_seconds(robot);
  const auto started = Clock::now();
  const std::string load_before = kme::bench::load_average();

  // the samples as the analysis takes them, stood on the ground: their qpos for the baseline
  const Trajectory traj = resolve(motion, joint_limits(robot), {});
  const auto samples = static_cast<std::size_t>(std::ceil(traj.duration() * kRate - 1e-9)) + 1;
  const mjModel* m = model->model();
  std::vector<double> qpos(samples * static_cast<std::size_t>(m->nq));
  {
    body::BodyState state(model);
    std::vector<double> q(robot.size());
    int stance = -1;
    for (std::size_t i = 0; i < samples; ++i) {
      traj.value(static_cast<double>(i) / kRate, q);
      state.set_pose(q);
      stance = body::stand(state, stance).foot;
      std::memcpy(&qpos[i * static_cast<std::size_t>(m->nq)], state.data()->qpos, sizeof(double) * static_cast<std::size_t>(m->nq));
    }
  }
  mjData* d = mj_makeData(m);
  const Timing bare = time_reps(reps, [&] {
    for (std::size_t i = 0; i < samples; ++i) {
      std::memcpy(d->qpos, &qpos[i * static_cast<std::size_t>(m->nq)], sizeof(double) * static_cast<std::size_t>(m->nq));
      mju_zero(d->qvel, m->nv);
      mj_forward(m, d);
    }
    return std::size_t{0};
  });
  mj_deleteData(d);

  struct Part {
    const char* what;
    std::vector<FindingKind> kinds;
    Timing t;
  };
  std::vector<Part> parts = {
      {"the whole analysis: kinematic + self-collision + static balance + ZMP + torque (`kme check`)", {}, {}},
      {"kinematic only (limit, velocity, acceleration, time: libkme's check_findings)",
       {FindingKind::limit, FindingKind::velocity, FindingKind::acceleration, FindingKind::time}, {}},
      {"self-collision only (151 geom pairs per sample)", {FindingKind::collision}, {}},
      {"static balance only (stance, support polygon, CoM margin)", {FindingKind::balance}, {}},
      {"torque only (fixed-feet `mj_inverse`, peaks and RMS)", {FindingKind::torque}, {}},
  };
  for (Part& part : parts) {
    analysis::AnalysisOptions o;
    o.kinds = part.kinds;
    part.t = time_reps(reps, [&] { return analysis::analyze(motion, model, o).findings.size(); });
    std::printf("%-40.40s cpu %8.2f ms  wall %8.2f ms  %5.0fx real time  %5.2fx bare mj_forward  (%zu findings)\n", part.what,
                part.t.cpu * 1000, part.t.wall * 1000, traj.duration() / part.t.cpu, part.t.cpu / bare.cpu, part.t.findings);
  }
  std::printf("%-40.40s cpu %8.2f ms  wall %8.2f ms  %5.0fx real time\n", "bare mj_forward (baseline)", bare.cpu * 1000,
              bare.wall * 1000, traj.duration() / bare.cpu);

  if (!write_path.empty()) {
    std::ostringstream out;
    out << "## `kme check`'s analysis (`bench/bench_analysis.cpp`)\n\n"
        << "`kme::analysis::analyze` on the bundled Nao (`nao-rc`, 22 joints) for a " << fixed(traj.duration(), 1)
        << " s motion (squats and arm swings, minimum-jerk) sampled at " << fixed(kRate, 0) << " Hz (" << samples
        << " samples), against a baseline in the same run: bare `mj_forward` on the same model for the same samples "
           "(each sample's qpos, stood on its foot, copied in first; velocities zero). The analysis is one thread. "
           "Median of "
        << reps << " runs each; CPU time of the thread, wall time beside it.\n\n"
        << "- date: " << kme::bench::today_utc(true) << "\n"
        << "- machine: " << std::thread::hardware_concurrency() << " cores (nproc), " << kme::bench::cpu_model()
        << "; load average " << load_before << " at the start, " << kme::bench::load_average()
        << " at the end (shared machine)\n"
        << "- build: " << kme::bench::compiler() << ", " << kme::bench::build_config() << "\n"
        << "- command: `" << command << "` (or `cmake --build build --target bench-analysis`); "
        << fixed(seconds_since(started), 1) << " s\n\n"
        << "| " << fixed(traj.duration(), 0) << " s at " << fixed(kRate, 0)
        << " Hz | CPU ms | wall ms | × real time | / bare `mj_forward` | findings |\n|---|---:|---:|---:|---:|---:|\n";
    for (const Part& part : parts)
      out << "| " << part.what << " | " << fixed(part.t.cpu * 1000, 1) << " | " << fixed(part.t.wall * 1000, 1) << " | "
          << fixed(traj.duration() / part.t.cpu, 0) << "× | " << fixed(part.t.cpu / bare.cpu, 2) << "× | "
          << part.t.findings << " |\n";
    out << "| bare `mj_forward` × " << samples << " (baseline) | " << fixed(bare.cpu * 1000, 1) << " | "
        << fixed(bare.wall * 1000, 1) << " | " << fixed(traj.duration() / bare.cpu, 0) << "× | 1.00× | |\n\n"
        << "× real time is the motion's duration over the CPU time: how many times faster than the robot would play "
           "it. Per sample the whole analysis poses the body, stands it on its stance foot (`body::stand`: up to three "
           "placements and support polygons), tests the self-collision pairs, and for ZMP and torque runs "
           "`mj_inverse` on the fixed-feet model; `mj_forward` does the full forward dynamics of one state once.\n";
    if (!kme::bench::publish_section("bench_analysis", write_path, kSection, out.str())) return 1;
  }
  return 0;
}
