// bench_body.cpp - the cost of the body layer's answers (kme::body) on the bundled Nao.
//
//   bench_body [--calls N] [--reps R] [--steps S] [--write PATH]
//
// 1. a pose's forward kinematics, centre of mass, and support polygon with the stability margin
//    (standing on its soles), against a bare mj_kinematics call on the same model in the same run;
// 2. the IK solve of one drag step (what the editor runs per mouse move): a 6-joint leg moving its
//    foot, and the whole body reaching with a hand while both feet and the CoM are kept; against
//    one pose's kinematics in the same run.
// Medians of R repetitions (IK: every step of R drags); --write puts the figures between the
// bench:body markers of docs/benchmarks.md.
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "kme/body/ik.hpp"
#include "kme/body/motion_balance.hpp"
#include "report.hpp"

namespace {

using namespace kme;
using kme::bench::fixed;
using kme::bench::median;
using Clock = std::chrono::steady_clock;

const char* const kSection = "body";

inline void escape(const void* p) { asm volatile("" : : "g"(p) : "memory"); }
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// this thread's CPU time, s: on a machine shared with other work the wall clock also counts the
// time the thread waited for a core; this counts only the time it ran
double cpu_now() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(std::min<double>(static_cast<double>(v.size() - 1), std::ceil(p * static_cast<double>(v.size())) - 1));
  return v[i];
}

// random poses within the description's limits (description values)
std::vector<std::vector<double>> random_poses(const body::BodyModel& model, std::size_t count) {
  std::mt19937 rng(7);
  std::vector<std::vector<double>> out(count);
  for (auto& p : out) {
    p.resize(model.joint_count());
    for (std::size_t j = 0; j < p.size(); ++j) {
      std::uniform_real_distribution<double> u(model.joint(j).min, model.joint(j).max);
      p[j] = u(rng);
    }
  }
  return out;
}

// CPU ns per call of f(i) over `calls` calls
template <class F>
double time_calls(long calls, F&& f) {
  const double t0 = cpu_now();
  for (long i = 0; i < calls; ++i) f(i);
  return 1e9 * (cpu_now() - t0) / static_cast<double>(calls);
}

struct PoseFigures {
  double bare_ns = 0, pose_ns = 0, com_ns = 0, balance_ns = 0;
};

PoseFigures measure_poses(const body::BodyModelPtr& model, long calls, int reps) {
  const auto poses = random_poses(*model, 1000);
  const mjModel* m = model->model();
  mjData* bare = mj_makeData(m);
  body::BodyState state(model);
  // the same poses as qpos, for the bare call
  std::vector<std::vector<double>> qpos(poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) {
    state.set_pose(poses[i]);
    qpos[i].assign(state.qpos().begin(), state.qpos().end());
  }
  std::vector<double> bare_ns, pose_ns, com_ns, balance_ns;
  for (int r = 0; r < reps; ++r) {
    bare_ns.push_back(time_calls(calls, [&](long i) {
      const auto& q = qpos[static_cast<std::size_t>(i) % qpos.size()];
      std::copy(q.begin(), q.end(), bare->qpos);
      mj_kinematics(m, bare);
      escape(bare->xpos);
    }));
    pose_ns.push_back(time_calls(calls, [&](long i) {
      state.set_pose(poses[static_cast<std::size_t>(i) % poses.size()]);
      escape(state.data()->xpos);
    }));
    com_ns.push_back(time_calls(calls, [&](long i) {
      state.set_pose(poses[static_cast<std::size_t>(i) % poses.size()]);
      const body::Vec3 c = state.com();
      escape(&c);
    }));
    balance_ns.push_back(time_calls(calls, [&](long i) {
      const body::Balance b = body::standing_balance(state, poses[static_cast<std::size_t>(i) % poses.size()]);
      escape(&b);
    }));
  }
  mj_deleteData(bare);
  return {median(bare_ns), median(pose_ns), median(com_ns), median(balance_ns)};
}

struct IkFigures {
  double median_us = 0, p99_us = 0, max_us = 0;  // CPU time
  double wall_median_us = 0, wall_p99_us = 0;    // wall clock (the shared machine's waits included)
  double iterations = 0, converged = 0, error_mm = 0;
};

