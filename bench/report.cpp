// report.cpp - see report.hpp.
#include "report.hpp"

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <iterator>
#include <locale>
#include <sstream>

namespace kme::bench {

// ---- work in a child process ----------------------------------------------------------------

ChildRun run_in_child(const std::function<bool()>& work) {
  int fds[2];
  if (pipe(fds) != 0) return {};
  const pid_t pid = fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    return {};
  }
  if (pid == 0) {
    // the child: time the work, send the time and the outcome, exit without unwinding
    ::close(fds[0]);
    const auto t0 = std::chrono::steady_clock::now();
    const bool ok = work();
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const char c = ok ? '1' : '0';
    if (::write(fds[1], &s, sizeof s) != sizeof s || ::write(fds[1], &c, 1) != 1) _exit(3);
    _exit(0);
  }
  // the parent: read them, then the child's peak memory from wait4
  ::close(fds[1]);
  ChildRun r;
  char c = '0';
  if (::read(fds[0], &r.seconds, sizeof r.seconds) != sizeof r.seconds || ::read(fds[0], &c, 1) != 1) r.seconds = -1;
  ::close(fds[0]);
  int status = 0;
  rusage usage{};
  wait4(pid, &status, 0, &usage);
  r.peak_mib = static_cast<double>(usage.ru_maxrss) / 1024.0;  // KiB on Linux
  r.ok = c == '1' && WIFEXITED(status) && WEXITSTATUS(status) == 0;
  return r;
}

// ---- statistics and formatting ----------------------------------------------------------------

double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string fixed(double v, int digits) {
  if (!std::isfinite(v)) return "n/a";
  std::ostringstream out;
  out.imbue(std::locale::classic());
  out.setf(std::ios::fixed);
  out.precision(digits);
  out << v;
  return out.str();
}

std::string pad(const std::string& s, std::size_t width) {
  std::size_t chars = 0;
  for (unsigned char c : s)
    if ((c & 0xC0) != 0x80) ++chars;  // count every byte but UTF-8 continuation bytes
  return chars >= width ? s + " " : s + std::string(width - chars, ' ');
}

// ---- the machine and the build ----------------------------------------------------------------

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) {
      const std::size_t colon = line.find(':');
      if (colon == std::string::npos) continue;
      const std::size_t start = line.find_first_not_of(" \t", colon + 1);
      if (start != std::string::npos) return line.substr(start);
    }
  }
  return "unknown";
}

std::string load_average() {
  std::ifstream in("/proc/loadavg");
  std::string a, b, c;
  if (!(in >> a >> b >> c)) return "unknown";
  return a + " " + b + " " + c;
}

std::string today_utc(bool with_time) {
  const std::time_t now = std::time(nullptr);
  const std::tm* utc = std::gmtime(&now);
  if (!utc) return "unknown date";
  char buf[32];
  const std::size_t n = std::strftime(buf, sizeof buf, with_time ? "%Y-%m-%d %H:%M UTC" : "%Y-%m-%d", utc);
  return n > 0 ? std::string(buf, n) : "unknown date";
}

std::string compiler() {
#if defined(__clang__)
  return std::string("Clang ") + __clang_version__;
#elif defined(__GNUC__)
  return std::string("GCC ") + __VERSION__;
#else
  return "unknown compiler";
#endif
}

std::string build_config() {
#ifdef KME_BENCH_CONFIG
  std::string config = KME_BENCH_CONFIG;
#else
  std::string config;
#endif
  return config.empty() ? "no CMAKE_BUILD_TYPE" : config;
}

// ---- docs/benchmarks.md -----------------------------------------------------------------------

std::string begin_marker(const std::string& name) { return "<!-- bench:" + name + ":begin -->"; }
std::string end_marker(const std::string& name) { return "<!-- bench:" + name + ":end -->"; }

bool write_section(const std::string& path, const std::string& name, const std::string& body) {
  const std::string begin_mark = begin_marker(name), end_mark = end_marker(name);
  const std::string text = begin_mark + "\n" + body + end_mark;
  std::string doc;
  {
    std::ifstream in(path, std::ios::binary);
    if (in) doc.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  const std::size_t begin = doc.find(begin_mark);
  const std::size_t end = begin == std::string::npos ? begin : doc.find(end_mark, begin);
  if (doc.empty()) {
    doc = "# Benchmarks\n\nMeasured costs of KME's hot paths. Each section is rewritten by the "
          "program named in it; edit only outside the `bench:*` markers.\n\n" +
          text + "\n";
  } else if (begin != std::string::npos && end != std::string::npos) {
    doc.replace(begin, end + end_mark.size() - begin, text);
  } else {
    if (doc.back() != '\n') doc += '\n';
    doc += "\n" + text + "\n";
  }
  // a temporary file renamed over path: a reader never sees half a file
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << doc;
    if (!out.flush()) {
      std::remove(tmp.c_str());
      return false;
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    return false;
  }
  return true;
}

namespace {
// the first line a command prints, without its newline ("" if it prints nothing or fails)
std::string first_line_of(const std::string& command) {
  std::string out;
  if (FILE* p = ::popen(command.c_str(), "r")) {
    char line[256];
    if (std::fgets(line, sizeof line, p)) out = line;
    ::pclose(p);
  }
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out;
}

// the folder of a file path ("." for a bare name), for git -C
std::string folder_of(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  return slash == std::string::npos || slash == 0 ? std::string(".") : path.substr(0, slash);
}

std::string quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}
}  // namespace

std::string measured_commit(const std::string& path) {
  // the repository the written file is in (docs/ of a clone): its HEAD, and whether the tree differs
  const std::string git = "git -C " + quoted(folder_of(path)) + " ";
  const std::string head = first_line_of(git + "rev-parse --short=10 HEAD 2>/dev/null");
  if (head.empty()) return {};
  const bool dirty = !first_line_of(git + "status --porcelain --untracked-files=no 2>/dev/null").empty();
  return "`" + head + "`" + (dirty ? " with uncommitted changes" : "");
}

bool publish_section(const std::string& program, const std::string& path, const std::string& name,
                     const std::string& body) {
  if (path.empty()) return true;
  // the commit measured, after the section's date line (or at its end): a section not re-run keeps its own
  std::string section = body;
  // paths inside the clone as a reader's clone has them (the bench targets pass absolute ones)
  if (const std::string top = first_line_of("git -C " + quoted(folder_of(path)) + " rev-parse --show-toplevel 2>/dev/null");
      !top.empty())
    for (std::size_t at; (at = section.find(top + "/")) != std::string::npos;) section.erase(at, top.size() + 1);
  if (const std::string commit = measured_commit(path); !commit.empty()) {
    const std::string line = "- commit: " + commit + "\n";
    const std::size_t date = section.find("- date: ");
    const std::size_t after = date == std::string::npos ? std::string::npos : section.find('\n', date);
    if (after == std::string::npos) section += "\n" + line;
    else section.insert(after + 1, line);
  }
  if (!write_section(path, name, section)) {
    std::fprintf(stderr, "%s: cannot write %s\n", program.c_str(), path.c_str());
    return false;
  }
  std::printf("wrote %s\n", path.c_str());
  return true;
}

}  // namespace kme::bench
