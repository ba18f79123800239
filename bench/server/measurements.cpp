// measurements.cpp - see measurements.hpp.
#include "measurements.hpp"

#include <kme/protocol/protocol.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "report.hpp"

namespace kme::bench {

// ---- statistics -------------------------------------------------------------------------------

double quantile(std::vector<double> v, double q) {  // nearest rank
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  std::size_t rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size())));
  if (rank < 1) rank = 1;
  if (rank > v.size()) rank = v.size();
  return v[rank - 1];
}
double min_of(const std::vector<double>& v) { return v.empty() ? std::nan("") : *std::min_element(v.begin(), v.end()); }
double max_of(const std::vector<double>& v) { return v.empty() ? std::nan("") : *std::max_element(v.begin(), v.end()); }

void Dist::add_rep(const std::vector<double>& samples) {
  rep_median.push_back(median(samples));
  rep_p99.push_back(quantile(samples, 0.99));
  all.insert(all.end(), samples.begin(), samples.end());
}
double Dist::med() const { return median(rep_median); }
double Dist::p99() const { return median(rep_p99); }
double Dist::med_lo() const { return min_of(rep_median); }
double Dist::med_hi() const { return max_of(rep_median); }
double Dist::min() const { return min_of(all); }
double Dist::max() const { return max_of(all); }

// ---- connections ------------------------------------------------------------------------------

Connection connect_to(int port, bool hello, const std::string& name) {
  Connection c;
  if (auto ok = c.connect("127.0.0.1", port, Millis(5000)); !ok) die("connect: " + ok.error().message());
  if (hello) {
    auto h = c.hello(name);
    if (!h) die("hello: " + h.error().message());
  }
  return c;
}

std::vector<double> get_target(Connection& c) {
  auto r = c.get_target();
  if (!r) die("get_target: " + r.error().message());
  return *r;
}

kme::client::ServerStatus status_of(Connection& c) {
  auto s = c.status();
  if (!s) die("status: " + s.error().message());
  return *s;
}

// ---- 1. round trip ----------------------------------------------------------------------------

namespace {

// one request() round trip of `ping%<k><pad>`, in microseconds; `reply_word` is pong (kme-server)
// or ping (the echo)
double round_trip(Connection& c, const std::string& pad, const std::string& reply_word, std::uint64_t& counter) {
  const std::string token = std::to_string(++counter) + pad;
  const std::string line = "ping%" + token;
  const auto t0 = Clock::now();
  auto r = c.request(line);
  const auto t1 = Clock::now();
  if (!r) die("ping: " + r.error().message());
  if (r->word != reply_word || r->fields.size() != 1 || r->fields[0] != token)
    die("ping: unexpected reply to '" + line.substr(0, 40) + "': '" + r->word + "'");
  return us_between(t0, t1);
}

}  // namespace

// n round trips to each, interleaved one by one (who goes first alternates), so both see the same
// moments of a noisy machine
void round_trips(Connection& srv, Connection& echo, int n, const std::string& pad, std::uint64_t& counter,
                 std::vector<double>& srv_us, std::vector<double>& echo_us) {
  srv_us.clear();
  echo_us.clear();
  for (int i = 0; i < n; ++i) {
    if (i % 2 == 0) srv_us.push_back(round_trip(srv, pad, "pong", counter));
    echo_us.push_back(round_trip(echo, pad, "ping", counter));
    if (i % 2 == 1) srv_us.push_back(round_trip(srv, pad, "pong", counter));
  }
}

// ---- 2. slider latency ------------------------------------------------------------------------

