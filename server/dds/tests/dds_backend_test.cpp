// kme-server --backend dds drives a robot that a ROS 2 controller runs. The robot here is this
// test's: a node written against the tests' own IDL that publishes joint_states (its own joint
// order, one joint more than the description) and does what joint_trajectory_controller's topic
// interface does with each trajectory it takes (it reaches the point; here at once).
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <dds/dds.h>
#include <gtest/gtest.h>

#include "dds_test_util.hpp"
#include "kme/client/client.hpp"
#include "kme/robot.hpp"
#include "kme/testing/process.hpp"
#include "kme/testing/server_process.hpp"
#include "ros2_wire.h"

namespace {

using namespace std::chrono_literals;
using kme::testing::eventually;

struct Received {
  std::vector<std::string> names;
  std::vector<double> positions;
  double time_from_start = 0;
};

// a ROS 2 robot: joint_state_broadcaster and joint_trajectory_controller's topic interface
class FakeRos2Robot {
 public:
  FakeRos2Robot(int domain, std::vector<std::string> names, std::vector<double> start)
      : names_(std::move(names)), position_(std::move(start)) {
    participant_ = dds_create_participant(static_cast<dds_domainid_t>(domain), nullptr, nullptr);
    const auto st = dds_create_topic(participant_, &sensor_msgs_msg_dds__JointState__desc, "rt/joint_states", nullptr, nullptr);
    const auto ct = dds_create_topic(participant_, &trajectory_msgs_msg_dds__JointTrajectory__desc,
                                     "rt/joint_trajectory_controller/joint_trajectory", nullptr, nullptr);
    dds_qos_t* q = kme::dds_test::ros_qos(1);
    writer_ = dds_create_writer(participant_, st, q, nullptr);
    reader_ = dds_create_reader(participant_, ct, q, nullptr);
    dds_delete_qos(q);
    thread_ = std::thread([this] { run(); });
  }
  ~FakeRos2Robot() {
    stop_ = true;
    thread_.join();
    dds_delete(participant_);
  }
  void pause_publishing(bool paused) { paused_ = paused; }
  std::vector<Received> received() {
    std::lock_guard<std::mutex> lock(mutex_);
    return received_;
  }
  double position(const std::string& name) {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto at = std::find(names_.begin(), names_.end(), name);
    return at == names_.end() ? NAN : position_[static_cast<std::size_t>(at - names_.begin())];
  }

 private:
  void run() {
    while (!stop_) {
      take();
      if (!paused_) publish();
      std::this_thread::sleep_for(10ms);
    }
  }
  void take() {
    void* loaned[4] = {};
    dds_sample_info_t info[4];
    const dds_return_t n = dds_take(reader_, loaned, info, 4, 4);
    std::lock_guard<std::mutex> lock(mutex_);
    for (dds_return_t i = 0; i < n; ++i) {
      if (!info[i].valid_data) continue;
      const auto& m = *static_cast<const trajectory_msgs_msg_dds__JointTrajectory_*>(loaned[i]);
      Received r;
      for (std::uint32_t k = 0; k < m.joint_names._length; ++k) r.names.emplace_back(m.joint_names._buffer[k]);
      if (m.points._length > 0) {
        const auto& p = m.points._buffer[m.points._length - 1];
        r.positions.assign(p.positions._buffer, p.positions._buffer + p.positions._length);
        r.time_from_start = p.time_from_start.sec + p.time_from_start.nanosec * 1e-9;
      }
      // the controller reaches the last point (at once: this robot has no inertia)
      for (std::size_t k = 0; k < r.names.size() && k < r.positions.size(); ++k) {
        const auto at = std::find(names_.begin(), names_.end(), r.names[k]);
        if (at != names_.end()) position_[static_cast<std::size_t>(at - names_.begin())] = r.positions[k];
      }
      received_.push_back(std::move(r));
    }
    if (n > 0) dds_return_loan(reader_, loaned, n);
  }
  void publish() {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<char*> names;
    for (auto& n : names_) names.push_back(n.data());
    sensor_msgs_msg_dds__JointState_ m{};
    m.header.frame_id = const_cast<char*>("");
    m.name = {static_cast<std::uint32_t>(names.size()), static_cast<std::uint32_t>(names.size()), names.data(), false};
    m.position = {static_cast<std::uint32_t>(position_.size()), static_cast<std::uint32_t>(position_.size()),
                  position_.data(), false};
    dds_write(writer_, &m);
  }

