// bench_resources: what hostile or merely large input costs (issue 12), each against a baseline
// measured in the same run.
//
//  - kme-server memory: RSS with no session (the baseline), per idle session, per session holding a
//    full upload, and after they all closed;
//  - a newcomer's hello with 3,000 connections open, against the same with none open;
//  - the largest robot and motion files the tools accept: load time and peak memory of `kme` and
//    of kme-server's start, against this program reading the same bytes (the least any loader
//    needs) and a small file.
//
// bench_resources [--write docs/benchmarks.md] [--quick]
// bench_resources --read FILE     (the baseline child: reads FILE into memory, touches every byte)
// bench_resources --measure CMD…  (runs CMD, prints its seconds, peak KiB and exit status)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include "report.hpp"
#include "server/processes.hpp"

extern char** environ;

namespace fs = std::filesystem;
using namespace kme::bench;

namespace {

const char* const kServer = KME_SERVER_BINARY;
const char* const kCli = KME_CLI_BINARY;
std::string g_self;  // this program, for the baseline child

// ---- measuring processes -----------------------------------------------------------------------

struct Run {
  double seconds = 0;
  double peak_mib = 0;  // the child's peak resident set (ru_maxrss)
  int status = -1;      // exit code, or -1 when killed
};

// runs argv with stdout and stderr to /dev/null; wall time and peak RSS from wait4. Linux counts
// into a child's peak the peak of the process it was forked from (exec records the old memory's
// high-water mark), so this is called in a small runner process (--measure), never in the
// benchmark itself, whose generated files once took hundreds of MiB.
Run run_here(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  const auto started = Clock::now();
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) die("cannot start " + args[0] + ": " + std::strerror(rc));
  int status = 0;
  rusage usage{};
  if (::wait4(pid, &status, 0, &usage) != pid) die("wait4 failed");
  Run r;
  r.seconds = ms_between(started, Clock::now()) / 1000.0;
  r.peak_mib = static_cast<double>(usage.ru_maxrss);  // KiB here; run() converts
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

// runs argv through `bench_resources --measure argv...`, which prints "seconds peak_kib status"
Run run(const std::vector<std::string>& args) {
  std::vector<std::string> runner{g_self, "--measure"};
  runner.insert(runner.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (const auto& a : runner) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  int out[2];
  if (pipe(out) != 0) die("pipe failed");
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, out[1], 1);
  posix_spawn_file_actions_addclose(&actions, out[0]);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(out[1]);
  if (rc != 0) die("cannot start the runner: " + std::string(std::strerror(rc)));
  std::string text;
  char buffer[256];
  ssize_t got;
  while ((got = ::read(out[0], buffer, sizeof buffer)) > 0) text.append(buffer, static_cast<std::size_t>(got));
  ::close(out[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  Run r;
  double kib = 0;
  if (std::sscanf(text.c_str(), "%lf %lf %d", &r.seconds, &kib, &r.status) != 3) die("runner: '" + text + "'");
  r.peak_mib = kib / 1024.0;
  return r;
}

// the median run of `reps` (by time); the peak is the largest seen
Run median_run(const std::vector<std::string>& args, int reps) {
  std::vector<Run> runs;
  for (int i = 0; i < reps; ++i) runs.push_back(run(args));
  std::sort(runs.begin(), runs.end(), [](const Run& a, const Run& b) { return a.seconds < b.seconds; });
  Run m = runs[runs.size() / 2];
  for (const auto& r : runs) m.peak_mib = std::max(m.peak_mib, r.peak_mib);
  return m;
}

// a field of /proc/PID/status in KiB ("VmRSS", "VmHWM"), or NaN
double proc_kib(pid_t pid, const std::string& field) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(field + ":", 0) == 0) return std::atof(line.c_str() + field.size() + 1);
  return std::nan("");
}
double rss_mib(pid_t pid) { return proc_kib(pid, "VmRSS") / 1024.0; }

// the baseline child: the file's bytes in memory once, every byte touched
int read_file(const char* path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return 1;
  std::string text(static_cast<std::size_t>(fs::file_size(path)), '\0');  // sized once, as the loaders do
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  std::size_t lines = static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
  std::printf("%zu bytes, %zu lines\n", text.size(), lines);
  return 0;
}

// ---- generated files ---------------------------------------------------------------------------

std::string g_dir;

std::string write_file(const std::string& name, const std::string& text) {
  const std::string path = g_dir + "/" + name;
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) die("cannot write " + path);
  return path;
}

