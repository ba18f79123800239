// FindingList and group_findings: a motion with many thousands of findings of one kind keeps the
// first of them whole and counts the rest exactly (their places, the first and the worst); groups
// are found in one pass and told once at their first place, folded findings counted in them.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "kme/check.hpp"
#include "test_util.hpp"

namespace kme {
namespace {

using ::testing::HasSubstr;

// nao-rc's rest pose in every pose but LElbowRoll beyond its limit [-1.5446, -0.0349] in each,
// by more at pose `worst_at`: one `limits LElbowRoll` finding per pose
Motion elbow_off_its_limit(const RobotDescription& rc, int poses, int worst_at) {
  Motion m = test::empty_motion(rc);
  const auto elbow = static_cast<std::size_t>(rc.index_of("LElbowRoll"));
  for (int p = 0; p < poses; ++p) {
    auto values = rc.rest_pose();
    values[elbow] = p == worst_at ? 0.5 : 0.1;
    Pose pose;
    pose.values = Pose::full(values);
    pose.time = 1;
    pose.source_line = p + 2;  // after a header line
    m.poses.push_back(pose);
  }
  return m;
}

CheckOptions limits_only() {
  CheckOptions o;
  o.check_speed = false;
  o.check_times = false;
  return o;
}

TEST(FindingList, ManyThousandsOfOneKindKeepTheFirstWholeAndCountTheRestExactly) {
  auto rc = test::bundled("nao-rc");
  const int n = 20000, worst_at = 12345;
  const Motion m = elbow_off_its_limit(rc, n, worst_at);
  FindingList list(100);
  check_findings(m, rc, limits_only(), list);

  ASSERT_EQ(list.kept().size(), 100u);
  for (int p = 0; p < 100; ++p) {  // the first 100, whole, in order
    EXPECT_EQ(list.kept()[static_cast<std::size_t>(p)].pose, p);
    EXPECT_THAT(list.kept()[static_cast<std::size_t>(p)].message, HasSubstr("LElbowRoll"));
  }
  ASSERT_EQ(list.folded().size(), 1u);
  const FoldedFindings& fold = list.folded()[0];
  EXPECT_EQ(fold.group, "limits LElbowRoll");
  EXPECT_EQ(fold.kind, FindingKind::limit);
  EXPECT_EQ(fold.subject, "LElbowRoll");
  EXPECT_EQ(fold.count, static_cast<std::size_t>(n - 100));
  EXPECT_EQ(list.folded_count(), static_cast<std::size_t>(n - 100));
  EXPECT_EQ(list.count(), static_cast<std::size_t>(n));
  ASSERT_EQ(fold.poses.size(), static_cast<std::size_t>(n - 100));
  ASSERT_EQ(fold.lines.size(), static_cast<std::size_t>(n - 100));
  EXPECT_EQ(fold.poses.front(), 100);
  EXPECT_EQ(fold.poses.back(), n - 1);
  EXPECT_EQ(fold.lines.back(), n + 1);
  EXPECT_EQ(fold.first.pose, 100);
  EXPECT_EQ(fold.worst.pose, worst_at);
  EXPECT_NEAR(fold.worst.excess, 0.5 + 0.0349, 1e-4);
  EXPECT_NEAR(fold.worst.value, 0.5, 1e-12);

  // kept_per_group 0 (check_findings' vector form): every one whole
  EXPECT_EQ(check_findings(m, rc, limits_only()).size(), static_cast<std::size_t>(n));

  // told once: every pose and line, the worst of all (a folded one here), the exact counts
  const auto shown = group_findings(list.kept(), list.folded());
  ASSERT_EQ(shown.size(), 1u);
  const Finding& g = shown[0];
  EXPECT_EQ(g.pose, 0);
  EXPECT_EQ(g.count, static_cast<std::size_t>(n));
  EXPECT_EQ(g.folded, static_cast<std::size_t>(n - 100));
  EXPECT_EQ(g.poses.size(), static_cast<std::size_t>(n));
  EXPECT_EQ(g.lines.size(), static_cast<std::size_t>(n));
  EXPECT_NEAR(g.value, 0.5, 1e-12);
  EXPECT_EQ(g.message, "20000 poses (lines 2-20001): LElbowRoll is outside its limits [-1.5446, -0.0349]; it will "
                       "be clamped on the robot");
  // the same words as when every finding is kept whole
  const auto whole = group_findings(check_findings(m, rc, limits_only()));
  ASSERT_EQ(whole.size(), 1u);
  EXPECT_EQ(whole[0].message, g.message);
  EXPECT_EQ(whole[0].count, g.count);
  EXPECT_EQ(whole[0].folded, 0u);
  EXPECT_NEAR(whole[0].value, g.value, 1e-12);
}

TEST(FindingList, FindingsWithoutAGroupAreAlwaysKeptWhole) {
  FindingList list(2);
  for (int i = 0; i < 5; ++i) {
    Finding f;
    f.pose = i;
    f.message = "own " + std::to_string(i);
    list.add(f);
  }
  EXPECT_EQ(list.kept().size(), 5u);
  EXPECT_TRUE(list.folded().empty());
}

// 200,000 findings in 20,000 groups, interleaved (each group's members spread over the whole list),
// and 1,000 findings of their own between them: each group told once at its first place, in order,
// with its members' poses and count; the others as they are
TEST(GroupFindings, FindsEveryGroupInOnePassInOrderOfFirstPlace) {
  const int groups = 20000, per_group = 10, own = 1000;
  std::vector<Finding> findings;
  int pose = 0;
  for (int round = 0; round < per_group; ++round) {
    for (int g = 0; g < groups; ++g) {
      Finding f;
      f.kind = FindingKind::limit;
      f.pose = pose++;
      f.line = f.pose + 1;
      f.group = "g" + std::to_string(g);
      f.summary = "summary " + std::to_string(g);
      f.message = "m";
      f.value = g == 7 && round == 5 ? 9.0 : 1.0;  // group 7's worst is its sixth
      findings.push_back(f);
    }
    if (round < 1)
      for (int k = 0; k < own; ++k) {
        Finding f;
        f.pose = pose++;
        f.message = "own " + std::to_string(k);
        findings.push_back(f);
      }
  }
  const auto shown = group_findings(findings);
  ASSERT_EQ(shown.size(), static_cast<std::size_t>(groups + own));
  for (int g = 0; g < groups; ++g) {
    const Finding& s = shown[static_cast<std::size_t>(g)];
    ASSERT_EQ(s.group, "g" + std::to_string(g));
    EXPECT_EQ(s.pose, g);  // its first place
    ASSERT_EQ(s.count, static_cast<std::size_t>(per_group));
    ASSERT_EQ(s.poses.size(), static_cast<std::size_t>(per_group));
    EXPECT_EQ(s.poses.back(), g + (per_group - 1) * groups + own);
    EXPECT_THAT(s.message, HasSubstr("10 poses (lines "));
  }
  EXPECT_EQ(shown[7].value, 9.0);
  EXPECT_EQ(shown[static_cast<std::size_t>(groups)].message, "own 0");
  EXPECT_EQ(shown.back().message, "own 999");
}

// interval findings (events along the trajectory) are told by the first in full and a fold
TEST(GroupFindings, IntervalFindingsAreToldByTheFirstAndHowManyMore) {
  FindingList list(3);
  for (int i = 0; i < 50; ++i) {
    Finding f;
    f.kind = FindingKind::collision;
    f.pose = 10 * i;
    f.time = f.start = f.end = i;
    f.subject = "LFoot / RFoot";
    f.unit = "m";
    f.value = i == 40 ? -0.004 : -0.001;
    f.limit = 0;
    f.message = "LFoot and RFoot collide at " + std::to_string(i) + " s";
    f.group = "collision LFoot / RFoot";
    f.summary = "LFoot and RFoot collide";
    list.add(f);
  }
  const auto shown = group_findings(list.kept(), list.folded());
  ASSERT_EQ(shown.size(), 1u);
  EXPECT_EQ(shown[0].count, 50u);
  EXPECT_EQ(shown[0].folded, 47u);
  EXPECT_EQ(shown[0].end, 49);
  EXPECT_EQ(shown[0].message,
            "LFoot and RFoot collide at 0 s; and 49 more collision findings of LFoot / RFoot (the first at pose 11, "
            "t=1.00 s; the worst 4.0 mm at pose 401, t=40.00 s)");
}

TEST(Diagnostics, ManyRangesOfLinesAreCutToAReadableLine) {
  Diagnostics d;
  for (int k = 0; k < 30; ++k) d.warn("f", 1 + 10 * k, "A", "a", "A is off");
  const auto g = d.grouped();
  ASSERT_EQ(g.all().size(), 1u);
  EXPECT_EQ(g.all()[0].message, "30 poses (lines 1, 11, 21, 31, 41, 51, 61, 71, ... 21 more, 291): A is off");
  EXPECT_EQ(g.all()[0].lines.size(), 30u);
}

}  // namespace
}  // namespace kme
