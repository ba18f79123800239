// bench_motion.cpp - the cost of KME's one motion model (libkme kme/interpolation).
//
//   bench_motion [--evals N] [--reps R] [--cycles C] [--write PATH]
//
// 1. one evaluation of the trajectory for 26 joints, per interpolation kind: the playhead's
//    sample() (what kme-server's loop and the executor run each cycle) and Trajectory::value()
//    (random access, the curves view), against a plain lerp of 26 doubles in the same run;
// 2. kme-server's control-loop cycle (in process, ideal backend, unpaced) while a 10000-pose
//    spline motion runs, against the idle loop in the same run; and a paced 100 Hz run of it;
// 3. resolving a 100000-pose motion (26 joints, all kinds, partial poses): time and peak heap,
//    against copying the motion (the cost of touching its data once) in the same run.
// Medians of R repetitions; --write puts the figures between the bench:motion markers.
#include <malloc.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "kme/interpolation/trajectory.hpp"
#include "kme/runtime/control_loop.hpp"
#include "kme/runtime/hardware_registry.hpp"
#include "report.hpp"

// ---- heap accounting: every allocation of this process, for the peak during a resolve ----

namespace {
std::atomic<long long> g_heap{0}, g_peak{0};
void count(long long bytes) {
  const long long now = g_heap.fetch_add(bytes, std::memory_order_relaxed) + bytes;
  long long peak = g_peak.load(std::memory_order_relaxed);
  while (now > peak && !g_peak.compare_exchange_weak(peak, now, std::memory_order_relaxed)) {
  }
}
}  // namespace

