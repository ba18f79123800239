// Protocol version 2: motion_add carries each pose's kind and Bezier handles; motion_run's ease-in.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "kme/interpolation/trajectory.hpp"
#include "kme/protocol/protocol.hpp"
#include "kme/testing/server_process.hpp"
#include "net_test_util.hpp"

namespace kme::testing {
namespace {

TEST(ServerNetMotionKinds, MotionAddTakesKindsAndHandlesAndTheServerPlaysThem) {
  ServerProcess server({"--robot", "nao-rc", "--backend", "ideal", "--time-factor", "0"});
  ASSERT_TRUE(server.ok()) << server.first_line();
  Ext c(server.port());
  EXPECT_GE(std::stoi(split(c.hello_reply)[1]), 2);
  const auto start = c.target();
  auto far = start;
  far[0] = 1.0;
  // a sine pose and a bezier pose with handles on HeadYaw (joint 0)
  ASSERT_EQ(c.request(values_line("motion_add", far, "1.00") + "%sine"), "ok%motion_add%0");
  far[0] = -0.5;
  ASSERT_EQ(c.request(values_line("motion_add", far, "2.00") + "%bezier%0:-0.5:0.2:0:0"), "ok%motion_add%1");
  ASSERT_EQ(c.request("motion_handles%1%1:-0.4:0.1:0.4:-0.1"), "ok%motion_handles");
  // what libkme resolves for the same motion from the same start
  Motion m;
  m.joints = nao().joint_names();
  for (int p = 0; p < 2; ++p) {
    Pose pose;
    pose.values = Pose::full(far);
    (*pose.values[0]) = p == 0 ? 1.0 : -0.5;
    pose.time = p == 0 ? 1.0 : 2.0;
    pose.interpolation = p == 0 ? Interpolation::sine : Interpolation::bezier;
    m.poses.push_back(pose);
  }
  for (std::size_t j = 0; j < far.size(); ++j) {
    m.poses[0].values[j] = std::round(*m.poses[0].values[j] * 1000) / 1000;
    m.poses[1].values[j] = std::round(*m.poses[1].values[j] * 1000) / 1000;
  }
  m.poses[1].handles.resize(far.size());
  m.poses[1].handles[0] = JointHandles{{-0.5, 0.2}, {0, 0}};
  m.poses[1].handles[1] = JointHandles{{-0.4, 0.1}, {0.4, -0.1}};
  const auto model = resolve(m, joint_limits(nao()), {.start = &start, .approach_scale = 0.3});
  const auto reply = split(c.request("motion_run%1%0%0.3"));
  ASSERT_EQ(reply[0], "ok");
  EXPECT_NEAR(std::stod(reply[2]), model.duration(), 1e-9);
  EXPECT_TRUE(c.event("event%done%", 20000).has_value());
  const auto rows = model.samples(100).values;
  EXPECT_LT(max_diff(c.target(), std::vector<double>(rows.end() - static_cast<std::ptrdiff_t>(far.size()), rows.end())), 1e-12);
}

TEST(ServerNetMotionKinds, AMotionStretchedBeyond48HoursIsRefusedAndNothingMoves) {
  // a Bezier handle of 1e300 (finite, so taken) gives a peak speed that stretches the plan to
  // ~1e299 s: refused, and not a single cycle of it played (it was posted, then held)
  ServerProcess server({"--robot", "nao-rc", "--backend", "ideal"});
  ASSERT_TRUE(server.ok()) << server.first_line();
  Ext c(server.port());
  const auto start = c.target();
  auto far = start;
  far[0] = 0.5;
  ASSERT_EQ(c.request(values_line("motion_add", far, "1.00") + "%bezier%0:-1e-9:1e300:1e-9:-1e300"), "ok%motion_add%0");
  const auto r = c.request("motion_run%1%0");
  EXPECT_EQ(r.rfind("error 422 the motion would take ", 0), 0u) << r;
  EXPECT_NE(r.find("more than 48 h; not played"), std::string::npos) << r;
  // nothing moving is no event to wait for: a window of the loop's own time (0.2 s, 20 cycles at
  // 100 Hz) in which a plan that slipped through would have moved the target
  ASSERT_TRUE(c.wait_loop_time(0.2, 15000)) << c.request("status");
  EXPECT_EQ(c.target(), start);
  EXPECT_EQ(field_value(c.request("status"), "moving"), 0);
}

TEST(ServerNetMotionKinds, BadKindsAndHandlesAreRefusedWithWhatIsWrong) {
  ServerProcess server({"--robot", "nao-rc", "--backend", "ideal", "--time-factor", "0"});
  ASSERT_TRUE(server.ok()) << server.first_line();
  Ext c(server.port());
  const auto pose = c.target();
  const auto is = [&](const std::string& line, const std::string& start) {
    const auto r = c.request(line);
    EXPECT_EQ(r.substr(0, start.size()), start) << line << " -> " << r;
  };
  is(values_line("motion_add", pose, "1") + "%wobbly", "error 400 interpolation 'wobbly' unknown (linear, cubic, minimum-jerk");
  is(values_line("motion_add", pose, "1") + "%bezier%0:1:0:0:0", "error 422 handle '0:1:0:0:0': the in handle's dt must be <= 0");
  is(values_line("motion_add", pose, "1") + "%bezier%99:-1:0:0:0", "error 400 handle '99:-1:0:0:0': the joint must be an index 0..21");
  is(values_line("motion_add", pose, "1") + "%bezier%0:-1:nan:0:0", "error 402");
  is(values_line("motion_add", pose, "1") + "%bezier%0:-1", "error 400 handle '0:-1' is not");
  is("motion_handles%0%0:-1:0:0:0", "error 409 index 0 is not an uploaded pose (send motion_add first)");
  is("motion_stiffness%0" + std::string(22, '%'), "error 409 index 0 is not an uploaded pose (send motion_add first)");
  is(values_line("motion_add", pose, "1") + "%minimum-jerk", "ok%motion_add%0");
  // version 6: a pose's stiffness, 0..1 or empty (unchanged) per joint
  is("motion_stiffness%0%0.5", "error 401 expected 22 joint values, got 1");
  is("motion_stiffness%0%2" + std::string(21, '%'), "error 422 stiffness of HeadYaw 2 is outside 0..1");
  is("motion_stiffness%0%nan" + std::string(21, '%'), "error 402");
  is("motion_stiffness%0%0.5" + std::string(21, '%'), "ok%motion_stiffness");
  is("motion_run%1%0%0", "error 422 approach 0 is out of range");
  is("motion_run%1%0%1.5", "error 422 approach 1.5 is out of range");
  is("motion_run%1%0%1e-300", "error 422 approach 1e-300 is out of range (0.01 .. 1)");  // an endless ease-in
  is("motion_run%1%0%1", "ok%motion_run%");
}

}  // namespace
}  // namespace kme::testing
