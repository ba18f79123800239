// The 2008 KME client's exact byte sequences against the real kme-server.
#include "net_test_util.hpp"

using namespace kme::testing;

namespace {

// what a 3-decimal play line carries
std::vector<double> round3(std::vector<double> v) {
  for (double& x : v) x = std::round(x * 1000) / 1000;
  return v;
}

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

// the original client's Play: every row in one write, without waiting; each is played in turn
TEST(ServerNetOriginal, PlayRowsSentAtOnceArePlayedInSequence) {
  ServerProcess server({"--backend", "ideal", "--time-factor", "4"});
  ASSERT_TRUE(server.ok()) << server.first_line();
  TestClient old(server.port());
  ASSERT_TRUE(old.ok());
  Ext watch(server.port());
  // each pose moves one more joint by 0.3 rad: pose 3 is reached only after 1 and 2 (the newest
  // alone would move the three joints together and pass near neither 1 nor 2)
  auto start = round3(watch.target());
  std::vector<std::vector<double>> poses;
  auto p = start;
  for (int j : {0, 2, 4}) {
    p[j] += p[j] + 0.3 <= nao().joints[j].max ? 0.3 : -0.3;
    poses.push_back(p);
  }
  std::string rows;
  for (const auto& q : poses) rows += values_line("play", q, "1.00") + "\n";
  double t0 = watch.time();
  ASSERT_TRUE(old.send(rows));  // one write

  std::vector<double> reached(3, -1);  // loop time each pose was first reached (within 0.02 rad)
  double t_end = -1;
  eventually(
      [&] {
        watch.send("get_target\nstatus\n");
        auto target = values_of(watch.reply().value_or(""));
        double t = field_value(watch.reply().value_or(""), "time");
        for (std::size_t k = 0; k < poses.size(); ++k)
          if (reached[k] < 0 && max_diff(target, poses[k]) < 0.02) reached[k] = t;
        if (max_diff(target, poses.back()) < 1e-6) t_end = t;
        return t_end >= 0;
      },
      8000, 0);
  ASSERT_GE(t_end, 0) << "never reached pose 3: " << watch.request("get_target");
  SCOPED_TRACE("poses reached at " + format_double(reached[0] - t0) + ", " + format_double(reached[1] - t0) + ", " +
               format_double(reached[2] - t0) + " s, ended at " + format_double(t_end - t0) + " s");
  EXPECT_GE(reached[0], 0) << "never passed through pose 1";
  EXPECT_GE(reached[1], 0) << "never passed through pose 2";
  EXPECT_LT(reached[0], reached[1]);
  EXPECT_LT(reached[1], reached[2]);
  EXPECT_NEAR(reached[0] - t0, 1.0, 0.25);
  EXPECT_NEAR(reached[1] - t0, 2.0, 0.35);
  EXPECT_GE(t_end - t0, 2.95) << "three 1 s poses took " << (t_end - t0) << " s";
  EXPECT_LE(t_end - t0, 3.6) << "three 1 s poses took " << (t_end - t0) << " s";
  // it stays at pose 3; the original client got no error
  EXPECT_TRUE(eventually([&] { return watch.request("status").find("moving=0") != std::string::npos; }, 2000));
  EXPECT_LT(max_diff(watch.target(), poses.back()), 1e-6);
  while (auto l = old.read_line(100)) EXPECT_EQ(l->substr(0, 5), "pose%") << *l;
  EXPECT_EQ(watch.request("control"), "control%1");
}

// stiffness_off_all ends a Play sequence: the robot holds, the rest is not played
TEST(ServerNetOriginal, StiffnessOffAllDropsTheQueuedRows) {
  ServerProcess server({"--backend", "ideal", "--time-factor", "4"});
  ASSERT_TRUE(server.ok()) << server.first_line();
  TestClient old(server.port());
  Ext watch(server.port());
  auto start = round3(watch.target());
  auto p1 = start, p2 = start;
  p1[0] += 0.3;
  p2[0] += 0.3;
  p2[2] += p2[2] + 0.3 <= nao().joints[2].max ? 0.3 : -0.3;
  ASSERT_TRUE(old.send(values_line("play", p1, "1.00") + "\n" + values_line("play", p2, "1.00") + "\n"));
  ASSERT_TRUE(eventually([&] { return watch.request("status").find("moving=1") != std::string::npos; }, 2000));
  ASSERT_TRUE(old.send("stiffness_off_all\n"));
  EXPECT_TRUE(eventually([&] { return watch.request("status").find("moving=0") != std::string::npos; }, 2000));
  auto held = watch.target();
  EXPECT_GT(max_diff(held, p1), 0.02) << "pose 1 was finished";
  ASSERT_TRUE(watch.wait_loop_time(2.5, 3000));
  EXPECT_LT(max_diff(watch.target(), held), 1e-9) << "a dropped row was played";
}

// an extended session's play keeps newest-wins
TEST(ServerNetOriginal, ExtendedPlayStaysNewestWins) {
  ServerProcess server({"--backend", "ideal", "--time-factor", "4"});
  ASSERT_TRUE(server.ok()) << server.first_line();
  Ext c(server.port());
  auto p1 = round3(c.target()), p2 = p1;
  p1[0] += 0.3;
  p2[2] += p2[2] + 0.3 <= nao().joints[2].max ? 0.3 : -0.3;
  c.send(values_line("play", p1, "1.00") + "\n" + values_line("play", p2, "1.00") + "\n");
  EXPECT_EQ(split(c.reply().value_or(""))[0], "ok");
  EXPECT_EQ(split(c.reply().value_or(""))[0], "ok");
  EXPECT_EQ(c.event("event%done%", 3000).value_or(""), "event%done%preempted");
  EXPECT_EQ(c.event("event%done%", 3000).value_or(""), "event%done%completed");
  EXPECT_LT(max_diff(c.target(), p2), 1e-6);
}

}  // namespace
