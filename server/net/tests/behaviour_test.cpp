// Behaviours on kme-server (docs/protocol.md, Behaviours): uploaded line by line with their motions
// by name, run by the server itself with events for the node and the end; refused with the line
// that is wrong; stopped by `stop`; a detached one outlives its client, another does not. On the
// ideal backend (no IMU: conditions on it are false) and on the sim backend lying face up/down.
#include "net_test_util.hpp"

using namespace kme::testing;

namespace {

// a motion of one pose: HeadYaw to `yaw` in `t` s (the rest of the joints unset)
void upload(Ext& c, const std::string& name, double yaw, double t) {
  ASSERT_EQ(c.request("motion_clear"), "ok%motion_clear");
  std::string line = "motion_add%" + std::to_string(yaw);
  for (std::size_t j = 1; j < nao().size(); ++j) line += "%";
  ASSERT_EQ(c.request(line + "%" + std::to_string(t)), "ok%motion_add%0");
  ASSERT_EQ(c.request("behaviour_motion%" + name), "ok%behaviour_motion%" + name);
}

void text(Ext& c, const std::string& kbeh) {
  ASSERT_EQ(c.request("behaviour_clear"), "ok%behaviour_clear");
  std::size_t at = 0;
  while (at < kbeh.size()) {
    const std::size_t eol = kbeh.find('\n', at);
    ASSERT_EQ(c.request("behaviour_line%" + kbeh.substr(at, eol - at)), "ok%behaviour_line");
    at = eol + 1;
  }
}

TEST(ServerNetBehaviour, RunsItsMotionsInTurnAndTellsTheNodesAndTheEnd) {
  ServerProcess server({"--backend", "ideal", "--time-factor", "0"});
  ASSERT_TRUE(server.ok()) << server.first_line();
  Ext c(server.port());
  text(c, "kme-behaviour 1\nrepeat 2\n  motion left.kmotion\n  motion right.kmotion speed 2\nwait until joint HeadYaw below -0.25\n");
  upload(c, "left", 0.3, 0.5);
  upload(c, "right", -0.3, 0.5);
  EXPECT_EQ(c.request("behaviour_run"), "ok%behaviour_run%4");
  auto node = c.event("event%behaviour%node%", 5000);
  ASSERT_TRUE(node) << "no node event";
  EXPECT_EQ(*node, "event%behaviour%node%3%motion");
  auto end = c.event("event%behaviour%end%", 20000);
  ASSERT_TRUE(end);
  EXPECT_EQ(*end, "event%behaviour%end%succeeded");
  EXPECT_NEAR(c.pose()[0], -0.3, 0.02);  // the last motion played to its end
}

TEST(ServerNetBehaviour, WrongTextOrAMissingMotionIsRefusedWithItsLine) {
  ServerProcess server({"--backend", "ideal", "--time-factor", "0"});
  ASSERT_TRUE(server.ok()) << server.first_line();
  Ext c(server.port());
  EXPECT_EQ(c.request("behaviour_run").substr(0, 10), "error 409 ");
  text(c, "kme-behaviour 1\nmotion left.kmotion\nwaitt 1\n");
  auto r = c.request("behaviour_run");
  EXPECT_EQ(r.substr(0, 10), "error 422 ") << r;
  EXPECT_NE(r.find("behaviour:3: unknown node 'waitt'"), std::string::npos) << r;
  text(c, "kme-behaviour 1\nmotion left.kmotion\n");
  r = c.request("behaviour_run");
  EXPECT_EQ(r.substr(0, 10), "error 409 ") << r;
  EXPECT_NE(r.find("line 2: motion 'left' was not uploaded"), std::string::npos) << r;
  EXPECT_EQ(c.request("behaviour_motion%left").substr(0, 10), "error 409 ");  // nothing uploaded
  EXPECT_EQ(c.request("behaviour_motion%a/b").substr(0, 10), "error 400 ");
  EXPECT_EQ(c.request("behaviour_stop").substr(0, 10), "error 409 ");  // none runs
}

TEST(ServerNetBehaviour, StopEndsItAndOnlyADetachedOneOutlivesItsClient) {
  ServerProcess server({"--backend", "ideal", "--time-factor", "1"});
  ASSERT_TRUE(server.ok()) << server.first_line();
  const std::string looping = "kme-behaviour 1\nloop\n  motion left.kmotion\n  motion right.kmotion\n";
  {
    Ext c(server.port());
    text(c, looping);
    upload(c, "left", 0.3, 0.3);
    upload(c, "right", -0.3, 0.3);
    ASSERT_EQ(c.request("behaviour_run"), "ok%behaviour_run%3");
    ASSERT_TRUE(c.event("event%behaviour%node%", 5000));
    EXPECT_EQ(c.request("stop"), "ok%stop");
    auto end = c.event("event%behaviour%end%", 5000);
    ASSERT_TRUE(end);
    EXPECT_EQ(*end, "event%behaviour%end%stopped");
    // not detached: it ends with its client
    ASSERT_EQ(c.request("behaviour_run"), "ok%behaviour_run%3");
  }
  Ext watcher(server.port(), "watcher");
  auto moving = [&] { return field_value(watcher.request("status"), "moving") == 1; };
  sleep_ms(500);
  EXPECT_FALSE(moving()) << "the behaviour of a client that left still moves the robot";
  {
    Ext c(server.port());
    text(c, looping);
    upload(c, "left", 0.3, 0.3);
    upload(c, "right", -0.3, 0.3);
    ASSERT_EQ(c.request("behaviour_run%detached"), "ok%behaviour_run%3");
  }
  sleep_ms(500);
  EXPECT_TRUE(eventually(moving, 3000, 20)) << "a detached behaviour stopped with its client";
  EXPECT_EQ(watcher.request("behaviour_stop"), "ok%behaviour_stop");
  auto end = watcher.event("event%behaviour%end%", 5000);
  ASSERT_TRUE(end);
  EXPECT_EQ(*end, "event%behaviour%end%stopped");
}

TEST(ServerNetBehaviour, TheSimulatedImuChoosesTheBranch) {
  ServerProcess server({"--backend", "sim", "--time-factor", "0"});
  ASSERT_TRUE(server.ok()) << server.first_line();
  Ext c(server.port());
  const std::string choose =
      "kme-behaviour 1\ncondition on-back: lying face-up\nchoose\n  when on-back\n    motion back.kmotion\n"
      "  when lying face-down\n    motion front.kmotion\n";
  for (const char* side : {"face_up", "face_down"}) {
    ASSERT_EQ(c.request(std::string("sim_reset%") + side), "ok%sim_reset");
    ASSERT_TRUE(c.wait_loop_time(0.5, 20000));
    text(c, choose);
    upload(c, "back", 0.4, 0.3);
    upload(c, "front", -0.4, 0.3);
    ASSERT_EQ(c.request("behaviour_run"), "ok%behaviour_run%5");
    auto end = c.event("event%behaviour%end%", 20000);
    ASSERT_TRUE(end) << side;
    EXPECT_EQ(*end, "event%behaviour%end%succeeded") << side;
    EXPECT_NEAR(c.pose()[0], std::string(side) == "face_up" ? 0.4 : -0.4, 0.05) << side;
  }
  // standing, neither branch holds
  ASSERT_EQ(c.request("sim_reset"), "ok%sim_reset");
  ASSERT_TRUE(c.wait_loop_time(0.5, 20000));
  ASSERT_EQ(c.request("behaviour_run"), "ok%behaviour_run%5");
  auto end = c.event("event%behaviour%end%", 20000);
  ASSERT_TRUE(end);
  EXPECT_EQ(*end, "event%behaviour%end%failed");
}

}  // namespace
