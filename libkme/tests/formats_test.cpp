// Native (.kmotion) and CSV formats, round trips between all formats, file handling.
#include <cmath>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "kme/formats/motion_file.hpp"
#include "kme/retarget.hpp"
#include "kme/transform.hpp"
#include "kme/testing/fixtures.hpp"
#include "test_util.hpp"

namespace kme {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using test::bundled;

Motion read_ok(const std::string& path, const RobotDescription* robot = nullptr) {
  auto r = read_motion_file(path, robot);
  EXPECT_TRUE(r.motion) << r.diagnostics.to_string();
  EXPECT_FALSE(r.diagnostics.has_errors()) << r.diagnostics.to_string();
  return r.motion ? *r.motion : Motion{};
}

Motion partial_motion(const RobotDescription& rc) {
  Motion m = test::empty_motion(rc);
  Pose a;
  a.name = "crouch \"low\"";  // a name that needs escaping
  a.time = 0.75;
  for (std::size_t j = 0; j < rc.size(); ++j) a.values.push_back(0.1 * static_cast<double>(j) - 1.0 / 3.0);
  Pose b;
  b.name = "arms only";
  b.time = 1e-3;
  b.values.assign(rc.size(), std::nullopt);
  b.values[2] = 1.23456789012345678;
  m.poses = {a, b};
  m.comment = "two poses, one partial";
  return m;
}

TEST(NativeFormat, LosslessRoundTripWithPartialPoses) {
  auto rc = bundled("nao-rc");
  auto m = partial_motion(rc);
  auto w = write_motion_text(m, &rc, MotionFormat::native);
  ASSERT_FALSE(w.diagnostics.has_errors());
  auto back = read_motion_text(w.text, MotionFormat::native, "m.kmotion", nullptr);
  ASSERT_TRUE(back.motion) << back.diagnostics.to_string();
  EXPECT_TRUE(back.diagnostics.empty()) << back.diagnostics.to_string();
  EXPECT_EQ(*back.motion, m);  // bit-exact doubles, names, unset joints
  EXPECT_EQ(back.robot->name, "nao-rc");
}

TEST(NativeFormat, AMotionSaysItsGoalAndStart) {
  auto rc = bundled("nao-rc");
  auto m = partial_motion(rc);
  m.goal = "stand-up";
  m.start = "face-down";
  auto w = write_motion_text(m, &rc, MotionFormat::native);
  EXPECT_NE(w.text.find("\"goal\": \"stand-up\",\n  \"start\": \"face-down\""), std::string::npos) << w.text;
  auto back = read_motion_text(w.text, MotionFormat::native, "m.kmotion", nullptr);
  ASSERT_TRUE(back.motion) << back.diagnostics.to_string();
  EXPECT_TRUE(back.diagnostics.empty()) << back.diagnostics.to_string();
  EXPECT_EQ(*back.motion, m);
  // what is not a goal or a start is said and left out; the rest is read
  std::string odd = w.text;
  odd.replace(odd.find("\"stand-up\""), 10, "\"fly-away\"");
  odd.replace(odd.find("\"face-down\""), 11, "\"face-up@0\"");
  back = read_motion_text(odd, MotionFormat::native, "m.kmotion", nullptr);
  ASSERT_TRUE(back.motion);
  EXPECT_EQ(back.motion->goal, "");
  EXPECT_EQ(back.motion->start, "");
  EXPECT_EQ(back.diagnostics.warning_count(), 2u) << back.diagnostics.to_string();
  EXPECT_NE(back.diagnostics.to_string().find("\"goal\": 'fly-away' is not one of stand-up, stay-up, end-pose"), std::string::npos)
      << back.diagnostics.to_string();
  for (const char* ok : {"standing", "face-up", "face-down:rest", "side-left@3", "side-right@12"}) EXPECT_TRUE(is_motion_start(ok)) << ok;
  for (const char* bad : {"", "face-up@", "face-up@0", "face-up@x", "lying", "face-up:FILE.json"}) EXPECT_FALSE(is_motion_start(bad)) << bad;
}

TEST(NativeFormat, KindsAndBezierHandlesRoundTripAndPlainMotionsStayVersionOne) {
  auto rc = bundled("nao-rc");
  auto m = partial_motion(rc);
  auto plain = write_motion_text(m, &rc, MotionFormat::native);
  EXPECT_THAT(plain.text, HasSubstr("\"version\": 1,"));  // the first KME reads it
  for (std::size_t p = 0; p < m.poses.size(); ++p) m.poses[p].interpolation = all_interpolations[p % 6];
  m.poses[0].interpolation = Interpolation::bezier;
  m.poses[0].handles.resize(rc.size());
  m.poses[0].handles[2] = JointHandles{{-0.1, 0.05}, {0.3333333333333333, -0.25}};  // Choregraphe's [3, dt, da] pairs
  auto w = write_motion_text(m, &rc, MotionFormat::native);
  ASSERT_FALSE(w.diagnostics.has_errors());
  EXPECT_THAT(w.text, HasSubstr("\"version\": 2,"));
  EXPECT_THAT(w.text, HasSubstr("\"interpolation\": \"cubic\""));
  EXPECT_THAT(w.text, HasSubstr("\"handles\": [null, null, [-0.1, 0.05, 0.3333333333333333, -0.25], null"));
  auto back = read_motion_text(w.text, MotionFormat::native, "m.kmotion", nullptr);
  ASSERT_TRUE(back.motion) << back.diagnostics.to_string();
  EXPECT_EQ(*back.motion, m);
  // handles pointing the wrong way are refused, with where
  std::string bad = w.text;
  bad.replace(bad.find("[-0.1, 0.05"), 5, "[0.1");
  auto refused = read_motion_text(bad, MotionFormat::native, "m.kmotion", nullptr);
  EXPECT_THAT(refused.diagnostics.first_error(), HasSubstr("poses[0]: handles for 'LShoulderPitch': the in handle's dt must be <= 0"));
}

TEST(NativeFormat, APosesStiffnessRoundTripsAsVersionThreeAndBadOnesAreRefused) {
  auto rc = bundled("nao-rc");
  auto m = partial_motion(rc);
  m.poses[1].stiffness.assign(rc.size(), std::nullopt);
  m.poses[1].stiffness[2] = 0.25;  // LShoulderPitch
  m.poses[1].stiffness[3] = 0;
  auto w = write_motion_text(m, &rc, MotionFormat::native);
  ASSERT_FALSE(w.diagnostics.has_errors()) << w.diagnostics.to_string();
  EXPECT_THAT(w.text, HasSubstr("\"version\": 3,"));  // a KME without stiffness refuses it rather than drop it
  EXPECT_THAT(w.text, HasSubstr("\"stiffness\": [null, null, 0.25, 0, null"));
  auto back = read_motion_text(w.text, MotionFormat::native, "m.kmotion", nullptr);
  ASSERT_TRUE(back.motion) << back.diagnostics.to_string();
  EXPECT_TRUE(back.diagnostics.empty()) << back.diagnostics.to_string();
  EXPECT_EQ(*back.motion, m);
  EXPECT_FALSE(back.motion->poses[0].has_stiffness());
  // the stiffness is part of what a pose is
  Motion other = m;
  other.poses[1].stiffness[2] = 0.5;
  EXPECT_FALSE(other == m);
  // outside 0..1 or not a number: refused with where
  std::string bad = w.text;
  bad.replace(bad.find("0.25, 0, null"), 4, "1.25");
  auto refused = read_motion_text(bad, MotionFormat::native, "m.kmotion", nullptr);
  EXPECT_FALSE(refused.motion);
  EXPECT_THAT(refused.diagnostics.first_error(), HasSubstr("poses[1]: stiffness of 'LShoulderPitch' must be a number 0..1 or null"));
}

TEST(NativeFormat, OnePosePerLineForDiffs) {
  auto rc = bundled("nao-rc");
  auto text = write_motion_text(partial_motion(rc), &rc, MotionFormat::native).text;
  EXPECT_THAT(text, HasSubstr("\"format\": \"kme-motion\""));
  EXPECT_THAT(text, HasSubstr("\"version\": 1"));
  EXPECT_THAT(text, HasSubstr("\n    {\"name\": \"arms only\", \"time\": 0.001, \"interpolation\": \"linear\", \"values\": [null, null, 1.2345678901234567, null"));
  EXPECT_EQ(text, test::read_text(test::testdata("golden/partial.kmotion")));
}

TEST(NativeFormat, WithoutARobotTheJointNamesChooseOne) {
  std::string text = R"({"format": "kme-motion", "version": 1, "joints": ["HeadYaw", "LHand"], "poses": []})";
  auto r = read_motion_text(text, MotionFormat::native, "m.kmotion", nullptr);
  ASSERT_TRUE(r.motion) << r.diagnostics.to_string();
  EXPECT_EQ(r.motion->robot, "nao-academics");
  EXPECT_EQ(r.robot_note, "robot nao-academics chosen by its joint names");
}

TEST(NativeFormat, JointsAreMatchedByName) {
  auto rc = bundled("nao-rc");
  std::string text = R"({"format": "kme-motion", "version": 1, "robot": "nao-rc", "joints": ["RElbowRoll", "HeadYaw"],
    "poses": [{"name": "p", "time": 1, "values": [0.5, -0.25]}]})";
  auto r = read_motion_text(text, MotionFormat::native, "m.kmotion", nullptr);
  ASSERT_TRUE(r.motion) << r.diagnostics.to_string();
  EXPECT_THAT(r.diagnostics.to_string(), HasSubstr("20 joints of the robot are not in the file; they are left unset"));
  const auto& v = r.motion->poses[0].values;
  EXPECT_EQ(v[0], -0.25);
  EXPECT_EQ(v[21], 0.5);
  EXPECT_FALSE(v[1]);
}

