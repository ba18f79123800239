// The port search: a second server on a taken port with one try gives up with a clear message.
#include <spawn.h>
#include <sys/wait.h>

#include "net_test_util.hpp"

using namespace kme::testing;

namespace {

// runs kme-server with args; returns its exit status and stderr
int run_server(std::vector<std::string> args, std::string* err, int timeout_ms = 10000) {
  std::string program = server_binary();
  std::vector<char*> argv{program.data()};
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  int pipe_err[2];
  if (pipe(pipe_err) != 0) return -1;
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, pipe_err[1], 2);
  posix_spawn_file_actions_addclose(&actions, pipe_err[0]);
  pid_t pid = -1;
  int rc = posix_spawn(&pid, program.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(pipe_err[1]);
  if (rc != 0) {
    close(pipe_err[0]);
    return -1;
  }
  auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  char buf[4096];
  while (std::chrono::steady_clock::now() < deadline) {
    pollfd p{pipe_err[0], POLLIN, 0};
    if (poll(&p, 1, 100) > 0) {
      ssize_t n = read(pipe_err[0], buf, sizeof buf);
      if (n <= 0) break;
      err->append(buf, static_cast<std::size_t>(n));
    }
  }
  close(pipe_err[0]);
  int status = 0;
  bool exited = false;
  while (!exited && std::chrono::steady_clock::now() < deadline + std::chrono::seconds(2)) {
    exited = waitpid(pid, &status, WNOHANG) == pid;
    if (!exited) sleep_ms(10);
  }
  if (!exited) {
    kill(pid, SIGKILL);
    waitpid(pid, &status, 0);
    return 137;
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

TEST(ServerNetPort, SecondServerOnATakenPortExitsWithAMessage) {
  ServerProcess first({"--backend", "ideal"});
  ASSERT_TRUE(first.ok()) << first.first_line();
  EXPECT_EQ(first.first_line(), "listening on 127.0.0.1:" + std::to_string(first.port()));
  std::string err;
  std::string p = std::to_string(first.port());
  int status = run_server({"--backend", "ideal", "--port", p, "--port-tries", "1"}, &err);
  EXPECT_EQ(status, 1) << err;
  EXPECT_NE(err.find("kme-server: no free port in " + p + ".." + p +
                     " on 127.0.0.1 (another server running? use --port)"),
            std::string::npos)
      << err;
  // the first one still serves
  Ext c(first.port());
  EXPECT_EQ(c.request("ping%1"), "pong%1");
}

TEST(ServerNetPort, BadRobotIsReportedWithFileAndLine) {
  std::string path = ::testing::TempDir() + "kme_bad_robot.robot.xml";
  FILE* f = std::fopen(path.c_str(), "w");
  ASSERT_NE(f, nullptr);
  std::fputs("<Robot kmeFormat=\"1\">\n  <name>bad</name>\n  <Joint>\n</Robot>\n", f);
  std::fclose(f);
  std::string err;
  int status = run_server({"--backend", "ideal", "--robot", path, "--port", "50000", "--port-tries", "200"}, &err);
  EXPECT_EQ(status, 1) << err;
  EXPECT_NE(err.find("kme_bad_robot.robot.xml:"), std::string::npos) << err;
  std::remove(path.c_str());
}

}  // namespace
