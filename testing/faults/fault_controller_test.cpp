// Faults of the client in control and of its connection: killed, stopped, cut mid-line.
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include "fault_util.hpp"
#include "kme/testing/server_waits.hpp"

namespace kme::faults {
namespace {

const RobotDescription& nao() {
  static const RobotDescription r = find_robot("nao-rc").robot.value();
  return r;
}

// a `kme play` of a long motion, under way (the observer sees it move)
struct Playing {
  Scratch dir;
  testing::ServerProcess server{{"--robot", "nao-rc", "--backend", "ideal"}};
  std::unique_ptr<Observer> observer;
  pid_t play = -1;
  Playing() {
    if (!server.ok()) return;
    observer = std::make_unique<Observer>(server.port());
    play = start_play(dir.path, long_motion(dir.path, nao(), 1.5, 4.0), server.port());
  }
  // moving, and a good part of the way to the first pose (HeadYaw 1.5 in 4 s)
  bool under_way() {
    return observer && observer->ok && play > 0 && eventually([&] {
             auto t = observer->target();
             return observer->moving() && !t.empty() && t[0] > 0.2;
           }, 10s);
  }
  ~Playing() {
    if (play > 0) {
      kill(play, SIGCONT);
      kill(play, SIGKILL);
      testing::finish_program(play, dir.path, "play", 5s);
    }
  }
};

TEST(FaultController, KilledMidMotionTheRobotHoldsAndControlIsFree) {
  Playing p;
  ASSERT_TRUE(p.server.ok()) << p.server.first_line();
  ASSERT_TRUE(p.under_way());
  kill(p.play, SIGKILL);
  // the kernel closes its socket at once: control is free, the motion stops where it is
  EXPECT_TRUE(p.observer->event("control", 3s, "free"));
  EXPECT_TRUE(eventually([&] { return !p.observer->moving(); }, 2s));
  const auto held = p.observer->target();
  // a hold is no event to wait for: a window the target must not change in, counted in the
  // server's loop time (0.3 s, 30 cycles), so a loaded machine cannot shrink it to a few cycles
  ASSERT_TRUE(testing::loop_time_passes(p.observer->c, 0.3));
  EXPECT_EQ(p.observer->target(), held) << "the robot holds the pose it had reached";
  EXPECT_GT(held.at(0), 0.01);  // mid-way, not snapped back to the start or on to the end
  EXPECT_LT(held.at(0), 1.49);
  auto run = testing::finish_program(p.play, p.dir.path, "play", 5s);
  p.play = -1;
  EXPECT_EQ(run.code, 128 + SIGKILL);
}

TEST(FaultController, StoppedMidMotionTheRobotHoldsAndThePlayerHearsWhy) {
  Playing p;
  ASSERT_TRUE(p.server.ok()) << p.server.first_line();
  ASSERT_TRUE(p.under_way());
  // SIGSTOP: TCP still acknowledges, only the missing heartbeat tells the server
  kill(p.play, SIGSTOP);
  auto held_event = p.observer->event("held", 3s);
  ASSERT_TRUE(held_event) << "no event%held within 3 s of SIGSTOP";
  EXPECT_EQ(held_event->fields.at(1), "heartbeat");
  EXPECT_TRUE(eventually([&] { return !p.observer->moving(); }, 2s));
  const auto held = p.observer->target();
  // a hold is no event to wait for: a window of the server's loop time (0.5 s) it must last
  ASSERT_TRUE(testing::loop_time_passes(p.observer->c, 0.5));
  EXPECT_EQ(p.observer->target(), held);
  // woken up, it learns the motion was stopped and says so (exit 4), the robot still holding
  kill(p.play, SIGCONT);
  auto run = testing::finish_program(p.play, p.dir.path, "play", 10s);
  p.play = -1;
  EXPECT_EQ(run.code, 4) << run.err;
  EXPECT_EQ(p.observer->target(), held);
}

// reads from fd until `text` has come (true), or the time is up or the connection ends (false)
bool read_until(int fd, const std::string& text, std::chrono::milliseconds limit) {
  std::string got;
  const auto end = std::chrono::steady_clock::now() + limit;
  while (got.find(text) == std::string::npos) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(end - std::chrono::steady_clock::now());
    if (left.count() <= 0) return false;
    pollfd p{fd, POLLIN, 0};
    if (poll(&p, 1, static_cast<int>(left.count())) <= 0) return false;
    char buffer[4096];
    const ssize_t n = read(fd, buffer, sizeof buffer);
    if (n <= 0) return false;
    got.append(buffer, static_cast<std::size_t>(n));
  }
  return true;
}

// the local port of a connected socket (0 when it has none)
int local_port(int fd) {
  sockaddr_in a{};
  socklen_t size = sizeof a;
  if (getsockname(fd, reinterpret_cast<sockaddr*>(&a), &size) != 0 || a.sin_family != AF_INET) return 0;
  return ntohs(a.sin_port);
}

// a raw session that says hello and takes control
int raw_session(int port) {
  int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) return -1;
  const std::string hello = "hello%1%cut\ntake_control\n";
  if (write(fd, hello.data(), hello.size()) != static_cast<ssize_t>(hello.size())) return -1;
  return fd;
}