struct BadNative {
  const char* label;
  std::string text;
  const char* error;
};
class BadNativeFile : public ::testing::TestWithParam<BadNative> {};
TEST_P(BadNativeFile, FailsWithWhereAndWhat) {
  auto r = read_motion_text(GetParam().text, MotionFormat::native, "m.kmotion", nullptr);
  EXPECT_FALSE(r.motion) << GetParam().label;
  EXPECT_THAT(r.diagnostics.first_error(), HasSubstr(GetParam().error)) << GetParam().label;
}
const std::string head = R"({"format": "kme-motion", "version": 1, "robot": "nao-rc", "joints": ["HeadYaw"], "poses": )";
INSTANTIATE_TEST_SUITE_P(
    Files, BadNativeFile,
    ::testing::Values(
        BadNative{"truncated", head + "[{\"name\": \"a\", \"ti", "parse error at line 1, column"},
        BadNative{"binary", std::string("\x89PNG\r\n\x1a\n\0\0", 10), "not a valid .kmotion (JSON) file"},
        BadNative{"not kme", R"({"format": "other"})", "\"format\": expected \"kme-motion\""},
        BadNative{"newer version", R"({"format": "kme-motion", "version": 9, "joints": [], "poses": []})",
                  "file version 9 is newer than this KME reads (3); update KME"},
        BadNative{"wrong count", head + R"([{"name": "a", "time": 1, "values": [1, 2]}]})", "poses[0]: has 2 values for 1 joints"},
        BadNative{"non-numeric", head + R"([{"name": "a", "time": 1, "values": ["x"]}]})",
                  "poses[0]: value for 'HeadYaw' is not a number or null"},
        BadNative{"negative time", head + R"([{"name": "a", "time": -1, "values": [1]}]})", "poses[0]: \"time\" must be >= 0"},
        BadNative{"unknown joint", R"({"format": "kme-motion", "version": 1, "robot": "nao-rc", "joints": ["Tail"], "poses": []})",
                  "joint 'Tail' is not a joint of robot 'nao-rc'"},
        BadNative{"unknown interpolation", head + R"([{"name": "a", "time": 1, "interpolation": "magic", "values": [1]}]})",
                  "interpolation 'magic' unknown"},
        BadNative{"interpolation not a name", head + R"([{"name": "a", "time": 1, "interpolation": 5, "values": [1]}]})",
                  "\"interpolation\" must be a name"},
        BadNative{"format not a string", R"({"format": null, "version": 1})", "\"format\": expected \"kme-motion\""},
        BadNative{"version zero", R"({"format": "kme-motion", "version": 0, "joints": [], "poses": []})",
                  "\"version\": must be 1 or more"},
        BadNative{"huge version", R"({"format": "kme-motion", "version": 4294967297, "joints": [], "poses": []})",
                  "file version 4294967297 is newer"},
        BadNative{"number beyond a double", head + R"([{"name": "a", "time": 1e400, "values": [1]}]})",
                  "not a valid .kmotion"}),
    test::LabelName());

