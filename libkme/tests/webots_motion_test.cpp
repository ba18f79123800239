// Webots .motion: read as Webots' own loader reads it, written so that Webots reads it back.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "kme/formats/motion_file.hpp"
#include "kme/testing/fixtures.hpp"
#include "test_util.hpp"

namespace kme {
namespace {

using ::testing::HasSubstr;
using test::bundled;

const MotionFormat webots("webots");

double at(const MotionReadResult& r, const Pose& p, const char* joint) {
  const int j = r.robot->index_of(joint);
  EXPECT_GE(j, 0) << joint;
  EXPECT_TRUE(p.values[static_cast<std::size_t>(j)]) << joint;
  return p.values[static_cast<std::size_t>(j)].value_or(NAN);
}

TEST(WebotsMotion, ReadsTimesStarsAndNamesAsWebotsDoes) {
  const std::string file = kme::testing::fixture("foreign/wave.motion");
  auto r = read_motion_file(file, nullptr);
  ASSERT_TRUE(r.motion) << r.diagnostics.to_string();
  EXPECT_FALSE(r.diagnostics.has_errors()) << r.diagnostics.to_string();
  // the robot by the header's names, less the hand phalanxes: a Nao with wrists
  ASSERT_TRUE(r.robot);
  EXPECT_GE(r.robot->index_of("LWristYaw"), 0);
  EXPECT_EQ(r.choice, RobotChoice::joint_names);
  ASSERT_EQ(r.motion->poses.size(), 4u);
  const auto& p = r.motion->poses;
  // 00:00:400, 00:01:250, 1:900 and 2500 ms: transitions of 0.4, 0.85, 0.65 and 0.6 s
  EXPECT_DOUBLE_EQ(p[0].time, 0.4);
  EXPECT_DOUBLE_EQ(p[1].time, 0.85);
  EXPECT_DOUBLE_EQ(p[2].time, 0.65);
  EXPECT_DOUBLE_EQ(p[3].time, 0.6);
  EXPECT_EQ(p[0].name, "Arms forward");
  EXPECT_EQ(p[3].name, "Rest");
  EXPECT_EQ(p[1].source_line, 3);
  for (const auto& pose : p) EXPECT_EQ(pose.interpolation, Interpolation::linear);
  EXPECT_DOUBLE_EQ(at(r, p[0], "LShoulderRoll"), 0.3);  // " 0.3": a space before a number is read
  EXPECT_DOUBLE_EQ(at(r, p[1], "RElbowRoll"), 1.4);
  // '*' is an unset joint, and said
  const auto head_pitch = static_cast<std::size_t>(r.robot->index_of("HeadPitch"));
  EXPECT_FALSE(p[1].values[head_pitch]);
  EXPECT_FALSE(p[2].values[head_pitch]);
  const std::string said = r.diagnostics.to_string();
  EXPECT_THAT(said, HasSubstr("2 '*' cells"));
  EXPECT_THAT(said, HasSubstr("has no LPhalanx1, LPhalanx2: those columns are not kept"));
  EXPECT_THAT(said, HasSubstr("wave.motion:7: warning: an empty line (line 6) ends a Webots motion: the 1 lines after it are not read"));
}

TEST(WebotsMotion, EachBadLineIsSaidWithItsLineAndTheRestIsRead) {
  const auto rc = bundled("nao-rc");
  auto r = read_motion_file(kme::testing::fixture("foreign/broken.motion"), &rc);
  ASSERT_TRUE(r.motion);
  ASSERT_EQ(r.motion->poses.size(), 2u) << r.diagnostics.to_string();
  EXPECT_EQ(r.motion->poses[1].name, "Last");
  EXPECT_DOUBLE_EQ(r.motion->poses[1].time, 3.5);
  const std::string said = r.diagnostics.to_string();
  EXPECT_THAT(said, HasSubstr("broken.motion:3: error: time 00:00:400 is not after the previous pose's 00:00:500"));
  EXPECT_THAT(said, HasSubstr("broken.motion:4: error: '00:01:0x0' is not a time"));
  EXPECT_THAT(said, HasSubstr("broken.motion:5: error: 3 values for 2 joints in the header; skipped"));
  EXPECT_THAT(said, HasSubstr("broken.motion:6: error: HeadPitch: 'abc' is not a number or '*'; pose skipped"));
}

TEST(WebotsMotion, NotAWebotsFileIsSaidOnLineOne) {
  const auto rc = bundled("nao-rc");
  for (const auto& [text, expected] : std::vector<std::pair<std::string, std::string>>{
           {"", "empty file"},
           {"play%0%1\n", "expected #WEBOTS_MOTION first"},
           {"#WEBOTS_MOTION,V2.0,HeadYaw\n", "expected version V1.0"},
           {"#WEBOTS_MOTION,V1.0\n", "no joints after #WEBOTS_MOTION,V1.0"},
           {"#WEBOTS_MOTION,V1.0,HeadYaw\n", "no poses"}}) {
    auto r = read_motion_text(text, webots, "x.motion", &rc);
    EXPECT_THAT(r.diagnostics.first_error(), HasSubstr(expected)) << text;
  }
  auto unknown = read_motion_text("#WEBOTS_MOTION,V1.0,ArmUpperL,ShoulderL\n0,a,1,2\n", webots, "darwin.motion", nullptr);
  EXPECT_THAT(unknown.diagnostics.first_error(),
              HasSubstr("no bundled robot has the joints of this motion (ArmUpperL, ShoulderL); say --robot"));
}

TEST(WebotsMotion, ANameWhoseBytesAreNotUtf8IsKeptWithReplacementsAndSaid) {
  // a pose name in Latin-1 ("Bras lev\xE9s"): every writer (the native one is JSON) needs UTF-8
  const auto rc = bundled("nao-rc");
  auto r = read_motion_text("#WEBOTS_MOTION,V1.0,HeadYaw\n0,Bras lev\xE9s,0.1\n", webots, "latin1.motion", &rc);
  ASSERT_TRUE(r.motion) << r.diagnostics.to_string();
  EXPECT_EQ(r.motion->poses[0].name, "Bras lev\xEF\xBF\xBDs");
  EXPECT_THAT(r.diagnostics.to_string(), HasSubstr("1 names or comments were not UTF-8 text"));
  auto w = write_motion_text(*r.motion, &rc, MotionFormat::native);
  EXPECT_FALSE(w.diagnostics.has_errors()) << w.diagnostics.to_string();
}

TEST(WebotsMotion, WrittenFilesReadBackAndTheLossesAreReported) {
  const auto rc = bundled("nao-rc");
  Motion m = test::empty_motion(rc);
  Pose a;
  a.name = "lift, left";  // a comma would split the cell in Webots
  a.time = 0.5;
  a.values.assign(rc.size(), 0.1);
  Pose b;
  b.time = 0.0004;  // under a millisecond
  b.values.assign(rc.size(), std::nullopt);
  b.values[3] = -0.25;
  m.poses = {a, b};
  m.comment = "a comment Webots cannot hold";
  auto w = write_motion_text(m, &rc, webots);
  ASSERT_FALSE(w.diagnostics.has_errors()) << w.diagnostics.to_string();
  EXPECT_THAT(w.text, HasSubstr("#WEBOTS_MOTION,V1.0,"));
  EXPECT_THAT(w.text, HasSubstr("\n00:00:500,lift; left,0.1,"));
  EXPECT_THAT(w.text, HasSubstr("\n00:00:501,Pose2,0.1,"));
  EXPECT_THAT(w.losses, ::testing::Contains(HasSubstr("the comment")));
  EXPECT_THAT(w.losses, ::testing::Contains(HasSubstr("unset joints in 1 pose (written as the values they hold)")));
  EXPECT_THAT(w.losses, ::testing::Contains(HasSubstr("exact times (1 rounded to whole milliseconds)")));
  auto back = read_motion_text(w.text, webots, "back.motion", &rc);
  ASSERT_TRUE(back.motion) << back.diagnostics.to_string();
  EXPECT_FALSE(back.diagnostics.has_errors()) << back.diagnostics.to_string();
  ASSERT_EQ(back.motion->poses.size(), 2u);
  EXPECT_EQ(back.motion->poses[0].name, "lift; left");
  EXPECT_DOUBLE_EQ(*back.motion->poses[1].values[3], -0.25);
  EXPECT_DOUBLE_EQ(*back.motion->poses[1].values[0], 0.1);  // held, written out
  // a smooth kind is resampled into linear steps, with the deviation said
  m.poses[1].time = 1.0;
  m.poses[1].interpolation = Interpolation::cubic;
  auto smooth = write_motion_text(m, &rc, webots);
  ASSERT_FALSE(smooth.diagnostics.has_errors()) << smooth.diagnostics.to_string();
  EXPECT_THAT(smooth.diagnostics.to_string(), HasSubstr("resampled"));
  EXPECT_THAT(smooth.losses, ::testing::Contains(HasSubstr("the interpolation of 1 pose (resampled into linear steps)")));
  auto steps = read_motion_text(smooth.text, webots, "steps.motion", &rc);
  ASSERT_TRUE(steps.motion);
  EXPECT_GT(steps.motion->poses.size(), 10u);
  EXPECT_NEAR(steps.motion->duration(), 1.5, 1e-9);
}

}  // namespace
}  // namespace kme
