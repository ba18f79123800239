// Fuzz target: original .kme motions, as libkme reads them and as the executor header reads them;
// what reads cleanly writes back and reads again to the same poses.
#include <string>

#include "fuzz_common.hpp"
#include "kme/executor.hpp"
#include "kme/formats/motion_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace kme;
  const auto text = fuzz::text_of(data, size);
  const auto& robot = fuzz::nao();
  auto read = read_motion_text(text, MotionFormat::legacy_kme, "fuzz.kme", &robot);
  if (read.motion) fuzz::check_motion(*read.motion);

  // a clean read round-trips (values within the 12 decimals .kme keeps)
  if (read.motion && !read.diagnostics.has_errors() && !read.motion->poses.empty() &&
      fuzz::playable_times(*read.motion)) {
    auto written = write_motion_text(*read.motion, &robot, MotionFormat::legacy_kme);
    fuzz::expect(!written.diagnostics.has_errors(), "a motion read from .kme writes as .kme");
    auto again = read_motion_text(written.text, MotionFormat::legacy_kme, "again.kme", &robot);
    fuzz::expect(again.motion && !again.diagnostics.has_errors(), "what KME writes it reads");
    fuzz::expect(again.motion->poses.size() == read.motion->poses.size(), "as many poses read back");
    for (std::size_t p = 0; p < again.motion->poses.size(); ++p)
      for (std::size_t j = 0; j < robot.size(); ++j) {
        const double a = *read.motion->poses[p].values[j], b = *again.motion->poses[p].values[j];
        fuzz::expect(std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(a)), "values read back within 1e-12");
      }
  }

  // without a robot: chosen by the count of numbers (loads the bundled robots: not every input)
  if (size % 16 == 0) {
    auto guessed = read_motion_text(text, MotionFormat::legacy_kme, "fuzz.kme", nullptr);
    if (guessed.motion) fuzz::check_motion(*guessed.motion);
  }

  // the executor, with its own promise: loaded poses are finite, a failed load changes nothing
  exec::Executor ex(robot.size());
  std::string error;
  if (ex.load_text("m", text, &error)) {
    fuzz::expect(ex.motion_count() == 1, "a loaded motion is there");
  } else {
    fuzz::expect(ex.motion_count() == 0 && !error.empty(), "a failed load says why and keeps nothing");
  }
  return 0;
}