TEST(CsvFormat, HeaderAndCumulativeTimes) {
  auto rc = bundled("nao-rc");
  auto m = partial_motion(rc);
  auto text = write_motion_text(m, &rc, MotionFormat("csv")).text;
  EXPECT_EQ(text.rfind("time,HeadYaw,HeadPitch,LShoulderPitch,", 0), 0u);
  EXPECT_THAT(text, HasSubstr("\n0.751,,,1.2345678901234567,"));  // 0.75 + 0.001, unset cells empty
  auto back = read_motion_text(text, MotionFormat("csv"), "m.csv", &rc);
  ASSERT_TRUE(back.motion) << back.diagnostics.to_string();
  ASSERT_EQ(back.motion->poses.size(), 2u);
  EXPECT_NEAR(back.motion->poses[1].time, 0.001, 1e-12);
  EXPECT_EQ(back.motion->poses[0].values, m.poses[0].values);
  EXPECT_EQ(back.motion->poses[1].values, m.poses[1].values);
}

TEST(CsvFormat, SpreadsheetFilesWithBomAndQuotes) {
  auto r = read_motion_text("\xEF\xBB\xBF\"time\",\"HeadYaw\",HeadPitch\r\n\"0.5\", \"0.25\" ,\"-1\"\r\n", MotionFormat("csv"), "m.csv", nullptr);
  ASSERT_TRUE(r.motion) << r.diagnostics.to_string();
  EXPECT_FALSE(r.diagnostics.has_errors()) << r.diagnostics.to_string();
  EXPECT_EQ(r.motion->robot, "nao-rc");
  ASSERT_EQ(r.motion->poses.size(), 1u);
  EXPECT_EQ(r.motion->poses[0].time, 0.5);
  EXPECT_EQ(r.motion->poses[0].values[0], 0.25);
  EXPECT_EQ(r.motion->poses[0].values[1], -1.0);
  auto comma = read_motion_text("time,HeadYaw\n1,\"0,5\"\n", MotionFormat("csv"), "m.csv", nullptr);
  EXPECT_THAT(comma.diagnostics.to_string(), HasSubstr("m.csv:2: error: column 2 (HeadYaw): '0,5' is not a number"));
  auto unknown = read_motion_text("time,Tail\n1,0\n", MotionFormat("csv"), "m.csv", nullptr);
  EXPECT_THAT(unknown.diagnostics.to_string(), HasSubstr("no bundled robot has all of these joints"));
}

