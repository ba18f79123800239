// kme robust: the built kme program runs randomized trials of motions written here on the
// simulated Nao (nao-rc): the same seed gives the same JSON with --jobs 1 and 2; a gentle motion
// survives small ranges; a falling one fails with exit 3.
#include <algorithm>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "kme/testing/kme_cli_test.hpp"

namespace {

using json = nlohmann::json;
using ::testing::HasSubstr;

const auto& kRest = kme::testing::nao_rc_rest();
const auto rest_with = kme::testing::nao_rc_rest_with;

class CliRobust : public kme::testing::KmeCliTest {};

const auto kWave = rest_with({{"RShoulderPitch", -0.5}, {"RShoulderRoll", -0.5}});

TEST_F(CliRobust, SameSeedSameJsonWithOneOrTwoJobs) {
  const auto file = motion("wave.kmotion", {{0.5, kRest}, {0.6, kWave}, {0.6, kRest}});
  const std::vector<std::string> args = {"robust", "--json", "--trials", "4", "--seed", "11", "--settle", "0.3", file};
  auto one_args = args, two_args = args;
  one_args.insert(one_args.end(), {"--jobs", "1"});
  two_args.insert(two_args.end(), {"--jobs", "2"});
  const auto one = kme(one_args), two = kme(two_args);
  ASSERT_EQ(one.code, 0) << one.err << one.out;
  ASSERT_EQ(two.code, 0) << two.err;
  EXPECT_EQ(one.out, two.out);  // byte for byte
  const json doc = parse(one.out);
  EXPECT_EQ(doc["trials"], 4);
  EXPECT_EQ(doc["successes"], 4);
  EXPECT_EQ(doc["success_rate"], 1.0);
  EXPECT_EQ(doc["seed"], 11);
  ASSERT_EQ(doc["results"].size(), 4u);
  EXPECT_EQ(doc["results"][0]["trial"], 1);
  EXPECT_TRUE(doc["results"][0]["parameters"].contains("friction"));
  EXPECT_NEAR(doc["ranges"]["mass"].get<double>(), 0.10, 1e-12);
  // another seed, other robots
  auto other = kme({"robust", "--json", "--trials", "4", "--seed", "12", "--settle", "0.3", file});
  ASSERT_EQ(other.code, 0) << other.err;
  EXPECT_NE(parse(other.out)["results"], doc["results"]);
}

TEST_F(CliRobust, AFallingBowFailsWithExit3) {
  const auto bowed = rest_with({{"LHipPitch", -1.5}, {"RHipPitch", -1.5}, {"LKneePitch", 0}, {"RKneePitch", 0},
                                {"LAnklePitch", -0.6}, {"RAnklePitch", -0.6}});
  const auto file = motion("bow.kmotion", {{0.5, kRest}, {0.3, bowed}, {1.5, bowed}});
  auto r = kme({"robust", "--json", "--trials", "3", "--seed", "5", file});
  ASSERT_EQ(r.code, 3) << r.err << r.out;
  const json doc = parse(r.out);
  EXPECT_EQ(doc["successes"], 0);
  EXPECT_EQ(doc["success_rate"], 0.0);
  ASSERT_FALSE(doc["failure_poses"].empty());
  EXPECT_EQ(doc["failure_poses"][0]["kind"], "fall");
  r = kme({"robust", "--trials", "3", "--seed", "5", "--min-success", "0", file});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("0 succeeded (0 %)"));
  EXPECT_THAT(r.out, HasSubstr("failures start:"));
  EXPECT_THAT(r.out, HasSubstr("fell in pose"));
}

TEST_F(CliRobust, RangesAreOptions) {
  const auto file = motion("wave.kmotion", {{0.5, kRest}, {0.6, kWave}});
  auto r = kme({"robust", "--json", "--trials", "2", "--mass", "0", "--com", "0", "--friction", "0", "--strength", "0",
                "--damping", "0", "--latency", "0", "--noise", "0", "--imu-noise", "0", "--jitter", "0", "--settle", "0.2",
                file});
  ASSERT_EQ(r.code, 0) << r.err;
  const json doc = parse(r.out);
  // nothing varied: both trials are the model itself
  EXPECT_EQ(doc["results"][0]["end_error"], doc["results"][1]["end_error"]);
  EXPECT_TRUE(doc["parameters"].empty());
  r = kme({"robust", "--trials", "0", file});
  EXPECT_EQ(r.code, 2);
}

// the stand-ups KME ships stand the simulated Nao up from the start they store, on the nominal
// robot and on randomized ones: a guard at 85 % of 40 trials (docs/standups.md measures 100 trials
// of three seeds: at least 98 % from the front, 91 % from the back)
TEST_F(CliRobust, TheBundledStandUpsStandTheNaoUp) {
  for (const char* name : {"stand-up-from-front", "stand-up-from-back"}) {
    const std::string file = std::string(KME_DATA_DIR) + "/motions/" + name + ".kmotion";
    // (its findings, exit 3, are a stand-up's cost: servos at their limits pushing on the floor)
    auto r = kme({"check", "--sim", "--json", file});
    ASSERT_TRUE(r.code == 0 || r.code == 3) << name << "\n" << r.out << r.err;
    const json doc = parse(r.out);
    EXPECT_EQ(doc["goal"], "stand-up") << name;
    EXPECT_EQ(doc["goal_met"], true) << name;
    EXPECT_EQ(doc["fell"], false) << name;
    EXPECT_THAT(doc["verdict"].get<std::string>(), HasSubstr("stood up at")) << name;
    r = kme({"robust", "--json", "--trials", "40", "--seed", "2", "--min-success", "0.85", file});
    EXPECT_EQ(r.code, 0) << name << "\n" << r.out.substr(0, 400) << r.err;
    EXPECT_GE(parse(r.out)["success_rate"].get<double>(), 0.85) << name;
  }
}

// KME's OP3 stand-ups stand the simulated OP3 (op3.xml) up from the start they store, with no
// finding, on the nominal robot and on randomized ones: a guard at 85 % of 30 trials
// (docs/standups.md "OP3 stand-ups" measures 100 trials of three seeds: 100 % from either side)
TEST_F(CliRobust, TheBundledStandUpsStandTheOp3Up) {
  for (const char* name : {"op3-stand-up-from-front", "op3-stand-up-from-back"}) {
    const std::string file = std::string(KME_DATA_DIR) + "/motions/" + name + ".kmotion";
    auto r = kme({"check", "--sim", "--json", file});
    ASSERT_EQ(r.code, 0) << name << "\n" << r.out << r.err;
    const json doc = parse(r.out);
    EXPECT_EQ(doc["robot"], "op3") << name;
    EXPECT_EQ(doc["goal"], "stand-up") << name;
    EXPECT_EQ(doc["goal_met"], true) << name;
    EXPECT_EQ(doc["fell"], false) << name;
    EXPECT_THAT(doc["verdict"].get<std::string>(), HasSubstr("stood up at")) << name;
    r = kme({"robust", "--json", "--trials", "30", "--seed", "2", "--min-success", "0.85", file});
    EXPECT_EQ(r.code, 0) << name << "\n" << r.out.substr(0, 400) << r.err;
    EXPECT_GE(parse(r.out)["success_rate"].get<double>(), 0.85) << name;
  }
}

}  // namespace
