// kme-package-consumer: reads a bundled motion with libkme (kme::core), compiles it for the
// executor and plays it with kme::exec::Executor, all from an installed KME (testing/package_test.sh).
#include <kme/executor.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "kme/formats/motion_file.hpp"
#include "kme/interpolation/executor_file.hpp"
#include "kme/robot.hpp"

int main() {
  // the bundled robots and motions, where the package says its data is: a program outside the
  // prefix tells libkme by KME_ROBOT_PATH (the installed kme programs find them beside themselves)
  const std::string data = KME_DATA_DIR;
  setenv("KME_ROBOT_PATH", (data + "/robots").c_str(), 0);
  const std::string path = data + "/motions/wave.kmotion";
  auto robot = kme::find_robot("nao-rc");
  if (!robot.robot) {
    std::fprintf(stderr, "no bundled robot nao-rc\n");
    return 1;
  }
  auto read = kme::read_motion_file(path, &*robot.robot);
  if (!read.motion) {
    std::fprintf(stderr, "%s: not read\n", path.c_str());
    return 1;
  }
  // compiled for the executor and played from the rest pose at 100 Hz
  const std::string text = kme::executor_file_text(*read.motion, *robot.robot);
  const std::size_t n = robot.robot->size();
  kme::exec::Executor executor(n);
  std::string error;
  if (!executor.load_text("wave", text, &error)) {
    std::fprintf(stderr, "executor: %s\n", error.c_str());
    return 1;
  }
  std::vector<double> pose = robot.robot->rest_pose(), targets(n);
  if (!executor.start("wave", 1.0, pose.data())) return 1;
  long ticks = 0;
  while (executor.tick(0.01, targets.data())) {
    ++ticks;
    for (double v : targets)
      if (!std::isfinite(v)) return 1;
  }
  std::printf("read %s: %zu poses for %s; played by the executor in %ld ticks (%.2f s)\n", path.c_str(),
              read.motion->poses.size(), robot.robot->name.c_str(), ticks, executor.duration());
  return 0;
}
