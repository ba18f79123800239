// kme record against the real kme-server on the MuJoCo Nao: the left arm limp for a second (gravity
// moves it), the motion and the samples written, stiffness back as it was; the errors a user sees,
// each before anything moves.
#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "kme/client/client.hpp"
#include "kme/testing/kme_cli_test.hpp"
#include "kme/testing/server_process.hpp"

namespace {

using kme::testing::ServerProcess;
using namespace std::chrono_literals;

class CliRecord : public kme::testing::KmeCliTest {
 protected:
  kme::testing::ProgramRun kme(std::vector<std::string> args, const ServerProcess& server) const {
    args.push_back("--server");
    args.push_back("127.0.0.1:" + std::to_string(server.port()));
    return KmeCliTest::kme(args);
  }
  static std::vector<double> stiffness(const ServerProcess& server) {
    kme::client::Connection c;
    if (!c.connect("127.0.0.1", server.port(), 5s) || !c.hello("cli_record_test")) return {};
    auto s = c.get_stiffness();
    return s ? *s : std::vector<double>{};
  }
};

TEST_F(CliRecord, RecordsTheLimpArmAndGivesItsStiffnessBack) {
  ServerProcess server({"--backend", "sim"});
  ASSERT_TRUE(server.ok()) << server.first_line();
  const auto before = stiffness(server);
  ASSERT_EQ(before.size(), 22u);
  const std::string out = path("arm.kmotion"), raw = path("arm.csv");
  auto run = kme({"record", out, "--chains", "LArm", "--duration", "1", "--raw", raw}, server);
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_NE(run.err.find("recording LShoulderPitch, LShoulderRoll, LElbowYaw, LElbowRoll at 50 Hz"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("(0 dropped"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("keyframes within 0.01 rad"), std::string::npos) << run.err;
  // the motion reads back for the robot, with only the arm set
  auto info = KmeCliTest::kme({"info", out});
  ASSERT_EQ(info.code, 0) << info.err;
  EXPECT_NE(info.out.find("robot:     nao-rc"), std::string::npos) << info.out;
  // the samples: a header and about 50 rows (1 s at 50 Hz)
  const std::string csv = kme::testing::slurp(raw);
  EXPECT_EQ(csv.rfind("time,LShoulderPitch,LShoulderRoll,LElbowYaw,LElbowRoll\n", 0), 0u) << csv.substr(0, 80);
  const auto rows = std::count(csv.begin(), csv.end(), '\n') - 1;
  EXPECT_GE(rows, 30);
  EXPECT_LE(rows, 52);
  // the server ramps the arm's stiffness back over 0.5 s of its clock
  std::vector<double> after;
  for (int k = 0; k < 250 && after != before; ++k) {
    std::this_thread::sleep_for(20ms);
    after = stiffness(server);
  }
  EXPECT_EQ(after, before);
}

TEST_F(CliRecord, BadRequestsFailBeforeAnythingMoves) {
  ServerProcess server({"--backend", "sim"});
  ASSERT_TRUE(server.ok()) << server.first_line();
  const auto before = stiffness(server);
  auto run = kme({"record", path("a.kmotion"), "--chains", "LArmm"}, server);
  EXPECT_EQ(run.code, 2);
  EXPECT_NE(run.err.find("has no chain 'LArmm' (its chains: Head, LArm"), std::string::npos) << run.err;
  run = kme({"record", path("a.kmotion")}, server);
  EXPECT_EQ(run.code, 2);
  EXPECT_NE(run.err.find("say what to record"), std::string::npos) << run.err;
  run = kme({"record", path("a.foo"), "--chains", "LArm"}, server);
  EXPECT_EQ(run.code, 1);
  EXPECT_NE(run.err.find("unknown motion file type"), std::string::npos) << run.err;
  EXPECT_EQ(stiffness(server), before);
}

}  // namespace
