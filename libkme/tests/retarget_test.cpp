// Retargeting: by name between the Naos, by a map with signs and offsets, and the report.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "kme/retarget.hpp"
#include "test_util.hpp"

namespace kme {
namespace {

using ::testing::Contains;
using ::testing::HasSubstr;
using test::bundled;

Motion nao_motion(const RobotDescription& rc) {
  Motion m = test::empty_motion(rc);
  for (int p = 0; p < 3; ++p) {
    Pose pose;
    pose.time = 0.5 + p;
    for (std::size_t j = 0; j < rc.size(); ++j) pose.values.push_back(rc.joints[j].clamp(0.05 * static_cast<double>(j) - 0.4 + 0.1 * p));
    m.poses.push_back(pose);
  }
  m.poses[1].interpolation = Interpolation::bezier;
  m.poses[1].handles.assign(rc.size(), std::nullopt);
  m.poses[1].handles[2] = JointHandles{{-0.2, 0.1}, {0.3, -0.1}};
  return m;
}

TEST(Retarget, ByNameBetweenTheNaosIsTheIdentityOnTheJointsBothHave) {
  const auto rc = bundled("nao-rc"), v6 = bundled("nao-v6");
  const Motion m = nao_motion(rc);
  auto there = retarget(m, v6, map_by_name(m.joints, v6));
  ASSERT_TRUE(there.motion);
  EXPECT_EQ(there.motion->joints, v6.joint_names());
  EXPECT_THAT(there.report, Contains(HasSubstr("dropped (robot nao-v6 has no such joint): RHipYawPitch")));
  EXPECT_THAT(there.report, Contains(HasSubstr("unset (nothing maps onto them; they hold where they are): LWristYaw")));
  auto back = retarget(*there.motion, rc, map_by_name(there.motion->joints, rc));
  ASSERT_TRUE(back.motion);
  ASSERT_EQ(back.motion->poses.size(), m.poses.size());
  for (std::size_t p = 0; p < m.poses.size(); ++p) {
    EXPECT_EQ(back.motion->poses[p].time, m.poses[p].time);
    EXPECT_EQ(back.motion->poses[p].interpolation, m.poses[p].interpolation);
    for (std::size_t j = 0; j < rc.size(); ++j) {
      if (rc.joints[j].name == "RHipYawPitch") continue;  // nao-v6 has no such joint
      EXPECT_EQ(back.motion->poses[p].values[j], m.poses[p].values[j]) << rc.joints[j].name;
    }
  }
  EXPECT_EQ(back.motion->poses[1].handles[2], m.poses[1].handles[2]);
  // nao-rc's RHipYawPitch follows LHipYawPitch (one motor)
  const auto lhyp = static_cast<std::size_t>(rc.index_of("LHipYawPitch")), rhyp = static_cast<std::size_t>(rc.index_of("RHipYawPitch"));
  EXPECT_EQ(back.motion->poses[0].values[rhyp], back.motion->poses[0].values[lhyp]);
}

TEST(Retarget, AMapGivesSignsOffsetsAndScalesAndValuesAreClampedAndSaid) {
  const auto rc = bundled("nao-rc");
  Diagnostics d;
  auto map = parse_joint_map("# target source sign offset scale\n"
                             "LShoulderPitch RShoulderPitch - 0.1\n"
                             "HeadYaw HeadYaw + 0 10   # far beyond its limits\n",
                             "arms.map", d);
  ASSERT_TRUE(map) << d.to_string();
  const Motion m = nao_motion(rc);
  auto r = retarget(m, rc, *map);
  ASSERT_TRUE(r.motion) << r.diagnostics.to_string();
  const auto lsp = static_cast<std::size_t>(rc.index_of("LShoulderPitch")), rsp = static_cast<std::size_t>(rc.index_of("RShoulderPitch"));
  EXPECT_NEAR(*r.motion->poses[0].values[lsp], 0.1 - *m.poses[0].values[rsp], 1e-12);
  EXPECT_FALSE(r.motion->poses[0].values[rsp]);  // nothing maps onto it
  EXPECT_THAT(r.report, Contains(HasSubstr("mapped: HeadYaw = 10 * HeadYaw, LShoulderPitch = 0.1 - RShoulderPitch")));
  EXPECT_THAT(r.report, Contains(HasSubstr("clamped to robot nao-rc's limits: HeadYaw in")));
  EXPECT_THAT(r.report, Contains(HasSubstr("dropped (not in the map): HeadPitch, LShoulderPitch")));
}

TEST(Retarget, ABadMapIsSaidWithItsLine) {
  const auto rc = bundled("nao-rc");
  Diagnostics d;
  EXPECT_FALSE(parse_joint_map("HeadYaw\n", "m.map", d));
  EXPECT_THAT(d.first_error(), HasSubstr("m.map:1: error: expected TO FROM [SIGN [OFFSET [SCALE]]], got 1 words"));
  Diagnostics d2;
  EXPECT_FALSE(parse_joint_map("HeadYaw HeadYaw x\nHeadYaw HeadYaw\nHeadYaw HeadYaw + 0\nHeadYaw HeadPitch\n", "m.map", d2));
  EXPECT_THAT(d2.to_string(), HasSubstr("m.map:1: error: sign 'x' is not + or -"));
  EXPECT_THAT(d2.to_string(), HasSubstr("m.map:3: error: HeadYaw is mapped twice"));
  Diagnostics d3;
  auto map = parse_joint_map("Nope HeadYaw\nHeadYaw Gone\n", "m.map", d3);
  ASSERT_TRUE(map);
  auto r = retarget(nao_motion(rc), rc, *map);
  EXPECT_FALSE(r.motion);
  EXPECT_THAT(r.diagnostics.to_string(), HasSubstr("robot nao-rc has no joint Nope"));
  EXPECT_THAT(r.diagnostics.to_string(), HasSubstr("the motion has no joint Gone"));
}

}  // namespace
}  // namespace kme