// a robot description of n joints in the original format, as compact as it allows (100,000 fit in
// the 16 MiB a robot file may have): L/R twins, mirrored by their names
std::string robot_text(int n) {
  std::string s = "<Robot><JointNumber>" + std::to_string(n) + "</JointNumber>\n";
  s.reserve(static_cast<std::size_t>(n) * 110);
  for (int i = 0; i < n; ++i)
    s += std::string("<Joint><name>") + (i % 2 ? "R" : "L") + "J" + std::to_string(i / 2) +
         "</name><minBound>-1</minBound><maxBound>1</maxBound><indexOrder>" + std::to_string(i) + "</indexOrder></Joint>\n";
  return s + "</Robot>\n";
}

// one joint followed by `bytes` of unknown elements
std::string unknown_elements_text(std::size_t bytes) {
  std::string s =
      "<Robot kmeFormat=\"1\"><name>u</name><JointNumber>1</JointNumber>\n<Joint><name>A</name><minBound>-1</minBound>"
      "<maxBound>1</maxBound><indexOrder>0</indexOrder><mirrorPartner>A</mirrorPartner><mirrorSign>1</mirrorSign>\n";
  s.reserve(bytes + 200);
  while (s.size() < bytes) s += "<unknown/>\n";
  return s + "</Joint></Robot>\n";
}

// nao-rc's 22 joints (wire order) as CSV: `rows` poses 0.1 s apart
const char* const kNaoRc[] = {"HeadYaw", "HeadPitch", "LShoulderPitch", "LShoulderRoll", "LElbowYaw", "LElbowRoll",
                              "LHipYawPitch", "LHipRoll", "LHipPitch", "LKneePitch", "LAnklePitch", "LAnkleRoll",
                              "RHipYawPitch", "RHipRoll", "RHipPitch", "RKneePitch", "RAnklePitch", "RAnkleRoll",
                              "RShoulderPitch", "RShoulderRoll", "RElbowYaw", "RElbowRoll"};
std::string csv_text(std::size_t bytes) {
  std::string s = "time";
  for (const char* j : kNaoRc) s += std::string(",") + j;
  s += "\n";
  s.reserve(bytes + 200);
  char row[512];
  for (int r = 0; s.size() < bytes; ++r) {
    int len = std::snprintf(row, sizeof row, "%.1f", (r + 1) * 0.1);
    for (int j = 0; j < 22; ++j) len += std::snprintf(row + len, sizeof row - len, ",%.4f", 0.1 * std::sin(r * 0.01 + j));
    s.append(row, static_cast<std::size_t>(len)).push_back('\n');
  }
  return s;
}

// the same poses as .kme (the original format: one play%values%time line per pose)
std::string kme_text(std::size_t bytes) {
  std::string s;
  s.reserve(bytes + 200);
  char row[512];
  for (int r = 0; s.size() < bytes; ++r) {
    int len = std::snprintf(row, sizeof row, "play");
    for (int j = 0; j < 22; ++j) len += std::snprintf(row + len, sizeof row - len, "%%%.4f", 0.1 * std::sin(r * 0.01 + j));
    len += std::snprintf(row + len, sizeof row - len, "%%0.10\n");
    s.append(row, static_cast<std::size_t>(len));
  }
  return s;
}

// ---- kme-server memory -------------------------------------------------------------------------

struct ServerMemory {
  double start = 0, idle = 0, uploads = 0, closed = 0, hwm = 0;
  int idle_sessions = 0, upload_sessions = 0, poses_each = 0;
};

std::string pose_line(int k) {
  std::string line = "motion_add";
  char v[32];
  for (int j = 0; j < 22; ++j) {
    std::snprintf(v, sizeof v, "%%%.4f", 0.1 * std::sin(k * 0.01 + j));
    line += v;
  }
  return line + "%0.10\n";
}