// a drag: `steps` solves from the same start pose, the target moving around a circle of `radius`
// (in the plane of axes a and b) from where the point is at the start
IkFigures measure_drag(const body::BodyModelPtr& model, const char* name, const body::IkOptions& options, int a, int b,
                       double radius, int steps, int reps) {
  body::IkSolver ik(model);
  const auto rest = model->robot().rest_pose();
  body::BodyState s(model);
  s.set_pose(rest);
  if (options.keep_feet || options.keep_com) body::rest_on_ground(s);
  std::string error;
  auto target = body::make_target(*model, name, {0, 0, 0}, &error);
  if (!target) {
    std::fprintf(stderr, "bench_body: %s\n", error.c_str());
    std::exit(1);
  }
  const int site = model->site_id(name);
  const body::Vec3 from = s.to_root(site >= 0 ? s.site_position(site) : s.body_position(target->body));
  std::vector<double> us, wall, iterations, errors;
  int converged = 0;
  ik.solve(rest, std::span(&*target, 1), options);  // warm up: the solver sizes its work once
  for (int r = 0; r < reps; ++r)
    for (int k = 1; k <= steps; ++k) {
      const double angle = 2 * M_PI * k / steps;
      body::Vec3 goal = from;
      goal[static_cast<std::size_t>(a)] += radius * std::sin(angle);
      goal[static_cast<std::size_t>(b)] += radius * (1 - std::cos(angle));
      target->position = goal;
      const auto t0 = Clock::now();
      const double c0 = cpu_now();
      const body::IkResult res = ik.solve(rest, std::span(&*target, 1), options);
      us.push_back(1e6 * (cpu_now() - c0));
      wall.push_back(1e6 * seconds_since(t0));
      iterations.push_back(res.iterations);
      errors.push_back(res.error);
      converged += res.converged;
    }
  IkFigures f;
  f.median_us = median(us);
  f.p99_us = percentile(us, 0.99);
  f.max_us = *std::max_element(us.begin(), us.end());
  f.wall_median_us = median(wall);
  f.wall_p99_us = percentile(wall, 0.99);
  f.iterations = median(iterations);
  f.converged = 100.0 * converged / static_cast<double>(us.size());
  f.error_mm = 1000 * percentile(errors, 0.99);
  return f;
}

std::string ik_row(const char* what, const IkFigures& f, double fk_us) {
  std::ostringstream o;
  o << "| " << what << " | " << fixed(f.median_us, 1) << " | " << fixed(f.p99_us, 1) << " | " << fixed(f.max_us, 1) << " | "
    << fixed(f.wall_median_us, 1) << " / " << fixed(f.wall_p99_us, 1) << " | " << fixed(f.iterations, 0) << " | " << fixed(f.converged, 1) << " % | " << fixed(f.error_mm, 3) << " | "
    << fixed(f.median_us / fk_us, 0) << "× |\n";
  return o.str();
}

}  // namespace

