// bench_dds: kme-server --dds seen from a ROS 2 node on this machine (loopback, a private domain),
// against baselines measured in the same run:
//   - joint_states: the loop's measurement of a cycle (the message's stamp) -> a subscriber's
//     receipt, one-way, against Cyclone DDS alone (a JointState of the same size written and taken
//     between two participants of this process) and a raw UDP datagram of the same size on loopback;
//   - a trajectory: published -> the first joint_states showing the robot move (the loop's first
//     commanded cycle of it, on the ideal backend whose joints follow their targets in the cycle).
// Every clock is this machine's wall clock (CLOCK_REALTIME), so the one-way figures need no sync.
//   bench_dds [--samples N] [--write docs/benchmarks.md]
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <dds/dds.h>
#include <dds/version.h>

#include "kme/testing/dds.hpp"
#include "report.hpp"
#include "ros2_messages.h"
#include "server/processes.hpp"

namespace {

using kme::bench::fixed;

double wall_now() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(p * static_cast<double>(v.size())))];
}

dds_qos_t* ros_qos(int depth) {
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_INFINITY);
  dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, depth);
  return q;
}

// a reader of rt/joint_states with a waitset; take() returns the message's stamp and HeadYaw
struct StateReader {
  StateReader(dds_entity_t participant, int depth) {
    const auto topic = dds_create_topic(participant, &sensor_msgs_msg_dds__JointState__desc, "rt/joint_states", nullptr, nullptr);
    dds_qos_t* q = ros_qos(depth);
    reader = dds_create_reader(participant, topic, q, nullptr);
    dds_delete_qos(q);
    waitset = dds_create_waitset(participant);
    dds_waitset_attach(waitset, dds_create_readcondition(reader, DDS_ANY_STATE), 0);
  }
  // false after `timeout_s` without a message
  bool take(double* stamp, double* received, double* first_value, double timeout_s) {
    for (;;) {
      void* loaned[1] = {};
      dds_sample_info_t info[1];
      const dds_return_t n = dds_take(reader, loaned, info, 1, 1);
      if (n > 0) {
        const bool valid = info[0].valid_data;
        if (valid) {
          *received = wall_now();
          const auto* m = static_cast<const sensor_msgs_msg_dds__JointState_*>(loaned[0]);
          *stamp = m->header.stamp.sec + m->header.stamp.nanosec * 1e-9;
          *first_value = m->position._length > 0 ? m->position._buffer[0] : NAN;
        }
        dds_return_loan(reader, loaned, n);
        if (valid) return true;
        continue;
      }
      if (dds_waitset_wait(waitset, nullptr, 0, DDS_SECS(timeout_s)) <= 0) return false;
    }
  }
  dds_entity_t reader = 0, waitset = 0;
};

// 22 joints as the Nao's joint_states carries them
std::vector<std::string> nao_names() {
  std::vector<std::string> n;
  for (int i = 0; i < 22; ++i) n.push_back("Joint" + std::to_string(i) + "Pitch");
  return n;
}

