// Test helper: a running kme-emu (its first stdout line is the device or socket it serves), a
// scratch directory, and the emulator's packet log read back as hex lines.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include "kme/runtime/control_loop.hpp"
#include "kme/testing/process.hpp"

extern char** environ;

namespace kme::hwtest {

namespace fs = std::filesystem;

// a fresh directory under the system's temporary directory, removed at the end
struct ScratchDir {
  fs::path path;
  ScratchDir() {
    std::string tmpl = (fs::temp_directory_path() / "kme-hw-XXXXXX").string();
    path = mkdtemp(tmpl.data());
  }
  ~ScratchDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

class EmuProcess {
 public:
  EmuProcess(std::vector<std::string> args, const fs::path& dir) : dir_(dir) {
    const std::string program = KME_EMU_BINARY;
    std::vector<char*> argv{const_cast<char*>(program.c_str())};
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    int out[2];
    if (pipe(out) != 0) return;
    const std::string err = (dir / "emu.err").string();
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, out[1], 1);
    posix_spawn_file_actions_addclose(&actions, out[0]);
    posix_spawn_file_actions_addopen(&actions, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (posix_spawn(&pid_, program.c_str(), &actions, nullptr, argv.data(), environ) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&actions);
    close(out[1]);
    fd_ = out[0];
    // the first line names the device (or says nothing when the emulator refused)
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    std::string line;
    char c;
    while (pid_ > 0 && std::chrono::steady_clock::now() < end) {
      pollfd p{fd_, POLLIN, 0};
      if (poll(&p, 1, 100) <= 0) continue;
      if (read(fd_, &c, 1) != 1) break;
      if (c == '\n') break;
      line += c;
    }
    device_ = line;
  }
  ~EmuProcess() { stop(); }
  EmuProcess(const EmuProcess&) = delete;
  EmuProcess& operator=(const EmuProcess&) = delete;

  bool ok() const { return !device_.empty(); }
  const std::string& device() const { return device_; }
  // stops it (SIGTERM: it writes its state and log) and returns its stderr
  std::string stop() {
    if (pid_ > 0) {
      kill(pid_, SIGTERM);
      int status = 0;
      for (int i = 0; i < 500 && waitpid(pid_, &status, WNOHANG) == 0; ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      if (waitpid(pid_, &status, WNOHANG) == 0) {
        kill(pid_, SIGKILL);
        waitpid(pid_, &status, 0);
      }
      pid_ = -1;
    }
    if (fd_ >= 0) {
      close(fd_);
      fd_ = -1;
    }
    return kme::testing::slurp(dir_ / "emu.err");
  }

 private:
  fs::path dir_;
  pid_t pid_ = -1;
  int fd_ = -1;
  std::string device_;
};

// the hex of every packet the emulator received ("rx") or sent ("tx"), in order
inline std::vector<std::string> packets(const fs::path& log, const std::string& direction) {
  std::vector<std::string> out;
  std::ifstream in(log);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(direction + " ", 0) != 0) continue;
    const auto space = line.find(' ', direction.size() + 1);
    if (space != std::string::npos) out.push_back(line.substr(space + 1));
  }
  return out;
}

// a sensor's value in a snapshot, by name (NaN, and a failure, when the backend has none)
inline double sensor(const kme::server::ControlLoop& loop, const kme::server::Snapshot& s, const std::string& name) {
  const auto& names = loop.sensor_names();
  const auto it = std::find(names.begin(), names.end(), name);
  EXPECT_NE(it, names.end()) << name;
  return it == names.end() ? NAN : s.sensors[static_cast<std::size_t>(it - names.begin())];
}

inline std::string hex_bytes(const std::vector<std::uint8_t>& b) {
  static const char* d = "0123456789ABCDEF";
  std::string s;
  for (auto c : b) {
    if (!s.empty()) s += ' ';
    s += d[c >> 4];
    s += d[c & 15];
  }
  return s;
}

}  // namespace kme::hwtest
