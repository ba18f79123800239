// kme-server --dds seen from a ROS 2 node's side: a real kme-server process on a private DDS
// domain, and in this test a subscriber and a publisher written against the tests' own IDL with
// Cyclone's C API (not the bridge's code), checking the topic names, the type names, the fields and
// the QoS ROS 2 nodes use (docs/ros2.md).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <dds/dds.h>
#include <gtest/gtest.h>

#include "kme/client/client.hpp"
#include "kme/testing/process.hpp"
#include "kme/testing/server_process.hpp"
#include "dds_test_util.hpp"
#include "ros2_wire.h"

namespace {

using namespace std::chrono_literals;
using kme::testing::eventually;
using kme::dds_test::private_domain;
using kme::dds_test::ros_qos;

// a ROS 2 node's end: subscribes to rt/joint_states, publishes to rt/<ns>/joint_trajectory
class RosNode {
 public:
  RosNode(int domain, const std::string& trajectory_topic) {
    participant_ = dds_create_participant(static_cast<dds_domainid_t>(domain), nullptr, nullptr);
    const auto states = dds_create_topic(participant_, &sensor_msgs_msg_dds__JointState__desc, "rt/joint_states", nullptr, nullptr);
    const auto trajectories = dds_create_topic(participant_, &trajectory_msgs_msg_dds__JointTrajectory__desc,
                                               trajectory_topic.c_str(), nullptr, nullptr);
    dds_qos_t* rq = ros_qos(1);
    reader_ = dds_create_reader(participant_, states, rq, nullptr);
    dds_delete_qos(rq);
    dds_qos_t* wq = ros_qos(10);  // a ROS 2 publisher's default depth
    writer_ = dds_create_writer(participant_, trajectories, wq, nullptr);
    dds_delete_qos(wq);
  }
  ~RosNode() { dds_delete(participant_); }
  bool ok() const { return participant_ > 0 && reader_ > 0 && writer_ > 0; }

  struct State {
    std::vector<std::string> names;
    std::vector<double> position;
    std::size_t velocities = 0, efforts = 0;
    double stamp = 0;
  };
  // the newest joint_states within `limit`
  std::optional<State> next_state(std::chrono::milliseconds limit = 10s) {
    std::optional<State> got;
    eventually([&] {
      void* loaned[1] = {};
      dds_sample_info_t info[1];
      const dds_return_t n = dds_take(reader_, loaned, info, 1, 1);
      if (n > 0 && info[0].valid_data) {
        const auto* m = static_cast<const sensor_msgs_msg_dds__JointState_*>(loaned[0]);
        State s;
        for (std::uint32_t i = 0; i < m->name._length; ++i) s.names.emplace_back(m->name._buffer[i]);
        s.position.assign(m->position._buffer, m->position._buffer + m->position._length);
        s.velocities = m->velocity._length;
        s.efforts = m->effort._length;
        s.stamp = m->header.stamp.sec + m->header.stamp.nanosec * 1e-9;
        got = s;
      }
      if (n > 0) dds_return_loan(reader_, loaned, n);
      return got.has_value();
    }, limit);
    return got;
  }
  // waits until kme-server's reader matched this writer
  bool matched() {
    return eventually([&] {
      dds_publication_matched_status_t st{};
      return dds_get_publication_matched_status(writer_, &st) == 0 && st.current_count > 0;
    }, 15s);
  }
  struct Point {
    std::vector<double> positions, velocities;
    double at = 0;
  };
  void publish(const std::vector<std::string>& joints, const std::vector<Point>& points) {
    std::vector<char*> names;
    for (const auto& j : joints) names.push_back(const_cast<char*>(j.c_str()));
    std::vector<trajectory_msgs_msg_dds__JointTrajectoryPoint_> out(points.size());
    std::vector<Point> copy = points;
    for (std::size_t p = 0; p < points.size(); ++p) {
      std::memset(&out[p], 0, sizeof out[p]);
      out[p].positions._buffer = copy[p].positions.data();
      out[p].positions._length = out[p].positions._maximum = static_cast<std::uint32_t>(copy[p].positions.size());
      out[p].velocities._buffer = copy[p].velocities.data();
      out[p].velocities._length = out[p].velocities._maximum = static_cast<std::uint32_t>(copy[p].velocities.size());
      out[p].time_from_start.sec = static_cast<std::int32_t>(std::floor(points[p].at));
      out[p].time_from_start.nanosec = static_cast<std::uint32_t>((points[p].at - std::floor(points[p].at)) * 1e9);
    }
    trajectory_msgs_msg_dds__JointTrajectory_ m{};
    m.header.frame_id = const_cast<char*>("");
    m.joint_names._buffer = names.data();
    m.joint_names._length = m.joint_names._maximum = static_cast<std::uint32_t>(names.size());
    m.points._buffer = out.data();
    m.points._length = m.points._maximum = static_cast<std::uint32_t>(out.size());
    ASSERT_EQ(dds_write(writer_, &m), 0);
  }

