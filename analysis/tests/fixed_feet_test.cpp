// The fixed-feet inverse dynamics against closed forms (cart-table ZMP, a pendulum) and against
// finite differences of the root's placement on the Nao.
#include "kme/analysis/fixed_feet.hpp"

#include <array>
#include <cmath>

#include "fixture.hpp"
#include "kme/body/balance.hpp"

namespace kme::analysis {
namespace {

using test::load_or_fail;
using test::testbot;

constexpr double g = 9.81;

TEST(FixedFeet, SliderZmpIsTheCartTableModel) {
  auto model = load_or_fail(testbot("slider"));
  ASSERT_TRUE(model);
  FixedFeetDynamics dyn(model);
  body::BodyState state(model);
  DynamicsResult r;
  const double foot = 2, weight = 1, height = 0.32, armature = 0.5;  // slider.xml
  for (const double x : {0.0, 0.05, -0.08})
    for (const double acc : {0.0, 3.0, -7.5}) {
      const double x_v[1] = {x}, v[1] = {0.4}, a[1] = {acc};
      state.set_pose(x_v);
      ASSERT_TRUE(body::rest_on_ground(state));
      const auto support = body::support_polygon(state);
      dyn.compute(state, support, v, a, r);
      ASSERT_TRUE(r.grounded);
      // x_zmp = (sum m_i x_i g - sum m_i z_i xddot_i) / (M g): the foot stands still at x = 0
      const double expect = (weight * x * g - weight * height * acc) / ((foot + weight) * g);
      EXPECT_NEAR(r.zmp.x, expect, 1e-9) << "x " << x << " a " << acc;
      EXPECT_NEAR(r.zmp.y, 0.0, 1e-9);
      EXPECT_NEAR(r.normal_force, (foot + weight) * g, 1e-9);
      // the slide's force moves the weight and the rotor (armature); gravity is across the slide
      EXPECT_NEAR(r.torque[0], (weight + armature) * acc, 1e-9);
      // the ZMP margin is the distance to the sole's edge (0.1 m half length)
      EXPECT_NEAR(r.zmp_margin, std::min(0.1 - std::fabs(expect), 0.05), 1e-9);
    }
}

TEST(FixedFeet, PendulumTorqueIsInertiaTimesAccelerationPlusGravity) {
  auto model = load_or_fail(testbot("pendulum"));
  ASSERT_TRUE(model);
  FixedFeetDynamics dyn(model);
  body::BodyState state(model);
  DynamicsResult r;
  const double m = 0.5, l = 0.2, inertia = m * l * l + 1e-6 + 0.01;  // pendulum.xml
  for (const double q : {-1.2, 0.0, 0.7})
    for (const double v : {0.0, 2.0})
      for (const double a : {0.0, 4.0, -10.0}) {
        const double qv[1] = {q}, vv[1] = {v}, av[1] = {a};
        state.set_pose(qv);
        dyn.compute(state, body::SupportPolygon{}, vv, av, r);
        EXPECT_TRUE(r.grounded);  // a fixed base needs no ground
        EXPECT_NEAR(r.torque[0], inertia * a + m * g * l * std::cos(q), 1e-9) << q << " " << v << " " << a;
      }
  const auto i = dyn.joint_inertia();
  ASSERT_EQ(i.size(), 1u);
  EXPECT_NEAR(i[0], inertia, 1e-9);
}

// The root's velocity and acceleration keep the stance foot still: compare with central finite
// differences of the root's position when the foot is held where it is
TEST(FixedFeet, RootMotionKeepsTheStanceFootStill) {
  auto robot = test::bundled("nao-rc");
  auto model = load_or_fail(robot);
  ASSERT_TRUE(model);
  FixedFeetDynamics dyn(model);
  const std::size_t n = robot.size();
  auto q0 = test::pose_with(robot, {{"LHipPitch", -0.6}, {"LKneePitch", 1.1}, {"LAnklePitch", -0.5},
                                    {"RHipPitch", -0.6}, {"RKneePitch", 1.1}, {"RAnklePitch", -0.5},
                                    {"LHipRoll", 0.05}, {"RHipRoll", 0.05}});
  std::vector<double> v(n, 0.0), a(n, 0.0);
  for (const char* name : {"LHipPitch", "RHipPitch"}) v[static_cast<std::size_t>(robot.index_of(name))] = -0.8;
  for (const char* name : {"LKneePitch", "RKneePitch"}) v[static_cast<std::size_t>(robot.index_of(name))] = 1.5;
  for (const char* name : {"LAnklePitch", "RAnklePitch"}) v[static_cast<std::size_t>(robot.index_of(name))] = -0.7;
  v[static_cast<std::size_t>(robot.index_of("LAnkleRoll"))] = 0.3;
  v[static_cast<std::size_t>(robot.index_of("RAnkleRoll"))] = 0.3;
  for (const char* name : {"LKneePitch", "RKneePitch"}) a[static_cast<std::size_t>(robot.index_of(name))] = -4;
  a[static_cast<std::size_t>(robot.index_of("LHipRoll"))] = 2;
  a[static_cast<std::size_t>(robot.index_of("RHipRoll"))] = 2;

  body::BodyState state(model);
  state.set_pose(q0);
  ASSERT_TRUE(body::rest_on_ground(state));
  const auto support = body::support_polygon(state);
  DynamicsResult r;
  dyn.compute(state, support, v, a, r);
  ASSERT_GE(r.stance_foot, 0);
  const int foot = model->feet()[static_cast<std::size_t>(r.stance_foot)].body;
  const auto root_v = std::vector<double>(dyn.root_velocity().begin(), dyn.root_velocity().end());
  const auto root_a = std::vector<double>(dyn.root_acceleration().begin(), dyn.root_acceleration().end());

  // the root's position at time h with the foot held: foot frame fixed in the world
  const body::Vec3 foot_p = state.body_position(foot);
  const body::Mat3 foot_r = state.body_rotation(foot);
  const int root = model->root_body();
  auto root_position = [&](double h) {
    std::vector<double> q(n);
    for (std::size_t j = 0; j < n; ++j) q[j] = q0[j] + v[j] * h + 0.5 * a[j] * h * h;
    body::BodyState s(model);
    s.set_pose(q);  // root at the origin, upright
    // the foot in the root's frame (root = identity), then root = foot_world * foot_in_root^-1
    const body::Vec3 fp = s.body_position(foot);
    const body::Mat3 fr = s.body_rotation(foot);
    const body::Vec3 rp = s.body_position(root);
    // R_root = foot_r * fr^T; p_root = foot_p + R_root * (rp - fp)
    std::array<double, 9> R{};
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 3; ++k)
        for (int m = 0; m < 3; ++m) R[3 * i + k] += foot_r[3 * i + m] * fr[3 * k + m];
    body::Vec3 out{};
    for (int i = 0; i < 3; ++i) {
      out[i] = foot_p[i];
      for (int k = 0; k < 3; ++k) out[i] += R[3 * i + k] * (rp[k] - fp[k]);
    }
    return out;
  };
  const double h = 1e-4;
  const auto minus = root_position(-h), zero = root_position(0), plus = root_position(h);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(zero[i], state.body_position(root)[i], 1e-9);
    EXPECT_NEAR(root_v[static_cast<std::size_t>(i)], (plus[i] - minus[i]) / (2 * h), 1e-5) << i;
    EXPECT_NEAR(root_a[static_cast<std::size_t>(i)], (plus[i] - 2 * zero[i] + minus[i]) / (h * h), 2e-3) << i;
  }
}

