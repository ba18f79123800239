// read_motion_for_robot: the one robot-for-file rule, each of its steps, and that it reads the file
// once (a FIFO, which can be read only once, gives the same result as a regular file).
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <future>
#include <thread>

#include <gtest/gtest.h>

#include "kme/formats/motion_file.hpp"
#include "test_util.hpp"

namespace kme {
namespace {

using kme::test::bundled;
using kme::test::legacy;
using kme::test::read_text;
using kme::test::TempDir;

// a .kmotion of nao-rc's joints that names a robot no one bundles
std::string unnamed_robot_kmotion() {
  const auto robot = bundled("nao-rc");
  std::string joints, values;
  for (const auto& j : robot.joints) {
    joints += std::string(joints.empty() ? "" : ", ") + "\"" + j.name + "\"";
    values += std::string(values.empty() ? "" : ", ") + "0.1";
  }
  return "{\"format\": \"kme-motion\", \"version\": 2, \"robot\": \"my-robot\", \"joints\": [" + joints +
         "], \"poses\": [{\"time\": 1, \"values\": [" + values + "]}]}";
}

// what a reader answered, as text to compare
std::string summary(const MotionReadResult& r) {
  std::string s = "choice " + std::to_string(static_cast<int>(r.choice)) + "; robot " +
                  (r.robot ? r.robot->name : "none") + "; note " + r.robot_note + "; diagnostics " +
                  r.diagnostics.to_string();
  if (!r.motion) return s + "; no motion";
  s += "; poses " + std::to_string(r.motion->poses.size()) + "; joints";
  for (const auto& j : r.motion->joints) s += " " + j;
  for (const auto& p : r.motion->poses)
    for (const auto& v : p.values) s += " " + (v ? std::to_string(*v) : std::string("-"));
  return s;
}

// read_motion_for_robot of a FIFO at path that a writer fills with text once; fails the test when
// the reader is not done within 10 s (it waits for a second writer: it opened the file again)
MotionReadResult read_through_fifo(const std::string& path, const std::string& text, const RobotDescription* in_use) {
  EXPECT_EQ(::mkfifo(path.c_str(), 0600), 0) << std::strerror(errno);
  auto reading = std::async(std::launch::async, [&] { return read_motion_for_robot(path, nullptr, in_use); });
  // the writer: once the reader has the FIFO open, all of text, then end of file
  int fd = -1;
  for (auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
       fd < 0 && std::chrono::steady_clock::now() < until;
       std::this_thread::sleep_for(std::chrono::milliseconds(1)))
    fd = ::open(path.c_str(), O_WRONLY | O_NONBLOCK);  // ENXIO until a reader opens it
  EXPECT_GE(fd, 0) << "the reader never opened the FIFO";
  if (fd >= 0) {
    ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK);
    EXPECT_EQ(::write(fd, text.data(), text.size()), static_cast<ssize_t>(text.size()));
    ::close(fd);
  }
  if (reading.wait_for(std::chrono::seconds(10)) != std::future_status::ready) {
    ADD_FAILURE() << "read_motion_for_robot opened " << path << " again after reading it";
    // let every further open see an empty file so that the reader ends
    while (reading.wait_for(std::chrono::milliseconds(5)) != std::future_status::ready) {
      const int again = ::open(path.c_str(), O_WRONLY | O_NONBLOCK);
      if (again >= 0) ::close(again);
    }
  }
  return reading.get();
}

// ---- the rule's steps -----------------------------------------------------------------------

TEST(MotionForRobot, TheGivenRobotFirst) {
  const auto so101 = bundled("so101"), nao = bundled("nao-rc");
  const auto r = read_motion_for_robot(legacy("editor-3-decimals.kme"), &nao, &so101);
  EXPECT_EQ(r.choice, RobotChoice::given);
  ASSERT_TRUE(r.robot);
  EXPECT_EQ(r.robot->name, "nao-rc");
}

TEST(MotionForRobot, ANativeFileNamingABundledRobotIsReadForIt) {
  const auto op3 = bundled("op3");
  const auto r = read_motion_for_robot(std::string(KME_DATA_DIR) + "/motions/wave.kmotion", nullptr, &op3);
  EXPECT_EQ(r.choice, RobotChoice::named_by_file);
  ASSERT_TRUE(r.robot);
  EXPECT_EQ(r.robot->name, "nao-rc");
}

TEST(MotionForRobot, TheRobotInUseWhenTheFileFitsIt) {
  TempDir dir;
  const auto nao = bundled("nao-rc");
  auto r = read_motion_for_robot(legacy("editor-3-decimals.kme"), nullptr, &nao);
  EXPECT_EQ(r.choice, RobotChoice::in_use);
  EXPECT_EQ(r.robot_note, "read for the robot in use, nao-rc");
  r = read_motion_for_robot(dir.write("mine.kmotion", unnamed_robot_kmotion()), nullptr, &nao);
  EXPECT_EQ(r.choice, RobotChoice::in_use) << r.diagnostics.to_string();
  EXPECT_FALSE(r.diagnostics.has_errors());
}

TEST(MotionForRobot, ElseTheBundledRobotTheFileMatches) {
  const auto so101 = bundled("so101");
  const auto r = read_motion_for_robot(legacy("editor-3-decimals.kme"), nullptr, &so101);  // 22 values, not 6
  EXPECT_EQ(r.choice, RobotChoice::value_count);
  ASSERT_TRUE(r.robot);
  EXPECT_EQ(r.robot->name, "nao-rc");
  EXPECT_FALSE(r.diagnostics.has_errors()) << r.diagnostics.to_string();
}

TEST(MotionForRobot, AFileThatCannotBeReadSaysWhyOnce) {
  TempDir dir;
  const auto nao = bundled("nao-rc");
  auto r = read_motion_for_robot(dir.file("missing.kme"), nullptr, &nao);
  EXPECT_FALSE(r.motion);
  EXPECT_EQ(r.diagnostics.count(), 1u) << r.diagnostics.to_string();
  EXPECT_NE(r.diagnostics.to_string().find("cannot open for reading"), std::string::npos);
  r = read_motion_for_robot(dir.file("x.txt"), nullptr, &nao);
  EXPECT_NE(r.diagnostics.to_string().find("unknown motion file type"), std::string::npos);
}

// ---- read once ------------------------------------------------------------------------------

// each case reads the file for more than one robot: the robot in use first, then the file's own
TEST(MotionForRobot, AFifoReadsAsTheSameRegularFile) {
  const auto nao = bundled("nao-rc"), so101 = bundled("so101");
  struct Case {
    std::string file, text;
    const RobotDescription* in_use;
  };
  const std::vector<Case> cases = {
      {"recorded.kme", read_text(legacy("editor-3-decimals.kme")), &so101},  // not so101's: by its value count
      {"mine.kmotion", unnamed_robot_kmotion(), &nao},                       // no bundled robot named: nao-rc's
      {"glued.kme", read_text(legacy("glued.kme")), &so101},
      {"bad.kme", "play%0.1%0.2\nplay%oops\n", &so101},  // fits no robot: the errors for the robot in use
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.file);
    TempDir dir;
    const std::string path = dir.file(c.file);
    dir.write(c.file, c.text);
    const auto from_file = read_motion_for_robot(path, nullptr, c.in_use);
    std::filesystem::remove(path);
    const auto from_fifo = read_through_fifo(path, c.text, c.in_use);
    EXPECT_EQ(summary(from_fifo), summary(from_file));
  }
}

}  // namespace
}  // namespace kme
