#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "kme/formats/motion_file.hpp"
#include "kme/numbers.hpp"
#include "test_util.hpp"

namespace kme {
namespace {

using ::testing::HasSubstr;
using test::bundled;

MotionReadResult read_kme(const std::string& text, const RobotDescription* robot = nullptr) {
  return read_motion_text(text, MotionFormat::legacy_kme, "m.kme", robot);
}

std::string kme_line(int values, double v = 0.1, const std::string& time = "1.0", const std::string& prefix = "play") {
  std::string s = prefix;
  for (int i = 0; i < values; ++i) s += "%" + std::to_string(v);
  return s + "%" + time + "\n";
}

// every fixture in the shapes of the original files, as testing/data/legacy/outcomes.txt says
TEST(LegacyKme, ReadsEveryShapeOfTheOriginalFilesAsTheManifestSays) {
  const auto outcomes = kme::testing::kme_outcomes();
  ASSERT_GE(outcomes.size(), 9u);
  for (const auto& o : outcomes) {
    SCOPED_TRACE(o.file);
    auto r = read_motion_file(test::legacy(o.file), nullptr);
    ASSERT_TRUE(r.motion) << r.diagnostics.to_string();
    EXPECT_EQ(r.motion->robot, "nao-rc");  // 22 values (+ time)
    if (o.read) {
      EXPECT_FALSE(r.diagnostics.has_errors()) << r.diagnostics.to_string();
      EXPECT_EQ(r.diagnostics.warning_count(), o.warnings) << r.diagnostics.to_string();
      EXPECT_EQ(r.motion->poses.size(), o.poses);
      EXPECT_NEAR(r.motion->duration(), o.duration, 1e-9);
    } else {
      ASSERT_TRUE(r.diagnostics.has_errors());
      EXPECT_THAT(r.diagnostics.first_error(), HasSubstr(o.file + ":" + std::to_string(o.refused_line) + ": error: "));
    }
  }
  // and the manifest names every fixture there is
  std::size_t files = 0;
  for (const auto& e : std::filesystem::directory_iterator(kme::testing::fixture("legacy")))
    files += e.path().extension() == ".kme";
  EXPECT_EQ(files, outcomes.size());
}

TEST(LegacyKme, TimesUnderAFifthOfASecondPlayAsOneSecondAsTheOriginalDid) {
  // the original KME server played a time under 0.2 s (the original editor's 0) as 1 s
  auto r = read_motion_file(test::legacy("zero-times.kme"), nullptr);
  ASSERT_TRUE(r.motion) << r.diagnostics.to_string();
  for (const auto& p : r.motion->poses) EXPECT_EQ(p.time, 1.0);
  ASSERT_EQ(r.diagnostics.warning_count(), 1u) << r.diagnostics.to_string();  // said once for the file
  EXPECT_THAT(r.diagnostics.to_string(), HasSubstr("4 poses with times under 0.2 s play as 1 s, as the original KME did"));
  EXPECT_THAT(r.diagnostics.to_string(), HasSubstr("zero-times.kme:1:"));
  // literal times when asked
  MotionReadOptions literal_times;
  literal_times.literal_times = true;
  auto literal = read_motion_file(test::legacy("zero-times.kme"), nullptr, std::nullopt, literal_times);
  ASSERT_TRUE(literal.motion);
  for (const auto& p : literal.motion->poses) EXPECT_EQ(p.time, 0.0);
  EXPECT_EQ(literal.diagnostics.warning_count(), 0u);
  // 0.2 itself, and every other format, as written
  auto edge = read_motion_text(kme_line(22, 0.1, "0.2") + kme_line(22, 0.1, "0.19"), MotionFormat::legacy_kme, "e.kme", nullptr);
  ASSERT_TRUE(edge.motion);
  EXPECT_EQ(edge.motion->poses[0].time, 0.2);
  EXPECT_EQ(edge.motion->poses[1].time, 1.0);
  EXPECT_EQ(original_transition_time(0.0), 1.0);
  EXPECT_EQ(original_transition_time(0.25), 0.25);
}

TEST(LegacyKme, ValuesInIndexOrderWithTimeLast) {
  auto r = read_motion_file(test::legacy("editor-3-decimals.kme"), nullptr);
  ASSERT_TRUE(r.motion);
  const auto& p0 = r.motion->poses[0];
  EXPECT_DOUBLE_EQ(*p0.values[1], -0.120);   // HeadPitch
  EXPECT_DOUBLE_EQ(*p0.values[21], 0.020);   // RElbowRoll
  EXPECT_DOUBLE_EQ(p0.time, 1.0);
  EXPECT_EQ(p0.source_line, 1);
  EXPECT_DOUBLE_EQ(r.motion->poses[4].time, 0.7);
  // scientific notation, as the recordings have it
  auto kick = read_motion_file(test::legacy("recorded-10hz.kme"), nullptr);
  EXPECT_DOUBLE_EQ(*kick.motion->poses[2].values[0], 4.19617e-05);
  EXPECT_DOUBLE_EQ(kick.motion->poses[2].time, 1.0);  // 0.1 as recorded: the original KME's 1 s
  // bare integers and + signs, as scripts write them
  auto script = read_motion_file(test::legacy("script-written.kme"), nullptr);
  EXPECT_DOUBLE_EQ(*script.motion->poses[1].values[3], 0.064);  // "+0.064"
  EXPECT_DOUBLE_EQ(*script.motion->poses[0].values[0], 0.0);    // "0"
  EXPECT_DOUBLE_EQ(script.motion->poses[0].time, 1.0);          // "1"
}

TEST(LegacyKme, OutOfLimitValuesAreKeptAndReportedByChecksNotByTheReader) {
  auto rc = bundled("nao-rc");
  // LElbowYaw (index 4) = -1.58 is fine; HeadYaw 3.0 is outside
  auto r = read_kme(kme_line(22, 3.0), &rc);
  ASSERT_TRUE(r.motion);
  EXPECT_FALSE(r.diagnostics.has_errors());
  EXPECT_DOUBLE_EQ(*r.motion->poses[0].values[0], 3.0);
}

TEST(LegacyKme, AcceptsWhatTheOriginalToolsAccepted) {
  auto rc = bundled("nao-rc");
  std::string v = "%0.1%-0.2%+0.064%4.19617e-05%0%1";  // 6 values with signs, exponent, integers
  std::string rest;
  for (int i = 0; i < 16; ++i) rest += "%0.0";
  std::string text = "play" + v + rest + "%1\r\n" +   // CRLF
                     "pose" + v + rest + "%0.5%\n" +  // pose prefix, trailing %
                     "\n" +                           // blank line
                     "# a comment\n" +                // comment
                     "play" + v + rest + "%2\n\0" +   // trailing NUL as the server sent
                     "play" + v + rest + "%1.000play" + v + rest + "%1.000";  // glued, no final newline
  auto r = read_kme(text, &rc);
  ASSERT_TRUE(r.motion);
  EXPECT_FALSE(r.diagnostics.has_errors()) << r.diagnostics.to_string();
  ASSERT_EQ(r.motion->poses.size(), 5u);
  EXPECT_DOUBLE_EQ(*r.motion->poses[0].values[2], 0.064);
  EXPECT_DOUBLE_EQ(r.motion->poses[1].time, 0.5);
  EXPECT_DOUBLE_EQ(r.motion->poses[2].time, 2.0);
  EXPECT_EQ(r.motion->poses[4].source_line, 6);
}

TEST(LegacyKme, LinesWithoutTimeGetOneSecondAndAWarning) {
  auto rc = bundled("nao-rc");
  std::string line = "play";
  for (int i = 0; i < 22; ++i) line += "%0.1";
  auto r = read_kme(line + "\n", &rc);
  ASSERT_EQ(r.motion->poses.size(), 1u);
  EXPECT_DOUBLE_EQ(r.motion->poses[0].time, 1.0);
  ASSERT_EQ(r.diagnostics.warning_count(), 1u);
  EXPECT_THAT(r.diagnostics.to_string(), HasSubstr("m.kme:1: warning: no transition time after the 22 values; 1 s assumed"));
}

TEST(LegacyKme, ChoosesTheRobotByValueCount) {
  EXPECT_EQ(read_kme(kme_line(22)).motion->robot, "nao-rc");
  EXPECT_EQ(read_kme(kme_line(25)).motion->robot, "nao-v6");
  EXPECT_EQ(read_kme(kme_line(26)).motion->robot, "nao-academics");
  auto r = read_kme(kme_line(7));
  EXPECT_FALSE(r.motion);
  EXPECT_THAT(r.diagnostics.first_error(), HasSubstr("8 numbers per pose match no bundled robot; say which robot with --robot"));
}

// --- bad files: each with its expected error text

struct BadFile {
  const char* label;
  std::string text;
  std::size_t poses_kept;
  const char* error;
};

class BadKmeFile : public ::testing::TestWithParam<BadFile> {};

TEST_P(BadKmeFile, ReportsLineAndReasonAndKeepsTheRest) {
  auto rc = bundled("nao-rc");
  const auto& c = GetParam();
  auto r = read_kme(c.text, &rc);
  EXPECT_THAT(r.diagnostics.to_string(), HasSubstr(c.error)) << c.label;
  EXPECT_TRUE(r.diagnostics.has_errors()) << c.label;
  ASSERT_TRUE(r.motion) << c.label;
  EXPECT_EQ(r.motion->poses.size(), c.poses_kept) << c.label;
}

INSTANTIATE_TEST_SUITE_P(
    Files, BadKmeFile,
    ::testing::Values(
        BadFile{"wrong count", kme_line(22) + kme_line(20) + kme_line(22), 2,
                "m.kme:2: error: has 21 numbers, expected 22 joint values and a time for robot nao-rc; skipped"},
        BadFile{"non-numeric", kme_line(22) + "play%0.1%abc" + kme_line(20).substr(4), 1,
                "m.kme:2: error: field 2 ('abc') is not a number; skipped"},
        BadFile{"NaN", kme_line(22) + kme_line(22, 0, "nan"), 1, "m.kme:2: error: field 23 is nan, not a finite number; skipped"},
        BadFile{"infinity", "play%inf" + kme_line(21).substr(4), 0, "m.kme:1: error: field 1 is inf, not a finite number"},
        BadFile{"empty field", "play%%0.1" + kme_line(21).substr(4), 0, "m.kme:1: error: field 1 is empty (two % in a row)"},
        BadFile{"negative time", kme_line(22, 0.1, "-1"), 0, "m.kme:1: error: transition time -1 is negative"},
        BadFile{"truncated", kme_line(22) + kme_line(22).substr(0, 40), 1, "m.kme:2: error: has 4 numbers"},
        BadFile{"1 MiB line", kme_line(22) + std::string(1 << 20, '1') + "\n" + kme_line(22), 2,
                "m.kme:2: error: a pose of 1048576 bytes (limit 65536); skipped"},
        BadFile{"binary", kme_line(22) + std::string("\x7f" "ELF\x02\x01\x01\0\0\0", 10) + "\n" + kme_line(22), 1,
                "m.kme:2: error: binary data, not a .kme text file; the rest of the file was not read"},
        BadFile{"not a pose", kme_line(22) + "hello world\n", 1, "m.kme:2: error: 'hello world' is not a pose"},
        BadFile{"a number too large", kme_line(22) + "play%1e999" + kme_line(21).substr(4), 1,
                "m.kme:2: error: field 1 ('1e999') is too large, not a finite number; skipped"},
        BadFile{"wrong robot", kme_line(26) + kme_line(26), 0,
                "no line has the value count of robot nao-rc (22 values + time); is this file for another robot? say --robot"}),
    test::LabelName());

TEST(LegacyKme, MissingAndEmptyFiles) {
  auto missing = read_motion_file("/nonexistent/x.kme", nullptr);
  EXPECT_FALSE(missing.motion);
  EXPECT_THAT(missing.diagnostics.first_error(), HasSubstr("/nonexistent/x.kme: error: cannot open for reading"));
  auto rc = bundled("nao-rc");
  // a .kme file without poses is no motion (the executor refuses it too)
  for (const char* text : {"", "# only a comment\n\r\n"}) {
    auto empty = read_kme(text, &rc);
    EXPECT_TRUE(empty.diagnostics.has_errors());
    EXPECT_THAT(empty.diagnostics.first_error(), HasSubstr("m.kme: error: the file holds no poses"));
  }
}

TEST(LegacyKme, ExportIsPlainDecimalsOnePosePerLine) {
  auto rc = bundled("nao-rc");
  std::string line = "play";
  for (int i = 0; i < 22; ++i) line += "%4.19617e-05";
  auto r = read_kme(line + "%0.3\n", &rc);
  auto w = write_motion_text(*r.motion, &rc, MotionFormat::legacy_kme);
  EXPECT_FALSE(w.diagnostics.has_errors());
  EXPECT_EQ(w.text.rfind("play%0.0000419617%", 0), 0u) << w.text;
  EXPECT_THAT(w.text, ::testing::EndsWith("%0.3\n"));
  EXPECT_EQ(w.text.find('e'), std::string::npos);  // no exponents for the original executor
}

TEST(LegacyKme, ExportFillsPartialPosesWithTheValueReached) {
  auto rc = bundled("nao-rc");
  Motion m = test::empty_motion(rc);
  Pose a;
  a.values.assign(22, 0.5);
  Pose b = a;
  b.values.assign(22, std::nullopt);
  b.values[0] = 1.0;
  m.poses = {a, b};
  auto w = write_motion_text(m, &rc, MotionFormat::legacy_kme);
  EXPECT_THAT(w.diagnostics.to_string(), HasSubstr("pose 2 is partial"));
  auto back = read_kme(w.text, &rc);
  EXPECT_DOUBLE_EQ(*back.motion->poses[1].values[0], 1.0);
  EXPECT_DOUBLE_EQ(*back.motion->poses[1].values[1], 0.5);
}

TEST(Numbers, OverflowIsInfiniteUnderflowIsZeroAndHugeValuesPrintInFull) {
  EXPECT_EQ(format_double(-0.0), "0");  // files never say "-0" (issue 25)
  EXPECT_EQ(format_fixed(-0.0001, 3), "0.000");
  EXPECT_EQ(parse_double("1e400"), HUGE_VAL);
  EXPECT_EQ(parse_double("-1e400"), -HUGE_VAL);
  EXPECT_EQ(parse_double("1e-400"), 0.0);
  EXPECT_FALSE(parse_double("1e4x"));
  auto big = format_plain(1e308);
  EXPECT_EQ(big.find("nan"), std::string::npos);
  EXPECT_EQ(parse_double(big), 1e308);
  EXPECT_EQ(format_plain(0.09999999999999998), "0.1");  // no exact short form: trailing zeros dropped
  EXPECT_EQ(format_fixed(-1e300, 1).substr(0, 3), "-10");
}

TEST(LegacyKme, ExportLosesLessThanAMicroradian) {
  auto rc = bundled("nao-rc");
  Motion m = test::empty_motion(rc);
  Pose p;
  for (int j = 0; j < 22; ++j) p.values.push_back(std::sin(j * 1.2345678901) * 1.7 + 1e-9 * j);
  p.time = 1.0 / 3.0;
  m.poses = {p};
  auto back = read_kme(write_motion_text(m, &rc, MotionFormat::legacy_kme).text, &rc);
  for (int j = 0; j < 22; ++j) EXPECT_NEAR(*back.motion->poses[0].values[j], *p.values[j], 1e-6);
  EXPECT_NEAR(back.motion->poses[0].time, p.time, 1e-6);
}

TEST(LegacyKme, GoldenExportOfTheEditorsShape) {
  auto rc = bundled("nao-rc");
  auto r = read_motion_file(test::legacy("editor-3-decimals.kme"), &rc);
  auto w = write_motion_text(*r.motion, &rc, MotionFormat::legacy_kme);
  EXPECT_EQ(w.text, test::read_text(test::testdata("golden/editor-3-decimals.kme")));
}

}  // namespace
}  // namespace kme
