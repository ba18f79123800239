// bench_record.cpp - recording by demonstration on the real kme-server (sim backend, the Nao):
//
//   bench_record [--seconds S] [--write PATH]
//
// 1. A recording at 100 Hz for S seconds (default 60): kme::client::Recorder on the left arm, a
//    simulated hand (sim_hand) waving it, against the baseline in the same run and server: a second
//    session subscribed to the plain event%pose at 100 Hz, stamped here on arrival. Samples
//    received, dropped (gaps over 1.5 periods), the gap jitter on the server's clock and on arrival.
// 2. The reduction of that recording to keyframes (kme::reduce_to_keyframes) at 0.005, 0.01 and
//    0.02 rad: keyframes kept, largest error, time (median of 5), against the time to copy the
//    samples (the baseline of touching every sample once).
// With --write the figures go into PATH between the bench:record markers.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "kme/client/recorder.hpp"
#include "kme/interpolation/reduce.hpp"
#include "report.hpp"
#include "server/processes.hpp"

namespace {

using kme::bench::fixed;
using kme::bench::median;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

bool connect(kme::client::Connection& c, int port, kme::client::ServerInfo* info) {
  if (!c.connect("127.0.0.1", port, 5s)) return false;
  auto h = c.hello("bench_record");
  if (!h) return false;
  *info = *h;
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 60;
  std::string write;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--seconds" && i + 1 < argc) seconds = std::atof(argv[++i]);
    else if (a == "--write" && i + 1 < argc) write = argv[++i];
    else {
      std::fprintf(stderr, "usage: bench_record [--seconds S] [--write PATH]\n");
      return 2;
    }
  }
  const std::string load_before = kme::bench::load_average();
  kme::bench::ServerProcess server(KME_SERVER_BINARY, {"--robot", "nao-rc", "--backend", "sim"});

  // the recorder's session (it controls) and the baseline's (it observes)
  kme::client::Connection rec, base;
  kme::client::ServerInfo info, base_info;
  if (!connect(rec, server.port(), &info) || !connect(base, server.port(), &base_info)) {
    std::fprintf(stderr, "bench_record: cannot reach kme-server\n");
    return 1;
  }
  std::vector<int> arm;
  for (std::size_t j = 0; j < info.joints.size(); ++j)
    if (info.joints[j].rfind("LShoulder", 0) == 0 || info.joints[j].rfind("LElbow", 0) == 0) arm.push_back(static_cast<int>(j));
  if (!base.subscribe_pose(100)) return 1;
  kme::client::Recorder r(rec, info.joints);
  if (!r.start(arm, 100)) {
    std::fprintf(stderr, "bench_record: the recording did not start\n");
    return 1;
  }
  // a hand waves the arm (pitch and elbow, 0.5 and 0.8 Hz) for the whole recording
  std::vector<double> arrivals;
  const auto t0 = Clock::now();
  for (;;) {
    const double t = std::chrono::duration<double>(Clock::now() - t0).count();
    if (t >= seconds) break;
    rec.sim_hand("LShoulderPitch", 0.6 + 0.6 * std::sin(2 * M_PI * 0.5 * t));
    rec.sim_hand("LElbowRoll", -0.8 + 0.5 * std::sin(2 * M_PI * 0.8 * t));
    r.poll(10ms);
    if (auto events = base.poll_events(0ms))
      for (const auto& m : *events)
        if (kme::client::as_joint_values(m, "pose")) arrivals.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
  }
  auto finished = r.finish(10s);
  rec.sim_release();
  const auto timing = r.timing();
  const kme::client::RecordTiming stamped = kme::client::record_timing(r.samples().times, 0.01);
  // the same samples on arrival (what a client without the server's clock sees)
  const kme::client::RecordTiming plain = kme::client::record_timing(arrivals, 0.01);

