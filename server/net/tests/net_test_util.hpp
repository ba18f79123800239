// Shared by the server_net integration tests: the robot, poses, and polling helpers.
#pragma once

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "kme/numbers.hpp"
#include "kme/robot.hpp"
#include "test_client.hpp"

namespace kme::testing {

using kme::format_double;
using kme::format_fixed;

inline const RobotDescription& nao() {
  static RobotDescription robot = [] {
    auto r = find_robot("nao-rc");
    if (!r.robot) throw std::runtime_error("nao-rc not found: " + r.diagnostics.to_string());
    return *r.robot;
  }();
  return robot;
}

// a pose at fraction u of every joint's range, rounded to 3 decimals (what the original client sends)
inline std::vector<double> pose_at(double u) {
  std::vector<double> v;
  for (const auto& j : nao().joints) {
    double x = j.min + u * (j.max - j.min);
    v.push_back(std::round(x * 1000) / 1000);
  }
  return v;
}

// "word%v1%...%vN[%tail]"
inline std::string values_line(const std::string& word, const std::vector<double>& values,
                               const std::string& tail = "", int decimals = 3) {
  std::string s = word;
  for (double v : values) s += "%" + format_fixed(v, decimals);
  if (!tail.empty()) s += "%" + tail;
  return s;
}

inline double max_diff(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return 1e9;
  double m = 0;
  for (std::size_t i = 0; i < a.size(); ++i) m = std::max(m, std::abs(a[i] - b[i]));
  return m;
}

// polls until pred() or timeout; returns pred()'s last value
inline bool eventually(const std::function<bool()>& pred, int timeout_ms, int every_ms = 20) {
  auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  while (true) {
    if (pred()) return true;
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(every_ms));
  }
}

inline void sleep_ms(int ms) { std::this_thread::sleep_for(std::chrono::milliseconds(ms)); }

// an extended-dialect client on a running server
struct Ext : TestClient {
  explicit Ext(int port, const std::string& name = "test") : TestClient(port) {
    hello_reply = request("hello%1%" + name);
  }
  std::string hello_reply;
  std::vector<double> pose() { return values_of(request("get_pose")); }
  std::vector<double> target() { return values_of(request("get_target")); }
  double time() { return field_value(request("status"), "time"); }
  double sensor(const std::string& name) { return field_value(request("sensors"), name); }
  // waits for loop time to advance by dt seconds (polling status)
  bool wait_loop_time(double dt, int timeout_ms) {
    double t0 = time();
    return eventually([&] { return time() >= t0 + dt; }, timeout_ms, 10);
  }
};

inline std::string server_binary() { return KME_SERVER_BINARY; }

}  // namespace kme::testing
