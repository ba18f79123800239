// The executor's motion format (.kmx): a motion prepared for one robot, written by `kme compile`
// and played by kme/executor.hpp exactly as kme-server plays the motion (docs/formats.md).
//
//   kmx%1
//   robot%nao-rc
//   approach%0.5                                   ease-in: fraction of the velocity limits
//   joint%HeadYaw%-2.0857%2.0857%8.26797%-1%1      name, min, max, vmax (rad/s), follows, sign
//   ...                                            one line per joint, wire order
//   pose%bezier%1.2%0.1%%-0.3%...                  kind, nominal time, keyframe (empty: holds)
//   handles%0.333%0.667%0%0%...                    after a bezier pose: xa, xb, dva, dvb per joint
//
// Keyframes are the resolver's (clamped, coupled, unset joints holding), numbers in their shortest
// exact form, so the executor's values are libkme's bit for bit. The executor's parser reads it.
#pragma once

#include <string>

#include "kme/motion.hpp"
#include "kme/robot.hpp"

namespace kme {

struct ExecutorFileOptions {
  double velocity_scale = 1.0;  // kme-server's --velocity-scale
  double approach_scale = 0.5;  // the ease-in's fraction of the velocity limits (default_approach_scale)
};

// motion.joints must be the robot's (wire order); every pose, from the first
std::string executor_file_text(const Motion& motion, const RobotDescription& robot, const ExecutorFileOptions& options = {});

// the executor's own load of text for a robot of `joints` joints (its one rule for what may play:
// values within the limits, bounded times and durations, ...); false with its error, `source`
// naming the file. kme compile writes nothing this refuses
bool executor_accepts(const std::string& text, std::size_t joints, const std::string& source, std::string* error);

// the .kmx of a motion written to path (atomically), only when the executor accepts it; "" or
// why not (nothing written then). kme compile and the editor's Export for the executor
std::string write_executor_file(const std::string& path, const Motion& motion, const RobotDescription& robot,
                                const ExecutorFileOptions& options = {});

}  // namespace kme
