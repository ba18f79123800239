// kme refine: the built kme program refines motions written here on the simulated Nao (nao-rc) with
// small budgets: OUT is written and reads back, the same seed gives the same OUT with --jobs 1 and
// 2, the report says before and after; wrong options are usage errors.
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "kme/testing/kme_cli_test.hpp"

namespace {

using json = nlohmann::json;
using ::testing::HasSubstr;

const auto& kRest = kme::testing::nao_rc_rest();
const auto rest_with = kme::testing::nao_rc_rest_with;

class CliRefine : public kme::testing::KmeCliTest {
 protected:
  std::string seed() const {
    const auto out = rest_with({{"LShoulderRoll", 0.5}, {"RShoulderRoll", -0.5}});
    return motion("arms.kmotion", {{0.3, kRest}, {0.5, out}, {0.5, kRest}});
  }
  // a small search: 3 joint offsets (one mirrored pair per pose), 2 trials, one generation
  std::vector<std::string> args(const std::string& out, const std::string& budget = "16") const {
    return {"refine", seed(), out, "--goal", "end-pose", "--budget", budget, "--trials-per-candidate", "2",
            "--settle", "0.2", "--vary", "joints", "--joints", "LShoulderRoll,RShoulderRoll", "--seed", "3"};
  }
  static std::string read(const std::string& file) {
    std::ifstream in(file);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
};

TEST_F(CliRefine, WritesOutTheSameForOneOrTwoJobs) {
  auto one_args = args(path("one.kmotion")), two_args = args(path("two.kmotion"));
  one_args.insert(one_args.end(), {"--jobs", "1", "--json"});
  two_args.insert(two_args.end(), {"--jobs", "2", "--json"});
  const auto one = kme(one_args), two = kme(two_args);
  ASSERT_EQ(one.code, 0) << one.err << one.out;
  ASSERT_EQ(two.code, 0) << two.err;
  EXPECT_EQ(read(path("one.kmotion")), read(path("two.kmotion")));  // byte for byte
  EXPECT_THAT(one.err, HasSubstr("kme refine: generation 1:"));
  json a = parse(one.out), b = parse(two.out);
  EXPECT_EQ(a["goal"], "end-pose");
  EXPECT_EQ(a["variables"]["total"], 3);
  EXPECT_EQ(a["variables"]["times"], 0);
  EXPECT_EQ(a["trials_per_candidate"], 2);
  EXPECT_LE(a["rollouts"].get<int>(), 16);
  EXPECT_GE(a["after"]["success_rate"].get<double>(), a["before"]["success_rate"].get<double>());
  EXPECT_LE(a["after"]["score"].get<double>(), a["before"]["score"].get<double>());
  ASSERT_EQ(a["pose_changes"].size(), 3u);
  for (auto* doc : {&a, &b}) (*doc).erase("wall"), (*doc).erase("jobs"), (*doc).erase("out");
  EXPECT_EQ(a, b);
  // OUT reads back: 3 poses, and says what it was refined for
  const json info = kme_json({"info", "--json", path("one.kmotion")});
  EXPECT_EQ(info["poses"], 3);
  const json written = parse(read(path("one.kmotion")));
  EXPECT_EQ(written["goal"], "end-pose");
}

TEST_F(CliRefine, ReportsBeforeAndAfter) {
  auto a = args(path("out.kmotion"));
  a.push_back("--quiet");
  const auto r = kme(a);
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  EXPECT_EQ(r.err, "");
  EXPECT_THAT(r.out, HasSubstr("refined for end-pose starting standing"));
  EXPECT_THAT(r.out, HasSubstr("before      after"));
  EXPECT_THAT(r.out, HasSubstr("success"));
  EXPECT_THAT(r.out, HasSubstr("wrote " + path("out.kmotion")));
}

TEST_F(CliRefine, WrongOptionsAreUsageErrors) {
  auto a = args(path("out.kmotion"));
  a.insert(a.end(), {"--vary", "handles"});
  EXPECT_EQ(kme(a).code, 2);
  a = args(path("out.kmotion"));
  a.insert(a.end(), {"--joints", "Tail"});
  auto r = kme(a);
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("'Tail' is not a joint"));
  // a budget below two candidates: nothing written
  a = args(path("none.kmotion"), "3");
  r = kme(a);
  EXPECT_EQ(r.code, 1);
  EXPECT_THAT(r.err, HasSubstr("less than two candidates"));
  EXPECT_EQ(read(path("none.kmotion")), "");
}

}  // namespace
