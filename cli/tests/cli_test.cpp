// Runs the built `kme` program and checks exit codes, stdout and stderr.
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "kme/testing/fixtures.hpp"
#include "kme/testing/kme_cli_test.hpp"
#include <nlohmann/json.hpp>

#include "kme/check.hpp"
#include "kme/formats/motion_file.hpp"
#include "kme/numbers.hpp"
#include "kme/robot.hpp"

extern char** environ;

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

// KME's own files in the shapes of the original ones (testing/data/legacy)
std::string legacy(const std::string& name) { return kme::testing::legacy_fixture(name); }
// the original editor's, a sensor recording's and a script's shape, all read without findings
const std::vector<std::string> samples = {"editor-3-decimals.kme", "recorded-10hz.kme", "script-written.kme"};

using kme::testing::slurp;
using kme::testing::one_line;
using kme::testing::spit;

using Result = kme::testing::ProgramRun;

int count_lines(const std::string& text) {
  int n = 0;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) n += !line.empty();
  return n;
}


// sum of the last %-field of every line of a .kme file
double kme_duration(const std::string& text) {
  double total = 0;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.empty()) continue;
    total += kme::original_transition_time(std::stod(line.substr(line.rfind('%') + 1)));  // as the original played it
  }
  return total;
}

class Cli : public kme::testing::KmeCliTest {
 protected:
  // a copy of editor-3-decimals.kme whose line 2 has a non-numeric field
  std::string bad_getup() const {
    std::istringstream in(slurp(legacy("editor-3-decimals.kme")));
    std::string text, line;
    for (int n = 1; std::getline(in, line); ++n) {
      if (n == 2) line.replace(line.find('%', 5), 0, "%abc");  // play%v1%abc%v2...: 24 fields, one not a number
      text += line + "\n";
    }
    return write("bad.kme", text);
  }
};

kme::Motion read_back(const std::string& file, std::optional<kme::MotionFormat> format = std::nullopt) {
  auto r = kme::read_motion_file(file, nullptr, format);
  EXPECT_FALSE(r.diagnostics.has_errors()) << r.diagnostics.to_string();
  EXPECT_TRUE(r.motion.has_value()) << file;
  return r.motion ? *r.motion : kme::Motion{};
}

void expect_near_motion(const kme::Motion& a, const kme::Motion& b, double tolerance = 1e-6) {
  ASSERT_EQ(a.joints, b.joints);
  ASSERT_EQ(a.poses.size(), b.poses.size());
  for (std::size_t p = 0; p < a.poses.size(); ++p) {
    EXPECT_NEAR(a.poses[p].time, b.poses[p].time, tolerance) << "pose " << p + 1;
    ASSERT_EQ(a.poses[p].values.size(), b.poses[p].values.size());
    for (std::size_t j = 0; j < a.poses[p].values.size(); ++j) {
      ASSERT_EQ(a.poses[p].values[j].has_value(), b.poses[p].values[j].has_value());
      if (a.poses[p].values[j]) {
        EXPECT_NEAR(*a.poses[p].values[j], *b.poses[p].values[j], tolerance) << "pose " << p + 1 << " " << a.joints[j];
      }
    }
  }
}

// ---- top level ----------------------------------------------------------------------------

TEST_F(Cli, FormatsListsEveryFormatWithWhatItCannotHold) {
  auto r = kme({"formats"});
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* line : {"kme  .kme  Original KME (read and write)", "kmotion  .kmotion  KME native (read and write)",
                           "csv  .csv  CSV (read and write)", "pos  .pos  rUNSWift pos (read and write)",
                           "webots  .motion  Webots motion (read and write)", "loses:  nothing"})
    EXPECT_NE(r.out.find(line), std::string::npos) << line << "\n" << r.out;
  auto doc = kme_json({"formats", "--json"});
  ASSERT_TRUE(doc.is_array());
  ASSERT_EQ(doc.size(), kme::motion_formats().size()) << doc;
  ASSERT_GE(doc.size(), 5u) << doc;
  EXPECT_EQ(doc[0]["name"], "kme");
  EXPECT_NE(doc[0]["loses"].get<std::string>().find("Bezier handles"), std::string::npos) << doc;
  EXPECT_EQ(doc[3]["write"], true);  // rUNSWift .pos
  EXPECT_EQ(doc[8]["write"], false);  // B-Human .mof
  // every input format option of every command says where the list is
  for (const char* command : {"info", "check", "convert", "fix", "robust", "sample", "compile", "play", "balance"}) {
    auto help = kme({command, "--help"});
    EXPECT_NE(help.out.find("--format"), std::string::npos) << command << "\n" << help.out;
  }
}

