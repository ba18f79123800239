// kme::client against the real kme-server (ideal backend, as fast as possible).
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <thread>

#include <gtest/gtest.h>

#include "kme/client/client.hpp"
#include "kme/robot.hpp"
#include "kme/testing/process.hpp"
#include "kme/testing/server_process.hpp"
#include "kme/testing/server_waits.hpp"

namespace {

using namespace std::chrono_literals;
using kme::client::Connection;
using kme::client::Error;
using kme::testing::ServerProcess;
using Clock = std::chrono::steady_clock;

const std::vector<std::string> fast_ideal = {"--robot", "nao-rc", "--backend", "ideal", "--time-factor", "0"};

struct Session {
  ServerProcess server;
  Connection c;
  kme::client::ServerInfo info;
  bool ok = false;
  explicit Session(const std::vector<std::string>& args = fast_ideal) : server(args) {
    if (!server.ok()) return;
    if (!c.connect("127.0.0.1", server.port(), 5s)) return;
    auto h = c.hello("client_test");
    if (!h) return;
    info = *h;
    ok = true;
  }
};

#define START(s, ...)                                                                         \
  Session s{__VA_ARGS__};                                                                     \
  ASSERT_TRUE(s.server.ok()) << "kme-server did not start: '" << s.server.first_line() << "'"; \
  ASSERT_TRUE(s.ok) << "connect/hello failed"

std::vector<double> rest_pose() {
  auto r = kme::find_robot("nao-rc");
  return r.robot ? r.robot->rest_pose() : std::vector<double>();
}

double max_diff(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return 1e9;
  double d = 0;
  for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}

// polls get_pose until it is within tol of want (or the time is up)
bool reaches(Connection& c, const std::vector<double>& want, double tol = 0.01, std::chrono::milliseconds within = 5s) {
  auto end = Clock::now() + within;
  while (Clock::now() < end) {
    auto p = c.get_pose();
    if (p && max_diff(*p, want) < tol) return true;
    std::this_thread::sleep_for(10ms);
  }
  return false;
}

// waits until a whole line (ended by its newline) has arrived on the socket, unread (peeked)
bool whole_line_waiting(int fd, std::chrono::milliseconds limit) {
  return kme::testing::eventually([&] {
    char buffer[4096];
    const ssize_t n = recv(fd, buffer, sizeof buffer, MSG_PEEK | MSG_DONTWAIT);
    return n > 0 && std::memchr(buffer, '\n', static_cast<std::size_t>(n)) != nullptr;
  }, limit);
}

// the local port of a connected socket (0 when it has none)
int local_port(int fd) {
  sockaddr_storage a{};
  socklen_t size = sizeof a;
  if (getsockname(fd, reinterpret_cast<sockaddr*>(&a), &size) != 0) return 0;
  if (a.ss_family == AF_INET) return ntohs(reinterpret_cast<const sockaddr_in&>(a).sin_port);
  if (a.ss_family == AF_INET6) return ntohs(reinterpret_cast<const sockaddr_in6&>(a).sin6_port);
  return 0;
}

// ---- addresses ------------------------------------------------------------------------------

TEST(Endpoint, Parses) {
  using kme::client::parse_endpoint;
  auto e = parse_endpoint("127.0.0.1:50001");
  ASSERT_TRUE(e);
  EXPECT_EQ(e->host, "127.0.0.1");
  EXPECT_EQ(e->port, 50001);
  e = parse_endpoint("localhost");
  ASSERT_TRUE(e);
  EXPECT_EQ(e->host, "localhost");
  EXPECT_EQ(e->port, 50000);
  e = parse_endpoint("[::1]:50002");
  ASSERT_TRUE(e);
  EXPECT_EQ(e->host, "::1");
  EXPECT_EQ(e->port, 50002);
  EXPECT_EQ(e->to_string(), "[::1]:50002");
  e = parse_endpoint("[::1]");
  ASSERT_TRUE(e);
  EXPECT_EQ(e->port, 50000);
  e = parse_endpoint("::1");
  ASSERT_TRUE(e);
  EXPECT_EQ(e->host, "::1");
  e = parse_endpoint(":50003");
  ASSERT_TRUE(e);
  EXPECT_EQ(e->host, "127.0.0.1");
  EXPECT_EQ(e->port, 50003);
  e = parse_endpoint("50004");
  ASSERT_TRUE(e);
  EXPECT_EQ(e->to_string(), "127.0.0.1:50004");
  e = parse_endpoint("robot.local:60000");
  ASSERT_TRUE(e);
  EXPECT_EQ(e->to_string(), "robot.local:60000");

  std::string error;
  EXPECT_FALSE(parse_endpoint("host:0", &error));
  EXPECT_NE(error.find("port"), std::string::npos) << error;
  EXPECT_FALSE(parse_endpoint("host:70000", &error));
  EXPECT_FALSE(parse_endpoint("host:abc", &error));
  EXPECT_FALSE(parse_endpoint("", &error));
  EXPECT_FALSE(parse_endpoint("[::1", &error));
  EXPECT_FALSE(parse_endpoint("[::1]x", &error));
  EXPECT_FALSE(parse_endpoint("a b:1", &error));
}

TEST(Events, TypedViews) {
  auto p = kme::client::as_progress(kme::protocol::parse("event%progress%3%1.5%6"));
  ASSERT_TRUE(p);
  EXPECT_EQ(p->pose, 3);
  EXPECT_DOUBLE_EQ(p->elapsed, 1.5);
  EXPECT_DOUBLE_EQ(p->duration, 6);
  EXPECT_FALSE(kme::client::as_progress(kme::protocol::parse("event%done%completed")));
  EXPECT_EQ(kme::client::as_done(kme::protocol::parse("event%done%stopped")).value_or(""), "stopped");
  EXPECT_EQ(kme::client::event_kind(kme::protocol::parse("event%button%chest")), "button");
  EXPECT_EQ(kme::client::event_kind(kme::protocol::parse("ok%set")), "");

  using kme::client::as_control;
  EXPECT_EQ(as_control(kme::protocol::parse("event%control%lost%7")).value_or(""), "7");
  EXPECT_EQ(as_control(kme::protocol::parse("event%control%holder%12")).value_or(""), "12");
  EXPECT_EQ(as_control(kme::protocol::parse("event%control%free")).value_or(""), "none");
  EXPECT_FALSE(as_control(kme::protocol::parse("event%control%holder")));
  EXPECT_FALSE(as_control(kme::protocol::parse("event%control%sideways%3")));
  EXPECT_FALSE(as_control(kme::protocol::parse("control%none")));

  using kme::client::as_joint_values;
  auto t = as_joint_values(kme::protocol::parse("event%target%0.5%-1e-3%2"), "target");
  ASSERT_TRUE(t);
  EXPECT_EQ(*t, (std::vector<double>{0.5, -1e-3, 2}));
  EXPECT_FALSE(as_joint_values(kme::protocol::parse("event%target%0.5%x"), "target"));
  EXPECT_FALSE(as_joint_values(kme::protocol::parse("event%pose%0.5"), "target"));
}

// ---- against the server ---------------------------------------------------------------------

TEST(Client, ConnectionRefused) {
  Connection c;
  auto r = c.connect("127.0.0.1", kme::testing::free_port(), 2s);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().kind, Error::Kind::connect);
  EXPECT_EQ(r.error().text, "connection refused");
  EXPECT_FALSE(c.is_open());
  // calls on an unconnected connection fail, they do not hang or crash
  auto p = c.get_pose(100ms);
  ASSERT_FALSE(p);
  EXPECT_EQ(p.error().kind, Error::Kind::lost);
}

