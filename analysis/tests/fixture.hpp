// What the analysis tests share: the bundled robots, the small test robots of testdata/, motions.
#pragma once

#include <cmath>
#include <initializer_list>
#include <string>

#include <gtest/gtest.h>

#include "kme/body/model.hpp"
#include "kme/motion.hpp"
#include "kme/robot.hpp"

namespace kme::analysis::test {

inline const std::string kDataDir = KME_DATA_DIR;
inline const std::string kTestData = KME_ANALYSIS_TESTDATA;

inline RobotDescription robot_file(const std::string& path) {
  auto loaded = load_robot_file(path);
  EXPECT_TRUE(loaded.robot) << loaded.diagnostics.to_string();
  return loaded.robot ? *loaded.robot : RobotDescription{};
}
inline RobotDescription bundled(const std::string& name) { return robot_file(kDataDir + "/robots/" + name + ".robot.xml"); }
inline RobotDescription testbot(const std::string& name) { return robot_file(kTestData + "/" + name + ".robot.xml"); }

inline body::BodyModelPtr load_or_fail(const RobotDescription& robot) {
  std::string error;
  auto model = body::BodyModel::load(robot, &error);
  EXPECT_TRUE(model) << error;
  return model;
}

// a motion on `robot` of whole poses: {time, values} each, all of one kind
struct PoseSpec {
  double time;
  std::vector<double> values;
};
inline Motion motion_of(const RobotDescription& robot, std::initializer_list<PoseSpec> poses,
                        Interpolation kind = Interpolation::linear) {
  Motion m;
  m.robot = robot.name;
  m.joints = robot.joint_names();
  int line = 1;
  for (const auto& p : poses) {
    Pose pose;
    pose.time = p.time;
    pose.interpolation = kind;
    pose.values = Pose::full(p.values);
    pose.source_line = line++;
    m.poses.push_back(std::move(pose));
  }
  return m;
}

// the robot's rest pose with some joints changed by name
inline std::vector<double> pose_with(const RobotDescription& robot, std::initializer_list<std::pair<const char*, double>> set) {
  auto v = robot.rest_pose();
  for (const auto& [name, value] : set) {
    const int j = robot.index_of(name);
    EXPECT_GE(j, 0) << name;
    if (j >= 0) v[static_cast<std::size_t>(j)] = value;
  }
  return v;
}

}  // namespace kme::analysis::test
