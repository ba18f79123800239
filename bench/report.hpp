// report.hpp - what the benchmarks share for reporting their figures (kme_bench_report).
//
// statistics and number formatting, a description of the machine and the build, and
// write_section, which puts a benchmark's markdown section into docs/benchmarks.md between its
// `<!-- bench:NAME:begin -->` and `<!-- bench:NAME:end -->` markers.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace kme::bench {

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

// replaces the text from section NAME's begin marker to its end marker (both included) in the file
// at path with `text` (which should carry the markers itself), or appends `text` when the file has
// no such section, or creates the file with a heading and `text`; writes a temporary file next to
// path and renames it over path. false when the file cannot be written.
bool write_section(const std::string& path, const std::string& name, const std::string& text);

}  // namespace kme::bench
