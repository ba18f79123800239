// bench_server.cpp - kme-server's responsiveness against baselines measured in the same run.
//
//   bench_server [--reps R] [--pings N] [--trials N] [--pose-trials N] [--backlog N]
//                [--checked-reps R] [--poll-gap-us US] [--cycle-window-ms MS] [--no-cycle]
//                [--robot NAME] [--server PATH] [--write PATH]
//
// starts the real kme-server (KME_SERVER_BINARY, or --server) on a free loopback port, and a raw
// TCP line-echo server in a thread of this process, and talks to both with the same client code
// (kme::client::Connection). Each measurement is repeated R times (the two targets alternate, in
// swapped order every repetition) and the medians of the repetitions are reported:
//
//  1. round trip: N sequential `ping%<n>` -> `pong%<n>` (extended dialect, --backend ideal) against
//     the echo server answering the same bytes; short and pose-sized tokens.
//  2. slider latency: `set` of a new target for one joint (Connection::send_target, fire and
//     forget) until `get_target`, polled back to back, shows it: the control loop has taken it.
//     Each trial starts at a random phase of the loop period, so the expected distribution is
//     uniform over (0, period] plus overhead. The same through a 100 Hz `event%pose` subscription
//     is measured too, to show that method's bias.
//  3. backlog: N `set` lines (one joint, strictly increasing values) written as fast as
//     Connection::send goes, until the commanded target is the last one; an observer connection
//     polling `get_target` in another thread (separate, "checked" repetitions) checks that an older
//     target never follows a newer one. The echo server gets the same lines (its end: the echo of
//     a request written after them). Then the same backlog in one write from a bare socket (the
//     same code for both), where the client's per-line system calls no longer limit it.
//  4. control-loop cycle cost: ideal and sim with --time-factor 0 (cycles run back to back, so
//     wall time / cycles is the cost of one), and the overruns of paced 100 Hz loops.
//
// --write PATH puts the figures into PATH between the bench:server markers (nothing else changes).
//
// the pieces: server/processes (the kme-server child, the echo baseline, a bare socket, CPU
// pinning), server/measurements (the four measurements), server/figures (the tables and the
// markdown section), and report (shared with bench_executor: formatting, machine, publish_section).
#include <kme/client/client.hpp>
#include <kme/protocol/protocol.hpp>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <sched.h>

#include "report.hpp"
#include "server/figures.hpp"
#include "server/measurements.hpp"
#include "server/processes.hpp"

using namespace kme::bench;

