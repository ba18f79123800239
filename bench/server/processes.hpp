// processes.hpp - bench_server's peers: the kme-server child process, the in-process echo
// baseline and a bare socket client; CPU pinning; die(), which stops the children first.
#pragma once

#include <atomic>
#include <chrono>
#include <cstddef>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <sys/types.h>

namespace kme::bench {

using Clock = std::chrono::steady_clock;
using Millis = std::chrono::milliseconds;

inline double us_between(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::micro>(b - a).count();
}
inline double ms_between(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

// prints what on stderr, stops the kme-server processes running now and ends the program
// (std::exit runs no destructors of locals)
[[noreturn]] void die(const std::string& what);

// ---- CPU placement ----------------------------------------------------------------------------
//
// On a small (virtual) machine a loopback round trip costs a few µs when the peer thread runs on
// the same CPU and tens of µs more when it must be woken on another one; the in-process echo thread
// tends to land beside the client, the kme-server process need not. So the round trip is also
// measured with both peers pinned alike: on the client's CPU, and both on another CPU.

bool pin_thread(pid_t tid, int cpu);  // tid 0: the calling thread; cpu < 0: every CPU allowed
// every thread of a process (ours: the kme-server we started)
bool pin_process(pid_t pid, int cpu);

// ---- the kme-server process -------------------------------------------------------------------

class ServerProcess {
 public:
  // required: a server that does not start ends the benchmark; else ok() is false
  ServerProcess(const std::string& program, std::vector<std::string> args, bool required = true);
  ~ServerProcess() { stop(); }
  ServerProcess(const ServerProcess&) = delete;
  ServerProcess& operator=(const ServerProcess&) = delete;

  int port() const { return port_; }
  pid_t pid() const { return pid_; }
  bool ok() const { return port_ > 0; }
  const std::string& error() const { return error_; }

  void stop();

 private:
  std::string read_line(int timeout_ms);

  pid_t pid_ = -1;
  int stdout_fd_ = -1;
  int port_ = 0;
  std::string log_path_;
  std::string error_;
};

// ---- the baseline: a raw TCP line echo in a thread of this process -----------------------------

// reads what arrives and writes back every complete line of it in one send (the same batching
// per read that kme-server's sessions do), no parsing; one thread per connection
class EchoServer {
 public:
  EchoServer();
  ~EchoServer();
  EchoServer(const EchoServer&) = delete;
  EchoServer& operator=(const EchoServer&) = delete;

  int port() const { return port_; }
  // pins the echo's connection threads (now and later) to one CPU; -1: any
  bool pin_all(int cpu);

 private:
  void run();
  static bool pin(std::thread& t, int cpu);
  void serve(int c);

  int listen_fd_ = -1;
  int port_ = 0;
  std::atomic<bool> stop_{false};
  std::thread thread_;
  std::mutex mutex_;  // guards connections_ and cpu_
  std::vector<std::thread> connections_;
  int cpu_ = -2;  // -2: never pinned
};

// ---- a bare socket ----------------------------------------------------------------------------

// the bulk backlog's client: a bare socket, the same for kme-server and the echo, that writes a
// whole backlog in one go (non-blocking, reading what comes back meanwhile) and then reads lines;
// it shows what the server can take when the client is not the bottleneck (Connection::send makes
// a few system calls per line)
class RawClient {
 public:
  explicit RawClient(int port);
  ~RawClient();
  RawClient(const RawClient&) = delete;
  RawClient& operator=(const RawClient&) = delete;

  void write_all(const std::string& data);
  // the next line (without its \n)
  std::string read_line();
  // skips n lines
  void skip_lines(std::size_t n);

 private:
  void fill(bool wait);

  int fd_ = -1;
  std::string buffer_;
  std::size_t head_ = 0;
};

}  // namespace kme::bench
