// Regression tests for what an adversarial pass found (issue 12): each of these crashed, misread a
// number or loaded an implausible robot before the fix.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <climits>
#include <cmath>
#include <cstring>

#include "kme/executor.hpp"
#include "kme/formats/motion_file.hpp"
#include "kme/numbers.hpp"
#include "kme/robot.hpp"
#include "test_util.hpp"

namespace kme {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

// "1" followed by 400 zeros and "e-90": 1e310, beyond the largest double, though it contains "e-"
std::string huge_with_negative_exponent() { return "1" + std::string(400, '0') + "e-90"; }

// a native description of one joint, with `extra` inside <Joint> and `outside` after it
std::string one_joint(const std::string& extra, const std::string& outside = "", const std::string& root = "kmeFormat=\"1\"",
                      const std::string& bounds = "<minBound>-1</minBound><maxBound>1</maxBound>") {
  return "<Robot " + root + ">\n<name>r</name>\n<JointNumber>1</JointNumber>\n" + outside +
         "<Joint>\n<name>A</name>\n" + bounds + "\n<indexOrder>0</indexOrder>\n<mirrorPartner>A</mirrorPartner>\n"
         "<mirrorSign>1</mirrorSign>\n" + extra + "</Joint>\n</Robot>\n";
}

bool mentions(const Diagnostics& d, const std::string& text) { return d.to_string().find(text) != std::string::npos; }

TEST(HostileNumbers, HugeTextWithANegativeExponentIsNotTiny) {
  const auto text = huge_with_negative_exponent();
  auto v = parse_double(text);
  ASSERT_TRUE(v);
  EXPECT_EQ(*v, HUGE_VAL);
  EXPECT_EQ(parse_double("-" + text), -HUGE_VAL);
  // the same digits with a larger negative exponent are in range: 1e300
  EXPECT_EQ(parse_double("1" + std::string(400, '0') + "e-100"), 1e300);
}

TEST(HostileNumbers, MagnitudeDecidesNotTheSpelling) {
  // too small: zero with its sign
  EXPECT_EQ(parse_double("1e-400"), 0.0);
  EXPECT_TRUE(std::signbit(*parse_double("-1e-400")));
  EXPECT_EQ(parse_double("0." + std::string(400, '0') + "1"), 0.0);
  EXPECT_EQ(parse_double("100e-402"), 0.0);
  // too large, whatever the exponent's sign says
  EXPECT_EQ(parse_double("1000e-2000"), 0.0);
  EXPECT_EQ(parse_double("1e99999999999999999999999"), HUGE_VAL);
  EXPECT_EQ(parse_double("0.1e-99999999999999999999999"), 0.0);
  // in range with long mantissas
  EXPECT_EQ(parse_double("0." + std::string(300, '0') + "1e300"), 1e-1);
  EXPECT_EQ(parse_double("+1.5"), 1.5);
  EXPECT_FALSE(parse_double("1e"));
  EXPECT_TRUE(std::isnan(*parse_double("nan")));
  EXPECT_EQ(parse_double("-inf"), -HUGE_VAL);
}

TEST(HostileNumbers, ExecutorAndLibkmeShareOneRule) {
  using exec::detail::NumberStatus;
  for (bool from_chars : {true, false}) {
    double v = 7;
    EXPECT_EQ(exec::detail::parse_number(huge_with_negative_exponent(), &v, from_chars), NumberStatus::out_of_range);
    ASSERT_EQ(exec::detail::parse_number("1e-400", &v, from_chars), NumberStatus::ok) << from_chars;
    EXPECT_EQ(v, 0.0);
    ASSERT_EQ(exec::detail::parse_number("-1e-400", &v, from_chars), NumberStatus::ok) << from_chars;
    EXPECT_TRUE(std::signbit(v));
  }
  // the executor refuses a .kme whose time is 1e310 spelled with e-
  exec::Executor ex(2);
  std::string err;
  EXPECT_FALSE(ex.load_text("m", "play%0%0%" + huge_with_negative_exponent() + "\n", &err));
  EXPECT_THAT(err, HasSubstr("m:1"));
}

TEST(HostileNumbers, IntegersNeverCastOutOfRange) {
  EXPECT_EQ(parse_integer("42", 0, 999), 42);
  EXPECT_EQ(parse_integer("4.2e1", 0, 999), 42);
  EXPECT_FALSE(parse_integer("1e300", 0, 999));
  EXPECT_FALSE(parse_integer("2147483648", 0, 2147483647));
  EXPECT_FALSE(parse_integer("9223372036854775807", 0, 9223372036854775807LL));  // rounds to 2^63
  EXPECT_FALSE(parse_integer("9223372036854775808", LLONG_MIN, LLONG_MAX));  // 2^63: no long long
  EXPECT_EQ(parse_integer("-9223372036854775808", LLONG_MIN, LLONG_MAX), LLONG_MIN);  // -2^63 is one
  EXPECT_FALSE(parse_integer("nan", 0, 999));
  EXPECT_FALSE(parse_integer("-1", 0, 999));
  EXPECT_FALSE(parse_integer("1.5", 0, 999));
}

TEST(HostileKme, AHugeTimeWithANegativeExponentIsRefused) {
  auto robot = test::bundled("nao-rc");
  std::string line = "play";
  for (std::size_t j = 0; j < robot.size(); ++j) line += "%0";
  auto r = read_motion_text(line + "%" + huge_with_negative_exponent() + "\n", MotionFormat::legacy_kme, "t.kme", &robot);
  EXPECT_TRUE(r.diagnostics.has_errors());
  EXPECT_THAT(r.diagnostics.to_string(), HasSubstr("t.kme:1"));
  EXPECT_THAT(r.diagnostics.to_string(), HasSubstr("not a finite number"));
  ASSERT_TRUE(r.motion);
  EXPECT_TRUE(r.motion->poses.empty());
}

TEST(HostileKme, ErrorsOfAMillionBadRecordsAreCounted) {
  auto robot = test::bundled("nao-rc");
  std::string text;
  for (int i = 0; i < 100000; ++i) text += "x y\n";
  auto r = read_motion_text(text, MotionFormat::legacy_kme, "t.kme", &robot);
  EXPECT_LE(r.diagnostics.all().size(), 110u);
  EXPECT_THAT(r.diagnostics.to_string(), HasSubstr("99900 more lines could not be read"));
}

TEST(HostileCsv, TooManyValuesStopWithAMessage) {
  auto robot = test::bundled("nao-rc");
  std::string text = "time";
  for (const auto& n : robot.joint_names()) text += "," + n;
  text += "\n";
  const std::size_t rows = max_motion_values / robot.size() + 2;
  const std::string commas(robot.size(), ',');
  text.reserve(text.size() + rows * 12);
  for (std::size_t i = 0; i < rows; ++i) text += std::to_string(i) + commas + "\n";
  auto r = read_motion_text(text, MotionFormat("csv"), "t.csv", &robot);
  EXPECT_THAT(r.diagnostics.to_string(), HasSubstr("joint values"));
  EXPECT_THAT(r.diagnostics.to_string(), HasSubstr("split it"));
  ASSERT_TRUE(r.motion);
  EXPECT_EQ(r.motion->poses.size(), max_motion_values / robot.size());
}

TEST(HostileRobot, AnUndefinedChainIsAnErrorNotACrash) {
  auto r = load_robot_text(one_joint("<chain>Nowhere</chain>\n"), "r.xml");
  EXPECT_FALSE(r.robot);
  EXPECT_TRUE(mentions(r.diagnostics, "chain 'Nowhere' is not defined by a <Chain>")) << r.diagnostics.to_string();
}

TEST(HostileRobot, IndexOrderBeyondAnIntIsOutOfRangeNotAGap) {
  for (const char* index : {"2147483648", "1e300"}) {
    std::string text = one_joint("");
    text.replace(text.find("<indexOrder>0"), 13, std::string("<indexOrder>") + index);
    auto r = load_robot_text(text, "r.xml");
    EXPECT_FALSE(r.robot);
    EXPECT_TRUE(mentions(r.diagnostics, "indexOrder")) << r.diagnostics.to_string();
    EXPECT_TRUE(mentions(r.diagnostics, "out of range")) << r.diagnostics.to_string();
    EXPECT_FALSE(mentions(r.diagnostics, "gap")) << r.diagnostics.to_string();
  }
}

TEST(HostileRobot, KmeFormatMinusOneIsNotAVersion) {
  auto r = load_robot_text(one_joint("", "", "kmeFormat=\"-1\""), "r.xml");
  EXPECT_FALSE(r.robot);
  EXPECT_TRUE(mentions(r.diagnostics, "kmeFormat '-1' is not a format version")) << r.diagnostics.to_string();
  EXPECT_FALSE(mentions(r.diagnostics, "newer"));
  auto newer = load_robot_text(one_joint("", "", "kmeFormat=\"2\""), "r.xml");
  EXPECT_TRUE(mentions(newer.diagnostics, "newer than this KME understands"));
}

TEST(HostileRobot, ImplausibleBoundsAndSpeedsAreRefusedWithFieldAndLine) {
  auto bounds = load_robot_text(one_joint("", "", "kmeFormat=\"1\"",
                                          "<minBound>-1.7e308</minBound><maxBound>1.7e308</maxBound>"), "r.xml");
  EXPECT_FALSE(bounds.robot);
  EXPECT_TRUE(mentions(bounds.diagnostics, "r.xml:6: error: joint 'A': <minBound> -1.7e+308 is not a plausible"))
      << bounds.diagnostics.to_string();
  EXPECT_TRUE(mentions(bounds.diagnostics, "<maxBound> 1.7e+308"));

  auto slow = load_robot_text(one_joint("<maxVelocity>1e-300</maxVelocity>\n"), "r.xml");
  EXPECT_FALSE(slow.robot);
  EXPECT_TRUE(mentions(slow.diagnostics, "r.xml:10: error: joint 'A': maxVelocity 1e-300 rad/s is not plausible"))
      << slow.diagnostics.to_string();

  auto zero = load_robot_text(one_joint("<maxVelocity>0</maxVelocity>\n"), "r.xml");
  ASSERT_TRUE(zero.robot) << zero.diagnostics.to_string();
  EXPECT_TRUE(mentions(zero.diagnostics, "r.xml:10: warning: joint 'A': maxVelocity 0 means unknown"))
      << zero.diagnostics.to_string();
}

TEST(HostileRobot, AccelerationLimitsAreReadAndImplausibleOnesRefused) {
  auto ok = load_robot_text(one_joint("<maxAcceleration>40</maxAcceleration>\n"), "r.xml");
  ASSERT_TRUE(ok.robot) << ok.diagnostics.to_string();
  EXPECT_EQ(ok.robot->joints[0].max_acceleration, 40.0);
  // written back as read
  auto again = load_robot_text(write_robot_text(*ok.robot), "again.xml");
  ASSERT_TRUE(again.robot) << again.diagnostics.to_string();
  EXPECT_EQ(again.robot->joints[0].max_acceleration, 40.0);

  auto tiny = load_robot_text(one_joint("<maxAcceleration>1e-300</maxAcceleration>\n"), "r.xml");
  EXPECT_FALSE(tiny.robot);
  EXPECT_TRUE(mentions(tiny.diagnostics, "r.xml:10: error: joint 'A': maxAcceleration 1e-300 rad/s² is not plausible"))
      << tiny.diagnostics.to_string();
  auto huge = load_robot_text(one_joint("<maxAcceleration>1e300</maxAcceleration>\n"), "r.xml");
  EXPECT_FALSE(huge.robot);
  EXPECT_TRUE(mentions(huge.diagnostics, "at most 100000")) << huge.diagnostics.to_string();
  auto negative = load_robot_text(one_joint("<maxAcceleration>-3</maxAcceleration>\n"), "r.xml");
  EXPECT_FALSE(negative.robot);
  auto zero = load_robot_text(one_joint("<maxAcceleration>0</maxAcceleration>\n"), "r.xml");
  ASSERT_TRUE(zero.robot);
  EXPECT_TRUE(mentions(zero.diagnostics, "maxAcceleration 0 means unknown")) << zero.diagnostics.to_string();
}

TEST(HostileRobot, DtdEntitiesAreNamedNotSilentlyKept) {
  const std::string doctype = "<?xml version=\"1.0\"?>\n<!DOCTYPE Robot [<!ENTITY j \"HeadYaw\">]>\n";
  std::string text = one_joint("");
  text.replace(text.find("<name>A</name>"), 14, "<name>&j;</name>");
  text.replace(text.find("<mirrorPartner>A"), 16, "<mirrorPartner>&j;");
  auto r = load_robot_text(doctype + text, "r.xml");
  EXPECT_TRUE(mentions(r.diagnostics, "r.xml:2: warning: the DOCTYPE declares entities")) << r.diagnostics.to_string();
  EXPECT_TRUE(mentions(r.diagnostics, "entity reference")) << r.diagnostics.to_string();
}

TEST(HostileRobot, RepeatedWarningsAreSummarised) {
  std::string unknown;
  for (int i = 0; i < 5000; ++i) unknown += "<u/>";
  auto r = load_robot_text(one_joint(unknown), "r.xml");
  ASSERT_TRUE(r.robot);
  EXPECT_LE(r.diagnostics.all().size(), 25u);
  EXPECT_TRUE(mentions(r.diagnostics, "4980 more warnings of the kind 'unknown element'")) << r.diagnostics.to_string();
}

TEST(HostileRobot, ManyJointsLoadWithEveryCheck) {
  // the checks are linear: 20,000 joints with L/R twins, couplings and chains named per colour
  std::string joints;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const std::string name = (i % 2 ? "R" : "L") + std::string("J") + std::to_string(i / 2);
    const std::string twin = (i % 2 ? "L" : "R") + std::string("J") + std::to_string(i / 2);
    char colour[8];
    std::snprintf(colour, sizeof colour, "#%06X", i);
    joints += "<Joint><name>" + name + "</name><minBound>-1</minBound><maxBound>1</maxBound><color>" + colour +
              "</color><coupledWith>" + twin + "</coupledWith><couplingType>mirrored</couplingType><indexOrder>" +
              std::to_string(i) + "</indexOrder></Joint>\n";
  }
  auto r = load_robot_text("<Robot><JointNumber>" + std::to_string(n) + "</JointNumber>" + joints + "</Robot>", "r.xml");
  ASSERT_TRUE(r.robot) << r.diagnostics.first_error();
  EXPECT_EQ(r.robot->size(), static_cast<std::size_t>(n));
  EXPECT_EQ(r.robot->mirror_index[0], 1);
  EXPECT_EQ(r.robot->chains.size(), static_cast<std::size_t>(n));
}

}  // namespace
}  // namespace kme
