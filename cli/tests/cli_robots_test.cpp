// kme robots and kme robot: the built kme program lists the bundled robots and describes one, by
// name or from a description file (the original format's too), and says what is wrong with a bad one.
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "kme/testing/fixtures.hpp"
#include "kme/testing/kme_cli_test.hpp"

namespace {

using kme::testing::one_line;
using kme::testing::spit;

std::string legacy(const std::string& name) { return kme::testing::legacy_fixture(name); }

class CliRobots : public kme::testing::KmeCliTest {};

TEST_F(CliRobots, RobotsListsTheBundledRobots) {
  auto r = kme({"robots"});
  EXPECT_EQ(r.code, 0) << r.err;
  for (const char* name : {"nao-rc", "nao-academics", "nao-v6"}) EXPECT_NE(r.out.find(name), std::string::npos);
  auto doc = kme_json({"robots", "--json"});
  ASSERT_TRUE(doc.is_array());
  bool found = false;
  for (const auto& robot : doc)
    if (robot["name"] == "nao-rc") {
      found = true;
      EXPECT_EQ(robot["joints"], 22);
      EXPECT_FALSE(robot["description"].get<std::string>().empty());
    }
  EXPECT_TRUE(found) << doc;
}

TEST_F(CliRobots, RobotLegacyNaoRC) {
  auto r = kme({"robot", legacy("naoRC.xml")});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("joints:       22\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("RHipYawPitch"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("warning: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("naoRC.xml:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("RHipYawPitch"), std::string::npos) << r.err;

  auto doc = kme_json({"robot", "--json", legacy("naoRC.xml")});
  ASSERT_EQ(doc["joints"].size(), 22u);
  EXPECT_EQ(doc["joints"][0]["name"], "HeadYaw");
  EXPECT_EQ(doc["joints"][0]["index"], 0);
  bool warned = false;
  for (const auto& w : doc["warnings"])
    warned = warned || w["message"].get<std::string>().find("RHipYawPitch") != std::string::npos;
  EXPECT_TRUE(warned) << doc["warnings"];
}

TEST_F(CliRobots, RobotBundledByName) {
  auto doc = kme_json({"robot", "nao-rc", "--json"});
  EXPECT_EQ(doc["name"], "nao-rc");
  ASSERT_EQ(doc["joints"].size(), 22u);
  for (const auto& j : doc["joints"]) {
    EXPECT_LE(j["min"].get<double>(), j["max"].get<double>()) << j;
    EXPECT_FALSE(j["mirror_partner"].get<std::string>().empty()) << j;
    EXPECT_TRUE(j["mirror_sign"] == 1 || j["mirror_sign"] == -1) << j;
  }
}

TEST_F(CliRobots, BadRobotDescription) {
  spit(path("bad.xml"),
       "<?xml version=\"1.0\"?>\n"
       "<Robot>\n"
       "  <JointNumber>1</JointNumber>\n"
       "  <Joint>\n"
       "    <name>HeadYaw</name>\n"
       "    <minBound>1.0</minBound>\n"
       "    <maxBound>-1.0</maxBound>\n"
       "    <coupledWith>None</coupledWith>\n"
       "    <couplingType>None</couplingType>\n"
       "    <indexOrder>0</indexOrder>\n"
       "  </Joint>\n"
       "</Robot>\n");
  auto r = kme({"robot", path("bad.xml")});
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(one_line(r.err)) << r.err;
  EXPECT_NE(r.err.find("bad.xml:4:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("minBound"), std::string::npos) << r.err;
  // the same description given to another command
  r = kme({"info", path("whatever.kme"), "--robot", path("bad.xml")});
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(one_line(r.err)) << r.err;
  EXPECT_NE(r.err.find("bad.xml:4:"), std::string::npos) << r.err;
}

TEST_F(CliRobots, UnknownRobotName) {
  auto r = kme({"robot", "nosuchbot"});
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(one_line(r.err)) << r.err;
  EXPECT_NE(r.err.find("nao-rc"), std::string::npos) << r.err;
}

}  // namespace