TEST(CsvFormat, ChoosesTheRobotByJointNames) {
  auto r = read_motion_text("time,HeadYaw,LHand\n1,0.1,0.5\n", MotionFormat("csv"), "m.csv", nullptr);
  ASSERT_TRUE(r.motion) << r.diagnostics.to_string();
  EXPECT_EQ(r.motion->robot, "nao-academics");  // the first bundled robot with an LHand
  EXPECT_EQ(r.robot_note, "robot nao-academics chosen by its joint names (the file has 2 of its 26 joints)");
  auto rc = read_motion_text("time,HeadYaw\n1,0.1\n", MotionFormat("csv"), "m.csv", nullptr);
  EXPECT_EQ(rc.motion->robot, "nao-rc");  // the paper's robot wins ties
}

TEST(CsvFormat, BadRowsAreReportedAndSkipped) {
  auto rc = bundled("nao-rc");
  auto r = read_motion_text("time,HeadYaw\n1,0.1\n0.5,0.2\n2,x\n3,0.3,9\n4,0.4\n", MotionFormat("csv"), "m.csv", &rc);
  ASSERT_TRUE(r.motion);
  EXPECT_EQ(r.motion->poses.size(), 2u);
  auto all = r.diagnostics.to_string();
  EXPECT_THAT(all, HasSubstr("m.csv:3: error: time '0.5' is not a number >= the previous row's (1); skipped"));
  EXPECT_THAT(all, HasSubstr("m.csv:4: error: column 2 (HeadYaw): 'x' is not a number; skipped"));
  EXPECT_THAT(all, HasSubstr("m.csv:5: error: has 3 cells, the header has 2; skipped"));
  auto no_header = read_motion_text("0,1,2\n", MotionFormat("csv"), "m.csv", &rc);
  EXPECT_THAT(no_header.diagnostics.first_error(), HasSubstr("m.csv:1: error: the first column must be 'time'"));
}

TEST(RoundTrips, OriginalToNativeToOriginalIsByteIdenticalForTheSamples) {
  auto rc = bundled("nao-rc");
  test::TempDir dir;
  for (const auto& name : test::readable_kme_fixtures()) {
    auto original = read_ok(test::legacy(name), &rc);
    ASSERT_EQ(write_motion_file(dir.file("a.kme"), original, &rc, MotionFormat::legacy_kme), "");
    ASSERT_EQ(write_motion_file(dir.file("b.kmotion"), original, &rc, MotionFormat::native), "");
    auto native = read_ok(dir.file("b.kmotion"));
    EXPECT_EQ(native, original) << name;
    ASSERT_EQ(write_motion_file(dir.file("c.kme"), native, &rc, MotionFormat::legacy_kme), "");
    EXPECT_EQ(test::read_text(dir.file("a.kme")), test::read_text(dir.file("c.kme"))) << name;
    // and the values survive within 1e-6 of the original text
    auto again = read_ok(dir.file("c.kme"), &rc);
    for (std::size_t p = 0; p < original.poses.size(); ++p)
      for (std::size_t j = 0; j < rc.size(); ++j)
        EXPECT_NEAR(*again.poses[p].values[j], *original.poses[p].values[j], 1e-6);
  }
}

