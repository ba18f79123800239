// bench_admission.cpp - with --token, how fast the token's holder gets control while strangers
// crowd the server, and the worst round trip of the client in control meanwhile; baselines (the
// same measurements with no strangers) in the same run.
//
//   bench_admission [--strangers N] [--tries N] [--pings N] [--server PATH] [--write PATH]
//
// starts the real kme-server (--backend ideal --token FILE, its default caps) on a free loopback
// port. The crowd: N connections from threads of this process, half saying hello without the token
// and then `ping` every 20 ms, half never saying hello and sending a blank line every 20 ms (the
// attack that locked every newcomer out); each one closed by the server reconnects at once. Then:
//
//  1. time to control: connect, hello with the token, `take_control` answered `ok`, then leave;
//     --tries times, with and without the crowd.
//  2. the controller's round trip: a client holding control sends --pings `ping%<n>` 5 ms apart;
//     median, p99 and worst, with and without the crowd (the crowd starts after control is taken).
//
// --write PATH puts the figures into PATH between the bench:admission markers.
#include <kme/client/client.hpp>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include "report.hpp"
#include "server/processes.hpp"

using namespace kme::bench;

namespace {

const char* const kSection = "admission";
const std::string kToken = "bench-admission-token-0042";

// one stranger's socket: connected to the loopback port, non-blocking; -1 when closed
int open_socket(int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) return -1;
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0 && errno != EINPROGRESS) {
    ::close(fd);
    return -1;
  }
  return fd;
}

// the crowd: `count` strangers over a few threads, each talking every 20 ms and reconnecting
// when the server closes it
class Crowd {
 public:
  Crowd(int port, int count, int threads) {
    for (int t = 0; t < threads; ++t) {
      const int share = count / threads + (t < count % threads ? 1 : 0);
      threads_.emplace_back([this, port, share, t] { run(port, share, t); });
    }
  }
  ~Crowd() {
    stop_ = true;
    for (auto& t : threads_) t.join();
  }
  long reconnects() const { return reconnects_.load(); }

 private:
  void run(int port, int share, int thread_index) {
    struct Stranger {
      int fd = -1;
      bool hello = false;  // says hello (without the token) and pings; else blank lines only
      bool greeted = false;
    };
    std::vector<Stranger> crowd(static_cast<std::size_t>(share));
    for (std::size_t i = 0; i < crowd.size(); ++i) crowd[i].hello = (i + static_cast<std::size_t>(thread_index)) % 2 == 0;
    char sink[4096];
    while (!stop_) {
      for (auto& s : crowd) {
        // (re)connect
        if (s.fd < 0) {
          s.fd = open_socket(port);
          s.greeted = false;
          if (s.fd < 0) continue;
          ++reconnects_;
        }
        // talk
        const std::string line = !s.hello ? "\n" : s.greeted ? "ping%crowd\n" : "hello%1%stranger\n";
        const ssize_t sent = ::send(s.fd, line.data(), line.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
        if (sent == static_cast<ssize_t>(line.size())) s.greeted = true;
        // read whatever came back; closed by the server: reconnect next round
        for (;;) {
          const ssize_t got = ::recv(s.fd, sink, sizeof sink, MSG_DONTWAIT);
          if (got > 0) continue;
          if (got == 0 || (errno != EAGAIN && errno != EWOULDBLOCK && errno != ENOTCONN)) {
            ::close(s.fd);
            s.fd = -1;
          }
          break;
        }
      }
      std::this_thread::sleep_for(Millis(20));
    }
    for (auto& s : crowd)
      if (s.fd >= 0) ::close(s.fd);
  }

  std::atomic<bool> stop_{false};
  std::atomic<long> reconnects_{0};
  std::vector<std::thread> threads_;
};

// ms from connecting to `take_control` answered ok (the holder then leaves); < 0 on failure
double time_to_control(int port) {
  const auto t0 = Clock::now();
  kme::client::Connection c;
  c.set_token(kToken);
  if (!c.connect("127.0.0.1", port, Millis(10000))) return -1;
  if (!c.hello("holder", Millis(10000))) return -1;
  auto r = c.request("take_control", Millis(10000));
  if (!r || r->word != "ok") return -1;
  const double ms = ms_between(t0, Clock::now());
  c.disconnect();
  return ms;
}

struct RoundTrips {
  double median = 0, p99 = 0, worst = 0;
  int failed = 0;
};

// the controller's ping round trips, 5 ms apart, µs
RoundTrips controller_round_trips(kme::client::Connection& c, int pings) {
  std::vector<double> us;
  RoundTrips out;
  for (int i = 0; i < pings; ++i) {
    const std::string token = std::to_string(i);
    const auto t0 = Clock::now();
    auto r = c.request("ping%" + token, Millis(10000));
    if (!r || r->word != "pong") {
      ++out.failed;
    } else {
      us.push_back(us_between(t0, Clock::now()));
    }
    std::this_thread::sleep_for(Millis(5));
  }
  if (us.empty()) return out;
  std::sort(us.begin(), us.end());
  out.median = median(us);
  out.p99 = us[std::min(us.size() - 1, static_cast<std::size_t>(0.99 * static_cast<double>(us.size())))];
  out.worst = us.back();
  return out;
}

struct Controls {
  double median = 0, worst = 0;
  int failed = 0;
};

Controls measure_controls(int port, int tries) {
  std::vector<double> ms;
  Controls out;
  for (int i = 0; i < tries; ++i) {
    const double t = time_to_control(port);
    if (t < 0)
      ++out.failed;
    else
      ms.push_back(t);
    std::this_thread::sleep_for(Millis(50));
  }
  if (!ms.empty()) {
    out.median = median(ms);
    out.worst = *std::max_element(ms.begin(), ms.end());
  }
  return out;
}

std::string token_file() {
  char dir[] = "/tmp/bench_admission_XXXXXX";
  if (!mkdtemp(dir)) die("cannot create a directory in /tmp");
  const std::string path = std::string(dir) + "/token";
  std::ofstream(path) << kToken << "\n";
  ::chmod(path.c_str(), 0600);
  return path;
}

}  // namespace

