// Several clients: one controls, the others observe; a controller that vanishes leaves the pose held.
#include "net_test_util.hpp"

using namespace kme::testing;

namespace {

TEST(ServerNetControl, SecondClientObservesAndCanTakeControl) {
  ServerProcess server({"--backend", "ideal"});
  ASSERT_TRUE(server.ok()) << server.first_line();
  Ext a(server.port(), "a");
  Ext b(server.port(), "b");
  EXPECT_EQ(split(a.hello_reply).back(), "1");
  EXPECT_EQ(split(b.hello_reply).back(), "2");
  auto goal = pose_at(0.5);
  EXPECT_EQ(a.request(values_line("set", goal)), "ok%set");
  auto refused = b.request(values_line("set", pose_at(0.3)));
  EXPECT_EQ(refused.rfind("error 403 ", 0), 0u) << refused;
  EXPECT_NE(refused.find("client 1"), std::string::npos) << refused;
  EXPECT_EQ(b.request("stop").substr(0, 9), "error 403");
  EXPECT_EQ(b.request("stiffness%all%0").substr(0, 9), "error 403");
  // observing works
  EXPECT_EQ(b.request("control"), "control%1");
  EXPECT_EQ(a.request("control"), "control%you");
  EXPECT_EQ(b.request("get_pose").substr(0, 5), "pose%");

  EXPECT_EQ(b.request("take_control"), "ok%take_control");
  EXPECT_EQ(a.event("event%control%", 2000).value_or(""), "event%control%lost%2");
  EXPECT_EQ(a.request("control"), "control%2");
  auto r = a.request(values_line("set", goal));
  EXPECT_EQ(r.rfind("error 403 ", 0), 0u) << r;
  EXPECT_NE(r.find("client 2"), std::string::npos) << r;
  EXPECT_EQ(b.request(values_line("set", pose_at(0.3))), "ok%set");

  // release: control is free, the next commanding client takes it
  EXPECT_EQ(b.request("release_control"), "ok%release_control");
  EXPECT_EQ(a.request("control"), "control%none");
  EXPECT_EQ(a.request(values_line("set", goal)), "ok%set");
  EXPECT_EQ(b.request("control"), "control%1");
}

TEST(ServerNetControl, ControllerVanishingMidMotionLeavesThePoseHeld) {
  ServerProcess server({"--backend", "ideal"});
  ASSERT_TRUE(server.ok()) << server.first_line();
  auto a = std::make_unique<Ext>(server.port(), "a");
  Ext b(server.port(), "b");
  auto start = b.target();
  auto far = start;
  far[0] += 1.5;
  far[1] += 0.3;
  ASSERT_EQ(a->request(values_line("motion_add", far, "3.00")), "ok%motion_add%0");
  ASSERT_EQ(split(a->request("motion_run%1%0"))[0], "ok");
  sleep_ms(500);
  a->abort();  // the connection breaks mid-motion
  EXPECT_TRUE(eventually([&] { return b.request("control") == "control%none"; }, 2000));
  sleep_ms(300);  // the stop decelerates within 0.2 s, then holds
  auto t1 = b.target();
  EXPECT_GT(std::abs(t1[0] - start[0]), 0.05) << "it had not moved";
  EXPECT_GT(std::abs(t1[0] - far[0]), 0.05) << "it had finished";
  sleep_ms(1000);
  auto t2 = b.target();
  EXPECT_LT(max_diff(t1, t2), 0.01);
  EXPECT_LT(max_diff(b.pose(), t2), 0.01);
  EXPECT_NE(b.request("status").find("moving=0"), std::string::npos);

  // a client that closes normally (EOF) mid-motion, likewise
  TestClient c(server.port());
  c.send_line("hello%1");
  c.send_line(values_line("goto", start, "3.00"));
  sleep_ms(500);
  c.close();
  EXPECT_TRUE(eventually([&] { return b.request("control") == "control%none"; }, 2000));
  sleep_ms(300);
  t1 = b.target();
  sleep_ms(500);
  EXPECT_LT(max_diff(t1, b.target()), 0.01);
}

TEST(ServerNetControl, OriginalClientTakesControlWithEveryCommand) {
  ServerProcess server({"--backend", "ideal"});
  ASSERT_TRUE(server.ok()) << server.first_line();
  Ext a(server.port(), "a");
  TestClient old(server.port());
  EXPECT_EQ(a.request(values_line("set", pose_at(0.5))), "ok%set");
  ASSERT_TRUE(old.send(values_line("play", pose_at(0.4), "1.00") + "\n"));
  EXPECT_EQ(a.event("event%control%", 2000).value_or(""), "event%control%lost%2");
  EXPECT_EQ(a.request("control"), "control%2");
}

// every extended session learns who holds control: lost (the previous holder), holder (the others),
// free (everyone but the one that gave it up); original-dialect sessions get none of these
TEST(ServerNetControl, EveryoneIsToldWhoHoldsControl) {
  ServerProcess server({"--backend", "ideal"});
  ASSERT_TRUE(server.ok()) << server.first_line();
  Ext a(server.port(), "a");
  Ext b(server.port(), "b");
  auto c = std::make_unique<Ext>(server.port(), "c");
  TestClient old(server.port());
  auto quiet = [](Ext& x) { return !x.event("event%control%", 150).has_value(); };

  // taking free control by commanding
  EXPECT_EQ(a.request(values_line("set", pose_at(0.5))), "ok%set");
  EXPECT_EQ(b.event("event%control%", 2000).value_or(""), "event%control%holder%1");
  EXPECT_EQ(c->event("event%control%", 2000).value_or(""), "event%control%holder%1");
  EXPECT_TRUE(quiet(a));

  // taking it over
  EXPECT_EQ(b.request("take_control"), "ok%take_control");
  EXPECT_EQ(a.event("event%control%", 2000).value_or(""), "event%control%lost%2");
  EXPECT_EQ(c->event("event%control%", 2000).value_or(""), "event%control%holder%2");
  EXPECT_TRUE(quiet(a));
  EXPECT_TRUE(quiet(b));
  EXPECT_EQ(b.request("take_control"), "ok%take_control");  // already held: nobody is told
  EXPECT_TRUE(quiet(a));
  EXPECT_TRUE(quiet(*c));

  // releasing it
  EXPECT_EQ(b.request("release_control"), "ok%release_control");
  EXPECT_EQ(a.event("event%control%", 2000).value_or(""), "event%control%free");
  EXPECT_EQ(c->event("event%control%", 2000).value_or(""), "event%control%free");
  EXPECT_TRUE(quiet(b));
  EXPECT_EQ(a.request("control"), "control%none");

  // the holder leaving frees it too
  EXPECT_EQ(c->request("take_control"), "ok%take_control");
  EXPECT_EQ(a.event("event%control%", 2000).value_or(""), "event%control%holder%3");
  EXPECT_EQ(b.event("event%control%", 2000).value_or(""), "event%control%holder%3");
  c->abort();
  EXPECT_EQ(a.event("event%control%", 3000).value_or(""), "event%control%free");
  EXPECT_EQ(b.event("event%control%", 3000).value_or(""), "event%control%free");

  // an original-dialect client takes control with its command, and hears no events
  ASSERT_TRUE(old.send(values_line("play", pose_at(0.4), "1.00") + "\n"));
  EXPECT_EQ(a.event("event%control%", 2000).value_or(""), "event%control%holder%4");
  EXPECT_EQ(b.event("event%control%", 2000).value_or(""), "event%control%holder%4");
  EXPECT_EQ(a.request("take_control"), "ok%take_control");
  EXPECT_EQ(b.event("event%control%", 2000).value_or(""), "event%control%holder%1");
  auto line = old.read_line(500);
  while (line && line->find("pose%") == 0) line = old.read_line(300);
  EXPECT_FALSE(line.has_value()) << *line;
}

TEST(ServerNetControl, ClientThatDoesNotReadIsDisconnected) {
  ServerProcess server({"--backend", "ideal"});
  ASSERT_TRUE(server.ok()) << server.first_line();
  Ext b(server.port(), "b");
  TestClient greedy(server.port());
  // many requests, never a read: replies pile up beyond the server's cap
  std::string lines;
  for (int i = 0; i < 2000; ++i) lines += "get_pose\n";
  greedy.send_line("hello%1");
  bool cut = false;
  for (int round = 0; round < 200 && !cut; ++round) cut = !greedy.send(lines);
  sleep_ms(300);
  EXPECT_TRUE(greedy.closed_within(5000)) << "the server kept a client that does not read";
  EXPECT_EQ(b.request("ping%still"), "pong%still");
}

}  // namespace

namespace {

// give_control%<name> hands control to the controller beside the sessions (the DDS bridge,
// server/dds/tests); a server without one says so, and nothing changes
TEST(ServerNetControl, GivingControlToAControllerTheServerLacksIsRefusedWithTheReason) {
  ServerProcess server({"--backend", "ideal"});
  ASSERT_TRUE(server.ok()) << server.first_line();
  Ext a(server.port(), "a");
  EXPECT_EQ(a.request(values_line("set", pose_at(0.2))), "ok%set");
  const auto refused = a.request("give_control%dds");
  EXPECT_EQ(refused.rfind("error 409 ", 0), 0u) << refused;
  EXPECT_NE(refused.find("kme-server runs without --dds"), std::string::npos) << refused;
  EXPECT_EQ(a.request("give_control").rfind("error 400 ", 0), 0u);
  EXPECT_EQ(a.request("control"), "control%you");
}

}  // namespace