// one joint alternates between base and base + step; a trial waits a random time in [0, period)
// (a random phase of the loop), sends the new target and polls get_target until it shows it
SliderRun slider_via_get_target(Connection& c, std::size_t joints, std::size_t joint, double base, double step,
                                int trials, double period_s, std::mt19937& rng, int poll_gap_us) {
  SliderRun run;
  std::uniform_real_distribution<double> phase(0.0, period_s * 1e6);
  double current = get_target(c)[joint];
  Clock::time_point previous_seen{};
  bool seen_before = false;
  for (int t = 0; t < trials; ++t) {
    std::this_thread::sleep_for(std::chrono::microseconds(static_cast<long>(phase(rng))));
    const double v = current == base ? base + step : base;
    kme::PoseValues pv(joints);
    pv[joint] = v;
    const auto t0 = Clock::now();
    if (auto s = c.send_target(pv); !s) die("set: " + s.error().message());
    auto last = t0;
    bool taken = false;
    while (true) {
      if (poll_gap_us > 0 && last != t0) std::this_thread::sleep_for(std::chrono::microseconds(poll_gap_us));
      const auto r = get_target(c);
      const auto t1 = Clock::now();
      if (last != t0) run.poll_us.push_back(us_between(last, t1));
      last = t1;
      // taken: the first cycle that moved the target toward v (the acceleration limits may take
      // a few cycles more to get there)
      if (!taken && r[joint] != current) {
        taken = true;
        run.latency_ms.push_back(ms_between(t0, t1));
        if (seen_before) {
          const double p = period_s * 1e3, d = ms_between(previous_seen, t1);
          const double shift = std::fabs(std::fmod(std::fmod(d + p / 2, p) + p, p) - p / 2);
          run.phase_shift_ms.push_back(shift);
          if (ms_between(t0, t1) > p + 1.0 && shift < 0.5) ++run.slow_on_grid;
        }
        previous_seen = t1;
        seen_before = true;
      }
      if (r[joint] == v) {
        run.arrive_ms.push_back(ms_between(t0, t1));
        current = v;
        break;
      }
      if (ms_between(t0, t1) > 2000) {
        ++run.failures;
        current = r[joint];
        break;
      }
    }
  }
  return run;
}

// the same, observed through a 100 Hz pose subscription (measured angles, sent by the server's
// 10 ms event tick): shows that method's bias
std::vector<double> slider_via_pose_events(Connection& c, std::size_t joints, std::size_t joint, double base,
                                           double step, int trials, double period_s, std::mt19937& rng,
                                           int* failures) {
  std::vector<double> ms;
  std::uniform_real_distribution<double> phase(0.0, period_s * 1e6);
  if (auto s = c.subscribe_pose(100); !s) die("subscribe: " + s.error().message());
  double current = get_target(c)[joint];
  // the position settles on the target (ideal backend, small steps) before each trial
  std::this_thread::sleep_for(Millis(50));
  for (int t = 0; t < trials; ++t) {
    std::this_thread::sleep_for(std::chrono::microseconds(static_cast<long>(phase(rng))));
    const double v = current == base ? base + step : base;
    kme::PoseValues pv(joints);
    pv[joint] = v;
    if (auto e = c.poll_events(Millis(0)); !e) die("events: " + e.error().message());  // drop older ones
    const auto t0 = Clock::now();
    if (auto s = c.send_target(pv); !s) die("set: " + s.error().message());
    bool seen = false;
    while (!seen && ms_between(t0, Clock::now()) < 2000) {
      auto events = c.poll_events(Millis(50));
      const auto t1 = Clock::now();
      if (!events) die("events: " + events.error().message());
      for (const auto& m : *events) {
        if (kme::client::event_kind(m) != "pose" || m.fields.size() != joints + 1) continue;
        if (std::strtod(m.fields[1 + joint].c_str(), nullptr) == v) {
          ms.push_back(ms_between(t0, t1));
          seen = true;
          break;
        }
      }
    }
    if (!seen) ++*failures;
    current = v;
  }
  if (auto s = c.subscribe_pose(0); !s) die("unsubscribe: " + s.error().message());
  c.poll_events(Millis(0));
  return ms;
}

// waits a random time in [0, period): the next run starts at a random phase of the loop (a reset
// that waited for the target to show ends just after a cycle, which would lock the phase)
void random_phase(double period_s, std::mt19937& rng) {
  std::uniform_real_distribution<double> phase(0.0, period_s * 1e6);
  std::this_thread::sleep_for(std::chrono::microseconds(static_cast<long>(phase(rng))));
}

