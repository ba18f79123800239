// Starts a real kme-server on a free loopback port for a test, and stops it afterwards.
#pragma once

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include <fcntl.h>
#include <poll.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

namespace kme::testing {

class ServerProcess {
 public:
  // args after the program, e.g. {"--robot", "nao-rc", "--backend", "ideal"}; --port and
  // --port-tries are added (a random base, so parallel tests rarely collide, and the server's own
  // port search handles it when they do)
  explicit ServerProcess(std::vector<std::string> args, const std::string& program = KME_SERVER_BINARY) {
    std::random_device rd;
    int base = 50000 + static_cast<int>(rd() % 10000);
    args.push_back("--port");
    args.push_back(std::to_string(base));
    args.push_back("--port-tries");
    args.push_back("200");
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(program.c_str()));
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);

    int out[2];
    if (pipe(out) != 0) return;
    // fork and exec rather than posix_spawn: the child asks for SIGTERM when the test process
    // dies (a crash, a ctest timeout's SIGKILL), so no orphaned server keeps spinning
    const pid_t parent = getpid();
    pid_ = fork();
    if (pid_ == 0) {
      prctl(PR_SET_PDEATHSIG, SIGTERM);
      if (getppid() != parent) _exit(127);  // the test died before prctl took effect
      dup2(out[1], 1);
      close(out[0]);
      close(out[1]);
      execv(program.c_str(), argv.data());
      _exit(127);
    }
    close(out[1]);
    stdout_fd_ = out[0];
    if (pid_ <= 0) return;
    first_line_ = read_line(15000);
    // "listening on 127.0.0.1:50012"
    auto colon = first_line_.rfind(':');
    if (first_line_.rfind("listening on ", 0) == 0 && colon != std::string::npos)
      port_ = std::atoi(first_line_.c_str() + colon + 1);
  }
  ~ServerProcess() { stop(); }
  ServerProcess(const ServerProcess&) = delete;
  ServerProcess& operator=(const ServerProcess&) = delete;

  bool ok() const { return port_ > 0; }
  int port() const { return port_; }
  const std::string& first_line() const { return first_line_; }
  pid_t pid() const { return pid_; }

  // SIGTERM and wait; returns the exit status (-1 if not running)
  int stop() {
    if (pid_ <= 0) return -1;
    kill(pid_, SIGTERM);
    int status = 0;
    for (int i = 0; i < 500; ++i) {
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        close(stdout_fd_);
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      }
      usleep(10000);
    }
    kill(pid_, SIGKILL);
    waitpid(pid_, &status, 0);
    pid_ = -1;
    close(stdout_fd_);
    return 137;
  }

  // one line of the server's stdout, waiting at most timeout_ms
  std::string read_line(int timeout_ms) {
    std::string line;
    char c;
    while (true) {
      pollfd p{stdout_fd_, POLLIN, 0};
      if (poll(&p, 1, timeout_ms) <= 0) break;
      if (read(stdout_fd_, &c, 1) != 1) break;
      if (c == '\n') break;
      line += c;
    }
    return line;
  }

 private:
  pid_t pid_ = -1;
  int stdout_fd_ = -1;
  int port_ = 0;
  std::string first_line_;
};

}  // namespace kme::testing
