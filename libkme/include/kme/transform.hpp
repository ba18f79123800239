// Whole-motion transformations. They are exact on the data and never clamp: limits are enforced
// where values go to a robot, and reported by checks (and by the writers). clamp_to_limits is
// the exception a user asks for by name.
#pragma once

#include <string>

#include "kme/diagnostics.hpp"
#include "kme/motion.hpp"
#include "kme/robot.hpp"

namespace kme {

// the motion mirrored in the robot's sagittal plane (left and right exchanged, rolls and yaws
// negated, as the robot's mirror map says); mirroring twice gives the motion back exactly.
// Two joints that share one motor (a mechanical default coupling) and are each other's mirror,
// like the Nao's L/RHipYawPitch, each mirror onto themselves: the motor is its own mirror image,
// so the leading joint keeps its value (and the follower its own, which the robot ignores).
// `error` is set and the motion returned unchanged when the motion's joints are not the robot's
Motion mirror(const Motion& motion, const RobotDescription& robot, std::string* error = nullptr);

// the robot's left side copied onto its right (from_left) or the right onto the left: every
// joint of a chain on that side gives its value (and Bezier handles) to its mirror partner, signed
// as mirror() signs them; the other side's values are replaced, central joints (and the two
// joints of a motor they share, which mirror onto themselves: Nao's HipYawPitch) are kept. An unset
// value is copied as unset. `error` is set and the motion returned unchanged when the motion's
// joints are not the robot's or the robot has no joint on that side with a mirror partner
Motion copy_side(const Motion& motion, const RobotDescription& robot, bool from_left, std::string* error = nullptr);

// every transition time multiplied by factor (> 0): 2 plays twice as slow
Motion scale_time(const Motion& motion, double factor);

// the one transformation that changes values, and only when asked (kme convert --clamp): every
// value outside its joint's limits set to the nearest limit, as the robot would play it; each
// change is a warning in `clamped` ("pose 3: HeadYaw = 765.0000 clamped to 2.0857", grouped by
// joint). A motion whose joints are not the robot's is returned unchanged.
Motion clamp_to_limits(const Motion& motion, const RobotDescription& robot, Diagnostics* clamped = nullptr);

}  // namespace kme