  // the endpoints the domain knows of (DCPSPublication / DCPSSubscription) on `topic`
  struct Endpoint {
    std::string type;
    dds_reliability_kind_t reliability = DDS_RELIABILITY_BEST_EFFORT;
    dds_durability_kind_t durability = DDS_DURABILITY_TRANSIENT;
    dds_history_kind_t history = DDS_HISTORY_KEEP_ALL;
    std::string user_data;
  };
  std::optional<Endpoint> endpoint(dds_entity_t builtin, const std::string& topic) {
    const dds_entity_t r = dds_create_reader(participant_, builtin, nullptr, nullptr);
    std::optional<Endpoint> found;
    eventually([&] {
      void* loaned[32] = {};
      dds_sample_info_t info[32];
      const dds_return_t n = dds_read(r, loaned, info, 32, 32);
      for (dds_return_t i = 0; i < n && !found; ++i) {
        const auto* e = static_cast<const dds_builtintopic_endpoint_t*>(loaned[i]);
        if (!info[i].valid_data || topic != e->topic_name) continue;
        Endpoint got;
        got.type = e->type_name;
        dds_duration_t blocking = 0;
        dds_qget_reliability(e->qos, &got.reliability, &blocking);
        dds_qget_durability(e->qos, &got.durability);
        int32_t depth = 0;
        dds_qget_history(e->qos, &got.history, &depth);
        void* data = nullptr;
        size_t size = 0;
        if (dds_qget_userdata(e->qos, &data, &size) && data) {
          got.user_data.assign(static_cast<const char*>(data), size);
          dds_free(data);
        }
        found = got;
      }
      if (n > 0) dds_return_loan(r, loaned, n);
      return found.has_value();
    }, 15s);
    dds_delete(r);
    return found;
  }
  dds_entity_t participant() const { return participant_; }

