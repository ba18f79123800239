// The client library's side of docs/protocol.md's Access and Heartbeat: the token in hello, and
// heartbeats from every call that waits, so a live client is never held and a stopped one is.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <thread>

#include "kme/client/client.hpp"
#include "kme/robot.hpp"
#include "kme/testing/process.hpp"
#include "kme/testing/server_process.hpp"

using namespace std::chrono_literals;
using kme::client::Connection;
using kme::testing::ServerProcess;

namespace {

std::vector<double> rest() { return kme::find_robot("nao-rc").robot->rest_pose(); }

kme::PoseValues away_from_rest() {
  auto v = rest();
  kme::PoseValues p(v.begin(), v.end());
  p[0] = 1.0;  // HeadYaw
  return p;
}

TEST(ClientLiveness, AWaitingClientSendsHeartbeatsAndIsNeverHeld) {
  ServerProcess server({"--robot", "nao-rc", "--backend", "ideal", "--require-heartbeat", "--heartbeat-timeout", "0.3"});
  ASSERT_TRUE(server.ok()) << server.first_line();
  Connection c;
  ASSERT_TRUE(c.connect("127.0.0.1", server.port(), 5s));
  ASSERT_TRUE(c.hello("liveness"));
  ASSERT_GE(c.info().protocol_version, 3);
  ASSERT_TRUE(c.go_to(away_from_rest(), 1.5));
  // poll_events waits 2 s in all: heartbeats go out meanwhile, the motion completes
  std::optional<std::string> done;
  const auto end = std::chrono::steady_clock::now() + 4s;
  while (!done && std::chrono::steady_clock::now() < end) {
    auto events = c.poll_events(100ms);
    ASSERT_TRUE(events) << events.error().message();
    for (const auto& m : *events) {
      EXPECT_NE(kme::client::event_kind(m), "held") << "held though alive";
      if (auto d = kme::client::as_done(m)) done = d;
    }
  }
  EXPECT_EQ(done.value_or("<none>"), "completed");
}

TEST(ClientLiveness, WithoutHeartbeatsTheMotionIsHeld) {
  ServerProcess server({"--robot", "nao-rc", "--backend", "ideal", "--require-heartbeat", "--heartbeat-timeout", "0.3"});
  ASSERT_TRUE(server.ok()) << server.first_line();
  Connection c;
  c.set_automatic_heartbeat(false);  // as if the process had stopped: nothing goes out
  ASSERT_TRUE(c.connect("127.0.0.1", server.port(), 5s));
  ASSERT_TRUE(c.hello("silent"));
  ASSERT_TRUE(c.go_to(away_from_rest(), 3));
  // the hold comes 0.3 s of silence later: waited for, not slept for (a loaded machine is slower)
  bool held = false;
  const auto until = std::chrono::steady_clock::now() + 20s;
  while (!held && std::chrono::steady_clock::now() < until) {
    auto events = c.poll_events(100ms);
    ASSERT_TRUE(events);
    for (const auto& m : *events) held = held || (kme::client::event_kind(m) == "held");
  }
  EXPECT_TRUE(held);
}

TEST(ClientLiveness, TheTokenComesFromSetTokenOrKmeToken) {
  char name[] = "/tmp/kme-client-token-XXXXXX";
  std::filesystem::path dir = mkdtemp(name);
  kme::testing::spit(dir / "token", "client-test-token\n");
  std::filesystem::permissions(dir / "token", std::filesystem::perms::owner_read);
  ServerProcess server({"--robot", "nao-rc", "--backend", "ideal", "--token", (dir / "token").string()});
  ASSERT_TRUE(server.ok()) << server.first_line();
  {
    Connection c;
    ASSERT_TRUE(c.connect("127.0.0.1", server.port(), 5s));
    ASSERT_TRUE(c.hello("no token"));
    auto r = c.take_control();
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code, 403);
    EXPECT_NE(r.error().text.find("KME_TOKEN"), std::string::npos) << r.error().text;
  }
  {
    Connection c;
    c.set_token("client-test-token");
    ASSERT_TRUE(c.connect("127.0.0.1", server.port(), 5s));
    ASSERT_TRUE(c.hello("set_token"));
    EXPECT_TRUE(c.take_control());
  }
  {
    setenv("KME_TOKEN", "client-test-token", 1);
    Connection c;
    ASSERT_TRUE(c.connect("127.0.0.1", server.port(), 5s));
    auto h = c.hello("env");
    unsetenv("KME_TOKEN");
    ASSERT_TRUE(h);
    EXPECT_TRUE(c.take_control());
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
