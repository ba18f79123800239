// The disk fills up during a save: the file that was there stays whole, no half-written file or
// temporary is left, and the error says what happened. A file-size limit (RLIMIT_FSIZE) makes
// every write past it fail as a full disk does, without needing a real full filesystem.
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fcntl.h>

#include "fault_util.hpp"
#include "kme/formats/motion_file.hpp"

namespace kme::faults {
namespace {

// runs `body` in a child process whose files may grow to `limit` bytes only; its exit status
int with_file_size_limit(rlim_t limit, const std::function<int()>& body) {
  const pid_t pid = fork();
  if (pid == 0) {
    signal(SIGXFSZ, SIG_IGN);  // a write past the limit then fails with EFBIG instead of killing
    rlimit r{limit, limit};
    setrlimit(RLIMIT_FSIZE, &r);
    _exit(body());
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

Motion big_motion(const RobotDescription& robot, int poses) {
  Motion m;
  m.robot = robot.name;
  m.joints = robot.joint_names();
  for (int p = 0; p < poses; ++p) {
    Pose pose;
    pose.name = "pose " + std::to_string(p + 1);
    pose.time = 0.5;
    for (std::size_t j = 0; j < robot.size(); ++j) pose.values.emplace_back(robot.joints[j].clamp(0.001 * p));
    m.poses.push_back(std::move(pose));
  }
  return m;
}

std::vector<fs::path> files_in(const fs::path& dir) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename());
  std::sort(out.begin(), out.end());
  return out;
}

TEST(FaultDisk, ASaveThatDoesNotFitLeavesTheOldFileWhole) {
  Scratch dir;
  const auto robot = find_robot("nao-rc").robot.value();
  for (auto format : {MotionFormat::native, MotionFormat::legacy_kme, MotionFormat("csv")}) {
    const auto path = dir.path / ("motion." + std::string(to_string(format)));
    ASSERT_EQ(write_motion_file(path.string(), big_motion(robot, 2), &robot, format), "");
    const auto before = testing::slurp(path);
    ASSERT_GT(before.size(), 100u);
    const auto bigger = big_motion(robot, 2000);  // far more than the limit below
    const int code = with_file_size_limit(4096, [&] {
      const auto error = write_motion_file(path.string(), bigger, &robot, format);
      return error.find("disk full") != std::string::npos && error.find(path.string()) != std::string::npos ? 3 : 4;
    });
    EXPECT_EQ(code, 3) << "the save did not report the full disk with the file's name";
    EXPECT_EQ(testing::slurp(path), before) << "the old file changed";
    EXPECT_EQ(files_in(dir.path).size(), static_cast<std::size_t>(format == MotionFormat::native ? 1 : format == MotionFormat::legacy_kme ? 2 : 3))
        << "a temporary was left behind";
  }
}

TEST(FaultDisk, KmeConvertOnAFullDiskSaysSoAndKeepsTheTarget) {
  Scratch dir;
  const auto robot = find_robot("nao-rc").robot.value();
  const auto in = dir.path / "in.kmotion", out = dir.path / "out.kme";
  ASSERT_EQ(write_motion_file(in.string(), big_motion(robot, 2000), &robot, MotionFormat::native), "");
  ASSERT_EQ(write_motion_file(out.string(), big_motion(robot, 1), &robot, MotionFormat::legacy_kme), "");
  const auto before = testing::slurp(out);
  const auto err = dir.path / "convert.err";
  const int code = with_file_size_limit(64 * 1024, [&] {
    int fd = open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, 2);
    execl(KME_CLI_BINARY, KME_CLI_BINARY, "convert", in.c_str(), out.c_str(), static_cast<char*>(nullptr));
    return 127;
  });
  const auto said = testing::slurp(err);
  EXPECT_EQ(code, 1) << said;
  EXPECT_NE(said.find("disk full"), std::string::npos) << said;
  EXPECT_EQ(testing::slurp(out), before);
  EXPECT_EQ(files_in(dir.path), (std::vector<fs::path>{"convert.err", "in.kmotion", "out.kme"}));
}

}  // namespace
}  // namespace kme::faults
