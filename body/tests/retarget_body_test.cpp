// The bundled Nao <-> OP3 joint maps (data/maps/nao-to-op3.map, op3-to-nao.map) checked on the
// two bodies: a Nao pose and its retargeted OP3 pose put every limb the same way in the trunk's
// frame. This is what the maps' signs and offsets claim; the bodies' proportions differ, the
// directions must not.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "fixture.hpp"
#include "kme/body/state.hpp"
#include "kme/retarget.hpp"

namespace kme::body {
namespace {

// one limb: its body on each robot and the direction along (or about) it in that body's frame
struct Limb {
  const char* nao;
  Vec3 nao_axis;
  const char* op3;
  Vec3 op3_axis;
};

// the Nao's arm links point along x at its zero pose, the OP3's along y (left) or -y (right);
// each forearm's elbow hinge is z on the Nao, x on the OP3; legs and head: every axis alike
const Limb kLimbs[] = {
    {"LBicep", {1, 0, 0}, "l_sho_roll_link", {0, 1, 0}},    {"LForeArm", {1, 0, 0}, "l_el_link", {0, 1, 0}},
    {"LForeArm", {0, 0, 1}, "l_el_link", {1, 0, 0}},        {"RBicep", {1, 0, 0}, "r_sho_roll_link", {0, -1, 0}},
    {"RForeArm", {1, 0, 0}, "r_el_link", {0, -1, 0}},       {"RForeArm", {0, 0, 1}, "r_el_link", {1, 0, 0}},
    {"Head", {1, 0, 0}, "head_tilt_link", {1, 0, 0}},       {"Head", {0, 1, 0}, "head_tilt_link", {0, 1, 0}},
    {"LThigh", {0, 0, 1}, "l_hip_pitch_link", {0, 0, 1}},   {"LThigh", {0, 1, 0}, "l_hip_pitch_link", {0, 1, 0}},
    {"LTibia", {0, 0, 1}, "l_knee_link", {0, 0, 1}},        {"LFoot", {1, 0, 0}, "l_ank_roll_link", {1, 0, 0}},
    {"LFoot", {0, 0, 1}, "l_ank_roll_link", {0, 0, 1}},     {"RThigh", {0, 0, 1}, "r_hip_pitch_link", {0, 0, 1}},
    {"RThigh", {0, 1, 0}, "r_hip_pitch_link", {0, 1, 0}},   {"RTibia", {0, 0, 1}, "r_knee_link", {0, 0, 1}},
    {"RFoot", {1, 0, 0}, "r_ank_roll_link", {1, 0, 0}},     {"RFoot", {0, 0, 1}, "r_ank_roll_link", {0, 0, 1}},
};

Vec3 turned(const BodyState& s, int body, const Vec3& v) {
  const Mat3 r = s.body_rotation(body);
  return {r[0] * v[0] + r[1] * v[1] + r[2] * v[2], r[3] * v[0] + r[4] * v[1] + r[5] * v[2],
          r[6] * v[0] + r[7] * v[1] + r[8] * v[2]};
}

kme::JointMap bundled(const std::string& name) {
  Diagnostics d;
  auto map = read_joint_map(test::kDataDir + "/maps/" + name + ".map", d);
  EXPECT_TRUE(map) << d.to_string();
  return map ? *map : kme::JointMap{};
}

// one pose as a motion of that robot
Motion one_pose(const RobotDescription& robot, const std::vector<double>& values) {
  Motion m;
  m.robot = robot.name;
  m.joints = robot.joint_names();
  Pose pose;
  pose.values = Pose::full(values);
  m.poses.push_back(std::move(pose));
  return m;
}

// the values a map gives, before clamping (to see whether the robot's limits changed them)
double mapped(const kme::JointMap& map, const std::string& to, const RobotDescription& from, const std::vector<double>& v) {
  for (const auto& e : map.entries)
    if (e.to == to) return e.offset + e.sign * e.scale * v[static_cast<std::size_t>(from.index_of(e.from))];
  return NAN;
}

TEST(RetargetBodies, EveryLimbOfANaoPosePointsTheSameWayOnTheOp3AndBack) {
  const RobotDescription nao = test::nao("nao-v6"), op3 = test::robot_file(test::kDataDir + "/robots/op3.robot.xml");
  const kme::JointMap to_op3 = bundled("nao-to-op3"), to_nao = bundled("op3-to-nao");
  BodyState nao_body(test::load_or_fail(nao)), op3_body(test::load_or_fail(op3));
  std::mt19937 random(7);
  int compared = 0;
  for (int trial = 0; trial < 400; ++trial) {
    // a Nao pose anywhere within its limits, with the joints the OP3 lacks at 0
    std::vector<double> v(nao.size());
    for (std::size_t j = 0; j < nao.size(); ++j)
      v[j] = std::uniform_real_distribution<double>(nao.joints[j].min, nao.joints[j].max)(random);
    for (const char* absent : {"LElbowYaw", "RElbowYaw", "LHipYawPitch"})
      v[static_cast<std::size_t>(nao.index_of(absent))] = 0.0;
    auto on_op3 = retarget(one_pose(nao, v), op3, to_op3);
    ASSERT_TRUE(on_op3.motion) << on_op3.diagnostics.to_string();
    std::vector<double> w(op3.size());
    bool clamped = false;
    for (std::size_t j = 0; j < op3.size(); ++j) {
      w[j] = *on_op3.motion->poses[0].values[j];
      clamped = clamped || std::abs(w[j] - mapped(to_op3, op3.joints[j].name, nao, v)) > 1e-12;
    }
    if (clamped) continue;  // the OP3 cannot reach it: nothing to compare
    ++compared;
    nao_body.set_pose(v);
    op3_body.set_pose(w);
    for (const Limb& limb : kLimbs) {
      SCOPED_TRACE(std::string(limb.nao) + " / " + limb.op3 + ", trial " + std::to_string(trial));
      const Vec3 a = turned(nao_body, nao_body.body().body_id(limb.nao), limb.nao_axis);
      const Vec3 b = turned(op3_body, op3_body.body().body_id(limb.op3), limb.op3_axis);
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(a[k], b[k], 1e-9);
    }
    // and back onto the Nao: the same values (the elbow yaw set to 0, the hand and wrist unset)
    auto back = retarget(one_pose(op3, w), nao, to_nao);
    ASSERT_TRUE(back.motion) << back.diagnostics.to_string();
    for (const auto& e : to_nao.entries) {
      const auto j = static_cast<std::size_t>(nao.index_of(e.to));
      ASSERT_TRUE(back.motion->poses[0].values[j]) << e.to;
      EXPECT_NEAR(*back.motion->poses[0].values[j], v[j], 1e-9) << e.to;
    }
  }
  // most poses fit both robots (the OP3's arms and legs turn further than the Nao's)
  EXPECT_GT(compared, 100);
}

TEST(RetargetBodies, TheOp3sOwnGetUpArmsAreTheNaosArmsForwardAndBack) {
  // ROBOTIS's get-up pages: face down the arms swing forward (r_sho_pitch +93 deg, l_sho_pitch
  // -93 deg), face up backward (-105 / +105); on the Nao forward is ShoulderPitch near 0, back
  // past +90 deg (pointing down at +90)
  const RobotDescription op3 = test::robot_file(test::kDataDir + "/robots/op3.robot.xml");
  const kme::JointMap to_nao = bundled("op3-to-nao");
  const auto shoulder_pitches = [&](double r, double l) {
    std::vector<double> w(op3.size(), 0.0);
    w[static_cast<std::size_t>(op3.index_of("r_sho_pitch"))] = r * M_PI / 180;
    w[static_cast<std::size_t>(op3.index_of("l_sho_pitch"))] = l * M_PI / 180;
    const RobotDescription nao = test::nao("nao-v6");
    auto m = retarget(one_pose(op3, w), nao, to_nao);
    EXPECT_TRUE(m.motion);
    const auto& p = m.motion->poses[0];
    return std::pair{*p.values[static_cast<std::size_t>(nao.index_of("RShoulderPitch"))] * 180 / M_PI,
                     *p.values[static_cast<std::size_t>(nao.index_of("LShoulderPitch"))] * 180 / M_PI};
  };
  const auto forward = shoulder_pitches(93, -93);
  EXPECT_NEAR(forward.first, -3, 1e-9);
  EXPECT_NEAR(forward.second, -3, 1e-9);
  const auto back = shoulder_pitches(-105, 105);
  // (195 deg is past the Nao's 119.5 deg: clamped)
  EXPECT_NEAR(back.first, 119.5, 0.01);
  EXPECT_NEAR(back.second, 119.5, 0.01);
}

}  // namespace
}  // namespace kme::body