// Cyclone DDS alone: a JointState of 22 joints from one participant of this process to another
std::vector<double> dds_alone(int domain, int samples) {
  const dds_entity_t a = dds_create_participant(static_cast<dds_domainid_t>(domain), nullptr, nullptr);
  const dds_entity_t b = dds_create_participant(static_cast<dds_domainid_t>(domain), nullptr, nullptr);
  const auto topic = dds_create_topic(a, &sensor_msgs_msg_dds__JointState__desc, "rt/bench_alone", nullptr, nullptr);
  dds_qos_t* q = ros_qos(1);
  const dds_entity_t writer = dds_create_writer(a, topic, q, nullptr);
  const auto topic_b = dds_create_topic(b, &sensor_msgs_msg_dds__JointState__desc, "rt/bench_alone", nullptr, nullptr);
  const dds_entity_t reader = dds_create_reader(b, topic_b, q, nullptr);
  dds_delete_qos(q);
  const dds_entity_t ws = dds_create_waitset(b);
  dds_waitset_attach(ws, dds_create_readcondition(reader, DDS_ANY_STATE), 0);
  for (int i = 0; i < 1000; ++i) {
    dds_publication_matched_status_t st{};
    if (dds_get_publication_matched_status(writer, &st) == 0 && st.current_count > 0) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  auto names = nao_names();
  std::vector<char*> pointers;
  for (auto& n : names) pointers.push_back(n.data());
  std::vector<double> position(22, 0.1), out;
  for (int i = 0; i < samples; ++i) {
    sensor_msgs_msg_dds__JointState_ m{};
    const double t = wall_now();
    m.header.stamp.sec = static_cast<std::int32_t>(std::floor(t));
    m.header.stamp.nanosec = static_cast<std::uint32_t>((t - std::floor(t)) * 1e9);
    m.header.frame_id = const_cast<char*>("");
    m.name = {22, 22, pointers.data(), false};
    m.position = {22, 22, position.data(), false};
    dds_write(writer, &m);
    for (bool got = false; !got;) {
      void* loaned[1] = {};
      dds_sample_info_t info[1];
      const dds_return_t n = dds_take(reader, loaned, info, 1, 1);
      if (n > 0) {
        if (info[0].valid_data) {
          const auto* r = static_cast<const sensor_msgs_msg_dds__JointState_*>(loaned[0]);
          out.push_back((wall_now() - (r->header.stamp.sec + r->header.stamp.nanosec * 1e-9)) * 1e6);
          got = true;
        }
        dds_return_loan(reader, loaned, n);
      } else if (dds_waitset_wait(ws, nullptr, 0, DDS_SECS(2)) <= 0) {
        break;
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  dds_delete(a);
  dds_delete(b);
  return out;
}

// raw UDP on loopback: a datagram of a JointState's size (names and 22 doubles), one way
std::vector<double> udp_alone(int samples, std::size_t bytes) {
  const int rx = socket(AF_INET, SOCK_DGRAM, 0), tx = socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  bind(rx, reinterpret_cast<sockaddr*>(&addr), sizeof addr);
  socklen_t len = sizeof addr;
  getsockname(rx, reinterpret_cast<sockaddr*>(&addr), &len);
  std::vector<double> out;
  std::vector<char> buffer(std::max<std::size_t>(bytes, sizeof(double)));
  std::thread receiver([&] {
    std::vector<char> in(buffer.size());
    for (int i = 0; i < samples; ++i) {
      if (recv(rx, in.data(), in.size(), 0) <= 0) return;
      double sent = 0;
      std::memcpy(&sent, in.data(), sizeof sent);
      out.push_back((wall_now() - sent) * 1e6);
    }
  });
  for (int i = 0; i < samples; ++i) {
    const double t = wall_now();
    std::memcpy(buffer.data(), &t, sizeof t);
    sendto(tx, buffer.data(), buffer.size(), 0, reinterpret_cast<sockaddr*>(&addr), sizeof addr);
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  receiver.join();
  close(rx);
  close(tx);
  return out;
}

void publish_head_yaw(dds_entity_t writer, double value) {
  char name[] = "HeadYaw";
  char* names[] = {name};
  double position[] = {value};
  trajectory_msgs_msg_dds__JointTrajectoryPoint_ point{};
  point.positions = {1, 1, position, false};
  point.time_from_start = {0, 300000000u};
  trajectory_msgs_msg_dds__JointTrajectory_ m{};
  m.header.frame_id = const_cast<char*>("");
  m.joint_names = {1, 1, names, false};
  m.points = {1, 1, &point, false};
  dds_write(writer, &m);
}

}  // namespace

int main(int argc, char** argv) {
  int samples = 2000;
  std::string write;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--samples" && i + 1 < argc) samples = std::max(100, std::atoi(argv[++i]));
    else if (a == "--write" && i + 1 < argc) write = argv[++i];
    else {
      std::fprintf(stderr, "usage: bench_dds [--samples N] [--write PATH]\n");
      return 2;
    }
  }
  // loopback only, no multicast, a domain of its own
  kme::testing::dds_on_loopback_only();
  const int domain = kme::testing::private_dds_domain();
  const std::string load_before = kme::bench::load_average();
  kme::bench::ServerProcess server(KME_SERVER_BINARY, {"--robot", "nao-rc", "--backend", "ideal", "--dds", "--domain",
                                                       std::to_string(domain), "--dds-control"});
  const dds_entity_t participant = dds_create_participant(static_cast<dds_domainid_t>(domain), nullptr, nullptr);
  StateReader states(participant, 1);

  // joint_states: measured -> received
  std::vector<double> kme_us;
  double stamp = 0, received = 0, yaw = 0;
  if (!states.take(&stamp, &received, &yaw, 15)) kme::bench::die("bench_dds: no joint_states from kme-server");
  while (static_cast<int>(kme_us.size()) < samples) {
    if (!states.take(&stamp, &received, &yaw, 5)) kme::bench::die("bench_dds: joint_states stopped");
    kme_us.push_back((received - stamp) * 1e6);
  }

  // a trajectory: published -> the first joint_states that shows HeadYaw moving
  const auto topic = dds_create_topic(participant, &trajectory_msgs_msg_dds__JointTrajectory__desc,
                                      "rt/kme/joint_trajectory", nullptr, nullptr);
  dds_qos_t* wq = ros_qos(10);
  const dds_entity_t writer = dds_create_writer(participant, topic, wq, nullptr);
  dds_delete_qos(wq);
  for (int i = 0; i < 1000; ++i) {
    dds_publication_matched_status_t st{};
    if (dds_get_publication_matched_status(writer, &st) == 0 && st.current_count > 0) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::vector<double> trajectory_ms;
  const int moves = 40;
  for (int i = 0; i < moves; ++i) {
    // at rest first: the newest HeadYaw
    double rest = 0;
    for (double until = wall_now() + 0.6; wall_now() < until;)
      if (!states.take(&stamp, &received, &rest, 1)) kme::bench::die("bench_dds: joint_states stopped");
    const double sent = wall_now();
    publish_head_yaw(writer, i % 2 == 0 ? 0.3 : -0.3);
    for (double until = sent + 2; wall_now() < until;) {
      if (!states.take(&stamp, &received, &yaw, 1)) break;
      if (std::abs(yaw - rest) > 1e-9) {
        trajectory_ms.push_back((stamp - sent) * 1e3);
        break;
      }
    }
  }
  dds_delete(participant);
  server.stop();

  // the baselines, in the same run, at the same size
  const std::vector<double> alone_us = dds_alone(domain, samples);
  const std::size_t bytes = 22 * (sizeof(double) + 16) + 64;
  const std::vector<double> udp_us = udp_alone(samples, bytes);

  std::ostringstream out;
  out << "## ROS 2 over DDS (`bench/bench_dds.cpp`)\n\n"
      << "kme-server `--backend ideal --dds --dds-control` (nao-rc, 22 joints, 100 Hz) and a ROS 2 node's end in "
         "this process (Cyclone DDS " << DDS_VERSION << ", loopback only, a private domain). One way, on this "
         "machine's wall clock. joint_states: from kme-server's publish (the stamp: the wall clock when the network "
         "thread publishes a cycle, less the loop time since that cycle for older ones of its batch) to the "
         "subscriber taking it. Baselines in the same run: Cyclone DDS alone (a JointState of 22 joints between two "
         "participants of one process, which Cyclone delivers without the network: the floor), and a raw UDP "
         "datagram of the same size ("
      << bytes << " bytes) on loopback, each sent every 2 ms.\n\n"
      << "- date: " << kme::bench::today_utc(true) << "\n"
      << "- machine: " << std::thread::hardware_concurrency() << " cores, " << kme::bench::cpu_model()
      << "; load average " << load_before << " at the start, " << kme::bench::load_average() << " at the end\n"
      << "- build: " << kme::bench::compiler() << ", " << kme::bench::build_config() << "\n"
      << "- command: `build/bin/bench_dds --samples " << samples << " --write docs/benchmarks.md`\n\n"
      << "| path | samples | median | p99 |\n|---|---:|---:|---:|\n"
      << "| kme-server joint_states: published -> received | " << kme_us.size() << " | " << fixed(kme::bench::median(kme_us) / 1000, 3)
      << " ms | " << fixed(percentile(kme_us, 0.99) / 1000, 3) << " ms |\n"
      << "| Cyclone DDS alone: written -> taken | " << alone_us.size() << " | " << fixed(kme::bench::median(alone_us), 1)
      << " µs | " << fixed(percentile(alone_us, 0.99), 1) << " µs |\n"
      << "| raw UDP on loopback: sent -> received | " << udp_us.size() << " | " << fixed(kme::bench::median(udp_us), 1)
      << " µs | " << fixed(percentile(udp_us, 0.99), 1) << " µs |\n"
      << "| a JointTrajectory: published -> first joint_states of the move | " << trajectory_ms.size() << " of " << moves
      << " | " << fixed(kme::bench::median(trajectory_ms), 3) << " ms | " << fixed(percentile(trajectory_ms, 0.99), 3)
      << " ms |\n\n"
      << "The trajectory's figure is the stamp of the first joint_states whose HeadYaw moved, minus the moment it "
         "was published: the DDS delivery, the network thread's tick that takes it (every 10 ms), the loop cycle "
         "that first commands it and the cycle that measures it (not broken down further). The stamp of a cycle "
         "is not when the loop measured it but when it was published (up to a tick later): a ROS 2 node that "
         "needs the measurement time to better than 10 ms cannot take it from this stamp.\n";
  std::fputs(out.str().c_str(), stdout);
  return kme::bench::publish_section("bench_dds", write, "dds", out.str()) ? 0 : 1;
}