int main(int argc, char** argv) {
  long calls = 20000;
  int reps = 7, steps = 200;
  std::string write_path, command = argv[0];
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    command += " " + arg;
    if (i + 1 < argc && (arg == "--calls" || arg == "--reps" || arg == "--steps" || arg == "--write")) {
      const std::string v = argv[++i];
      command += " " + v;
      if (arg == "--calls") calls = std::atol(v.c_str());
      if (arg == "--reps") reps = std::atoi(v.c_str());
      if (arg == "--steps") steps = std::atoi(v.c_str());
      if (arg == "--write") write_path = v;
    } else {
      std::fprintf(stderr, "usage: %s [--calls N] [--reps R] [--steps S] [--write PATH]\n", argv[0]);
      return 2;
    }
  }
  if (calls <= 0 || reps <= 0 || steps <= 0) {
    std::fprintf(stderr, "error: --calls, --reps and --steps must be positive\n");
    return 2;
  }
  const auto found = find_robot("nao-rc");
  if (!found.robot) {
    std::fprintf(stderr, "bench_body: the bundled robot nao-rc is not found\n");
    return 1;
  }
  std::string error;
  const auto model = body::BodyModel::load(*found.robot, &error);
  if (!model) {
    std::fprintf(stderr, "bench_body: %s\n", error.c_str());
    return 1;
  }
  const auto started = Clock::now();
  const std::string load_before = kme::bench::load_average();

  // 1. poses
  const PoseFigures p = measure_poses(model, calls, reps);
  std::printf("per pose: mj_kinematics %.2f us, set_pose %.2f us, + com %.2f us, standing balance %.2f us\n",
              p.bare_ns / 1000, p.pose_ns / 1000, p.com_ns / 1000, p.balance_ns / 1000);

  // 2. IK drags
  body::IkOptions leg;  // the left leg's six joints move the foot (the hip motor is shared)
  const IkFigures leg_f = measure_drag(model, "LFoot", leg, 0, 2, 0.03, steps, std::max(1, reps / 2));
  body::IkOptions whole;
  whole.keep_feet = whole.keep_com = true;
  const IkFigures whole_f = measure_drag(model, "r_hand_tip", whole, 0, 2, 0.05, steps, std::max(1, reps / 2));
  std::printf("IK leg: median %.1f us p99 %.1f us (%.0f iterations, %.1f %% converged); whole body kept: median %.1f us p99 %.1f us "
              "(%.0f iterations, %.1f %% converged)\n",
              leg_f.median_us, leg_f.p99_us, leg_f.iterations, leg_f.converged, whole_f.median_us, whole_f.p99_us,
              whole_f.iterations, whole_f.converged);

  if (!write_path.empty()) {
    const double fk_us = p.pose_ns / 1000;
    std::ostringstream out;
    out << "## The body layer (`bench/bench_body.cpp`)\n\n"
        << "`kme::body` on the bundled Nao (`nao-rc`: 22 joints, the model's 27 bodies), the numbers behind the 3D "
           "view, Cartesian posing, `kme ik` and `kme balance`. Baselines are measured in the same run.\n\n"
        << "- date: " << kme::bench::today_utc(true) << "\n"
        << "- machine: " << std::thread::hardware_concurrency() << " cores (nproc), " << kme::bench::cpu_model()
        << "; load average " << load_before << " at the start, " << kme::bench::load_average()
        << " at the end (shared machine)\n"
        << "- build: " << kme::bench::compiler() << ", " << kme::bench::build_config() << "\n"
        << "- command: `" << command << "` (or `cmake --build build --target bench-body`); "
        << fixed(seconds_since(started), 1) << " s\n\n"
        << "**A pose**: 1000 random poses within the joint limits in turn, " << calls
        << " calls per run, median of " << reps << " runs; CPU time per call.\n\n"
        << "| per pose | median µs | / `mj_kinematics` |\n|---|---:|---:|\n"
        << "| bare `mj_kinematics` on the same model (baseline) | " << fixed(p.bare_ns / 1000, 2) << " | 1.00× |\n"
        << "| `BodyState::set_pose` (description values mapped, limits, `mj_kinematics` + `mj_comPos`) | "
        << fixed(p.pose_ns / 1000, 2) << " | " << fixed(p.pose_ns / p.bare_ns, 2) << "× |\n"
        << "| … + `com()` | " << fixed(p.com_ns / 1000, 2) << " | " << fixed(p.com_ns / p.bare_ns, 2) << "× |\n"
        << "| `standing_balance` (pose, `rest_on_ground`, support polygon, margin) | " << fixed(p.balance_ns / 1000, 2)
        << " | " << fixed(p.balance_ns / p.bare_ns, 2) << "× |\n\n"
        << "**IK per drag step** (`IkSolver::solve`, what the editor runs per mouse move, and `kme ik` once): each step "
           "solves from the drag's start pose (the rest pose) for a target moving round a circle from where the point "
           "is; "
        << steps << " steps per drag, " << std::max(1, reps / 2)
        << " drags. The last column compares the median with one pose's `set_pose` above. Interactive use needs well "
           "under 16 ms per frame; the aim is below 1 ms.\n\n"
        << "| drag | median µs | p99 µs | max µs | wall median / p99 µs | iterations (median) | converged | p99 error mm | / `set_pose` |\n"
        << "|---|---:|---:|---:|---:|---:|---:|---:|---:|\n"
        << ik_row("the left foot, 3 cm circle forward/up (6-joint leg, the hip motor shared)", leg_f, fk_us)
        << ik_row("the right hand, 5 cm circle forward/up, both feet and the CoM kept (whole body, root floating)", whole_f,
                  fk_us)
        << "\nTimes are this thread's CPU time (`CLOCK_THREAD_CPUTIME_ID`): on the shared machine the wall clock also "
           "counts waiting for a core, which the wall column shows.\n";
    if (!kme::bench::publish_section("bench_body", write_path, kSection, out.str())) return 1;
  }
  return 0;
}