  // the reduction at three tolerances, against copying the samples
  std::vector<double> copy_ms;
  for (int k = 0; k < 5; ++k) {
    const auto c0 = Clock::now();
    kme::JointSamples copy = r.samples();
    copy_ms.push_back(std::chrono::duration<double>(Clock::now() - c0).count() * 1000);
    if (copy.rows.size() != r.samples().rows.size()) return 1;
  }
  struct Reduction {
    double tolerance;
    bool spline;
    double ms, largest;
    std::size_t keys;
  };
  std::vector<Reduction> reductions;
  for (double tol : {0.005, 0.01, 0.02})
    for (bool spline : {false, true}) {
      std::vector<double> ms;
      kme::ReducedMotion reduced;
      for (int k = 0; k < 5; ++k) {
        const auto c0 = Clock::now();
        reduced = kme::reduce_to_keyframes(r.samples(), r.joint_names(), tol, kme::ReduceOptions{spline});
        ms.push_back(std::chrono::duration<double>(Clock::now() - c0).count() * 1000);
      }
      reductions.push_back({tol, spline, median(ms), reduced.largest_error, reduced.motion.poses.size()});
    }

  std::ostringstream out;
  out << "## Recording by demonstration (`bench/bench_record.cpp`)\n\n"
      << "`kme::client::Recorder` (what `kme record` runs) on the real kme-server (`--backend sim`, nao-rc, a 100 Hz "
         "loop), the left arm (4 joints) limp and waved by a simulated hand (`sim_hand`, 0.5 and 0.8 Hz), recorded "
         "at 100 Hz for "
      << fixed(seconds, 0)
      << " s of wall time. The baseline, in the same run and server: a second session subscribed to the plain "
         "`event%pose` at 100 Hz, each line stamped on arrival.\n\n"
      << "- date: " << kme::bench::today_utc(true) << "\n"
      << "- machine: " << std::thread::hardware_concurrency() << " cores, " << kme::bench::cpu_model()
      << "; load average " << load_before << " at the start, " << kme::bench::load_average() << " at the end\n"
      << "- build: " << kme::bench::compiler() << ", " << kme::bench::build_config() << "\n"
      << "- command: `build/bin/bench_record --seconds " << fixed(seconds, 0) << " --write docs/benchmarks.md`\n"
      << "- the end: " << (finished ? "stiffness back, every joint within 0.1 rad of its hold" : finished.error().message()) << "\n\n"
      << "| stream | samples | expected | dropped | largest gap ms | gap jitter RMS ms |\n|---|---:|---:|---:|---:|---:|\n"
      << "| stamped (`subscribe%pose%100%stamped`), the server's clock | " << stamped.samples << " | "
      << static_cast<long>(std::lround(timing.duration / 0.01)) + 1 << " | " << stamped.dropped << " | "
      << fixed(stamped.largest_gap * 1000, 1) << " | " << fixed(stamped.jitter_rms * 1000, 3) << " |\n"
      << "| plain `event%pose` at 100 Hz, on arrival (baseline) | " << plain.samples << " | "
      << static_cast<long>(std::lround(seconds / 0.01)) << " | " << plain.dropped << " | " << fixed(plain.largest_gap * 1000, 1)
      << " | " << fixed(plain.jitter_rms * 1000, 3) << " |\n\n"
      << "The stamped samples are every measured cycle, so their gaps on the server's clock are the loop's "
         "period exactly; the plain stream is sent by the server's 100 Hz network tick from the newest snapshot, "
         "so it repeats or skips cycles and its arrival times carry the network thread's and the client's "
         "scheduling.\n\n"
      << "Reducing the recording (" << r.samples().times.size() << " samples × 4 joints) to keyframes: linear only "
      << "(Douglas–Peucker, the baseline), and with spline keyframes where they need fewer (what `kme record` writes); "
      << "median of 5; copying the samples once: " << fixed(median(copy_ms), 3) << " ms:\n\n"
      << "| tolerance rad | reduction | keyframes | samples per keyframe | largest error rad | ms |\n|---:|---|---:|---:|---:|---:|\n";
  for (const auto& red : reductions)
    out << "| " << fixed(red.tolerance, 3) << " | " << (red.spline ? "linear or spline (`kme record`)" : "linear only") << " | " << red.keys << " | "
        << fixed(static_cast<double>(r.samples().times.size()) / static_cast<double>(std::max<std::size_t>(red.keys, 1)), 1)
        << " | " << fixed(red.largest, 4) << " | " << fixed(red.ms, 2) << " |\n";
  std::fputs(out.str().c_str(), stdout);
  return kme::bench::publish_section("bench_record", write, "record", out.str()) ? 0 : 1;
}