TEST(Client, UnknownHost) {
  Connection c;
  auto r = c.connect("no-such-host.invalid", 50000, 2s);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().kind, Error::Kind::connect);
}

TEST(Client, Hello) {
  START(s);
  auto robot = kme::find_robot("nao-rc");
  ASSERT_TRUE(robot.robot);
  EXPECT_EQ(s.info.protocol_version, kme::protocol::version);
  EXPECT_EQ(s.info.robot, "nao-rc");
  EXPECT_EQ(s.info.joints, robot.robot->joint_names());
  EXPECT_FALSE(s.info.client_id.empty());
  EXPECT_FALSE(s.info.server_version.empty());
  EXPECT_EQ(s.c.info().robot, "nao-rc");
  EXPECT_EQ(s.c.joint_count(), robot.robot->size());
}

TEST(Client, HelloAfterOriginalDialectPoseLines) {
  // a quiet original-dialect session gets unsolicited pose lines after 1 s: hello must not
  // take one of them for its reply
  ServerProcess server(fast_ideal);
  ASSERT_TRUE(server.ok());
  Connection c;
  ASSERT_TRUE(c.connect("localhost", server.port(), 5s));
  // what the test needs: a whole unsolicited pose line waiting on the socket before hello is sent
  ASSERT_TRUE(whole_line_waiting(c.fd(), 15s)) << "no unsolicited pose line within 15 s";
  auto h = c.hello("late");
  ASSERT_TRUE(h) << h.error().message();
  EXPECT_EQ(h->robot, "nao-rc");
  auto p = c.get_pose();
  ASSERT_TRUE(p) << p.error().message();
  EXPECT_EQ(p->size(), h->joints.size());
}

