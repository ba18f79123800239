// processes.cpp - see processes.hpp.
#include "processes.hpp"

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <random>
#include <utility>

#include <arpa/inet.h>
#include <dirent.h>
#include <fcntl.h>
#include <pthread.h>
#include <sched.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

namespace kme::bench {

namespace {

// the kme-server processes running now: die() stops them (std::exit runs no destructors of locals)
std::vector<std::pair<pid_t, std::string>> g_children;  // and their log files

void stop_child(pid_t pid) {
  ::kill(pid, SIGTERM);
  int status = 0;
  for (int i = 0; i < 500; ++i) {
    if (::waitpid(pid, &status, WNOHANG) == pid) return;
    ::usleep(10000);
  }
  ::kill(pid, SIGKILL);
  ::waitpid(pid, &status, 0);
}

cpu_set_t cpus_of(int cpu) {  // cpu < 0: every CPU this process may use
  cpu_set_t set;
  CPU_ZERO(&set);
  if (cpu >= 0) {
    CPU_SET(cpu, &set);
  } else {
    for (int c = 0; c < CPU_SETSIZE; ++c) CPU_SET(c, &set);
  }
  return set;
}

}  // namespace

[[noreturn]] void die(const std::string& what) {
  std::fprintf(stderr, "bench_server: %s\n", what.c_str());
  for (const auto& [pid, log] : g_children) {
    stop_child(pid);
    ::unlink(log.c_str());
  }
  std::exit(1);
}

// ---- CPU placement ----------------------------------------------------------------------------

bool pin_thread(pid_t tid, int cpu) {
  const cpu_set_t set = cpus_of(cpu);
  return ::sched_setaffinity(tid, sizeof set, &set) == 0;
}

bool pin_process(pid_t pid, int cpu) {
  const std::string dir = "/proc/" + std::to_string(pid) + "/task";
  DIR* d = ::opendir(dir.c_str());
  if (!d) return false;
  bool ok = true;
  while (dirent* e = ::readdir(d)) {
    if (e->d_name[0] == '.') continue;
    ok = pin_thread(static_cast<pid_t>(std::atoi(e->d_name)), cpu) && ok;
  }
  ::closedir(d);
  return ok;
}

// ---- the kme-server process -------------------------------------------------------------------

ServerProcess::ServerProcess(const std::string& program, std::vector<std::string> args, bool required) {
  std::random_device rd;
  args.push_back("--port");
  args.push_back(std::to_string(50000 + static_cast<int>(rd() % 10000)));
  args.push_back("--port-tries");
  args.push_back("200");
  char tmpl[] = "/tmp/bench_server_log_XXXXXX";
  const int log_fd = mkstemp(tmpl);
  if (log_fd < 0) die("cannot create a log file in /tmp");
  ::close(log_fd);
  log_path_ = tmpl;
  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(program.c_str()));
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  int out[2];
  if (pipe2(out, O_CLOEXEC) != 0) die("pipe failed");
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, out[1], 1);
  // the server logs every connect and error on stderr: kept out of the benchmark's output
  posix_spawn_file_actions_addopen(&actions, 2, log_path_.c_str(), O_WRONLY | O_TRUNC, 0600);
  const int rc = posix_spawn(&pid_, program.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(out[1]);
  stdout_fd_ = out[0];
  if (rc != 0) {
    pid_ = -1;
    die("cannot start " + program + ": " + std::strerror(rc));
  }
  g_children.emplace_back(pid_, log_path_);
  const std::string line = read_line(15000);
  const auto colon = line.rfind(':');
  if (line.rfind("listening on ", 0) == 0 && colon != std::string::npos) port_ = std::atoi(line.c_str() + colon + 1);
  if (port_ <= 0) {
    std::string log;
    {
      std::ifstream in(log_path_);
      std::getline(in, log);
    }
    error_ = "kme-server did not start: " + (log.empty() ? "'" + line + "'" : log);
    stop();
    if (required) die(error_);
  }
}

void ServerProcess::stop() {
  if (pid_ > 0) {
    stop_child(pid_);
    g_children.erase(std::remove_if(g_children.begin(), g_children.end(), [&](const auto& c) { return c.first == pid_; }),
                     g_children.end());
    pid_ = -1;
    ::unlink(log_path_.c_str());
  }
  if (stdout_fd_ >= 0) ::close(stdout_fd_);
  stdout_fd_ = -1;
}

std::string ServerProcess::read_line(int timeout_ms) {
  std::string line;
  const auto deadline = Clock::now() + Millis(timeout_ms);
  char c;
  while (true) {
    const int left = static_cast<int>(std::chrono::duration_cast<Millis>(deadline - Clock::now()).count());
    pollfd p{stdout_fd_, POLLIN, 0};
    if (left <= 0 || ::poll(&p, 1, left) <= 0) break;
    if (::read(stdout_fd_, &c, 1) != 1 || c == '\n') break;
    line += c;
  }
  return line;
}

// ---- the baseline: a raw TCP line echo in a thread of this process -----------------------------

