// kme check --sim: the built kme program plays motions written here on the simulated Nao (nao-rc,
// data/models/nao.xml): one that stays up, one that falls, a start face up, a start at a pose, bad
// starts. Each run is a few simulated seconds.
#include <unistd.h>

#include <algorithm>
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

const std::vector<std::string> kJoints = {
    "HeadYaw",      "HeadPitch",    "LShoulderPitch", "LShoulderRoll", "LElbowYaw",      "LElbowRoll",
    "LHipYawPitch", "LHipRoll",     "LHipPitch",      "LKneePitch",    "LAnklePitch",    "LAnkleRoll",
    "RHipYawPitch", "RHipRoll",     "RHipPitch",      "RKneePitch",    "RAnklePitch",    "RAnkleRoll",
    "RShoulderPitch", "RShoulderRoll", "RElbowYaw",   "RElbowRoll"};
const std::vector<double> kRest = {0, 0, 1.4, 0.2, -1.2, -0.5, 0, 0, -0.45, 0.9, -0.45, 0,
                                   0, 0, -0.45, 0.9, -0.45, 0, 1.4, -0.2, 1.2, 0.5};

std::vector<double> rest_with(std::initializer_list<std::pair<const char*, double>> set) {
  auto v = kRest;
  for (const auto& [name, value] : set)
    v[static_cast<std::size_t>(std::find(kJoints.begin(), kJoints.end(), name) - kJoints.begin())] = value;
  return v;
}

const auto kWave = rest_with({{"RShoulderPitch", -0.5}, {"RShoulderRoll", -0.6}});
// bent at the hips with straight legs, leaning forward on the ankles: it falls on its face
const auto kBowed = rest_with({{"LHipPitch", -1.5}, {"RHipPitch", -1.5}, {"LKneePitch", 0}, {"RKneePitch", 0},
                               {"LAnklePitch", -0.6}, {"RAnklePitch", -0.6}});

class CliSimCheck : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("kme_cli_sim_check_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  std::string motion(const std::string& name, const std::vector<std::pair<double, std::vector<double>>>& poses) const {
    json doc = {{"format", "kme-motion"}, {"version", 2}, {"robot", "nao-rc"}, {"joints", kJoints}};
    json list = json::array();
    for (const auto& [time, values] : poses)
      list.push_back({{"time", time}, {"interpolation", "minimum-jerk"}, {"values", values}});
    doc["poses"] = list;
    kme::testing::spit(dir_ / name, doc.dump(1));
    return (dir_ / name).string();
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

TEST_F(CliSimCheck, AWaveStaysUp) {
  const auto file = motion("wave.kmotion", {{0.5, kRest}, {1, kWave}, {1, kRest}});
  auto r = kme({"check", "--sim", "--json", "--settle", "0.5", file});
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  const json doc = parse(r.out);
  EXPECT_EQ(doc["robot"], "nao-rc");
  EXPECT_EQ(doc["start"], "standing");
  EXPECT_EQ(doc["fell"], false);
  EXPECT_TRUE(doc["fall_time"].is_null());
  EXPECT_EQ(doc["completed"], true);
  EXPECT_EQ(doc["ended_upright"], true);
  EXPECT_TRUE(doc["findings"].empty()) << doc["findings"].dump(1);
  EXPECT_GT(doc["torso"]["height"].get<double>(), 0.25);
  EXPECT_GE(doc["simulated"].get<double>(), doc["played"].get<double>() + 0.5 - 1e-6);
  ASSERT_EQ(doc["joints"].size(), 22u);
  const json& arm = doc["joints"][18];
  EXPECT_EQ(arm["name"], "RShoulderPitch");
  EXPECT_GT(arm["peak_error"].get<double>(), 0.0);
  EXPECT_GT(arm["peak_torque"].get<double>(), 0.0);
  EXPECT_GT(arm["stall"].get<double>(), arm["nominal"].get<double>());
  ASSERT_EQ(doc["feet"].size(), 2u);
  EXPECT_LT(doc["feet"][0]["slip"].get<double>(), 0.01);

  // the table
  r = kme({"check", "--sim", "--settle", "0.5", file});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("stayed up"));
  EXPECT_THAT(r.out, HasSubstr("TRACK PEAK"));
  EXPECT_THAT(r.out, HasSubstr("RShoulderPitch"));
  EXPECT_THAT(r.out, HasSubstr("no findings in simulation"));
}

TEST_F(CliSimCheck, AFastDeepBowFallsWithExit3) {
  const auto file = motion("bow.kmotion", {{0.5, kRest}, {0.3, kBowed}, {1.5, kBowed}});
  auto r = kme({"check", "--sim", "--json", "--settle", "0.5", file});
  ASSERT_EQ(r.code, 3) << r.err << r.out;
  const json doc = parse(r.out);
  EXPECT_EQ(doc["fell"], true);
  EXPECT_GT(doc["fall_time"].get<double>(), 0.5);
  EXPECT_EQ(doc["ended_upright"], false);
  ASSERT_FALSE(doc["findings"].empty());
  bool fall = false;
  for (const auto& f : doc["findings"])
    if (f["kind"] == "fall") {
      fall = true;
      EXPECT_THAT(f["message"].get<std::string>(), HasSubstr("fell"));
    }
  EXPECT_TRUE(fall) << doc["findings"].dump(1);
  r = kme({"check", "--sim", "--settle", "0.5", file});
  EXPECT_EQ(r.code, 3);
  EXPECT_THAT(r.out, HasSubstr("FELL at"));
}

TEST_F(CliSimCheck, StartsFaceUpOrAtAPose) {
  const auto file = motion("arms.kmotion", {{0.5, kRest}, {1, kWave}});
  auto r = kme({"check", "--sim", "--json", "--start", "face-up", "--settle", "0.3", file});
  json doc = parse(r.out);
  EXPECT_EQ(doc["start"], "face up");
  EXPECT_EQ(doc["started_upright"], false);
  EXPECT_EQ(doc["fell"], false);  // lying from the start is no fall
  EXPECT_LT(doc["torso"]["height"].get<double>(), 0.15);
  // on its back the head servo presses the head on the floor: held, above its nominal torque
  ASSERT_EQ(r.code, 3) << r.err << r.out;
  ASSERT_EQ(doc["findings"].size(), 1u) << doc["findings"].dump(1);
  EXPECT_EQ(doc["findings"][0]["kind"], "torque");
  EXPECT_EQ(doc["findings"][0]["subject"], "HeadPitch");
  // standing at the motion's second pose: the arm is up from the start
  r = kme({"check", "--sim", "--json", "--start", "pose:2", "--settle", "0.3", file});
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  doc = parse(r.out);
  EXPECT_EQ(doc["start"], "standing at a pose");
  EXPECT_LT(doc["planned"].get<double>(), 2.0);
}

TEST_F(CliSimCheck, BadStartsAreUsageErrors) {
  const auto file = motion("arms.kmotion", {{0.5, kRest}, {1, kWave}});
  auto r = kme({"check", "--sim", "--start", "pose:3", file});
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("pose:N takes a pose of the motion, 1 to 2"));
  r = kme({"check", "--sim", "--start", "sideways", file});
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("not a start"));
  r = kme({"check", "--sim", "--start", "missing.json", file});
  EXPECT_EQ(r.code, 1);
  EXPECT_THAT(r.err, HasSubstr("missing.json"));
}

}  // namespace