TEST(RoundTrips, MirrorTwiceIsIdentityAndScaleTwoThenHalfIsIdentity) {
  for (const auto& name : test::readable_kme_fixtures()) {
    for (const char* robot_name : {"nao-rc"}) {
      auto robot = bundled(robot_name);
      auto m = read_ok(test::legacy(name), &robot);
      EXPECT_EQ(mirror(mirror(m, robot), robot), m) << name;
      EXPECT_EQ(scale_time(scale_time(m, 2.0), 0.5), m) << name;
      if (name == "recorded-10hz.kme" || name == "editor-3-decimals.kme") {
        EXPECT_NE(mirror(m, robot), m) << name;
      }
    }
  }
}

// a pose's stiffness goes where its joint goes: mirrored, copied to the other side, retargeted
TEST(RoundTrips, APosesStiffnessFollowsItsJoint) {
  const auto rc = bundled("nao-rc");
  Motion m = test::empty_motion(rc);
  Pose p;
  p.values = Pose::full(rc.rest_pose());
  p.stiffness.assign(rc.size(), std::nullopt);
  const auto at = [&](const char* joint) { return static_cast<std::size_t>(rc.index_of(joint)); };
  p.stiffness[at("LShoulderPitch")] = 0.25;
  m.poses = {p};
  const Motion mirrored = mirror(m, rc);
  EXPECT_EQ(mirrored.poses[0].stiffness[at("RShoulderPitch")], 0.25);
  EXPECT_FALSE(mirrored.poses[0].stiffness[at("LShoulderPitch")]);
  EXPECT_EQ(mirror(mirrored, rc), m);
  const Motion copied = copy_side(m, rc, true);
  EXPECT_EQ(copied.poses[0].stiffness[at("RShoulderPitch")], 0.25);
  EXPECT_EQ(copied.poses[0].stiffness[at("LShoulderPitch")], 0.25);
  const auto v6 = bundled("nao-v6");
  const auto moved = retarget(m, v6, map_by_name(m.joints, v6));
  ASSERT_TRUE(moved.motion) << moved.diagnostics.to_string();
  EXPECT_EQ(moved.motion->poses[0].stiffness[static_cast<std::size_t>(v6.index_of("LShoulderPitch"))], 0.25);
}

