// What writing a motion into a format changed of how it plays, measured: the written bytes are
// read back by the same format's reader and both motions are played on the robot (the one
// resolver, kme/interpolation/trajectory.hpp) side by side; per joint and per pose, the largest
// difference between what the robot would be commanded. This is the figure behind "resampled",
// "rounded to ticks" or "times rounded to 8 ms" in a loss report (WriteResult::losses says what
// kind of thing was lost, this says how much).
//
//   auto written = kme::write_motion_text(motion, &robot, format);
//   auto measured = kme::measure_written_loss(motion, written.text, format, robot);
//   for (const auto& j : measured.joints) std::cout << kme::deviation_line(j, motion) << "\n";
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "kme/formats/motion_file.hpp"
#include "kme/motion.hpp"
#include "kme/robot.hpp"

namespace kme {

// a difference under this is the same motion (rad): printing and parsing a double loses less
inline constexpr double deviation_tolerance = 1e-9;

struct Deviation {
  std::string joint;  // the robot's joint
  double largest = 0; // rad, |written - original|
  std::size_t pose = 0;  // the original motion's pose (0-based) whose transition it is in
  double time = 0;       // s after the first pose
};

struct MeasuredLoss {
  bool measured = false;       // false: not_measured says why
  std::string not_measured;
  std::vector<Deviation> joints;  // each joint that moved by more than deviation_tolerance, largest first
  std::vector<Deviation> poses;   // per pose of the original the largest of any joint, where over it, in pose order
  double largest() const { return joints.empty() ? 0.0 : joints.front().largest; }
};

// both motions played from their first pose on `robot` (unset joints at its rest pose, velocity
// limits stretching segments alike), compared every `step` seconds (longer for a motion over 10000
// s: at most 2 million steps) and at every keyframe of either, until both are over. The motions'
// joints are matched to the robot's by name.
MeasuredLoss measure_loss(const Motion& original, const Motion& written, const RobotDescription& robot,
                          double step = 0.005);

// the bytes `format` wrote for `original`, read back (motion `name` of a file of several; "" the
// only one) and measured; a file that does not read back is not measured, and says why
MeasuredLoss measure_written_loss(const Motion& original, std::string_view bytes, MotionFormat format,
                                  const RobotDescription& robot, const std::string& name = {});

// "LShoulderPitch: up to 0.0021 rad (0.12 deg), pose 3 \"lift\", 1.23 s after the first pose"
std::string deviation_line(const Deviation& d, const Motion& original);
// the loss report's line for it (WriteResult::losses, after "does not hold "): "the motion exactly
// as it plays: up to 0.0021 rad (0.12 deg) off, LShoulderPitch at pose 3, 1.23 s after the first
// pose; 4 joints off in 2 poses"; "" when nothing is off, why when not measured
std::string loss_summary(const MeasuredLoss& measured, const Motion& original);

}  // namespace kme
