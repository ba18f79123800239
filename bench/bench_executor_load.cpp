// bench_executor_load.cpp - what loading a large .kmx costs the embedded executor: time and peak
// memory of Executor::load_file, against a baseline measured in the same run (reading the same
// file's bytes into a std::string, which load_file does first).
//
//   bench_executor_load [--mib N] [--write PATH]
//
// writes a 25-joint linear .kmx of about N MiB (default 60; the executor refuses files over 64)
// into a private temporary directory, then runs each of the two in a child process of its own
// (fork), so that each peak RSS (getrusage's ru_maxrss of the child) is that work's alone.
#include <kme/executor.hpp>

#include "report.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <locale>
#include <sstream>
#include <string>
#include <thread>

#include <unistd.h>

namespace {

using kme::bench::fixed;

constexpr std::size_t kJoints = 25;
const char* const kSection = "executor-load";

// a .kmx of about `bytes`: 25 joints with limits, linear poses of varied values
std::size_t write_kmx(const std::string& path, std::size_t bytes) {
  std::ofstream out(path, std::ios::binary);
  out.imbue(std::locale::classic());
  out << "kmx%1\nrobot%bench\napproach%0.5\n";
  for (std::size_t j = 0; j < kJoints; ++j) out << "joint%j" << j << "%-2%2%5%-1%1\n";
  std::size_t poses = 0;
  std::ostringstream line;
  line.imbue(std::locale::classic());
  while (static_cast<std::size_t>(out.tellp()) < bytes) {
    line.str("");
    line << "pose%linear%0.02";
    for (std::size_t j = 0; j < kJoints; ++j)
      line << '%' << fixed(std::sin(0.37 * static_cast<double>(j) + 0.011 * static_cast<double>(poses)), 6);
    line << '\n';
    out << line.str();
    ++poses;
  }
  return poses;
}

}  // namespace

int main(int argc, char** argv) {
  // options
  double mib = 60;
  std::string write_path, command = argv[0];
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    command += " " + arg;
    if (i + 1 < argc && (arg == "--mib" || arg == "--write")) {
      const std::string value = argv[++i];
      command += " " + value;
      if (arg == "--mib") mib = std::atof(value.c_str());
      if (arg == "--write") write_path = value;
    } else {
      std::fprintf(stderr, "usage: %s [--mib N] [--write PATH]\n", argv[0]);
      return 2;
    }
  }
  if (!(mib > 0 && mib < 64)) {
    std::fprintf(stderr, "%s: --mib must be above 0 and below 64 (the executor refuses larger files)\n", argv[0]);
    return 2;
  }

  // the file
  char dir_template[] = "/tmp/bench_executor_load_XXXXXX";
  if (!mkdtemp(dir_template)) {
    std::fprintf(stderr, "%s: cannot create a directory in /tmp\n", argv[0]);
    return 1;
  }
  const std::string dir = dir_template, path = dir + "/big.kmx";
  const std::size_t poses = write_kmx(path, static_cast<std::size_t>(mib * 1024 * 1024));
  const double size_mib = static_cast<double>(std::filesystem::file_size(path)) / (1024.0 * 1024.0);

  // baseline: the bytes into a string; then the executor's load (which includes that)
  const kme::bench::ChildRun bytes = kme::bench::run_in_child([&] {
    std::ifstream in(path, std::ios::binary);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    return !text.empty();
  });
  std::string load_error;
  const kme::bench::ChildRun load = kme::bench::run_in_child([&] {
    kme::exec::Executor ex(kJoints);
    std::string error;
    const bool ok = ex.load_file("big", path, &error);
    if (!ok) std::fprintf(stderr, "load_file: %s\n", error.c_str());
    return ok;
  });
  std::error_code ec;
  std::filesystem::remove_all(dir, ec);
  if (!bytes.ok || !load.ok) {
    std::fprintf(stderr, "%s: a run failed (bytes %d, load %d)\n", argv[0], bytes.ok, load.ok);
    return 1;
  }

  std::ostringstream table;
  table << "| work | time s | peak RSS MiB | peak ÷ file size |\n|---|---:|---:|---:|\n"
        << "| `Executor::load_file` | " << fixed(load.seconds, 2) << " | " << fixed(load.peak_mib, 1) << " | "
        << fixed(load.peak_mib / size_mib, 1) << "× |\n"
        << "| baseline: the bytes into a `std::string` | " << fixed(bytes.seconds, 2) << " | "
        << fixed(bytes.peak_mib, 1) << " | " << fixed(bytes.peak_mib / size_mib, 1) << "× |\n";
  std::printf("%.1f MiB .kmx, %zu poses x %zu joints\n%s", size_mib, poses, kJoints, table.str().c_str());
  if (write_path.empty()) return 0;

  std::ostringstream out;
  out << "## Loading a large motion into the executor (`bench/bench_executor_load.cpp`)\n\n"
      << "A generated " << fixed(size_mib, 1) << " MiB `.kmx` (" << poses << " linear poses of " << kJoints
      << " joints; the executor refuses files over 64 MiB) loaded with `Executor::load_file`, against a baseline "
         "in the same run: reading the same bytes into a `std::string`, the first thing `load_file` does. Each runs "
         "in a child process of its own; peak RSS is the child's `ru_maxrss`. (Before the load was reserved once, "
         "a 60 MiB file peaked at 1.35 GB: issue 26.)\n\n"
      << "- date: " << kme::bench::today_utc() << "\n"
      << "- machine: " << std::thread::hardware_concurrency() << " cores (nproc), " << kme::bench::cpu_model() << "\n"
      << "- build: " << kme::bench::compiler() << ", " << kme::bench::build_config() << "\n"
      << "- command: `" << command << "`\n\n"
      << table.str();
  return kme::bench::publish_section(argv[0], write_path, kSection, out.str()) ? 0 : 1;
}