ServerMemory server_memory(int idle_sessions, int upload_sessions, int poses_each) {
  ServerMemory m;
  m.idle_sessions = idle_sessions;
  m.upload_sessions = upload_sessions;
  m.poses_each = poses_each;
  const int total = idle_sessions + upload_sessions + 8;
  ServerProcess server(kServer, {"--robot", "nao-rc", "--backend", "ideal", "--max-sessions", std::to_string(total),
                                 "--max-sessions-per-address", std::to_string(total)});
  ::usleep(500000);
  m.start = rss_mib(server.pid());
  {
    std::vector<std::unique_ptr<RawClient>> idle;
    for (int i = 0; i < idle_sessions; ++i) {
      idle.push_back(std::make_unique<RawClient>(server.port()));
      idle.back()->write_all("hello%1%idle\n");
    }
    for (auto& c : idle) c->read_line();  // every hello answered
    ::usleep(300000);
    m.idle = rss_mib(server.pid());
    std::vector<std::unique_ptr<RawClient>> uploaders;
    std::string upload;
    for (int k = 0; k < poses_each; ++k) upload += pose_line(k);
    for (int i = 0; i < upload_sessions; ++i) {
      uploaders.push_back(std::make_unique<RawClient>(server.port()));
      uploaders.back()->write_all("hello%1%upload\n");
      uploaders.back()->read_line();
      uploaders.back()->write_all(upload);
      uploaders.back()->skip_lines(static_cast<std::size_t>(poses_each - 1));
      const std::string last = uploaders.back()->read_line();
      if (last != "ok%motion_add%" + std::to_string(poses_each - 1)) die("upload refused: " + last);
    }
    ::usleep(300000);
    m.uploads = rss_mib(server.pid());
  }
  // all closed: the server sees the hang-ups within its next tick
  ::usleep(1000000);
  m.closed = rss_mib(server.pid());
  m.hwm = proc_kib(server.pid(), "VmHWM") / 1024.0;
  return m;
}

// ---- a newcomer among thousands of open connections --------------------------------------------

struct Newcomer {
  double median_ms = 0, max_ms = 0;
  std::string first;  // the first answer seen with the crowd
};

Newcomer newcomer(int port, int trials) {
  std::vector<double> ms;
  Newcomer n;
  for (int i = 0; i < trials; ++i) {
    const auto t0 = Clock::now();
    RawClient c(port);
    c.write_all("hello%1%newcomer\n");
    std::string line = c.read_line();
    ms.push_back(ms_between(t0, Clock::now()));
    if (n.first.empty()) n.first = line.substr(0, 40);
    ::usleep(20000);
  }
  n.median_ms = median(ms);
  n.max_ms = *std::max_element(ms.begin(), ms.end());
  return n;
}

struct Crowd {
  Newcomer alone, crowded;
  int crowd = 0;
  double served_s = -1;  // from the crowd's last hello to a newcomer's hello answered with hello
};

Crowd crowd_test(int crowd) {
  rlimit files{};
  getrlimit(RLIMIT_NOFILE, &files);
  const rlim_t want = static_cast<rlim_t>(crowd) + 256;
  if (files.rlim_cur < want) {
    files.rlim_cur = std::min(want, files.rlim_max);
    setrlimit(RLIMIT_NOFILE, &files);
  }
  if (files.rlim_cur < want) die("needs " + std::to_string(want) + " file descriptors (ulimit -n)");
  Crowd c;
  c.crowd = crowd;
  ServerProcess server(kServer, {"--robot", "nao-rc", "--backend", "ideal"});
  c.alone = newcomer(server.port(), 20);
  std::vector<std::unique_ptr<RawClient>> held;
  for (int i = 0; i < crowd; ++i) {
    held.push_back(std::make_unique<RawClient>(server.port()));
    held.back()->write_all("hello%1%crowd\n");
  }
  const auto crowd_done = Clock::now();
  c.crowded = newcomer(server.port(), 20);
  // a newcomer retrying every 0.1 s until it is served (once the crowd has been quiet --evict-idle s)
  while (ms_between(crowd_done, Clock::now()) < 30000) {
    RawClient n(server.port());
    n.write_all("hello%1%served\n");
    if (n.read_line().rfind("hello%", 0) == 0) {
      c.served_s = ms_between(crowd_done, Clock::now()) / 1000.0;
      break;
    }
    ::usleep(100000);
  }
  return c;
}

