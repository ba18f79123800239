// Faults of the client in control and of its connection: killed, stopped, cut mid-line.
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include "fault_util.hpp"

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
  std::this_thread::sleep_for(300ms);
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
  std::this_thread::sleep_for(500ms);
  EXPECT_EQ(p.observer->target(), held);
  // woken up, it learns the motion was stopped and says so (exit 4), the robot still holding
  kill(p.play, SIGCONT);
  auto run = testing::finish_program(p.play, p.dir.path, "play", 10s);
  p.play = -1;
  EXPECT_EQ(run.code, 4) << run.err;
  EXPECT_EQ(p.observer->target(), held);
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
    ASSERT_EQ(write(fd, half.data(), half.size()), static_cast<ssize_t>(half.size()));
    std::this_thread::sleep_for(200ms);
    if (how == 0) {
      linger l{1, 0};
      setsockopt(fd, SOL_SOCKET, SO_LINGER, &l, sizeof l);
      close(fd);
    } else if (how == 1) {
      shutdown(fd, SHUT_WR);
    }
    std::this_thread::sleep_for(500ms);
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