TEST(Client, Requests) {
  START(s);
  auto ping = s.c.ping();
  ASSERT_TRUE(ping) << ping.error().message();
  EXPECT_GE(*ping, 0);
  EXPECT_LT(*ping, 1000);

  auto pose = s.c.get_pose();
  ASSERT_TRUE(pose) << pose.error().message();
  EXPECT_EQ(pose->size(), s.info.joints.size());
  auto target = s.c.get_target();
  ASSERT_TRUE(target) << target.error().message();
  EXPECT_EQ(target->size(), s.info.joints.size());
  auto stiff = s.c.get_stiffness();
  ASSERT_TRUE(stiff) << stiff.error().message();
  EXPECT_EQ(stiff->size(), s.info.joints.size());

  auto st = s.c.status();
  ASSERT_TRUE(st) << st.error().message();
  EXPECT_EQ(st->backend, "ideal");
  EXPECT_GT(st->rate, 0);
  EXPECT_FALSE(st->paused);
  EXPECT_EQ(st->fields.count("time_factor"), 1u);

  auto holder = s.c.control();
  ASSERT_TRUE(holder) << holder.error().message();
  EXPECT_EQ(*holder, "none");
  ASSERT_TRUE(s.c.take_control());
  EXPECT_EQ(s.c.control().value(), "you");
  ASSERT_TRUE(s.c.release_control());
  // simulated time: pause and pace
  ASSERT_TRUE(s.c.sim_pause(true));
  ASSERT_TRUE(s.c.sim_time_factor(0.5));
  st = s.c.status();
  ASSERT_TRUE(st);
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(3);  // the next cycle shows it
  while (!(st && st->paused && st->time_factor == 0.5) && std::chrono::steady_clock::now() < until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    st = s.c.status();
  }
  ASSERT_TRUE(st);
  EXPECT_TRUE(st->paused);
  EXPECT_EQ(st->time_factor, 0.5);
  ASSERT_TRUE(s.c.sim_pause(false));
  EXPECT_EQ(s.c.sim_time_factor(-1).error().kind, Error::Kind::invalid);
  EXPECT_EQ(s.c.sim_time_factor(200).error().code, 422);
  EXPECT_EQ(s.c.sim_reset(kme::client::SimPlacement::face_up).error().code, 501);
  ASSERT_TRUE(s.c.sim_time_factor(1));
  ASSERT_TRUE(s.c.release_control());  // the commands above took it

  auto sensors = s.c.sensors();
  ASSERT_TRUE(sensors) << sensors.error().message();

  // set, goto: the robot gets there
  auto want = rest_pose();
  ASSERT_EQ(want.size(), s.info.joints.size());
  want[0] = 0.3;
  auto went = s.c.go_to(kme::Pose::full(want), 0.5);
  ASSERT_TRUE(went) << went.error().message();
  EXPECT_GE(*went, 0.5 - 1e-9);
  EXPECT_TRUE(reaches(s.c, want));
  want[0] = -0.3;
  ASSERT_TRUE(s.c.set_target(kme::Pose::full(want)));
  EXPECT_TRUE(reaches(s.c, want));
  // a partial pose moves only what it names
  kme::PoseValues partial(want.size());
  partial[1] = 0.2;
  ASSERT_TRUE(s.c.set_target(partial));
  want[1] = 0.2;
  EXPECT_TRUE(reaches(s.c, want));

  ASSERT_TRUE(s.c.stiffness_all(0.5));
  ASSERT_TRUE(s.c.stiffness_chain("Head", 1));
  ASSERT_TRUE(s.c.stiffness_joint(s.info.joints[0], 0.8));
  ASSERT_TRUE(s.c.stop());
  EXPECT_EQ(s.c.outstanding(), 0u);
}

