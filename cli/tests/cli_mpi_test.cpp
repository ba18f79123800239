// kme robust and kme refine under mpirun (Open MPI): the JSON report and OUT are the same byte for
// byte on 1, 2 and 3 processes as without mpirun, only rank 0 prints, and a lost rank ends the job
// with an error naming it instead of a hang: killed (mpirun names it) or stopped (kme names it after
// --mpi-timeout). Skipped, saying why, when mpirun was not found at configure time.
#include <dirent.h>
#include <signal.h>
#include <unistd.h>

#include <fstream>
#include <sstream>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "kme/testing/kme_cli_test.hpp"

#ifndef KME_MPIRUN
#define KME_MPIRUN ""
#endif

namespace {

using json = nlohmann::json;
using ::testing::HasSubstr;
using kme::testing::ProgramRun;

const auto& kRest = kme::testing::nao_rc_rest();
const auto rest_with = kme::testing::nao_rc_rest_with;

class CliMpi : public kme::testing::KmeCliTest {
 protected:
  void SetUp() override {
    if (std::string(KME_MPIRUN).empty()) GTEST_SKIP() << "mpirun was not found at configure time (Debian: openmpi-bin)";
#ifndef KME_HAVE_MPI
    GTEST_SKIP() << "this kme was built without Open MPI (KME_WITH_MPI off or libopenmpi-dev missing)";
#endif
    KmeCliTest::SetUp();
    // Open MPI keeps allocations until exit that LeakSanitizer reports as leaks of the ranks (ASan
    // builds, tools/test.sh --sanitize): not kme's. The ranks inherit this; every other ASan and
    // UBSan check stays on, and kme's own leaks are checked by every other test
    const char* asan = std::getenv("ASAN_OPTIONS");
    ::setenv("ASAN_OPTIONS", ((asan && *asan ? std::string(asan) + ":" : std::string()) + "detect_leaks=0").c_str(), 1);
  }

  // mpirun -np n kme args..., started (stdout and stderr into tag.out, tag.err)
  pid_t start_mpi(int n, const std::vector<std::string>& args, const std::string& tag) const {
    std::vector<std::string> all = {"--oversubscribe"};
    if (::geteuid() == 0) all.push_back("--allow-run-as-root");  // CI runs as root
    all.insert(all.end(), {"-np", std::to_string(n), KME_EXE});
    all.insert(all.end(), args.begin(), args.end());
    std::string error;
    const pid_t pid = kme::testing::spawn_program(KME_MPIRUN, all, dir_, tag, &error);
    if (pid < 0) ADD_FAILURE() << error;
    return pid;
  }
  ProgramRun mpi(int n, const std::vector<std::string>& args, const std::string& tag) const {
    return finish(start_mpi(n, args, tag), tag, std::chrono::seconds(120));
  }

