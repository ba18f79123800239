// kme check as an analysis: the built kme program on motions written here for the bundled Nao.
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

const auto kCross = rest_with({{"LShoulderPitch", 0}, {"RShoulderPitch", 0}, {"LShoulderRoll", -0.3}, {"RShoulderRoll", 0.3},
                               {"LElbowYaw", 0}, {"RElbowYaw", 0}, {"LElbowRoll", -1.5}, {"RElbowRoll", 1.5}});
const auto kLift = rest_with({{"LHipPitch", -1.0}, {"LKneePitch", 2.0}, {"LAnklePitch", -1.0}});
const auto kBow = rest_with({{"LHipPitch", -1.4}, {"RHipPitch", -1.4}, {"LKneePitch", 0}, {"RKneePitch", 0},
                             {"LAnklePitch", 0}, {"RAnklePitch", 0}});

class CliCheck : public kme::testing::KmeCliTest {};

TEST_F(CliCheck, JsonFollowsTheDocumentedSchema) {
  const auto file = motion("cross.kmotion", {{1, kRest}, {2, kCross}});
  auto r = kme({"check", "--json", file});
  ASSERT_EQ(r.code, 3) << r.err;
  const json doc = parse(r.out);
  EXPECT_EQ(doc["robot"], "nao-rc");
  EXPECT_EQ(doc["poses"], 2);
  EXPECT_EQ(doc["rate"], 100);
  EXPECT_EQ(doc["checks"], json({"limit", "velocity", "time", "acceleration", "collision", "balance", "zmp", "torque"}));
  ASSERT_EQ(doc["findings"].size(), 1u) << doc.dump(1);
  const json& f = doc["findings"][0];
  EXPECT_EQ(f["kind"], "collision");
  EXPECT_EQ(f["pose"], 2);  // numbered as the editor numbers poses
  EXPECT_GT(f["time"].get<double>(), 1.0);
  EXPECT_LE(f["start"].get<double>(), f["time"].get<double>());
  EXPECT_GE(f["end"].get<double>(), f["time"].get<double>());
  EXPECT_THAT(f["subject"].get<std::string>(), HasSubstr("Wrist"));
  EXPECT_EQ(f["unit"], "m");
  EXPECT_GT(f["excess"].get<double>(), 0.01);  // m deep
  EXPECT_THAT(f["message"].get<std::string>(), HasSubstr("collide"));
  EXPECT_FALSE(f["fix"].get<std::string>().empty());
  // the pairs left out, with the reason
  bool head = false, adjacent = false;
  for (const auto& e : doc["excluded_pairs"]) {
    head = head || (e["bodies"] == json({"torso", "Head"}) && e["reason"] == "excluded by the model");
    adjacent = adjacent || e["reason"] == "adjacent";
  }
  EXPECT_TRUE(head && adjacent) << doc["excluded_pairs"].dump(1);
}

// thousands of findings of one kind: told once, with exact counts; beyond the first 100 folded
// (only their places kept), --all-findings lists every one whole
TEST_F(CliCheck, ThousandsOfFindingsOfOneKindAreFoldedWithTheirCountsInValidJson) {
  const int n = 3000;
  std::vector<std::pair<double, std::vector<double>>> poses;
  for (int p = 0; p < n; ++p) poses.emplace_back(0.5, rest_with({{"LElbowRoll", p == 1234 ? 0.5 : 0.1}}));  // max -0.0349
  const auto file = motion("elbow.kmotion", poses);
  auto r = kme({"check", "--json", "--checks", "limit", file});
  ASSERT_EQ(r.code, 3) << r.err;
  auto doc = parse(r.out);
  EXPECT_EQ(doc["finding_count"], n);
  ASSERT_EQ(doc["findings"].size(), 1u) << r.out.substr(0, 2000);
  const auto& f = doc["findings"][0];
  EXPECT_EQ(f["kind"], "limit");
  EXPECT_EQ(f["joint"], "LElbowRoll");
  EXPECT_EQ(f["pose"], 1);
  EXPECT_EQ(f["count"], n);
  EXPECT_EQ(f["folded"], n - 100);
  ASSERT_EQ(f["poses"].size(), static_cast<std::size_t>(n));
  EXPECT_EQ(f["poses"][n - 1], n);
  EXPECT_NEAR(f["value"].get<double>(), 0.5, 1e-9);  // the worst of all, a folded one
  EXPECT_THAT(f["message"].get<std::string>(), HasSubstr("3000 poses"));

  r = kme({"check", "--json", "--all-findings", "--checks", "limit", file});
  ASSERT_EQ(r.code, 3) << r.err;
  doc = parse(r.out);
  EXPECT_EQ(doc["finding_count"], n);
  ASSERT_EQ(doc["findings"].size(), static_cast<std::size_t>(n));
  EXPECT_FALSE(doc["findings"][0].contains("count"));
  EXPECT_EQ(doc["findings"][n - 1]["pose"], n);

  r = kme({"check", "--checks", "limit", file});
  EXPECT_EQ(r.code, 3);
  EXPECT_THAT(r.out, HasSubstr("1 (+2999)"));
  EXPECT_THAT(r.out, HasSubstr(file + ": 3000 findings (limit)"));
}