std::string served_text(double s) { return s < 0 ? "not within 30 s" : fixed(s, 2) + " s"; }

// ---- files -------------------------------------------------------------------------------------

struct FileRow {
  std::string what, command;
  double mib = 0;
  Run tool, baseline;
  std::optional<Run> before;  // an older kme on the same file (--before KME), once
};

// with --before: an older kme binary (e.g. built at the commit before the fixes) and its label
std::string g_before, g_before_label;
constexpr int kBeforeLimitS = 120;  // an older quadratic check may take this long; then killed

std::string fmt_run(const Run& r) { return fixed(r.seconds, 3) + " s, " + fixed(r.peak_mib, 1) + " MiB"; }

std::string fmt_before(const Run& r) {
  if (r.status == 124) return "> " + std::to_string(kBeforeLimitS) + " s (killed), " + fixed(r.peak_mib, 1) + " MiB";
  return fmt_run(r) + (r.status == 0 ? "" : " (exit " + std::to_string(r.status) + ")");
}

std::string file_table(const std::vector<FileRow>& rows) {
  std::ostringstream o;
  const bool before = !g_before.empty();
  o << "| file | size MiB | command | time, peak RSS | peak − baseline peak, ÷ size | baseline: read the bytes | "
       "time ratio |" << (before ? " before: kme at " + g_before_label + " |" : "") << "\n|---|---:|---|---:|---:|---:|---:|"
    << (before ? "---:|" : "") << "\n";
  for (const auto& r : rows) {
    const double extra = r.tool.peak_mib - r.baseline.peak_mib;
    o << "| " << r.what << " | " << fixed(r.mib, 1) << " | `" << r.command << "`"
      << (r.tool.status == 0 ? "" : " (exit " + std::to_string(r.tool.status) + ")") << " | " << fmt_run(r.tool)
      << " | " << fixed(extra, 1) << " MiB" << (r.mib >= 0.5 ? ", " + fixed(extra / r.mib, 1) + "×" : "") << " | "
      << fmt_run(r.baseline) << " | "
      << fixed(r.tool.seconds / r.baseline.seconds, 0) << "× |" << (r.before ? " " + fmt_before(*r.before) + " |" : "")
      << "\n";
  }
  return o.str();
}

