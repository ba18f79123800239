// The 2008 KME client's exact byte sequences against the real kme-server.
#include "net_test_util.hpp"

using namespace kme::testing;

namespace {

TEST(ServerNetOriginal, PlayMovesTheRobotAndStiffnessCommandsWork) {
  ServerProcess server({"--backend", "ideal"});
  ASSERT_TRUE(server.ok()) << server.first_line();
  TestClient old(server.port());
  ASSERT_TRUE(old.ok());
  Ext watch(server.port());

  auto goal = pose_at(0.4);
  // exactly what the original client writes: 3 decimals per value, 2 for the time
  std::string line = values_line("play", goal, "1.00");
  ASSERT_EQ(line.substr(0, 5), "play%");
  ASSERT_TRUE(old.send(line + "\n"));
  EXPECT_TRUE(eventually([&] { return max_diff(watch.target(), goal) < 1e-6; }, 8000)) << watch.request("get_target");
  EXPECT_TRUE(eventually([&] { return max_diff(watch.pose(), goal) < 0.01; }, 3000)) << watch.request("get_pose");
  EXPECT_EQ(watch.request("control"), "control%1");  // the original client took control

  ASSERT_TRUE(old.send("stiffness_off_all\n"));
  EXPECT_TRUE(eventually([&] { return max_diff(values_of(watch.request("get_stiffness")), std::vector<double>(22, 0.0)) < 1e-9; }, 3000))
      << watch.request("get_stiffness");
  ASSERT_TRUE(old.send("stiffness_on_all\n"));
  // the original dialect answers nothing on success (idle poses may come)
  while (auto l = old.read_line(300)) EXPECT_EQ(l->substr(0, 5), "pose%") << *l;
  EXPECT_TRUE(eventually([&] { return max_diff(values_of(watch.request("get_stiffness")), std::vector<double>(22, 1.0)) < 1e-9; }, 3000))
      << watch.request("get_stiffness");
  EXPECT_EQ(server.stop(), 0);  // SIGTERM: hold, deactivate, exit 0
}

TEST(ServerNetOriginal, QuietClientGetsPoseEverySecondAndDisconnectCloses) {
  ServerProcess server({"--backend", "ideal"});
  ASSERT_TRUE(server.ok()) << server.first_line();
  TestClient old(server.port());
  ASSERT_TRUE(old.ok());
  auto start = std::chrono::steady_clock::now();
  auto first = old.read_until(std::string("\n\0", 2), 2500);
  auto t1 = std::chrono::steady_clock::now();
  ASSERT_TRUE(first.has_value());
  EXPECT_EQ(first->substr(0, 5), "pose%");
  auto f = split(first->substr(0, first->size() - 2));
  EXPECT_EQ(f.size(), 23u) << *first;
  EXPECT_GE(t1 - start, std::chrono::milliseconds(900));
  auto second = old.read_until(std::string("\n\0", 2), 2500);
  auto t2 = std::chrono::steady_clock::now();
  ASSERT_TRUE(second.has_value());
  EXPECT_EQ(second->substr(0, 5), "pose%");
  EXPECT_GE(t2 - t1, std::chrono::milliseconds(900));
  EXPECT_LE(t2 - t1, std::chrono::milliseconds(1300));

  // talking resets the quiet time
  old.send("stiffness_on_all\n");
  auto t3 = std::chrono::steady_clock::now();
  auto third = old.read_until(std::string("\n\0", 2), 2500);
  ASSERT_TRUE(third.has_value());
  EXPECT_GE(std::chrono::steady_clock::now() - t3, std::chrono::milliseconds(900));

  ASSERT_TRUE(old.send("disconnect\n"));
  EXPECT_TRUE(old.closed_within(2000));
}

TEST(ServerNetOriginal, ShortPlayTimeBecomesOneSecond) {
  ServerProcess server({"--backend", "ideal"});
  ASSERT_TRUE(server.ok()) << server.first_line();
  TestClient old(server.port());
  Ext watch(server.port());
  // a small move, so the velocity limits do not stretch it
  auto start = watch.target();
  auto goal = start;
  goal[0] += 0.1;
  ASSERT_TRUE(old.send(values_line("play", goal, "0.10") + "\n"));
  double t_first = -1, t_last = -1;
  eventually(
      [&] {
        auto st = watch.request("status");
        double t = field_value(st, "time");
        bool moving = st.find("moving=1") != std::string::npos;
        if (moving && t_first < 0) t_first = t;
        if (moving) t_last = t;
        return t_first >= 0 && !moving;
      },
      5000, 5);
  ASSERT_GE(t_first, 0) << "never saw the transition";
  EXPECT_GE(t_last - t_first, 0.9) << "a 0.10 s play took " << (t_last - t_first) << " s";
  EXPECT_LT(max_diff(watch.target(), goal), 1e-6);

  // the extended dialect's play follows the same rule and says so
  EXPECT_EQ(watch.request("take_control"), "ok%take_control");
  auto r = split(watch.request(values_line("play", start, "0.05")));
  ASSERT_EQ(r.size(), 3u);
  EXPECT_EQ(r[0], "ok");
  EXPECT_EQ(r[1], "play");
  EXPECT_GE(std::stod(r[2]), 1.0);
}

}  // namespace
