// kme-server's registry holds every backend of this build: the runtime's (ideal, sim with
// MuJoCo) and the real hardware's, each made by name.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "kme/server/hardware_backends.hpp"

namespace kme::server {
namespace {

TEST(BuiltinBackends, EveryBackendOfThisBuildByName) {
  const auto names = builtin_hardware().names();
  ASSERT_FALSE(names.empty());
  EXPECT_EQ(names.front(), "ideal");
  const auto has = [&](const char* n) { return std::find(names.begin(), names.end(), n) != names.end(); };
  EXPECT_EQ(has("sim"), KME_WITH_MUJOCO != 0);
  EXPECT_TRUE(has("dynamixel"));
  EXPECT_TRUE(has("lola"));
  for (const auto& b : builtin_hardware().all()) {
    EXPECT_FALSE(b.summary.empty()) << b.name;
    auto hw = b.make();
    ASSERT_TRUE(hw) << b.name;
    EXPECT_EQ(hw->name(), b.name);
  }
  std::string error;
#if KME_WITH_MUJOCO
  auto sim = make_hardware("sim", &error);
  ASSERT_TRUE(sim) << error;
  EXPECT_NE(sim->simulator(), nullptr);
#endif
  EXPECT_EQ(make_hardware("aibo", &error), nullptr);
  EXPECT_NE(error.find("unknown hardware backend 'aibo'"), std::string::npos) << error;
}

}  // namespace
}  // namespace kme::server
