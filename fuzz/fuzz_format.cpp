// Fuzz target for one reader of another tool's format, chosen by name at build time
// (KME_FUZZ_FORMAT: fuzz_webots, fuzz_mof ... are this file built once per format). What it reads
// is a well-formed motion for the robot it names; it writes as .kmotion and reads back to the same
// poses; a format KME writes too writes it back without error, and KME reads what it wrote; a
// container KME writes one motion into takes it back.
#include <string>

#include "fuzz_common.hpp"
#include "kme/formats/motion_file.hpp"

#ifndef KME_FUZZ_FORMAT
#error "KME_FUZZ_FORMAT names the format to fuzz"
#endif

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace kme;
  static const auto format = format_from_name(KME_FUZZ_FORMAT);
  fuzz::expect(format.has_value(), "the fuzzed format is registered");
  const auto text = fuzz::text_of(data, size);
  for (const RobotDescription* robot : {static_cast<const RobotDescription*>(nullptr), &fuzz::nao()}) {
    auto read = read_motion_text(text, *format, "fuzz", robot);
    fuzz::expect(read.motion.has_value() || read.diagnostics.has_errors(), "no motion only with an error");
    if (!read.motion) continue;
    fuzz::check_motion(*read.motion);
    if (read.diagnostics.has_errors() || read.motion->poses.empty() || !fuzz::playable_times(*read.motion)) continue;
    const RobotDescription* for_robot = read.robot ? &*read.robot : robot;
    auto written = write_motion_text(*read.motion, nullptr, MotionFormat::native);
    fuzz::expect(!written.diagnostics.has_errors(), "what a reader gives writes as .kmotion");
    auto again = read_motion_text(written.text, MotionFormat::native, "again.kmotion", for_robot);
    fuzz::expect(again.motion && !again.diagnostics.has_errors(), "what KME writes it reads");
    fuzz::expect(again.motion->poses == read.motion->poses, "the same poses read back");
    // written back into the file it came from (a container KME writes one motion into): the
    // motion read unchanged, B-Human's in place gives the same bytes
    if (format_info(*format).replaces_one && for_robot && !read.motions_in_file.empty()) {
      auto into = write_motion_into_text(text, "fuzz", read.motions_in_file.front(), *read.motion, for_robot, *format);
      if (!into.diagnostics.has_errors()) {
        auto back = read_motion_text(into.text, *format, "again", for_robot);
        fuzz::expect(back.motion.has_value(), "KME reads the file it wrote a motion into");
        if (format_info(*format).name == "bhuman-keyframes")
          fuzz::expect(into.text == text, "an unchanged B-Human motion writes back the same bytes");
      }
    }
    // back into the format itself, when KME writes it
    if (!format_info(*format).writes || !for_robot) continue;
    auto own = write_motion_text(*read.motion, for_robot, *format);
    if (own.diagnostics.has_errors()) continue;  // e.g. more than the format holds: refused, said
    auto back = read_motion_text(own.text, *format, "again", for_robot);
    fuzz::expect(back.motion.has_value() && !back.diagnostics.has_errors(), "KME reads what it writes");
    fuzz::check_motion(*back.motion);
  }
  return 0;
}
