// kme robot import on the bundled Nao, the test arm (MJCF without servos) and a small biped (URDF).
#include <cmath>
#include <filesystem>
#include <fstream>
#include <chrono>
#include <set>
#include <sstream>

#include <gmock/gmock.h>

#include "fixture.hpp"
#include "kme/body/balance.hpp"
#include "kme/body/import.hpp"
#include "kme/body/state.hpp"

namespace kme::body {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

class Import : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("kme_body_import_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  // imports, then reads the description back from disk as every tool does
  RobotDescription imported(const std::string& model, const std::string& name, ImportResult* out = nullptr) {
    ImportOptions o;
    o.name = name;
    o.out_dir = dir_.string();
    ImportResult r = import_robot(model, o);
    EXPECT_TRUE(r.robot) << r.error;
    EXPECT_EQ(r.description_path, (dir_ / (name + ".robot.xml")).string());
    if (out) *out = r;
    return test::robot_file(r.description_path);
  }
  fs::path dir_;
};

TEST_F(Import, NaoGivesTheBundledDescriptionsMap) {
  ImportResult r;
  const RobotDescription got = imported(test::kDataDir + "/models/nao.xml", "nao-imported", &r);
  const RobotDescription want = test::nao("nao-academics");
  EXPECT_TRUE(r.sim_model_path.empty());  // the model has servos, a free root and a floor
  EXPECT_EQ(fs::path(got.model_file).filename(), "nao.xml");
  // the actuators' order, which is NAOqi's "Body" order
  ASSERT_EQ(got.joint_names(), want.joint_names());
  for (std::size_t i = 0; i < got.size(); ++i) {
    const Joint &g = got.joints[i], &w = want.joints[i];
    EXPECT_DOUBLE_EQ(g.min, w.min) << g.name;
    EXPECT_DOUBLE_EQ(g.max, w.max) << g.name;
    EXPECT_DOUBLE_EQ(g.max_effort, w.max_effort) << g.name;
    EXPECT_EQ(g.chain, w.chain) << g.name;
    EXPECT_EQ(g.mirror_partner, w.mirror_partner) << g.name;
    EXPECT_EQ(g.mirror_sign, w.mirror_sign) << g.name;
    EXPECT_NEAR(g.rest, w.rest, 1e-9) << g.name;  // the model's rest keyframe
  }
  std::vector<std::string> chains;
  for (const Chain& c : got.chains) chains.push_back(c.name);
  EXPECT_EQ(chains, (std::vector<std::string>{"Head", "LArm", "RArm", "LLeg", "RLeg"}));
  EXPECT_EQ(got.chains[1].side, "left");
  ASSERT_EQ(got.default_couplings.size(), 1u);
  EXPECT_TRUE(got.default_couplings[0].mechanical);
  EXPECT_EQ(got.joints[static_cast<std::size_t>(got.default_couplings[0].left)].name, "LHipYawPitch");
  EXPECT_EQ(got.joints[static_cast<std::size_t>(got.default_couplings[0].right)].name, "RHipYawPitch");
  ASSERT_EQ(got.feet.size(), 2u);
  EXPECT_EQ(got.feet[0].body, "LFoot");
  EXPECT_EQ(got.feet[0].geom, "l_sole");
  // and it is a body at once
  EXPECT_TRUE(test::load_or_fail(got));
}

TEST_F(Import, ArmWithoutServosGetsASimulatorCopy) {
  ImportResult r;
  const RobotDescription got = imported(test::kTestData + "/arm.xml", "arm", &r);
  ASSERT_EQ(got.size(), 6u);
  EXPECT_EQ(got.joints[2].name, "elbow");
  EXPECT_DOUBLE_EQ(got.joints[2].min, -2.6);
  ASSERT_EQ(got.chains.size(), 1u);
  EXPECT_EQ(got.chains[0].name, "Arm");
  for (std::size_t i = 0; i < got.size(); ++i) EXPECT_EQ(got.mirror_index[i], static_cast<int>(i));  // all central
  // yaw joints change sign in the mirror, pitch joints keep it
  EXPECT_EQ(got.joints[0].mirror_sign, -1);
  EXPECT_EQ(got.joints[1].mirror_sign, +1);
  EXPECT_TRUE(got.feet.empty());
  EXPECT_EQ(r.sim_model_path, (dir_ / "arm.sim.xml").string());
  EXPECT_EQ(got.model_file, (dir_ / "arm.sim.xml").string());  // resolved by the loader
  auto model = test::load_or_fail(got);
  ASSERT_TRUE(model);
  EXPECT_EQ(model->root_qpos(), -1);  // still a fixed base
  EXPECT_EQ(model->model()->nu, 6);   // a servo per joint
}

TEST_F(Import, UrdfBipedStandsOnItsFeet) {
  ImportResult r;
  const RobotDescription got = imported(test::kTestData + "/biped.urdf", "biped", &r);
  ASSERT_EQ(got.size(), 12u);
  std::set<std::string> chains;
  for (const Chain& c : got.chains) chains.insert(c.name);
  EXPECT_EQ(chains, (std::set<std::string>{"LLeg", "RLeg"}));
  const auto j = [&](const char* n) { return got.joints[static_cast<std::size_t>(got.index_of(n))]; };
  EXPECT_EQ(j("l_hip_yaw").mirror_partner, "r_hip_yaw");
  EXPECT_EQ(j("l_hip_yaw").mirror_sign, -1);
  EXPECT_EQ(j("l_hip_roll").mirror_sign, -1);
  EXPECT_EQ(j("l_hip_pitch").mirror_sign, +1);
  EXPECT_EQ(j("l_knee").coupling_partner, "r_knee");
  EXPECT_EQ(j("l_knee").coupling_kind, CouplingKind::matching);
  EXPECT_DOUBLE_EQ(j("l_knee").max_effort, 6.0);   // URDF <limit effort>
  EXPECT_DOUBLE_EQ(j("l_knee").max_velocity, 6.0);  // URDF <limit velocity>
  ASSERT_EQ(got.feet.size(), 2u);
  EXPECT_EQ(got.feet[0].body, "l_foot");
  EXPECT_FALSE(r.sim_model_path.empty());
  // the simulator copy floats: it stands on its soles with the CoM between them
  auto model = test::load_or_fail(got);
  ASSERT_TRUE(model);
  EXPECT_GE(model->root_qpos(), 0);
  BodyState s(model);
  s.set_pose(got.rest_pose());
  rest_on_ground(s);
  const Balance b = balance(s);
  EXPECT_EQ(b.support.feet.size(), 2u);
  EXPECT_GT(b.margin, 0.02);
}

TEST_F(Import, BadModelSaysWhy) {
  ImportOptions o;
  o.out_dir = dir_.string();
  auto r = import_robot((dir_ / "missing.xml").string(), o);
  EXPECT_FALSE(r.robot);
  EXPECT_THAT(r.error, HasSubstr("missing.xml: no such file"));
  fs::create_directories(dir_);
  std::ofstream(dir_ / "broken.xml") << "<mujoco><worldbody><body><joint type='hinge'/></body></worldbody>";
  r = import_robot((dir_ / "broken.xml").string(), o);
  EXPECT_FALSE(r.robot);
  EXPECT_THAT(r.error, HasSubstr("broken.xml"));
  EXPECT_FALSE(fs::exists(dir_ / "broken.robot.xml"));
}

TEST_F(Import, AMalformedUrdfIsAMessageNeverACrashOfMujocosReader) {
  // MuJoCo 2.2.2's URDF reader segfaulted on a joint of an unknown type
  std::ifstream in(test::kTestData + "/biped.urdf");
  const std::string biped((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto first_type = biped.find("type=\"revolute\"");
  ASSERT_NE(first_type, std::string::npos);
  fs::create_directories(dir_);
  ImportOptions o;
  o.out_dir = dir_.string();
  const auto variant = [&](const std::string& name, std::string text) {
    std::ofstream(dir_ / name) << text;
    return (dir_ / name).string();
  };
  std::string wobbly = biped;
  wobbly.replace(first_type, 15, "type=\"wobbly\"");
  auto r = import_robot(variant("wobbly.urdf", wobbly), o);
  EXPECT_FALSE(r.robot);
  EXPECT_THAT(r.error, HasSubstr("wobbly.urdf: joint '"));
  EXPECT_THAT(r.error, HasSubstr("type 'wobbly' is not one MuJoCo's URDF reader takes"));
  std::string error;
  EXPECT_EQ(load_mujoco_model((dir_ / "wobbly.urdf").string(), &error), nullptr);
  EXPECT_THAT(error, HasSubstr("type 'wobbly'"));
  // a limit of no number, and an inverted one
  std::string nan_limit = biped;
  const auto lower = nan_limit.find("lower=\"");
  ASSERT_NE(lower, std::string::npos);
  nan_limit.insert(lower + 7, "nan");
  r = import_robot(variant("nan.urdf", nan_limit), o);
  EXPECT_THAT(r.error, HasSubstr("limit lower is not a finite number"));
  // a joint name KME's reader refuses (a blank: it travels in protocol lines): nothing is written
  std::string blank = biped;
  blank.replace(blank.find("name=\"l_hip_yaw\""), 16, "name=\"l hip yaw\"");
  r = import_robot(variant("blank.urdf", blank), o);
  EXPECT_FALSE(r.robot);
  EXPECT_THAT(r.error, HasSubstr("KME could not read the description it would write"));
  EXPECT_THAT(r.error, HasSubstr("joint name 'l hip yaw' cannot be used"));
  EXPECT_FALSE(fs::exists(dir_ / "blank.robot.xml"));
}

TEST_F(Import, AUrdfMustBeATreeOfAReasonableDepth) {
  // a chain of 2,000 links took MuJoCo's set-up 44 s (about n^3) before failing on MJCF's nesting
  // limit; loops and links with two parents are not a tree
  fs::create_directories(dir_);
  const auto chain = [&](const std::string& name, int links, const std::string& extra) {
    std::ostringstream u;
    u << "<robot name=\"" << name << "\"><link name=\"l0\"/>";
    for (int i = 1; i < links; ++i)
      u << "<link name=\"l" << i << "\"><inertial><mass value=\"0.1\"/><inertia ixx=\"0.001\" iyy=\"0.001\" "
        << "izz=\"0.001\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial></link><joint name=\"j" << i << "\" type=\"revolute\"><parent link=\"l" << i - 1
        << "\"/><child link=\"l" << i << "\"/><axis xyz=\"0 1 0\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" "
        << "velocity=\"1\"/></joint>";
    u << extra << "</robot>";
    const fs::path path = dir_ / (name + ".urdf");
    std::ofstream(path) << u.str();
    return path.string();
  };
  ImportOptions o;
  o.out_dir = dir_.string();
  const auto t0 = std::chrono::steady_clock::now();
  auto r = import_robot(chain("deep", 2000, ""), o);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 10.0);
  EXPECT_FALSE(r.robot);
  EXPECT_THAT(r.error, HasSubstr("joints from the root; KME takes at most 100 (robots are under 30"));
  r = import_robot(chain("loop", 5, "<joint name=\"back\" type=\"revolute\"><parent link=\"l4\"/><child link=\"l0\"/>"
                                   "<axis xyz=\"0 1 0\"/></joint>"),
                   o);
  EXPECT_FALSE(r.robot);
  EXPECT_THAT(r.error, HasSubstr("the joints make a loop through link"));
  r = import_robot(chain("two", 5, "<joint name=\"second\" type=\"revolute\"><parent link=\"l1\"/><child link=\"l3\"/>"
                                  "<axis xyz=\"0 1 0\"/></joint>"),
                   o);
  EXPECT_FALSE(r.robot);
  EXPECT_THAT(r.error, HasSubstr("joint 'second': link 'l3' is already the child of another joint"));
  // 60 deep is taken
  r = import_robot(chain("snake", 61, ""), o);
  EXPECT_TRUE(r.robot) << r.error;
}

TEST_F(Import, RobotisNamesGiveArmsAndLegsNotLinkNames) {
  // ROBOTIS OP3 (MuJoCo Menagerie's robotis_op3) names joints l_sho_pitch, l_el, r_ank_roll and
  // bodies l_sho_pitch_link: its arms were chains named 'Ll_sho_pitch_link' and 'Rr_sho_pitch_link'
  fs::create_directories(dir_);
  std::ostringstream x;
  const auto body = [&](const std::string& name, const std::string& joint, const std::string& pos,
                        const std::string& axis) {
    x << "<body name=\"" << name << "\" pos=\"" << pos << "\"><inertial pos=\"0 0 0\" mass=\"0.1\" diaginertia=\"1e-4 1e-4 1e-4\"/>"
      << "<joint name=\"" << joint << "\" axis=\"" << axis << "\" limited=\"true\" range=\"-1 1\"/><geom type=\"box\" size=\"0.01 0.01 0.01\"/>";
  };
  x << "<mujoco model=\"op3ish\"><worldbody><body name=\"body_link\" pos=\"0 0 0.3\"><freejoint/>"
    << "<inertial pos=\"0 0 0\" mass=\"1\" diaginertia=\"1e-2 1e-2 1e-2\"/><geom type=\"box\" size=\"0.05 0.05 0.05\"/>";
  body("head_pan_link", "head_pan", "0 0 0.06", "0 0 1");
  body("head_tilt_link", "head_tilt", "0 0 0.02", "0 1 0");
  x << "</body></body>";
  for (const std::string side : {"l", "r"}) {
    const std::string y = side == "l" ? "0.08" : "-0.08";
    body(side + "_sho_pitch_link", side + "_sho_pitch", "0 " + y + " 0.04", "0 1 0");
    body(side + "_sho_roll_link", side + "_sho_roll", "0 0 -0.02", "1 0 0");
    body(side + "_el_link", side + "_el", "0 0 -0.06", "1 0 0");
    x << "</body></body></body>";
    const std::string yl = side == "l" ? "0.035" : "-0.035";
    body(side + "_hip_yaw_link", side + "_hip_yaw", "0 " + yl + " -0.06", "0 0 1");
    body(side + "_hip_pitch_link", side + "_hip_pitch", "0 0 -0.02", "0 1 0");
    body(side + "_knee_link", side + "_knee", "0 0 -0.1", "0 1 0");
    body(side + "_ank_pitch_link", side + "_ank_pitch", "0 0 -0.1", "0 1 0");
    x << "</body></body></body></body>";
  }
  x << "</body></worldbody></mujoco>";
  std::ofstream(dir_ / "op3ish.xml") << x.str();
  ImportResult r;
  const RobotDescription robot = imported((dir_ / "op3ish.xml").string(), "op3ish", &r);
  std::set<std::string> names;
  for (const auto& c : robot.chains) names.insert(c.name);
  EXPECT_EQ(names, (std::set<std::string>{"Head", "LArm", "RArm", "LLeg", "RLeg"}));
  for (const auto& j : robot.joints)
    if (j.name == "l_el") {
      EXPECT_EQ(j.chain, "LArm");
    }
}

}  // namespace
}  // namespace kme::body