  std::vector<std::string> names_;
  std::vector<double> position_;
  std::vector<Received> received_;
  std::mutex mutex_;
  std::atomic<bool> stop_{false}, paused_{false};
  dds_entity_t participant_ = 0, writer_ = 0, reader_ = 0;
  std::thread thread_;
};

// nao-rc's joints in another order than the description's (reversed), and one it does not have;
// the robot stands somewhere within every joint's limits (a joint outside them would be commanded
// back inside at once: the loop's limits, not a jump of the backend's)
struct RobotJoints {
  RobotJoints() {
    auto loaded = kme::find_robot("nao-rc");
    robot = loaded.robot ? loaded.robot->joint_names() : std::vector<std::string>{};
    ros = robot;
    std::reverse(ros.begin(), ros.end());
    ros.push_back("gripper_joint");
    for (std::size_t i = 0; i < ros.size(); ++i) {
      const int j = loaded.robot ? loaded.robot->index_of(ros[i]) : -1;
      const double v = 0.01 * static_cast<double>(i);
      start.push_back(j >= 0 ? loaded.robot->joints[static_cast<std::size_t>(j)].clamp(v) : v);
    }
  }
  std::vector<std::string> robot, ros;
  std::vector<double> start;
};

TEST(DdsBackend, KmeServerDrivesARos2RobotThroughItsControllerFromWhereItIs) {
  const int domain = kme::dds_test::private_domain();
  setenv("ROS_DOMAIN_ID", std::to_string(domain).c_str(), 1);
  RobotJoints j;
  ASSERT_FALSE(j.robot.empty());
  FakeRos2Robot robot(domain, j.ros, j.start);
  kme::testing::ServerProcess server({"--robot", "nao-rc", "--backend", "dds"});
  ASSERT_TRUE(server.ok()) << server.first_line();
  kme::client::Connection c;
  ASSERT_TRUE(c.connect("127.0.0.1", server.port()));
  ASSERT_TRUE(c.hello("dds backend test"));
  // the server reads the robot's pose by name
  auto pose = c.get_pose();
  ASSERT_TRUE(pose);
  for (std::size_t k = 0; k < j.robot.size(); ++k) EXPECT_NEAR((*pose)[k], robot.position(j.robot[k]), 1e-9) << j.robot[k];
  // nothing moved before a command: whatever was sent is where the robot is
  const auto before = robot.received();
  for (const auto& r : before) {
    ASSERT_EQ(r.names, j.robot);
    for (std::size_t k = 0; k < r.positions.size(); ++k) {
      const auto at = std::find(j.ros.begin(), j.ros.end(), r.names[k]) - j.ros.begin();
      EXPECT_NEAR(r.positions[k], j.start[static_cast<std::size_t>(at)], 1e-9) << r.names[k];
    }
  }
  // a timed transition of the head goes out as a stream of one-point trajectories
  kme::PoseValues head(j.robot.size());
  const auto yaw = static_cast<std::size_t>(std::find(j.robot.begin(), j.robot.end(), "HeadYaw") - j.robot.begin());
  head[yaw] = 0.6;
  ASSERT_TRUE(c.go_to(head, 1.0));
  // (the client stays alive meanwhile: kme-server holds a robot whose controlling client falls silent)
  ASSERT_TRUE(eventually([&] {
    c.heartbeat();
    return std::abs(robot.position("HeadYaw") - 0.6) < 1e-6;
  }, 10s)) << robot.received().size() << " trajectories taken, HeadYaw " << robot.position("HeadYaw");
  const auto sent = robot.received();
  ASSERT_GT(sent.size(), before.size() + 10);  // a stream, not a jump
  double largest_step = 0;
  for (std::size_t i = before.size() + 1; i < sent.size(); ++i)
    largest_step = std::max(largest_step, std::abs(sent[i].positions[yaw] - sent[i - 1].positions[yaw]));
  EXPECT_LT(largest_step, 0.1);
  EXPECT_NEAR(sent.back().time_from_start, 0.05, 1e-6);
  // the pose the server reports is the robot's
  EXPECT_TRUE(eventually([&] {
    auto p = c.get_pose();
    return p && std::abs((*p)[yaw] - 0.6) < 1e-6;
  }));
}

TEST(DdsBackend, ARobotThatStopsPublishingIsAFaultAndTheRobotHolds) {
  const int domain = kme::dds_test::private_domain();
  setenv("ROS_DOMAIN_ID", std::to_string(domain).c_str(), 1);
  RobotJoints j;
  FakeRos2Robot robot(domain, j.ros, j.start);
  kme::testing::ServerProcess server({"--robot", "nao-rc", "--backend", "dds"});
  ASSERT_TRUE(server.ok()) << server.first_line();
  kme::client::Connection c;
  ASSERT_TRUE(c.connect("127.0.0.1", server.port()));
  ASSERT_TRUE(c.hello("dds backend test"));
  robot.pause_publishing(true);
  bool fault = false;
  eventually([&] {
    auto events = c.poll_events(50ms);
    if (events)
      for (const auto& m : *events)
        if (m.word == "event" && !m.fields.empty() && m.fields[0] == "fault" && m.fields.size() > 1 &&
            m.fields[1].find("dds: no rt/joint_states for") != std::string::npos)
          fault = true;
    return fault;
  }, 10s);
  EXPECT_TRUE(fault);
}

TEST(DdsBackend, ARobotWithoutADescribedJointIsRefusedAtStartWithItsName) {
  const int domain = kme::dds_test::private_domain();
  RobotJoints j;
  auto names = j.ros;
  auto start = j.start;
  const auto knee = std::find(names.begin(), names.end(), "LKneePitch") - names.begin();
  names.erase(names.begin() + knee);
  start.erase(start.begin() + knee);
  FakeRos2Robot robot(domain, names, start);
  const auto dir = std::filesystem::temp_directory_path() / ("kme-dds-" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  setenv("ROS_DOMAIN_ID", std::to_string(domain).c_str(), 1);
  std::string error;
  const pid_t pid = kme::testing::spawn_program(KME_SERVER_BINARY, {"--robot", "nao-rc", "--backend", "dds", "--port-tries", "200", "--port", "55500"},
                                                dir, "server", &error);
  ASSERT_GT(pid, 0) << error;
  const auto run = kme::testing::finish_program(pid, dir, "server", 30s);
  EXPECT_EQ(run.code, 1) << run.err;
  EXPECT_NE(run.err.find("rt/joint_states has no LKneePitch of robot 'nao-rc'"), std::string::npos) << run.err;
  // and with no robot at all on the domain, it says what to check
  setenv("ROS_DOMAIN_ID", "231", 1);
  const pid_t none = kme::testing::spawn_program(KME_SERVER_BINARY, {"--robot", "nao-rc", "--backend", "dds"}, dir,
                                                 "none", &error);
  ASSERT_GT(none, 0) << error;
  const auto nothing = kme::testing::finish_program(none, dir, "none", 30s);
  EXPECT_EQ(nothing.code, 1) << nothing.err;
  EXPECT_NE(nothing.err.find("no rt/joint_states on DDS domain 231 within 5 s"), std::string::npos) << nothing.err;
  std::filesystem::remove_all(dir);
}

}  // namespace
