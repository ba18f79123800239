// measurements.hpp - bench_server's measurements: round trip, slider latency, backlog (with the
// newest-wins check) and control-loop cycle cost, and the statistics over their repetitions.
#pragma once

#include <kme/client/client.hpp>

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "processes.hpp"

namespace kme::bench {

using kme::client::Connection;

// ---- statistics -------------------------------------------------------------------------------

double quantile(std::vector<double> v, double q);  // nearest rank; NaN when v is empty
double min_of(const std::vector<double>& v);       // NaN when v is empty
double max_of(const std::vector<double>& v);

// per repetition: median and p99 of its samples; reported: the medians of those over repetitions
struct Dist {
  std::vector<double> rep_median, rep_p99, all;
  void add_rep(const std::vector<double>& samples);
  double med() const;
  double p99() const;
  double med_lo() const;
  double med_hi() const;
  double min() const;
  double max() const;
};

// ---- connections ------------------------------------------------------------------------------

Connection connect_to(int port, bool hello, const std::string& name);
std::vector<double> get_target(Connection& c);
kme::client::ServerStatus status_of(Connection& c);

// ---- 1. round trip ----------------------------------------------------------------------------

// n round trips of `ping%<k><pad>` to each, interleaved one by one (who goes first alternates), so
// both see the same moments of a noisy machine; in microseconds
void round_trips(Connection& srv, Connection& echo, int n, const std::string& pad, std::uint64_t& counter,
                 std::vector<double>& srv_us, std::vector<double>& echo_us);

// ---- 2. slider latency ------------------------------------------------------------------------

struct SliderRun {
  std::vector<double> latency_ms;  // until the loop took it: the first cycle whose target moved toward it
  std::vector<double> arrive_ms;   // until the commanded target is the value sent (acceleration limits: later)
  std::vector<double> poll_us;  // time between consecutive get_target replies: the resolution
  // how far the loop's publication moved in phase since the previous trial, ms: the loop thread's
  // wake-up jitter as the client sees it (0 for a loop that wakes on time every cycle)
  std::vector<double> phase_shift_ms;
  // trials over period + 1 ms whose detection kept the loop's phase (within 0.5 ms): the loop kept
  // time, yet the target showed a cycle late (not taken, or not published, at the first cycle)
  int slow_on_grid = 0;
  int failures = 0;
};

// one joint alternates between base and base + step; a trial waits a random time in [0, period)
// (a random phase of the loop), sends the new target and polls get_target until it moves toward it
// (taken) and then until it is the value sent (arrived)
SliderRun slider_via_get_target(Connection& c, std::size_t joints, std::size_t joint, double base, double step,
                                int trials, double period_s, std::mt19937& rng, int poll_gap_us);

// the same, observed through a 100 Hz pose subscription (measured angles, sent by the server's
// 10 ms event tick): shows that method's bias
std::vector<double> slider_via_pose_events(Connection& c, std::size_t joints, std::size_t joint, double base,
                                           double step, int trials, double period_s, std::mt19937& rng,
                                           int* failures);

// waits a random time in [0, period): the next run starts at a random phase of the loop (a reset
// that waited for the target to show ends just after a cycle, which would lock the phase)
void random_phase(double period_s, std::mt19937& rng);

// ---- 3. backlog -------------------------------------------------------------------------------

struct BacklogLines {
  std::vector<std::string> lines;  // lines[i] sets value(i + 1)
  double base = 0, delta = 0;
  std::size_t bytes = 0;
  double value(std::size_t k) const { return base + static_cast<double>(k) * delta; }  // k = 0: base
  // the index k of v (exactly value(k)), or -1
  long index_of(double v) const;
};

BacklogLines make_backlog(std::size_t joints, std::size_t joint, double base, std::size_t n, double span);

struct BacklogRun {
  double written_ms = 0;  // every line handed to the kernel
  double replies_ms = 0;  // every reply received (server: the first get_target after the lines)
  double done_ms = 0;     // server: get_target shows the last target; echo: = replies_ms
  std::vector<double> seen;  // targets the sender's own get_target polls saw
};

void reset_target(Connection& c, std::size_t joints, std::size_t joint, double v);
BacklogRun backlog_server(Connection& c, const BacklogLines& b, std::size_t joint);
BacklogRun backlog_echo(Connection& e, const BacklogLines& b, std::uint64_t& counter);

// the bulk variant, through a RawClient (processes.hpp)
struct BulkRun {
  double replies_ms = 0, done_ms = 0;
  std::vector<double> seen;
};

// kme-server: the whole backlog in one write, then get_target until the last value
BulkRun bulk_server(RawClient& c, const BacklogLines& b, const std::string& blob, std::size_t joint);
void bulk_reset(RawClient& c, const BacklogLines& b, std::size_t joints, std::size_t joint);
// the echo: the whole backlog and a ping in one write, until the ping comes back
double bulk_echo(RawClient& c, const BacklogLines& b, const std::string& blob);

// polls get_target on its own connection until told to stop: every target the loop published
// that it happened to see, in order
struct Observer {
  Connection c;
  std::size_t joint = 0;
  std::atomic<bool> stop{false};
  std::vector<double> seen;
  std::thread thread;
  void start();
  void finish();
};

struct OrderCheck {
  std::size_t observed = 0;    // distinct targets seen, in order
  // each was one of the values sent (or the start), or on the loop's acceleration-limited way from
  // one to a newer one: never beyond the values sent
  bool exact = true;
  bool ordered = true;         // never an older one after a newer one
  bool ends_at_last = true;    // and the last one seen is the last one sent
};

void check_order(const BacklogLines& b, const std::vector<double>& seen, OrderCheck& out, bool must_end_last);

// ---- 4. control-loop cycle cost ---------------------------------------------------------------

struct CycleCost {
  std::vector<double> us_per_cycle;  // unpaced, one figure per window
  std::uint64_t paced_cycles = 0, paced_overruns = 0;
  bool ok = false;
  std::string error;
};

// unpaced (`--time-factor 0`) cycles over `windows` windows, then the overruns of a paced loop
CycleCost cycle_cost(const std::string& program, const std::string& robot, const std::string& backend, int windows,
                     int window_ms, int paced_ms);

}  // namespace kme::bench