// ---- 3. backlog -------------------------------------------------------------------------------

long BacklogLines::index_of(double v) const {
  const double k = std::round((v - base) / delta);
  if (!(k >= 0) || k > static_cast<double>(lines.size())) return -1;
  return value(static_cast<std::size_t>(k)) == v ? static_cast<long>(k) : -1;
}

BacklogLines make_backlog(std::size_t joints, std::size_t joint, double base, std::size_t n, double span) {
  BacklogLines b;
  b.base = base;
  b.delta = span / static_cast<double>(n);
  for (std::size_t i = 1; i <= n; ++i) {
    kme::PoseValues pv(joints);
    pv[joint] = b.value(i);
    b.lines.push_back(kme::protocol::pose_line("set", pv));
    b.bytes += b.lines.back().size() + 1;
  }
  return b;
}

void reset_target(Connection& c, std::size_t joints, std::size_t joint, double v) {
  kme::PoseValues pv(joints);
  pv[joint] = v;
  if (auto s = c.set_target(pv); !s) die("set: " + s.error().message());
  const auto t0 = Clock::now();
  while (get_target(c)[joint] != v)
    if (ms_between(t0, Clock::now()) > 2000) die("the target does not reach its reset value");
}

BacklogRun backlog_server(Connection& c, const BacklogLines& b, std::size_t joint) {
  BacklogRun run;
  const double last = b.value(b.lines.size());
  const auto t0 = Clock::now();
  for (const auto& l : b.lines)
    if (auto s = c.send(l); !s) die("send: " + s.error().message());
  run.written_ms = ms_between(t0, Clock::now());
  bool first = true;
  while (true) {
    const auto r = get_target(c);  // its reply comes after the replies to every set
    const auto t1 = Clock::now();
    if (first) run.replies_ms = ms_between(t0, t1);
    first = false;
    run.seen.push_back(r[joint]);
    if (r[joint] == last) {
      run.done_ms = ms_between(t0, t1);
      break;
    }
    if (ms_between(t0, t1) > 10000) die("backlog: the last target never became the target");
  }
  if (c.dropped_errors() > 0) die("backlog: the server refused a set: " + c.last_dropped_error()->message());
  return run;
}

BacklogRun backlog_echo(Connection& e, const BacklogLines& b, std::uint64_t& counter) {
  BacklogRun run;
  const std::string token = "end" + std::to_string(++counter);
  const auto t0 = Clock::now();
  for (const auto& l : b.lines)
    if (auto s = e.send(l); !s) die("echo send: " + s.error().message());
  run.written_ms = ms_between(t0, Clock::now());
  auto r = e.request("ping%" + token);  // its echo comes after the echo of every line
  const auto t1 = Clock::now();
  if (!r || r->word != "ping" || r->fields.size() != 1 || r->fields[0] != token) die("echo: lost the backlog's end");
  run.replies_ms = run.done_ms = ms_between(t0, t1);
  return run;
}

namespace {

// the value of `joint` in a `target%v1%…` line
double target_value(const std::string& line, std::size_t joint) {
  auto m = kme::protocol::parse(line);
  if (m.word != "target" || joint >= m.fields.size()) die("raw: expected a target line, got '" + line.substr(0, 60) + "'");
  return std::strtod(m.fields[joint].c_str(), nullptr);
}

}  // namespace

// kme-server: the whole backlog in one write, then get_target until the last value
BulkRun bulk_server(RawClient& c, const BacklogLines& b, const std::string& blob, std::size_t joint) {
  BulkRun run;
  const double last = b.value(b.lines.size());
  const auto t0 = Clock::now();
  c.write_all(blob + "get_target\n");
  c.skip_lines(b.lines.size());  // ok%set
  bool first = true;
  while (true) {
    const double v = target_value(c.read_line(), joint);
    const auto t1 = Clock::now();
    if (first) run.replies_ms = ms_between(t0, t1);
    first = false;
    run.seen.push_back(v);
    if (v == last) {
      run.done_ms = ms_between(t0, t1);
      break;
    }
    if (ms_between(t0, t1) > 10000) die("bulk: the last target never became the target");
    c.write_all("get_target\n");
  }
  return run;
}

