// kme check as an analysis: the built kme program on motions written here for the bundled Nao.
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "kme/testing/process.hpp"

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using ::testing::HasSubstr;
using kme::testing::spit;

const std::vector<std::string> kNaoRc = {
    "HeadYaw",      "HeadPitch",    "LShoulderPitch", "LShoulderRoll", "LElbowYaw",      "LElbowRoll",
    "LHipYawPitch", "LHipRoll",     "LHipPitch",      "LKneePitch",    "LAnklePitch",    "LAnkleRoll",
    "RHipYawPitch", "RHipRoll",     "RHipPitch",      "RKneePitch",    "RAnklePitch",    "RAnkleRoll",
    "RShoulderPitch", "RShoulderRoll", "RElbowYaw",   "RElbowRoll"};
const std::vector<double> kRest = {0, 0, 1.4, 0.2, -1.2, -0.5, 0, 0, -0.45, 0.9, -0.45, 0,
                                   0, 0, -0.45, 0.9, -0.45, 0, 1.4, -0.2, 1.2, 0.5};

std::vector<double> rest_with(std::initializer_list<std::pair<const char*, double>> set) {
  auto v = kRest;
  for (const auto& [name, value] : set)
    v[static_cast<std::size_t>(std::find(kNaoRc.begin(), kNaoRc.end(), name) - kNaoRc.begin())] = value;
  return v;
}

// a .kmotion for nao-rc: {time, values} per pose, all of one kind
std::string kmotion(const std::vector<std::pair<double, std::vector<double>>>& poses, const std::string& kind = "minimum-jerk") {
  json doc = {{"format", "kme-motion"}, {"version", 2}, {"robot", "nao-rc"}, {"joints", kNaoRc}};
  json list = json::array();
  int n = 0;
  for (const auto& [time, values] : poses)
    list.push_back({{"name", "p" + std::to_string(++n)}, {"time", time}, {"interpolation", kind}, {"values", values}});
  doc["poses"] = list;
  return doc.dump(1);
}

const auto kCross = rest_with({{"LShoulderPitch", 0}, {"RShoulderPitch", 0}, {"LShoulderRoll", -0.3}, {"RShoulderRoll", 0.3},
                               {"LElbowYaw", 0}, {"RElbowYaw", 0}, {"LElbowRoll", -1.5}, {"RElbowRoll", 1.5}});
const auto kLift = rest_with({{"LHipPitch", -1.0}, {"LKneePitch", 2.0}, {"LAnklePitch", -1.0}});
const auto kBow = rest_with({{"LHipPitch", -1.4}, {"RHipPitch", -1.4}, {"LKneePitch", 0}, {"RKneePitch", 0},
                             {"LAnklePitch", 0}, {"RAnklePitch", 0}});

class CliCheck : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("kme_cli_check_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::string motion(const std::string& name, const std::vector<std::pair<double, std::vector<double>>>& poses,
                     const std::string& kind = "minimum-jerk") const {
    spit(path(name), kmotion(poses, kind));
    return path(name);
  }
  kme::testing::ProgramRun kme(const std::vector<std::string>& args) const {
    std::string error;
    auto run = kme::testing::finish_program(kme::testing::spawn_program(KME_EXE, args, dir_, "run", &error), dir_, "run");
    if (!error.empty()) ADD_FAILURE() << error;
    return run;
  }
  json parse(const std::string& text) const {
    try {
      return json::parse(text);
    } catch (const std::exception& e) {
      ADD_FAILURE() << "not JSON: " << e.what() << "\n" << text;
      return {};
    }
  }
  fs::path dir_;
};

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
  for (const char* name : {"squat", "bow", "wave"}) {
    auto r = kme({"check", std::string(KME_DATA_DIR) + "/motions/" + name + ".kmotion"});
    EXPECT_EQ(r.code, 0) << name << "\n" << r.out << r.err;
  }
}

}  // namespace
