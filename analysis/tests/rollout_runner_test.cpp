// The rollout runner seam (rollout_runner.hpp): results by index whatever the threads, the bytes
// between processes read back exactly, fingerprints tell batches apart, and the MPI launch is seen
// from the environment. The MPI runner itself runs under mpirun in cli/tests/cli_mpi_test.cpp.
#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "kme/analysis/rollout_runner.hpp"

namespace {

using namespace kme::analysis;

RolloutResult made(std::size_t i) {
  RolloutResult r;
  r.success = i % 2 == 0;
  r.fell = i % 3 == 0;
  r.completed = i % 5 != 0;
  r.fall_pose = static_cast<int>(i) - 2;
  r.fall_time = 0.1 * static_cast<double>(i);
  r.stood_up_time = i % 4 ? -1.0 : std::nextafter(1.0, 2.0);
  r.height = 1.0 / 3.0;
  r.torque = std::numeric_limits<double>::denorm_min();
  r.end_error = -0.0;
  r.verdict = "trial " + std::to_string(i) + (i % 2 ? "" : std::string("\n\0x", 3));
  r.error = i == 7 ? "boom" : "";
  return r;
}

TEST(RolloutRunner, ThreadsGiveResultsByIndex) {
  std::vector<RolloutResult> one, three;
  ThreadRunner a(1), b(3);
  EXPECT_EQ(a.threads(), 1);
  EXPECT_EQ(b.threads(), 3);
  EXPECT_EQ(b.processes(), 1);
  EXPECT_TRUE(b.root());
  EXPECT_EQ(a.run(23, 0, made, one), "");
  EXPECT_EQ(b.run(23, 0, made, three), "");
  ASSERT_EQ(one.size(), 23u);
  EXPECT_EQ(one, three);
  for (std::size_t i = 0; i < one.size(); ++i) EXPECT_EQ(one[i], made(i)) << i;
  EXPECT_EQ(b.run(0, 0, made, three), "");
  EXPECT_TRUE(three.empty());
  EXPECT_GE(ThreadRunner(0).threads(), 1);  // every core
  EXPECT_GE(usable_cores(), 1);
}

TEST(RolloutRunner, RunIndicesStopsBeforeTheNext) {
  std::vector<RolloutResult> results(10);
  std::vector<std::size_t> done;
  run_indices({9, 3, 5}, 1, made, results, [&](std::size_t i) { done.push_back(i); }, [&] { return done.size() >= 2; });
  EXPECT_EQ(done, (std::vector<std::size_t>{9, 3}));
  EXPECT_EQ(results[9], made(9));
  EXPECT_EQ(results[5], RolloutResult{});
}

TEST(RolloutRunner, BytesReadBackExactly) {
  std::string bytes;
  for (std::size_t i : {4u, 0u, 7u, 1000000u}) pack_result(bytes, i, made(i));
  std::vector<std::size_t> order;
  EXPECT_TRUE(unpack_results(bytes, [&](std::size_t i, RolloutResult&& r) {
    order.push_back(i);
    EXPECT_EQ(r, made(i)) << i;
    EXPECT_TRUE(std::signbit(r.end_error));  // bit for bit, -0 included
  }));
  EXPECT_EQ(order, (std::vector<std::size_t>{4, 0, 7, 1000000}));
  EXPECT_TRUE(unpack_results("", [](std::size_t, RolloutResult&&) { ADD_FAILURE(); }));
  // cut short: the records before the cut, then false
  int read = 0;
  EXPECT_FALSE(unpack_results(std::string_view(bytes).substr(0, bytes.size() - 1), [&](std::size_t, RolloutResult&&) { ++read; }));
  EXPECT_EQ(read, 3);
}

TEST(RolloutRunner, FingerprintsTellBatchesApart) {
  kme::Motion a;
  a.joints = {"x"};
  a.poses.resize(1);
  a.poses[0].time = 0.5;
  a.poses[0].values = {0.25};
  kme::Motion b = a;
  EXPECT_EQ(fingerprint_motion(a), fingerprint_motion(b));
  b.poses[0].values[0] = std::nextafter(0.25, 1.0);
  EXPECT_NE(fingerprint_motion(a), fingerprint_motion(b));
  b = a;
  b.poses[0].values[0].reset();
  EXPECT_NE(fingerprint_motion(a), fingerprint_motion(b));
  const std::uint64_t one = 1, two = 2;
  EXPECT_NE(fingerprint_bytes(&one, sizeof one), fingerprint_bytes(&two, sizeof two));
}

TEST(RolloutRunner, MpiLaunchFromTheEnvironment) {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "SLURM_STEP_NUM_TASKS"})
    if (std::getenv(v)) GTEST_SKIP() << "this test runs under an MPI launcher (" << v << " is set)";
  EXPECT_EQ(mpi_launch_size(), 0);
  setenv("OMPI_COMM_WORLD_SIZE", "3", 1);
  EXPECT_EQ(mpi_launch_size(), 3);
  unsetenv("OMPI_COMM_WORLD_SIZE");
  setenv("PMIX_RANK", "0", 1);
  EXPECT_EQ(mpi_launch_size(), 1);
  setenv("SLURM_STEP_NUM_TASKS", "64", 1);
  EXPECT_EQ(mpi_launch_size(), 64);
  unsetenv("PMIX_RANK");
  unsetenv("SLURM_STEP_NUM_TASKS");
  EXPECT_EQ(mpi_launch_size(), 0);
}

}  // namespace
