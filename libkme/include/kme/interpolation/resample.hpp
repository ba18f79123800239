// A motion of any kinds as linear poses, for formats and executors that know only linear motion
// (the original .kme): every non-linear segment of the resolved trajectory is cut into equal steps
// of at least `period` seconds, as near it as the segment allows (a segment shorter than it stays one
// step); keyframes are kept exactly, linear segments stay one pose. At least, because the original
// KME played a time under 0.2 s as 1 s (kme_text::original_time), and so do KME's own readers.
#pragma once

#include <string>

#include "kme/diagnostics.hpp"
#include "kme/interpolation/joint_limits.hpp"
#include "kme/motion.hpp"
#include "kme/robot.hpp"

namespace kme {

inline constexpr double default_resample_period = 0.2;  // s: the shortest time the original KME played as written

struct Resampled {
  Motion motion;         // complete, linear poses; the first pose keeps the first pose's time
  double deviation = 0;  // the largest |linear - resolved| of a joint, rad
  int joint = -1;        // where it is (-1: no deviation)
  double time = 0;       // s after the first pose
};

// as played from the first pose (the resolver without a start pose: unset joints of the first pose
// at the robot's rest pose, velocity limits stretching segments)
Resampled resample_linear(const Motion& motion, const JointLimits& limits, double period = default_resample_period);

// "resampled every 200 ms for linear playback: 9 poses became 61; largest deviation 0.0021 rad
// (LShoulderPitch, 1.23 s after the first pose)"
std::string resample_note(const Resampled& r, const Motion& original, const RobotDescription& robot, double period);

// the motion as linear poses for a format that holds only them (the original .kme): a motion of
// other kinds resampled every `period` s, with resample_note as a warning in `notes`; a linear one
// as it is. The .kme writer calls it at the default period; kme convert --resample-ms and the
// editor's export with the step chosen.
Motion linear_poses(const Motion& motion, const RobotDescription& robot, double period, Diagnostics& notes);

}  // namespace kme
