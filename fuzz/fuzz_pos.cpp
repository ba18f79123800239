// Fuzz target: rUNSWift .pos motions as libkme reads them (for the Nao V6, and for nao-rc, which
// drops columns); what it reads is a well-formed motion, and it writes as .kmotion and reads back
// to the same poses.
#include <string>

#include "fuzz_common.hpp"
#include "kme/formats/motion_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace kme;
  const auto text = fuzz::text_of(data, size);
  for (const RobotDescription* robot : {static_cast<const RobotDescription*>(nullptr), &fuzz::nao()}) {
    auto read = read_motion_text(text, MotionFormat("pos"), "fuzz.pos", robot);
    fuzz::expect(read.motion.has_value() || read.diagnostics.has_errors(), "no motion only with an error");
    if (!read.motion) continue;
    fuzz::check_motion(*read.motion);
    if (read.diagnostics.has_errors() || read.motion->poses.empty() || !fuzz::playable_times(*read.motion)) continue;
    auto written = write_motion_text(*read.motion, nullptr, MotionFormat::native);
    fuzz::expect(!written.diagnostics.has_errors(), "a .pos motion writes as .kmotion");
    auto again = read_motion_text(written.text, MotionFormat::native, "again.kmotion", &*read.robot);
    fuzz::expect(again.motion && !again.diagnostics.has_errors(), "what KME writes it reads");
    fuzz::expect(again.motion->poses == read.motion->poses, "the same poses read back");
  }
  return 0;
}