TEST(Client, ErrorReplies) {
  START(s);
  // the raw request returns the error line as a message
  auto unknown = s.c.request("frobnicate");
  ASSERT_TRUE(unknown);
  EXPECT_TRUE(unknown->is_error);
  EXPECT_EQ(unknown->error_code, 404);
  auto count = s.c.request("set%1%2");
  ASSERT_TRUE(count);
  EXPECT_EQ(count->error_code, 401);
  // typed helpers make errors of them
  auto range = s.c.stiffness_all(2);
  ASSERT_FALSE(range);
  EXPECT_EQ(range.error().kind, Error::Kind::server);
  EXPECT_EQ(range.error().code, 422);
  EXPECT_NE(range.error().message().find("422"), std::string::npos);
  auto nothing = s.c.run_motion(1, 0);
  ASSERT_FALSE(nothing);
  EXPECT_EQ(nothing.error().code, 409);
  auto hand = s.c.sim_hand(s.info.joints[0], 0.1);
  ASSERT_FALSE(hand);
  EXPECT_EQ(hand.error().code, 501);
  auto reset = s.c.sim_reset();
  ASSERT_FALSE(reset);
  EXPECT_EQ(reset.error().code, 501);
  auto chain = s.c.stiffness_chain("NoSuchChain", 1);
  ASSERT_FALSE(chain);
  EXPECT_EQ(chain.error().kind, Error::Kind::server);
  // arguments the client can check itself never reach the server
  auto wrong = s.c.set_target(kme::PoseValues(3, 0.0));
  ASSERT_FALSE(wrong);
  EXPECT_EQ(wrong.error().kind, Error::Kind::invalid);
  auto nan = s.c.go_to(kme::PoseValues(s.info.joints.size(), std::nan("")), 1);
  ASSERT_FALSE(nan);
  EXPECT_EQ(nan.error().kind, Error::Kind::invalid);
  // and the session goes on, replies still in order
  auto ping = s.c.ping();
  ASSERT_TRUE(ping) << ping.error().message();
  EXPECT_EQ(s.c.outstanding(), 0u);
}

TEST(Client, EventsInterleavedWithReplies) {
  START(s);
  ASSERT_TRUE(s.c.subscribe_pose(100));
  // requests while events stream in: each gets its own reply
  for (int i = 0; i < 30; ++i) {
    auto t = s.c.get_target();
    ASSERT_TRUE(t) << t.error().message();
    EXPECT_EQ(t->size(), s.info.joints.size());
    auto p = s.c.ping();
    ASSERT_TRUE(p) << p.error().message();
    std::this_thread::sleep_for(5ms);
  }
  // the events that came meanwhile were queued
  auto events = s.c.poll_events(500ms);
  ASSERT_TRUE(events) << events.error().message();
  ASSERT_FALSE(events->empty());
  for (const auto& e : *events) {
    EXPECT_EQ(e.word, "event");
    if (kme::client::event_kind(e) == "pose") {
      EXPECT_EQ(e.fields.size(), 1 + s.info.joints.size());
    }
  }
  ASSERT_TRUE(s.c.subscribe_pose(0));
  // after unsubscribing, the stream dries up. No wait is needed before the drain: the server
  // answers in order on one connection, so every event it sent before the reply came before it
  // and is queued by now
  s.c.poll_events(0ms);
  // an event that does not come is no condition to wait for: a window it must not arrive in
  auto later = s.c.poll_events(200ms);
  ASSERT_TRUE(later);
  EXPECT_TRUE(later->empty());
}

