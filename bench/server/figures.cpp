// figures.cpp - see figures.hpp.
#include "figures.hpp"

#include <algorithm>
#include <cmath>
#include <locale>
#include <sstream>
#include <thread>

#include "report.hpp"

namespace kme::bench {

namespace {

std::size_t slow_trials(const Figures& f) {
  return static_cast<std::size_t>(std::count_if(f.slider.all.begin(), f.slider.all.end(),
                                                [&](double ms) { return ms > f.period_ms + 1.0; }));
}

double ratio(double a, double b) { return b > 0 ? a / b : std::nan(""); }
double rate_per_s(std::size_t n, double ms) { return ms > 0 ? static_cast<double>(n) / (ms / 1000.0) : std::nan(""); }
std::string kilo(double v) { return std::isfinite(v) ? fixed(v / 1000.0, 1) + " k" : "n/a"; }
std::string times(double r) { return std::isfinite(r) ? fixed(r, 2) + "×" : "n/a"; }
std::string pair(double a, double b, int digits) { return fixed(a, digits) + " / " + fixed(b, digits); }

struct Row {
  std::string what, server, baseline, ratio;
};

// the figures, once, for the terminal and for the markdown table
std::vector<Row> rows(const Figures& f) {
  std::vector<Row> r;
  auto rtt = [&](const std::string& what, const Dist& s, const Dist& e) {
    r.push_back({what + ", median / p99 µs", pair(s.med(), s.p99(), 1), pair(e.med(), e.p99(), 1) + " (echo)",
                 times(ratio(s.med(), e.med())) + " / " + times(ratio(s.p99(), e.p99()))});
  };
  rtt("round trip `ping%<n>` (" + std::to_string(f.short_bytes) + " B)", f.rtt_server_short, f.rtt_echo_short);
  rtt("round trip, pose-sized ping (" + std::to_string(f.long_bytes) + " B)", f.rtt_server_long, f.rtt_echo_long);
  if (f.pinned) {
    rtt("round trip (" + std::to_string(f.short_bytes) + " B), peers on the client's CPU", f.rtt_server_same,
        f.rtt_echo_same);
    rtt("round trip (" + std::to_string(f.short_bytes) + " B), peers on another CPU", f.rtt_server_cross,
        f.rtt_echo_cross);
  }
  r.push_back({"slider: `set` → the loop takes it (`get_target` moves), median / p99 ms",
               pair(f.slider.med(), f.slider.p99(), 2), pair(f.period_ms / 2, f.period_ms, 2) + " (period / 2, period)",
               times(ratio(f.slider.med(), f.period_ms / 2)) + " / " + times(ratio(f.slider.p99(), f.period_ms))});
  r.push_back({"slider: `set` → the commanded target gets there (`get_target` = the value), median / p99 ms",
               pair(f.slider_arrive.med(), f.slider_arrive.p99(), 2), "", ""});
  r.push_back({"slider: min / max ms; trials over period + 1 ms", pair(f.slider.min(), f.slider.max(), 2) + "; " +
                   std::to_string(slow_trials(f)) + " of " + std::to_string(f.slider.all.size()),
               std::to_string(f.slider_overruns) + " loop overruns meanwhile; " + std::to_string(f.slow_on_grid) +
                   " slow trials on the loop's time grid",
               ""});
  {
    const auto over = std::count_if(f.phase_shift_ms.begin(), f.phase_shift_ms.end(), [](double d) { return d > 1.0; });
    r.push_back({"loop wake-up jitter seen by the slider trials: median / p99 ms; over 1 ms",
                 pair(median(f.phase_shift_ms), quantile(f.phase_shift_ms, 0.99), 2) + "; " + std::to_string(over) +
                     " of " + std::to_string(f.phase_shift_ms.size()),
                 "0 (a loop that wakes on time)", ""});
  }
  r.push_back({"slider through `event%pose` at 100 Hz (biased), median / p99 ms",
               pair(f.slider_pose.med(), f.slider_pose.p99(), 2), "", ""});
  const std::string n = std::to_string(f.backlog);
  auto backlog = [&](const std::string& how, const std::vector<double>& done, const std::vector<double>& replies,
                     const std::vector<double>& echo) {
    r.push_back({"backlog " + how + ": until the target is the last, ms", fixed(median(done), 1),
                 fixed(median(echo), 1) + " (all echoed)", times(ratio(median(done), median(echo)))});
    const double srv = rate_per_s(f.backlog, median(replies)), base = rate_per_s(f.backlog, median(echo));
    r.push_back({"backlog " + how + ": all replies in, ms / messages/s",
                 fixed(median(replies), 1) + " / " + kilo(srv), fixed(median(echo), 1) + " / " + kilo(base),
                 times(ratio(srv, base))});
  };
  backlog("(" + n + " `set`, `Connection::send`)", f.bl_server_done, f.bl_server_replies, f.bl_echo_done);
  r.push_back({"backlog (`Connection::send`): all written, ms", fixed(median(f.bl_server_written), 1),
               fixed(median(f.bl_echo_written), 1), ""});
  backlog("(one write, bare socket)", f.bulk_server_done, f.bulk_server_replies, f.bulk_echo_done);
  r.push_back({"newest wins (observer polling `get_target`, " + std::to_string(f.checked_reps) + " more reps)",
               std::string(f.order.exact && f.order.ordered && f.order.ends_at_last ? "held" : "**VIOLATED**") + ", " +
                   std::to_string(f.observer_targets_median) + " distinct targets seen; " +
                   fixed(median(f.bl_checked_done), 1) + " ms until the last",
               "", ""});
  if (f.cycles) {
    const double ideal = median(f.ideal_cost.us_per_cycle), sim = median(f.sim_cost.us_per_cycle);
    r.push_back({"control-loop cycle, unpaced (`--time-factor 0`), median µs (% of period)",
                 "ideal " + fixed(ideal, 2) + " (" + fixed(100 * ideal / (f.period_ms * 1000), 3) + " %)",
                 f.sim_cost.ok ? "sim " + fixed(sim, 1) + " (" + fixed(100 * sim / (f.period_ms * 1000), 1) + " %)"
                               : "sim: " + f.sim_error,
                 f.sim_cost.ok ? "sim / ideal " + fixed(ratio(sim, ideal), 0) + "×" : ""});
    r.push_back({"paced 100 Hz loop, no client: overruns / cycles",
                 "ideal " + std::to_string(f.ideal_cost.paced_overruns) + " / " + std::to_string(f.ideal_cost.paced_cycles),
                 f.sim_cost.ok ? "sim " + std::to_string(f.sim_cost.paced_overruns) + " / " +
                                     std::to_string(f.sim_cost.paced_cycles)
                               : "",
                 ""});
  }
  r.push_back({"the ideal server above, whole run: overruns / cycles",
               std::to_string(f.main_overruns) + " / " + std::to_string(f.main_cycles), "", ""});
  return r;
}

}  // namespace

std::string summary(const Figures& f) {
  std::string o = pad("measurement (medians of " + std::to_string(f.reps) + " reps)", 64) + pad("kme-server", 30) +
                  pad("baseline", 34) + "ratio\n";
  for (const Row& r : rows(f)) o += pad(r.what, 64) + pad(r.server, 30) + pad(r.baseline, 34) + r.ratio + "\n";
  return o;
}

std::string section(const Figures& f, const std::string& command) {
  std::ostringstream o;
  o.imbue(std::locale::classic());
  o << "## kme-server responsiveness (`bench/bench_server.cpp`)\n\n"
    << "The real `kme-server` (`--robot " << f.robot << " --backend ideal`, " << fixed(f.rate_hz, 0)
    << " Hz loop) on a free loopback port, against a baseline in the same process: a thread that echoes "
       "complete lines back (one `send` per read, no parsing), on loopback too. Both are driven by the same "
       "client code (`kme::client::Connection`: TCP_NODELAY, `request` for round trips, `send` for "
       "fire-and-forget). Every measurement is repeated "
    << f.reps
    << " times, alternating the two targets; the figures are medians over the repetitions of each "
       "repetition's median (or p99).\n\n"
    << "- date: " << today_utc(true) << "\n"
    << "- machine: " << std::thread::hardware_concurrency() << " cores (nproc), " << cpu_model()
    << "; load average " << f.load_start << " at the start, " << f.load_end << " at the end (shared machine)\n"
    << "- build: " << compiler() << ", " << build_config() << "\n"
    << "- command: `" << command << "` (or `cmake --build build --target bench-server`); " << fixed(f.wall_s, 1)
    << " s\n\n"
    << "| measurement | kme-server | baseline | ratio |\n"
    << "|---|---:|---:|---:|\n";
  for (const Row& r : rows(f)) o << "| " << r.what << " | " << r.server << " | " << r.baseline << " | " << r.ratio << " |\n";
  o << "\nHow each figure is taken:\n\n"
    << "- **Round trip**: " << f.pings << " sequential `Connection::request` calls to each per repetition "
       "and size, interleaved one by one (so both see the same moments of the machine), timed around "
       "the call; kme-server answers `pong%<n>`, the echo returns the line. The first two rows leave the "
       "threads where the system puts them; on a small virtual machine that decides the figure: a peer "
       "woken on another CPU costs tens of µs more than one on the client's CPU, and the in-process echo "
       "thread tends to run beside the client while the kme-server process need not. So the next two rows "
       "pin every thread of kme-server and of the echo alike, to the client's CPU (what is left is the "
       "software's own cost) and to another CPU (CPU "
    << f.cpu_a << " and " << f.cpu_b << "; the client stays on CPU " << f.cpu_a << ").\n"
    << "- **Slider latency**: " << f.trials << " trials per repetition on joint `" << f.joint
    << "`, alternating between two targets 0.02 rad apart. Each trial first waits a random time "
       "in [0, period), so `set` arrives at a random phase of the loop; the loop takes commands only at the "
       "start of a cycle, so the ideal figures are period / 2 (median) and the period (p99). The clock runs "
       "from `send_target` (fire and forget, as a slider does) until a back-to-back `get_target` reply shows "
       "the commanded target moving toward it (*takes it*), and on until it is the value sent (*gets there*: "
       "the loop's acceleration limits ramp even a 0.02 rad step over a few cycles, so this is the taken "
       "figure plus the ramp); the resolution is one `get_target` round trip (median "
    << fixed(median(f.poll_us), 1)
    << " µs). `get_target` is the least biased observer: it reads the snapshot the loop publishes at the "
       "end of the very cycle that took the target. A trial over period + 1 ms waited for a second cycle; "
       "the loop's own overrun count over the same trials is beside it. *Wake-up jitter*: between two "
       "trials the loop's publication should keep its phase (the loop sleeps until a fixed grid of "
       "deadlines); how far the detection moved in phase from one trial to the next (modulo the period) "
       "is how much later or earlier the loop thread (or the polling client) woke, plus the poll resolution. "
       "A slow trial *on the loop's time grid* (detected within 0.5 ms of the phase of the trial before) "
       "is one where the loop kept time yet the target showed a cycle late: the loop skips a cycle's "
       "publication when a reader holds the snapshot lock at that instant (`publish` uses `try_lock`, "
       "runtime/src/loop_thread.cpp; every `get_target`, `status` and the network's 10 ms tick copy "
       "the whole snapshot under that lock, runtime/src/control_loop.cpp `snapshot()`), and back-to-back "
       "polling makes that likelier (diagnosed separately: about 0.2 % of cycles were never published "
       "under ~15000 `status` reads/s, under 0.1 % at ~450/s). The robot got such a target on time; "
       "observers see it a cycle late. Off the grid, the loop thread woke late: it sleeps with "
       "`sleep_until` at normal priority, and `status` counts an overrun only when a cycle starts a whole "
       "period late, so shorter lateness shows only here. A pose subscription ("
    << f.pose_trials
    << " trials per repetition) adds two delays that are not the loop's: `event%pose` carries the "
       "*measured* angles, which a cycle reads before it commands, so they show a new target one cycle "
       "after it was taken, and the events go out on the network thread's own 10 ms tick, not in step with "
       "the loop (0 to 10 ms more).\n"
    << "- **Backlog**: " << f.backlog << " `set` lines (" << f.backlog_bytes / 1024
    << " KiB) for one joint with strictly increasing values (all within one cycle's step of the start), "
       "written by `Connection::send` one by one as fast as it goes, starting at a random phase of the loop; "
       "then `get_target` is polled until the target is the last value. Its first reply comes after the "
       "replies to every `set` (replies are in order): *all replies in*, the figure the throughput is "
       "computed from; *until the target is the last* adds the wait for the next cycle. The echo baseline "
       "gets the same lines and ends when the echo of a request written after them returns (it sends back "
       "every byte; kme-server only `ok%set`). The *one write* variant sends the same lines (then "
       "`get_target`, or a ping to the echo) in a single non-blocking write from a bare socket, the same "
       "code for both, so the client's per-line system calls are not what limits it. The newest-wins check "
       "runs in "
    << f.checked_reps
    << " separate repetitions with a second connection polling `get_target` in another thread (its load "
       "on the server's one network thread would skew the timed runs): every target it, or the sender, "
       "sees must be one of the values sent or on the loop's acceleration-limited ramp from one toward a "
       "newer one (never beyond them), never older than one seen before, and the last one in the end; the "
       "timed runs are checked the same way.\n";
  if (f.cycles)
    o << "- **Cycle cost**: a server with `--time-factor 0` runs its cycles back to back; wall time between "
         "two `status` replies divided by the cycles between them, "
      << f.ideal_cost.us_per_cycle.size()
      << " windows per backend. Overruns are `status` counts of cycles that started late, over 2 s of a "
         "paced 100 Hz server with no client.\n";
  return o.str();
}

}  // namespace kme::bench
