// Every kind of bad message gets its code and a text that says what was wrong; the session goes on.
#include "net_test_util.hpp"

using namespace kme::testing;

namespace {

// "error <code> <text>": the code, and checks the text mentions `needle`
::testing::AssertionResult is_error(const std::string& reply, int code, const std::string& needle = "") {
  std::string prefix = "error " + std::to_string(code) + " ";
  if (reply.rfind(prefix, 0) != 0) return ::testing::AssertionFailure() << "got '" << reply << "'";
  if (!needle.empty() && reply.find(needle) == std::string::npos)
    return ::testing::AssertionFailure() << "'" << reply << "' does not mention '" << needle << "'";
  return ::testing::AssertionSuccess();
}

TEST(ServerNetErrors, EveryBadMessageGetsItsCode) {
  ServerProcess server({"--backend", "ideal"});
  ASSERT_TRUE(server.ok()) << server.first_line();
  Ext c(server.port());
  const std::string target_before = c.request("get_target");
  auto pose = pose_at(0.5);
  auto short_pose = pose;
  short_pose.pop_back();

  EXPECT_TRUE(is_error(c.request(values_line("set", short_pose)), 401, "22"));
  EXPECT_TRUE(is_error(c.request(values_line("goto", short_pose, "1.0")), 401, "22"));
  EXPECT_TRUE(is_error(c.request("goto%1.0"), 401));
  EXPECT_TRUE(is_error(c.request("set"), 401));
  std::string bad = values_line("set", short_pose) + "%abc";
  EXPECT_TRUE(is_error(c.request(bad), 400, "abc"));
  std::string nan = values_line("set", short_pose) + "%nan";
  EXPECT_TRUE(is_error(c.request(nan), 402, "value 22"));
  EXPECT_TRUE(is_error(c.request(values_line("set", short_pose) + "%inf"), 402));
  EXPECT_TRUE(is_error(c.request(values_line("goto", pose, "nan")), 402, "time"));
  EXPECT_TRUE(is_error(c.request(values_line("goto", pose, "-1")), 422, "negative"));
  // times and scales have upper bounds too: nothing non-finite or endless reaches the wire
  EXPECT_TRUE(is_error(c.request(values_line("goto", pose, "1e308")), 422, "time 1e+308 s is out of range 0..3600"));
  EXPECT_TRUE(is_error(c.request(values_line("goto", pose, "3600.001")), 422, "0..3600"));
  EXPECT_TRUE(is_error(c.request(values_line("play", pose, "1e308")), 422, "0..3600"));
  EXPECT_TRUE(is_error(c.request(values_line("motion_add", pose, "1e308")), 422, "0..3600"));
  EXPECT_TRUE(is_error(c.request("frobnicate%1"), 404, "frobnicate"));

  // an overlong line is refused and skipped; the session goes on
  ASSERT_TRUE(c.send(std::string(5000, 'x') + "\n"));
  EXPECT_TRUE(is_error(c.reply().value_or(""), 413, "4096"));
  EXPECT_EQ(c.request("ping%after"), "pong%after");

  EXPECT_TRUE(is_error(c.request("stiffness%all%2"), 422, "0..1"));
  EXPECT_TRUE(is_error(c.request("stiffness%all%-0.1"), 422));
  EXPECT_TRUE(is_error(c.request("stiffness%all"), 400));
  EXPECT_TRUE(is_error(c.request("stiffness%chain%Tail%1"), 400, "Tail"));
  EXPECT_TRUE(is_error(c.request("stiffness%chain%Tail%1"), 400, "LArm"));  // says what there is
  EXPECT_TRUE(is_error(c.request("stiffness%joint%LNose%1"), 400, "LNose"));
  EXPECT_TRUE(is_error(c.request("stiffness%some%1"), 400, "some"));
  EXPECT_EQ(c.request("stiffness%chain%LArm%0.5"), "ok%stiffness");
  EXPECT_EQ(c.request("stiffness%joint%HeadYaw%0.7"), "ok%stiffness");

  EXPECT_TRUE(is_error(c.request("motion_run%0%0"), 422, "scale"));
  EXPECT_TRUE(is_error(c.request("motion_run%-1%0"), 422, "scale"));
  EXPECT_TRUE(is_error(c.request("motion_run%1%0"), 409, "motion_add"));
  EXPECT_EQ(c.request(values_line("motion_add", pose, "0.5")), "ok%motion_add%0");
  EXPECT_TRUE(is_error(c.request("motion_run%1%5"), 409, "5"));
  EXPECT_TRUE(is_error(c.request("motion_run%1%0.5"), 400));
  EXPECT_TRUE(is_error(c.request("motion_run%1%x"), 400, "x"));
  EXPECT_TRUE(is_error(c.request(values_line("motion_add", pose, "-0.5")), 422));
  EXPECT_TRUE(is_error(c.request("motion_run%1e308%0"), 422, "at most 100"));
  EXPECT_TRUE(is_error(c.request("motion_run%100.5%0"), 422, "scale"));
  EXPECT_EQ(c.request("stop"), "ok%stop");
  EXPECT_EQ(c.request("motion_clear"), "ok%motion_clear");
  EXPECT_EQ(c.request(values_line("motion_add", pose, "3600")), "ok%motion_add%0");  // the longest time
  EXPECT_EQ(c.request(values_line("motion_add", pose, "3600")), "ok%motion_add%1");
  EXPECT_TRUE(is_error(c.request("motion_run%100%0"), 422, "24 h"));  // 720000 s
  EXPECT_TRUE(is_error(c.request("motion_run%12.5%0"), 422, "24 h"));  // 90000 s
  EXPECT_TRUE(is_error(c.request("motion_run%100%1"), 422, "24 h"));  // 360000 s

  EXPECT_TRUE(is_error(c.request("sim_hand%LShoulderPitch%0.5"), 501, "sim"));
  EXPECT_TRUE(is_error(c.request("sim_release%all"), 501));
  EXPECT_TRUE(is_error(c.request("sim_reset"), 501, "sim"));
  EXPECT_TRUE(is_error(c.request("sim_reset%face_up"), 501, "sim"));
  // ideal has simulated time: it pauses and changes pace, within range
  EXPECT_TRUE(is_error(c.request("sim_time_factor%0"), 422, "outside 0.001 .. 100"));
  EXPECT_TRUE(is_error(c.request("sim_time_factor%1e999"), 402));
  EXPECT_TRUE(is_error(c.request("sim_time_factor%x"), 400));
  EXPECT_EQ(c.request("sim_pause"), "ok%sim_pause");
  EXPECT_EQ(c.request("sim_resume"), "ok%sim_resume");

  EXPECT_TRUE(is_error(c.request("subscribe%pose%101"), 422, "0..100"));
  EXPECT_TRUE(is_error(c.request("subscribe%pose%-1"), 422));
  EXPECT_TRUE(is_error(c.request("subscribe%joints%10"), 400, "joints"));
  EXPECT_TRUE(is_error(c.request("button%a b"), 400));
  EXPECT_TRUE(is_error(c.request("hello"), 400));
  EXPECT_TRUE(is_error(c.request("get_pose%1"), 400));

  // nothing above moved the robot or broke the session
  EXPECT_EQ(c.request("ping%end"), "pong%end");
  // (moving within a moment: under the sanitizers a status right after the pause and resume once
  // said moving=1 for a cycle or so; the target must be the one before every bad message)
  std::string status;
  EXPECT_TRUE(eventually([&] { return (status = c.request("status")).find("moving=0") != std::string::npos; }, 2000))
      << status;
  EXPECT_EQ(c.request("get_target"), target_before);

  // the bounds themselves are allowed, and replies carry finite numbers
  std::string line = c.request("motion_run%12%0");  // 86400 s: exactly 24 h
  auto r = split(line);
  ASSERT_EQ(r.size(), 3u) << line;
  EXPECT_EQ(r[0] + "%" + r[1], "ok%motion_run");
  EXPECT_TRUE(std::isfinite(std::stod(r[2])) && std::stod(r[2]) >= 86400) << r[2];
  EXPECT_EQ(c.request("stop"), "ok%stop");
  EXPECT_TRUE(c.event("event%done%", 2000).has_value());  // stopped, or preempted before it began
  EXPECT_EQ(c.request(values_line("goto", pose, "3600")), "ok%goto%3600");
  EXPECT_EQ(c.request("stop"), "ok%stop");
}

TEST(ServerNetErrors, OriginalDialectErrors) {
  ServerProcess server({"--backend", "ideal"});
  ASSERT_TRUE(server.ok()) << server.first_line();
  TestClient old(server.port());
  old.send_line("ping");
  EXPECT_TRUE(is_error(old.read_line(2000).value_or(""), 404, "hello%1"));
  auto p = pose_at(0.5);
  p.pop_back();
  old.send_line(values_line("play", p, "1.00"));
  EXPECT_TRUE(is_error(old.read_line(2000).value_or(""), 401));
  old.send_line(values_line("pose", pose_at(0.5), "nan"));
  EXPECT_TRUE(is_error(old.read_line(2000).value_or(""), 402));
  old.send_line(values_line("play", pose_at(0.5), "1e308"));
  EXPECT_TRUE(is_error(old.read_line(2000).value_or(""), 422, "time 1e+308 s is out of range 0..3600"));
  // crlf and NULs around a line are accepted
  old.send(std::string("\0stiffness_on_all\r\n\0", 21));
  old.send_line("nothing");
  EXPECT_TRUE(is_error(old.read_line(2000).value_or(""), 404, "nothing"));
}

TEST(ServerNetErrors, OriginalDialectPlayQueueIsBounded) {
  ServerProcess server({"--backend", "ideal"});
  ASSERT_TRUE(server.ok()) << server.first_line();
  TestClient old(server.port());
  Ext watch(server.port());
  // one pose runs, 10000 wait for it; the next is refused
  std::string row = values_line("play", pose_at(0.5), "1.00") + "\n";
  std::string rows;
  for (int i = 0; i < 10001; ++i) rows += row;
  ASSERT_TRUE(old.send(rows));
  EXPECT_FALSE(old.read_line(300).has_value());  // all accepted: no reply
  ASSERT_TRUE(old.send(row));
  EXPECT_TRUE(is_error(old.read_line(3000).value_or(""), 409, "10000"));
  // another client taking control drops the queue; the robot holds once it stops
  EXPECT_EQ(watch.request("take_control"), "ok%take_control");
  EXPECT_EQ(watch.request("stop"), "ok%stop");
  EXPECT_TRUE(eventually([&] { return watch.request("status").find("moving=0") != std::string::npos; }, 2000));
  auto held = watch.target();
  sleep_ms(1500);
  EXPECT_LT(max_diff(watch.target(), held), 1e-9) << "a dropped row was played";
  EXPECT_NE(watch.request("status").find("moving=0"), std::string::npos);
}

}  // namespace