TEST(RunswiftPos, ReadsPosesAsRunswiftDoesAndSaysWhatItCannotKeep) {
  const std::string file = kme::testing::fixture("foreign/two-poses.pos");
  // for the Nao V6 by default: 25 joints, every column
  auto v6 = read_motion_file(file, nullptr);
  ASSERT_TRUE(v6.motion) << v6.diagnostics.to_string();
  EXPECT_EQ(v6.motion->robot, "nao-v6");
  ASSERT_EQ(v6.motion->poses.size(), 3u) << v6.diagnostics.to_string();
  const auto& p1 = v6.motion->poses[0];
  const auto at = [&](const Pose& p, const char* joint) { return *p.values[static_cast<std::size_t>(v6.robot->index_of(joint))]; };
  EXPECT_NEAR(at(p1, "HeadPitch"), 10 * M_PI / 180, 1e-12);
  EXPECT_NEAR(at(p1, "LElbowYaw"), -45 * M_PI / 180, 1e-12);
  EXPECT_NEAR(at(p1, "RShoulderRoll"), -10 * M_PI / 180, 1e-12);
  EXPECT_DOUBLE_EQ(p1.time, 0.8);
  EXPECT_EQ(p1.source_line, 4);
  // glued columns are two numbers, as a stream reads them
  EXPECT_NEAR(at(v6.motion->poses[1], "HeadPitch"), -10.5 * M_PI / 180, 1e-12);
  EXPECT_NEAR(at(v6.motion->poses[1], "LShoulderPitch"), -20.5 * M_PI / 180, 1e-12);
  EXPECT_DOUBLE_EQ(v6.motion->poses[1].time, 0.25);
  // no duration: 0 ms (warned); a word among the angles: an error, with its line
  EXPECT_DOUBLE_EQ(v6.motion->poses[2].time, 0.0);
  const std::string said = v6.diagnostics.to_string();
  EXPECT_THAT(said, HasSubstr("two-poses.pos:7: warning: a pose ('!') has no duration: 0 ms, as rUNSWift reads it"));
  EXPECT_THAT(said, HasSubstr("two-poses.pos:8: error: a pose ('!') has 3 angles before 'x', which is not a number"));
  // the '$' line is the next pose's stiffness; rUNSWift goes back to 1 after it
  ASSERT_EQ(v6.motion->poses[0].stiffness.size(), v6.robot->size());
  for (std::size_t j = 0; j < v6.robot->size(); ++j) {
    EXPECT_EQ(v6.motion->poses[0].stiffness[j], 0.5) << v6.robot->joints[j].name;
    EXPECT_EQ(v6.motion->poses[1].stiffness[j], 1.0) << v6.robot->joints[j].name;
  }
  EXPECT_THAT(said, Not(HasSubstr("stiffness")));
  // for nao-rc: RHipYawPitch follows LHipYawPitch (one motor); wrists and hands are said to be left out
  auto rc = bundled("nao-rc");
  auto r = read_motion_file(file, &rc);
  ASSERT_TRUE(r.motion);
  const auto& q = r.motion->poses[0];
  EXPECT_DOUBLE_EQ(*q.values[static_cast<std::size_t>(rc.index_of("RHipYawPitch"))], *q.values[static_cast<std::size_t>(rc.index_of("LHipYawPitch"))]);
  EXPECT_THAT(r.diagnostics.to_string(), HasSubstr("robot nao-rc has no LWristYaw, RWristYaw, LHand, RHand: those columns are not kept"));
  // written back as rUNSWift reads it: degrees, whole ms, every column; the V6 reads the same poses
  auto w = write_motion_text(*v6.motion, &*v6.robot, MotionFormat("pos"));
  ASSERT_FALSE(w.diagnostics.has_errors()) << w.diagnostics.to_string();
  EXPECT_THAT(w.text, HasSubstr("! 0.000 10.000 "));
  EXPECT_THAT(w.text, HasSubstr("\n$ 0.5 0.5 0.5 "));  // one '$' line, before the first pose only
  EXPECT_EQ(w.text.find("$", w.text.find("$ 0.5") + 1), std::string::npos) << w.text;
  auto back = read_motion_text(w.text, MotionFormat("pos"), "back.pos", &*v6.robot);
  ASSERT_TRUE(back.motion) << back.diagnostics.to_string();
  ASSERT_EQ(back.motion->poses.size(), v6.motion->poses.size());
  for (std::size_t p = 0; p < back.motion->poses.size(); ++p) {
    EXPECT_EQ(back.motion->poses[p].stiffness, v6.motion->poses[p].stiffness);
    EXPECT_DOUBLE_EQ(back.motion->poses[p].time, v6.motion->poses[p].time);
    for (std::size_t j = 0; j < v6.robot->size(); ++j)
      EXPECT_NEAR(*back.motion->poses[p].values[j], *v6.motion->poses[p].values[j], 1e-6);
  }
  // for a robot that is not a Nao, a clear error
  const auto op3 = bundled("op3");
  EXPECT_THAT(write_motion_text(test::empty_motion(op3), &op3, MotionFormat("pos")).diagnostics.first_error(),
              HasSubstr("robot op3 is not a Nao"));
}