 private:
  dds_entity_t participant_ = 0, reader_ = 0, writer_ = 0;
};

struct Bridge {
  explicit Bridge(std::vector<std::string> extra, const std::string& ns = "kme")
      : domain(private_domain()), server(args(domain, ns, std::move(extra))), node(domain, "rt/" + ns + "/joint_trajectory") {
    if (!server.ok()) return;
    client.connect("127.0.0.1", server.port());
    auto hello = client.hello("dds test");
    if (hello) joints = hello->joints;
  }
  static std::vector<std::string> args(int domain, const std::string& ns, std::vector<std::string> extra) {
    std::vector<std::string> a{"--robot", "nao-rc", "--backend", "ideal", "--dds", "--domain", std::to_string(domain),
                               "--namespace", "/" + ns};
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  }
  // the first event starting with `prefix` within `limit` (others are skipped)
  std::optional<std::string> event(const std::string& prefix, std::chrono::milliseconds limit = 10s) {
    std::optional<std::string> got;
    eventually([&] {
      auto events = client.poll_events(50ms);
      if (!events) return false;
      for (const auto& m : *events) {
        const std::string line = kme::protocol::join(m.word, m.fields);
        if (line.rfind(prefix, 0) == 0 && !got) got = line;
      }
      return got.has_value();
    }, limit);
    return got;
  }
  double joint(const std::string& name) {
    auto pose = client.get_pose();
    const auto at = std::find(joints.begin(), joints.end(), name);
    return pose && at != joints.end() ? (*pose)[static_cast<std::size_t>(at - joints.begin())] : NAN;
  }
  int domain;
  kme::testing::ServerProcess server;
  RosNode node;
  kme::client::Connection client;
  std::vector<std::string> joints;
};

TEST(DdsBridge, JointStatesCarryEveryJointByNameAsARos2SubscriberReadsThem) {
  Bridge b({});
  ASSERT_TRUE(b.server.ok()) << b.server.first_line();
  ASSERT_TRUE(b.node.ok());
  ASSERT_FALSE(b.joints.empty());
  auto state = b.node.next_state();
  ASSERT_TRUE(state) << "no joint_states on domain " << b.domain;
  EXPECT_EQ(state->names, b.joints);
  ASSERT_EQ(state->position.size(), b.joints.size());
  // position only (velocity and effort empty, as the message allows)
  EXPECT_EQ(state->velocities, 0u);
  EXPECT_EQ(state->efforts, 0u);
  const double wall = std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  EXPECT_NEAR(state->stamp, wall, 5.0);
  // the measured angles: what the TCP protocol reports too (the robot rests)
  auto pose = b.client.get_pose();
  ASSERT_TRUE(pose);
  for (std::size_t j = 0; j < pose->size(); ++j) EXPECT_NEAR(state->position[j], (*pose)[j], 1e-6) << b.joints[j];
  // one per cycle: more keep coming
  auto next = b.node.next_state();
  ASSERT_TRUE(next);
  EXPECT_GT(next->stamp, state->stamp);
}

TEST(DdsBridge, EndpointsHaveRos2NamesTypesAndQos) {
  Bridge b({}, "robots/kme");
  ASSERT_TRUE(b.server.ok()) << b.server.first_line();
  auto states = b.node.endpoint(DDS_BUILTIN_TOPIC_DCPSPUBLICATION, "rt/joint_states");
  // the test's own reader is a subscription, so the publication found is the server's
  ASSERT_TRUE(states);
  EXPECT_EQ(states->type, "sensor_msgs::msg::dds_::JointState_");
  EXPECT_EQ(states->reliability, DDS_RELIABILITY_RELIABLE);
  EXPECT_EQ(states->durability, DDS_DURABILITY_VOLATILE);
  EXPECT_EQ(states->history, DDS_HISTORY_KEEP_LAST);
  EXPECT_EQ(states->user_data, "typehash=RIHS01_a13ee3a330e346c9d87b5aa18d24e11690752bd33a0350f11c5882bc9179260e;");
  auto trajectories = b.node.endpoint(DDS_BUILTIN_TOPIC_DCPSSUBSCRIPTION, "rt/robots/kme/joint_trajectory");
  ASSERT_TRUE(trajectories);
  EXPECT_EQ(trajectories->type, "trajectory_msgs::msg::dds_::JointTrajectory_");
  EXPECT_EQ(trajectories->reliability, DDS_RELIABILITY_RELIABLE);
  EXPECT_EQ(trajectories->durability, DDS_DURABILITY_VOLATILE);
  EXPECT_EQ(trajectories->user_data,
            "typehash=RIHS01_179b33eba59d676f6d967ac71fe35e7ca2f64b2f3928f4a018cec115e213796e;");
}

TEST(DdsBridge, ATrajectoryPlaysWithinTheRobotsLimitsWhenDdsMayTakeControl) {
  Bridge b({"--dds-control"});
  ASSERT_TRUE(b.server.ok()) << b.server.first_line();
  ASSERT_TRUE(b.node.matched());
  // HeadYaw beyond its limit (2.0857 rad on the Nao): reached at the limit, never past it
  b.node.publish({"HeadYaw", "HeadPitch"}, {{{0.3, 0.1}, {}, 0.5}, {{3.5, -0.2}, {}, 1.0}});
  auto played = b.event("event%dds%trajectory%2%");
  ASSERT_TRUE(played) << "the trajectory was not played";
  EXPECT_TRUE(b.event("event%control%holder%dds", 1s) || b.client.control().value() == "dds");
  EXPECT_EQ(b.client.control().value(), "dds");
  ASSERT_TRUE(eventually([&] { return std::abs(b.joint("HeadYaw") - 2.0857) < 0.01; }));
  EXPECT_NEAR(b.joint("HeadPitch"), -0.2, 0.01);
  // a client's command is refused while DDS controls; take_control takes it back
  kme::PoseValues head(b.joints.size());
  head[0] = 0.0;
  auto refused = b.client.go_to(head, 1.0);
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().code, 403);
  EXPECT_NE(refused.error().message().find("dds controls the robot"), std::string::npos) << refused.error().message();
  ASSERT_TRUE(b.client.take_control());
  b.node.publish({"HeadYaw"}, {{{0.0}, {}, 0.5}});
  auto no = b.event("event%dds%refused%");
  ASSERT_TRUE(no);
  EXPECT_NE(no->find("controls the robot"), std::string::npos) << *no;
}

