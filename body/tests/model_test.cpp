// BodyModel: loading, joint mapping (names, sign, offset), root, feet, shared motors.
#include <algorithm>
#include <cmath>
#include <vector>

#include <gmock/gmock.h>

#include "fixture.hpp"
#include "kme/body/state.hpp"

namespace kme::body {
namespace {

using ::testing::HasSubstr;
using test::nao;
using test::nao_model;

TEST(BodyModel, NaoMapsEveryDescriptionJointByName) {
  for (const char* name : {"nao-rc", "nao-v6", "nao-academics"}) {
    const RobotDescription robot = nao(name);
    std::string error;
    auto model = BodyModel::load(robot, &error);
    ASSERT_TRUE(model) << name << ": " << error;
    ASSERT_EQ(model->joint_count(), robot.size()) << name;
    for (std::size_t i = 0; i < robot.size(); ++i) {
      const JointMap& j = model->joint(i);
      EXPECT_STREQ(mj_id2name(model->model(), mjOBJ_JOINT, j.joint), robot.joints[i].name.c_str());
      EXPECT_EQ(model->joint_of_model_joint(j.joint), static_cast<int>(i));
      EXPECT_LE(j.min, j.max);
    }
  }
}

TEST(BodyModel, NaoRootIsTheFreeTorsoAndFeetAreTheSoles) {
  const BodyModel& b = *nao_model();
  EXPECT_EQ(b.body_name(b.root_body()), "torso");
  EXPECT_EQ(b.root_qpos(), 0);
  ASSERT_EQ(b.feet().size(), 2u);
  EXPECT_EQ(b.feet()[0].name, "LFoot");
  ASSERT_EQ(b.feet()[0].geoms.size(), 1u);
  EXPECT_STREQ(mj_id2name(b.model(), mjOBJ_GEOM, b.feet()[0].geoms[0]), "l_sole");
  EXPECT_NEAR(b.feet()[1].sole_up[2], 1.0, 1e-12);
  EXPECT_NEAR(b.total_mass(), 5.3054, 0.01);
}

TEST(BodyModel, FeetFoundFromNamesWithoutFootElements) {
  RobotDescription robot = nao();
  robot.feet.clear();
  std::string error;
  auto model = BodyModel::load(robot, &error);
  ASSERT_TRUE(model) << error;
  ASSERT_EQ(model->feet().size(), 2u);  // the geoms named *sole*
  EXPECT_EQ(model->feet()[0].name, "LFoot");
  EXPECT_EQ(model->feet()[1].name, "RFoot");
}

TEST(BodyModel, HipYawPitchIsOneMotor) {
  const BodyModel& b = *nao_model();
  ASSERT_EQ(b.shared_motors().size(), 1u);
  const RobotDescription& r = b.robot();
  EXPECT_EQ(b.shared_motors()[0].dominant, r.index_of("LHipYawPitch"));
  EXPECT_EQ(b.shared_motors()[0].follower, r.index_of("RHipYawPitch"));
}

TEST(BodyModel, ChainsOfBodiesComeFromTheirJoints) {
  const BodyModel& b = *nao_model();
  const RobotDescription& r = b.robot();
  EXPECT_EQ(b.chain_of_body(b.body_id("LFoot")), r.chain_index("LLeg"));
  EXPECT_EQ(b.chain_of_body(b.body_id("RWrist")), r.chain_index("RArm"));
  EXPECT_EQ(b.chain_of_body(b.body_id("Head")), r.chain_index("Head"));
  EXPECT_EQ(b.chain_of_body(b.root_body()), -1);
}

TEST(BodyModel, ReferencePoseIsTheRestPoseOnTheOrigin) {
  const BodyModel& b = *nao_model();
  const auto q = b.reference_qpos();
  const RobotDescription& r = b.robot();
  const int knee = r.index_of("LKneePitch");
  EXPECT_DOUBLE_EQ(q[static_cast<std::size_t>(b.joint(static_cast<std::size_t>(knee)).qpos)], r.joints[static_cast<std::size_t>(knee)].rest);
  EXPECT_EQ(q[2], 0.0);
  EXPECT_EQ(q[3], 1.0);
}

TEST(BodyModel, ArmElbowMapsWithTheOppositeSign) {
  const BodyModel& b = *test::arm_model();
  EXPECT_EQ(b.root_qpos(), -1);  // fixed base
  EXPECT_EQ(b.body_name(b.root_body()), "base");
  const JointMap& elbow = b.joint(2);
  EXPECT_STREQ(mj_id2name(b.model(), mjOBJ_JOINT, elbow.joint), "elbow");
  EXPECT_EQ(elbow.sign, -1);
  EXPECT_DOUBLE_EQ(b.to_model(2, 1.0), -1.0);
  EXPECT_DOUBLE_EQ(b.from_model(2, -0.5), 0.5);
  // the description's 0..2.6 and the model's -2.6..0 agree
  EXPECT_DOUBLE_EQ(elbow.min, 0.0);
  EXPECT_DOUBLE_EQ(elbow.max, 2.6);
  EXPECT_TRUE(b.feet().empty());
}

TEST(BodyModel, OffsetShiftsTheModelValue) {
  RobotDescription robot = test::robot_file(test::kTestData + "/arm.robot.xml");
  robot.joints[1].model_offset = 0.25;
  auto model = test::load_or_fail(robot);
  ASSERT_TRUE(model);
  EXPECT_DOUBLE_EQ(model->to_model(1, 0.5), 0.75);
  EXPECT_DOUBLE_EQ(model->from_model(1, 0.75), 0.5);
  // the model's range -1.8..1.8 is -2.05..1.55 in description values
  EXPECT_DOUBLE_EQ(model->joint(1).max, 1.55);
}

TEST(BodyModel, ErrorsNameTheJointTheFileAndWhatToDo) {
  RobotDescription robot = nao();
  robot.joints[3].name = "LShoulderTwist";
  std::string error;
  EXPECT_FALSE(BodyModel::load(robot, &error));
  EXPECT_THAT(error, HasSubstr("joint 'LShoulderTwist' of robot 'nao-academics'"));
  EXPECT_THAT(error, HasSubstr("has no joint 'LShoulderTwist'"));
  EXPECT_THAT(error, HasSubstr("<modelJoint>"));

  robot = nao();
  robot.model_file = "/nonexistent/nao.xml";
  EXPECT_FALSE(BodyModel::load(robot, &error));
  EXPECT_THAT(error, HasSubstr("/nonexistent/nao.xml: no such file"));

  robot.model_file.clear();
  EXPECT_FALSE(BodyModel::load(robot, &error));
  EXPECT_THAT(error, HasSubstr("names no physics model"));

  robot = nao();
  robot.feet[0].geom = "r_sole";
  EXPECT_FALSE(BodyModel::load(robot, &error));
  EXPECT_THAT(error, HasSubstr("geom 'r_sole' is not a geom of that body"));
  EXPECT_FALSE(BodyModel::load(robot, nullptr));  // the message is optional
}


// The ROBOTIS OP3 (data/models/op3.xml, numbers from ROBOTIS-OP3-Common's URDF): its 20 joints map
// by name with sign +1, the soles are the feet, the mass is the URDF's, and the URDF axes turn the
// way ROBOTIS's servo angles do: ROBOTIS's sitting pose (op3_base_module ini_pose.yaml) is a crouch
// with both soles parallel to the trunk and the feet under the hips.
TEST(BodyModel, Op3MapsItsServosAndCrouchesLikeRobotisSittingPose) {
  const RobotDescription robot = test::robot_file(test::kDataDir + "/robots/op3.robot.xml");
  const BodyModelPtr model = test::load_or_fail(robot);
  ASSERT_TRUE(model);
  const BodyModel& b = *model;
  ASSERT_EQ(b.joint_count(), 20u);
  for (std::size_t i = 0; i < robot.size(); ++i) {
    EXPECT_STREQ(mj_id2name(b.model(), mjOBJ_JOINT, b.joint(i).joint), robot.joints[i].name.c_str());
    EXPECT_EQ(b.joint(i).sign, 1.0);
    EXPECT_DOUBLE_EQ(b.joint(i).min, robot.joints[i].min) << robot.joints[i].name;
    EXPECT_DOUBLE_EQ(b.joint(i).max, robot.joints[i].max) << robot.joints[i].name;
  }
  EXPECT_EQ(b.body_name(b.root_body()), "body_link");
  ASSERT_EQ(b.feet().size(), 2u);
  EXPECT_EQ(b.feet()[0].name, "l_ank_roll_link");
  EXPECT_EQ(b.feet()[1].name, "r_ank_roll_link");
  EXPECT_NEAR(b.total_mass(), 3.14747, 0.02 * 3.14747);  // robotis_op3.inertia.xacro's sum

  const double deg = M_PI / 180;
  std::vector<double> pose(robot.size(), 0.0);
  auto set = [&](const char* name, double d) { pose[static_cast<std::size_t>(robot.index_of(name))] = d * deg; };
  set("r_sho_roll", -45), set("l_sho_roll", 45), set("r_el", 45), set("l_el", -45);
  set("r_hip_pitch", 70), set("l_hip_pitch", -70), set("r_knee", -142), set("l_knee", 142);
  set("r_ank_pitch", -70), set("l_ank_pitch", 70);
  BodyState sitting(model);
  sitting.set_pose(pose);
  for (const FootGeoms& f : b.feet()) {
    const Mat3 r = sitting.body_rotation(f.body);
    EXPECT_NEAR(r[8], 1.0, 0.01) << f.name;  // sole parallel to the trunk (2 deg of ROBOTIS's rounding)
    const Vec3 foot = sitting.to_root(sitting.body_position(f.body));
    EXPECT_LT(foot[2], -0.05) << f.name;            // below the hips
    EXPECT_LT(std::fabs(foot[0] + 0.024), 0.03) << f.name;  // under them, not thrown forward
  }
  // the knees come forward of the hips (negative r_knee, positive l_knee bend them), hands down
  for (const char* knee : {"r_knee_link", "l_knee_link"})
    EXPECT_GT(sitting.to_root(sitting.body_position(mj_name2id(b.model(), mjOBJ_BODY, knee)))[0], 0.05) << knee;
  for (const char* hand : {"r_hand_tip", "l_hand_tip"})
    EXPECT_LT(sitting.to_root(sitting.site_position(mj_name2id(b.model(), mjOBJ_SITE, hand)))[2], 0.1) << hand;
  // positive r_sho_pitch swings the right arm forward (ROBOTIS's direction), l_sho_pitch backward
  std::fill(pose.begin(), pose.end(), 0.0);
  set("r_sho_roll", -90), set("l_sho_roll", 90), set("r_sho_pitch", 45), set("l_sho_pitch", 45);
  BodyState arms(model);
  arms.set_pose(pose);
  EXPECT_GT(arms.to_root(arms.site_position(mj_name2id(b.model(), mjOBJ_SITE, "r_hand_tip")))[0], 0.1);
  EXPECT_LT(arms.to_root(arms.site_position(mj_name2id(b.model(), mjOBJ_SITE, "l_hand_tip")))[0], -0.1);
}

}  // namespace
}  // namespace kme::body