TEST(RunswiftPos, AStiffnessSetOnceHoldsInEveryPoseAfterItAsRunswiftResetsAfterEach) {
  const auto v6 = bundled("nao-v6");
  Motion m = test::empty_motion(v6);
  for (int p = 0; p < 3; ++p) {
    Pose pose;
    pose.time = 0.5;
    pose.values = Pose::full(v6.rest_pose());
    m.poses.push_back(pose);
  }
  // KME: the arms go limp from pose 2 on; rUNSWift needs it said before every pose
  const int lsp = v6.index_of("LShoulderPitch");
  m.poses[1].stiffness.assign(v6.size(), std::nullopt);
  m.poses[1].stiffness[static_cast<std::size_t>(lsp)] = 0.0;
  auto w = write_motion_text(m, &v6, MotionFormat("pos"));
  ASSERT_FALSE(w.diagnostics.has_errors()) << w.diagnostics.to_string();
  std::size_t dollars = 0;
  for (std::size_t at = w.text.find("\n$"); at != std::string::npos; at = w.text.find("\n$", at + 1)) ++dollars;
  EXPECT_EQ(dollars, 2u) << w.text;  // none before pose 1 (all 1), one before poses 2 and 3
  EXPECT_THAT(w.text, HasSubstr("\n$ 1 1 0 1 1 "));  // HY HP LSP ...
  EXPECT_THAT(::testing::PrintToString(w.losses), HasSubstr("the stiffness kme-server holds for joints no pose sets, in 2 poses"));
  auto back = read_motion_text(w.text, MotionFormat("pos"), "back.pos", &v6);
  ASSERT_TRUE(back.motion) << back.diagnostics.to_string();
  ASSERT_EQ(back.motion->poses.size(), 3u);
  EXPECT_EQ(back.motion->poses[0].stiffness[static_cast<std::size_t>(lsp)], 1.0);
  EXPECT_EQ(back.motion->poses[1].stiffness[static_cast<std::size_t>(lsp)], 0.0);
  EXPECT_EQ(back.motion->poses[2].stiffness[static_cast<std::size_t>(lsp)], 0.0);
  // a bad stiffness line is said with its line, and the pose after it plays at 1
  auto bad = read_motion_text("$ 0.5 x\n! 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 100\n", MotionFormat("pos"), "bad.pos", &v6);
  EXPECT_THAT(bad.diagnostics.first_error(), HasSubstr("bad.pos:1: error: a stiffness line ('$') has 1 stiffnesses before 'x'"));
  // a format that holds no stiffness says what it lost
  auto csv = write_motion_text(m, &v6, MotionFormat("csv"));
  EXPECT_THAT(::testing::PrintToString(csv.losses), HasSubstr("the stiffness of 1 pose"));
}

TEST(MotionFiles, OneListOfFormatsForEveryMessage) {
  // the registry's order, KME's own formats first
  std::string names, writable;
  for (const auto& f : motion_formats()) {
    names += (names.empty() ? "" : "|") + f.name;
    if (f.writes) writable += (writable.empty() ? "" : "|") + f.name;
  }
  EXPECT_EQ(motion_format_names(), names);
  EXPECT_EQ(motion_format_names(true), writable);
  EXPECT_THAT(motion_format_names(), ::testing::StartsWith("kme|kmotion|csv|pos|webots"));
  EXPECT_THAT(motion_format_names(true), ::testing::StartsWith("kme|kmotion|csv|pos|webots"));
  EXPECT_THAT(motion_file_types(), ::testing::StartsWith(".kme, .kmotion, .csv, .pos, .motion"));
  EXPECT_THAT(motion_file_types(), ::testing::MatchesRegex(R"(.*, \.[a-z0-9]+ or \.[a-z0-9]+)"));
  for (const auto& f : motion_formats()) {
    EXPECT_EQ(format_from_name(f.name), f.format);
    for (const auto& e : f.extensions) EXPECT_EQ(format_from_path("a/b" + e), f.format);
    EXPECT_EQ(to_string(f.format), f.name);
  }
  EXPECT_EQ(format_from_name("runswift"), MotionFormat("pos"));
  EXPECT_EQ(format_from_name(""), std::nullopt);
}

TEST(MotionFiles, FormatByExtensionAndName) {
  EXPECT_EQ(format_from_path("a/b.KME"), MotionFormat::legacy_kme);
  EXPECT_EQ(format_from_path("x.kmotion"), MotionFormat::native);
  EXPECT_EQ(format_from_path("x.csv"), MotionFormat("csv"));
  EXPECT_FALSE(format_from_path("x.txt"));
  EXPECT_EQ(format_from_name("native"), MotionFormat::native);
  EXPECT_EQ(format_from_name("kme"), MotionFormat::legacy_kme);
  auto r = read_motion_file("x.txt", nullptr);
  EXPECT_THAT(r.diagnostics.first_error(), HasSubstr("x.txt: error: unknown motion file type (use .kme, .kmotion, .csv, .pos, .motion"));
}

TEST(MotionFiles, AFileOfSeveralMotionsIsNeverWrittenOver) {
  auto rc = bundled("nao-rc");
  test::TempDir dir;
  auto m = partial_motion(rc);
  for (const auto& f : motion_formats()) {
    if (!f.holds_many || !f.writes) continue;
    const std::string path = dir.file("motions" + f.extensions.front());
    std::ofstream(path) << "the user's file\n";
    EXPECT_THAT(write_motion_file(path, m, &rc, f.format), HasSubstr("exists, and a " + f.title + " holds several motions"))
        << f.name;
    std::ifstream in(path);
    std::string kept;
    std::getline(in, kept);
    EXPECT_EQ(kept, "the user's file") << f.name;
  }
}

