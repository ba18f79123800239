// The session caps, the idle rules and the server-wide budgets (docs/protocol.md, Limits).
#include <sys/resource.h>

#include "kme/server/net/server.hpp"
#include "net_test_util.hpp"

using namespace kme::testing;

namespace {

bool starts(const std::optional<std::string>& line, const std::string& prefix) {
  return line && line->rfind(prefix, 0) == 0;
}

// the one line a refused connection gets, then the server closes it
::testing::AssertionResult refused_with(int port, int code) {
  TestClient c(port);
  auto line = c.read_line(3000);
  if (!starts(line, "error " + std::to_string(code) + " "))
    return ::testing::AssertionFailure() << "got '" << line.value_or("<nothing>") << "'";
  if (!c.closed_within(3000)) return ::testing::AssertionFailure() << "not closed after '" << *line << "'";
  return ::testing::AssertionSuccess() << *line;
}

TEST(ServerNetLimits, SessionsBeyondTheCapAreToldWhyAndClosed) {
  ServerProcess server({"--backend", "ideal", "--max-sessions", "3"});
  ASSERT_TRUE(server.ok()) << server.first_line();
  std::vector<std::unique_ptr<Ext>> open;
  for (int i = 0; i < 3; ++i) open.push_back(std::make_unique<Ext>(server.port()));
  for (auto& c : open) ASSERT_EQ(c->request("ping%1"), "pong%1");
  auto r = refused_with(server.port(), 429);
  EXPECT_TRUE(r);
  EXPECT_NE(std::string(r.message()).find("--max-sessions"), std::string::npos) << r.message();
  // the open ones go on; one leaving makes room
  EXPECT_EQ(open[0]->request("ping%2"), "pong%2");
  open[0]->close();
  EXPECT_TRUE(eventually([&] { Ext c(server.port()); return c.hello_reply.rfind("hello%", 0) == 0; }, 3000));
}

TEST(ServerNetLimits, SessionsPerAddressAreCappedForRemotePeersNotLoopback) {
  // a remote address gets the per-address cap, a loopback peer (this machine's clients, ssh
  // tunnels: all one address) only the total
  kme::server::NetOptions options;
  options.max_sessions = 64;
  options.max_sessions_per_address = 2;
  EXPECT_EQ(kme::server::session_cap_for_address(options, "192.0.2.7"), 2);
  EXPECT_EQ(kme::server::session_cap_for_address(options, "2001:db8::7"), 2);
  EXPECT_EQ(kme::server::session_cap_for_address(options, "::ffff:192.0.2.7"), 2);
  EXPECT_EQ(kme::server::session_cap_for_address(options, "?"), 2);
  for (const char* local : {"127.0.0.1", "127.0.0.2", "::1", "::ffff:127.0.0.1"})
    EXPECT_EQ(kme::server::session_cap_for_address(options, local), 64) << local;

  // on a loopback server every client is 127.0.0.1: four of them with a per-address cap of 2
  ServerProcess server({"--backend", "ideal", "--max-sessions-per-address", "2", "--max-sessions", "4"});
  ASSERT_TRUE(server.ok()) << server.first_line();
  std::vector<std::unique_ptr<Ext>> open;
  for (int i = 0; i < 4; ++i) open.push_back(std::make_unique<Ext>(server.port()));
  for (auto& c : open) ASSERT_EQ(c->request("ping%1"), "pong%1");
  auto r = refused_with(server.port(), 429);
  EXPECT_TRUE(r);
  EXPECT_NE(std::string(r.message()).find("--max-sessions)"), std::string::npos) << r.message();
}

TEST(ServerNetLimits, WhenFullTheQuietestObserverMakesRoomNeverTheController) {
  ServerProcess server({"--backend", "ideal", "--max-sessions", "3", "--evict-idle", "0.3"});
  ASSERT_TRUE(server.ok()) << server.first_line();
  Ext holder(server.port(), "holder"), quiet(server.port(), "quiet"), busy(server.port(), "busy");
  ASSERT_EQ(holder.request("take_control"), "ok%take_control");
  sleep_ms(100);
  ASSERT_EQ(quiet.request("ping%q"), "pong%q");
  sleep_ms(500);  // holder and quiet have been quiet longer than 0.3 s; busy speaks now
  ASSERT_EQ(busy.request("ping%b"), "pong%b");
  Ext fresh(server.port(), "fresh");
  EXPECT_EQ(fresh.hello_reply.rfind("hello%", 0), 0u) << fresh.hello_reply;
  // the quietest was the holder, but the holder is never closed: `quiet` was
  auto line = quiet.reply(3000);
  EXPECT_TRUE(starts(line, "error 408 closed to make room")) << line.value_or("<nothing>");
  EXPECT_TRUE(quiet.closed_within(3000));
  EXPECT_EQ(holder.request("control"), "control%you");
  EXPECT_EQ(busy.request("ping%b"), "pong%b");
}

TEST(ServerNetLimits, AnIdleObserverIsClosedTheControllerAndTheOriginalDialectAreNot) {
  ServerProcess server({"--backend", "ideal", "--idle-timeout", "0.5"});
  ASSERT_TRUE(server.ok()) << server.first_line();
  Ext holder(server.port(), "holder"), observer(server.port(), "observer");
  TestClient original(server.port());
  ASSERT_EQ(holder.request("take_control"), "ok%take_control");
  auto line = observer.reply(5000);
  while (line && line->rfind("event%", 0) == 0) line = observer.reply(5000);
  EXPECT_TRUE(starts(line, "error 408 idle")) << line.value_or("<nothing>");
  EXPECT_TRUE(observer.closed_within(3000));
  sleep_ms(600);
  EXPECT_EQ(holder.request("control"), "control%you");
  // the original client says nothing until its user acts, and gets its idle pose every second
  EXPECT_TRUE(starts(original.read_line(3000), "pose%"));
}

TEST(ServerNetLimits, UploadedPosesAcrossSessionsHaveABudget) {
  ServerProcess server({"--backend", "ideal", "--max-uploaded-poses", "5"});
  ASSERT_TRUE(server.ok()) << server.first_line();
  Ext a(server.port(), "a"), b(server.port(), "b");
  const auto add = values_line("motion_add", pose_at(0.5), "0.5");
  for (int i = 0; i < 3; ++i) ASSERT_EQ(a.request(add).rfind("ok%motion_add%", 0), 0u);
  for (int i = 0; i < 2; ++i) ASSERT_EQ(b.request(add).rfind("ok%motion_add%", 0), 0u);
  auto full = b.request(add);
  EXPECT_EQ(full.rfind("error 507 ", 0), 0u) << full;
  EXPECT_NE(full.find("across all sessions"), std::string::npos) << full;
  ASSERT_EQ(a.request("motion_clear"), "ok%motion_clear");
  EXPECT_EQ(b.request(add), "ok%motion_add%2");
  // a session leaving gives its poses back
  b.close();
  EXPECT_TRUE(eventually([&] { return a.request(add).rfind("ok%motion_add%", 0) == 0; }, 3000));
}

TEST(ServerNetLimits, QueuedPlaysAcrossSessionsHaveABudget) {
  ServerProcess server({"--backend", "ideal", "--max-queued-plays", "2"});
  ASSERT_TRUE(server.ok()) << server.first_line();
  TestClient original(server.port());
  const auto play = values_line("play", pose_at(0.3), "30.00");
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(original.send_line(play));  // one runs, two wait
  ASSERT_TRUE(original.send_line(play));
  std::optional<std::string> line;
  do line = original.read_line(3000);
  while (line && line->rfind("pose%", 0) == 0);
  EXPECT_TRUE(starts(line, "error 507 ")) << line.value_or("<nothing>");
}

TEST(ServerNetLimits, ANewClientIsServedWithinFiveSecondsWithThousandsOfConnectionsOpen) {
  // 3,000 connections that each said hello, held open, all from this machine, default caps: they
  // cost the server nothing but a refusal each; a newcomer is answered at once and served once the
  // crowd has been quiet for --evict-idle (3 s)
  rlimit files{};
  getrlimit(RLIMIT_NOFILE, &files);
  if (files.rlim_cur < 3200 && files.rlim_max >= 3200) {
    files.rlim_cur = 3200;
    setrlimit(RLIMIT_NOFILE, &files);
  }
  ASSERT_GE(files.rlim_cur, 3200u) << "this test needs 3,200 file descriptors (ulimit -n)";
  ServerProcess server({"--backend", "ideal"});
  ASSERT_TRUE(server.ok()) << server.first_line();
  const auto crowd_started = std::chrono::steady_clock::now();
  std::vector<std::unique_ptr<TestClient>> crowd;
  for (int i = 0; i < 3000; ++i) {
    crowd.push_back(std::make_unique<TestClient>(server.port()));
    crowd.back()->send_line("hello%1%crowd");
  }
  // at once: an answer (the hello, or a refusal that says why), not silence
  auto started = std::chrono::steady_clock::now();
  {
    TestClient c(server.port());
    c.send_line("hello%1%newcomer");
    auto line = c.read_line(2000);
    ASSERT_TRUE(line) << "no answer within 2 s";
    EXPECT_TRUE(starts(line, "hello%") || starts(line, "error 429 ")) << *line;
  }
  EXPECT_LT(std::chrono::steady_clock::now() - started, std::chrono::seconds(2));
  // served within 5 s of the crowd's arrival: a newcomer that retries each half second gets in
  std::string reply;
  while (std::chrono::steady_clock::now() - crowd_started < std::chrono::seconds(5)) {
    Ext served(server.port(), "served");
    reply = served.hello_reply;
    if (reply.rfind("hello%", 0) == 0) {
      EXPECT_EQ(served.request("ping%x"), "pong%x");
      break;
    }
    sleep_ms(500);
  }
  EXPECT_EQ(reply.rfind("hello%", 0), 0u) << "not served within 5 s: " << reply;
}

}  // namespace
