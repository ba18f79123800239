// The fixture of every test that runs the built kme program: a fresh directory per test, kme run
// with its exit status, stdout and stderr captured, JSON answers parsed (or the test failed with the
// text), and .kmotion files for the bundled Nao (nao-rc) written from a few numbers.
//
// Needs GoogleTest and nlohmann-json (the test links both) and KME_EXE, the built kme program,
// defined by the test's target: target_compile_definitions(T PRIVATE KME_EXE="$<TARGET_FILE:kme>").
#pragma once

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "kme/testing/process.hpp"

#ifndef KME_EXE
#error "define KME_EXE to the built kme program: target_compile_definitions(T PRIVATE KME_EXE=\"$<TARGET_FILE:kme>\")"
#endif

namespace kme::testing {

class KmeCliTest : public ::testing::Test {
 protected:
  // dir_ is <temp>/kme_<suite>_<test>_<pid>, emptied first, removed after
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string("kme_") + info->test_suite_name() + "_" + info->name() + "_" + std::to_string(::getpid());
    std::replace(name.begin(), name.end(), '/', '_');  // a parameterized test's name has slashes
    dir_ = std::filesystem::temp_directory_path() / name;
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }

  // a file in the test's directory
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  // writes text to the file `name` in the test's directory; returns its path
  std::string write(const std::string& name, const std::string& text) const {
    spit(path(name), text);
    return path(name);
  }

  // starts kme with these arguments (stdin /dev/null, stdout and stderr into dir_/tag.out and
  // tag.err); returns its pid, or -1 and the test fails
  pid_t spawn(const std::vector<std::string>& args, const std::string& tag) const {
    std::string error;
    const pid_t pid = spawn_program(KME_EXE, args, dir_, tag, &error);
    if (pid < 0) ADD_FAILURE() << error;
    return pid;
  }
  // waits for a spawned kme, killed (and the test failed) after `limit`
  ProgramRun finish(pid_t pid, const std::string& tag, std::chrono::milliseconds limit) const {
    auto run = finish_program(pid, dir_, tag, limit);
    if (run.timed_out) ADD_FAILURE() << "kme did not end within " << limit.count() << " ms; killed";
    return run;
  }
  ProgramRun finish(pid_t pid, const std::string& tag) const { return finish(pid, tag, kme_limit_); }
  // runs kme with these arguments to its end
  ProgramRun kme(const std::vector<std::string>& args) const { return finish(spawn(args, "run"), "run"); }

  // text as JSON; the test fails (and null is returned) when it is not
  static nlohmann::json parse(const std::string& text) {
    try {
      return nlohmann::json::parse(text);
    } catch (const std::exception& e) {
      ADD_FAILURE() << "not JSON: " << e.what() << "\n" << text;
      return {};
    }
  }
  // runs kme, expects its exit status, and parses its stdout
  nlohmann::json kme_json(const std::vector<std::string>& args, int expected_code = 0) const {
    const auto r = kme(args);
    EXPECT_EQ(r.code, expected_code) << r.err;
    return parse(r.out);
  }

  // a .kmotion for the bundled Nao in the test's directory (nao_rc_kmotion below); returns its path
  std::string motion(const std::string& name, const std::vector<std::pair<double, std::vector<double>>>& poses,
                     const std::string& kind = "minimum-jerk") const;

  std::filesystem::path dir_;
  std::chrono::milliseconds kme_limit_ = std::chrono::seconds(60);  // the longest one kme may run
};

// text is one line, ended by its newline (a clear error is one line)
inline bool one_line(const std::string& text) {
  return !text.empty() && text.back() == '\n' && std::count(text.begin(), text.end(), '\n') == 1;
}

// ---- motions for the bundled Nao (nao-rc) ----------------------------------------------------

// nao-rc's joints in its order, and a standing rest pose in that order
inline const std::vector<std::string>& nao_rc_joints() {
  static const std::vector<std::string> joints = {
      "HeadYaw",      "HeadPitch",    "LShoulderPitch", "LShoulderRoll", "LElbowYaw",      "LElbowRoll",
      "LHipYawPitch", "LHipRoll",     "LHipPitch",      "LKneePitch",    "LAnklePitch",    "LAnkleRoll",
      "RHipYawPitch", "RHipRoll",     "RHipPitch",      "RKneePitch",    "RAnklePitch",    "RAnkleRoll",
      "RShoulderPitch", "RShoulderRoll", "RElbowYaw",   "RElbowRoll"};
  return joints;
}
inline const std::vector<double>& nao_rc_rest() {
  static const std::vector<double> rest = {0, 0, 1.4, 0.2, -1.2, -0.5, 0, 0, -0.45, 0.9, -0.45, 0,
                                           0, 0, -0.45, 0.9, -0.45, 0, 1.4, -0.2, 1.2, 0.5};
  return rest;
}

// the rest pose with these joints set (the test fails on a joint nao-rc does not have)
inline std::vector<double> nao_rc_rest_with(std::initializer_list<std::pair<const char*, double>> set) {
  auto values = nao_rc_rest();
  const auto& joints = nao_rc_joints();
  for (const auto& [name, value] : set) {
    const auto at = std::find(joints.begin(), joints.end(), name);
    if (at == joints.end()) {
      ADD_FAILURE() << name << " is not a joint of nao-rc";
      continue;
    }
    values[static_cast<std::size_t>(at - joints.begin())] = value;
  }
  return values;
}

// a .kmotion for nao-rc: {time, values} per pose, named p1, p2, ..., all of one interpolation kind
inline std::string nao_rc_kmotion(const std::vector<std::pair<double, std::vector<double>>>& poses,
                                  const std::string& kind = "minimum-jerk") {
  nlohmann::json doc = {{"format", "kme-motion"}, {"version", 2}, {"robot", "nao-rc"}, {"joints", nao_rc_joints()}};
  nlohmann::json list = nlohmann::json::array();
  int n = 0;
  for (const auto& [time, values] : poses)
    list.push_back({{"name", "p" + std::to_string(++n)}, {"time", time}, {"interpolation", kind}, {"values", values}});
  doc["poses"] = list;
  return doc.dump(1);
}

inline std::string KmeCliTest::motion(const std::string& name,
                                      const std::vector<std::pair<double, std::vector<double>>>& poses,
                                      const std::string& kind) const {
  return write(name, nao_rc_kmotion(poses, kind));
}

}  // namespace kme::testing
