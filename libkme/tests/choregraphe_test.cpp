// Choregraphe motions: the Python export (bezier and simplified) and the timeline (.xar, .anim,
// .qianim), read as ALMotion and libqicore's timeline play them (docs/formats.md "Choregraphe").
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "kme/formats/format_registry.hpp"
#include "kme/formats/motion_file.hpp"
#include "kme/formats/write_loss.hpp"
#include "kme/interpolation/bezier.hpp"
#include "kme/interpolation/joint_limits.hpp"
#include "kme/interpolation/trajectory.hpp"
#include "kme/testing/fixtures.hpp"
#include "test_util.hpp"

namespace kme {
namespace {

using test::bundled;
using ::testing::HasSubstr;

const MotionFormat python("choregraphe-py");
const MotionFormat timeline("choregraphe");
const MotionFormat qianim("qianim");
constexpr double deg = std::numbers::pi / 180.0;

std::size_t index(const MotionReadResult& r, const char* joint) {
  const int j = r.robot->index_of(joint);
  EXPECT_GE(j, 0) << joint;
  return static_cast<std::size_t>(j);
}
std::optional<double> at(const MotionReadResult& r, std::size_t pose, const char* joint) {
  return r.motion->poses[pose].values[index(r, joint)];
}
JointHandles handles(const MotionReadResult& r, std::size_t pose, const char* joint) {
  const auto& h = r.motion->poses[pose].handles[index(r, joint)];
  EXPECT_TRUE(h) << joint << " in pose " << pose + 1;
  return h.value_or(JointHandles{});
}
void expect_handle(const Handle& h, double dt, double dvalue, double tolerance = 1e-9) {
  EXPECT_NEAR(h.dt, dt, tolerance);
  EXPECT_NEAR(h.dvalue, dvalue, tolerance);
}

// one joint's curve as ALMotion plays it: the Bezier of its own keys, time in s from the start
struct Curve {
  std::vector<double> times, values;
  std::vector<JointHandles> handles;
  double operator()(double t) const {
    std::size_t s = 1;
    while (s + 1 < times.size() && t > times[s]) ++s;
    const double span = times[s] - times[s - 1];
    double h[kernel::Bezier::size];
    kernel::Bezier::normalize(span, handles[s - 1].out.dt, handles[s - 1].out.dvalue, handles[s].in.dt,
                              handles[s].in.dvalue, h);
    return kernel::Bezier::value(values[s - 1], values[s], h, std::clamp((t - times[s - 1]) / span, 0.0, 1.0));
  }
};

MotionReadResult read(const std::string& text, MotionFormat format, const RobotDescription* robot = nullptr,
                      const std::string& motion = "") {
  MotionReadOptions options;
  options.motion = motion;
  return read_motion_text(text, format, "m", robot, options);
}

// a Python export of the joints given as (name, times, keys) lines
std::string export_of(const std::vector<std::array<std::string, 3>>& joints) {
  std::string text = "# Choregraphe bezier export in Python.\nnames = list()\ntimes = list()\nkeys = list()\n";
  for (const auto& [name, times, keys] : joints)
    text += "names.append(\"" + name + "\")\ntimes.append(" + times + ")\nkeys.append(" + keys + ")\n";
  return text;
}

// ---- the Python export ---------------------------------------------------------------------

TEST(ChoregraphePython, KeysPerJointBecomePosesAtTheUnionOfTheirTimes) {
  auto r = read_motion_file(kme::testing::fixture("foreign/wave-bezier.py"), nullptr);
  ASSERT_TRUE(r.motion) << r.diagnostics.to_string();
  EXPECT_FALSE(r.diagnostics.has_errors()) << r.diagnostics.to_string();
  // the robot by the joints' names: a Nao with hands (nao-rc has none)
  ASSERT_TRUE(r.robot);
  EXPECT_EQ(r.choice, RobotChoice::joint_names);
  EXPECT_EQ(r.robot_note, "the joints of its names.append lines");
  EXPECT_GE(r.robot->index_of("LHand"), 0);
  // keys at 0.4, 1.2, 2.0 (three joints) and 0.8, 1.6 (RShoulderPitch): five poses 0.4 s apart,
  // the first 0.4 s from where the robot is
  const auto& p = r.motion->poses;
  ASSERT_EQ(p.size(), 5u);
  for (const auto& pose : p) {
    EXPECT_NEAR(pose.time, 0.4, 1e-12);
    EXPECT_EQ(pose.interpolation, Interpolation::bezier);
  }
  EXPECT_EQ(p[0].name, "pose 1");
  EXPECT_EQ(p[0].source_line, 10);  // the first keys.append with a key there
  // values at a joint's own keys are the file's, handles too where no cut is next to them
  EXPECT_DOUBLE_EQ(*at(r, 2, "HeadYaw"), 0.5);
  EXPECT_DOUBLE_EQ(*at(r, 4, "LShoulderPitch"), 0.2);
  EXPECT_DOUBLE_EQ(*at(r, 1, "RShoulderPitch"), 1.05);
  expect_handle(handles(r, 1, "RShoulderPitch").in, -0.13333, -0.05);
  expect_handle(handles(r, 0, "HeadYaw").in, -0.13333, 0.0);
  expect_handle(handles(r, 2, "LHand").in, -0.4, 0.0);
  // between two of its keys a joint is on its own curve, cut where the others have keys
  EXPECT_NEAR(*at(r, 1, "HeadYaw"), 0.25, 1e-4);  // half way of a symmetric ease 0 -> 0.5
  EXPECT_NEAR(*at(r, 1, "LShoulderPitch"), 1.10625, 1e-4);
  EXPECT_NEAR(*at(r, 2, "RShoulderPitch"), 1.2625, 1e-4);
  EXPECT_NEAR(*at(r, 3, "LHand"), 0.55, 1e-4);
  expect_handle(handles(r, 0, "HeadYaw").out, 0.4 / 3, 0.0, 1e-5);  // the piece's: a third of 0.4 s
  // before its first key a joint is unset (KME holds it; said), after its last too (it holds)
  EXPECT_FALSE(at(r, 0, "LHand"));
  EXPECT_FALSE(at(r, 1, "LHand"));
  EXPECT_THAT(r.diagnostics.to_string(),
              HasSubstr("wave-bezier.py:22: warning: 1 joint has a first key after the first pose (LHand at 1.2 s)"));
  // one motor for both HipYawPitch joints: the robot's RHipYawPitch gets LHipYawPitch's keys
  EXPECT_NEAR(*at(r, 1, "LHipYawPitch"), -0.115625, 1e-4);
  EXPECT_EQ(at(r, 1, "RHipYawPitch"), at(r, 1, "LHipYawPitch"));
  EXPECT_EQ(r.diagnostics.warning_count(), 1u) << r.diagnostics.to_string();
}

TEST(ChoregraphePython, KmePlaysEachJointsCurveAsAlmotionDoes) {
  auto r = read_motion_file(kme::testing::fixture("foreign/wave-bezier.py"), nullptr);
  ASSERT_TRUE(r.motion && r.robot) << r.diagnostics.to_string();
  // the file's own keys of two joints
  const Curve lsp{{0.4, 1.2, 2.0},
                  {1.5, 0.6, 0.2},
                  {{{-0.13333, 0}, {0.26667, 0}}, {{-0.26667, 0.15}, {0.26667, -0.15}}, {{-0.26667, 0}, {0, 0}}}};
  const Curve hip{{0.4, 2.0}, {-0.1, -0.2}, {{{-0.13333, 0}, {0.53333, 0}}, {{-0.53333, 0}, {0, 0}}}};
  const Trajectory played = resolve(*r.motion, joint_limits(*r.robot));
  for (std::size_t s = 0; s < played.segments(); ++s) EXPECT_FALSE(played.segment(s).stretched()) << s;
  std::vector<double> row(r.robot->size());
  const auto j_lsp = index(r, "LShoulderPitch"), j_hip = index(r, "LHipYawPitch");
  // without a start pose the play starts at the first pose, 0.4 s into the file's time
  for (double t = 0.4; t <= 2.0; t += 0.01) {
    played.value(t - 0.4, row);
    EXPECT_NEAR(row[j_lsp], lsp(t), 1e-9) << t;
    EXPECT_NEAR(row[j_hip], hip(t), 1e-9) << t;
  }
}

TEST(ChoregraphePython, TheSimplifiedExportGetsChoregraphesAutomaticHandles) {
  auto r = read_motion_file(kme::testing::fixture("foreign/wave-simplified.py"), nullptr);
  ASSERT_TRUE(r.motion) << r.diagnostics.to_string();
  EXPECT_EQ(r.diagnostics.count(), 0u) << r.diagnostics.to_string();
  EXPECT_EQ(r.robot->name, "nao-rc");  // no hands: the robot of the paper
  const auto& p = r.motion->poses;
  ASSERT_EQ(p.size(), 5u);
  // bezier_auto: a third of the gap, sloped as the neighbours lie, cut not to overshoot the
  // nearer one (1.05 is 0.05 above 1.0: the in handle drops exactly 0.05)
  expect_handle(handles(r, 1, "RShoulderPitch").in, -0.4 / 3, -0.05);
  // the first key: flat, no handle towards the start (libqicore's rule)
  expect_handle(handles(r, 0, "RShoulderPitch").in, 0.0, 0.0);
  expect_handle(handles(r, 0, "RShoulderPitch").out, 0.4 / 3, 0.0);
  // a turn (2.0 between 1.05 and 1.5) is flat, and so is the piece next to it (cut at 1.2 s)
  expect_handle(handles(r, 3, "RShoulderPitch").in, -0.4 / 3, 0.0);
  EXPECT_NEAR(*at(r, 1, "LShoulderPitch"), 1.33125, 1e-4);
}

TEST(ChoregraphePython, TheRobotGivenKeepsWhatItHasAndSaysWhatNot) {
  const auto rc = bundled("nao-rc");
  auto r = read_motion_file(kme::testing::fixture("foreign/wave-bezier.py"), &rc);
  ASSERT_TRUE(r.motion) << r.diagnostics.to_string();
  EXPECT_EQ(r.choice, RobotChoice::given);
  EXPECT_EQ(r.motion->joints, rc.joint_names());
  EXPECT_THAT(r.diagnostics.to_string(), HasSubstr("robot nao-rc has no LHand: that joint is not kept"));
  EXPECT_EQ(at(r, 0, "RHipYawPitch"), at(r, 0, "LHipYawPitch"));
  // a robot with one HipYawPitch motor takes a file's RHipYawPitch as it
  const auto v6 = bundled("nao-v6");
  auto right = read(export_of({{"RHipYawPitch", "[1.0]", "[-0.3]"}, {"HeadYaw", "[1.0]", "[0.1]"}}), python, &v6);
  ASSERT_TRUE(right.motion) << right.diagnostics.to_string();
  EXPECT_DOUBLE_EQ(*at(right, 0, "LHipYawPitch"), -0.3);
  EXPECT_EQ(right.diagnostics.count(), 0u) << right.diagnostics.to_string();
  // both, differing: said, LHipYawPitch's plays
  auto both = read(export_of({{"LHipYawPitch", "[1.0]", "[-0.3]"}, {"RHipYawPitch", "[1.0]", "[-0.2]"}}), python, &rc);
  EXPECT_THAT(both.diagnostics.to_string(),
              HasSubstr("m:8: warning: RHipYawPitch's keys differ from LHipYawPitch's (line 5)"));
  // joints no bundled robot has
  auto wheels = read(export_of({{"WheelFL", "[1.0]", "[0.5]"}}), python);
  EXPECT_THAT(wheels.diagnostics.first_error(),
              HasSubstr("m:5: error: no bundled robot has the joints of this motion (WheelFL); say --robot"));
}

TEST(ChoregraphePython, CourseFilesWrappedInAFunctionAndStatementsOverSeveralLinesRead) {
  const std::string text =
      "def hello():\n"
      "    # Choregraphe bezier export in Python.\n"
      "    names = list()\n    times = list()\n    keys = list()\n\n"
      "    names.append('HeadYaw')  # a comment\n"
      "    times.append([0.5,\n                  1.0,])\n"
      "    keys.append([[0.1, [3, -0.16667, 0.0], [3, 0.16667, 0.0]],\n"
      "                 [0.2, [3, -0.16667, 0.0], [3, 0.0, 0.0]]])\n"
      "    return names, times, keys\n";
  auto r = read(text, python);
  ASSERT_TRUE(r.motion) << r.diagnostics.to_string();
  EXPECT_EQ(r.diagnostics.count(), 0u) << r.diagnostics.to_string();
  ASSERT_EQ(r.motion->poses.size(), 2u);
  EXPECT_DOUBLE_EQ(r.motion->poses[1].time, 0.5);
  EXPECT_DOUBLE_EQ(*at(r, 1, "HeadYaw"), 0.2);
  EXPECT_EQ(r.motion->poses[1].source_line, 10);
}

TEST(ChoregraphePython, EachFaultIsSaidWithItsLineAndWhatToDo) {
  const auto rc = bundled("nao-rc");
  struct Case {
    std::string text, expected;
  };
  const std::string head = "names = list()\ntimes = list()\nkeys = list()\n";
  for (const auto& [text, expected] : std::vector<Case>{
           {"", "m: error: no names.append(\"JOINT\") lines: is this a Choregraphe Python export?"},
           {"import os\nprint('hello')\n", "no names.append(\"JOINT\") lines"},
           {head + "names.append(\"HeadYaw\")\nnames.append(\"HeadPitch\")\ntimes.append([1.0])\ntimes.append([1.0])\n"
                   "keys.append([0.1])\n",
            "m:5: error: 2 names, 2 times and 1 keys lists: each joint needs one names.append, one times.append and "
            "one keys.append, and joint 2 lacks one"},
           {head + "names.append(\"HeadYaw\")\ntimes.append([1.0, 2.0])\nkeys.append([0.1])\n",
            "m:6: error: HeadYaw (names.append at line 4): 2 times (line 5) and 1 keys; each key needs its time; joint "
            "skipped"},
           {head + "names.append(\"HeadYaw\")\ntimes.append([1.0, 0.5])\nkeys.append([0.1, 0.2])\n",
            "m:5: error: HeadYaw (names.append at line 4): key 2: time 0.5 s is not after the one before (1 s)"},
           {head + "names.append(\"HeadYaw\")\ntimes.append([-1.0])\nkeys.append([0.1])\n",
            "key 1: time -1 s is not a time from the start"},
           {head + "names.append(\"HeadYaw\")\ntimes.append([1.0])\nkeys.append([abc])\n",
            "m:6: error: keys.append: expected an angle or a key [angle, [type, dtime, dangle], [type, dtime, dangle]] "
            "at column 14 ('abc])'); this joint is skipped"},
           {head + "names.append(\"HeadYaw\")\ntimes.append([1.0])\nkeys.append([nan])\n",
            "m:6: error: keys.append: expected an angle"},
           {head + "names.append(\"HeadYaw\")\ntimes.append([1.0])\nkeys.append([1e999])\n",
            "m:6: error: HeadYaw (names.append at line 4): key 1: an angle or handle is not a number of at most 1e6"},
           {head + "names.append(\"HeadYaw\")\ntimes.append([1.0])\nkeys.append([[0.1, [3, 0.1], [3, 0, 0]]])\n",
            "m:6: error: keys.append: expected a handle [type, dtime, dangle] at column 27 ('], [3, 0, 0]...')"},
           {head + "names.append(HeadYaw)\n", "m:4: error: names.append: expected a joint name in quotes"},
           {head + "names.append(\"HeadYaw\")\ntimes.append([1.0]\nkeys.append([0.1])\n",
            "m:5: error: a bracket opened here is never closed"},
           {head + "names.append(\"HeadYaw\")\ntimes.append([1.0])\nkeys.append([0.1]) + 1\n",
            "m:6: error: keys.append: expected ')' and the end of the line at column 20 ('+ 1')"},
           {head + "names.append(\"HeadYaw\")\ntimes.append([1.0])\nkeys.append([0.1])\nnames.append(\"HeadYaw\")\n"
                   "times.append([2.0])\nkeys.append([0.2])\n",
            "m:7: error: HeadYaw again (first at line 4); each joint has one list of keys; this one skipped"},
           {head + "names.append(\"HeadYaw\")\ntimes.append([1.0])\nkeys.append([0.1\x01])\n",
            "m:6: error: not a text line"},
       }) {
    auto r = read(text, python, &rc);
    EXPECT_THAT(r.diagnostics.to_string(), HasSubstr(expected)) << text;
    EXPECT_TRUE(r.diagnostics.has_errors()) << text;
  }
  // a line the export does not write is said and passed over; the rest is read
  auto odd =
      read(head + "speed = 2\nnames.append(\"HeadYaw\")\ntimes.append([1.0])\nkeys.append([0.1])\n", python, &rc);
  ASSERT_TRUE(odd.motion);
  EXPECT_FALSE(odd.diagnostics.has_errors());
  EXPECT_THAT(odd.diagnostics.to_string(),
              HasSubstr("m:4: warning: 'speed = 2' is not a line of a Choregraphe export"));
  // a handle type other than 3 is said once
  auto typed = read(export_of({{"HeadYaw", "[1.0]", "[[0.1, [2, -0.3, 0], [1, 0, 0]]]"}}), python, &rc);
  EXPECT_THAT(typed.diagnostics.to_string(), HasSubstr("m:7: warning: 2 handles have a type other than 3"));
}

TEST(ChoregraphePython, HostileTextNeverCrashesNorMakesANan) {
  const auto rc = bundled("nao-rc");
  // nested a million deep, and a keys list that never closes
  const std::string deep =
      "names.append(\"HeadYaw\")\ntimes.append([1.0])\nkeys.append(" + std::string(1000000, '[') + ")\n";
  auto r = read(deep, python, &rc);
  EXPECT_TRUE(r.diagnostics.has_errors());
  // every prefix of a real export reads without a crash, and what it reads is finite
  const std::string text = test::read_text(kme::testing::fixture("foreign/wave-bezier.py"));
  for (std::size_t n = 0; n <= text.size(); n += 7) {
    auto cut = read(text.substr(0, n), python, &rc);
    if (!cut.motion) continue;
    for (const auto& pose : cut.motion->poses) {
      EXPECT_TRUE(std::isfinite(pose.time)) << n;
      for (const auto& v : pose.values) EXPECT_TRUE(!v || std::isfinite(*v)) << n;
      for (const auto& h : pose.handles)
        EXPECT_TRUE(!h || (std::isfinite(h->in.dt) && std::isfinite(h->in.dvalue) && std::isfinite(h->out.dt) &&
                           std::isfinite(h->out.dvalue)))
            << n;
    }
  }
}

TEST(ChoregraphePython, AMillionBadLinesCostAHundredMessages) {
  const auto rc = bundled("nao-rc");
  std::string text;
  for (int i = 0; i < 100000; ++i)
    text += "names.append(\"J" + std::to_string(i) + "\")\ntimes.append([1])\nkeys.append([x])\n";
  auto r = read(text, python, &rc);
  EXPECT_LE(r.diagnostics.all().size(), 110u);
  EXPECT_THAT(r.diagnostics.to_string(),
              HasSubstr("m: error: 99900 more errors like the ones above; fix those and read again"));
  // the same joint a hundred thousand times: found at once, not by comparing each with each
  std::string again;
  for (int i = 0; i < 100000; ++i) again += "names.append(\"HeadYaw\")\ntimes.append([1])\nkeys.append([0])\n";
  auto twice = read(again, python, &rc);
  EXPECT_THAT(twice.diagnostics.to_string(), HasSubstr("m:4: error: HeadYaw again (first at line 1)"));
  ASSERT_TRUE(twice.motion);
}

TEST(ChoregraphePython, TooManyValuesStopWithAMessage) {
  const auto rc = bundled("nao-rc");
  const std::size_t keys = max_motion_values / rc.size() + 1;
  std::string times = "[", angles = "[";
  times.reserve(keys * 10);
  angles.reserve(keys * 3);
  for (std::size_t k = 0; k < keys; ++k) {
    times += std::to_string(k + 1) + ",";
    angles += "0,";
  }
  auto r = read(export_of({{"HeadYaw", times + "]", angles + "]"}}), python, &rc);
  EXPECT_FALSE(r.motion);
  EXPECT_THAT(r.diagnostics.first_error(), HasSubstr(too_many_values_message(rc.size())));
}

// ---- the timeline ------------------------------------------------------------------------

TEST(ChoregrapheTimeline, AXarBoxIsReadAtItsFramesInRadiansWithAutomaticTangents) {
  const std::string file = kme::testing::fixture("foreign/wave.xar");
  auto none = read_motion_file(file, nullptr);
  EXPECT_FALSE(none.motion);
  EXPECT_THAT(
      none.diagnostics.first_error(),
      HasSubstr(
          "this file holds 2 timelines with motion: Wave, Bow; say which with --motion NAME (or its number from 1)"));
  EXPECT_EQ(none.motions_in_file, (std::vector<std::string>{"Wave", "Bow"}));
  MotionReadOptions options;
  options.motion = "Wave";
  auto r = read_motion_file(file, nullptr, std::nullopt, options);
  ASSERT_TRUE(r.motion) << r.diagnostics.to_string();
  EXPECT_FALSE(r.diagnostics.has_errors()) << r.diagnostics.to_string();
  EXPECT_EQ(r.robot_note, "the joints of its curves");
  // frames 11, 21, 31, 41, 51 at 25 fps from start_frame 1
  const auto& p = r.motion->poses;
  ASSERT_EQ(p.size(), 5u);
  EXPECT_NEAR(p[0].time, 0.4, 1e-12);
  EXPECT_NEAR(p[4].time, 0.4, 1e-12);
  EXPECT_EQ(p[0].name, "frame 11");
  EXPECT_EQ(p[4].name, "frame 51");
  EXPECT_EQ(p[0].source_line, 12);
  // degrees to radians; a hand's percent as it is
  EXPECT_NEAR(*at(r, 2, "HeadYaw"), 30 * deg, 1e-12);
  EXPECT_NEAR(*at(r, 4, "LHand"), 0.9, 1e-12);
  // no Tangent: bezier_auto. HeadYaw's 30 is a turn: flat; the ends: a third of the gap
  expect_handle(handles(r, 4, "HeadYaw").in, -0.4 / 3, 0.0);  // cut at frame 41: a third of the piece
  EXPECT_NEAR(*at(r, 1, "HeadYaw"), 15 * deg, 1e-9);          // half way of a symmetric ease
  // what Choregraphe does not play: a muted curve, keys before start_frame; a step KME cannot
  EXPECT_FALSE(r.robot->index_of("RShoulderPitch") >= 0 && at(r, 0, "RShoulderPitch"));
  const std::string said = r.diagnostics.to_string();
  EXPECT_THAT(
      said,
      HasSubstr("wave.xar:35: warning: 1 muted curve (RShoulderPitch) not read, as Choregraphe does not play them"));
  EXPECT_THAT(said, HasSubstr("wave.xar:17: warning: 1 curve has keys before start_frame 1: not read"));
  EXPECT_THAT(
      said, HasSubstr("wave.xar:31: warning: 1 constant tangent: Choregraphe steps there, KME has no step and eases"));
  // by number too; end_frame cuts the curves where Choregraphe stops the motion
  options.motion = "2";
  auto bow = read_motion_file(file, nullptr, std::nullopt, options);
  ASSERT_TRUE(bow.motion) << bow.diagnostics.to_string();
  ASSERT_EQ(bow.motion->poses.size(), 3u);
  EXPECT_EQ(bow.motion->poses[2].name, "frame 20");
  EXPECT_NEAR(*at(bow, 2, "HeadPitch"), 10 * deg, 1e-9);
  EXPECT_FALSE(at(bow, 2, "HeadYaw"));
  EXPECT_THAT(bow.diagnostics.to_string(), HasSubstr("1 curve has keys after end_frame: cut there"));
  options.motion = "Dance";
  EXPECT_THAT(read_motion_file(file, nullptr, std::nullopt, options).diagnostics.first_error(),
              HasSubstr("no timeline 'Dance'; the file holds 2 timelines with motion: Wave, Bow"));
}

TEST(ChoregrapheTimeline, TangentsAreHandlesInSecondsAndRadians) {
  const std::string xar =
      "<ChoregrapheProject><Box name=\"Arm\"><Timeline fps=\"25\" start_frame=\"1\"><ActuatorList>\n"
      "<ActuatorCurve actuator=\"LShoulderPitch\" mute=\"0\" unit=\"0\">\n"
      "<Key frame=\"11\" value=\"80\"><Tangent side=\"left\" interpType=\"bezier\" abscissaParam=\"-3\" "
      "ordinateParam=\"2\"/>"
      "<Tangent side=\"right\" interpType=\"linear\" abscissaParam=\"9\" ordinateParam=\"9\"/></Key>\n"
      "<Key frame=\"31\" value=\"40\"><Tangent side=\"left\" interpType=\"bezier\" abscissaParam=\"-6.5\" "
      "ordinateParam=\"10\"/>"
      "<Tangent side=\"right\" interpType=\"bezier\" abscissaParam=\"6.5\" ordinateParam=\"-10\"/></Key>\n"
      "<Key frame=\"51\" value=\"70\"><Tangent side=\"left\" interpType=\"constant\" abscissaParam=\"0\" "
      "ordinateParam=\"0\"/>"
      "<Tangent side=\"right\" interpType=\"bezier\" abscissaParam=\"0\" ordinateParam=\"0\"/></Key>\n"
      "</ActuatorCurve></ActuatorList></Timeline></Box></ChoregrapheProject>\n";
  const auto rc = bundled("nao-rc");
  auto r = read(xar, timeline, &rc);
  ASSERT_TRUE(r.motion) << r.diagnostics.to_string();
  ASSERT_EQ(r.motion->poses.size(), 3u);
  // bezier: abscissa frames / fps, ordinate in the curve's unit
  expect_handle(handles(r, 0, "LShoulderPitch").in, -3.0 / 25, 2 * deg);
  expect_handle(handles(r, 1, "LShoulderPitch").in, -6.5 / 25, 10 * deg);
  expect_handle(handles(r, 1, "LShoulderPitch").out, 6.5 / 25, -10 * deg);
  // linear: straight at the neighbour, a third of the way; constant: flat, said
  expect_handle(handles(r, 0, "LShoulderPitch").out, 0.8 / 3, -40 * deg / 3);
  expect_handle(handles(r, 2, "LShoulderPitch").in, -0.8 / 3, 0.0);
  EXPECT_THAT(r.diagnostics.to_string(), HasSubstr("m:5: warning: 1 constant tangent"));
}

TEST(ChoregrapheTimeline, AnAnimFileSortsItsKeysAndReadsUnitNoneAsChoregrapheDoes) {
  auto r = read_motion_file(kme::testing::fixture("foreign/wave.anim"), nullptr);
  ASSERT_TRUE(r.motion) << r.diagnostics.to_string();
  EXPECT_FALSE(r.diagnostics.has_errors()) << r.diagnostics.to_string();
  const auto& p = r.motion->poses;
  ASSERT_EQ(p.size(), 3u);
  EXPECT_NEAR(p[0].time, 0.4, 1e-12);
  EXPECT_EQ(p[2].name, "frame 30");
  // unit None: degrees, a hand 0..1; a frame said twice is its first key's
  EXPECT_NEAR(*at(r, 2, "HeadYaw"), 20 * deg, 1e-12);
  EXPECT_NEAR(*at(r, 0, "RHand"), 0.25, 1e-12);
  EXPECT_NEAR(*at(r, 1, "RHand"), 0.5, 1e-9);
  EXPECT_THAT(r.diagnostics.to_string(),
              HasSubstr("wave.anim:8: warning: 1 key at a frame its curve has a key at already; the first is read"));
  // 10 between 0 and 20 keys sloped: a third of the gap, (20 - 0) / 0.8 s
  expect_handle(handles(r, 1, "HeadYaw").in, -0.4 / 3, -0.4 / 3 * 20 * deg / 0.8);
  expect_handle(handles(r, 1, "HeadYaw").out, 0.4 / 3, 0.4 / 3 * 20 * deg / 0.8);
}

TEST(ChoregrapheTimeline, AQianimHasItsRatePerCurveAndItsUnitByName) {
  auto r = read_motion_file(kme::testing::fixture("foreign/wave.qianim"), nullptr);
  ASSERT_TRUE(r.motion) << r.diagnostics.to_string();
  EXPECT_FALSE(r.diagnostics.has_errors()) << r.diagnostics.to_string();
  EXPECT_EQ(r.robot->name, "nao-rc");
  const auto& p = r.motion->poses;
  ASSERT_EQ(p.size(), 2u);
  EXPECT_NEAR(p[0].time, 0.4, 1e-12);
  EXPECT_NEAR(p[1].time, 0.6, 1e-12);
  EXPECT_EQ(p[1].name, "frame 25");
  EXPECT_NEAR(*at(r, 1, "HeadYaw"), 20 * deg, 1e-12);
  EXPECT_NEAR(*at(r, 1, "HeadPitch"), -0.1, 1e-12);
  expect_handle(handles(r, 0, "HeadYaw").out, 0.2, 3 * deg);
  expect_handle(handles(r, 1, "HeadYaw").in, -0.2, 0.0);
  expect_handle(handles(r, 0, "HeadPitch").out, 0.2, 0.0);
  EXPECT_THAT(r.diagnostics.to_string(), HasSubstr("wave.qianim:15: warning: 1 muted curve (LHand) not read"));
  // curves at different rates: poses by number
  const std::string mixed =
      "<Animation typeVersion=\"2.0\"><ActuatorCurve fps=\"25\" actuator=\"HeadYaw\" unit=\"degree\"><Key frame=\"25\" "
      "value=\"10\"/>"
      "</ActuatorCurve><ActuatorCurve fps=\"50\" actuator=\"HeadPitch\" unit=\"degree\"><Key frame=\"25\" "
      "value=\"10\"/>"
      "</ActuatorCurve></Animation>";
  auto m = read(mixed, qianim);
  ASSERT_TRUE(m.motion) << m.diagnostics.to_string();
  ASSERT_EQ(m.motion->poses.size(), 2u);
  EXPECT_EQ(m.motion->poses[0].name, "pose 1");
  EXPECT_NEAR(m.motion->poses[0].time, 0.5, 1e-12);
}

TEST(ChoregrapheTimeline, AutomaticTangentsAreTheOnesChoregrapheWrites) {
  // three keys of a public Pepper .qianim (softbankrobotics-labs/pepper-extras traveling.qianim,
  // frames 235, 245, 261 of HipPitch), without their tangents: Choregraphe wrote -3.33333333 /
  // -0.529553145 and 5.33333333 / 0.847285032 for the middle one (the anti-overshoot cut)
  const std::string text =
      "<ChoregrapheProject><Box name=\"B\"><Timeline fps=\"30\"><ActuatorList>\n"
      "<ActuatorCurve actuator=\"HeadPitch\" unit=\"0\"><Key frame=\"235\" value=\"-7.07003021\"/>"
      "<Key frame=\"245\" value=\"-2.34142995\"/><Key frame=\"261\" value=\"-1.49414492\"/></ActuatorCurve>\n"
      "</ActuatorList></Timeline></Box></ChoregrapheProject>\n";
  const auto rc = bundled("nao-rc");
  auto r = read(text, timeline, &rc);
  ASSERT_TRUE(r.motion) << r.diagnostics.to_string();
  expect_handle(handles(r, 1, "HeadPitch").in, -3.33333333 / 30, -0.529553145 * deg, 1e-8);
  expect_handle(handles(r, 1, "HeadPitch").out, 5.33333333 / 30, 0.847285032 * deg, 1e-8);
}

TEST(ChoregrapheTimeline, EachFaultIsSaidWithItsLine) {
  const auto rc = bundled("nao-rc");
  const std::string open = "<ChoregrapheProject><Box name=\"B\"><Timeline fps=\"25\"><ActuatorList>\n";
  const std::string close = "</ActuatorList></Timeline></Box></ChoregrapheProject>\n";
  auto curve = [](const std::string& keys, const std::string& unit = "0") {
    return "<ActuatorCurve actuator=\"HeadYaw\" unit=\"" + unit + "\">\n" + keys + "</ActuatorCurve>\n";
  };
  struct Case {
    std::string text;
    MotionFormat format;
    std::string expected;
  };
  for (const auto& [text, format, expected] : std::vector<Case>{
           {"<ChoregrapheProject>\n<Box>\n", timeline,
            "m:2: error: not well-formed XML: Start-end tags mismatch; is this a Choregraphe .xar, .anim or .qianim "
            "file?"},
           {"just text", timeline, "not well-formed XML"},
           {"<ChoregrapheProject><Box name=\"B\"/></ChoregrapheProject>", timeline,
            "m:1: error: no timeline with motion"},
           {open +
                curve("<Key frame=\"10\" value=\"1\"><Tangent side=\"left\" interpType=\"bezier\" abscissaParam=\"-1\" "
                      "ordinateParam=\"0\"/></Key>\n") +
                close,
            timeline,
            "m:3: error: a <Key> has no <Tangent> or two, a left and a right (Choregraphe refuses the key); key "
            "skipped"},
           {open +
                curve("<Key frame=\"10\" value=\"1\"><Tangent side=\"left\" interpType=\"bezier_auto\"/>"
                      "<Tangent side=\"right\" interpType=\"bezier\"/></Key>\n") +
                close,
            timeline, "m:3: error: a <Tangent>'s interpType is bezier, linear or constant, not 'bezier_auto'"},
           {open + curve("<Key frame=\"10\" value=\"nan\"/>\n<Key frame=\"20\" value=\"1\"/>\n") + close, timeline,
            "m:3: error: a <Key>'s value 'nan' is not a number of at most 1e6; key skipped"},
           {open + curve("<Key frame=\"1e300\" value=\"1\"/>\n") + close, timeline,
            "m:3: error: a <Key> needs a frame"},
           {open + curve("<Key frame=\"2.5\" value=\"1\"/>\n") + close, timeline, "a whole number"},
           {"<ChoregrapheProject><Box name=\"B\"><Timeline fps=\"0\"><ActuatorList>\n" +
                curve("<Key frame=\"1\" value=\"1\"/>") + close,
            timeline,
            "m:1: error: <Timeline>: fps (1 to 100000), start_frame and end_frame are whole numbers; not read"},
           {"<ChoregrapheProject><Box name=\"B\"><Timeline start_frame=\"5\" end_frame=\"3\"><ActuatorList>\n" +
                curve("<Key frame=\"6\" value=\"1\"/>") + close,
            timeline, "end_frame 3 is not after start_frame 5: Choregraphe plays nothing of it"},
           {open + curve("<Key frame=\"1\" value=\"1\"/>") + curve("<Key frame=\"2\" value=\"1\"/>") + close, timeline,
            "m:4: error: HeadYaw has a second curve (the first at line 2); this one skipped"},
           {"<Animation typeVersion=\"1.0\"/>", qianim, "a .qianim animation of typeVersion '1.0': KME reads 2.0"},
           {"<Animation typeVersion=\"2.0\">\n<ActuatorCurve actuator=\"HeadYaw\" fps=\"25\">\n<Key frame=\"1\" "
            "value=\"1\"/>"
            "</ActuatorCurve></Animation>",
            qianim, "m:2: error: HeadYaw: unit '' is not degree, radian, dimensionless or meter; curve skipped"},
           {"<Animation typeVersion=\"2.0\">\n<ActuatorCurve actuator=\"HeadYaw\" unit=\"degree\">\n<Key frame=\"1\" "
            "value=\"1\"/>"
            "</ActuatorCurve></Animation>",
            qianim, "m:2: error: an <ActuatorCurve> of a .qianim needs its fps, above 0; curve skipped"},
       }) {
    auto r = read(text, format, &rc);
    EXPECT_THAT(r.diagnostics.to_string(), HasSubstr(expected)) << text;
    EXPECT_TRUE(r.diagnostics.has_errors()) << text;
  }
}

TEST(ChoregrapheTimeline, HostileXmlNeverCrashes) {
  const auto rc = bundled("nao-rc");
  // nested 200,000 deep around a timeline
  std::string deep;
  for (int i = 0; i < 200000; ++i) deep += "<a>";
  deep +=
      "<ActuatorList><ActuatorCurve actuator=\"HeadYaw\" unit=\"0\"><Key frame=\"5\" "
      "value=\"1\"/></ActuatorCurve></ActuatorList>";
  for (int i = 0; i < 200000; ++i) deep += "</a>";
  auto r = read(deep, timeline, &rc);
  EXPECT_TRUE(r.motion) << r.diagnostics.first_error();
  // 50,000 boxes all named "Timeline" (Choregraphe's name for a new one): numbered, found at once
  std::string many = "<ChoregrapheProject>";
  for (int i = 0; i < 50000; ++i)
    many +=
        "<Box name=\"Timeline\"><Timeline><ActuatorList><ActuatorCurve actuator=\"HeadYaw\" unit=\"0\">"
        "<Key frame=\"5\" value=\"1\"/></ActuatorCurve></ActuatorList></Timeline></Box>";
  many += "</ChoregrapheProject>";
  auto boxes = read(many, timeline, &rc, "Timeline (50000)");
  ASSERT_TRUE(boxes.motion) << boxes.diagnostics.first_error();
  EXPECT_EQ(boxes.motions_in_file.size(), 50000u);
  EXPECT_EQ(boxes.motions_in_file[1], "Timeline (2)");
  // every prefix of a real file
  const std::string text = test::read_text(kme::testing::fixture("foreign/wave.xar"));
  for (std::size_t n = 0; n <= text.size(); n += 11) {
    auto cut = read(text.substr(0, n), timeline, &rc, "Wave");
    if (!cut.motion) continue;
    for (const auto& pose : cut.motion->poses)
      for (const auto& v : pose.values) EXPECT_TRUE(!v || std::isfinite(*v)) << n;
  }
}

TEST(ChoregrapheFormats, AreRegisteredReadOnlyByTheirExtensions) {
  const auto& registry = motion_format_registry();
  EXPECT_EQ(registry.for_path("a/wave.py")->info().name, "choregraphe-py");
  EXPECT_EQ(registry.for_path("behavior.xar")->info().name, "choregraphe");
  EXPECT_EQ(registry.for_path("test.anim")->info().name, "choregraphe");
  EXPECT_EQ(registry.for_path("traveling.qianim")->info().name, "qianim");
  EXPECT_TRUE(registry.find("choregraphe")->info().holds_many);
  EXPECT_TRUE(registry.find("qianim")->info().writes);
  for (const char* name : {"choregraphe-py", "choregraphe"}) {
    EXPECT_FALSE(registry.find(name)->info().writes) << name;
    const auto w = registry.find(name)->write(Motion{}, nullptr);
    EXPECT_TRUE(w.diagnostics.has_errors()) << name;
  }
}

// ---- writing a .qianim -------------------------------------------------------------------

// every kind a Bezier holds, partial poses and given handles: written as qianim curves, read
// back, played the same (the measured loss is nothing), one key per pose a joint is set up to
TEST(QianimWrite, LinearCubicAndBezierSegmentsAndPartialPosesPlayTheSame) {
  const auto rc = bundled("nao-rc");
  Motion m = test::empty_motion(rc);
  const auto j = [&](const char* name) { return static_cast<std::size_t>(rc.index_of(name)); };
  const auto pose = [&](double time, Interpolation kind) {
    Pose p;
    p.time = time;
    p.interpolation = kind;
    p.values.resize(rc.size());
    return p;
  };
  Pose a = pose(0.5, Interpolation::linear);
  a.values = Pose::full(rc.rest_pose());
  Pose b = pose(0.8, Interpolation::cubic);
  b.values[j("HeadYaw")] = 0.4;
  b.values[j("LShoulderPitch")] = 0.2;
  Pose c = pose(0.013, Interpolation::linear);  // 0.325 frames: a qianim frame is a number
  c.values[j("HeadYaw")] = 0.5;
  Pose d = pose(1.2, Interpolation::bezier);
  d.values[j("HeadYaw")] = -0.3;
  d.values[j("LShoulderPitch")] = 1.0;  // unset in c: it holds 0.2 there, then moves in d
  d.handles.resize(rc.size());
  d.handles[j("HeadYaw")] = JointHandles{{-0.3, 0.1}, {0.2, 0}};
  m.poses = {a, b, c, d};
  const auto written = write_motion_text(m, &rc, qianim);
  ASSERT_FALSE(written.diagnostics.has_errors()) << written.diagnostics.to_string();
  EXPECT_THAT(written.text, HasSubstr("<Animation xmlns:editor=\"http://www.ald.softbankrobotics.com/animation/editor\" "
                                      "typeVersion=\"2.0\""));
  EXPECT_THAT(written.text, HasSubstr("<Key value=\"0.5\" frame=\"32.825\">"));  // (0.5 + 0.8 + 0.013) x 25
  EXPECT_THAT(written.text, HasSubstr("<Key value=\"0\" frame=\"12.5\"/>"));  // HeadPitch: set once
  EXPECT_THAT(written.text, ::testing::Not(HasSubstr("RHipYawPitch")));  // LHipYawPitch's motor, named once
  const auto back = read_motion_text(written.text, qianim, "back.qianim", &rc);
  ASSERT_TRUE(back.motion) << back.diagnostics.to_string();
  ASSERT_FALSE(back.diagnostics.has_errors()) << back.diagnostics.to_string();
  const auto measured = measure_written_loss(m, written.text, qianim, rc);
  ASSERT_TRUE(measured.measured) << measured.not_measured;
  EXPECT_LT(measured.largest(), 1e-9) << (measured.joints.empty() ? "" : deviation_line(measured.joints[0], m));
  // nothing lost but the pose names, which it has none of here
  EXPECT_TRUE(written.losses.empty()) << written.losses.front();
}

TEST(QianimWrite, ATimelineReadAndWrittenBackPlaysTheSame) {
  const std::string file = kme::testing::fixture("foreign/wave.qianim");
  const auto read = read_motion_file(file, nullptr);
  ASSERT_TRUE(read.motion && read.robot) << read.diagnostics.to_string();
  const auto written = write_motion_text(*read.motion, &*read.robot, qianim);
  ASSERT_FALSE(written.diagnostics.has_errors()) << written.diagnostics.to_string();
  const auto measured = measure_written_loss(*read.motion, written.text, qianim, *read.robot);
  ASSERT_TRUE(measured.measured) << measured.not_measured;
  EXPECT_LT(measured.largest(), 1e-9);
}

TEST(QianimWrite, KindsNoBezierHoldsAreResampledAndSaid) {
  const auto rc = bundled("nao-rc");
  Motion m = test::empty_motion(rc);
  Pose a, b;
  a.values = Pose::full(rc.rest_pose());
  b.values = a.values;
  b.time = 1.0;
  b.interpolation = Interpolation::minimum_jerk;
  b.values[static_cast<std::size_t>(rc.index_of("HeadYaw"))] = 1.0;
  m.poses = {a, b};
  const auto written = write_motion_text(m, &rc, qianim);
  ASSERT_FALSE(written.diagnostics.has_errors()) << written.diagnostics.to_string();
  EXPECT_THAT(written.diagnostics.to_string(), HasSubstr("resampled every 40 ms"));
  ASSERT_FALSE(written.losses.empty());
  EXPECT_THAT(written.losses.front(), HasSubstr("the interpolation of 1 pose (resampled into linear steps)"));
  const auto measured = measure_written_loss(m, written.text, qianim, rc);
  ASSERT_TRUE(measured.measured);
  ASSERT_FALSE(measured.joints.empty());
  EXPECT_EQ(measured.joints[0].joint, "HeadYaw");
  EXPECT_LT(measured.largest(), 0.02);  // 40 ms chords of a 1 rad, 1 s minimum-jerk curve
}

}  // namespace
}  // namespace kme
