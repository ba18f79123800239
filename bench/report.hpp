// report.hpp - what the benchmarks share for reporting their figures (kme_bench_report).
//
// statistics and number formatting, a description of the machine and the build, and
// publish_section, which puts a benchmark's markdown section into docs/benchmarks.md between its
// `<!-- bench:NAME:begin -->` and `<!-- bench:NAME:end -->` markers or says why it cannot.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace kme::bench {

// work() run in a forked child process of its own: its time (measured in the child), its peak RSS
// (the child's ru_maxrss, so the figure is that work's alone) and whether it returned true
struct ChildRun {
  double seconds = 0;
  double peak_mib = 0;
  bool ok = false;
};
ChildRun run_in_child(const std::function<bool()>& work);

// the median of v; NaN when v is empty
double median(std::vector<double> v);

// v with `digits` digits after the point, in the classic locale; "n/a" when v is not finite
std::string fixed(double v, int digits);

// s padded with spaces to `width` characters (UTF-8 aware), or s and one space when longer
std::string pad(const std::string& s, std::size_t width);

// the machine and the build
std::string cpu_model();     // the first "model name" of /proc/cpuinfo, or "unknown"
std::string load_average();  // "1m 5m 15m" from /proc/loadavg, or "unknown"
// the current date in UTC, "YYYY-MM-DD", or with with_time "YYYY-MM-DD HH:MM UTC"
std::string today_utc(bool with_time = false);
std::string compiler();      // e.g. "GCC 12.2.0"
std::string build_config();  // the CMake configuration built, or "no CMAKE_BUILD_TYPE"

// the markers around section NAME: `<!-- bench:NAME:begin -->` and `<!-- bench:NAME:end -->`
std::string begin_marker(const std::string& name);
std::string end_marker(const std::string& name);

// replaces section NAME in the file at path (from its begin marker to its end marker, both
// included) with the begin marker on a line of its own, `body` (which ends in a newline) and the end
// marker, or appends that when the file has no such section, or creates the file with a heading
// and it; writes a temporary file next to path and renames it over path. false when the file
// cannot be written.
bool write_section(const std::string& path, const std::string& name, const std::string& body);

// the commit of the repository holding path ("`abcdef1234`", "… with uncommitted changes"), or ""
// when path is not in a git work tree
std::string measured_commit(const std::string& path);

// every benchmark's last step: with a path (its --write), write_section (the section gets a
// "- commit: …" line after its date line: the code it measured) and "wrote PATH" on stdout;
// false, with "PROGRAM: cannot write PATH" on stderr, when the file cannot be written (main then
// exits 1). true and nothing done when path is empty.
bool publish_section(const std::string& program, const std::string& path, const std::string& name,
                     const std::string& body);

}  // namespace kme::bench
