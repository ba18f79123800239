// kme ik, kme balance, kme robot import: the built kme program on the robot's body model.
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "kme/testing/kme_cli_test.hpp"

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using ::testing::HasSubstr;
using kme::testing::slurp;
using kme::testing::spit;

class CliBody : public kme::testing::KmeCliTest {};

// ---- kme ik -------------------------------------------------------------------------------

TEST_F(CliBody, IkMovesAFootAndPrintsThePose) {
  // the rest pose's left foot is at about (0, 0.05, -0.25) in the torso frame: 2 cm forward
  auto first = kme({"ik", "--robot", "nao-v6", "--target", "LFoot=0.02,0.05,-0.25", "--json"});
  ASSERT_EQ(first.code, 0) << first.err;
  const json doc = parse(first.out);
  ASSERT_TRUE(doc.contains("pose"));
  EXPECT_EQ(doc["pose"].size(), 25u);
  EXPECT_LT(doc["error"].get<double>(), 0.001);
  EXPECT_TRUE(doc["reached"].get<bool>());
  EXPECT_EQ(doc["targets"][0]["body"], "LFoot");
  // the right leg did not move: rest values
  EXPECT_DOUBLE_EQ(doc["pose"]["RKneePitch"].get<double>(), 0.9);

  // the printed pose is a valid start pose (as kme capture --json writes: name -> radians)
  spit(path("pose.json"), doc["pose"].dump());
  auto again = kme({"ik", "--robot", "nao-v6", "--pose", path("pose.json"), "--target", "LFoot=0.02,0.05,-0.25"});
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_THAT(again.out, HasSubstr("LKneePitch"));
  EXPECT_THAT(again.out, HasSubstr("error 0.00 mm"));
}

TEST_F(CliBody, IkUnreachableTargetExitsThree) {
  auto r = kme({"ik", "--robot", "nao-v6", "--target", "RFoot=0.5,-0.05,-0.1", "--json"});
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_THAT(r.err, HasSubstr("target RFoot not reached"));
  EXPECT_THAT(r.err, HasSubstr("the nearest pose is printed"));
  const json doc = parse(r.out);
  EXPECT_FALSE(doc["reached"].get<bool>());
  EXPECT_GT(doc["error"].get<double>(), 0.1);
}

TEST_F(CliBody, IkKeepsFeetAndCom) {
  // the right hand forward and down with both feet flat and fixed and the CoM over the feet
  auto r = kme({"ik", "--robot", "nao-academics", "--target", "r_hand_tip=0.15,-0.11,-0.05", "--keep-feet", "--keep-com",
                "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const json doc = parse(r.out);
  EXPECT_LT(doc["feet_error"].get<double>(), 0.001);
  EXPECT_GT(doc["com_margin"].get<double>(), 0.0);
}

TEST_F(CliBody, IkLockedChainStays) {
  auto r = kme({"ik", "--robot", "nao-v6", "--target", "LWrist=0.12,0.1,0.12", "--lock", "LArm", "--json"});
  EXPECT_EQ(r.code, 3);  // the arm cannot move: not reached
  const json doc = parse(r.out);
  EXPECT_DOUBLE_EQ(doc["pose"]["LShoulderPitch"].get<double>(), 1.4);
}

TEST_F(CliBody, IkBadInputSaysWhatAndWhere) {
  auto r = kme({"ik", "--robot", "nao-v6", "--target", "LFoot=1,2"});
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("expected BODY=X,Y,Z"));
  r = kme({"ik", "--robot", "nao-v6", "--target", "LeftFoot=0,0,0"});
  EXPECT_EQ(r.code, 1);
  EXPECT_THAT(r.err, HasSubstr("no body or site 'LeftFoot'"));
  spit(path("bad.json"), "{\"HeadYaw\": 0.1, \"Tail\": 1}");
  r = kme({"ik", "--robot", "nao-v6", "--pose", path("bad.json"), "--target", "LFoot=0,0.05,-0.25"});
  EXPECT_EQ(r.code, 1);
  EXPECT_THAT(r.err, HasSubstr("bad.json: joint 'Tail' is not a joint of robot 'nao-v6'"));
  spit(path("nan.json"), "{\"HeadYaw\": \"x\"}");
  r = kme({"ik", "--robot", "nao-v6", "--pose", path("nan.json"), "--target", "LFoot=0,0.05,-0.25"});
  EXPECT_THAT(r.err, HasSubstr("joint 'HeadYaw': expected a number of radians"));
  r = kme({"ik", "--robot", "nao-v6", "--target", "LFoot=0,0.05,-0.25", "--lock", "Tail"});
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("--lock 'Tail': not a joint or chain"));
}

// ---- kme robot import ----------------------------------------------------------------------

