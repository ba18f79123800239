// kme check FILE.kbeh: the built kme program reads a behaviour and the motions it names (errors at
// their lines), and with --sim runs it on the simulated Nao: the bundled front stand-up chosen by
// the simulated IMU stands the robot up from lying face down; lying face up, no branch holds.
#include <filesystem>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "kme/testing/kme_cli_test.hpp"

namespace {

using json = nlohmann::json;
using ::testing::HasSubstr;

class CliBehaviour : public kme::testing::KmeCliTest {};

const auto& kRest = kme::testing::nao_rc_rest();

TEST_F(CliBehaviour, ReadsAndFindsItsMotions) {
  motion("wave.kmotion", {{0.5, kRest}, {0.5, kme::testing::nao_rc_rest_with({{"RShoulderPitch", -0.5}})}});
  const auto file = write("wave.kbeh", "kme-behaviour 1\nrobot nao-rc\nrepeat 2\n  motion wave.kmotion speed 2\n"
                                       "wait until joint HeadYaw below 0.1 timeout 1\n");
  auto r = kme({"check", file});
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  EXPECT_THAT(r.out, HasSubstr("on nao-rc: 3 nodes, 1 motion"));
  EXPECT_THAT(r.out, HasSubstr("every motion suits the robot"));
  r = kme({"check", "--json", file});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(parse(r.out)["robot"], "nao-rc");
}

TEST_F(CliBehaviour, EveryErrorHasItsLine) {
  motion("wave.kmotion", {{0.5, kRest}});
  write("v6.kmotion", R"({"format": "kme-motion", "version": 1, "robot": "nao-v6", "poses": [{"time": 1, "values": {"HeadYaw": 0.1}}]})");
  const auto file = write("bad.kbeh", "kme-behaviour 1\nrobot nao-rc\nmotion wave.kmotion\nmotion missing.kmotion\n"
                                      "wait until joint Elbow above 1\nmotion v6.kmotion\nwaitt 1\n");
  auto r = kme({"check", file});
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_THAT(r.err, HasSubstr("bad.kbeh:7: error: unknown node 'waitt'"));
  r = kme({"check", write("bad2.kbeh", "kme-behaviour 1\nrobot nao-rc\nmotion wave.kmotion\nmotion missing.kmotion\n"
                                        "wait until joint Elbow above 1\nmotion v6.kmotion\n")});
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_THAT(r.err, HasSubstr("bad2.kbeh:4: error: motion missing.kmotion:"));
  EXPECT_THAT(r.err, HasSubstr("bad2.kbeh:5: error: no joint named 'Elbow' on robot 'nao-rc'"));
  EXPECT_THAT(r.err, HasSubstr("bad2.kbeh:6: error: motion v6.kmotion"));
  EXPECT_THAT(r.err, HasSubstr("3 errors; the behaviour cannot run"));
}

TEST_F(CliBehaviour, TheFrontStandUpChosenFromTheSimulatedImu) {
  const std::string front = std::string(KME_DATA_DIR) + "/motions/stand-up-from-front.kmotion";
  const auto file = write("get-up.kbeh", "kme-behaviour 1\nrobot nao-rc\ncondition on-front: lying face-down\nretry 1\n"
                                         "  choose\n    when on-front\n      motion " + front +
                                         "\n  wait until upright timeout 2\n");
  auto r = kme({"check", "--sim", "--json", "--start", "face-down", file});
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  json doc = parse(r.out);
  EXPECT_EQ(doc["succeeded"], true);
  EXPECT_EQ(doc["ended_upright"], true);
  EXPECT_EQ(doc["posture"], "upright");
  EXPECT_EQ(doc["start"], "face down");
  ASSERT_FALSE(doc["runs"].empty());
  EXPECT_EQ(doc["runs"][0]["line"], 7);
  EXPECT_THAT(doc["runs"][0]["node"].get<std::string>(), HasSubstr("motion "));
  EXPECT_GT(doc["runs"][0]["ended"].get<double>(), 3.0);  // the stand-up's own length
  // lying on its back no branch holds: the choice fails, retried once, and the behaviour fails
  r = kme({"check", "--sim", "--start", "face-up", file});
  EXPECT_EQ(r.code, 3) << r.err << r.out;
  EXPECT_THAT(r.out, HasSubstr("the behaviour failed"));
  EXPECT_THAT(r.out, HasSubstr("lying on its back"));
}

TEST_F(CliBehaviour, CompilesWithItsMotionsIntoOneFileTheExecutorLoads) {
  motion("wave.kmotion", {{0.5, kRest}, {0.5, kme::testing::nao_rc_rest_with({{"RShoulderPitch", -0.5}})}});
  const auto file = write("wave.kbeh", "kme-behaviour 1\nrobot nao-rc\nrepeat 2\n  motion wave.kmotion\n");
  auto r = kme({"compile", file, "-o", path("wave.kbx")});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("the behaviour and its 1 motion for robot nao-rc"));
  const std::string bundle = kme::testing::slurp(path("wave.kbx"));
  EXPECT_EQ(bundle.rfind("kbx%1\n", 0), 0u);
  EXPECT_THAT(bundle, HasSubstr("motion%wave\nkmx%1\n"));
  EXPECT_THAT(bundle, HasSubstr("behaviour\nkme-behaviour 1\n"));
  // a motion that is not for the robot compiles nothing
  write("v6.kmotion", R"({"format": "kme-motion", "version": 1, "robot": "nao-v6", "poses": [{"time": 1, "values": {"HeadYaw": 0.1}}]})");
  r = kme({"compile", write("bad.kbeh", "kme-behaviour 1\nrobot nao-rc\nmotion v6.kmotion\n"), "-o", path("bad.kbx")});
  EXPECT_EQ(r.code, 1);
  EXPECT_THAT(r.err, HasSubstr("bad.kbeh:3: error: motion v6.kmotion"));
  EXPECT_FALSE(std::filesystem::exists(path("bad.kbx")));
}