// an observer hears who holds control, and that it became free (protocol version 2)
TEST(Client, ControlEventsAndTargetStream) {
  START(s);
  Connection other;
  ASSERT_TRUE(other.connect("127.0.0.1", s.server.port(), 5s));
  auto hello = other.hello("client_test other");
  ASSERT_TRUE(hello) << hello.error().message();
  auto next_holder = [&]() -> std::string {
    auto deadline = Clock::now() + 3s;
    while (Clock::now() < deadline) {
      auto events = s.c.poll_events(100ms);
      if (!events) return "lost: " + events.error().message();
      for (const auto& e : *events)
        if (auto h = kme::client::as_control(e)) return *h;
    }
    return "no event";
  };
  ASSERT_TRUE(other.take_control());
  EXPECT_EQ(next_holder(), hello->client_id);
  ASSERT_TRUE(other.release_control());
  EXPECT_EQ(next_holder(), "none");
  ASSERT_TRUE(other.take_control());
  EXPECT_EQ(next_holder(), hello->client_id);
  other.disconnect();
  EXPECT_EQ(next_holder(), "none");

  // the commanded pose streams while it changes
  ASSERT_TRUE(s.c.subscribe_target(100));
  auto goal = rest_pose();
  goal[0] += 0.3;
  ASSERT_TRUE(s.c.go_to(kme::Pose::full(goal), 0.2));
  std::vector<double> last;
  auto deadline = Clock::now() + 5s;
  while (Clock::now() < deadline && max_diff(last, goal) > 1e-9) {
    auto events = s.c.poll_events(100ms);
    ASSERT_TRUE(events);
    for (const auto& e : *events)
      if (auto v = kme::client::as_joint_values(e, "target")) last = *v;
  }
  EXPECT_LT(max_diff(last, goal), 1e-9);
  ASSERT_TRUE(s.c.subscribe_target(0));
}

TEST(Client, PipelinedSets) {
  START(s);
  auto want = rest_pose();
  ASSERT_EQ(want.size(), s.info.joints.size());
  for (int i = 0; i <= 500; ++i) {
    want[0] = 0.5 * std::sin(i * 0.05);
    ASSERT_TRUE(s.c.send_target(kme::Pose::full(want)));
  }
  // the acks of the sets are not taken for the replies of these requests
  for (int i = 0; i < 5; ++i) {
    auto p = s.c.ping();
    ASSERT_TRUE(p) << p.error().message();
  }
  auto pose = s.c.get_pose();
  ASSERT_TRUE(pose) << pose.error().message();
  EXPECT_EQ(s.c.outstanding(), 0u);
  EXPECT_EQ(s.c.dropped_errors(), 0u);
  // the newest target wins
  EXPECT_TRUE(reaches(s.c, want));
  // an error reply to a send is kept, not mistaken for a reply
  ASSERT_TRUE(s.c.send("set%1%2"));
  auto p = s.c.ping();
  ASSERT_TRUE(p) << p.error().message();
  EXPECT_EQ(s.c.dropped_errors(), 1u);
  ASSERT_TRUE(s.c.last_dropped_error());
  EXPECT_EQ(s.c.last_dropped_error()->code, 401);
}

TEST(Client, UploadAndRunMotion) {
  // four times real time: fast, yet slow enough for progress events
  START(s, std::vector<std::string>{"--robot", "nao-rc", "--backend", "ideal", "--time-factor", "4"});
  auto rest = rest_pose();
  ASSERT_EQ(rest.size(), s.info.joints.size());
  kme::Motion m;
  m.joints = s.info.joints;
  for (int i = 0; i < 5; ++i) {
    kme::Pose p;
    p.time = 0.3;
    auto v = rest;
    v[0] = 0.1 * (i + 1);
    p.values = kme::Pose::full(v);
    m.poses.push_back(p);
  }
  ASSERT_TRUE(s.c.upload_motion(m));
  auto planned = s.c.run_motion(1, 0);
  ASSERT_TRUE(planned) << planned.error().message();
  EXPECT_GE(*planned, 1.5 - 1e-6);
  std::string done;
  int progress = 0;
  auto end = Clock::now() + 10s;
  while (done.empty() && Clock::now() < end) {
    auto events = s.c.poll_events(100ms);
    ASSERT_TRUE(events) << events.error().message();
    for (const auto& e : *events) {
      if (auto p = kme::client::as_progress(e)) {
        ++progress;
        EXPECT_GE(p->pose, 0);
        EXPECT_LT(p->pose, 5);
      }
      if (auto d = kme::client::as_done(e)) done = *d;
    }
  }
  EXPECT_EQ(done, "completed");
  EXPECT_GT(progress, 0);
  auto last = rest;
  last[0] = 0.5;
  EXPECT_TRUE(reaches(s.c, last));

  // a motion whose joints are not the server's is refused before anything is sent
  kme::Motion other = m;
  std::swap(other.joints[0], other.joints[1]);
  auto refused = s.c.upload_motion(other);
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().kind, Error::Kind::invalid);
}