TEST(FixedFeet, StandingStillTheZmpIsTheComProjection) {
  auto robot = test::bundled("nao-v6");
  auto model = load_or_fail(robot);
  ASSERT_TRUE(model);
  FixedFeetDynamics dyn(model);
  body::BodyState state(model);
  state.set_pose(robot.rest_pose());
  ASSERT_TRUE(body::rest_on_ground(state));
  const auto bal = body::balance(state);
  std::vector<double> zero(robot.size(), 0.0);
  DynamicsResult r;
  dyn.compute(state, bal.support, zero, zero, r);
  EXPECT_NEAR(r.zmp.x, bal.com[0], 1e-9);
  EXPECT_NEAR(r.zmp.y, bal.com[1], 1e-9);
  EXPECT_NEAR(r.zmp_margin, bal.margin, 1e-9);
  EXPECT_NEAR(r.normal_force, model->total_mass() * g, 1e-6);
  // the legs carry the body: the knees and the hip pitches hold torque, the follower of the shared
  // hip motor none (nao-v6 has one LHipYawPitch; the model's RHipYawPitch follows it)
  EXPECT_GT(std::fabs(r.torque[static_cast<std::size_t>(robot.index_of("LKneePitch"))]), 0.1);
  EXPECT_GT(std::fabs(r.torque[static_cast<std::size_t>(robot.index_of("RKneePitch"))]), 0.1);
  // left and right carry alike in a symmetric pose
  EXPECT_NEAR(r.torque[static_cast<std::size_t>(robot.index_of("LKneePitch"))],
              r.torque[static_cast<std::size_t>(robot.index_of("RKneePitch"))], 0.05);
}

}  // namespace
}  // namespace kme::analysis
