// bench_hardware.cpp - the real-hardware paths against their budgets, with baselines in the same run.
//
//   bench_hardware [--reps R] [--packets N] [--cycles N] [--emu PATH] [--server PATH] [--write PATH]
//
//  1. LoLA answer latency: kme-emu lola (kinematic body) sends a Nao V6 sensor packet every 12 ms
//     and times the answer to each. Against it: the real kme-server (--robot nao-v6 --backend lola),
//     and a minimal echo client of the same socket in this process (reads a packet, sends a fixed
//     actuator packet back: the least any client can take). R repetitions of N packets each, the two
//     alternating; p50 / p99 / max per repetition, medians over repetitions. Budget: 12 ms.
//  2. Dynamixel 2.0 at 1 Mbaud: kme-emu servo --robot op3 (20 XM430-W350, return delay 0) on a pty,
//     handing each reply over when its last byte would have arrived at 1 Mbaud. This program runs
//     what the dynamixel backend runs each cycle: SYNC WRITE of 20 goal positions and SYNC READ of
//     load, velocity and position (126, 10 bytes) from the 20, through kme::servo::ServoBus, N cycles.
//     Baseline: the bytes on the wire at 1 Mbaud (10 bits a byte), computed from the packet sizes.
//     The same with the emulator's wire pacing off shows the software's own cost (pty, two processes).
//
// --write PATH puts the figures into PATH between the bench:hardware markers.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include "kme/lola/lola.hpp"
#include "kme/servo/bus.hpp"
#include "kme/servo/packets.hpp"
#include "report.hpp"

extern char** environ;

using namespace kme::bench;
using Clock = std::chrono::steady_clock;