// the bundled get-up: the simulated IMU picks the stand-up, from either side, and it ends standing
TEST_F(CliBehaviour, TheBundledGetUpStandsTheNaoUpFromBothSides) {
  const std::string getup = std::string(KME_DATA_DIR) + "/behaviours/get-up.kbeh";
  auto r = kme({"check", getup});
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* side : {"face-up", "face-down"}) {
    r = kme({"check", "--sim", "--json", "--start", side, getup});
    ASSERT_EQ(r.code, 0) << side << "\n" << r.err << r.out.substr(0, 600);
    const json doc = parse(r.out);
    EXPECT_EQ(doc["succeeded"], true) << side;
    EXPECT_EQ(doc["ended_upright"], true) << side;
    bool played = false;
    for (const auto& run : doc["runs"])
      if (run["node"].get<std::string>().find(std::string(side) == "face-up" ? "stand-up-from-back" : "stand-up-from-front") !=
          std::string::npos)
        played = run["ok"].get<bool>();
    EXPECT_TRUE(played) << side << ": the wrong stand-up, or it did not end\n" << r.out.substr(0, 600);
  }
  // on randomized robots, as kme robust draws them for a motion
  r = kme({"robust", "--json", "--trials", "6", "--seed", "2", "--start", "face-down", "--min-success", "0.8", getup});
  ASSERT_EQ(r.code, 0) << r.err << r.out.substr(0, 600);
  const json doc = parse(r.out);
  EXPECT_EQ(doc["trials"], 6);
  EXPECT_GE(doc["success_rate"].get<double>(), 0.8);
  ASSERT_EQ(doc["results"].size(), 6u);
}

// the bundled OP3 get-up (op3-get-up.kbeh): the simulated OP3's IMU picks its stand-up from either
// side, it ends standing, and on randomized robots from both sides (a guard at 85 % of 20 trials;
// docs/standups.md "OP3 stand-ups" measures 30 and 100)
TEST_F(CliBehaviour, TheBundledOp3GetUpStandsTheOp3UpFromBothSides) {
  const std::string getup = std::string(KME_DATA_DIR) + "/behaviours/op3-get-up.kbeh";
  auto r = kme({"check", getup});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("on op3:"));
  for (const char* side : {"face-up", "face-down"}) {
    r = kme({"check", "--sim", "--json", "--start", side, getup});
    ASSERT_EQ(r.code, 0) << side << "\n" << r.err << r.out.substr(0, 600);
    json doc = parse(r.out);
    EXPECT_EQ(doc["succeeded"], true) << side;
    EXPECT_EQ(doc["ended_upright"], true) << side;
    bool played = false, other = false;
    for (const auto& run : doc["runs"]) {
      const auto node = run["node"].get<std::string>();
      const bool back = node.find("op3-stand-up-from-back") != std::string::npos;
      const bool front = node.find("op3-stand-up-from-front") != std::string::npos;
      if (std::string(side) == "face-up" ? back : front) played = run["ok"].get<bool>();
      if (std::string(side) == "face-up" ? front : back) other = true;
    }
    EXPECT_TRUE(played) << side << ": the wrong stand-up, or it did not end\n" << r.out.substr(0, 600);
    EXPECT_FALSE(other) << side << ": the other stand-up was played\n" << r.out.substr(0, 600);
    r = kme({"robust", "--json", "--trials", "20", "--seed", "2", "--start", side, "--min-success", "0.85", getup});
    ASSERT_EQ(r.code, 0) << side << "\n" << r.err << r.out.substr(0, 600);
    doc = parse(r.out);
    EXPECT_EQ(doc["trials"], 20) << side;
    EXPECT_GE(doc["success_rate"].get<double>(), 0.85) << side;
  }
}

}  // namespace
