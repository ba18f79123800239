// The extended dialect: hello, ping, targets, goto, motions and their events.
#include "kme/protocol/protocol.hpp"
#include "net_test_util.hpp"

using namespace kme::testing;

namespace {

std::string motion_add(Ext& c, const std::vector<double>& v, double t) {
  return c.request(values_line("motion_add", v, format_fixed(t, 2)));
}

TEST(ServerNetExtended, HelloPingSetAndGetTarget) {
  ServerProcess server({"--backend", "ideal"});
  ASSERT_TRUE(server.ok()) << server.first_line();
  Ext c(server.port(), "gtest");
  auto h = split(c.hello_reply);
  ASSERT_EQ(h.size(), 5u + 22u + 1u) << c.hello_reply;
  EXPECT_EQ(h[0], "hello");
  EXPECT_EQ(h[1], std::to_string(kme::protocol::version));
  EXPECT_FALSE(h[2].empty());
  EXPECT_EQ(h[3], "nao-rc");
  EXPECT_EQ(h[4], "22");
  for (std::size_t j = 0; j < 22; ++j) EXPECT_EQ(h[5 + j], nao().joints[j].name);
  EXPECT_EQ(h.back(), "1");  // client id

  EXPECT_EQ(c.request("ping%abc"), "pong%abc");
  EXPECT_EQ(c.request("control"), "control%none");

  auto goal = pose_at(0.45);
  EXPECT_EQ(c.request(values_line("set", goal)), "ok%set");
  EXPECT_EQ(c.request("control"), "control%you");
  EXPECT_TRUE(eventually([&] { return max_diff(c.target(), goal) < 1e-9; }, 8000)) << c.request("get_target");

  // a partial set leaves the other joints where they are
  std::string partial = "set%-0.2";
  for (int j = 1; j < 22; ++j) partial += j % 2 ? "%" : "%-";
  EXPECT_EQ(c.request(partial), "ok%set");
  auto expect = goal;
  expect[0] = -0.2;
  EXPECT_TRUE(eventually([&] { return max_diff(c.target(), expect) < 1e-9; }, 5000)) << c.request("get_target");

  // a burst of slider targets: each is answered, the newest wins
  std::string burst;
  for (int i = 0; i <= 200; ++i) {
    auto v = goal;
    v[0] = -0.2 + 0.002 * i;
    burst += values_line("set", v) + "\n";
  }
  ASSERT_TRUE(c.send(burst));
  for (int i = 0; i <= 200; ++i) ASSERT_EQ(c.reply(), "ok%set") << i;
  auto last = goal;
  last[0] = 0.2;
  EXPECT_TRUE(eventually([&] { return max_diff(c.target(), last) < 1e-9; }, 5000)) << c.request("get_target");

  // replies queued before a disconnect are still sent
  ASSERT_TRUE(c.send("ping%bye\ndisconnect\nping%never\n"));
  EXPECT_EQ(c.reply(), "pong%bye");
  EXPECT_TRUE(c.closed_within(2000));
}

TEST(ServerNetExtended, GotoIsStretchedByVelocityLimits) {
  ServerProcess server({"--backend", "ideal"});
  ASSERT_TRUE(server.ok()) << server.first_line();
  Ext c(server.port());
  auto far = pose_at(0.9);
  auto r = split(c.request(values_line("goto", far, "0.01")));
  ASSERT_EQ(r.size(), 3u);
  EXPECT_EQ(r[0] + "%" + r[1], "ok%goto");
  EXPECT_GT(std::stod(r[2]), 0.01);
  EXPECT_EQ(c.event("event%done%", 5000).value_or(""), "event%done%completed");
  EXPECT_LT(max_diff(c.target(), far), 1e-9);
  EXPECT_TRUE(eventually([&] { return max_diff(c.pose(), far) < 0.01; }, 500)) << c.request("get_pose");

  // a newer command replaces a running goto; `pose` is answered like `play`
  EXPECT_EQ(split(c.request(values_line("goto", pose_at(0.5), "2.00")))[1], "goto");
  sleep_ms(200);
  EXPECT_EQ(split(c.request(values_line("pose", pose_at(0.6), "0.50")))[1], "play");
  EXPECT_EQ(c.event("event%done%", 3000).value_or(""), "event%done%preempted");
  EXPECT_EQ(c.event("event%done%", 3000).value_or(""), "event%done%completed");
}

TEST(ServerNetExtended, MotionRunsWithProgressAndEndsOnItsLastPose) {
  ServerProcess server({"--backend", "ideal", "--time-factor", "2"});
  ASSERT_TRUE(server.ok()) << server.first_line();
  Ext c(server.port());
  auto start = c.target();
  EXPECT_EQ(c.request("motion_clear"), "ok%motion_clear");
  std::vector<std::vector<double>> poses{start, start, start};
  for (std::size_t k = 0; k < poses.size(); ++k) {
    poses[k][0] += 0.1 * (k + 1);
    poses[k][2] -= 0.05 * (k + 1);
  }
  EXPECT_EQ(motion_add(c, poses[0], 0.3), "ok%motion_add%0");
  EXPECT_EQ(motion_add(c, poses[1], 0.3), "ok%motion_add%1");
  EXPECT_EQ(motion_add(c, poses[2], 0.3), "ok%motion_add%2");

  auto r = split(c.request("motion_run%1%0"));
  ASSERT_EQ(r.size(), 3u);
  EXPECT_EQ(r[1], "motion_run");
  EXPECT_NEAR(std::stod(r[2]), 0.9, 0.05);
  std::vector<int> indices;
  std::string done;
  while (auto e = c.event("event%", 5000)) {
    if (e->rfind("event%done%", 0) == 0) {
      done = *e;
      break;
    }
    auto f = split(*e);
    ASSERT_EQ(f.size(), 5u) << *e;
    ASSERT_EQ(f[1], "progress");
    int index = std::stoi(f[2]);
    if (indices.empty() || indices.back() != index) indices.push_back(index);
  }
  EXPECT_EQ(done, "event%done%completed");
  EXPECT_EQ(indices, (std::vector<int>{0, 1, 2}));
  EXPECT_LT(max_diff(c.pose(), poses[2]), 0.01);

  // from pose 1 only
  r = split(c.request("motion_run%1%1"));
  ASSERT_EQ(r.size(), 3u);
  EXPECT_EQ(c.event("event%done%", 5000).value_or(""), "event%done%completed");
  EXPECT_LT(max_diff(c.pose(), poses[2]), 0.01);
}

TEST(ServerNetExtended, ScaleTwoTakesTwiceAsLong) {
  ServerProcess server({"--backend", "ideal", "--time-factor", "2"});
  ASSERT_TRUE(server.ok()) << server.first_line();
  Ext c(server.port());
  auto start = c.target();
  auto a = start, b = start;
  a[0] += 0.2;
  b[0] -= 0.1;
  motion_add(c, start, 0.2);
  motion_add(c, a, 0.4);
  motion_add(c, b, 0.4);
  auto measure = [&](const std::string& scale, double* reply) {
    double t0 = c.time();
    auto r = split(c.request("motion_run%" + scale + "%0"));
    *reply = r.size() == 3 ? std::stod(r[2]) : -1;
    EXPECT_EQ(c.event("event%done%", 8000).value_or(""), "event%done%completed");
    return c.time() - t0;
  };
  double reply1 = 0, reply2 = 0;
  double d1 = measure("1", &reply1);
  double d2 = measure("2", &reply2);
  EXPECT_NEAR(reply1, 1.0, 0.05);
  EXPECT_NEAR(reply2, 2.0, 0.1);
  EXPECT_NEAR(d2 / d1, 2.0, 0.3) << d1 << " s then " << d2 << " s";
}

TEST(ServerNetExtended, StopHoldsThePose) {
  ServerProcess server({"--backend", "ideal"});
  ASSERT_TRUE(server.ok()) << server.first_line();
  Ext c(server.port());
  auto start = c.target();
  auto far = start;
  far[0] += 1.0;
  motion_add(c, far, 3.0);
  ASSERT_EQ(split(c.request("motion_run%1%0"))[0], "ok");
  sleep_ms(400);
  EXPECT_EQ(c.request("stop"), "ok%stop");
  EXPECT_EQ(c.event("event%done%", 3000).value_or(""), "event%done%stopped");
  sleep_ms(300);  // it decelerates within 0.2 s, then holds
  auto t1 = c.target();
  sleep_ms(300);
  auto t2 = c.target();
  EXPECT_LT(max_diff(t1, t2), 1e-9);
  EXPECT_GT(std::abs(t2[0] - start[0]), 0.01);  // it had moved
  EXPECT_LT(std::abs(t2[0] - far[0]), 1.0 - 0.01);
  EXPECT_NE(c.request("status").find("moving=0"), std::string::npos);
}

TEST(ServerNetExtended, SubscriptionsAndButtons) {
  ServerProcess server({"--backend", "ideal"});
  ASSERT_TRUE(server.ok()) << server.first_line();
  Ext c(server.port());
  TestClient old(server.port());
  EXPECT_EQ(c.request("subscribe%pose%20"), "ok%subscribe");
  int n = 0;
  auto t0 = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - t0 < std::chrono::milliseconds(1000))
    if (auto e = c.event("event%pose%", 200)) {
      EXPECT_EQ(split(*e).size(), 24u) << *e;
      ++n;
    }
  EXPECT_GE(n, 15);
  EXPECT_LE(n, 25);
  EXPECT_EQ(c.request("subscribe%pose%0"), "ok%subscribe");
  c.events().clear();

