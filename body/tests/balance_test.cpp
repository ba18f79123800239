// Support polygon, stability margin, resting a pose on the ground; the 2-D geometry under them.
#include <cmath>

#include <gmock/gmock.h>

#include "fixture.hpp"
#include "kme/body/balance.hpp"

namespace kme::body {
namespace {

using test::nao_model;

TEST(Geometry, ConvexHullDropsInnerAndCollinearPoints) {
  const auto hull = convex_hull({{0, 0}, {1, 0}, {0.5, 0}, {1, 1}, {0, 1}, {0.5, 0.5}, {0, 0}});
  ASSERT_EQ(hull.size(), 4u);
  // counter-clockwise from the lowest-left point
  EXPECT_EQ(hull[0], (Point2{0, 0}));
  EXPECT_EQ(hull[1], (Point2{1, 0}));
  EXPECT_EQ(hull[2], (Point2{1, 1}));
  EXPECT_EQ(hull[3], (Point2{0, 1}));
}

TEST(Geometry, SignedDistanceIsPositiveInsideNegativeOutside) {
  const std::vector<Point2> square{{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  EXPECT_DOUBLE_EQ(signed_distance(square, {0.5, 0.5}), 0.5);
  EXPECT_DOUBLE_EQ(signed_distance(square, {0.9, 0.5}), 0.1 + 0 * 0.9);
  EXPECT_DOUBLE_EQ(signed_distance(square, {2, 0.5}), -1.0);
  EXPECT_DOUBLE_EQ(signed_distance(square, {2, 2}), -std::sqrt(2.0));
  // an edge of support has no inside; no support is infinitely far
  EXPECT_DOUBLE_EQ(signed_distance({{0, 0}, {1, 0}}, {0.5, 0.25}), -0.25);
  EXPECT_EQ(signed_distance({}, {0, 0}), -INFINITY);
  const Point2 c = centroid(square);
  EXPECT_DOUBLE_EQ(c.x, 0.5);
  EXPECT_DOUBLE_EQ(c.y, 0.5);
}

// area of a convex polygon
double area(const std::vector<Point2>& h) {
  double a = 0;
  for (std::size_t i = 0; i < h.size(); ++i) a += h[i].x * h[(i + 1) % h.size()].y - h[(i + 1) % h.size()].x * h[i].y;
  return a / 2;
}

TEST(Balance, RestPoseStandsOnBothSolesWithTheComInside) {
  BodyState s(nao_model());
  s.set_pose(s.body().robot().rest_pose());
  ASSERT_TRUE(rest_on_ground(s));
  const Balance b = balance(s);
  ASSERT_TRUE(b.supported());
  EXPECT_EQ(b.support.feet.size(), 2u);
  EXPECT_NEAR(b.support.ground_z, 0.0, 1e-9);
  // two 0.16 x 0.09 m soles, 0.11 m apart (centre to centre): 0.16 x 0.2 m
  EXPECT_NEAR(area(b.support.hull), 0.16 * 0.2, 1e-6);
  EXPECT_GT(b.margin, 0.03);
  EXPECT_LT(b.margin, 0.095);
}

TEST(Balance, OneLegLiftedLeavesOneSole) {
  BodyState s(nao_model());
  const RobotDescription& r = s.body().robot();
  auto v = r.rest_pose();
  // the right knee bent further lifts the right foot
  v[static_cast<std::size_t>(r.index_of("RHipPitch"))] = -0.9;
  v[static_cast<std::size_t>(r.index_of("RKneePitch"))] = 1.8;
  v[static_cast<std::size_t>(r.index_of("RAnklePitch"))] = -0.9;
  s.set_pose(v);
  rest_on_ground(s);
  const Balance b = balance(s);
  ASSERT_EQ(b.support.feet.size(), 1u);
  EXPECT_EQ(b.support.feet[0], 0);  // the left
  EXPECT_NEAR(area(b.support.hull), 0.16 * 0.09, 1e-6);
  // the CoM, between the feet, is outside the left sole
  EXPECT_LT(b.margin, 0.0);
}

TEST(Balance, AnklePitchTiltsTheRobotOntoAFlatFoot) {
  BodyState s(nao_model());
  const RobotDescription& r = s.body().robot();
  auto v = r.rest_pose();
  v[static_cast<std::size_t>(r.index_of("LAnklePitch"))] += 0.2;
  v[static_cast<std::size_t>(r.index_of("RAnklePitch"))] += 0.2;
  s.set_pose(v);
  rest_on_ground(s);
  // both soles flat on the ground again: the robot leans instead
  for (const FootGeoms& f : s.body().feet()) EXPECT_NEAR(s.body_rotation(f.body)[8], 1.0, 1e-9);
  const Balance b = balance(s);
  EXPECT_EQ(b.support.feet.size(), 2u);
  EXPECT_NEAR(area(b.support.hull), 0.16 * 0.2, 1e-6);
  // the torso leans backwards: its up axis has a -x component
  EXPECT_LT(s.body_rotation(s.body().root_body())[2], -0.15);
}

TEST(Balance, ArmsForwardMoveTheComForward) {
  BodyState s(nao_model());
  const RobotDescription& r = s.body().robot();
  auto v = r.rest_pose();
  s.set_pose(v);
  rest_on_ground(s);
  const Balance rest = balance(s);
  // the arms straight forward move the CoM forward
  v[static_cast<std::size_t>(r.index_of("LShoulderPitch"))] = 0;
  v[static_cast<std::size_t>(r.index_of("RShoulderPitch"))] = 0;
  s.set_pose(v);
  rest_on_ground(s);
  const Balance forward = balance(s);
  EXPECT_GT(forward.com[0], rest.com[0] + 0.005);
  EXPECT_NEAR(forward.com[1], rest.com[1], 1e-9);
  // the margin is the distance to the nearest edge of the soles' rectangle
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  for (const Point2& p : forward.support.hull) {
    x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
  }
  const double x = forward.com[0], y = forward.com[1];
  EXPECT_NEAR(forward.margin, std::min({x - x0, x1 - x, y - y0, y1 - y}), 1e-9);
}

// the rest pose with the right leg folded by `bend` (hip, knee, ankle: the sole stays parallel), so
// the right foot is lifted while the CoM stays between the feet
std::vector<double> right_leg_folded(const RobotDescription& r, double bend) {
  auto v = r.rest_pose();
  v[static_cast<std::size_t>(r.index_of("RHipPitch"))] -= bend;
  v[static_cast<std::size_t>(r.index_of("RKneePitch"))] += 2 * bend;
  v[static_cast<std::size_t>(r.index_of("RAnklePitch"))] -= bend;
  return v;
}

double lowest_sole_z(const BodyState& s, int foot) {
  std::vector<std::array<double, 3>> points;
  for (int g : s.body().feet()[static_cast<std::size_t>(foot)].geoms) geom_support_points(s.model(), s.data(), g, points);
  double z = INFINITY;
  for (const auto& p : points) z = std::min(z, p[2]);
  return z;
}

TEST(Stance, BothSolesFlatKeepThePreviousFoot) {
  BodyState s(nao_model());
  s.set_pose(s.body().robot().rest_pose());
  for (int previous : {0, 1}) {
    const Stance st = stand(s, previous);
    EXPECT_EQ(st.foot, previous);
    EXPECT_EQ(st.balance.support.feet.size(), 2u);
    EXPECT_GT(st.balance.margin, 0.03);
  }
  EXPECT_GE(stand(s, -1).foot, 0);
}

// a foot lifted a little: the robot, flat on the other foot with the CoM beside it, rocks over that
// sole's edge onto the lifted foot's edge and stands on both
TEST(Stance, TheComBesideTheStanceFootRocksOntoTheOtherFootsEdge) {
  BodyState s(nao_model());
  s.set_pose(right_leg_folded(s.body().robot(), 0.12));
  rest_on_foot(s, 0);
  const double lift = lowest_sole_z(s, 1);
  ASSERT_GT(lift, 0.005);  // off the ground standing flat on the left
  ASSERT_LT(balance(s).margin, 0.0);
  const Stance st = stand(s, 0);
  EXPECT_EQ(st.foot, 0);
  EXPECT_EQ(st.balance.support.feet.size(), 2u);
  EXPECT_GT(st.balance.margin, 0.0);
  EXPECT_NEAR(lowest_sole_z(s, 0), 0.0, 1e-6);
  EXPECT_NEAR(lowest_sole_z(s, 1), 0.0, 1e-6);
  // tipped to the right by about lift / feet apart
  const double tilt = std::acos(s.body_rotation(s.body().feet()[0].body)[8]);
  EXPECT_NEAR(tilt, std::atan(lift / 0.1), 0.05);
}

// lifted far (more than max_tilt away): it falls; the stance stays flat on the left sole
TEST(Stance, AFootLiftedHighIsNotRockedOnto) {
  BodyState s(nao_model());
  s.set_pose(right_leg_folded(s.body().robot(), 0.6));
  const Stance st = stand(s, -1);
  EXPECT_EQ(st.foot, 0);
  EXPECT_EQ(st.balance.support.feet, std::vector<int>{0});
  EXPECT_LT(st.balance.margin, 0.0);
  EXPECT_NEAR(s.body_rotation(s.body().feet()[0].body)[8], 1.0, 1e-9);
  EXPECT_GT(lowest_sole_z(s, 1), 0.03);
}

TEST(Balance, GivenGroundHeight) {
  BodyState s(nao_model());
  s.set_pose(s.body().robot().rest_pose());
  rest_on_ground(s);
  SupportOptions o;
  o.ground_z = -0.1;  // far below the feet: nothing touches
  EXPECT_TRUE(support_polygon(s, o).hull.empty());
  EXPECT_FALSE(balance(s, o).supported());
}

TEST(Balance, FixedBaseIsNotMoved) {
  BodyState arm(test::arm_model());
  EXPECT_FALSE(rest_on_ground(arm));
  EXPECT_FALSE(balance(arm).supported());  // no feet
}

}  // namespace
}  // namespace kme::body
