// ROS 2 play_motion2 YAML: every motion of a file found by name or number, read as play_motion2's
// loader reads it; written so that it reads back.
#include <fstream>
#include <iterator>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "kme/formats/motion_file.hpp"
#include "kme/testing/fixtures.hpp"
#include "test_util.hpp"

namespace kme {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using test::bundled;

const MotionFormat yaml("play_motion2");

MotionReadResult read_picking(const std::string& motion, const RobotDescription* robot = nullptr) {
  MotionReadOptions options;
  options.motion = motion;
  return read_motion_file(kme::testing::fixture("foreign/two-motions.yaml"), robot, std::nullopt, options);
}

TEST(PlayMotion2, AFileOfSeveralMotionsSaysThemAndReadsTheOneAskedFor) {
  auto all = read_picking("");
  EXPECT_FALSE(all.motion);
  EXPECT_THAT(all.motions_in_file, ElementsAre("wave", "reach"));
  EXPECT_THAT(all.diagnostics.first_error(), HasSubstr("the file holds 2 motions (wave, reach); choose one with --motion"));
  // by name: the Nao's arm, linear rows, times between rows
  auto wave = read_picking("wave");
  ASSERT_TRUE(wave.motion) << wave.diagnostics.to_string();
  EXPECT_FALSE(wave.diagnostics.has_errors()) << wave.diagnostics.to_string();
  ASSERT_TRUE(wave.robot);
  EXPECT_EQ(wave.robot->name, "nao-rc");
  ASSERT_EQ(wave.motion->poses.size(), 3u);
  EXPECT_DOUBLE_EQ(wave.motion->poses[0].time, 0.8);
  EXPECT_DOUBLE_EQ(wave.motion->poses[1].time, 1.2);
  EXPECT_DOUBLE_EQ(wave.motion->poses[2].time, 1.5);
  const auto j = [&](const char* name) { return static_cast<std::size_t>(wave.robot->index_of(name)); };
  EXPECT_DOUBLE_EQ(*wave.motion->poses[1].values[j("RElbowRoll")], 1.2);
  EXPECT_FALSE(wave.motion->poses[1].values[j("LShoulderPitch")]);  // not in the file: unset
  EXPECT_EQ(wave.motion->poses[0].interpolation, Interpolation::linear);
  EXPECT_THAT(wave.motion->comment, HasSubstr("description: the right arm waves once"));
  // by number: joints no bundled robot has stay as named
  auto reach = read_picking("2");
  ASSERT_TRUE(reach.motion) << reach.diagnostics.to_string();
  EXPECT_FALSE(reach.robot);
  EXPECT_THAT(reach.motion->joints, ElementsAre("torso_lift_joint", "arm_1_joint"));
  EXPECT_DOUBLE_EQ(*reach.motion->poses[1].values[1], 0.2);
  EXPECT_THAT(reach.diagnostics.to_string(), HasSubstr("no bundled robot has the joints of motion 'reach'"));
  EXPECT_THAT(read_picking("kick").diagnostics.first_error(), HasSubstr("no motion 'kick' in the file (it holds wave, reach)"));
}

TEST(PlayMotion2, BrokenFilesAreSaidWithTheirLine) {
  const auto rc = bundled("nao-rc");
  for (const auto& [text, expected] : std::vector<std::pair<std::string, std::string>>{
           {"a: [1, 2\n", "not valid YAML"},
           {"x: 1\n", "no 'motions' map"},
           {"motions:\n  m:\n    joints: [HeadYaw]\n    positions: [1, 2]\n    times_from_start: [1]\n",
            "x.yaml:4: error: motion 'm': 2 positions for 1 times x 1 joints"},
           {"motions:\n  m:\n    joints: [HeadYaw]\n    positions: [1, 2]\n    times_from_start: [1, 1]\n",
            "times_from_start[1] = 1 is not after the time before it"},
           {"motions:\n  m:\n    joints: [HeadYaw]\n    positions: [1, a]\n    times_from_start: [1, 2]\n",
            "positions holds 'a', not a number"},
           {"motions:\n  m:\n    joints: HeadYaw\n", "joints must be a list"},
           {std::string(200, '[') + "\n", "nested more than 64 levels deep"}}) {
    auto r = read_motion_text(text, yaml, "x.yaml", &rc);
    EXPECT_FALSE(r.motion) << text;
    EXPECT_THAT(r.diagnostics.first_error(), HasSubstr(expected)) << text;
  }
}

TEST(PlayMotion2, WrittenFilesReadBackWithWhatTheyLostSaid) {
  const auto rc = bundled("nao-rc");
  Motion m = test::empty_motion(rc);
  Pose a;
  a.name = "up";
  a.time = 0.5;
  a.values.assign(rc.size(), 0.1);
  Pose b;
  b.time = 1.25;
  b.values.assign(rc.size(), std::nullopt);
  b.values[2] = -0.4;
  m.poses = {a, b};
  m.comment = "lift";
  auto w = write_motion_text(m, &rc, yaml);
  ASSERT_FALSE(w.diagnostics.has_errors()) << w.diagnostics.to_string();
  EXPECT_THAT(w.text, HasSubstr("ros__parameters:"));
  EXPECT_THAT(w.text, HasSubstr("times_from_start: [0.5, 1.75]"));
  EXPECT_THAT(w.losses, ::testing::Contains(HasSubstr("the names of 1 pose")));
  EXPECT_THAT(w.losses, ::testing::Contains(HasSubstr("unset joints in 1 pose")));
  auto back = read_motion_text(w.text, yaml, "back.yaml", &rc);
  ASSERT_TRUE(back.motion) << back.diagnostics.to_string();
  ASSERT_EQ(back.motion->poses.size(), 2u);
  EXPECT_DOUBLE_EQ(back.motion->poses[1].time, 1.25);
  EXPECT_DOUBLE_EQ(*back.motion->poses[1].values[2], -0.4);
  EXPECT_DOUBLE_EQ(*back.motion->poses[1].values[0], 0.1);  // held, written out
  EXPECT_THAT(back.motion->comment, HasSubstr("lift"));
}

// the original file's lines [from, to)
std::string lines_of(const std::string& text, std::size_t from, std::size_t to) {
  std::string out;
  std::size_t line = 0, at = 0;
  while (at < text.size() && line < to) {
    const std::size_t end = std::min(text.find('\n', at), text.size() - 1) + 1;
    if (line >= from) out += text.substr(at, end - at);
    at = end;
    ++line;
  }
  return out;
}

std::string read_fixture() {
  std::ifstream in(kme::testing::fixture("foreign/two-motions.yaml"), std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(PlayMotion2, WritingIntoAFileReplacesOneMotionAndKeepsEveryOtherByte) {
  const std::string original = read_fixture();
  auto wave = read_picking("wave");
  ASSERT_TRUE(wave.motion);
  Motion slower = *wave.motion;
  for (auto& p : slower.poses) p.time *= 2;
  const test::TempDir dir;
  const std::string file = dir.write("motions.yaml", original);
  Diagnostics said;
  ASSERT_EQ(write_motion_into_file(file, "wave", slower, &*wave.robot, yaml, &said), "") << said.to_string();
  EXPECT_THAT(said.to_string(), HasSubstr("motion 'wave' replaced; the file's other 1 motions are kept as they were"));
  std::ifstream in(file, std::ios::binary);
  const std::string now(std::istreambuf_iterator<char>(in), {});
  // the comment, the node and the motions map before it, and reach after it, byte for byte
  EXPECT_EQ(now.substr(0, lines_of(original, 0, 5).size()), lines_of(original, 0, 5));
  EXPECT_TRUE(now.ends_with(lines_of(original, 16, 100))) << now;
  EXPECT_THAT(now, HasSubstr("      wave:\n        joints: [RShoulderPitch, RShoulderRoll, RElbowRoll]\n"));
  EXPECT_THAT(now, HasSubstr("        times_from_start: [1.6, 4, 7]\n"));
  // its meta is kept as the file had it (the comment did not change)
  EXPECT_THAT(now, HasSubstr("          usage: demo\n"));
  MotionReadOptions pick;
  pick.motion = "wave";
  auto back = read_motion_file(file, &*wave.robot, std::nullopt, pick);
  ASSERT_TRUE(back.motion) << back.diagnostics.to_string();
  EXPECT_THAT(back.motions_in_file, ElementsAre("wave", "reach"));
  EXPECT_EQ(back.motion->poses, slower.poses);
}

TEST(PlayMotion2, WritingIntoAFileAddsAMotionItDoesNotHoldAfterTheLast) {
  const std::string original = read_fixture();
  auto wave = read_picking("wave");
  ASSERT_TRUE(wave.motion);
  const test::TempDir dir;
  const std::string file = dir.write("motions.yaml", original);
  ASSERT_EQ(write_motion_into_file(file, "wave_again", *wave.motion, &*wave.robot, yaml), "");
  std::ifstream in(file, std::ios::binary);
  const std::string now(std::istreambuf_iterator<char>(in), {});
  EXPECT_TRUE(now.starts_with(original)) << now;
  EXPECT_THAT(now.substr(original.size()), ::testing::StartsWith("      wave_again:\n        joints: [RShoulderPitch"));
  auto all = read_motion_file(file, nullptr);
  EXPECT_THAT(all.motions_in_file, ElementsAre("wave", "reach", "wave_again"));
}

TEST(PlayMotion2, WritingIntoAFileItCannotSpliceIsRefusedAndNothingIsWritten) {
  auto wave = read_picking("wave");
  ASSERT_TRUE(wave.motion);
  const test::TempDir dir;
  const std::string flow = "motions: {wave: {joints: [a], positions: [1], times_from_start: [1]}}\n";
  const std::string flow_file = dir.write("flow.yaml", flow);
  EXPECT_THAT(write_motion_into_file(flow_file, "wave", *wave.motion, &*wave.robot, yaml), HasSubstr("flow style"));
  const std::string other = dir.write("other.yaml", "a: 1\n");
  EXPECT_THAT(write_motion_into_file(other, "wave", *wave.motion, &*wave.robot, yaml),
              HasSubstr("not a play_motion2 file KME can write into"));
  std::ifstream in(flow_file, std::ios::binary);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), flow);
  // without a name, an existing file is not written over, and the way to replace one is said
  EXPECT_THAT(write_motion_file(flow_file, *wave.motion, &*wave.robot, yaml), HasSubstr("kme convert --into NAME"));
  // a format that holds one motion a file has no such writing
  EXPECT_THAT(write_motion_into_file(flow_file, "wave", *wave.motion, &*wave.robot, MotionFormat("webots")),
              HasSubstr("does not write one motion into an existing Webots motion file"));
}

}  // namespace
}  // namespace kme
