// executor_test.cpp - running motions: start, tick, timing, the interpolation rule.
#include "kme/executor.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "fixture.hpp"

namespace kme::exec {
namespace {

using test::kLegacyFiles;
using test::kLegacyJoints;
using test::legacy_path;
using test::pose_line;

// the documented rule, written plainly with a linear search (as the core library does it)
bool reference_value(const Executor& ex, std::size_t motion, double scale, const double* p0,
                     double e, double* out) {
  const std::size_t n = ex.pose_count(motion);
  const std::size_t joints = ex.joint_count();
  std::vector<double> c(n + 1, 0.0);
  for (std::size_t k = 0; k < n; ++k) c[k + 1] = c[k] + ex.pose_time(motion, k) * scale;
  if (e >= c[n]) {
    std::memcpy(out, ex.pose(motion, n - 1), joints * sizeof(double));
    return false;
  }
  for (std::size_t k = 0; k < n; ++k) {
    if (!(c[k] <= e && e < c[k + 1])) continue;
    const double span = ex.pose_time(motion, k) * scale;
    const double* b = ex.pose(motion, k);
    const double* a = k == 0 ? p0 : ex.pose(motion, k - 1);
    for (std::size_t j = 0; j < joints; ++j) {
      if (span <= 0) {
        out[j] = b[j];
        continue;
      }
      // every operation rounded on its own, as the rule is written (no fused multiply-add)
      const double u = (e - c[k]) / span;
      const volatile double step = (b[j] - a[j]) * u;
      out[j] = a[j] + step;
    }
    return true;
  }
  ADD_FAILURE() << "no segment holds e = " << e;
  return false;
}

// a made-up current pose, away from every legacy pose
std::vector<double> current_pose(std::size_t joints) {
  std::vector<double> pose(joints);
  for (std::size_t j = 0; j < joints; ++j) pose[j] = 0.3 * std::sin(static_cast<double>(j) + 1.0);
  return pose;
}

// loads one fixture in the original format
#define LOAD_LEGACY(ex, name, file)                                                       \
  do {                                                                                     \
    std::string load_error;                                                                \
    ASSERT_TRUE((ex).load_file((name), legacy_path(file), &load_error)) << load_error;     \
  } while (0)

TEST(ExecutorLegacy, LoadsTheOriginalShapes) {
  Executor ex(kLegacyJoints);
  for (const char* file : kLegacyFiles) LOAD_LEGACY(ex, file, file);

  // pose counts as in the files
  EXPECT_EQ(ex.motion_count(), 3u);
  EXPECT_EQ(ex.pose_count(ex.find("editor-3-decimals.kme")), 5u);
  EXPECT_EQ(ex.pose_count(ex.find("recorded-10hz.kme")), 60u);
  EXPECT_EQ(ex.pose_count(ex.find("script-written.kme")), 2u);

  // a few values and times read exactly
  const std::size_t editor = ex.find("editor-3-decimals.kme");
  EXPECT_EQ(ex.pose(editor, 0)[1], -0.120);
  EXPECT_EQ(ex.pose(editor, 0)[21], 0.020);
  EXPECT_EQ(ex.pose_time(editor, 0), 1.0);
  EXPECT_EQ(ex.pose_time(editor, 4), 0.7);
  const std::size_t kick = ex.find("recorded-10hz.kme");
  EXPECT_EQ(ex.pose(kick, 1)[0], 4.19617e-05);
  EXPECT_EQ(ex.pose_time(kick, 0), 1.0);  // 0.1 s in the file: under 0.2 s, the original KME's 1 s
  const std::size_t script = ex.find("script-written.kme");
  EXPECT_EQ(ex.pose(script, 0)[5], -0.25);
  EXPECT_EQ(ex.pose(script, 1)[3], 0.064);  // "+0.064"
  EXPECT_EQ(ex.pose_time(script, 0), 1.0);  // "1"
}

TEST(ExecutorLegacy, EveryTickMatchesTheDocumentedRuleBitForBit) {
  Executor ex(kLegacyJoints);
  for (const char* file : kLegacyFiles) LOAD_LEGACY(ex, file, file);
  const std::vector<double> p0 = current_pose(kLegacyJoints);
  std::vector<double> out(kLegacyJoints), expected(kLegacyJoints);

  // every sample, several scales, a regular and an irregular clock
  for (std::size_t m = 0; m < ex.motion_count(); ++m) {
    for (double scale : {0.5, 1.0, 1.3, 2.0}) {
      for (int clock = 0; clock < 2; ++clock) {
        ASSERT_TRUE(ex.start(m, scale, p0.data()));
        double e = 0.0;
        for (int i = 0; i < 100000; ++i) {
          const double dt = clock == 0 ? 0.01 : 0.001 * static_cast<double>(1 + (i * 7) % 13);
          e = e + dt;
          const bool more = ex.tick(dt, out.data());
          const bool expected_more =
              reference_value(ex, m, scale, p0.data(), e, expected.data());
          ASSERT_EQ(more, expected_more) << ex.motion_name(m) << " e=" << e;
          for (std::size_t j = 0; j < kLegacyJoints; ++j) {
            ASSERT_EQ(out[j], expected[j]) << ex.motion_name(m) << " e=" << e << " j=" << j;
          }
          if (!more) break;
        }
        EXPECT_FALSE(ex.running());
      }
    }
  }
}

TEST(ExecutorLegacy, FirstTickStartsFromTheCurrentPose) {
  Executor ex(kLegacyJoints);
  LOAD_LEGACY(ex, "getup", "editor-3-decimals.kme");
  const std::vector<double> p0 = current_pose(kLegacyJoints);
  std::vector<double> out(kLegacyJoints);

  // after a microsecond no joint has moved more than a few microradians
  ASSERT_TRUE(ex.start("getup", 1.0, p0.data()));
  ASSERT_TRUE(ex.tick(1e-6, out.data()));
  for (std::size_t j = 0; j < kLegacyJoints; ++j) EXPECT_NEAR(out[j], p0[j], 1e-5) << j;

  // a zero first tick gives the current pose exactly
  ASSERT_TRUE(ex.start("getup", 1.0, p0.data()));
  ASSERT_TRUE(ex.tick(0.0, out.data()));
  EXPECT_EQ(out, p0);
}

TEST(ExecutorLegacy, EndsExactlyAtTheLastPoseAndHoldsIt) {
  Executor ex(kLegacyJoints);
  LOAD_LEGACY(ex, "kick", "recorded-10hz.kme");
  const std::vector<double> p0 = current_pose(kLegacyJoints);
  std::vector<double> out(kLegacyJoints);
  const std::size_t kick = ex.find("kick");
  const double* last = ex.pose(kick, ex.pose_count(kick) - 1);
  const std::vector<double> last_pose(last, last + kLegacyJoints);

  // tick at 100 Hz until the end
  ASSERT_TRUE(ex.start(kick, 1.0, p0.data()));
  int ticks = 0;
  while (ex.tick(0.01, out.data())) ASSERT_LT(++ticks, 10000);
  EXPECT_FALSE(ex.running());
  EXPECT_EQ(out, last_pose);
  EXPECT_GE(ex.elapsed(), ex.duration());

  // later ticks keep returning false with the last pose
  std::fill(out.begin(), out.end(), 99.0);
  EXPECT_FALSE(ex.tick(0.01, out.data()));
  EXPECT_EQ(out, last_pose);
}

TEST(ExecutorLegacy, DurationIsTheSumOfTimesTimesTheScale) {
  Executor ex(kLegacyJoints);
  LOAD_LEGACY(ex, "getup", "editor-3-decimals.kme");
  const std::vector<double> p0 = current_pose(kLegacyJoints);

  // nominal: 1 + 1 + 1 + 1 + 0.7 seconds
  ASSERT_TRUE(ex.start("getup", 1.0, p0.data()));
  const double nominal = ex.duration();
  EXPECT_DOUBLE_EQ(nominal, 4.7);

  // scale 2 doubles it exactly, scale 0.5 halves it
  ASSERT_TRUE(ex.start("getup", 2.0, p0.data()));
  EXPECT_EQ(ex.duration(), 2.0 * nominal);
  ASSERT_TRUE(ex.start("getup", 0.5, p0.data()));
  EXPECT_EQ(ex.duration(), 0.5 * nominal);

  // any scale: the sum of the scaled times in file order
  ASSERT_TRUE(ex.start("getup", 1.3, p0.data()));
  double sum = 0.0;
  for (std::size_t k = 0; k < 5; ++k) sum = sum + ex.pose_time(0, k) * 1.3;
  EXPECT_EQ(ex.duration(), sum);
}

TEST(ExecutorTiming, HalfTimeOfOneSegmentIsTheMidpoint) {
  Executor ex(3);
  std::string err;
  ASSERT_TRUE(ex.load_text("one", pose_line({2.0, 4.0, -6.0}, 1.0), &err)) << err;
  const double p0[3] = {0.0, 1.0, 2.0};
  double out[3] = {};

  // nominal speed: midpoint at 0.5 s
  ASSERT_TRUE(ex.start("one", 1.0, p0));
  ASSERT_TRUE(ex.tick(0.5, out));
  EXPECT_EQ(out[0], 1.0);
  EXPECT_EQ(out[1], 2.5);
  EXPECT_EQ(out[2], -2.0);

  // twice as slow: midpoint at 1 s, end at 2 s
  ASSERT_TRUE(ex.start("one", 2.0, p0));
  ASSERT_TRUE(ex.tick(1.0, out));
  EXPECT_EQ(out[0], 1.0);
  EXPECT_EQ(out[1], 2.5);
  ASSERT_TRUE(ex.tick(0.5, out));
  EXPECT_EQ(out[0], 1.5);
  EXPECT_FALSE(ex.tick(0.5, out));
  EXPECT_EQ(out[0], 2.0);
  EXPECT_EQ(out[2], -6.0);
}

TEST(ExecutorTiming, KmeTimesUnderAFifthOfASecondPlayAsOneSecondAsTheOriginalDid) {
  Executor ex(1);
  std::string err;
  ASSERT_TRUE(ex.load_text("m", pose_line({2.0}, 1.0) + pose_line({10.0}, 0.0) +
                                    pose_line({20.0}, 0.19) + pose_line({22.0}, 0.2), &err)) << err;
  EXPECT_EQ(ex.pose_time(0, 1), 1.0);
  EXPECT_EQ(ex.pose_time(0, 2), 1.0);
  EXPECT_EQ(ex.pose_time(0, 3), 0.2);  // 0.2 itself as written
  const double p0[1] = {0.0};
  double out[1] = {};
  ASSERT_TRUE(ex.start("m", 1.0, p0));
  EXPECT_DOUBLE_EQ(ex.duration(), 3.2);
  ASSERT_TRUE(ex.tick(0.5, out));
  EXPECT_EQ(out[0], 1.0);
  ASSERT_TRUE(ex.tick(0.5, out));
  EXPECT_EQ(out[0], 2.0);
  ASSERT_TRUE(ex.tick(0.5, out));
  EXPECT_EQ(out[0], 6.0);  // halfway from 2 to 10 in the second (1 s) segment
}

TEST(ExecutorTiming, ZeroTimeSegmentsOfAKmxMotionArePassedOverInstantly) {
  Executor ex(1);
  std::string err;
  const std::string head = "kmx%1\napproach%1\njoint%a%-100%100%1e6%-1%1\n";
  ASSERT_TRUE(ex.load_text("m", head + "pose%linear%1%2\npose%linear%0%10\npose%linear%1%20\n", &err)) << err;
  const double p0[1] = {0.0};
  double out[1] = {};
  // halfway into the first segment, then (the instant segment at the joint's 1e6 rad/s) halfway to the last
  ASSERT_TRUE(ex.start("m", 1.0, p0));
  EXPECT_NEAR(ex.duration(), 2.0, 1e-5);
  ASSERT_TRUE(ex.tick(0.5, out));
  EXPECT_NEAR(out[0], 1.0, 1e-9);
  ASSERT_TRUE(ex.tick(0.5, out));
  ASSERT_TRUE(ex.tick(0.5, out));
  EXPECT_NEAR(out[0], 15.0, 1e-4);
}

// .kmx version 2: a pose's stiffness, from the transition into it on, until another pose sets it
TEST(ExecutorStiffness, APosesStiffnessHoldsFromTheTransitionIntoItOn) {
  Executor ex(2);
  std::string err;
  const std::string head = "kmx%2\napproach%1\njoint%a%-10%10%1e6%-1%1\njoint%b%-10%10%1e6%-1%1\n";
  ASSERT_TRUE(ex.load_text("m", head + "pose%linear%1%1%1\npose%linear%1%2%2\nstiffness%0%\npose%linear%1%3%3\nstiffness%%0.5\n", &err))
      << err;
  const double* set = ex.pose_stiffness(0, 1);
  ASSERT_NE(set, nullptr);
  EXPECT_EQ(set[0], 0.0);
  EXPECT_TRUE(std::isnan(set[1]));
  double s[2] = {-1, -1};
  EXPECT_FALSE(ex.stiffness(s));  // idle
  const double p0[2] = {1, 1};
  double out[2] = {};
  ASSERT_TRUE(ex.start("m", 1.0, p0));
  ASSERT_TRUE(ex.tick(0.5, out));  // pose 1: none set yet
  ASSERT_TRUE(ex.stiffness(s));
  EXPECT_TRUE(std::isnan(s[0]) && std::isnan(s[1]));
  ASSERT_TRUE(ex.tick(1.0, out));  // pose 2: joint a limp
  ASSERT_TRUE(ex.stiffness(s));
  EXPECT_EQ(s[0], 0.0);
  EXPECT_TRUE(std::isnan(s[1]));
  ASSERT_TRUE(ex.tick(1.0, out));  // pose 3: b at 0.5, a still limp
  ASSERT_TRUE(ex.stiffness(s));
  EXPECT_EQ(s[0], 0.0);
  EXPECT_EQ(s[1], 0.5);
  EXPECT_FALSE(ex.tick(1.0, out));  // finished: what the last pose left
  ASSERT_TRUE(ex.stiffness(s));
  EXPECT_EQ(s[1], 0.5);
  // a motion without stiffness says so
  ASSERT_TRUE(ex.load_text("plain", "kmx%1\napproach%1\njoint%a%-10%10%1e6%-1%1\njoint%b%-10%10%1e6%-1%1\npose%linear%1%1%1\n", &err));
  EXPECT_EQ(ex.pose_stiffness(ex.find("plain"), 0), nullptr);
  ASSERT_TRUE(ex.start("plain", 1.0, p0));
  EXPECT_FALSE(ex.stiffness(s));
  // refused with the line: outside 0..1, a stiffness line that follows no pose, a wrong count
  EXPECT_FALSE(ex.load_text("bad", head + "pose%linear%1%1%1\nstiffness%1.5%\n", &err));
  EXPECT_NE(err.find("bad:6: stiffness 1 is outside 0..1"), std::string::npos) << err;
  EXPECT_FALSE(ex.load_text("bad", head + "stiffness%1%1\npose%linear%1%1%1\n", &err));
  EXPECT_NE(err.find("bad:5: a stiffness line belongs right after its pose"), std::string::npos) << err;
  EXPECT_FALSE(ex.load_text("bad", head + "pose%linear%1%1%1\nstiffness%1\n", &err));
  EXPECT_NE(err.find("expected 'stiffness%s1%...%s2'"), std::string::npos) << err;
  EXPECT_FALSE(ex.load_text("bad", "kmx%3\n", &err));
  EXPECT_NE(err.find("version 1 or 2"), std::string::npos) << err;
}

TEST(ExecutorTiming, ElapsedIsTheSumOfTicksAndBadDtCountsAsZero) {
  Executor ex(1);
  std::string err;
  ASSERT_TRUE(ex.load_text("m", pose_line({1.0}, 10.0), &err)) << err;
  const double p0[1] = {0.0};
  double out[1] = {};
  ASSERT_TRUE(ex.start("m", 1.0, p0));

  // elapsed adds every dt
  ASSERT_TRUE(ex.tick(0.25, out));
  ASSERT_TRUE(ex.tick(0.5, out));
  EXPECT_EQ(ex.elapsed(), 0.75);

  // negative and NaN dt leave time where it is
  ASSERT_TRUE(ex.tick(-1.0, out));
  ASSERT_TRUE(ex.tick(std::numeric_limits<double>::quiet_NaN(), out));
  EXPECT_EQ(ex.elapsed(), 0.75);
  EXPECT_EQ(out[0], 0.075);
}

TEST(ExecutorStart, RejectsBadScalesAndPosesAndChangesNothing) {
  Executor ex(2);
  std::string err;
  ASSERT_TRUE(ex.load_text("m", pose_line({1.0, 1.0}, 1.0), &err)) << err;
  // the longest motion that loads: 24 transitions of the longest time, 24 h
  std::string longest;
  for (int i = 0; i < 24; ++i) longest += pose_line({1.0, 1.0}, 3600);
  ASSERT_TRUE(ex.load_text("huge", longest, &err)) << err;
  const double p0[2] = {0.0, 0.0};
  const double nan_pose[2] = {0.0, std::numeric_limits<double>::quiet_NaN()};
  const double inf = std::numeric_limits<double>::infinity();

  // time scales that are not finite and positive
  for (double scale : {0.0, -0.0, -1.0, inf, -inf, std::numeric_limits<double>::quiet_NaN()}) {
    EXPECT_FALSE(ex.start("m", scale, p0)) << scale;
  }
  // unknown motions, missing or non-finite current poses, an overflowing duration
  EXPECT_FALSE(ex.start("nope", 1.0, p0));
  EXPECT_FALSE(ex.start(std::size_t{7}, 1.0, p0));
  EXPECT_FALSE(ex.start(Executor::npos, 1.0, p0));
  EXPECT_FALSE(ex.start("m", 1.0, nullptr));
  EXPECT_FALSE(ex.start("m", 1.0, nan_pose));
  EXPECT_FALSE(ex.start("huge", 1e305, p0));
  EXPECT_FALSE(ex.running());
  EXPECT_EQ(ex.current_motion(), Executor::npos);

  // a failed start leaves the running motion as it was
  double out[2] = {};
  ASSERT_TRUE(ex.start("m", 2.0, p0));
  ASSERT_TRUE(ex.tick(1.0, out));
  EXPECT_FALSE(ex.start("m", 0.0, p0));
  EXPECT_FALSE(ex.start("huge", 1e305, p0));
  ASSERT_TRUE(ex.tick(0.5, out));
  EXPECT_EQ(out[0], 0.75);
  EXPECT_EQ(ex.duration(), 2.0);
}

TEST(ExecutorStart, FindsMotionsByAnyStringTypeAndByIndex) {
  Executor ex(1);
  std::string err;
  ASSERT_TRUE(ex.load_text("walk", pose_line({1.0}, 1.0), &err)) << err;
  ASSERT_TRUE(ex.load_text("kick", pose_line({2.0}, 1.0), &err)) << err;
  const double p0[1] = {0.0};

  // names as literal, std::string and std::string_view
  const std::string kick = "kick";
  EXPECT_EQ(ex.find("walk"), 0u);
  EXPECT_EQ(ex.find(kick), 1u);
  EXPECT_EQ(ex.find(std::string_view("kickx", 4)), 1u);
  EXPECT_EQ(ex.find("Kick"), Executor::npos);
  EXPECT_TRUE(ex.has_motion("walk"));
  EXPECT_FALSE(ex.has_motion(""));

  // starting by name or index picks the same motion
  ASSERT_TRUE(ex.start(kick, 1.0, p0));
  EXPECT_EQ(ex.current_motion(), 1u);
  ASSERT_TRUE(ex.start(std::size_t{0}, 1.0, p0));
  EXPECT_EQ(ex.current_motion(), 0u);
}

TEST(ExecutorStart, RestartingWhileRunningBeginsFromTheGivenPose) {
  Executor ex(1);
  std::string err;
  ASSERT_TRUE(ex.load_text("m", pose_line({10.0}, 1.0), &err)) << err;
  const double p0[1] = {0.0};
  double out[1] = {};
  ASSERT_TRUE(ex.start("m", 1.0, p0));
  ASSERT_TRUE(ex.tick(0.5, out));

  // restart from where the robot is now
  ASSERT_TRUE(ex.start("m", 1.0, out));
  EXPECT_EQ(ex.elapsed(), 0.0);
  ASSERT_TRUE(ex.tick(0.5, out));
  EXPECT_EQ(out[0], 7.5);
}

TEST(ExecutorStart, StopAndIdleTicksLeaveTheOutputUntouched) {
  Executor ex(1);
  std::string err;
  ASSERT_TRUE(ex.load_text("m", pose_line({10.0}, 1.0), &err)) << err;
  const double p0[1] = {0.0};
  double out[1] = {-1.0};

  // nothing started yet
  EXPECT_FALSE(ex.running());
  EXPECT_FALSE(ex.tick(0.1, out));
  EXPECT_EQ(out[0], -1.0);

  // stopped mid-motion
  ASSERT_TRUE(ex.start("m", 1.0, p0));
  ASSERT_TRUE(ex.tick(0.5, out));
  ex.stop();
  EXPECT_FALSE(ex.running());
  out[0] = -1.0;
  EXPECT_FALSE(ex.tick(0.1, out));
  EXPECT_EQ(out[0], -1.0);
}

TEST(ExecutorStart, ReplacingAMotionKeepsItsIndexAndStopsIt) {
  Executor ex(1);
  std::string err;
  ASSERT_TRUE(ex.load_text("a", pose_line({1.0}, 1.0), &err)) << err;
  ASSERT_TRUE(ex.load_text("b", pose_line({2.0}, 1.0), &err)) << err;
  const double p0[1] = {0.0};
  double out[1] = {};

  // replacing the running motion stops it
  ASSERT_TRUE(ex.start("a", 1.0, p0));
  ASSERT_TRUE(ex.load_text("a", pose_line({5.0}, 1.0) + pose_line({6.0}, 1.0), &err)) << err;
  EXPECT_FALSE(ex.running());
  EXPECT_EQ(ex.find("a"), 0u);
  EXPECT_EQ(ex.pose_count(0), 2u);

  // loading another motion while one runs does not disturb it
  ASSERT_TRUE(ex.start("a", 1.0, p0));
  ASSERT_TRUE(ex.load_text("c", pose_line({3.0}, 1.0), &err)) << err;
  ASSERT_TRUE(ex.tick(1.5, out));
  EXPECT_EQ(out[0], 5.5);
}

}  // namespace
}  // namespace kme::exec
