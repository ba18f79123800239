// figures.hpp - what bench_server measured, and how it is shown: the terminal table and the
// markdown section of docs/benchmarks.md.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "measurements.hpp"

namespace kme::bench {

// docs/benchmarks.md's bench:server markers
inline const char* const kServerSection = "server";

struct Figures {
  // settings
  int reps = 0, pings = 0, trials = 0, pose_trials = 0;
  std::size_t backlog = 0, backlog_bytes = 0, short_bytes = 0, long_bytes = 0;
  double period_ms = 10, rate_hz = 100;
  std::string robot, joint, load_start, load_end;
  double wall_s = 0;
  // 1
  Dist rtt_server_short, rtt_echo_short, rtt_server_long, rtt_echo_long;
  // the short ping with both peers pinned: beside the client (same CPU) and both on another CPU
  Dist rtt_server_same, rtt_echo_same, rtt_server_cross, rtt_echo_cross;
  bool pinned = false;
  int cpu_a = -1, cpu_b = -1;
  // 2
  Dist slider, slider_arrive, slider_pose;  // taken by the loop, arrived, seen in event%pose
  std::vector<double> poll_us, phase_shift_ms;
  int slider_failures = 0, pose_failures = 0, slow_on_grid = 0;
  std::uint64_t slider_overruns = 0;  // loop overruns during the get_target trials
  // 3
  std::vector<double> bl_server_done, bl_server_replies, bl_server_written, bl_echo_done, bl_echo_written,
      bl_checked_done, bulk_server_done, bulk_server_replies, bulk_echo_done;
  OrderCheck order;
  std::size_t checked_reps = 0, observer_targets_median = 0;
  // 4
  bool cycles = false;
  CycleCost ideal_cost, sim_cost;
  std::string sim_error;
  std::uint64_t main_cycles = 0, main_overruns = 0;
};

// the figures as a table for the terminal
std::string summary(const Figures& f);

// the markdown section (publish_section puts the markers around it)
std::string section(const Figures& f, const std::string& command);

}  // namespace kme::bench