TEST(FaultController, ALineCutInHalfIsNeverExecuted) {
  testing::ServerProcess server({"--robot", "nao-rc", "--backend", "ideal"});
  ASSERT_TRUE(server.ok()) << server.first_line();
  Observer observer(server.port());
  ASSERT_TRUE(observer.ok);
  const auto rest = observer.target();
  std::string go = "goto";
  for (std::size_t j = 0; j < nao().size(); ++j) go += j == 0 ? "%1.2" : "%";
  go += "%0.2";
  for (int how = 0; how < 3; ++how) {
    int fd = raw_session(server.port());
    ASSERT_GE(fd, 0);
    // all of the line but its end: then a reset (RST), an orderly close (FIN), or nothing more
    const std::string half = go.substr(0, go.size() - 3);
    // the session holds control (so a whole goto would move the robot)...
    ASSERT_TRUE(read_until(fd, "ok%take_control\n", 5s)) << "case " << how;
    ASSERT_EQ(write(fd, half.data(), half.size()), static_cast<ssize_t>(half.size()));
    // ...and the server has read the half line before the connection is cut
    const int client_port = local_port(fd);
    ASSERT_GT(client_port, 0);
    ASSERT_TRUE(eventually([&] { return testing::unread_by_server(server.port(), client_port) == 0; }, 10s))
        << "case " << how << ": the server did not read the half line";
    if (how == 0) {
      linger l{1, 0};
      setsockopt(fd, SOL_SOCKET, SO_LINGER, &l, sizeof l);
      close(fd);
    } else if (how == 1) {
      shutdown(fd, SHUT_WR);
    }
    // cut: the server has ended the session (with it the half line, executed or not)
    if (how != 2) {
      EXPECT_TRUE(eventually([&] { auto h = observer.c.control(); return h && *h == "none"; }, 5s))
          << "case " << how << ": the session still holds control";
    }
    // a line that is not executed is no event to wait for: a window of the server's loop time
    // (0.5 s) in which a goto taken from half a line would have moved the target
    ASSERT_TRUE(testing::loop_time_passes(observer.c, 0.5));
    EXPECT_EQ(observer.target(), rest) << "case " << how << ": half a line moved the robot";
    EXPECT_FALSE(observer.moving());
    if (how == 2) {
      // the rest of the line arrives: now it is a whole request
      const std::string end = go.substr(go.size() - 3) + "\n";
      ASSERT_EQ(write(fd, end.data(), end.size()), static_cast<ssize_t>(end.size()));
      EXPECT_TRUE(eventually([&] { auto t = observer.target(); return !t.empty() && std::abs(t[0] - 1.2) < 1e-6; }, 3s));
    }
    if (how != 0) close(fd);
    EXPECT_TRUE(observer.event("control", 3s, "free") || how == 0);
    // back to the start for the next case
    client::Connection c;
    ASSERT_TRUE(c.connect("127.0.0.1", server.port(), 5s) && c.hello("reset"));
    ASSERT_TRUE(c.take_control());
    std::vector<double> r = rest;
    auto back = c.go_to(PoseValues(r.begin(), r.end()), 0.2);
    ASSERT_TRUE(back) << back.error().message();
    EXPECT_TRUE(eventually([&] { return observer.target() == rest && !observer.moving(); }, 3s))
        << "case " << how << ": target[0] " << observer.target().at(0) << " rest " << rest[0] << " moving " << observer.moving();
  }
}

}  // namespace
}  // namespace kme::faults