  // the commanded pose: once on subscribing, then only when it changes
  EXPECT_EQ(c.request("subscribe%target%50"), "ok%subscribe");
  auto first = c.event("event%target%", 1000);
  ASSERT_TRUE(first.has_value());
  EXPECT_LT(max_diff(values_of(first->substr(6)), c.target()), 1e-12) << *first;
  EXPECT_FALSE(c.event("event%target%", 300).has_value()) << "an unchanged target was sent again";
  auto goal = values_of(first->substr(6));
  goal[0] += 0.2;
  EXPECT_EQ(c.request(values_line("goto", goal, "0.30")).rfind("ok%goto%", 0), 0u);
  int moving = 0;
  std::vector<double> last;
  while (auto e = c.event("event%target%", 500)) {
    last = values_of(e->substr(6));
    ++moving;
  }
  EXPECT_GE(moving, 5) << "the target stream during a 0.3 s transition";
  EXPECT_LT(max_diff(last, goal), 1e-9) << "the last event is the pose reached";
  EXPECT_EQ(c.request("subscribe%target%0"), "ok%subscribe");
  c.events().clear();

  EXPECT_EQ(c.request("button%chest"), "ok%button");
  EXPECT_EQ(c.event("event%button%", 2000).value_or(""), "event%button%chest");
  // the original client is told to store its pose
  auto s = old.read_until(std::string("store%\n\0", 8), 2000);
  EXPECT_TRUE(s.has_value());
}

}  // namespace