void* operator new(std::size_t size) {
  void* p = std::malloc(size ? size : 1);
  if (!p) throw std::bad_alloc();
  count(static_cast<long long>(malloc_usable_size(p)));
  return p;
}
void operator delete(void* p) noexcept {
  if (!p) return;
  count(-static_cast<long long>(malloc_usable_size(p)));
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept { operator delete(p); }

namespace {

using namespace kme;
using kme::bench::fixed;
using kme::bench::median;
using Clock = std::chrono::steady_clock;

constexpr std::size_t kJoints = 26;
const char* const kSection = "motion";

inline void escape(void* p) { asm volatile("" : : "g"(p) : "memory"); }
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

JointLimits limits26() {
  JointLimits l;
  l.min.assign(kJoints, -2.5);
  l.max.assign(kJoints, 2.5);
  l.vmax.assign(kJoints, 6.0);
  l.rest.assign(kJoints, 0.0);
  l.follows.assign(kJoints, -1);
  l.follow_sign.assign(kJoints, 1.0);
  l.follows[7] = 6;  // a shared motor, as Nao's hips
  return l;
}

// poses of one kind (or all kinds in turn), 0.2 .. 0.4 s apart, every joint set; handles on bezier poses
Motion motion_of(std::size_t poses, int kind, bool partial) {
  Motion m;
  for (std::size_t j = 0; j < kJoints; ++j) m.joints.push_back("j" + std::to_string(j));
  for (std::size_t k = 0; k < poses; ++k) {
    Pose p;
    p.time = 0.2 + 0.05 * static_cast<double>(k % 5);
    p.interpolation = kind >= 0 ? static_cast<Interpolation>(kind) : all_interpolations[k % 6];
    p.values.resize(kJoints);
    for (std::size_t j = 0; j < kJoints; ++j)
      if (!partial || (k + j) % 4 != 0) p.values[j] = 0.5 * std::sin(0.3 * static_cast<double>(j) + 0.7 * static_cast<double>(k));
    if (p.interpolation == Interpolation::bezier) {
      p.handles.resize(kJoints);
      for (std::size_t j = 0; j < kJoints; j += 2) p.handles[j] = JointHandles{{-0.07, 0.03}, {0.06, -0.02}};
    }
    m.poses.push_back(std::move(p));
  }
  return m;
}

// ---- 1. evaluation per kind ----

double time_playhead(const PreparedMotion& prepared, long evals) {
  std::vector<double> scratch(3 * kJoints), out(kJoints, 0.0), start(kJoints, 0.0);
  kernel::Playhead head;
  head.begin(prepared.view(), start.data(), scratch.data());
  double e = 0;
  const auto t0 = Clock::now();
  for (long i = 0; i < evals; ++i) {
    e += 0.01;
    if (head.sample(e, out.data())) {
      head.begin(prepared.view(), out.data(), scratch.data());
      e = 0;
    }
    escape(out.data());
  }
  return seconds_since(t0) * 1e9 / static_cast<double>(evals);
}

double time_random_access(const Trajectory& t, long evals) {
  std::vector<double> out(kJoints, 0.0);
  const double d = t.duration();
  double e = 0;
  const auto t0 = Clock::now();
  for (long i = 0; i < evals; ++i) {
    e += 0.0137;
    if (e >= d) e -= d;
    t.value(e, out);
    escape(out.data());
  }
  return seconds_since(t0) * 1e9 / static_cast<double>(evals);
}

double time_lerp(long evals) {
  std::vector<double> a(kJoints), b(kJoints), out(kJoints);
  for (std::size_t j = 0; j < kJoints; ++j) {
    a[j] = 0.1 * static_cast<double>(j);
    b[j] = -0.05 * static_cast<double>(j);
  }
  const double span = 0.3;
  double e = 0;
  const auto t0 = Clock::now();
  for (long i = 0; i < evals; ++i) {
    e = e + 0.01;
    if (e >= span) e = 0;
    const double u = e / span;
    for (std::size_t j = 0; j < kJoints; ++j) out[j] = a[j] + (b[j] - a[j]) * u;
    escape(out.data());
  }
  return seconds_since(t0) * 1e9 / static_cast<double>(evals);
}

// ---- 2. the control loop's cycle ----

// the ideal backend, timing each cycle from one read() to the next into a ring of time stamps
class TimedHardware : public server::RobotHardware {
 public:
  TimedHardware(std::unique_ptr<server::RobotHardware> inner, std::size_t capacity) : inner_(std::move(inner)) {
    stamps_.resize(capacity);
  }
  std::string name() const override { return inner_->name(); }
  server::ReturnType on_configure(const RobotDescription& r, const HardwareInfo* i, std::string* e) override {
    return inner_->on_configure(r, i, e);
  }
  server::ReturnType on_activate(std::string* e) override { return inner_->on_activate(e); }
  server::ReturnType on_deactivate() override { return inner_->on_deactivate(); }
  const std::vector<std::string>& sensor_names() const override { return inner_->sensor_names(); }
  server::ReturnType read(double time, double period, server::HardwareState& state) override {
    const std::size_t i = count_.load(std::memory_order_relaxed);
    stamps_[i % stamps_.size()] = Clock::now();
    count_.store(i + 1, std::memory_order_release);
    return inner_->read(time, period, state);
  }
  server::ReturnType write(double time, double period, const server::HardwareCommand& c) override {
    return inner_->write(time, period, c);
  }
  server::HardwareTiming timing() const override { return inner_->timing(); }
  std::size_t count() const { return count_.load(std::memory_order_acquire); }
  void wait_for(std::size_t n) const {
    while (count() < n) std::this_thread::yield();
  }
  // the cost of cycles [from, to): stamp i + 1 - stamp i (to - from < capacity, all stamped)
  std::vector<double> cycle_us(std::size_t from, std::size_t to) const {
    std::vector<double> us;
    for (std::size_t i = from; i + 1 < to; ++i)
      us.push_back(std::chrono::duration<double, std::micro>(stamps_[(i + 1) % stamps_.size()] - stamps_[i % stamps_.size()]).count());
    return us;
  }

 private:
  std::unique_ptr<server::RobotHardware> inner_;
  std::vector<Clock::time_point> stamps_;
  std::atomic<std::size_t> count_{0};
};

RobotDescription robot26() {
  RobotDescription r;
  r.name = "bench26";
  for (std::size_t j = 0; j < kJoints; ++j) {
    Joint joint;
    joint.name = "j" + std::to_string(j);
    joint.min = -2.5;
    joint.max = 2.5;
    joint.max_velocity = 6.0;
    r.joints.push_back(joint);
  }
  DefaultCoupling c;
  c.left = 6;
  c.right = 7;
  c.mechanical = true;
  r.default_couplings.push_back(c);
  return r;
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(p * static_cast<double>(v.size() - 1) + 0.5))];
}

struct CycleFigures {
  double idle_median = 0, idle_p99 = 0, idle_max = 0;
  double motion_median = 0, motion_p99 = 0, motion_max = 0;
  double pickup_us = 0;  // the cycle that begins the 10000-pose plan
  std::uint64_t paced_overruns = 0, paced_cycles = 0;
  double post_ms = 0;    // building the plan in the caller's thread (run_motion)
};