void bulk_reset(RawClient& c, const BacklogLines& b, std::size_t joints, std::size_t joint) {
  kme::PoseValues pv(joints);
  pv[joint] = b.base;
  c.write_all(kme::protocol::pose_line("set", pv) + "\n");
  if (c.read_line() != "ok%set") die("bulk: set refused");
  const auto t0 = Clock::now();
  while (true) {
    c.write_all("get_target\n");
    if (target_value(c.read_line(), joint) == b.base) return;
    if (ms_between(t0, Clock::now()) > 2000) die("bulk: the target does not reach its reset value");
  }
}

// the echo: the whole backlog and a ping in one write, until the ping comes back
double bulk_echo(RawClient& c, const BacklogLines& b, const std::string& blob) {
  const auto t0 = Clock::now();
  c.write_all(blob + "ping%bulk\n");
  c.skip_lines(b.lines.size());
  if (c.read_line() != "ping%bulk") die("bulk: lost the echo's end");
  return ms_between(t0, Clock::now());
}

void Observer::start() {
  thread = std::thread([this] {
    while (!stop.load()) {
      auto r = c.get_target();
      if (!r) return;
      if (seen.empty() || seen.back() != (*r)[joint]) seen.push_back((*r)[joint]);
    }
  });
}

void Observer::finish() {
  stop = true;
  if (thread.joinable()) thread.join();
}

void check_order(const BacklogLines& b, const std::vector<double>& seen, OrderCheck& out, bool must_end_last) {
  // where v is in the sequence sent: k for value(k); between two for a target the loop's
  // acceleration limits ramp toward a newer one (the values sent increase)
  const double last = static_cast<double>(b.lines.size());
  double previous = -1;
  for (double v : seen) {
    const long k = b.index_of(v);
    const double at = k >= 0 ? static_cast<double>(k) : (v - b.base) / b.delta;
    if (!(at >= -1e-9 && at <= last + 1e-9)) {
      out.exact = false;
      continue;
    }
    if (at < previous - 1e-9) out.ordered = false;
    if (at != previous) ++out.observed;
    previous = at;
  }
  if (must_end_last && previous != last) out.ends_at_last = false;
}

// ---- 4. control-loop cycle cost ---------------------------------------------------------------

CycleCost cycle_cost(const std::string& program, const std::string& robot, const std::string& backend, int windows,
                     int window_ms, int paced_ms) {
  CycleCost out;
  {
    ServerProcess server(program, {"--robot", robot, "--backend", backend, "--time-factor", "0"}, false);
    if (!server.ok()) {
      out.error = server.error();
      return out;
    }
    Connection c = connect_to(server.port(), true, "bench_server cycle");
    std::this_thread::sleep_for(Millis(100));
    for (int w = 0; w < windows; ++w) {
      const auto s0 = status_of(c);
      const auto t0 = Clock::now();
      std::this_thread::sleep_for(Millis(window_ms));
      const auto s1 = status_of(c);
      const auto t1 = Clock::now();
      if (s1.cycle > s0.cycle) out.us_per_cycle.push_back(us_between(t0, t1) / static_cast<double>(s1.cycle - s0.cycle));
    }
    c.disconnect();
  }
  {
    ServerProcess server(program, {"--robot", robot, "--backend", backend});
    Connection c = connect_to(server.port(), true, "bench_server paced");
    const auto s0 = status_of(c);
    std::this_thread::sleep_for(Millis(paced_ms));
    const auto s1 = status_of(c);
    out.paced_cycles = s1.cycle - s0.cycle;
    out.paced_overruns = s1.overruns - s0.overruns;
    c.disconnect();
  }
  out.ok = !out.us_per_cycle.empty();
  return out;
}

}  // namespace kme::bench
