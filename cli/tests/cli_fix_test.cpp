// kme fix: the built kme program on the fixture motions in testdata/ (for the bundled Nao), each
// result checked again by kme check.
#include <filesystem>
#include <set>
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
using ::testing::Not;

std::string fixture(const std::string& name) { return std::string(KME_CLI_TESTDATA) + "/" + name; }

class CliFix : public kme::testing::KmeCliTest {
 protected:
  // kme check --json with these arguments: exit 0 or 3 and its JSON
  json check(const std::vector<std::string>& args) const {
    std::vector<std::string> all = {"check", "--json"};
    all.insert(all.end(), args.begin(), args.end());
    const auto r = kme(all);
    EXPECT_TRUE(r.code == 0 || r.code == 3) << r.err;
    return parse(r.out);
  }
  static std::vector<double> times(const std::string& kmotion_path) {
    const json doc = json::parse(kme::testing::slurp(kmotion_path));
    std::vector<double> out;
    for (const auto& p : doc["poses"]) out.push_back(p["time"].get<double>());
    return out;
  }
};

const std::vector<std::string> kStretched = {"--checks", "velocity,acceleration,torque", "--torque", "stall"};

TEST_F(CliFix, StretchLengthensOnlyTheTransitionsThatBreakLimitsAndTheCheckIsThenClean) {
  const std::string in = fixture("fix-too-fast.kmotion");
  // what there is to fix: the arms thrown up (pose 2, and its stop at the start of pose 3), the squat
  // dropped (pose 4)
  auto before = check({in, "--checks", "velocity,acceleration,torque", "--torque", "stall"});
  std::set<std::pair<int, std::string>> bad;
  for (const auto& f : before["findings"]) bad.insert({f["pose"].get<int>(), f["kind"].get<std::string>()});
  ASSERT_EQ(bad, (std::set<std::pair<int, std::string>>{{2, "acceleration"}, {3, "acceleration"}, {4, "velocity"}}))
      << before.dump(1);

  const std::string out = path("fixed.kmotion");
  auto r = kme({"fix", in, out, "--stretch"});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  // each fix printed: pose, old -> new time, and what it fixes
  EXPECT_THAT(r.out, HasSubstr("pose 2 'arms up fast': time 0.300 s -> "));
  EXPECT_THAT(r.out, HasSubstr("(acceleration: LShoulderPitch 633 rad/s^2, max "));
  EXPECT_THAT(r.out, HasSubstr("pose 4 'squat fast': time 0.150 s -> "));
  EXPECT_THAT(r.out, HasSubstr("(velocity: LKneePitch "));
  EXPECT_THAT(r.out, HasSubstr(out + ": written, 2 fixes"));

  const auto t0 = times(in), t1 = times(out);
  ASSERT_EQ(t0.size(), t1.size());
  for (std::size_t p = 0; p < t0.size(); ++p)
    if (p == 1 || p == 3)
      EXPECT_GT(t1[p], t0[p]) << "pose " << p + 1;
    else  // pose 3 too: its finding went with pose 2's
      EXPECT_EQ(t1[p], t0[p]) << "pose " << p + 1 << " must stay as it was";

  // re-checked: nothing of the fixed kinds is left
  auto after = check({out, "--checks", "velocity,acceleration,torque", "--torque", "stall"});
  EXPECT_TRUE(after["findings"].empty()) << after.dump(1);

  // as little as needed: a millisecond shorter than each stretched time (and 1 % of it) breaks again
  for (int p : {1, 3}) {
    json doc = json::parse(kme::testing::slurp(out));
    doc["poses"][p]["time"] = t1[static_cast<std::size_t>(p)] * 0.99 - 0.001;
    kme::testing::spit(path("shorter.kmotion"), doc.dump(1));
    auto shorter = check({path("shorter.kmotion"), "--checks", "velocity,acceleration,torque", "--torque", "stall"});
    bool on_pose = false;
    for (const auto& f : shorter["findings"]) on_pose = on_pose || f["pose"] == p + 1;
    EXPECT_TRUE(on_pose) << "pose " << p + 1 << " at " << doc["poses"][p]["time"] << " s: " << shorter.dump(1);
  }
}

TEST_F(CliFix, JsonListsEachFix) {
  const std::string out = path("fixed.kme");
  auto r = kme({"fix", fixture("fix-too-fast.kmotion"), out, "--stretch", "--kinds", "velocity", "--json"});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const json doc = json::parse(r.out);
  EXPECT_EQ(doc["written"], out);
  ASSERT_FALSE(doc["fixes"].empty());
  for (const auto& f : doc["fixes"]) {
    EXPECT_EQ(f["what"], "time");
    EXPECT_EQ(f["kind"], "velocity");
    EXPECT_GT(f["after"].get<double>(), f["before"].get<double>());
  }
  EXPECT_TRUE(doc["unfixed"].empty());
  // written as .kme (resampled: the fixture is minimum-jerk), and without velocity findings
  auto after = check({out, "--checks", "velocity"});
  EXPECT_TRUE(after["findings"].empty()) << after.dump(1);
}

TEST_F(CliFix, ClampWithAMarginMovesValuesInsideTheLimits) {
  const std::string in = fixture("fix-limits.kmotion"), out = path("clamped.kmotion");
  auto r = kme({"fix", in, out, "--clamp", "--margin", "0.05"});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_THAT(r.out, HasSubstr("pose 2 'head too far': HeadYaw 2.5000 -> "));
  EXPECT_THAT(r.out, HasSubstr("pose 3 'shoulder near the limit': LShoulderRoll 1.3000 -> 1.2764 rad"));
  const json doc = json::parse(kme::testing::slurp(out));
  // HeadYaw's limit is 2.0857: 0.05 inside it
  EXPECT_NEAR(doc["poses"][1]["values"][0].get<double>(), 2.0857 - 0.05, 1e-3);
  // the other values untouched
  const json original = json::parse(kme::testing::slurp(in));
  EXPECT_EQ(doc["poses"][0]["values"], original["poses"][0]["values"]);
  EXPECT_EQ(doc["poses"][1]["values"][1], original["poses"][1]["values"][1]);
  EXPECT_TRUE(check({out, "--checks", "limit"})["findings"].empty());
  EXPECT_FALSE(check({in, "--checks", "limit"})["findings"].empty());
}

TEST_F(CliFix, WritesNothingOnAnError) {
  const std::string out = path("out.kmotion");
  // no fix asked for
  auto r = kme({"fix", fixture("fix-limits.kmotion"), out});
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("--stretch, --clamp"));
  // a file that cannot be read
  kme::testing::spit(path("broken.kmotion"), "{\"format\": \"kme-motion\", \"poses\": [");
  r = kme({"fix", path("broken.kmotion"), out, "--clamp"});
  EXPECT_EQ(r.code, 1);
  EXPECT_THAT(r.err, HasSubstr("nothing written"));
  // a stretch kind that stretching does not fix
  r = kme({"fix", fixture("fix-too-fast.kmotion"), out, "--stretch", "--kinds", "collision"});
  EXPECT_EQ(r.code, 2);
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