CycleFigures measure_cycles(std::size_t cycles) {
  CycleFigures f;
  server::HardwareRegistry registry;
  server::register_ideal_backend(registry);
  std::string error;
  auto robot = robot26();
  const Motion spline = motion_of(10000, static_cast<int>(Interpolation::spline), true);
  std::vector<double> idle, moving, pickup;
  for (int rep = 0; rep < 3; ++rep) {
    auto hw = std::make_unique<TimedHardware>(registry.make("ideal", &error), 4 * cycles + 1000);
    TimedHardware* timed = hw.get();
    server::LoopOptions o;
    o.time_factor = 0;  // unpaced: cycles back to back, each as long as it costs
    server::ControlLoop loop(robot, std::move(hw), o);
    if (!loop.start(&error)) {
      std::fprintf(stderr, "error: %s\n", error.c_str());
      std::exit(1);
    }
    loop.wait_cycles(50);
    std::size_t k = timed->count();
    timed->wait_for(k + cycles + 1);
    auto a = timed->cycle_us(k, k + cycles + 1);
    idle.insert(idle.end(), a.begin(), a.end());
    // the motion: built and posted, then the cycles that play it (the one that picks it up
    // among the first: the plan is posted at the end of run_motion)
    const auto t0 = Clock::now();
    double planned = 0;
    loop.run_motion(spline, 1.0, 0, &planned);
    f.post_ms = std::max(f.post_ms, seconds_since(t0) * 1e3);
    k = timed->count();
    timed->wait_for(k + 20 + cycles + 1);  // from 20 cycles after the post: the plan runs
    auto b = timed->cycle_us(k + 20, k + 20 + cycles + 1);
    if (!loop.snapshot().moving) std::fprintf(stderr, "warning: the motion is not running while measuring\n");
    moving.insert(moving.end(), b.begin(), b.end());
    loop.stop();
  }
  f.idle_median = median(idle);
  f.idle_p99 = percentile(idle, 0.99);
  f.idle_max = *std::max_element(idle.begin(), idle.end());
  f.motion_median = median(moving);
  f.motion_p99 = percentile(moving, 0.99);
  f.motion_max = *std::max_element(moving.begin(), moving.end());
  // what the loop does when it picks the plan up (MotionPlan::begin): the playhead begun from a pose
  {
    PrepareOptions po;
    po.first_scale = default_approach_scale;
    const PreparedMotion prepared(spline, joint_limits(robot), po);
    std::vector<double> scratch(3 * kJoints), start(kJoints);
    kernel::Playhead head;
    for (int i = 0; i < 200; ++i) {
      for (std::size_t j = 0; j < kJoints; ++j) start[j] = 0.01 * static_cast<double>((i + j) % 7);
      const auto t0 = Clock::now();
      head.begin(prepared.view(), start.data(), scratch.data());
      pickup.push_back(seconds_since(t0) * 1e6);
      escape(&head);
    }
  }
  f.pickup_us = median(pickup);
  // paced at 100 Hz for 3 s with the motion running: cycles that started late
  {
    server::LoopOptions o;
    server::ControlLoop loop(robot, registry.make("ideal", &error), o);
    if (!loop.start(&error)) std::exit(1);
    loop.run_motion(spline, 1.0, 0);
    loop.wait_cycles(5);
    const auto s0 = loop.snapshot();
    std::this_thread::sleep_for(std::chrono::seconds(3));
    const auto s1 = loop.snapshot();
    f.paced_overruns = s1.overruns - s0.overruns;
    f.paced_cycles = s1.cycle - s0.cycle;
    loop.stop();
  }
  return f;
}

// ---- 3. resolving a long motion ----

struct ResolveFigures {
  double resolve_ms = 0, prepare_ms = 0, copy_ms = 0;
  double resolve_peak_mib = 0, prepare_peak_mib = 0, copy_peak_mib = 0, motion_mib = 0;
  double duration_s = 0;
};