TEST_F(CliCheck, PrintsATableThenEachFindingInFull) {
  const auto file = motion("lift.kmotion", {{1, kRest}, {1.5, kLift}});
  auto r = kme({"check", file, "-v"});
  ASSERT_EQ(r.code, 3) << r.err;
  EXPECT_THAT(r.out, HasSubstr("KIND"));
  EXPECT_THAT(r.out, HasSubstr("JOINT/BODIES"));
  EXPECT_THAT(r.out, HasSubstr("balance"));
  EXPECT_THAT(r.out, HasSubstr("zmp"));
  EXPECT_THAT(r.out, HasSubstr(file + ": the centre of mass is"));
  EXPECT_THAT(r.out, HasSubstr("outside the support polygon"));
  EXPECT_THAT(r.out, HasSubstr("LBicep / LForeArm (adjacent)"));  // -v lists the pairs left out
}

TEST_F(CliCheck, ChecksAndSkipChooseWhatRuns) {
  const auto file = motion("cross.kmotion", {{1, kRest}, {2, kCross}});
  auto r = kme({"check", file, "--checks", "limit,velocity"});
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_THAT(r.out, HasSubstr("no findings"));
  EXPECT_THAT(r.out, HasSubstr("limit, velocity)"));
  EXPECT_EQ(kme({"check", file, "--skip", "collision"}).code, 0);
  EXPECT_EQ(kme({"check", file, "--checks", "collision"}).code, 3);
  r = kme({"check", file, "--checks", "limit,speed"});
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("unknown check 'speed'"));
  EXPECT_THAT(r.err, HasSubstr("known: limit, velocity, acceleration, time, collision, balance, zmp, torque"));
}

TEST_F(CliCheck, MarginsAndTorqueLimitsAreOptions) {
  const auto bow = motion("bow.kmotion", {{1, kRest}, {2, kBow}});
  // holding the deep bow heats the leg motors: RMS over 5 s above their nominal torque
  auto r = kme({"check", "--json", "--checks", "torque", bow});
  ASSERT_EQ(r.code, 3) << r.err;
  auto doc = parse(r.out);
  ASSERT_FALSE(doc["findings"].empty());
  for (const auto& f : doc["findings"]) {
    EXPECT_EQ(f["kind"], "torque");
    EXPECT_THAT(f["message"].get<std::string>(), HasSubstr("nominal"));
  }
  // against the stall torque it is fine
  EXPECT_EQ(kme({"check", "--checks", "torque", "--torque", "stall", bow}).code, 0);
  EXPECT_EQ(kme({"check", "--torque", "bogus", bow}).code, 2);
  // standing still is balanced, but not 30 cm inside the polygon
  const auto still = motion("still.kmotion", {{1, kRest}, {1, kRest}});
  EXPECT_EQ(kme({"check", still}).code, 0);
  r = kme({"check", "--json", "--checks", "balance", "--margin", "0.3", still});
  ASSERT_EQ(r.code, 3);
  doc = parse(r.out);
  ASSERT_EQ(doc["findings"].size(), 1u);
  EXPECT_EQ(doc["findings"][0]["kind"], "balance");
  EXPECT_EQ(doc["findings"][0]["start"], 0.0);
  EXPECT_EQ(kme({"check", "--checks", "zmp", "--zmp-margin", "0.3", still}).code, 3);
  EXPECT_EQ(kme({"check", "--checks", "collision", "--clearance", "0.05", still}).code, 3);  // arms near the hips
}

TEST_F(CliCheck, AfterChecksTheJumpFromAnotherMotionsEnd) {
  const auto turned = motion("turned.kmotion", {{1, kRest}, {2, rest_with({{"HeadYaw", -2.0}})}});
  const auto next = motion("next.kmotion", {{0.3, rest_with({{"HeadYaw", 2.0}})}, {1, kRest}});
  EXPECT_EQ(kme({"check", "--checks", "time,velocity", next}).code, 0);
  auto r = kme({"check", "--json", "--after", turned, next});
  ASSERT_EQ(r.code, 3) << r.err;
  auto doc = parse(r.out);
  ASSERT_FALSE(doc["findings"].empty());
  const auto& f = doc["findings"][0];
  EXPECT_EQ(f["kind"], "time");
  EXPECT_EQ(f["pose"], 1);
  EXPECT_THAT(f["message"].get<std::string>(), HasSubstr("from the end of " + turned));
  EXPECT_THAT(f["message"].get<std::string>(), HasSubstr("a jump between motions"));
  r = kme({"check", "--after", turned, "--start-pose", path("x.json"), next});
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("give one"));
}

TEST_F(CliCheck, TheBundledNaoMotionsAreClean) {
  for (const char* name : {"squat", "bow", "wave", "stand-up-from-front", "stand-up-from-back"}) {
    auto r = kme({"check", std::string(KME_DATA_DIR) + "/motions/" + name + ".kmotion"});
    EXPECT_EQ(r.code, 0) << name << "\n" << r.out << r.err;
  }
}

TEST_F(CliCheck, TheBundledOp3StandUpsAreClean) {
  for (const char* name : {"op3-stand-up-from-front", "op3-stand-up-from-back"}) {
    auto r = kme({"check", std::string(KME_DATA_DIR) + "/motions/" + name + ".kmotion"});
    EXPECT_EQ(r.code, 0) << name << "\n" << r.out << r.err;
    EXPECT_THAT(r.out, HasSubstr("against robot op3")) << name;
  }
}

}  // namespace