  // waits up to `limit` for `text` in tag.err
  bool wait_for_err(const std::string& tag, const std::string& text, std::chrono::seconds limit) const {
    const auto end = std::chrono::steady_clock::now() + limit;
    while (std::chrono::steady_clock::now() < end) {
      if (kme::testing::slurp(dir_ / (tag + ".err")).find(text) != std::string::npos) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return false;
  }

  // the pid of the kme process that is rank `rank` of this test's job (its command line names this
  // test's directory), or -1
  pid_t rank_pid(int rank) const {
    const std::string want = "OMPI_COMM_WORLD_RANK=" + std::to_string(rank);
    DIR* proc = opendir("/proc");
    pid_t found = -1;
    while (dirent* e = proc ? readdir(proc) : nullptr) {
      const std::string pid = e->d_name;
      if (pid.find_first_not_of("0123456789") != std::string::npos) continue;
      const std::string cmdline = kme::testing::slurp("/proc/" + pid + "/cmdline");
      if (cmdline.find(dir_.string()) == std::string::npos || cmdline.find("mpirun") != std::string::npos) continue;
      std::string environ = kme::testing::slurp("/proc/" + pid + "/environ");
      for (auto& c : environ)
        if (c == '\0') c = '\n';
      if (("\n" + environ).find("\n" + want + "\n") != std::string::npos) found = static_cast<pid_t>(std::stoi(pid));
    }
    if (proc) closedir(proc);
    return found;
  }

  std::string read(const std::string& file) const { return kme::testing::slurp(path(file)); }

  std::string wave() const {
    return motion("wave.kmotion", {{0.5, kRest}, {0.6, rest_with({{"RShoulderPitch", -0.5}, {"RShoulderRoll", -0.5}})}, {0.6, kRest}});
  }
  std::vector<std::string> refine_args(const std::string& out, const std::string& budget) const {
    const auto arms = rest_with({{"LShoulderRoll", 0.5}, {"RShoulderRoll", -0.5}});
    const auto seed = motion("arms.kmotion", {{0.3, kRest}, {0.5, arms}, {0.5, kRest}});
    return {"refine", seed, out, "--goal", "end-pose", "--budget", budget, "--trials-per-candidate", "3",
            "--settle", "0.2", "--vary", "joints,time", "--joints", "LShoulderRoll,RShoulderRoll", "--seed", "3", "--json"};
  }
};

TEST_F(CliMpi, RobustJsonIsTheSameOnOneTwoAndThreeRanks) {
  const std::vector<std::string> args = {"robust", "--json", "--trials", "7", "--seed", "11", "--settle", "0.3", wave()};
  const ProgramRun plain = kme(args);
  ASSERT_EQ(plain.code, 0) << plain.err << plain.out;
  for (int n : {1, 2, 3}) {
    const ProgramRun r = mpi(n, args, "np" + std::to_string(n));
    ASSERT_EQ(r.code, 0) << n << " ranks: " << r.err << r.out;
    EXPECT_EQ(r.out, plain.out) << n << " ranks";  // byte for byte, printed once
  }
  EXPECT_EQ(parse(plain.out)["trials"], 7);
  // the text report says how it ran, once
  const ProgramRun text = mpi(2, {"robust", "--trials", "4", "--settle", "0.3", "--jobs", "1", wave()}, "text");
  ASSERT_EQ(text.code, 0) << text.err;
  EXPECT_THAT(text.out, HasSubstr("on 2 processes x 1 thread\n"));
  EXPECT_EQ(text.out.find("randomized trials"), text.out.rfind("randomized trials"));
}

TEST_F(CliMpi, RefineOutIsTheSameOnOneTwoAndThreeRanks) {
  const ProgramRun plain = kme(refine_args(path("plain.kmotion"), "60"));
  ASSERT_EQ(plain.code, 0) << plain.err << plain.out;
  json expected = parse(plain.out);
  ASSERT_GE(expected["generations"].get<int>(), 2);
  for (auto* key : {"wall", "jobs", "processes", "out"}) expected.erase(key);
  for (int n : {1, 2, 3}) {
    const std::string tag = "np" + std::to_string(n), out = tag + ".kmotion";
    const ProgramRun r = mpi(n, refine_args(path(out), "60"), tag);
    ASSERT_EQ(r.code, 0) << n << " ranks: " << r.err << r.out;
    EXPECT_EQ(read(out), read("plain.kmotion")) << n << " ranks";  // byte for byte
    json doc = parse(r.out);  // one JSON document: only rank 0 printed
    EXPECT_EQ(doc["processes"], n);
    for (auto* key : {"wall", "jobs", "processes", "out"}) doc.erase(key);
    EXPECT_EQ(doc, expected) << n << " ranks";
    // progress once per generation
    const std::string first = "kme refine: generation 1:";
    EXPECT_NE(r.err.find(first), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find(first), r.err.rfind(first)) << r.err;
  }
}

TEST_F(CliMpi, AKilledRankEndsTheJobNamingIt) {
  const pid_t job = start_mpi(2, refine_args(path("out.kmotion"), "100000"), "killed");
  ASSERT_TRUE(wait_for_err("killed", "generation 1:", std::chrono::seconds(60)));
  const pid_t victim = rank_pid(1);
  ASSERT_GT(victim, 0);
  ::kill(victim, SIGKILL);
  const ProgramRun r = finish(job, "killed", std::chrono::seconds(60));
  EXPECT_FALSE(r.timed_out);
  EXPECT_NE(r.code, 0);
  EXPECT_THAT(r.err, HasSubstr("rank 1"));  // mpirun: "process rank 1 with PID ... exited on signal 9"
  EXPECT_FALSE(std::ifstream(path("out.kmotion")).good());
}

TEST_F(CliMpi, AStoppedRankIsLostAfterTheTimeout) {
  auto args = refine_args(path("out.kmotion"), "100000");
  args.insert(args.end(), {"--mpi-timeout", "2"});
  const pid_t job = start_mpi(2, args, "stopped");
  ASSERT_TRUE(wait_for_err("stopped", "generation 1:", std::chrono::seconds(60)));
  const pid_t victim = rank_pid(1);
  ASSERT_GT(victim, 0);
  ::kill(victim, SIGSTOP);  // alive but silent: mpirun cannot tell
  const ProgramRun r = finish(job, "stopped", std::chrono::seconds(60));
  ::kill(victim, SIGKILL);  // if mpirun left it
  EXPECT_FALSE(r.timed_out);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_THAT(r.err, HasSubstr("not refined: not simulated: rank 1 (host "));
  EXPECT_THAT(r.err, HasSubstr("sent no rollout result for 2 s"));
  EXPECT_FALSE(std::ifstream(path("out.kmotion")).good());
}

}  // namespace