namespace {

const char* kSection = "hardware";

// a child process whose first stdout line we wait for (the emulator's device or socket)
struct Child {
  pid_t pid = -1;
  int out = -1;
  std::string first_line, err_path;
  Child(const std::string& program, std::vector<std::string> args, const std::string& err) : err_path(err) {
    std::vector<char*> argv{const_cast<char*>(program.c_str())};
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    int fds[2];
    if (pipe(fds) != 0) return;
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_adddup2(&fa, fds[1], 1);
    posix_spawn_file_actions_addclose(&fa, fds[0]);
    posix_spawn_file_actions_addopen(&fa, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (posix_spawn(&pid, program.c_str(), &fa, nullptr, argv.data(), environ) != 0) pid = -1;
    posix_spawn_file_actions_destroy(&fa);
    close(fds[1]);
    out = fds[0];
    const auto end = Clock::now() + std::chrono::seconds(20);
    char c;
    while (pid > 0 && Clock::now() < end) {
      pollfd p{out, POLLIN, 0};
      if (poll(&p, 1, 100) <= 0) continue;
      if (read(out, &c, 1) != 1 || c == '\n') break;
      first_line += c;
    }
  }
  // waits for it to end by itself (up to `limit`), then stops it
  void finish(std::chrono::seconds limit) {
    const auto end = Clock::now() + limit;
    int status = 0;
    while (pid > 0 && Clock::now() < end) {
      if (waitpid(pid, &status, WNOHANG) == pid) {
        pid = -1;
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    stop();
  }
  void stop() {
    if (pid > 0) {
      kill(pid, SIGTERM);
      int status = 0;
      for (int i = 0; i < 300 && waitpid(pid, &status, WNOHANG) == 0; ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      if (waitpid(pid, &status, WNOHANG) == 0) {
        kill(pid, SIGKILL);
        waitpid(pid, &status, 0);
      }
      pid = -1;
    }
    if (out >= 0) close(out);
    out = -1;
  }
  ~Child() { stop(); }
};

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}

struct Run {
  double p50 = NAN, p99 = NAN, max = NAN;
  std::size_t answered = 0, over_budget = 0;
  long missed = -1;
};

// the latencies the emulator wrote (µs per packet, "-" for none in time), less the first 10
// packets (start-up)
Run lola_run(const std::string& stats) {
  Run r;
  std::vector<double> v;
  std::ifstream in(stats);
  std::string x;
  r.missed = 0;
  for (int k = 0; in >> x; ++k) {
    if (k < 10) continue;
    if (x == "-") ++r.missed;
    else v.push_back(std::atof(x.c_str()));
  }
  r.answered = v.size();
  r.p50 = quantile(v, 0.5);
  r.p99 = quantile(v, 0.99);
  r.max = v.empty() ? NAN : *std::max_element(v.begin(), v.end());
  r.over_budget = static_cast<std::size_t>(std::count_if(v.begin(), v.end(), [](double us) { return us > 12000; }));
  return r;
}

// the baseline client: each sensor packet answered with one fixed actuator packet at once
void echo_client(const std::string& path, std::atomic<bool>& stop) {
  const int fd = socket(AF_UNIX, SOCK_STREAM, 0);
  sockaddr_un a{};
  a.sun_family = AF_UNIX;
  std::snprintf(a.sun_path, sizeof a.sun_path, "%s", path.c_str());
  if (connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) return;
  kme::lola::ActuatorData act;
  std::array<std::uint8_t, kme::lola::kMaxPacket> tx{}, rx{};
  const std::size_t n = kme::lola::encode(act, tx);
  std::size_t have = 0;
  while (!stop) {
    pollfd p{fd, POLLIN, 0};
    if (poll(&p, 1, 100) <= 0) continue;
    const ssize_t got = recv(fd, rx.data() + have, rx.size() - have, 0);
    if (got <= 0) break;
    have += static_cast<std::size_t>(got);
    while (have >= kme::lola::kSensorPacketSize) {  // a V6's packets are 896 bytes each
      send(fd, tx.data(), n, MSG_NOSIGNAL);
      std::memmove(rx.data(), rx.data() + kme::lola::kSensorPacketSize, have - kme::lola::kSensorPacketSize);
      have -= kme::lola::kSensorPacketSize;
    }
  }
  close(fd);
}

struct Cycle {
  double p50 = NAN, p99 = NAN;
  std::size_t failed = 0;
};

// sync write of 20 goals + sync read of 10 bytes from 20 servos, `cycles` times
Cycle dxl_cycles(const std::string& emu, const std::string& dir, bool wire, int cycles) {
  Child e(emu, {"servo", "--protocol", "2", "--robot", "op3", "--delay-us", "0", "--wire-time", wire ? "on" : "off"},
          dir + "/dxl-emu.err");
  Cycle c;
  std::string error;
  auto port = kme::servo::SerialPort::open(e.first_line, 1000000, &error);
  if (!port) {
    std::fprintf(stderr, "bench_hardware: %s\n", error.c_str());
    return c;
  }
  kme::servo::ServoBus bus(*port, kme::servo::Protocol::dxl2);
  bus.set_reply_slack(std::chrono::milliseconds(20));  // the backend's default
  std::vector<std::uint8_t> ids(20), goals(20 * 4), data(20 * 10), errors(20);
  std::vector<kme::servo::BusResult> results(20);
  for (int i = 0; i < 20; ++i) ids[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(i + 1);
  for (std::size_t i = 0; i < 20; ++i) kme::servo::put_u32(kme::servo::Protocol::dxl2, &goals[i * 4], 2048);
  std::vector<double> ms;
  for (int k = 0; k < cycles + 20; ++k) {
    const auto t0 = Clock::now();
    bus.sync_write(116, 4, ids, goals);
    bus.sync_read(126, 10, ids, data, results, errors);
    const auto t1 = Clock::now();
    if (k < 20) continue;  // warm-up
    ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    c.failed += static_cast<std::size_t>(std::count_if(results.begin(), results.end(),
                                                       [](auto r) { return r != kme::servo::BusResult::ok; }));
  }
  c.p50 = quantile(ms, 0.5);
  c.p99 = quantile(ms, 0.99);
  return c;
}

}  // namespace

int main(int argc, char** argv) {
  int reps = 3, packets = 1000, cycles = 1000;
  std::string emu = KME_EMU_BINARY, server = KME_SERVER_BINARY, write_path;
  std::string command = argv[0];
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc) {
      std::fprintf(stderr, "usage: %s [--reps R] [--packets N] [--cycles N] [--emu PATH] [--server PATH] [--write PATH]\n", argv[0]);
      return 2;
    }
    const std::string v = argv[++i];
    command += " " + a + " " + v;
    if (a == "--reps") reps = std::atoi(v.c_str());
    else if (a == "--packets") packets = std::atoi(v.c_str());
    else if (a == "--cycles") cycles = std::atoi(v.c_str());
    else if (a == "--emu") emu = v;
    else if (a == "--server") server = v;
    else if (a == "--write") write_path = v;
    else {
      std::fprintf(stderr, "bench_hardware: unknown option %s\n", a.c_str());
      return 2;
    }
  }
  if (reps <= 0 || packets <= 20 || cycles <= 0) {
    std::fprintf(stderr, "bench_hardware: counts must be positive (--packets more than 20)\n");
    return 2;
  }
  std::signal(SIGPIPE, SIG_IGN);
  char tmpl[] = "/tmp/kme-bench-hw-XXXXXX";
  const std::string dir = mkdtemp(tmpl);
  const auto wall0 = Clock::now();
  const std::string load_start = load_average();

  // 1. LoLA: kme-server, kme-server --rt (where SCHED_FIFO is allowed) and the echo client, in turn
  std::vector<Run> srv, rt, ech;
  bool rt_granted = true;
  for (int r = 0; r < reps; ++r) {
    for (int which = 0; which < 3; ++which) {
      const int target = (which + r) % 3;  // 0 server, 1 server --rt, 2 echo
      if (target == 1 && !rt_granted) continue;
      const std::string sock = dir + "/robocup", stats = dir + "/stats", err = dir + "/lola.err";
      std::remove(stats.c_str());
      Child lola(emu, {"lola", "--socket", sock, "--physics", "kinematic", "--packets", std::to_string(packets),
                       "--stats", stats},
                 err);
      if (lola.first_line.empty()) {
        std::fprintf(stderr, "bench_hardware: kme-emu lola did not start (%s)\n", slurp(err).c_str());
        return 1;
      }
      const auto limit = std::chrono::seconds(10 + packets * 12 / 1000 * 2);
      if (target != 2) {
        std::vector<std::string> args = {"--robot", "nao-v6", "--backend", "lola", "--device", sock, "--port", "52317",
                                         "--port-tries", "300"};
        if (target == 1) args.push_back("--rt");
        Child s(server, args, dir + "/server.err");
        lola.finish(limit);
        s.stop();
        if (target == 1 && slurp(dir + "/server.err").find("SCHED_FIFO priority") == std::string::npos) {
          rt_granted = false;  // not allowed here: the row says so
          continue;
        }
        (target == 0 ? srv : rt).push_back(lola_run(stats));
      } else {
        std::atomic<bool> stop{false};
        std::thread client([&] { echo_client(sock, stop); });
        lola.finish(limit);
        stop = true;
        client.join();
        ech.push_back(lola_run(stats));
      }
      const auto& last = target == 0 ? srv.back() : target == 1 ? rt.back() : ech.back();
      std::printf("lola %s rep %d: p50 %.1f us, p99 %.1f us\n",
                  target == 0 ? "kme-server" : target == 1 ? "kme-server --rt" : "echo", r + 1, last.p50, last.p99);
      std::fflush(stdout);
    }
  }
  auto med = [](const std::vector<Run>& runs, double Run::*field) {
    std::vector<double> v;
    for (const auto& r : runs) v.push_back(r.*field);
    return median(v);
  };
  auto worst = [](const std::vector<Run>& runs) {
    double m = runs.empty() ? NAN : 0;
    for (const auto& r : runs) m = std::max(m, r.max);
    return m;
  };
  auto total = [](const std::vector<Run>& runs, auto field) {
    long n = 0;
    for (const auto& r : runs) n += static_cast<long>(r.*field);
    return n;
  };

  // 2. Dynamixel 2.0 at 1 Mbaud
  const auto p = kme::servo::Protocol::dxl2;
  const std::size_t wire_bytes = kme::servo::instruction_size(p, 4 + 20 * 5) + kme::servo::instruction_size(p, 4 + 20) +
                                 20 * kme::servo::status_size(p, 10);
  const double limit_ms = static_cast<double>(wire_bytes) * 10.0 / 1e6 * 1e3;
  std::vector<double> paced50, paced99, raw50, raw99;
  std::size_t failed = 0;
  for (int r = 0; r < reps; ++r) {
    const Cycle paced = dxl_cycles(emu, dir, true, cycles), raw = dxl_cycles(emu, dir, false, cycles);
    paced50.push_back(paced.p50);
    paced99.push_back(paced.p99);
    raw50.push_back(raw.p50);
    raw99.push_back(raw.p99);
    failed += paced.failed + raw.failed;
    std::printf("dynamixel rep %d: %.3f ms (wire-paced), %.3f ms (unpaced), limit %.3f ms\n", r + 1, paced.p50, raw.p50,
                limit_ms);
    std::fflush(stdout);
  }
  const double wall_s = std::chrono::duration<double>(Clock::now() - wall0).count();

  std::ostringstream o;
  o.imbue(std::locale::classic());
  o << "## Real hardware paths (`bench/bench_hardware.cpp`)\n\n"
    << "Against the emulators (`kme-emu`), which speak the wire protocols byte for byte; baselines in the "
       "same run. Every measurement is repeated "
    << reps << " times (the LoLA targets in turn); figures are medians over the repetitions, counts and the slowest "
       "over all of them.\n\n"
    << "- date: " << today_utc(true) << "\n"
    << "- machine: " << std::thread::hardware_concurrency() << " cores (nproc), " << cpu_model() << "; load average "
    << load_start << " at the start, " << load_average() << " at the end (shared machine)\n"
    << "- build: " << compiler() << ", " << build_config() << "\n"
    << "- command: `" << command << "` (or `cmake --build build --target bench-hardware`); " << fixed(wall_s, 1)
    << " s\n\n"
    << "| measurement | KME | baseline | budget |\n"
    << "|---|---:|---:|---:|\n"
    << "| LoLA: answer to a sensor packet, median / p99 µs | " << fixed(med(srv, &Run::p50), 1) << " / "
    << fixed(med(srv, &Run::p99), 1) << " (kme-server) | " << fixed(med(ech, &Run::p50), 1) << " / "
    << fixed(med(ech, &Run::p99), 1) << " (echo client) | 12000 |\n"
    << "| LoLA: slowest answer of all reps, µs | " << fixed(worst(srv), 1) << " | " << fixed(worst(ech), 1)
    << " | 12000 |\n"
    << "| LoLA: answers over 12 ms / packets not answered in time (all reps) | " << total(srv, &Run::over_budget)
    << " / " << total(srv, &Run::missed) << " of " << total(srv, &Run::answered) << " | " << total(ech, &Run::over_budget)
    << " / " << total(ech, &Run::missed) << " of " << total(ech, &Run::answered) << " | 0 |\n";
  if (!rt.empty())
    o << "| LoLA, kme-server --rt (SCHED_FIFO 80): median / p99 / slowest µs; over 12 ms, not answered in time | "
      << fixed(med(rt, &Run::p50), 1) << " / " << fixed(med(rt, &Run::p99), 1) << " / " << fixed(worst(rt), 1) << "; "
      << total(rt, &Run::over_budget) << ", " << total(rt, &Run::missed) << " of " << total(rt, &Run::answered)
      << " | | 12000 |\n";
  else
    o << "| LoLA, kme-server --rt | not measured: SCHED_FIFO not allowed on this machine | | |\n";
  o << "| Dynamixel 2.0, 1 Mbaud, 20 servos: sync write + sync read (10 B each), median / p99 ms | "
    << fixed(median(paced50), 3) << " / " << fixed(median(paced99), 3) << " (emulator at wire pace) | "
    << fixed(limit_ms, 3) << " (" << wire_bytes << " bytes on the wire) | 10 (100 Hz) |\n"
    << "| the same, emulator answering at once (software, pty and scheduling only), median / p99 ms | "
    << fixed(median(raw50), 3) << " / " << fixed(median(raw99), 3) << " | 0 | |\n"
    << "| Dynamixel: replies missing or bad over all cycles | " << failed << " | 0 | |\n"
    << "\nHow each figure is taken:\n\n"
    << "- **LoLA**: `kme-emu lola --physics kinematic --packets " << packets
    << "` sends a V6-shaped sensor packet every 12 ms (absolute clock) and times, per packet, from its `send` "
       "to the arrival of the first answer after it. The server is `kme-server --robot nao-v6 --backend lola` "
       "at normal scheduling, and again with `--rt` (its loop thread at SCHED_FIFO 80, the rest normal): "
       "the loop wakes on the packet, runs the cycle, encodes and sends the answer. The baseline is a client thread in this program that answers each 896-byte packet with a "
       "prepared actuator packet, no decoding: what the socket and the scheduler cost. The first 10 packets "
       "of each run (start-up) are left out. A packet counts as not answered in time when the next one goes out first "
       "(a loop that wakes late answers only the newest packet waiting). The emulator runs at normal priority on "
       "the same shared CPUs, so a slow answer may also be the emulator's own late wake-up (an answer waiting in "
       "the socket for it); `--rt` raises only kme-server's loop thread.\n"
    << "- **Dynamixel**: `kme-emu servo --protocol 2 --robot op3 --delay-us 0` (the op3 description sets "
       "return_delay_us 0), " << cycles
    << " cycles after 20 of warm-up, each the dynamixel backend's per-cycle transaction: SYNC WRITE of "
       "Goal Position (116, 4 bytes) to ids 1..20, then SYNC READ of Present Current .. Present Position "
       "(126, 10 bytes) from the 20, timed around both calls. With `--wire-time on` the emulator hands each "
       "reply to the pty when its last byte would have arrived at 1 Mbaud (replies one after the other), so "
       "the bus's own time is in the figure; the limit is the bytes of the cycle at 10 bits per byte: "
       "sync write 14 + 5·20, sync read request 14 + 20, replies 20 · (11 + 10). The emulator counts the "
       "requests' bytes too (the host's write to the pty returns at once, the emulator holds the replies "
       "until the request would have arrived), so what the measurement adds to the limit is the host "
       "software, the pty and the two processes' scheduling; the unpaced row is that alone. A reply counts "
       "as missing when it does not come within 20 ms (the backend's `timeout_us`) of the one before.\n";
  std::printf("%s", o.str().c_str());
  return publish_section("bench_hardware", write_path, kSection, o.str()) ? 0 : 1;
}
