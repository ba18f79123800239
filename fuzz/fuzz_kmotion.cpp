// Fuzz target: KME's native .kmotion (JSON); what reads cleanly round-trips exactly.
#include "fuzz_common.hpp"
#include "kme/formats/motion_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace kme;
  const auto text = fuzz::text_of(data, size);
  for (const RobotDescription* robot : {&fuzz::nao(), static_cast<const RobotDescription*>(nullptr)}) {
    auto read = read_motion_text(text, MotionFormat::native, "fuzz.kmotion", robot);
    if (!read.motion) continue;
    fuzz::check_motion(*read.motion);
    if (read.diagnostics.has_errors() || !fuzz::playable_times(*read.motion)) continue;
    auto written = write_motion_text(*read.motion, robot, MotionFormat::native);
    fuzz::expect(!written.diagnostics.has_errors(), "a motion read from .kmotion writes as .kmotion");
    auto again = read_motion_text(written.text, MotionFormat::native, "again.kmotion", robot);
    fuzz::expect(again.motion && !again.diagnostics.has_errors(), "what KME writes it reads");
    fuzz::expect(again.motion->joints == read.motion->joints, "the same joints read back");
    fuzz::expect(again.motion->poses.size() == read.motion->poses.size(), "as many poses read back");
    for (std::size_t p = 0; p < again.motion->poses.size(); ++p) {
      fuzz::expect(again.motion->poses[p].values == read.motion->poses[p].values, "the same values read back");
      fuzz::expect(again.motion->poses[p].time == read.motion->poses[p].time, "the same times read back");
    }
  }
  return 0;
}