EchoServer::EchoServer() {
  listen_fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (listen_fd_ < 0) die("echo: socket failed");
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;  // any free port
  socklen_t len = sizeof a;
  if (::bind(listen_fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 || ::listen(listen_fd_, 8) != 0 ||
      ::getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&a), &len) != 0)
    die(std::string("echo: cannot listen on loopback: ") + std::strerror(errno));
  port_ = ntohs(a.sin_port);
  thread_ = std::thread([this] { run(); });
}

EchoServer::~EchoServer() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
  ::close(listen_fd_);
}

bool EchoServer::pin_all(int cpu) {
  std::lock_guard lock(mutex_);
  cpu_ = cpu;
  bool ok = true;
  for (auto& t : connections_) ok = pin(t, cpu) && ok;
  return ok;
}

void EchoServer::run() {
  while (!stop_) {
    pollfd p{listen_fd_, POLLIN, 0};
    if (::poll(&p, 1, 100) <= 0) continue;
    const int c = ::accept4(listen_fd_, nullptr, nullptr, SOCK_CLOEXEC);
    if (c < 0) continue;
    int one = 1;
    ::setsockopt(c, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    timeval tv{0, 100000};  // a blocking recv that wakes up to look at stop_
    ::setsockopt(c, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    // a thread per connection, as several may be open at once
    std::lock_guard lock(mutex_);
    connections_.emplace_back([this, c] {
      serve(c);
      ::close(c);
    });
    if (cpu_ != -2) pin(connections_.back(), cpu_);
  }
  std::lock_guard lock(mutex_);
  for (auto& t : connections_) t.join();
}

bool EchoServer::pin(std::thread& t, int cpu) {
  const cpu_set_t set = cpus_of(cpu);
  return ::pthread_setaffinity_np(t.native_handle(), sizeof set, &set) == 0;
}

void EchoServer::serve(int c) {
  std::string pending;
  std::vector<char> buffer(65536);
  while (!stop_) {
    const ssize_t n = ::recv(c, buffer.data(), buffer.size(), 0);
    if (n == 0) return;
    if (n < 0) {
      if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) continue;
      return;
    }
    pending.append(buffer.data(), static_cast<std::size_t>(n));
    const std::size_t last = pending.rfind('\n');
    if (last == std::string::npos) continue;
    std::size_t done = 0;
    while (done < last + 1) {
      const ssize_t w = ::send(c, pending.data() + done, last + 1 - done, MSG_NOSIGNAL);
      if (w < 0 && errno == EINTR) continue;
      if (w <= 0) return;
      done += static_cast<std::size_t>(w);
    }
    pending.erase(0, last + 1);
  }
}

// ---- a bare socket ----------------------------------------------------------------------------

RawClient::RawClient(int port) {
  fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = htons(static_cast<unsigned short>(port));
  if (fd_ < 0) die("raw: socket failed");
  if (::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 && errno != EINPROGRESS)
    die(std::string("raw: connect failed: ") + std::strerror(errno));
  pollfd p{fd_, POLLOUT, 0};
  if (::poll(&p, 1, 5000) != 1) die("raw: connect timed out");
  int one = 1;
  ::setsockopt(fd_, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
}

RawClient::~RawClient() { ::close(fd_); }

void RawClient::write_all(const std::string& data) {
  std::size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = ::send(fd_, data.data() + done, data.size() - done, MSG_NOSIGNAL);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) die("raw: send failed");
    pollfd p{fd_, POLLIN | POLLOUT, 0};
    if (::poll(&p, 1, 5000) <= 0) die("raw: the peer stopped reading");
    if (p.revents & POLLIN) fill(false);
  }
}

std::string RawClient::read_line() {
  while (true) {
    const std::size_t nl = buffer_.find('\n', head_);
    if (nl != std::string::npos) {
      std::string line = buffer_.substr(head_, nl - head_);
      head_ = nl + 1;
      if (head_ > (1u << 20)) {
        buffer_.erase(0, head_);
        head_ = 0;
      }
      return line;
    }
    fill(true);
  }
}

void RawClient::skip_lines(std::size_t n) {
  while (n > 0) {
    const std::size_t nl = buffer_.find('\n', head_);
    if (nl == std::string::npos) {
      buffer_.erase(0, head_);
      head_ = 0;
      fill(true);
      continue;
    }
    head_ = nl + 1;
    --n;
  }
}

void RawClient::fill(bool wait) {
  char chunk[65536];
  while (true) {
    const ssize_t n = ::recv(fd_, chunk, sizeof chunk, 0);
    if (n > 0) {
      buffer_.append(chunk, static_cast<std::size_t>(n));
      if (static_cast<std::size_t>(n) < sizeof chunk) return;
      wait = false;
      continue;
    }
    if (n == 0) die("raw: the peer closed the connection");
    if (errno == EINTR) continue;
    if (errno != EAGAIN && errno != EWOULDBLOCK) die("raw: recv failed");
    if (!wait) return;
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, 10000) <= 0) die("raw: no reply in 10 s");
  }
}

}  // namespace kme::bench
