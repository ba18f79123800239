#include "kme/interpolation/executor_file.hpp"

#include <algorithm>
#include <cmath>

#include "kme/executor.hpp"
#include "kme/formats/motion_file.hpp"
#include "kme/interpolation/prepared_motion.hpp"
#include "kme/numbers.hpp"

namespace kme {

std::string executor_file_text(const Motion& motion, const RobotDescription& robot, const ExecutorFileOptions& options) {
  const JointLimits limits = joint_limits(robot, options.velocity_scale);
  PrepareOptions o;
  o.first_scale = options.approach_scale;
  const PreparedMotion prepared(motion, limits, o);  // time scale 1: the executor applies its own
  const kernel::MotionView& m = prepared.view();
  const std::size_t n = m.joints;
  // version 2 where a pose sets stiffness (an executor of version 1 refuses it rather than drop it)
  std::string t = motion.has_stiffness() ? "kmx%2\n" : "kmx%1\n";
  t += "robot%" + robot.name + "\n";
  t += "approach%" + format_double(m.first_scale) + "\n";
  for (std::size_t j = 0; j < n; ++j)
    t += "joint%" + robot.joints[j].name + "%" + format_double(m.lo[j]) + "%" + format_double(m.hi[j]) + "%" +
         format_double(m.vmax[j]) + "%" + std::to_string(m.follows[j]) + "%" + format_double(m.follow_sign[j]) + "\n";
  for (std::size_t s = 0; s < m.segments; ++s) {
    t += "pose%" + std::string(to_string(prepared.kind(s))) + "%";
    // the pose's own time (unscaled), exactly as the server scales it
    const double time = motion.poses[s].time;
    t += format_double(std::isfinite(time) && time > 0 ? time : 0.0);
    for (std::size_t j = 0; j < n; ++j) {
      const double v = prepared.knot(s, j);
      t += "%" + (std::isnan(v) ? std::string() : format_double(v));
    }
    t += "\n";
    if (prepared.kind(s) == Interpolation::bezier) {
      t += "handles";
      const double* h = m.handles + m.handle_at[s];
      for (std::size_t i = 0; i < n * kernel::Bezier::size; ++i) t += "%" + format_double(h[i]);
      t += "\n";
    }
    if (motion.poses[s].has_stiffness()) {
      t += "stiffness";
      const auto& stiffness = motion.poses[s].stiffness;
      for (std::size_t j = 0; j < n; ++j)
        t += "%" + (j < stiffness.size() && stiffness[j] && std::isfinite(*stiffness[j])
                        ? format_double(std::clamp(*stiffness[j], 0.0, 1.0))
                        : std::string());
      t += "\n";
    }
  }
  return t;
}

bool executor_accepts(const std::string& text, std::size_t joints, const std::string& source, std::string* error) {
  exec::Executor executor(joints);
  return executor.load_text("motion", text, error, source);
}

std::string write_executor_file(const std::string& path, const Motion& motion, const RobotDescription& robot,
                                const ExecutorFileOptions& options) {
  const std::string text = executor_file_text(motion, robot, options);
  // nothing the executor would refuse is written (its rule: values within limits, bounded times)
  std::string refused;
  if (!executor_accepts(text, robot.size(), path, &refused))
    return "the executor would refuse it: " + refused + "; nothing written";
  return write_file_atomically(path, text);
}

}  // namespace kme
