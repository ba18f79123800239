// Shared by the fault tests: an observer on a kme-server (the client library), a long motion
// file, and a `kme play` process to hurt.
#pragma once

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <functional>
#include <string>
#include <thread>

#include "kme/client/client.hpp"
#include "kme/robot.hpp"
#include "kme/testing/process.hpp"
#include "kme/testing/server_process.hpp"

namespace kme::faults {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

// a fresh directory, removed at the end
struct Scratch {
  fs::path path;
  Scratch() {
    std::string tmpl = (fs::temp_directory_path() / "kme-fault-XXXXXX").string();
    path = mkdtemp(tmpl.data());
  }
  ~Scratch() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

inline bool eventually(const std::function<bool()>& pred, std::chrono::milliseconds limit, std::chrono::milliseconds every = 20ms) {
  const auto end = std::chrono::steady_clock::now() + limit;
  while (true) {
    if (pred()) return true;
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(every);
  }
}

// a client that only watches (never takes control): status, targets, events
struct Observer {
  client::Connection c;
  bool ok = false;
  explicit Observer(int port) {
    ok = c.connect("127.0.0.1", port, 5s) && c.hello("fault observer");
  }
  bool moving() {
    auto s = c.status();
    return s && s->moving;
  }
  std::vector<double> target() {
    auto t = c.get_target();
    return t ? *t : std::vector<double>{};
  }
  // waits for an event of this kind (and, when given, this first field)
  std::optional<protocol::Message> event(const std::string& kind, std::chrono::milliseconds limit,
                                         const std::string& field = "") {
    const auto end = std::chrono::steady_clock::now() + limit;
    while (std::chrono::steady_clock::now() < end) {
      auto events = c.poll_events(50ms);
      if (!events) return std::nullopt;
      for (auto& m : *events)
        if (client::event_kind(m) == kind && (field.empty() || (m.fields.size() > 1 && m.fields[1] == field))) return m;
    }
    return std::nullopt;
  }
};

// a .kmotion for `robot` that turns its first joint to `to` over `seconds`, and back
inline fs::path long_motion(const fs::path& dir, const RobotDescription& robot, double to, double seconds) {
  std::string joints, start, turned;
  for (std::size_t j = 0; j < robot.size(); ++j) {
    const auto& joint = robot.joints[j];
    const double rest = joint.clamp(joint.rest);
    joints += (j ? "," : "") + ("\"" + joint.name + "\"");
    start += (j ? "," : "") + std::to_string(rest);
    turned += (j ? "," : "") + std::to_string(j == 0 ? joint.clamp(to) : rest);
  }
  const auto path = dir / "long.kmotion";
  testing::spit(path, "{\"format\":\"kme-motion\",\"version\":1,\"robot\":\"" + robot.name + "\",\"joints\":[" + joints +
                          "],\"poses\":[\n{\"name\":\"a\",\"time\":" + std::to_string(seconds) + ",\"values\":[" + turned +
                          "]},\n{\"name\":\"b\",\"time\":" + std::to_string(seconds) + ",\"values\":[" + start + "]}\n]}\n");
  return path;
}

inline pid_t start_play(const fs::path& dir, const fs::path& motion, int port, std::vector<std::string> more = {}) {
  std::vector<std::string> args = {"play", motion.string(), "-q", "--server", "127.0.0.1:" + std::to_string(port)};
  args.insert(args.end(), more.begin(), more.end());
  std::string error;
  const pid_t pid = testing::spawn_program(KME_CLI_BINARY, args, dir, "play", &error);
  EXPECT_GT(pid, 0) << error;
  return pid;
}

}  // namespace kme::faults