// a motion of a play_motion2 file edited and written back into it: that motion replaced, the other
// kept line for line; without --into an existing container is not written over
TEST_F(Cli, ConvertIntoReplacesOneMotionOfAnExistingFile) {
  const std::string file = write("robot_motions.yaml", slurp(kme::testing::fixture("foreign/two-motions.yaml")));
  auto r = kme({"convert", "--motion", "wave", file, path("wave.kmotion")});
  ASSERT_EQ(r.code, 0) << r.err;
  r = kme({"scale", path("wave.kmotion"), file, "2"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("kme convert --into NAME"), std::string::npos) << r.err;
  r = kme({"scale", path("wave.kmotion"), file, "2", "--into", "wave"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("motion 'wave' replaced"), std::string::npos) << r.err;
  const std::string now = slurp(file);
  EXPECT_NE(now.find("times_from_start: [1.6, 4, 7]"), std::string::npos) << now;
  EXPECT_NE(now.find("      reach:\n        joints: [torso_lift_joint, arm_1_joint]\n"), std::string::npos) << now;
  r = kme({"--motion", "reach", "info", file});
  EXPECT_EQ(r.code, 0) << r.err;
  // --into needs an existing file of a format that holds several
  r = kme({"convert", path("wave.kmotion"), path("new.yaml"), "--into", "wave"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("does not exist"), std::string::npos) << r.err;
  r = kme({"convert", path("wave.kmotion"), path("w.motion"), "--into", "wave"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("--into writes one motion into a file that holds several (bhuman-keyframes, robotis, play_motion2)"),
            std::string::npos)
      << r.err;
}

// a B-Human get-up edited and written back into its keyframeMotionEngine.cfg: its keyframes'
// durations rewritten where they stand, the rest of the file as it was
TEST_F(Cli, ConvertIntoWritesABHumanMotionBackInPlace) {
  const std::string original = slurp(kme::testing::fixture("foreign/get-ups.cfg"));
  const std::string file = write("keyframeMotionEngine.cfg", original);
  auto r = kme({"convert", "--motion", "back", file, path("back.kmotion")});
  ASSERT_EQ(r.code, 0) << r.err;
  r = kme({"scale", path("back.kmotion"), file, "2", "--into", "back"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("motion 'back': 3 of its 3 keyframes rewritten in place"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("block 'rise' is played by motion 'rise' too"), std::string::npos) << r.err;
  const std::string now = slurp(file);
  for (const char* d : {"duration = 800;", "duration = 1200;", "duration = 2000;"}) EXPECT_NE(now.find(d), std::string::npos) << d;
  // the same length less the changed digits: 400 -> 800, 600 -> 1200, 1000 -> 2000
  EXPECT_EQ(now.size(), original.size() + 1);
  // a fresh B-Human file is refused: its ids would load nowhere
  r = kme({"convert", path("back.kmotion"), path("fresh.cfg")});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("--into"), std::string::npos) << r.err;
}

TEST_F(Cli, Version) {
  auto r = kme({"--version"});
  EXPECT_EQ(r.code, 0);
  EXPECT_EQ(r.out, "kme 0.1.0\n");
}

TEST_F(Cli, OldSpellingsStillWorkAndSaySo) {
  // --speed 2 (twice as fast) is --time-scale 0.5; --to and --from name formats as before
  auto r = kme({"sample", legacy("editor-3-decimals.kme"), "--speed", "2"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("kme: --speed is --time-scale 1/F now"), std::string::npos) << r.err;
  auto same = kme({"sample", legacy("editor-3-decimals.kme"), "--time-scale", "0.5"});
  EXPECT_EQ(r.out, same.out);
  r = kme({"convert", legacy("editor-3-decimals.kme"), path("o.txt"), "--to", "csv"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("kme: --to is --out-format now"), std::string::npos) << r.err;
}

TEST_F(Cli, HelpExitsZero) {
  auto r = kme({"--help"});
  EXPECT_EQ(r.code, 0) << r.err;
  for (const char* cmd : {"info", "convert", "mirror", "scale", "check", "robots", "robot"})
    EXPECT_NE(r.out.find(cmd), std::string::npos) << cmd;
  r = kme({"convert", "--help"});
  EXPECT_EQ(r.code, 0) << r.err;
  for (const char* opt : {"--mirror", "--time-scale", "--out-format", "--robot", "--keep-going"})
    EXPECT_NE(r.out.find(opt), std::string::npos) << opt;
  for (const char* cmd : {"info", "mirror", "scale", "check", "robots", "robot"})
    EXPECT_EQ(kme({cmd, "--help"}).code, 0) << cmd;
  EXPECT_NE(kme({"check", "--help"}).out.find("3"), std::string::npos);  // documents exit status 3
}

TEST_F(Cli, NoCommandPrintsHelpAndFails) {
  auto r = kme({});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("convert"), std::string::npos);
  EXPECT_TRUE(one_line(r.err)) << r.err;
}

TEST_F(Cli, ParseErrorsAreOneLineWithUsageHint) {
  auto r = kme({"--bogus"});
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(one_line(r.err)) << r.err;
  EXPECT_EQ(r.err.rfind("kme: ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find("--bogus"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--help"), std::string::npos) << r.err;

  r = kme({"convert", "--bogus", "a.kme", "b.kme"});
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(one_line(r.err)) << r.err;
  EXPECT_NE(r.err.find("kme convert --help"), std::string::npos) << r.err;

  r = kme({"convert", "a.kme"});
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(one_line(r.err)) << r.err;
  EXPECT_NE(r.err.find("OUT"), std::string::npos) << r.err;

  r = kme({"frobnicate"});
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(one_line(r.err)) << r.err;
}

// ---- info ---------------------------------------------------------------------------------

TEST_F(Cli, InfoTextOnEachSample) {
  for (const auto& name : samples) {
    auto r = kme({"info", legacy(name)});
    EXPECT_EQ(r.code, 0) << name << "\n" << r.err;
    EXPECT_NE(r.out.find("robot:     nao-rc (robot nao-rc chosen for 23 numbers per pose)"), std::string::npos)
        << r.out;
    EXPECT_NE(r.out.find("joints:    22\n"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("poses:     " + std::to_string(count_lines(slurp(legacy(name)))) + "\n"), std::string::npos)
        << r.out;
    EXPECT_NE(r.out.find("duration:  "), std::string::npos) << r.out;
    EXPECT_TRUE(r.err.empty()) << r.err;
  }
  EXPECT_NE(kme({"info", legacy("editor-3-decimals.kme")}).out.find("duration:  4.7 s\n"), std::string::npos);
}

TEST_F(Cli, InfoJsonOnEachSample) {
  for (const auto& name : samples) {
    SCOPED_TRACE(name);
    const std::string text = slurp(legacy(name));
    auto doc = kme_json({"info", "--json", legacy(name)});
    ASSERT_TRUE(doc.is_object());
    std::set<std::string> keys;
    for (const auto& [k, v] : doc.items()) keys.insert(k);
    EXPECT_EQ(keys, (std::set<std::string>{"robot", "joints", "poses", "duration", "stiffness_poses", "motions_in_file", "warnings", "errors"}));
    EXPECT_EQ(doc["robot"], "nao-rc");
    EXPECT_EQ(doc["joints"], 22);
    EXPECT_EQ(doc["poses"], count_lines(text));
    EXPECT_NEAR(doc["duration"].get<double>(), kme_duration(text), 1e-9);
    EXPECT_TRUE(doc["errors"].is_array() && doc["errors"].empty());
    ASSERT_TRUE(doc["warnings"].is_array());
    for (const auto& w : doc["warnings"]) {
      ASSERT_TRUE(w["line"].is_number_integer()) << w;
      EXPECT_GE(w["line"].get<int>(), 1);
      EXPECT_LE(w["line"].get<int>(), count_lines(text));
      EXPECT_FALSE(w["message"].get<std::string>().empty());
    }
  }
  auto getup = kme_json({"info", "--json", legacy("editor-3-decimals.kme")});
  EXPECT_EQ(getup["poses"], 5);
  EXPECT_NEAR(getup["duration"].get<double>(), 4.7, 1e-9);
  // getup's first pose has RElbowRoll below its limit
  ASSERT_FALSE(getup["warnings"].empty());
  EXPECT_EQ(getup["warnings"][0]["line"], 1);
  EXPECT_NE(getup["warnings"][0]["message"].get<std::string>().find("RElbowRoll"), std::string::npos);
}

TEST_F(Cli, InfoWithRobotPathWarnsAboutTheDescription) {
  auto r = kme({"info", legacy("editor-3-decimals.kme"), "--robot", legacy("naoRC.xml")});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("given with --robot"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("warning: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("RHipYawPitch"), std::string::npos) << r.err;
}

TEST_F(Cli, InfoOnBadFileReportsWhatWasRead) {
  auto bad = bad_getup();
  auto r = kme({"info", "--json", bad});
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(one_line(r.err)) << r.err;
  EXPECT_NE(r.err.find("bad.kme:2:"), std::string::npos) << r.err;
  auto doc = json::parse(r.out);
  EXPECT_EQ(doc["poses"], 4);
  ASSERT_EQ(doc["errors"].size(), 1u);
  EXPECT_EQ(doc["errors"][0]["line"], 2);
  EXPECT_EQ(doc["warnings"][0]["line"], 2);  // every finding is in "warnings", read errors too

  r = kme({"info", bad});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("poses:     4\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("errors:    1\n"), std::string::npos) << r.out;
}

TEST_F(Cli, InfoMissingFile) {
  auto r = kme({"info", path("nothere.kme")});
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(one_line(r.err)) << r.err;
  EXPECT_NE(r.err.find("nothere.kme"), std::string::npos) << r.err;
  EXPECT_EQ(r.out, "");  // no zeroed report, the error once
  r = kme({"info", "--json", path("nothere.kme")});
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(one_line(r.err)) << r.err;
  EXPECT_EQ(r.out, "");
}

// 48 poses of a recorded kick give RHipYawPitch (which shares LHipYawPitch's motor) other values
TEST_F(Cli, InfoAndCheckTellARepeatedFindingOnce) {
  // (the times as recorded, 0.1 s: no warning of the original timing rule among the findings)
  auto r = kme({"info", "--literal-times", legacy("recorded-10hz.kme")});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("warnings:  48\n  " + legacy("recorded-10hz.kme") +
                       ":7: 48 poses (lines 7-54): RHipYawPitch differs from LHipYawPitch, with which it shares one motor; "
                       "the robot follows LHipYawPitch\n"),
            std::string::npos)
      << r.out;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 8) << r.out;
  r = kme({"check", "--literal-times", legacy("recorded-10hz.kme")});
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.out.find(":7: 48 poses (lines 7-54): RHipYawPitch differs"), std::string::npos) << r.out;
  auto doc = kme_json({"--literal-times", "check", "--json", legacy("recorded-10hz.kme")}, 3);
  ASSERT_EQ(doc["findings"].size(), 1u) << doc;
  EXPECT_EQ(doc["findings"][0]["lines"].size(), 48u);
}

TEST_F(Cli, RetargetMovesAMotionOntoAnotherRobotAndSaysWhatChanged) {
  // nao-rc onto nao-v6 by name, and back: the joints both have are the same
  auto r = kme({"retarget", legacy("recorded-10hz.kme"), path("v6.kmotion"), "--robot", "nao-v6", "--literal-times"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("onto nao-v6: 60 poses"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("dropped (robot nao-v6 has no such joint): RHipYawPitch"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("unset (nothing maps onto them; they hold where they are): LWristYaw"), std::string::npos) << r.out;
  ASSERT_EQ(kme({"retarget", path("v6.kmotion"), path("rc.kme"), "--robot", "nao-rc"}).code, 0);
  auto original = read_back(legacy("recorded-10hz.kme")), back = read_back(path("rc.kme"));
  ASSERT_EQ(back.poses.size(), original.poses.size());
  const auto knee = std::find(original.joints.begin(), original.joints.end(), "LKneePitch") - original.joints.begin();
  for (std::size_t p = 0; p < original.poses.size(); ++p)
    EXPECT_NEAR(*back.poses[p].values[knee], *original.poses[p].values[knee], 1e-9);
  // a map with a sign and an offset; a bad one is said with its line, nothing written
  std::ofstream(path("arms.map")) << "LShoulderPitch RShoulderPitch - 0.1\n";
  r = kme({"retarget", legacy("recorded-10hz.kme"), path("mapped.kmotion"), "--robot", "nao-rc", "--map",
           path("arms.map"), "--literal-times"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("mapped: LShoulderPitch = 0.1 - RShoulderPitch"), std::string::npos) << r.out;
  std::ofstream(path("bad.map")) << "LShoulderPitch RShoulderPitch sideways\n";
  r = kme({"retarget", legacy("recorded-10hz.kme"), path("none.kmotion"), "--robot", "nao-rc", "--map", path("bad.map")});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("bad.map:1: sign 'sideways' is not + or -; nothing written"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(path("none.kmotion")));
}

TEST_F(Cli, RetargetBetweenANaoAndTheOp3TakesTheBundledMap) {
  // no joint shares a name: the bundled map that fits both robots is taken, and said
  auto r = kme({"retarget", legacy("recorded-10hz.kme"), path("op3.kmotion"), "--robot", "op3", "--literal-times"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("nao-to-op3.map (bundled)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("l_sho_pitch = -1.5707963267948966 + LShoulderPitch"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("dropped (robot op3 has no such joint): LElbowYaw, RHipYawPitch, RElbowYaw"), std::string::npos)
      << r.out;
  // back by the map's name: the joints the OP3 reaches as far as the Nao come back as they were
  r = kme({"retarget", path("op3.kmotion"), path("back.kmotion"), "--robot", "nao-rc", "--map", "op3-to-nao"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("op3-to-nao.map (bundled)"), std::string::npos) << r.out;
  auto original = read_back(legacy("recorded-10hz.kme")), back = read_back(path("back.kmotion"));
  ASSERT_EQ(back.poses.size(), original.poses.size());
  for (const char* joint : {"HeadYaw", "LHipPitch", "RHipPitch", "LKneePitch", "RKneePitch"}) {
    const auto j = std::find(original.joints.begin(), original.joints.end(), joint) - original.joints.begin();
    for (std::size_t p = 0; p < original.poses.size(); ++p)
      EXPECT_NEAR(*back.poses[p].values[j], *original.poses[p].values[j], 1e-9) << joint << " in pose " << p + 1;
  }
  // a name that is neither a file nor a bundled map
  r = kme({"retarget", legacy("recorded-10hz.kme"), path("x.kmotion"), "--robot", "op3", "--map", "nao-to-nothing"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("nao-to-nothing: cannot open the joint map"), std::string::npos) << r.err;
}

TEST_F(Cli, MirrorKeepsTheSharedHipMotor) {
  auto r = kme({"mirror", legacy("recorded-10hz.kme"), path("right.kme"), "--literal-times"});
  ASSERT_EQ(r.code, 0) << r.err;
  // its 0.1 s times, kept, play as 1 s where the original KME plays it: said, and measured
  EXPECT_NE(r.err.find("right.kme (Original KME) does not hold times under 0.2 s as they are (60 poses): the original "
                       "KME plays each as 1 s, and so does KME unless read with --literal-times"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("right.kme (Original KME) does not hold the motion exactly as it plays: up to"), std::string::npos)
      << r.err;
  // LHipYawPitch leads the motor both joints share: it keeps its value, and RHipYawPitch its own
  auto kick = read_back(legacy("recorded-10hz.kme")), right = read_back(path("right.kme"));
  auto idx = [&](const char* n) { return std::find(kick.joints.begin(), kick.joints.end(), n) - kick.joints.begin(); };
  for (std::size_t p = 0; p < kick.poses.size(); ++p) {
    EXPECT_NEAR(*right.poses[p].values[idx("LHipYawPitch")], *kick.poses[p].values[idx("LHipYawPitch")], 1e-12);
    EXPECT_NEAR(*right.poses[p].values[idx("RHipYawPitch")], *kick.poses[p].values[idx("RHipYawPitch")], 1e-12);
    EXPECT_NEAR(*right.poses[p].values[idx("RKneePitch")], *kick.poses[p].values[idx("LKneePitch")], 1e-12);
  }
  // the mirrored kick's findings are the kick's, told once; mirroring twice gives it back
  r = kme({"info", path("right.kme")});
  EXPECT_NE(r.out.find(":7: 48 poses (lines 7-54): RHipYawPitch differs from LHipYawPitch"), std::string::npos) << r.out;
  ASSERT_EQ(kme({"mirror", path("right.kme"), path("left.kme"), "--literal-times"}).code, 0);
  expect_near_motion(kick, read_back(path("left.kme")));
  ASSERT_EQ(kme({"mirror", path("left.kme"), path("right2.kme"), "--literal-times"}).code, 0);
  EXPECT_EQ(slurp(path("right2.kme")), slurp(path("right.kme")));
}

// ---- convert ------------------------------------------------------------------------------

TEST_F(Cli, ConvertSaysHowMuchTheFilePlaysDifferentlyAndJsonListsIt) {
  const std::string bezier = kme::testing::fixture("foreign/wave-bezier.py");
  // Bezier curves into Webots' linear steps: read back and played beside the motion, measured
  auto r = kme({"convert", bezier, path("wave.motion"), "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  auto doc = nlohmann::json::parse(r.out);
  EXPECT_EQ(doc["format"], "webots");
  EXPECT_EQ(doc["poses"], 5);
  const auto& played = doc["plays_differently"];
  EXPECT_TRUE(played["measured"].get<bool>());
  EXPECT_GT(played["largest"].get<double>(), 0.0);
  EXPECT_LT(played["largest"].get<double>(), 0.01);  // 40 ms steps through 0.4 s curves
  ASSERT_FALSE(played["joints"].empty());
  EXPECT_EQ(played["joints"][0]["largest"], played["largest"]);
  EXPECT_GE(played["joints"][0]["pose"].get<int>(), 1);
  EXPECT_LE(played["joints"][0]["pose"].get<int>(), 5);
  ASSERT_FALSE(played["poses"].empty());
  const std::string line = path("wave.motion") + " (Webots motion) does not hold the motion exactly as it plays: up to ";
  EXPECT_NE(r.err.find(line), std::string::npos) << r.err;
  // the native format holds the curves: nothing off, nothing said
  r = kme({"convert", bezier, path("wave.kmotion"), "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  doc = nlohmann::json::parse(r.out);
  EXPECT_TRUE(doc["plays_differently"]["measured"].get<bool>());
  EXPECT_EQ(doc["plays_differently"]["largest"].get<double>(), 0.0);
  EXPECT_TRUE(doc["plays_differently"]["joints"].empty());
  EXPECT_TRUE(doc["losses"].empty());
  EXPECT_EQ(r.err.find("exactly as it plays"), std::string::npos) << r.err;
}

TEST_F(Cli, ConvertRoundTripKmeKmotionKme) {
  for (const auto& name : samples) {
    SCOPED_TRACE(name);
    auto r = kme({"convert", legacy(name), path("a.kmotion")});
    ASSERT_EQ(r.code, 0) << r.err;
    // exact, so the original editor's RElbowRoll just below its limit is written as it was, and said
    if (name == "editor-3-decimals.kme")
      EXPECT_EQ(r.err, "warning: " + path("a.kmotion") +
                           ": pose 1: RElbowRoll = 0.0200 is outside its limits [0.0349, 1.5446]; written as it is, the "
                           "robot will clamp it\nkme: values outside their limits are written exactly; --clamp writes "
                           "them clamped\n");
    else if (name == "recorded-10hz.kme")  // its 0.1 s times play as 1 s, as the original KME played them
      EXPECT_EQ(r.err, "warning: " + legacy(name) + ":1: 60 poses with times under 0.2 s play as 1 s, as the original KME "
                       "did (lines 1, 2, 3, 4, 5, 6, 7, 8, ...); --literal-times plays them as written\n");
    else
      EXPECT_TRUE(r.err.empty()) << r.err;
    r = kme({"convert", path("a.kmotion"), path("b.kme")});
    ASSERT_EQ(r.code, 0) << r.err;
    auto original = read_back(legacy(name));
    EXPECT_EQ(original.robot, "nao-rc");
    expect_near_motion(original, read_back(path("a.kmotion")));
    expect_near_motion(original, read_back(path("b.kme")));
  }
}

TEST_F(Cli, ConvertToCsv) {
  auto r = kme({"convert", legacy("editor-3-decimals.kme"), path("g.csv")});
  ASSERT_EQ(r.code, 0) << r.err;
  auto text = slurp(path("g.csv"));
  EXPECT_EQ(text.rfind("time,HeadYaw,HeadPitch,", 0), 0u) << text.substr(0, 80);
  EXPECT_EQ(count_lines(text), 6);  // header + 5 poses
  EXPECT_NE(text.find("\n4.7,"), std::string::npos);  // cumulative time of the last pose
  auto original = read_back(legacy("editor-3-decimals.kme"));
  expect_near_motion(original, read_back(path("g.csv")));
  // and back: csv chooses its robot by the joint names
  r = kme({"convert", path("g.csv"), path("g.kme")});
  ASSERT_EQ(r.code, 0) << r.err;
  expect_near_motion(original, read_back(path("g.kme")));
}

TEST_F(Cli, MirrorTwiceIsIdentity) {
  for (const char* ext : {".kme", ".kmotion"}) {
    SCOPED_TRACE(ext);
    const std::string plain = path(std::string("plain") + ext), m1 = path(std::string("m1") + ext),
                      m2 = path(std::string("m2") + ext), s1 = path(std::string("s1") + ext);
    ASSERT_EQ(kme({"convert", legacy("editor-3-decimals.kme"), plain}).code, 0);
    ASSERT_EQ(kme({"convert", "--mirror", legacy("editor-3-decimals.kme"), m1}).code, 0);
    ASSERT_EQ(kme({"convert", m1, m2, "--mirror"}).code, 0);
    EXPECT_NE(slurp(m1), slurp(plain));
    EXPECT_EQ(slurp(m2), slurp(plain));
    // the shorthand does the same
    auto r = kme({"mirror", legacy("editor-3-decimals.kme"), s1});
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(slurp(s1), slurp(m1));
  }
}

TEST_F(Cli, MirrorExchangesSides) {
  ASSERT_EQ(kme({"mirror", legacy("editor-3-decimals.kme"), path("m.kmotion")}).code, 0);
  auto a = read_back(legacy("editor-3-decimals.kme")), m = read_back(path("m.kmotion"));
  auto idx = [&](const char* n) { return std::find(a.joints.begin(), a.joints.end(), n) - a.joints.begin(); };
  for (std::size_t p = 0; p < a.poses.size(); ++p) {
    const auto& in = a.poses[p].values;
    const auto& out = m.poses[p].values;
    EXPECT_EQ(*out[idx("LShoulderPitch")], *in[idx("RShoulderPitch")]);  // pitch keeps its sign
    EXPECT_EQ(*out[idx("LShoulderRoll")], -*in[idx("RShoulderRoll")]);   // roll is negated
    EXPECT_EQ(*out[idx("HeadPitch")], *in[idx("HeadPitch")]);
    EXPECT_EQ(a.poses[p].time, m.poses[p].time);
  }
}

TEST_F(Cli, ScaleThereAndBackIsIdentity) {
  ASSERT_EQ(kme({"convert", legacy("recorded-10hz.kme"), path("plain.kme")}).code, 0);
  ASSERT_EQ(kme({"convert", legacy("recorded-10hz.kme"), path("s2.kme"), "--scale", "2"}).code, 0);
  ASSERT_EQ(kme({"convert", path("s2.kme"), path("back.kme"), "--scale", "0.5"}).code, 0);
  EXPECT_NE(slurp(path("s2.kme")), slurp(path("plain.kme")));
  EXPECT_EQ(slurp(path("back.kme")), slurp(path("plain.kme")));
  auto doc = kme_json({"info", "--json", path("s2.kme")});
  EXPECT_NEAR(doc["duration"].get<double>(), 2 * kme_duration(slurp(legacy("recorded-10hz.kme"))), 1e-9);
  // the shorthand does the same
  auto r = kme({"scale", legacy("recorded-10hz.kme"), path("t2.kme"), "2"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(slurp(path("t2.kme")), slurp(path("s2.kme")));
}

TEST_F(Cli, ToOverridesTheExtension) {
  auto r = kme({"convert", legacy("editor-3-decimals.kme"), path("out.txt"), "--to", "kmotion"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(slurp(path("out.txt")).rfind("{", 0), 0u);
  EXPECT_EQ(read_back(path("out.txt"), kme::MotionFormat::native).poses.size(), 5u);

  r = kme({"convert", legacy("editor-3-decimals.kme"), path("out.kme"), "--to", "csv"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(slurp(path("out.kme")).rfind("time,", 0), 0u);
}

TEST_F(Cli, UnknownExtension) {
  auto r = kme({"convert", legacy("editor-3-decimals.kme"), path("out.xyz")});
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(one_line(r.err)) << r.err;
  EXPECT_NE(r.err.find("out.xyz"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("unknown motion file type"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--out-format"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(path("out.xyz")));

  spit(path("in.txt"), "play%1%2\n");
  r = kme({"convert", path("in.txt"), path("out.kme")});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("in.txt"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--format"), std::string::npos) << r.err;  // one spelling in every command
  // it overrides the extension (and --from, its name before, is still taken)
  spit(path("motion.txt"), kme::testing::slurp(legacy("editor-3-decimals.kme")));
  auto with_format = kme({"convert", path("motion.txt"), path("out.kme"), "--format", "kme"});
  EXPECT_EQ(with_format.code, 0) << with_format.err;
  EXPECT_EQ(kme({"convert", path("motion.txt"), path("out2.kme"), "--from", "kme"}).code, 0);

  r = kme({"convert", legacy("editor-3-decimals.kme"), path("out.kme"), "--to", "bogus"});
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(one_line(r.err)) << r.err;
}

TEST_F(Cli, MissingInputFile) {
  auto r = kme({"convert", path("nothere.kme"), path("out.kmotion")});
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(one_line(r.err)) << r.err;
  EXPECT_EQ(r.err.rfind("kme: ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find("nothere.kme"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(path("out.kmotion")));
}

TEST_F(Cli, BadFieldAbortsAndWritesNothing) {
  auto bad = bad_getup();
  auto r = kme({"convert", bad, path("out.kmotion")});
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(one_line(r.err)) << r.err;
  EXPECT_NE(r.err.find("bad.kme:2:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("not a number"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(path("out.kmotion")));
  // an existing output stays as it was
  spit(path("keep.kmotion"), "keep me");
  EXPECT_EQ(kme({"convert", bad, path("keep.kmotion")}).code, 1);
  EXPECT_EQ(slurp(path("keep.kmotion")), "keep me");
  for (const auto& entry : fs::directory_iterator(dir_))
    EXPECT_EQ(entry.path().filename().string().find("kme-tmp"), std::string::npos) << entry.path();
}

TEST_F(Cli, KeepGoingWritesTheRest) {
  auto bad = bad_getup();
  auto r = kme({"convert", "--keep-going", bad, path("out.kmotion")});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err.rfind("warning: ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find("bad.kme:2:"), std::string::npos) << r.err;
  auto out = read_back(path("out.kmotion"));
  auto original = read_back(legacy("editor-3-decimals.kme"));
  ASSERT_EQ(out.poses.size(), 4u);
  original.poses.erase(original.poses.begin() + 1);
  for (std::size_t p = 0; p < 4; ++p) EXPECT_EQ(out.poses[p].values, original.poses[p].values) << p;
}

TEST_F(Cli, ScaleMustBePositiveAndFinite) {
  for (const char* f : {"0", "-1", "nan", "inf", "abc", "-0"}) {
    SCOPED_TRACE(f);
    for (const char* option : {"--time-scale", "--scale"}) {  // (--scale: its old spelling)
      auto r = kme({"convert", legacy("editor-3-decimals.kme"), path("out.kme"), option, f});
      EXPECT_NE(r.code, 0);
      EXPECT_TRUE(one_line(r.err)) << r.err;
      EXPECT_NE(r.err.find(option), std::string::npos) << r.err;
    }
    auto r = kme({"scale", legacy("editor-3-decimals.kme"), path("out.kme"), f});
    EXPECT_NE(r.code, 0);
    EXPECT_TRUE(one_line(r.err)) << r.err;
    EXPECT_FALSE(fs::exists(path("out.kme")));
  }
}

TEST_F(Cli, UnknownRobotListsTheBundledOnes) {
  auto r = kme({"convert", legacy("editor-3-decimals.kme"), path("out.kme"), "--robot", "nosuchbot"});
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(one_line(r.err)) << r.err;
  for (const char* name : {"nosuchbot", "nao-rc", "nao-academics", "nao-v6"})
    EXPECT_NE(r.err.find(name), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(path("out.kme")));
}

TEST_F(Cli, WrongRobotForTheFile) {
  auto r = kme({"convert", legacy("editor-3-decimals.kme"), path("out.kme"), "--robot", "nao-v6"});
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(one_line(r.err)) << r.err;
  EXPECT_NE(r.err.find("editor-3-decimals.kme:1:"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(path("out.kme")));
}

// ---- check --------------------------------------------------------------------------------

TEST_F(Cli, CheckFindingsExitThree) {
  auto r = kme({"check", legacy("editor-3-decimals.kme")});
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.out.find("editor-3-decimals.kme:1:"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("RElbowRoll"), std::string::npos) << r.out;
  auto doc = kme_json({"check", "--json", legacy("editor-3-decimals.kme")}, 3);
  EXPECT_EQ(doc["robot"], "nao-rc");
  // pose 1's RElbowRoll is below the documented limit
  EXPECT_EQ(doc["findings"].size(), 1u);
}

TEST_F(Cli, CheckForAnotherRobotIsOneErrorNotNoFindings) {
  auto r = kme({"check", legacy("editor-3-decimals.kme"), "--robot", "nao-v6"});
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.out, "");
  EXPECT_TRUE(one_line(r.err)) << r.err;
  EXPECT_NE(r.err.find("editor-3-decimals.kme:1: has 23 numbers, expected 25 joint values"), std::string::npos) << r.err;
}

TEST_F(Cli, ConvertOfAnEmptyFileWritesNothing) {
  spit(path("empty.kme"), "");
  for (const char* out : {"empty.kmotion", "empty.csv", "empty2.kme"}) {
    auto r = kme({"convert", path("empty.kme"), path(out)});
    EXPECT_EQ(r.code, 1) << out;
    EXPECT_TRUE(one_line(r.err)) << r.err;
    EXPECT_NE(r.err.find("the file holds no poses"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(path(out))) << out;
  }
  // nothing to keep going with either
  auto r = kme({"convert", "--keep-going", path("empty.kme"), path("empty.kmotion")});
  EXPECT_EQ(r.code, 1);
  EXPECT_FALSE(fs::exists(path("empty.kmotion")));
}

TEST_F(Cli, TimesNoServerPlaysAreRefusedWhenWritten) {
  for (const char* f : {"1e308", "10000"}) {  // 1 s becomes 1e308 s or 10000 s: over the hour kme-server plays
    SCOPED_TRACE(f);
    auto r = kme({"scale", legacy("editor-3-decimals.kme"), path("slow.kme"), f});
    EXPECT_EQ(r.code, 1);
    EXPECT_TRUE(one_line(r.err)) << r.err;
    EXPECT_NE(r.err.find("s is longer than 3600 s, the longest kme-server plays; nothing written"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(path("slow.kme")));
  }
  // an hour is fine
  auto r = kme({"scale", legacy("editor-3-decimals.kme"), path("slow.kme"), "3600"});
  EXPECT_EQ(r.code, 0) << r.err;
}

TEST_F(Cli, ValuesOutsideTheLimitsAreWrittenExactlyOrClampedWhenAsked) {
  // said where they are written; the file keeps them (the robot clamps them when it plays)
  auto r = kme({"scale", legacy("garbage-line-1.kme"), path("g.kmotion"), "2"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("pose 1: HeadYaw = 765.0000 is outside its limits [-2.0857, 2.0857]; written as it is"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("--clamp writes them clamped"), std::string::npos) << r.err;
  auto exact = read_back(path("g.kmotion"));
  EXPECT_EQ(*exact.poses[0].values[0], 765.0);

  // --clamp writes what the robot would play, and says each value it changed
  r = kme({"scale", "--clamp", legacy("garbage-line-1.kme"), path("c.kmotion"), "2"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("pose 1: HeadYaw = 765.0000 clamped to 2.0857, its limits [-2.0857, 2.0857]"), std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find("written as it is"), std::string::npos) << r.err;
  auto clamped = read_back(path("c.kmotion"));
  auto robot = kme::find_robot("nao-rc");
  ASSERT_TRUE(robot.robot);
  kme::CheckOptions positions_only;
  positions_only.check_speed = false;
  EXPECT_TRUE(kme::check_motion(clamped, *robot.robot, positions_only).empty());
  EXPECT_EQ(*clamped.poses[0].values[0], robot.robot->joints[0].max);
  for (std::size_t p = 1; p < clamped.poses.size(); ++p) EXPECT_EQ(clamped.poses[p], exact.poses[p]) << p;
}

TEST_F(Cli, CheckCleanMotionExitsZero) {
  auto robot = kme::find_robot("nao-rc");
  ASSERT_TRUE(robot.robot) << robot.diagnostics.to_string();
  std::string text;
  for (int p = 0; p < 2; ++p) {
    text += "play";
    for (const auto& j : robot.robot->joints) text += "%" + kme::format_double(j.clamp(0.0));
    text += "%1.0\n";
  }
  spit(path("clean.kme"), text);
  auto r = kme({"check", path("clean.kme")});
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("no findings"), std::string::npos) << r.out;
}

TEST_F(Cli, CheckMissingFile) {
  auto r = kme({"check", path("nothere.kme")});
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(one_line(r.err)) << r.err;
  EXPECT_NE(r.err.find("nothere.kme"), std::string::npos) << r.err;
}

}  // namespace