// kme-server's start with a robot file: from spawn to "listening", and its peak memory then
Run server_start(const std::string& robot) {
  const auto t0 = Clock::now();
  ServerProcess server(kServer, {"--robot", robot, "--backend", "ideal"}, false);
  Run r;
  r.seconds = ms_between(t0, Clock::now()) / 1000.0;
  r.peak_mib = proc_kib(server.pid(), "VmHWM") / 1024.0;
  r.status = server.ok() ? 0 : 1;
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  g_self = fs::canonical("/proc/self/exe").string();
  std::string write_path;
  bool quick = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--read" && i + 1 < argc) return read_file(argv[i + 1]);
    if (a == "--measure" && i + 1 < argc) {
      const Run r = run_here(std::vector<std::string>(argv + i + 1, argv + argc));
      std::printf("%.6f %.0f %d\n", r.seconds, r.peak_mib, r.status);
      return 0;
    }
    if (a == "--write" && i + 1 < argc) write_path = argv[++i];
    else if (a == "--quick") quick = true;
    else if (a == "--before" && i + 2 < argc) {
      g_before = argv[++i];
      g_before_label = argv[++i];
    }
    else {
      std::cerr << "usage: bench_resources [--write docs/benchmarks.md] [--quick] [--before OLD_KME LABEL]\n";
      return 2;
    }
  }
  const std::string load_before = load_average();
  const auto t_start = Clock::now();
  char tmpl[] = "/tmp/bench_resources_XXXXXX";
  if (!mkdtemp(tmpl)) die("cannot create a folder in /tmp");
  g_dir = tmpl;
  const int reps = quick ? 1 : 3;

  std::cerr << "server memory...\n";
  const ServerMemory mem = server_memory(quick ? 50 : 200, 10, 10000);
  std::cerr << "crowd...\n";
  const Crowd crowd = crowd_test(quick ? 500 : 3000);

  std::cerr << "files...\n";
  std::vector<FileRow> rows;
  auto add = [&](const std::string& what, const std::string& path, std::vector<std::string> args, const std::string& shown) {
    FileRow r;
    r.what = what;
    r.command = shown;
    r.mib = static_cast<double>(fs::file_size(path)) / (1024.0 * 1024.0);
    r.tool = median_run(args, reps);
    if (!g_before.empty()) {
      std::vector<std::string> old{"/usr/bin/timeout", std::to_string(kBeforeLimitS), g_before};
      old.insert(old.end(), args.begin() + 1, args.end());
      r.before = run(old);
    }
    r.baseline = median_run({g_self, "--read", path}, reps);
    rows.push_back(r);
    std::cerr << "  " << what << ": " << fmt_run(r.tool) << "\n";
  };
  const std::string small_robot = write_file("small.robot.xml", robot_text(22));
  const std::string robot_10k = write_file("10k.robot.xml", robot_text(10000));
  const std::string robot_100k = write_file("100k.robot.xml", robot_text(quick ? 20000 : 100000));
  const std::string unknown = write_file("unknown.robot.xml", unknown_elements_text(quick ? (2u << 20) : (16u << 20) - 4096));
  add("robot, 22 joints", small_robot, {kCli, "robot", small_robot}, "kme robot FILE");
  add("robot, 10,000 joints", robot_10k, {kCli, "robot", robot_10k}, "kme robot FILE");
  add(quick ? "robot, 20,000 joints" : "robot, 100,000 joints", robot_100k, {kCli, "robot", robot_100k}, "kme robot FILE");
  add("robot, 1 joint + unknown elements", unknown, {kCli, "robot", unknown}, "kme robot FILE");
  const std::string csv = write_file("big.csv", csv_text(quick ? (5u << 20) : (50u << 20)));
  const std::string kme = write_file("big.kme", kme_text(quick ? (5u << 20) : (50u << 20)));
  const std::string kmotion = g_dir + "/big.kmotion";
  if (run({kCli, "convert", csv, kmotion, "--robot", "nao-rc"}).status != 0) die("kme convert to .kmotion failed");
  add("motion, CSV", csv, {kCli, "info", csv, "--robot", "nao-rc"}, "kme info FILE --robot nao-rc");
  add("motion, .kme", kme, {kCli, "info", kme, "--robot", "nao-rc"}, "kme info FILE --robot nao-rc");
  add("motion, .kmotion (from the CSV)", kmotion, {kCli, "info", kmotion}, "kme info FILE");
  add("motion, CSV", csv, {kCli, "check", csv, "--robot", "nao-rc"}, "kme check FILE --robot nao-rc");

  std::cerr << "server start...\n";
  std::vector<std::pair<std::string, Run>> starts;
  starts.emplace_back("nao-rc (bundled, 22 joints)", server_start("nao-rc"));
  starts.emplace_back("10,000 joints", server_start(robot_10k));
  starts.emplace_back(quick ? "20,000 joints" : "100,000 joints", server_start(robot_100k));
  fs::remove_all(g_dir);

  std::ostringstream o;
  o << "## Resources under large and hostile input (`bench/bench_resources.cpp`)\n\n"
    << "What sessions, connections and the largest accepted files cost, each against a baseline taken in the same "
       "run. Issue 12's adversarial pass measured, before the fixes: 200 sessions with 10,000 uploaded poses each "
       "took kme-server from 6 MB to 465 MB and it stayed there after they closed; 100k joints in 10.8 MB took 46 s "
       "for `kme robot`; a 50 MB CSV took 1.15 GB; 16 MB of unknown XML elements 976 MB; with 3,000 connections "
       "open a newcomer got no answer within 5 s.\n\n"
    << "- date: " << today_utc(true) << "\n- machine: " << cpu_model() << "; load average " << load_before
    << " at the start, " << load_average() << " at the end (shared machine)\n- build: " << compiler() << ", "
    << build_config() << "\n- command: `build/bin/bench_resources --write docs/benchmarks.md` (or `cmake --build build "
       "--target bench-resources`)"
    << (quick ? " with --quick (smaller figures)" : "")
    << (g_before.empty() ? "" : " --before OLD_KME " + g_before_label + " (the file table's last column: a kme built at " +
                                    g_before_label + ", once, on the same files)")
    << "; " << fixed(ms_between(t_start, Clock::now()) / 1000, 1)
    << " s\n\n";
  o << "### kme-server memory (`--robot nao-rc --backend ideal`, RSS from /proc)\n\n"
    << "| state | RSS MiB | per session |\n|---|---:|---:|\n"
    << "| started, no session (baseline) | " << fixed(mem.start, 1) << " | |\n"
    << "| " << mem.idle_sessions << " idle sessions (each said hello) | " << fixed(mem.idle, 1) << " | "
    << fixed((mem.idle - mem.start) * 1024 / mem.idle_sessions, 1) << " KiB |\n"
    << "| and " << mem.upload_sessions << " sessions with a full upload (" << mem.poses_each
    << " poses each, the per-session cap; " << mem.upload_sessions * mem.poses_each
    << " = the default cap across sessions) | " << fixed(mem.uploads, 1) << " | "
    << fixed((mem.uploads - mem.idle) / mem.upload_sessions, 2) << " MiB |\n"
    << "| all closed (1 s later) | " << fixed(mem.closed, 1) << " | " << fixed(mem.closed - mem.start, 1)
    << " MiB above the baseline (peak: " << fixed(mem.hwm, 1) << " MiB) |\n\n"
    << "The caps (docs/protocol.md, *Limits*) bound the worst case: 64 sessions, 100,000 uploaded poses in all. "
       "The idle sessions here were let in with `--max-sessions` and `--max-sessions-per-address` raised to "
    << mem.idle_sessions + mem.upload_sessions + 8 << ".\n\n";
  o << "### A newcomer's hello among " << crowd.crowd << " open connections (default caps)\n\n"
    << "| connections held open (each sent `hello`) | newcomer's answer, median / max ms of 20 | first answer |\n"
    << "|---|---:|---|\n"
    << "| 0 (baseline) | " << fixed(crowd.alone.median_ms, 2) << " / " << fixed(crowd.alone.max_ms, 2) << " | `"
    << crowd.alone.first << "…` |\n"
    << "| " << crowd.crowd << " | " << fixed(crowd.crowded.median_ms, 2) << " / " << fixed(crowd.crowded.max_ms, 2)
    << " | `" << crowd.crowded.first << "…` |\n\n"
    << "A newcomer retrying every 0.1 s was served (its hello answered with hello) "
    << (served_text(crowd.served_s)) << " after the crowd's last hello. Beyond the 64-session cap a newcomer is "
       "answered at once with `error 429`; once the crowd has been silent for `--evict-idle` s (3) the quietest of "
       "them is closed to make room (docs/protocol.md, *Limits*).\n\n";
  o << "### The largest files the tools accept (robot files ≤ 16 MiB, motion files ≤ 64 MiB)\n\n"
    << "Median of " << reps << " runs (peak: the largest). Baseline: this program reading the same file into "
       "memory and counting its lines (`bench_resources --read FILE`), the least a loader needs; a 22-joint robot "
       "shows the tool's own fixed cost.\n\n"
    << file_table(rows) << "\n"
    << "kme-server's start with a robot file (spawn to `listening on`, peak RSS then):\n\n"
    << "| robot | start s | peak RSS MiB |\n|---|---:|---:|\n";
  for (const auto& [what, r] : starts)
    o << "| " << what << (r.status == 0 ? "" : " (refused)") << " | " << fixed(r.seconds, 3) << " | "
      << fixed(r.peak_mib, 1) << " |\n";
  std::cout << o.str() << std::flush;
  return publish_section("bench_resources", write_path, "resources", o.str()) ? 0 : 1;
}