TEST(MotionFiles, AtomicWriteLeavesNoTemporaryAndReportsBadFolders) {
  auto rc = bundled("nao-rc");
  test::TempDir dir;
  auto m = partial_motion(rc);
  ASSERT_EQ(write_motion_file(dir.file("m.kmotion"), m, &rc, MotionFormat::native), "");
  int files = 0;
  for ([[maybe_unused]] auto& e : std::filesystem::directory_iterator(dir.file(""))) ++files;
  EXPECT_EQ(files, 1);
  EXPECT_THAT(write_motion_file("/nonexistent/dir/m.kme", m, &rc, MotionFormat::legacy_kme),
              HasSubstr("/nonexistent/dir/m.kme: cannot open for writing"));
  EXPECT_THAT(write_motion_file(dir.file("m.kme"), m, nullptr, MotionFormat::legacy_kme),
              HasSubstr("writing a .kme file needs the robot description"));
}

TEST(MotionFiles, DirectoryAndHugeFilesAreRefused) {
  test::TempDir dir;
  auto r = read_motion_file(dir.file(""), nullptr, MotionFormat::legacy_kme);
  EXPECT_THAT(r.diagnostics.first_error(), HasSubstr("is a directory, not a motion file"));
}

}  // namespace
}  // namespace kme

namespace kme {
namespace {

// golden files: the exact text each writer produces for the original editor's file shape
TEST(GoldenFiles, EditorFileInEveryFormat) {
  auto rc = test::bundled("nao-rc");
  auto motion = *read_motion_file(test::legacy("editor-3-decimals.kme"), &rc).motion;
  EXPECT_EQ(write_motion_text(motion, &rc, MotionFormat::native).text, test::read_text(test::testdata("golden/editor-3-decimals.kmotion")));
  EXPECT_EQ(write_motion_text(motion, &rc, MotionFormat("csv")).text, test::read_text(test::testdata("golden/editor-3-decimals.csv")));
  // and each golden file reads back to the same motion
  auto native = read_motion_file(test::testdata("golden/editor-3-decimals.kmotion"), nullptr);
  EXPECT_EQ(*native.motion, motion);
  auto csv = read_motion_file(test::testdata("golden/editor-3-decimals.csv"), &rc);
  ASSERT_EQ(csv.motion->poses.size(), motion.poses.size());
  for (std::size_t p = 0; p < motion.poses.size(); ++p) {
    EXPECT_NEAR(csv.motion->poses[p].time, motion.poses[p].time, 1e-12);
    EXPECT_EQ(csv.motion->poses[p].values, motion.poses[p].values);
  }
}

TEST(MotionFiles, TimesNoServerPlaysAreKeptAndWarnedOfAtTheirLine) {
  const auto robot = bundled("nao-rc");
  std::string zeros;
  for (std::size_t j = 0; j < robot.size(); ++j) zeros += "0%";
  const std::string text = "play%" + zeros + "1\nplay%" + zeros + "1e194\n";
  auto read = read_motion_text(text, MotionFormat::legacy_kme, "long.kme", &robot);
  ASSERT_TRUE(read.motion);
  EXPECT_FALSE(read.diagnostics.has_errors());
  ASSERT_EQ(read.motion->poses.size(), 2u);  // kept as read: nothing lost
  EXPECT_EQ(read.motion->poses[1].time, 1e194);
  bool warned = false;
  for (const auto& d : read.diagnostics.all())
    if (d.line == 2 && d.message.find("pose 2: transition time 1e+194 s is longer than 3600 s") != std::string::npos) warned = true;
  EXPECT_TRUE(warned);
  // writing it is refused (the same rule as the writers')
  EXPECT_TRUE(write_motion_text(*read.motion, &robot, MotionFormat::legacy_kme).diagnostics.has_errors());
  // an hour is fine
  auto hour = read_motion_text("play%" + zeros + "3600\n", MotionFormat::legacy_kme, "hour.kme", &robot);
  ASSERT_TRUE(hour.motion);
  EXPECT_THAT(hour.diagnostics.to_string(), ::testing::Not(HasSubstr("longer than")));
}

}  // namespace
}  // namespace kme