ResolveFigures measure_resolve(std::size_t poses, int reps) {
  ResolveFigures f;
  const auto l = limits26();
  const long long before_motion = g_heap.load();
  const Motion m = motion_of(poses, -1, true);
  f.motion_mib = static_cast<double>(g_heap.load() - before_motion) / (1 << 20);
  std::vector<double> resolve_ms, prepare_ms, copy_ms;
  for (int r = 0; r < reps; ++r) {
    {
      const long long base = g_heap.load();
      g_peak.store(base);
      const auto t0 = Clock::now();
      Motion copy = m;
      copy_ms.push_back(seconds_since(t0) * 1e3);
      escape(&copy);
      f.copy_peak_mib = static_cast<double>(g_peak.load() - base) / (1 << 20);
    }
    {
      const long long base = g_heap.load();
      g_peak.store(base);
      const auto t0 = Clock::now();
      PreparedMotion p(m, l);
      prepare_ms.push_back(seconds_since(t0) * 1e3);
      escape(&p);
      f.prepare_peak_mib = static_cast<double>(g_peak.load() - base) / (1 << 20);
    }
    {
      const long long base = g_heap.load();
      g_peak.store(base);
      std::vector<double> start(kJoints, 0.1);
      const auto t0 = Clock::now();
      Trajectory t = resolve(m, l, {.start = &start});
      resolve_ms.push_back(seconds_since(t0) * 1e3);
      f.duration_s = t.duration();
      f.resolve_peak_mib = static_cast<double>(g_peak.load() - base) / (1 << 20);
    }
  }
  f.resolve_ms = median(resolve_ms);
  f.prepare_ms = median(prepare_ms);
  f.copy_ms = median(copy_ms);
  return f;
}

}  // namespace