int main(int argc, char** argv) {
  // options
  int strangers = 200, tries = 20, pings = 1000;
  std::string server_binary = KME_SERVER_BINARY, write_path, command = argv[0];
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    command += " " + arg;
    if (i + 1 < argc && (arg == "--strangers" || arg == "--tries" || arg == "--pings" || arg == "--server" ||
                         arg == "--write")) {
      const std::string value = argv[++i];
      command += " " + value;
      if (arg == "--strangers") strangers = std::atoi(value.c_str());
      if (arg == "--tries") tries = std::atoi(value.c_str());
      if (arg == "--pings") pings = std::atoi(value.c_str());
      if (arg == "--server") server_binary = value;
      if (arg == "--write") write_path = value;
    } else {
      std::fprintf(stderr, "usage: %s [--strangers N] [--tries N] [--pings N] [--server PATH] [--write PATH]\n",
                   argv[0]);
      return 2;
    }
  }
  if (strangers < 1 || tries < 1 || pings < 1) die("--strangers, --tries and --pings must be at least 1");

  const std::string token = token_file();
  ServerProcess server(server_binary, {"--backend", "ideal", "--robot", "nao-rc", "--token", token});
  const int port = server.port();
  const std::string load_before = load_average();

  // baselines: nobody else connected
  const Controls quiet_controls = measure_controls(port, tries);
  kme::client::Connection controller;
  controller.set_token(kToken);
  if (!controller.connect("127.0.0.1", port) || !controller.hello("controller")) die("the controller cannot connect");
  auto took = controller.request("take_control");
  if (!took || took->word != "ok") die("the controller cannot take control");
  const RoundTrips quiet_trips = controller_round_trips(controller, pings);
  controller.disconnect();

  // the crowd: the same measurements
  Controls crowd_controls;
  RoundTrips crowd_trips;
  long reconnects = 0;
  {
    Crowd crowd(port, strangers, 4);
    std::this_thread::sleep_for(std::chrono::seconds(2));  // the crowd has filled its places
    crowd_controls = measure_controls(port, tries);
    kme::client::Connection c;
    c.set_token(kToken);
    if (!c.connect("127.0.0.1", port, Millis(10000)) || !c.hello("controller", Millis(10000)))
      die("the controller cannot connect through the crowd");
    auto t = c.request("take_control", Millis(10000));
    if (!t || t->word != "ok") die("the controller cannot take control through the crowd");
    crowd_trips = controller_round_trips(c, pings);
    c.disconnect();
    reconnects = crowd.reconnects();
  }
  std::error_code ec;
  std::filesystem::remove_all(std::filesystem::path(token).parent_path(), ec);

  // the table
  std::ostringstream table;
  table << "| measurement | " << strangers << " strangers | nobody else (baseline) |\n"
        << "|---|---:|---:|\n"
        << "| token holder: connect → `take_control` ok, median / worst ms (" << tries << " tries) | "
        << fixed(crowd_controls.median, 1) << " / " << fixed(crowd_controls.worst, 1) << " | "
        << fixed(quiet_controls.median, 1) << " / " << fixed(quiet_controls.worst, 1) << " |\n"
        << "| token holder: tries that failed | " << crowd_controls.failed << " | " << quiet_controls.failed << " |\n"
        << "| controller's `ping` round trip, median / p99 / worst µs (" << pings << ", 5 ms apart) | "
        << fixed(crowd_trips.median, 0) << " / " << fixed(crowd_trips.p99, 0) << " / " << fixed(crowd_trips.worst, 0)
        << " | " << fixed(quiet_trips.median, 0) << " / " << fixed(quiet_trips.p99, 0) << " / "
        << fixed(quiet_trips.worst, 0) << " |\n"
        << "| controller's pings unanswered | " << crowd_trips.failed << " | " << quiet_trips.failed << " |\n";
  std::printf("%s", table.str().c_str());
  std::printf("crowd connections made (first ones and reconnects after being closed): %ld\n", reconnects);
  if (write_path.empty()) return 0;

  std::ostringstream out;
  out << "## Admission with a token (`bench/bench_admission.cpp`)\n\n"
      << "The real `kme-server --backend ideal --token FILE` with its default caps (64 sessions, 16 without the "
         "token, 5 s to say hello) on loopback. The crowd: "
      << strangers
      << " connections from 4 threads of the benchmark, half saying hello without the token and then `ping` every "
         "20 ms, half never saying hello and sending a blank line every 20 ms; each one the server closes "
         "reconnects at once ("
      << reconnects << " connections made during the run). The baseline is the same measurements with nobody else "
         "connected, in the same run.\n\n"
      << "- date: " << today_utc(true) << "\n"
      << "- machine: " << std::thread::hardware_concurrency() << " cores (nproc), " << cpu_model()
      << "; load average " << load_before << " at the start, " << load_average() << " at the end\n"
      << "- build: " << compiler() << ", " << build_config() << "\n"
      << "- command: `" << command << "` (or `cmake --build build --target bench-admission`)\n\n"
      << table.str();
  return publish_section(argv[0], write_path, kSection, out.str()) ? 0 : 1;
}