int main(int argc, char** argv) {
  int reps = 5, pings = 2000, trials = 200, pose_trials = 30, checked_reps = 3, cycle_window_ms = 400;
  std::size_t backlog = 10000;
  int poll_gap_us = 0;
  bool cycles = true;
  std::string robot = "nao-rc", write_path;
#ifdef KME_SERVER_BINARY
  std::string program = KME_SERVER_BINARY;
#else
  std::string program = "kme-server";
#endif
  std::string command = argv[0];
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    command += " " + arg;
    const bool has_value = i + 1 < argc;
    auto number = [&](int& out) {
      out = std::atoi(argv[++i]);
      command += std::string(" ") + argv[i];
    };
    if (arg == "--no-cycle") {
      cycles = false;
    } else if (has_value && arg == "--reps") {
      number(reps);
    } else if (has_value && arg == "--pings") {
      number(pings);
    } else if (has_value && arg == "--trials") {
      number(trials);
    } else if (has_value && arg == "--pose-trials") {
      number(pose_trials);
    } else if (has_value && arg == "--checked-reps") {
      number(checked_reps);
    } else if (has_value && arg == "--poll-gap-us") {
      number(poll_gap_us);
    } else if (has_value && arg == "--cycle-window-ms") {
      number(cycle_window_ms);
    } else if (has_value && arg == "--backlog") {
      int n = 0;
      number(n);
      backlog = n > 0 ? static_cast<std::size_t>(n) : 0;
    } else if (has_value && (arg == "--robot" || arg == "--server" || arg == "--write")) {
      const std::string value = argv[++i];
      command += " " + value;
      if (arg == "--robot") robot = value;
      if (arg == "--server") program = value;
      if (arg == "--write") write_path = value;
    } else {
      std::fprintf(stderr,
                   "usage: %s [--reps R] [--pings N] [--trials N] [--pose-trials N] [--backlog N] "
                   "[--checked-reps R] [--poll-gap-us US] [--cycle-window-ms MS] [--no-cycle] [--robot NAME] [--server PATH] "
                   "[--write PATH]\n",
                   argv[0]);
      return 2;
    }
  }
  if (reps <= 0 || pings <= 0 || trials <= 0 || pose_trials <= 0 || backlog == 0 || checked_reps <= 0 ||
      cycle_window_ms <= 0) {
    std::fprintf(stderr, "bench_server: counts must be positive\n");
    return 2;
  }
  std::signal(SIGPIPE, SIG_IGN);
  const auto wall0 = Clock::now();

  Figures f;
  f.reps = reps;
  f.pings = pings;
  f.trials = trials;
  f.pose_trials = pose_trials;
  f.backlog = backlog;
  f.robot = robot;
  f.load_start = load_average();
  f.cycles = cycles;

  std::printf("bench_server: %s (%s), %d reps\n", program.c_str(), robot.c_str(), reps);
  std::fflush(stdout);
  EchoServer echo;
  auto server = std::make_unique<ServerProcess>(program, std::vector<std::string>{"--robot", robot, "--backend", "ideal"});
  Connection srv = connect_to(server->port(), true, "bench_server");
  Connection ech = connect_to(echo.port(), false, "");
  const std::size_t joints = srv.joint_count();
  std::size_t joint = 0;
  for (std::size_t j = 0; j < joints; ++j)
    if (srv.info().joints[j] == "HeadYaw") joint = j;
  f.joint = srv.info().joints[joint];
  const auto st = status_of(srv);
  f.rate_hz = st.rate > 0 ? st.rate : 100;
  f.period_ms = 1000.0 / f.rate_hz;
  const double base = get_target(srv)[joint];
  std::mt19937 rng(20261213);

  // 1. round trip: short tokens, and tokens as long as a full-pose set line
  std::uint64_t counter = 0;
  const std::size_t pose_line_bytes = kme::protocol::pose_line("set", get_target(srv)).size() + 1;
  const std::string long_pad(pose_line_bytes > 13 ? pose_line_bytes - 12 : 1, 'x');
  f.short_bytes = std::string("ping%" + std::to_string(100000) + "\n").size();
  f.long_bytes = std::string("ping%" + std::to_string(100000) + long_pad + "\n").size();
  std::vector<double> srv_us, echo_us;
  round_trips(srv, ech, 300, "", counter, srv_us, echo_us);  // warm up both paths
  counter = 100000;  // tokens of 6 digits from here on
  std::printf("1. round trip ...\n");
  std::fflush(stdout);
  for (int r = 0; r < reps; ++r) {
    for (const bool pose_sized : {false, true}) {
      round_trips(srv, ech, pings, pose_sized ? long_pad : std::string(), counter, srv_us, echo_us);
      (pose_sized ? f.rtt_server_long : f.rtt_server_short).add_rep(srv_us);
      (pose_sized ? f.rtt_echo_long : f.rtt_echo_short).add_rep(echo_us);
    }
  }
  {
    // the same with the peers placed alike: the first two CPUs this process may use
    cpu_set_t allowed;
    CPU_ZERO(&allowed);
    if (::sched_getaffinity(0, sizeof allowed, &allowed) == 0)
      for (int c = 0; c < CPU_SETSIZE && f.cpu_b < 0; ++c)
        if (CPU_ISSET(c, &allowed)) (f.cpu_a < 0 ? f.cpu_a : f.cpu_b) = c;
    if (f.cpu_b >= 0) {
      f.pinned = true;
      for (int r = 0; r < reps && f.pinned; ++r) {
        for (const bool cross : {false, true}) {
          const int peer = cross ? f.cpu_b : f.cpu_a;
          f.pinned = pin_thread(0, f.cpu_a) && echo.pin_all(peer) && pin_process(server->pid(), peer);
          if (!f.pinned) break;
          round_trips(srv, ech, 100, "", counter, srv_us, echo_us);  // settle
          round_trips(srv, ech, pings, "", counter, srv_us, echo_us);
          (cross ? f.rtt_server_cross : f.rtt_server_same).add_rep(srv_us);
          (cross ? f.rtt_echo_cross : f.rtt_echo_same).add_rep(echo_us);
        }
      }
      // back to where the system puts them, for everything else
      pin_thread(0, -1);
      echo.pin_all(-1);
      pin_process(server->pid(), -1);
      if (!f.pinned) std::printf("   (cannot pin threads to CPUs: the pinned round trips are left out)\n");
    }
  }

  // 2. slider latency
  std::printf("2. slider latency ...\n");
  std::fflush(stdout);
  const double step = 0.02;
  reset_target(srv, joints, joint, base);
  for (int r = 0; r < reps; ++r) {
    const auto before = status_of(srv).overruns;
    auto run = slider_via_get_target(srv, joints, joint, base, step, trials, f.period_ms / 1000.0, rng, poll_gap_us);
    f.slider_overruns += status_of(srv).overruns - before;
    f.slider.add_rep(run.latency_ms);
    f.slider_arrive.add_rep(run.arrive_ms);
    f.poll_us.insert(f.poll_us.end(), run.poll_us.begin(), run.poll_us.end());
    f.phase_shift_ms.insert(f.phase_shift_ms.end(), run.phase_shift_ms.begin(), run.phase_shift_ms.end());
    f.slider_failures += run.failures;
    f.slow_on_grid += run.slow_on_grid;
    f.slider_pose.add_rep(slider_via_pose_events(srv, joints, joint, base, step, pose_trials, f.period_ms / 1000.0,
                                                 rng, &f.pose_failures));
  }
  if (f.slider_failures > 0 || f.pose_failures > 0)
    std::printf("   %d get_target and %d pose-event trials saw no new target within 2 s\n", f.slider_failures,
                f.pose_failures);

  // 3. backlog
  std::printf("3. backlog ...\n");
  std::fflush(stdout);
  const BacklogLines lines = make_backlog(joints, joint, base, backlog, 0.05);
  f.backlog_bytes = lines.bytes;
  for (int r = 0; r < reps; ++r) {
    for (int k = 0; k < 2; ++k) {
      if ((r + k) % 2 == 0) {
        reset_target(srv, joints, joint, base);
        random_phase(f.period_ms / 1000.0, rng);
        auto run = backlog_server(srv, lines, joint);
        f.bl_server_done.push_back(run.done_ms);
        f.bl_server_replies.push_back(run.replies_ms);
        f.bl_server_written.push_back(run.written_ms);
        check_order(lines, run.seen, f.order, true);
      } else {
        random_phase(f.period_ms / 1000.0, rng);
        auto run = backlog_echo(ech, lines, counter);
        f.bl_echo_done.push_back(run.done_ms);
        f.bl_echo_written.push_back(run.written_ms);
      }
    }
  }
  {
    std::vector<double> seen_counts;
    for (int r = 0; r < checked_reps; ++r) {
      reset_target(srv, joints, joint, base);
      Observer obs;
      obs.c = connect_to(server->port(), true, "bench_server observer");
      obs.joint = joint;
      obs.start();
      random_phase(f.period_ms / 1000.0, rng);
      auto run = backlog_server(srv, lines, joint);
      f.bl_checked_done.push_back(run.done_ms);
      std::this_thread::sleep_for(Millis(30));  // nothing older may come back afterwards
      obs.finish();
      OrderCheck one;
      check_order(lines, obs.seen, one, true);
      seen_counts.push_back(static_cast<double>(one.observed));
      check_order(lines, run.seen, one, true);
      f.order.exact = f.order.exact && one.exact;
      f.order.ordered = f.order.ordered && one.ordered;
      f.order.ends_at_last = f.order.ends_at_last && one.ends_at_last;
      obs.c.disconnect();
    }
    f.checked_reps = static_cast<std::size_t>(checked_reps);
    f.observer_targets_median = static_cast<std::size_t>(median(seen_counts));
  }
  {
    // the same backlog in one write from a bare socket (it takes control from srv)
    std::string blob;
    for (const auto& l : lines.lines) blob += l + "\n";
    RawClient raw_srv(server->port());
    RawClient raw_echo(echo.port());
    raw_srv.write_all("hello%1%bench_server bulk\ntake_control\n");
    raw_srv.read_line();
    if (raw_srv.read_line() != "ok%take_control") die("bulk: take_control refused");
    for (int r = 0; r < reps; ++r) {
      for (int k = 0; k < 2; ++k) {
        if ((r + k) % 2 == 0) {
          bulk_reset(raw_srv, lines, joints, joint);
          random_phase(f.period_ms / 1000.0, rng);
          auto run = bulk_server(raw_srv, lines, blob, joint);
          f.bulk_server_done.push_back(run.done_ms);
          f.bulk_server_replies.push_back(run.replies_ms);
          check_order(lines, run.seen, f.order, true);
        } else {
          random_phase(f.period_ms / 1000.0, rng);
          f.bulk_echo_done.push_back(bulk_echo(raw_echo, lines, blob));
        }
      }
    }
  }
  {
    const auto s = status_of(srv);
    f.main_cycles = s.cycle;
    f.main_overruns = s.overruns;
  }
  srv.disconnect();
  ech.close();
  server.reset();

  // 4. control-loop cycle cost
  if (cycles) {
    std::printf("4. control-loop cycle cost ...\n");
    std::fflush(stdout);
    f.ideal_cost = cycle_cost(program, robot, "ideal", reps, cycle_window_ms, 2000);
    f.sim_cost = cycle_cost(program, robot, "sim", reps, cycle_window_ms, 2000);
    if (!f.sim_cost.ok) f.sim_error = f.sim_cost.error.empty() ? "no cycles" : f.sim_cost.error;
  }

  f.load_end = load_average();
  f.wall_s = std::chrono::duration<double>(Clock::now() - wall0).count();
  std::printf("\n%s", summary(f).c_str());
  std::printf("(%.1f s; load average %s -> %s)\n", f.wall_s, f.load_start.c_str(), f.load_end.c_str());
  const bool order_ok = f.order.exact && f.order.ordered && f.order.ends_at_last;
  if (!order_ok)
    std::printf("NEWEST-WINS VIOLATED: exact=%d ordered=%d ends_at_last=%d\n", f.order.exact, f.order.ordered,
                f.order.ends_at_last);
  if (!write_path.empty() && !publish_section("bench_server", write_path, kServerSection, section(f, command))) return 1;
  return order_ok ? 0 : 1;
}