TEST(DdsBridge, WithoutControlATrajectoryIsRefusedUntilAClientHandsControlOver) {
  Bridge b({});
  ASSERT_TRUE(b.server.ok()) << b.server.first_line();
  ASSERT_TRUE(b.node.matched());
  const double before = b.joint("HeadYaw");
  b.node.publish({"HeadYaw"}, {{{0.4}, {}, 0.5}});
  auto refused = b.event("event%dds%refused%");
  ASSERT_TRUE(refused);
  EXPECT_NE(refused->find("nobody handed control to dds"), std::string::npos) << *refused;
  EXPECT_NEAR(b.joint("HeadYaw"), before, 1e-9);
  // handed over: the next one plays
  auto given = b.client.request("give_control%dds");
  ASSERT_TRUE(given);
  EXPECT_EQ(kme::protocol::join(given->word, given->fields), "ok%give_control");
  EXPECT_EQ(b.client.control().value(), "dds");
  b.node.publish({"HeadYaw"}, {{{0.4}, {}, 0.5}});
  ASSERT_TRUE(b.event("event%dds%trajectory%1%"));
  ASSERT_TRUE(eventually([&] { return std::abs(b.joint("HeadYaw") - 0.4) < 0.01; }));
}

TEST(DdsBridge, ABadTrajectoryIsRefusedWithTheReasonAndNothingMoves) {
  Bridge b({"--dds-control"});
  ASSERT_TRUE(b.server.ok()) << b.server.first_line();
  ASSERT_TRUE(b.node.matched());
  const double before = b.joint("HeadYaw");
  b.node.publish({"HeadYaw", "Tail"}, {{{0.4, 0.0}, {}, 0.5}});
  auto refused = b.event("event%dds%refused%");
  ASSERT_TRUE(refused);
  EXPECT_NE(refused->find("the robot has no joint Tail"), std::string::npos) << *refused;
  b.node.publish({"HeadYaw"}, {{{NAN}, {}, 0.5}});
  refused = b.event("event%dds%refused%");
  ASSERT_TRUE(refused);
  EXPECT_NE(refused->find("not a finite number"), std::string::npos) << *refused;
  b.node.publish({"HeadYaw"}, {{{0.2}, {}, 1.0}, {{0.3}, {}, 0.5}});
  refused = b.event("event%dds%refused%");
  ASSERT_TRUE(refused);
  EXPECT_NE(refused->find("is not after the time before it"), std::string::npos) << *refused;
  // more joint names than any robot has: refused before it is read
  std::vector<std::string> many(1001, "HeadYaw");
  b.node.publish(many, {{std::vector<double>(1001, 0.0), {}, 0.5}});
  refused = b.event("event%dds%refused%");
  ASSERT_TRUE(refused);
  EXPECT_NE(refused->find("1001 joint names"), std::string::npos) << *refused;
  EXPECT_NEAR(b.joint("HeadYaw"), before, 1e-9);
  // a trajectory without points stops what runs, as joint_trajectory_controller takes one
  b.node.publish({"HeadYaw"}, {{{1.5}, {}, 20.0}});
  ASSERT_TRUE(b.event("event%dds%trajectory%1%"));
  b.node.publish({"HeadYaw"}, {});
  ASSERT_TRUE(b.event("event%dds%stopped"));
  ASSERT_TRUE(eventually([&] { auto s = b.client.status(); return s && !s->moving; }));
  EXPECT_LT(b.joint("HeadYaw"), 1.0);
}

}  // namespace
