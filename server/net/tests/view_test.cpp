// --view without a display: kme-server says so in one line on stderr and serves on as usual.
#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <cstring>
#include <random>

#include "net_test_util.hpp"

using namespace kme::testing;

namespace {

// a kme-server with its own environment (DISPLAY as given, "" = unset), stdout and stderr read
class ViewServer {
 public:
  ViewServer(std::vector<std::string> args, const std::string& display) {
    std::random_device rd;
    args.insert(args.end(), {"--port", std::to_string(50000 + static_cast<int>(rd() % 10000)), "--port-tries", "200"});
    std::string program = server_binary();
    std::vector<char*> argv{program.data()};
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    // the environment without any display, plus DISPLAY if given
    for (char** e = environ; *e; ++e)
      if (std::strncmp(*e, "DISPLAY=", 8) != 0 && std::strncmp(*e, "WAYLAND_DISPLAY=", 16) != 0) env_.push_back(*e);
    if (!display.empty()) env_.push_back("DISPLAY=" + display);
    std::vector<char*> envp;
    for (auto& e : env_) envp.push_back(e.data());
    envp.push_back(nullptr);

    int out[2], err[2];
    if (pipe(out) != 0 || pipe(err) != 0) return;
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, out[1], 1);
    posix_spawn_file_actions_adddup2(&actions, err[1], 2);
    posix_spawn_file_actions_addclose(&actions, out[0]);
    posix_spawn_file_actions_addclose(&actions, err[0]);
    if (posix_spawn(&pid_, program.c_str(), &actions, nullptr, argv.data(), envp.data()) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&actions);
    close(out[1]);
    close(err[1]);
    out_ = out[0];
    err_ = err[0];
  }
  ~ViewServer() {
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
    if (out_ >= 0) close(out_);
    if (err_ >= 0) close(err_);
  }

  // the port from "listening on 127.0.0.1:PORT" (0 if it does not come)
  int port(int timeout_ms = 15000) {
    std::string line;
    if (!read_until(out_, line, "\n", timeout_ms)) return 0;
    line.resize(line.find('\n'));
    const auto colon = line.rfind(':');
    return line.rfind("listening on ", 0) == 0 && colon != std::string::npos ? std::atoi(line.c_str() + colon + 1) : 0;
  }
  // stderr until `text` appears (true) or the timeout
  bool stderr_shows(const std::string& text, int timeout_ms = 10000) { return read_until(err_, stderr_, text, timeout_ms); }
  const std::string& stderr_text() const { return stderr_; }
  // the line of stderr that contains `text`
  std::string line_with(const std::string& text) const {
    const auto at = stderr_.find(text);
    if (at == std::string::npos) return "";
    const auto begin = stderr_.rfind('\n', at);
    const auto end = stderr_.find('\n', at);
    return stderr_.substr(begin == std::string::npos ? 0 : begin + 1, end == std::string::npos ? end : end - begin - 1);
  }
  bool running() { return pid_ > 0 && waitpid(pid_, nullptr, WNOHANG) == 0; }
  // SIGTERM; the exit status (-1 if it does not exit within 5 s)
  int terminate() {
    if (pid_ <= 0) return -1;
    kill(pid_, SIGTERM);
    int status = 0;
    for (int i = 0; i < 500; ++i, sleep_ms(10)) {
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      }
    }
    return -1;
  }

 private:
  static bool read_until(int fd, std::string& text, const std::string& what, int timeout_ms) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
    char buf[512];
    while (text.find(what) == std::string::npos) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0) return false;
      pollfd p{fd, POLLIN, 0};
      if (poll(&p, 1, static_cast<int>(left.count())) <= 0) return false;
      const ssize_t n = read(fd, buf, sizeof buf);
      if (n <= 0) return false;
      text.append(buf, static_cast<std::size_t>(n));
    }
    return true;
  }

  pid_t pid_ = -1;
  int out_ = -1, err_ = -1;
  std::vector<std::string> env_;
  std::string stderr_;
};

const char* kNoViewer = "; running without the viewer";
const char* kNoDisplay = "kme-server: --view needs a display (DISPLAY is not set); running without the viewer";
const char* kNotBuilt = "kme-server: --view: this kme-server was built without the viewer";

// the server says why there is no viewer, in one line, and serves as usual
void expect_serves_without_viewer(ViewServer& server, const std::string& expected_line) {
  const int port = server.port();
  ASSERT_GT(port, 0) << server.stderr_text();
  ASSERT_TRUE(server.stderr_shows(kNoViewer)) << server.stderr_text();
  const std::string line = server.line_with(kNoViewer);
  if (line.rfind(kNotBuilt, 0) != 0) {  // a build without GLFW says that instead
    EXPECT_EQ(line.rfind(expected_line, 0), 0u) << line;
  }
  // one line: the message does not spill over (e.g. a GLFW or MuJoCo dump)
  EXPECT_EQ(server.stderr_text().find("rror"), std::string::npos) << server.stderr_text();
  EXPECT_TRUE(server.running());
  Ext client(port);
  EXPECT_EQ(client.request("ping%1"), "pong%1");
  EXPECT_TRUE(client.wait_loop_time(0.2, 5000));  // the loop runs
  client.close();
  EXPECT_EQ(server.terminate(), 0) << server.stderr_text();
}

TEST(ServerView, WithoutDisplayTheSimServerRunsOnAndSaysWhy) {
  ViewServer server({"--robot", "nao-rc", "--backend", "sim", "--view"}, "");
  expect_serves_without_viewer(server, kNoDisplay);
}

TEST(ServerView, WithoutDisplayTheIdealServerRunsOnAndSaysWhy) {
  ViewServer server({"--robot", "nao-rc", "--backend", "ideal", "--view"}, "");
  expect_serves_without_viewer(server, kNoDisplay);
}

TEST(ServerView, UnreachableDisplayIsReportedLikeNone) {
  // no X server listens on display 31999 (its socket would be /tmp/.X11-unix/X31999)
  ViewServer server({"--robot", "nao-rc", "--backend", "sim", "--view"}, ":31999");
  expect_serves_without_viewer(server, "kme-server: --view needs a display (cannot open DISPLAY ':31999'");
}

}  // namespace
