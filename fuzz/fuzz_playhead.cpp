// Fuzz target: kme-server's playhead through random uploads, its promise and not only "no crash".
// Whatever motion a client may upload (motion_add: any finite values or none, times 0..3600 s,
// every kind, Bezier handles with in dt <= 0 <= out dt) and run (motion_run: a scale in (0, 100],
// any pose to start from, an approach 0.01..1), the real ControlLoop (lock-step, ideal backend,
// nao-rc) commands every joint a finite target within its limits, never faster than its velocity
// limit, and the motion ends within the duration motion_run answered.
//
// The input is read a few bytes at a time: the first picks scale, approach and the joints' start;
// then per pose a kind, a time and per joint a value (or none) and a handle, each from a table of
// ordinary and extreme numbers. Times stay short so an input runs in milliseconds; the
// extremes of time are the executor's and the analysis's targets.
#include <cmath>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "fuzz_common.hpp"
#include "kme/interpolation/joint_limits.hpp"
#include "kme/runtime/control_loop.hpp"
#include "kme/server/hardware_backends.hpp"

namespace {

// the bytes, one at a time (0 after the end)
struct Reader {
  const std::uint8_t* data;
  std::size_t size, at = 0;
  std::uint8_t next() { return at < size ? data[at++] : 0; }
  bool more() const { return at < size; }
};

constexpr double kValues[] = {0.0, 0.3, -0.7, 1.2, -2.1, 3.5, 1e-300, -1e4, 1e4, 1e300, -1e300, 2.0857, -2.0857, 0.5};
constexpr double kTimes[] = {0.0, 1e-9, 0.01, 0.2, 0.5, 1.0, 2.5, 0.07};
constexpr double kHandles[] = {0.0, 1e-9, 0.1, 0.3, 1.0, 1e300, 4.0, 0.05};
constexpr double kScales[] = {1.0, 0.5, 2.0, 0.01, 1.7, 0.25, 1e-3, 0.9};
constexpr double kApproach[] = {0.5, 0.01, 1.0, 0.2};

template <class T, std::size_t N>
constexpr std::size_t count_of(const T (&)[N]) {
  return N;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace kme;
  if (size < 3) return 0;
  const RobotDescription& robot = fuzz::nao();
  const std::size_t n = robot.size();
  Reader in{data, size};

  // motion_run's arguments
  const double scale = kScales[in.next() % count_of(kScales)];
  const double approach = kApproach[in.next() % count_of(kApproach)];
  const std::uint8_t from_byte = in.next();

  // the upload: poses as motion_add takes them
  Motion motion;
  motion.robot = robot.name;
  motion.joints = robot.joint_names();
  while (in.more() && motion.poses.size() < 12) {
    Pose p;
    const std::uint8_t kind = in.next();
    p.interpolation = static_cast<Interpolation>(kind % 6);
    p.time = kTimes[(kind / 6) % count_of(kTimes)];
    p.values.assign(n, std::nullopt);
    const bool handles = kind >= 192;
    if (handles) p.handles.assign(n, std::nullopt);
    for (std::size_t j = 0; j < n && in.more(); ++j) {
      const std::uint8_t b = in.next();
      if (b % 5 != 0) p.values[j] = kValues[b % count_of(kValues)] * (b & 0x80 ? -1.0 : 1.0);
      if (handles && b % 3 == 0) {
        const std::uint8_t h = in.next();
        JointHandles jh;
        jh.in = {-kHandles[h % count_of(kHandles)], kValues[(h / 8) % count_of(kValues)]};
        jh.out = {kHandles[(h / 3) % count_of(kHandles)], -kValues[(h / 5) % count_of(kValues)]};
        p.handles[j] = jh;
      }
    }
    motion.poses.push_back(std::move(p));
  }
  if (motion.poses.empty()) return 0;
  const std::size_t from = from_byte % motion.poses.size();

  // the real loop, one cycle at a time
  std::string error;
  auto hw = server::make_hardware("ideal", &error);
  fuzz::expect(hw != nullptr, "the ideal backend exists");
  server::LoopOptions options;
  server::ControlLoop loop(robot, std::move(hw), options);
  fuzz::expect(loop.start_lock_step(&error), "the loop starts in lock-step");
  double planned = 0;
  const std::uint64_t id = loop.run_motion(motion, scale, from, &planned, approach);
  if (id == 0) {
    // refused: only a plan beyond the longest one played (the server answers an error)
    fuzz::expect(!(planned <= server::max_plan_seconds), "only a plan too long to play is refused");
    fuzz::expect(loop.step() && !loop.snapshot().moving, "a refused plan moves nothing");
    return 0;
  }
  fuzz::expect(std::isfinite(planned) && planned >= 0, "motion_run answers a finite duration");
  // (a plan the velocity limits stretched to more than 10 minutes, from huge Bezier handles, is
  // played by the server but not stepped here: 60,000 cycles and more per input)
  if (planned > 600) return 0;

  const JointLimits limits = joint_limits(robot, options.velocity_scale, options.default_max_acceleration);
  const double dt = 1.0 / options.rate_hz;
  std::vector<double> previous = loop.snapshot().target;
  const long most = static_cast<long>((planned + 5.0) / dt) + 10;  // the plan, a stop and some cycles
  long cycles = 0;
  bool started = false;
  for (;; ++cycles) {
    fuzz::expect(cycles <= most, "the motion ends within the duration motion_run answered");
    fuzz::expect(loop.step(), "a cycle runs");
    const server::Snapshot s = loop.snapshot();
    fuzz::expect(s.target.size() == n, "a target for every joint");
    for (std::size_t j = 0; j < n; ++j) {
      const double t = s.target[j];
      fuzz::expect(std::isfinite(t), "every target is finite");
      fuzz::expect(t >= limits.min[j] && t <= limits.max[j], "every target is within its joint's limits");
      const double step = std::fabs(t - previous[j]);
      fuzz::expect(step <= limits.vmax[j] * dt * (1 + 1e-9) + 1e-12,
                   "no joint moves faster than its velocity limit");
    }
    previous = s.target;
    started = started || s.plan_id == id;
    if (started && !s.moving) break;
  }
  loop.stop();
  return 0;
}