TEST(Client, UploadCarriesKindsAndHandles) {
  START(s, std::vector<std::string>{"--robot", "nao-rc", "--backend", "ideal", "--time-factor", "0"});
  EXPECT_GE(s.info.protocol_version, 2);  // kinds and handles since version 2
  auto rest = rest_pose();
  kme::Motion m;
  m.joints = s.info.joints;
  for (int i = 0; i < 6; ++i) {
    kme::Pose p;
    p.time = 0.4;
    p.interpolation = kme::all_interpolations[i];
    auto v = rest;
    v[0] = 0.2 * (i % 2 ? -1 : 1);
    p.values = kme::Pose::full(v);
    p.handles.resize(v.size());
    for (auto& h : p.handles) h = kme::JointHandles{{-0.123456789012345678, 0.0987654321}, {0.111111111111111, -0.05}};
    m.poses.push_back(p);
  }
  ASSERT_TRUE(s.c.upload_motion(m));
  auto planned = s.c.run_motion(1.0, 0, 0.8);
  ASSERT_TRUE(planned) << planned.error().message();
  auto last = rest;
  last[0] = -0.2;
  EXPECT_TRUE(reaches(s.c, last));
  EXPECT_FALSE(s.c.run_motion(1.0, 0, 1.5));  // the approach fraction is checked before sending
}

TEST(Client, UploadCarriesEachPosesStiffnessAndTheServerPlaysIt) {
  START(s, std::vector<std::string>{"--robot", "nao-rc", "--backend", "ideal", "--time-factor", "0"});
  EXPECT_GE(s.info.protocol_version, 6);  // stiffness per pose since version 6
  auto rest = rest_pose();
  kme::Motion m;
  m.joints = s.info.joints;
  for (int i = 0; i < 2; ++i) {
    kme::Pose p;
    p.time = 1.0;
    auto v = rest;
    v[0] = 0.2 * (i + 1);
    p.values = kme::Pose::full(v);
    m.poses.push_back(p);
  }
  // the second pose lets HeadPitch (joint 1) go and softens joint 2 (LShoulderPitch)
  m.poses[1].stiffness.assign(m.joints.size(), std::nullopt);
  m.poses[1].stiffness[1] = 0.0;
  m.poses[1].stiffness[2] = 0.25;
  ASSERT_TRUE(s.c.upload_motion(m));
  ASSERT_TRUE(s.c.run_motion(1.0, 0));
  auto last = rest;
  last[0] = 0.4;
  EXPECT_TRUE(reaches(s.c, last));
  // ramped within the pose's second (0.5 s from 0 to 1): reached by the end
  std::vector<double> applied;
  for (auto end = Clock::now() + 10s; Clock::now() < end;) {
    auto got = s.c.get_stiffness();
    ASSERT_TRUE(got) << got.error().message();
    applied = *got;
    if (applied[1] == 0.0 && std::abs(applied[2] - 0.25) < 1e-12) break;
    std::this_thread::sleep_for(10ms);
  }
  ASSERT_EQ(applied.size(), m.joints.size());
  EXPECT_EQ(applied[1], 0.0);
  EXPECT_NEAR(applied[2], 0.25, 1e-12);
  EXPECT_EQ(applied[0], 1.0);  // no pose set it
  // a stiffness outside 0..1 is refused before anything moves
  m.poses[1].stiffness[2] = 1.5;
  auto refused = s.c.upload_motion(m);
  ASSERT_FALSE(refused);
  EXPECT_NE(refused.error().text.find("pose 2: stiffness of LShoulderPitch 1.5 is outside 0..1"), std::string::npos)
      << refused.error().text;
}

TEST(Client, LargeUploadDoesNotDeadlock) {
  START(s);
  auto rest = rest_pose();
  kme::Motion m;
  for (int i = 0; i < 5000; ++i) {
    kme::Pose p;
    p.time = 0.01;
    auto v = rest;
    v[0] = 0.001 * (i % 100);
    p.values = kme::Pose::full(v);
    m.poses.push_back(p);
  }
  auto start = Clock::now();
  auto up = s.c.upload_motion(m);
  ASSERT_TRUE(up) << up.error().message();
  EXPECT_LT(Clock::now() - start, 20s);
  EXPECT_EQ(s.c.outstanding(), 0u);
  // too many poses for the protocol: refused by the client
  m.poses.resize(kme::protocol::max_motion_poses + 1, m.poses[0]);
  EXPECT_FALSE(s.c.upload_motion(m));
}

