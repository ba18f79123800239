// main.cpp - a minimal robot controller that replays a KME motion with kme::exec::Executor.
//
//   kme-example-controller MOTION.kme [TIME_SCALE] [JOINT_COUNT]
//
// it loads the motion at start-up, pretends the robot reports a current pose, starts the motion
// from there and runs a simulated 100 Hz control loop, printing some of the joint targets it would
// send to the servos. only the standard library and kme/executor.hpp are used.
#include <kme/executor.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace {

// reads a positive number from the command line, or fails
bool parse_positive(const char* text, double* value) {
  char* end = nullptr;
  const double v = std::strtod(text, &end);
  if (end == text || *end != '\0' || !std::isfinite(v) || v <= 0.0) return false;
  *value = v;
  return true;
}

// reads a joint count (1..1000) from the command line, or fails
bool parse_count(const char* text, std::size_t* value) {
  char* end = nullptr;
  const unsigned long v = std::strtoul(text, &end, 10);
  if (text[0] < '0' || text[0] > '9' || *end != '\0' || v == 0 || v > 1000) return false;
  *value = static_cast<std::size_t>(v);
  return true;
}

void print_targets(double t, const std::vector<double>& targets) {
  std::printf("t=%7.3f s  targets:", t);
  for (double v : targets) std::printf(" %+.3f", v);
  std::printf("\n");
}

}  // namespace

int main(int argc, char** argv) {
  // command line: motion file, time scale (1.0 = nominal), joints per pose (22 = Nao H21)
  if (argc < 2 || argc > 4) {
    std::fprintf(stderr, "usage: %s MOTION.kme [TIME_SCALE] [JOINT_COUNT]\n", argv[0]);
    return 2;
  }
  double scale = 1.0;
  std::size_t joints = 22;
  if (argc >= 3 && !parse_positive(argv[2], &scale)) {
    std::fprintf(stderr, "error: TIME_SCALE must be a positive number, got '%s'\n", argv[2]);
    return 2;
  }
  if (argc >= 4 && !parse_count(argv[3], &joints)) {
    std::fprintf(stderr, "error: JOINT_COUNT must be an integer from 1 to 1000, got '%s'\n",
                 argv[3]);
    return 2;
  }

  // start-up: load the motions the robot will need (this may allocate)
  kme::exec::Executor executor(joints);
  std::string error;
  if (!executor.load_file("motion", argv[1], &error)) {
    std::fprintf(stderr, "error: %s\n", error.c_str());
    return 1;
  }
  std::vector<double> current(joints);
  std::vector<double> targets(joints);

  // the pose the robot reports now (made up here; a real controller reads its joint sensors)
  for (std::size_t j = 0; j < joints; ++j) current[j] = 0.1 * std::sin(static_cast<double>(j));

  // begin the motion from that pose: no jump, the first transition starts there
  if (!executor.start("motion", scale, current.data())) {
    std::fprintf(stderr, "error: cannot start the motion with time scale %g\n", scale);
    return 1;
  }
  std::printf("motion %s: %zu poses, %zu joints, time scale %g, duration %.3f s\n", argv[1],
              executor.pose_count(executor.find("motion")), joints, scale, executor.duration());

  // control loop at 100 Hz: tick, then send the targets (here: print a few of them)
  const double dt = 0.01;
  long ticks = 0;
  bool running = true;
  while (running) {
    running = executor.tick(dt, targets.data());
    ++ticks;
    if (ticks <= 2 || ticks % 100 == 0 || !running) print_targets(executor.elapsed(), targets);
  }

  // the motion has ended on its last pose
  std::printf("finished after %ld ticks of %.0f ms: %.3f s (motion duration %.3f s)\n", ticks,
              dt * 1000.0, executor.elapsed(), executor.duration());
  return 0;
}