int main(int argc, char** argv) {
  long evals = 2000000;
  int reps = 9;
  std::size_t cycles = 3000;
  std::string write_path, command = argv[0];
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    command += " " + arg;
    if (i + 1 < argc && (arg == "--evals" || arg == "--reps" || arg == "--cycles" || arg == "--write")) {
      const std::string v = argv[++i];
      command += " " + v;
      if (arg == "--evals") evals = std::atol(v.c_str());
      if (arg == "--reps") reps = std::atoi(v.c_str());
      if (arg == "--cycles") cycles = static_cast<std::size_t>(std::atol(v.c_str()));
      if (arg == "--write") write_path = v;
    } else {
      std::fprintf(stderr, "usage: %s [--evals N] [--reps R] [--cycles C] [--write PATH]\n", argv[0]);
      return 2;
    }
  }
  if (evals <= 0 || reps <= 0 || cycles < 10) {
    std::fprintf(stderr, "error: --evals and --reps must be positive, --cycles at least 10\n");
    return 2;
  }
  const auto started = Clock::now();
  const std::string load_before = kme::bench::load_average();

  // 1. per kind, interleaved with the baseline
  const auto l = limits26();
  std::ostringstream kinds;
  kinds << "| kind | playhead `sample()` median ns | `Trajectory::value()` median ns | plain lerp median ns | sample / lerp |\n"
        << "|---|---:|---:|---:|---:|\n";
  for (Interpolation kind : all_interpolations) {
    const Motion m = motion_of(20, static_cast<int>(kind), false);
    const PreparedMotion prepared(m, l);
    std::vector<double> start(kJoints, 0.0);
    const Trajectory t = resolve(m, l, {.start = &start});
    time_playhead(prepared, evals / 10 + 1);
    std::vector<double> head_ns, value_ns, lerp_ns;
    for (int r = 0; r < reps; ++r) {
      head_ns.push_back(time_playhead(prepared, evals));
      value_ns.push_back(time_random_access(t, evals / 4));
      lerp_ns.push_back(time_lerp(evals));
    }
    const double h = median(head_ns), v = median(value_ns), b = median(lerp_ns);
    std::printf("%-13s sample %7.2f ns  value %7.2f ns  lerp %6.2f ns  (%.2fx)\n", std::string(to_string(kind)).c_str(), h, v,
                b, h / b);
    kinds << "| `" << to_string(kind) << "` | " << fixed(h, 1) << " | " << fixed(v, 1) << " | " << fixed(b, 1) << " | "
          << fixed(h / b, 2) << "× |\n";
  }

  // 2. the loop
  const CycleFigures c = measure_cycles(cycles);
  std::printf("cycle idle: median %.2f us p99 %.2f max %.2f; spline motion: median %.2f p99 %.2f max %.2f; pick-up %.2f us; "
              "paced 100 Hz: %llu overruns in %llu cycles\n",
              c.idle_median, c.idle_p99, c.idle_max, c.motion_median, c.motion_p99, c.motion_max, c.pickup_us,
              static_cast<unsigned long long>(c.paced_overruns), static_cast<unsigned long long>(c.paced_cycles));

  // 3. resolving
  const ResolveFigures r = measure_resolve(100000, std::max(3, reps / 3));
  std::printf("100000 poses: resolve %.1f ms (peak %.1f MiB), prepare %.1f ms (%.1f MiB), copy %.1f ms (%.1f MiB); motion %.1f MiB\n",
              r.resolve_ms, r.resolve_peak_mib, r.prepare_ms, r.prepare_peak_mib, r.copy_ms, r.copy_peak_mib, r.motion_mib);

  if (!write_path.empty()) {
    const double period_us = 10000.0;
    std::ostringstream out;
    out << "## One motion model (`bench/bench_motion.cpp`)\n\n"
        << "libkme's trajectory (kme/interpolation), which kme-server, `kme sample` and the executor play, for a "
        << kJoints << "-joint robot (one pair of joints sharing a motor). Baselines are measured in the same run.\n\n"
        << "- date: " << kme::bench::today_utc(true) << "\n"
        << "- machine: " << std::thread::hardware_concurrency() << " cores (nproc), " << kme::bench::cpu_model()
        << "; load average " << load_before << " at the start, " << kme::bench::load_average() << " at the end (shared machine)\n"
        << "- build: " << kme::bench::compiler() << ", " << kme::bench::build_config() << "\n"
        << "- command: `" << command << "` (or `cmake --build build --target bench-motion`); "
        << fixed(seconds_since(started), 1) << " s\n\n"
        << "**Evaluating the trajectory**, per kind: a 20-pose motion of that kind (Bezier: handles on every other "
           "joint), evaluated at 10 ms steps as the server's loop does (`kernel::Playhead::sample`, restarted at the end), "
           "and at scattered times (`Trajectory::value`, a binary search first), against a plain loop that linearly "
           "interpolates "
        << kJoints << " doubles. Median of " << reps << " runs of " << evals << " evaluations ("
        << evals / 4 << " for `value`).\n\n"
        << kinds.str() << "\n"
        << "**kme-server's control cycle** with a 10000-pose spline motion (partial poses) running, against the idle "
           "loop: the ideal backend in process, unpaced (`time_factor 0`), each cycle timed from one `read()` to the "
           "next; "
        << cycles << " cycles each, 3 times.\n\n"
        << "| loop | median µs | p99 µs | max µs | p99 / 10 ms period |\n|---|---:|---:|---:|---:|\n"
        << "| idle | " << fixed(c.idle_median, 2) << " | " << fixed(c.idle_p99, 2) << " | " << fixed(c.idle_max, 2) << " | "
        << fixed(100 * c.idle_p99 / period_us, 3) << " % |\n"
        << "| 10000-pose spline motion | " << fixed(c.motion_median, 2) << " | " << fixed(c.motion_p99, 2) << " | "
        << fixed(c.motion_max, 2) << " | " << fixed(100 * c.motion_p99 / period_us, 3) << " % |\n\n"
        << "Beginning the plan, what the loop does in the cycle that picks it up (`kernel::Playhead::begin`: the "
           "start pose clamped and coupled, the durations that depend on it, the sum of 10000 durations), timed alone: "
        << fixed(c.pickup_us, 1) << " µs (median of 200). The motion's cycles are timed from 20 cycles after the "
           "post on; a maximum far above the p99 is the loop thread descheduled on the shared machine. Building the plan in the caller's thread (`run_motion`, "
           "where allocating is fine): " << fixed(c.post_ms, 1) << " ms at most. Paced at 100 Hz for 3 s with the motion "
           "running: "
        << c.paced_overruns << " late cycles of " << c.paced_cycles << ".\n\n"
        << "**Resolving a 100000-pose motion** (" << kJoints << " joints, the six kinds in turn, a quarter of the values "
           "unset; " << fixed(r.duration_s, 0) << " s long) into a `Trajectory` (`kme::resolve`, with a start pose: "
           "preparing, playing it through once for the durations and spline tangents), and only preparing it "
           "(`PreparedMotion`, what a server plan holds), against copying the `Motion` (" << fixed(r.motion_mib, 1)
        << " MiB on the heap). Peak heap is what the step allocates beyond what was allocated before it (every "
           "`operator new` counted). Median of "
        << std::max(3, reps / 3) << " runs.\n\n"
        << "| step | median ms | peak heap MiB |\n|---|---:|---:|\n"
        << "| `resolve()` | " << fixed(r.resolve_ms, 1) << " | " << fixed(r.resolve_peak_mib, 1) << " |\n"
        << "| `PreparedMotion` | " << fixed(r.prepare_ms, 1) << " | " << fixed(r.prepare_peak_mib, 1) << " |\n"
        << "| copying the motion (baseline) | " << fixed(r.copy_ms, 1) << " | " << fixed(r.copy_peak_mib, 1) << " |\n";
    if (!kme::bench::publish_section("bench_motion", write_path, kSection, out.str())) return 1;
  }
  return 0;
}
