// Fuzz target: CSV motions (time,<joints>); what reads cleanly writes back and reads the same values.
#include "fuzz_common.hpp"
#include "kme/formats/motion_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace kme;
  const auto text = fuzz::text_of(data, size);
  // mostly for nao-rc; sometimes without a robot (then the bundled ones are loaded to choose one)
  const RobotDescription* robot = size % 16 ? &fuzz::nao() : nullptr;
  auto read = read_motion_text(text, MotionFormat("csv"), "fuzz.csv", robot);
  if (!read.motion) return 0;
  fuzz::check_motion(*read.motion);
  if (read.diagnostics.has_errors() || !fuzz::playable_times(*read.motion)) return 0;
  auto written = write_motion_text(*read.motion, robot, MotionFormat("csv"));
  fuzz::expect(!written.diagnostics.has_errors(), "a motion read from CSV writes as CSV");
  if (!read.robot && !robot) return 0;  // joints kept by name only: no robot to read them back for
  auto again = read_motion_text(written.text, MotionFormat("csv"), "again.csv", robot ? robot : &*read.robot);
  fuzz::expect(again.motion && again.motion->poses.size() == read.motion->poses.size(), "as many rows read back");
  for (std::size_t p = 0; p < again.motion->poses.size(); ++p)
    fuzz::expect(again.motion->poses[p].values == read.motion->poses[p].values, "the same values read back");
  return 0;
}
