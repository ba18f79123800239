// kme sim against the real kme-server on the MuJoCo Nao: lying down, standing up, pause and pace,
// a hand on a limp arm, and the errors a user sees.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "kme/client/client.hpp"
#include "kme/testing/kme_cli_test.hpp"
#include "kme/testing/server_process.hpp"
#include "kme/testing/server_waits.hpp"

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using kme::testing::ServerProcess;

class CliSim : public kme::testing::KmeCliTest {
 protected:
  // kme with these arguments and --server for this server
  kme::testing::ProgramRun kme(std::vector<std::string> args, const ServerProcess& server) const {
    args.push_back("--server");
    args.push_back("127.0.0.1:" + std::to_string(server.port()));
    return KmeCliTest::kme(args);
  }
  json status(const ServerProcess& server) const {
    auto run = kme({"sim", "status", "--json"}, server);
    EXPECT_EQ(run.code, 0) << run.err;
    return json::parse(run.out, nullptr, false);
  }
};

// waits until pred(status) holds (the loop applies a command at its next cycle)
template <class Pred>
bool eventually(Pred pred, int timeout_ms = 5000) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  while (std::chrono::steady_clock::now() < until) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return pred();
}

TEST_F(CliSim, LaysTheRobotDownAndStandsItUp) {
  ServerProcess server({"--backend", "sim"});
  ASSERT_TRUE(server.ok()) << server.first_line();
  json s = status(server);
  EXPECT_EQ(s["backend"], "sim");
  EXPECT_EQ(s["fallen"], false);
  EXPECT_EQ(s["falls"], 0);
  for (const char* how : {"face-up", "face-down", "side-left", "side-right"}) {
    auto run = kme({"sim", "lay", how}, server);
    ASSERT_EQ(run.code, 0) << run.err;
    EXPECT_TRUE(eventually([&] { return status(server)["fallen"] == true; })) << how;
    EXPECT_EQ(status(server)["falls"], 0) << "lying down on request is no fall";
  }
  auto run = kme({"sim", "reset"}, server);
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_TRUE(eventually([&] { return status(server)["fallen"] == false; }));
  run = kme({"sim", "status"}, server);
  EXPECT_NE(run.out.find("fallen       no"), std::string::npos) << run.out;
}

TEST_F(CliSim, PausesResumesAndSetsThePace) {
  ServerProcess server({"--backend", "sim"});
  ASSERT_TRUE(server.ok()) << server.first_line();
  ASSERT_EQ(kme({"sim", "pause"}, server).code, 0);
  ASSERT_TRUE(eventually([&] { return status(server)["paused"] == true; }));
  const double t0 = status(server)["time"];
  // a clock that stands still is no event to wait for: a window it must not move in, counted in
  // the loop's cycles (they run on while paused, 20 are 0.2 s at 100 Hz), so a loaded machine cannot make it empty
  kme::client::Connection watcher;
  ASSERT_TRUE(watcher.connect("127.0.0.1", server.port()));
  ASSERT_TRUE(watcher.hello("watcher"));
  ASSERT_TRUE(kme::testing::loop_cycles_pass(watcher, 20));
  EXPECT_EQ(status(server)["time"], t0);
  EXPECT_NE(kme({"sim", "status"}, server).out.find("(paused)"), std::string::npos);
  ASSERT_EQ(kme({"sim", "time-factor", "0.25"}, server).code, 0);
  ASSERT_EQ(kme({"sim", "resume"}, server).code, 0);
  EXPECT_TRUE(eventually([&] {
    json j = status(server);
    return j["paused"] == false && j["time_factor"] == 0.25 && j["time"].get<double>() > t0;
  }));
  auto run = kme({"sim", "time-factor", "0"}, server);
  EXPECT_EQ(run.code, 2);
  EXPECT_NE(run.err.find("must be > 0 and at most 100"), std::string::npos) << run.err;
}

TEST_F(CliSim, AHandMovesALimpArm) {
  ServerProcess server({"--backend", "sim", "--time-factor", "0"});
  ASSERT_TRUE(server.ok()) << server.first_line();
  kme::client::Connection c;
  ASSERT_TRUE(c.connect("127.0.0.1", server.port()));
  auto hello = c.hello("observer");
  ASSERT_TRUE(hello);
  std::size_t joint = 0;
  while (joint < hello->joints.size() && hello->joints[joint] != "LShoulderRoll") ++joint;
  ASSERT_LT(joint, hello->joints.size());
  ASSERT_EQ(kme({"stiffness", "off", "--chain", "LArm"}, server).code, 0);
  const double before = c.get_pose().value()[joint];
  auto run = kme({"sim", "hand", "LShoulderRoll", "1.0"}, server);
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_TRUE(eventually([&] { return std::fabs(c.get_pose().value()[joint] - 1.0) < 0.25; }, 20000))
      << before << " -> " << c.get_pose().value()[joint];
  EXPECT_EQ(kme({"sim", "release"}, server).code, 0);
  run = kme({"sim", "hand", "NoSuchJoint", "1"}, server);
  EXPECT_EQ(run.code, 1);
  EXPECT_NE(run.err.find("unknown joint 'NoSuchJoint'"), std::string::npos) << run.err;
}

TEST_F(CliSim, TheIdealBackendSaysWhatItCannotDo) {
  ServerProcess server({"--backend", "ideal"});
  ASSERT_TRUE(server.ok()) << server.first_line();
  auto run = kme({"sim", "lay", "face-up"}, server);
  EXPECT_EQ(run.code, 1);
  EXPECT_NE(run.err.find("needs the sim backend"), std::string::npos) << run.err;
  EXPECT_EQ(kme({"sim", "pause"}, server).code, 0);  // simulated time all the same
  EXPECT_EQ(status(server).count("fallen"), 0u);
  run = kme({"sim", "lay", "sideways"}, server);
  EXPECT_EQ(run.code, 2);
}

}  // namespace
