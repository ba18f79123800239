// What the body layer's tests share: the bundled Nao and the test arm, loaded once.
#pragma once

#include <string>

#include <gtest/gtest.h>

#include "kme/body/model.hpp"
#include "kme/robot.hpp"

namespace kme::body::test {

inline const std::string kDataDir = KME_DATA_DIR;
inline const std::string kTestData = std::string(KME_BODY_TESTDATA);

inline RobotDescription robot_file(const std::string& path) {
  auto loaded = load_robot_file(path);
  EXPECT_TRUE(loaded.robot) << loaded.diagnostics.to_string();
  return loaded.robot ? *loaded.robot : RobotDescription{};
}

inline RobotDescription nao(const std::string& name = "nao-academics") {
  return robot_file(kDataDir + "/robots/" + name + ".robot.xml");
}

inline BodyModelPtr load_or_fail(const RobotDescription& robot) {
  std::string error;
  auto model = BodyModel::load(robot, &error);
  EXPECT_TRUE(model) << error;
  return model;
}

inline const BodyModelPtr& nao_model() {
  static const BodyModelPtr model = load_or_fail(nao());
  return model;
}

inline const BodyModelPtr& arm_model() {
  static const BodyModelPtr model = load_or_fail(robot_file(kTestData + "/arm.robot.xml"));
  return model;
}

}  // namespace kme::body::test