TEST(Client, TimeoutThenLateReplyIsDropped) {
  START(s);
  kill(s.server.pid(), SIGSTOP);
  auto r = s.c.get_pose(300ms);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().kind, Error::Kind::timeout);
  kill(s.server.pid(), SIGCONT);
  // the late pose reply must not be taken for the ping's
  auto p = s.c.ping(5s);
  ASSERT_TRUE(p) << p.error().message();
  auto t = s.c.get_target(5s);
  ASSERT_TRUE(t) << t.error().message();
  EXPECT_EQ(s.c.outstanding(), 0u);
}

TEST(Client, ServerGoingAwayMidRequest) {
  START(s);
  const pid_t pid = s.server.pid();
  const int server_port = s.server.port(), client_port = local_port(s.c.fd());
  ASSERT_GT(client_port, 0);
  kill(pid, SIGSTOP);  // the request gets no answer...
  bool arrived = false;
  std::thread killer([&arrived, pid, server_port, client_port] {
    // ...once it lies unread at the stopped server (the client waits for its reply)...
    arrived = kme::testing::eventually(
        [&] { return kme::testing::unread_by_server(server_port, client_port) > 0; }, 10s);
    kill(pid, SIGKILL);  // ...and then the server dies
  });
  auto start = Clock::now();
  auto r = s.c.get_pose(30s);
  auto took = Clock::now() - start;
  killer.join();
  EXPECT_TRUE(arrived) << "the request never reached the stopped server";
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().kind, Error::Kind::lost);
  EXPECT_NE(r.error().message().find("connection lost"), std::string::npos) << r.error().message();
  EXPECT_LT(took, 3s);
  // later calls fail at once
  auto again = s.c.ping(30s);
  ASSERT_FALSE(again);
  EXPECT_EQ(again.error().kind, Error::Kind::lost);
  auto events = s.c.poll_events(30s);
  ASSERT_FALSE(events);
  EXPECT_EQ(events.error().kind, Error::Kind::lost);
}

TEST(Client, ReconnectAfterServerRestart) {
  auto first = std::make_unique<ServerProcess>(fast_ideal);
  ASSERT_TRUE(first->ok());
  Connection c;
  ASSERT_TRUE(c.connect("127.0.0.1", first->port(), 5s));
  ASSERT_TRUE(c.hello("restart"));
  first.reset();  // the server stops
  auto lost = c.get_pose(5s);
  ASSERT_FALSE(lost);
  EXPECT_EQ(lost.error().kind, Error::Kind::lost);

  ServerProcess second(fast_ideal);
  ASSERT_TRUE(second.ok());
  // the same object connects again ...
  ASSERT_TRUE(c.connect("127.0.0.1", second.port(), 5s));
  auto h = c.hello("restart");
  ASSERT_TRUE(h) << h.error().message();
  ASSERT_TRUE(c.get_pose());
  // ... and so does a new one
  Connection d;
  ASSERT_TRUE(d.connect("127.0.0.1", second.port(), 5s));
  ASSERT_TRUE(d.hello("restart 2"));
  ASSERT_TRUE(d.ping());
}

TEST(Client, ControlBetweenClients) {
  START(s);
  Connection other;
  ASSERT_TRUE(other.connect("127.0.0.1", s.server.port(), 5s));
  ASSERT_TRUE(other.hello("other"));
  ASSERT_TRUE(s.c.take_control());
  auto refused = other.stop();
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().code, 403);
  ASSERT_TRUE(other.take_control());
  // the first client hears that it lost control
  bool lost = false;
  auto end = Clock::now() + 3s;
  while (!lost && Clock::now() < end) {
    auto events = s.c.poll_events(100ms);
    ASSERT_TRUE(events);
    for (const auto& e : *events)
      if (kme::client::event_kind(e) == "control" && e.fields.size() >= 2 && e.fields[1] == "lost") lost = true;
  }
  EXPECT_TRUE(lost);
}

TEST(Client, DisconnectClosesTheSession) {
  START(s);
  s.c.disconnect();
  EXPECT_FALSE(s.c.is_open());
  Connection again;
  ASSERT_TRUE(again.connect("127.0.0.1", s.server.port(), 5s));
  ASSERT_TRUE(again.hello("again"));
}

}  // namespace
