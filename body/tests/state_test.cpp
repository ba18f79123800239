// BodyState: kinematic poses, forward kinematics, Jacobians, centre of mass, distances.
#include <cmath>
#include <numbers>

#include <gmock/gmock.h>

#include "fixture.hpp"
#include "kme/body/distance.hpp"
#include "kme/body/state.hpp"

namespace kme::body {
namespace {

using test::nao_model;

std::vector<double> zeros(const BodyModel& b) { return std::vector<double>(b.joint_count(), 0.0); }

void expect_near(const Vec3& a, const Vec3& b, double tol) {
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(a[static_cast<std::size_t>(k)], b[static_cast<std::size_t>(k)], tol) << "component " << k;
}

TEST(BodyState, ForwardKinematicsOfTheNaoLinks) {
  BodyState s(nao_model());
  const BodyModel& b = s.body();
  auto v = zeros(b);
  s.set_pose(v);
  // Aldebaran's link lengths: hip offset (0, 0.05, -0.085), thigh 0.1, tibia 0.1029
  expect_near(s.body_position(b.body_id("LFoot")), {0, 0.05, -0.2879}, 1e-9);
  expect_near(s.body_position(b.body_id("LElbow")), {0.105, 0.113, 0.1}, 1e-9);
  // shoulder pitch +90 degrees points the upper arm down
  v[static_cast<std::size_t>(b.robot().index_of("LShoulderPitch"))] = std::numbers::pi / 2;
  s.set_pose(v);
  expect_near(s.body_position(b.body_id("LElbow")), {0, 0.113, -0.005}, 1e-9);
}

TEST(BodyState, PoseIsClampedAndTheHipFollowerFollows) {
  BodyState s(nao_model());
  const RobotDescription& r = s.body().robot();
  auto v = zeros(s.body());
  v[static_cast<std::size_t>(r.index_of("LHipYawPitch"))] = -0.4;
  v[static_cast<std::size_t>(r.index_of("RHipYawPitch"))] = 0.3;   // ignored: one motor
  v[static_cast<std::size_t>(r.index_of("HeadYaw"))] = 7.0;        // beyond the limit
  v[static_cast<std::size_t>(r.index_of("HeadPitch"))] = NAN;      // unset: the rest value
  s.set_pose(v);
  const auto back = s.pose();
  EXPECT_DOUBLE_EQ(back[static_cast<std::size_t>(r.index_of("RHipYawPitch"))], -0.4);
  EXPECT_DOUBLE_EQ(back[static_cast<std::size_t>(r.index_of("HeadYaw"))], r.joints[static_cast<std::size_t>(r.index_of("HeadYaw"))].max);
  EXPECT_DOUBLE_EQ(back[static_cast<std::size_t>(r.index_of("HeadPitch"))], r.joints[static_cast<std::size_t>(r.index_of("HeadPitch"))].rest);
}

TEST(BodyState, ModelJointTiedByAnEqualityFollowsItsLeader) {
  // nao-v6 names one LHipYawPitch; the model's RHipYawPitch follows it (equality constraint)
  auto model = test::load_or_fail(test::nao("nao-v6"));
  ASSERT_TRUE(model);
  ASSERT_EQ(model->model_followers().size(), 1u);
  BodyState s(model);
  auto v = model->robot().rest_pose();
  v[static_cast<std::size_t>(model->robot().index_of("LHipYawPitch"))] = -0.4;
  s.set_pose(v);
  const mjModel* m = s.model();
  EXPECT_DOUBLE_EQ(s.data()->qpos[m->jnt_qposadr[mj_name2id(m, mjOBJ_JOINT, "RHipYawPitch")]], -0.4);
}

TEST(BodyState, CentreOfMassIsTheMassWeightedMean) {
  BodyState s(nao_model());
  s.set_pose(s.body().robot().rest_pose());
  const mjModel* m = s.model();
  double sum[3] = {0, 0, 0}, mass = 0;
  for (int b = 1; b < m->nbody; ++b) {
    for (int k = 0; k < 3; ++k) sum[k] += m->body_mass[b] * s.data()->xipos[3 * b + k];
    mass += m->body_mass[b];
  }
  expect_near(s.com(), {sum[0] / mass, sum[1] / mass, sum[2] / mass}, 1e-12);
}

// Jacobians against central differences of the kinematics
TEST(BodyState, JacobiansMatchFiniteDifferences) {
  BodyState s(nao_model());
  const BodyModel& b = s.body();
  const int nv = s.model()->nv;
  auto v = b.robot().rest_pose();
  s.set_pose(v);
  const int hand = b.body_id("LWrist");
  const Vec3 p = s.body_position(hand);
  std::vector<double> jp(static_cast<std::size_t>(3 * nv)), jc(static_cast<std::size_t>(3 * nv));
  s.point_jacobian(hand, p, jp.data(), nullptr);
  s.com_jacobian(jc.data());
  const double h = 1e-6;
  for (const char* name : {"LShoulderPitch", "LElbowRoll", "LKneePitch", "HeadYaw"}) {
    const auto i = static_cast<std::size_t>(b.robot().index_of(name));
    auto plus = v, minus = v;
    plus[i] += h;
    minus[i] -= h;
    s.set_pose(plus);
    const Vec3 hp = s.body_position(hand), cp = s.com();
    s.set_pose(minus);
    const Vec3 hm = s.body_position(hand), cm = s.com();
    const int dof = b.joint(i).dof;
    for (int k = 0; k < 3; ++k) {
      const auto kk = static_cast<std::size_t>(k);
      EXPECT_NEAR(jp[static_cast<std::size_t>(k * nv + dof)], (hp[kk] - hm[kk]) / (2 * h), 1e-6) << name;
      EXPECT_NEAR(jc[static_cast<std::size_t>(k * nv + dof)], (cp[kk] - cm[kk]) / (2 * h), 1e-6) << name;
    }
  }
}

TEST(BodyState, RootFrameOfAFixedBase) {
  BodyState s(test::arm_model());
  // the arm's base stands 0.1 m above the world's origin
  expect_near(s.to_root({0, 0, 0.1}), {0, 0, 0}, 1e-12);
  expect_near(s.from_root({0, 0, 0.5}), {0, 0, 0.6}, 1e-12);
  // straight up: base 0.1 + 0.05 + 0.05 + 0.3 + 0.25 + 0.05 = 0.8 to the hand
  s.set_pose(std::vector<double>(6, 0.0));
  expect_near(s.body_position(s.body().body_id("hand")), {0, 0, 0.8}, 1e-12);
}

TEST(BodyState, SetRootMovesAFreeRobotOnly) {
  BodyState s(nao_model());
  s.set_root({1, 2, 3}, {1, 0, 0, 0});
  expect_near(s.body_position(s.body().root_body()), {1, 2, 3}, 1e-12);
  BodyState arm(test::arm_model());
  arm.set_root({1, 2, 3}, {1, 0, 0, 0});
  expect_near(arm.body_position(arm.body().root_body()), {0, 0, 0.1}, 1e-12);
}

TEST(BodyDistance, HandsApartAndTogether) {
  BodyState s(nao_model());
  const BodyModel& b = s.body();
  s.set_pose(zeros(b));
  // arms straight forward at zero: the hands are about 2 x 0.113 m apart minus their radii
  const auto d = body_distance(s, b.body_id("LWrist"), b.body_id("RWrist"));
  ASSERT_TRUE(d.valid());
  EXPECT_NEAR(d.distance, 2 * 0.113 - 2 * 0.02, 0.01);
  EXPECT_GT(d.point1[1], d.point2[1]);  // point 1 on the left hand
  EXPECT_NEAR(d.point1[1] - d.point2[1], d.distance, 1e-6);
  // elbows bent inwards bring the hands into each other
  auto v = zeros(b);
  v[static_cast<std::size_t>(b.robot().index_of("LElbowRoll"))] = -1.5;
  v[static_cast<std::size_t>(b.robot().index_of("RElbowRoll"))] = 1.5;
  s.set_pose(v);
  EXPECT_LT(body_distance(s, b.body_id("LWrist"), b.body_id("RWrist")).distance, 0.0);
  // beyond the maximum distance there is no answer
  EXPECT_FALSE(body_distance(s, b.body_id("LFoot"), b.body_id("Head"), 0.05).valid());
}

}  // namespace
}  // namespace kme::body
