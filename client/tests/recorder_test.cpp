// Recording by demonstration against the real kme-server on the simulated Nao: a simulated hand
// (sim_hand) moves the limp left arm, the recorder keeps the server's stamped samples, and
// stiffness comes back only where the arm is held.
#include <chrono>
#include <cmath>
#include <thread>

#include <gtest/gtest.h>

#include "kme/client/recorder.hpp"
#include "kme/interpolation/reduce.hpp"
#include "kme/robot.hpp"
#include "kme/testing/server_process.hpp"
#include "kme/testing/server_waits.hpp"

namespace {

using namespace std::chrono_literals;
using kme::client::Connection;
using kme::client::Recorder;
using kme::testing::ServerProcess;
using Clock = std::chrono::steady_clock;

struct SimSession {
  ServerProcess server{{"--robot", "nao-rc", "--backend", "sim"}};
  Connection c;
  kme::client::ServerInfo info;
  bool ok = false;
  SimSession() {
    if (!server.ok() || !c.connect("127.0.0.1", server.port(), 5s)) return;
    auto h = c.hello("recorder_test");
    if (!h) return;
    info = *h;
    ok = true;
  }
  int joint(const std::string& name) const {
    for (std::size_t j = 0; j < info.joints.size(); ++j)
      if (info.joints[j] == name) return static_cast<int>(j);
    return -1;
  }
};

std::vector<int> left_arm(const SimSession& s) {
  std::vector<int> out;
  for (const char* name : {"LShoulderPitch", "LShoulderRoll", "LElbowYaw", "LElbowRoll"}) out.push_back(s.joint(name));
  return out;
}

TEST(StampedPose, EveryCycleOnTheServersClockAtTheRate) {
  SimSession s;
  ASSERT_TRUE(s.ok) << s.server.first_line();
  auto sub = s.c.request("subscribe%pose%50%stamped");
  ASSERT_TRUE(sub);
  EXPECT_FALSE(sub->is_error) << sub->error_text;
  std::vector<double> times;
  const auto end = Clock::now() + 1s;
  while (Clock::now() < end) {
    auto events = s.c.poll_events(20ms);
    ASSERT_TRUE(events);
    for (const auto& m : *events)
      if (auto p = kme::client::as_stamped_pose(m)) {
        EXPECT_EQ(p->values.size(), s.info.joints.size());
        times.push_back(p->time);
      }
  }
  ASSERT_GE(times.size(), 30u);
  // 50 Hz on a 100 Hz loop: every second cycle, 20 ms apart on the server's clock, none missed
  for (std::size_t i = 1; i < times.size(); ++i) EXPECT_NEAR(times[i] - times[i - 1], 0.02, 1e-6) << i;
  // only the pose takes "stamped"
  auto bad = s.c.request("subscribe%target%50%stamped");
  ASSERT_TRUE(bad);
  EXPECT_TRUE(bad->is_error);
  EXPECT_NE(bad->error_text.find("only subscribe%pose%<hz>%stamped"), std::string::npos) << bad->error_text;
}

TEST(Recorder, RecordsTheLimpArmMovedByHandAndStiffensItWhereItIs) {
  SimSession s;
  ASSERT_TRUE(s.ok) << s.server.first_line();
  const int pitch = s.joint("LShoulderPitch");
  ASSERT_GE(pitch, 0);
  auto before = s.c.get_stiffness();
  ASSERT_TRUE(before);
  auto pose0 = s.c.get_pose();
  ASSERT_TRUE(pose0);
  const double from = (*pose0)[static_cast<std::size_t>(pitch)], to = from - 0.8;

  Recorder r(s.c, s.info.joints);
  ASSERT_TRUE(r.start(left_arm(s), 50));
  // the hand lifts the arm 0.8 rad in 1.5 s and holds it there half a second
  const auto t0 = Clock::now();
  for (;;) {
    const double t = std::chrono::duration<double>(Clock::now() - t0).count();
    if (t > 2.0) break;
    const double f = std::min(1.0, t / 1.5);
    ASSERT_TRUE(s.c.sim_hand("LShoulderPitch", from + f * (to - from)));
    ASSERT_TRUE(r.poll(20ms));
  }
  std::vector<std::string> said;
  auto done = r.finish(5s, [&](const std::string& text) { said.push_back(text); });
  ASSERT_TRUE(done) << done.error().message();

  // the server's samples, 20 ms apart, none dropped; only the arm recorded
  const auto timing = r.timing();
  EXPECT_GE(timing.samples, 50u);  // 100 in 2 s, fewer where the loop runs late
  EXPECT_EQ(timing.dropped, 0u);
  EXPECT_LT(timing.jitter_rms, 1e-6);
  const auto& rows = r.samples().rows;
  ASSERT_FALSE(rows.empty());
  EXPECT_TRUE(std::isnan(rows.front()[static_cast<std::size_t>(s.joint("RShoulderPitch"))]));
  EXPECT_NEAR(rows.front()[static_cast<std::size_t>(pitch)], from, 0.1);
  EXPECT_NEAR(rows.back()[static_cast<std::size_t>(pitch)], to, 0.1);

  // stiffness back as it was, the arm held where the hand left it (no jump back to the start)
  auto after = s.c.get_stiffness();
  for (const auto end = Clock::now() + 5s; Clock::now() < end; std::this_thread::sleep_for(20ms)) {
    after = s.c.get_stiffness();  // the server ramps it back over 0.5 s of its clock
    ASSERT_TRUE(after);
    if (*after == *before) break;
  }
  for (std::size_t j = 0; j < after->size(); ++j) EXPECT_NEAR((*after)[j], (*before)[j], 1e-9) << s.info.joints[j];
  ASSERT_TRUE(s.c.sim_release());
  // an arm that stays is no event to wait for: a window it must not fall back in, counted in the
  // simulated time (0.3 s of physics), so a loaded machine cannot shrink it to a few cycles
  ASSERT_TRUE(kme::testing::loop_time_passes(s.c, 0.3));
  auto held = s.c.get_pose();
  ASSERT_TRUE(held);
  EXPECT_NEAR((*held)[static_cast<std::size_t>(pitch)], to, 0.1);

  // reduced to a few keyframes within the tolerance
  const auto reduced = kme::reduce_to_keyframes(r.samples(), r.joint_names(), 0.01);
  EXPECT_LE(reduced.largest_error, 0.01 + 1e-12);
  EXPECT_GE(reduced.motion.poses.size(), 2u);
  EXPECT_LT(reduced.motion.poses.size(), timing.samples / 3);
}

TEST(Recorder, AJointBeyondItsHoldStaysLimpAndIsNamed) {
  SimSession s;
  ASSERT_TRUE(s.ok) << s.server.first_line();
  Recorder r(s.c, s.info.joints);
  ASSERT_TRUE(r.start(left_arm(s), 50));
  // the hand swings the arm fast: the limp joints' hold lags behind at their speed limit
  for (int k = 0; k < 10; ++k) {
    ASSERT_TRUE(s.c.sim_hand("LShoulderPitch", k % 2 ? -1.5 : 1.5));
    ASSERT_TRUE(r.poll(30ms));
  }
  r.hold_tolerance = 0.0;  // nothing is ever that close: the wait must end and say so
  auto done = r.finish(300ms);
  ASSERT_FALSE(done);
  EXPECT_NE(done.error().message().find("stays limp"), std::string::npos) << done.error().message();
  bool named = false;
  for (const char* j : {"LShoulderPitch", "LShoulderRoll", "LElbowYaw", "LElbowRoll"})
    named = named || done.error().message().find(j) != std::string::npos;
  EXPECT_TRUE(named) << done.error().message();
  // it ramps on down to 0 (never back up): the wait ended with the arm limp
  auto stiffness = s.c.get_stiffness();
  const auto limp = [&] {
    for (int j : left_arm(s))
      if ((*stiffness)[static_cast<std::size_t>(j)] != 0.0) return false;
    return true;
  };
  for (const auto end = Clock::now() + 5s; Clock::now() < end && stiffness && !limp(); std::this_thread::sleep_for(20ms))
    stiffness = s.c.get_stiffness();
  ASSERT_TRUE(stiffness);
  for (int j : left_arm(s)) EXPECT_EQ((*stiffness)[static_cast<std::size_t>(j)], 0.0) << s.info.joints[static_cast<std::size_t>(j)];
}

}  // namespace