TEST_F(CliBody, RobotImportWritesADescriptionTheOtherCommandsUse) {
  auto r = kme({"robot", "import", KME_DATA_DIR "/models/nao.xml", "--name", "my-nao", "--out", path("robots")});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("wrote " + path("robots/my-nao.robot.xml")));
  EXPECT_THAT(r.out, HasSubstr("26 joints"));
  EXPECT_THAT(r.out, HasSubstr("Head, LArm, RArm, LLeg, RLeg"));
  EXPECT_THAT(r.out, HasSubstr("12 pairs"));
  // kme robot reads it, kme ik poses it
  auto show = kme({"robot", path("robots/my-nao.robot.xml")});
  EXPECT_EQ(show.code, 0) << show.err;
  EXPECT_THAT(show.out, HasSubstr("LHipYawPitch and RHipYawPitch"));
  auto ik = kme({"ik", "--robot", path("robots/my-nao.robot.xml"), "--target", "LFoot=0.02,0.05,-0.25"});
  EXPECT_EQ(ik.code, 0) << ik.err;
}

TEST_F(CliBody, RobotImportOfAUrdfWritesASimulatorModel) {
  auto r = kme({"robot", "import", KME_BODY_TESTDATA "/biped.urdf", "--out", path("out"), "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const json doc = parse(r.out);
  EXPECT_EQ(doc["robot"], "test_biped");
  EXPECT_EQ(doc["joints"].size(), 12u);
  EXPECT_EQ(doc["mirror_pairs"], 6);
  EXPECT_EQ(doc["sim_model"], path("out/test_biped.sim.xml"));
  EXPECT_TRUE(fs::exists(path("out/test_biped.sim.xml")));
  EXPECT_EQ(doc["model"], "test_biped.sim.xml");
}

TEST_F(CliBody, RobotImportOfAMissingFileSaysSo) {
  auto r = kme({"robot", "import", path("nothing.urdf")});
  EXPECT_EQ(r.code, 1);
  EXPECT_THAT(r.err, HasSubstr("nothing.urdf: no such file"));
  auto usage = kme({"robot"});
  EXPECT_EQ(usage.code, 2);
  EXPECT_THAT(usage.err, HasSubstr("ROBOT is required"));
}

// ---- kme balance --------------------------------------------------------------------------

TEST_F(CliBody, BalanceOfEveryPoseAndAlongPlayback) {
  const std::string squat = std::string(KME_DATA_DIR) + "/motions/squat.kmotion";
  auto r = kme({"balance", squat, "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const json doc = parse(r.out);
  EXPECT_EQ(doc["robot"], "nao-rc");
  ASSERT_EQ(doc["poses"].size(), 4u);
  for (const auto& p : doc["poses"]) {
    EXPECT_GT(p["margin"].get<double>(), 0.03) << p.dump();
    EXPECT_EQ(p["support"].size(), 2u) << p.dump();
  }
  EXPECT_EQ(doc["poses"][1]["name"], "squat down");
  EXPECT_DOUBLE_EQ(doc["poses"][1]["time"].get<double>(), 1.5);
  EXPECT_EQ(doc["playback"]["rate"], 50.0);
  EXPECT_EQ(doc["playback"]["outside_s"], 0.0);
  EXPECT_LE(doc["playback"]["lowest_margin"].get<double>(), doc["poses"][1]["margin"].get<double>() + 1e-12);

  auto text = kme({"balance", squat});
  ASSERT_EQ(text.code, 0) << text.err;
  EXPECT_THAT(text.out, HasSubstr("squat down"));
  EXPECT_THAT(text.out, HasSubstr("LFoot + RFoot"));
  EXPECT_THAT(text.out, HasSubstr("along playback (50 Hz, 3.50 s): lowest"));
  // a pose standing on one leg with the CoM outside the sole: exit 3 below the margin asked for
  json motion = parse(kme::testing::slurp(squat));
  auto& values = motion["poses"][1]["values"];
  values[14] = -0.9;  // RHipPitch, RKneePitch, RAnklePitch: the right foot lifted
  values[15] = 1.8;
  values[16] = -0.9;
  values[8] = -0.45;  // the left leg straight
  values[9] = 0.9;
  values[10] = -0.45;
  spit(path("lift.kmotion"), motion.dump());
  auto lift = kme({"balance", path("lift.kmotion"), "--min-margin", "10"});
  EXPECT_EQ(lift.code, 3) << lift.err;
  EXPECT_THAT(lift.err, HasSubstr("the margin falls below 10 mm at pose 2 (lowest "));
  EXPECT_THAT(lift.out, HasSubstr("RFoot"));
  auto usage = kme({"balance", squat, "--rate", "0"});
  EXPECT_EQ(usage.code, 2);
  auto missing = kme({"balance", path("nothing.kmotion")});
  EXPECT_EQ(missing.code, 1);
}

}  // namespace
