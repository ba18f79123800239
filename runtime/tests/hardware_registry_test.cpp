// Backends are found by name: the registry refuses duplicates and names the known ones.
#include <gtest/gtest.h>

#include "test_support.hpp"

namespace kme::server::test {
namespace {

std::unique_ptr<RobotHardware> no_backend() { return nullptr; }

TEST(HardwareRegistry, RegistersByNameAndRefusesDuplicates) {
  HardwareRegistry r;
  std::string error;
  register_ideal_backend(r);
  EXPECT_FALSE(r.add({"ideal", "again", no_backend}, &error));
  EXPECT_NE(error.find("twice"), std::string::npos) << error;
  EXPECT_FALSE(r.add({"", "nameless", no_backend}, &error));
  EXPECT_FALSE(r.add({"nothing", "no factory", nullptr}, &error));
  EXPECT_TRUE(r.add({"other", "a second one", no_backend}, &error)) << error;
  EXPECT_EQ(r.names(), (std::vector<std::string>{"ideal", "other"}));
  auto hw = r.make("ideal", &error);
  ASSERT_TRUE(hw);
  EXPECT_EQ(hw->name(), "ideal");
  EXPECT_EQ(hw->simulator(), nullptr);  // no hand, no reset
  EXPECT_FALSE(hw->timing().real_time);
  EXPECT_EQ(r.make("aibo", &error), nullptr);
  EXPECT_EQ(error, "unknown hardware backend 'aibo' (known: ideal, other)");
}

TEST(HardwareRegistry, TheRuntimesOwnBackends) {
  const auto names = runtime_hardware().names();
  EXPECT_EQ(names.front(), "ideal");
  const bool has_sim = std::find(names.begin(), names.end(), "sim") != names.end();
  EXPECT_EQ(has_sim, KME_WITH_MUJOCO != 0);
  for (const auto& b : runtime_hardware().all()) {
    EXPECT_FALSE(b.summary.empty()) << b.name;
    auto hw = b.make();
    ASSERT_TRUE(hw) << b.name;
    EXPECT_EQ(hw->name(), b.name);
  }
#if KME_WITH_MUJOCO
  std::string error;
  auto sim = make_hardware("sim", &error);
  ASSERT_TRUE(sim) << error;
  EXPECT_NE(sim->simulator(), nullptr);
#endif
}

}  // namespace
}  // namespace kme::server::test
