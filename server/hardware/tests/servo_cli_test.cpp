// kme servo scan | set-id | set-baud | torque against the servo bus emulator.
#include <gtest/gtest.h>

#include <sstream>

#include "emu_process.hpp"

namespace kme::hwtest {
namespace {

kme::testing::ProgramRun kme(const fs::path& dir, std::vector<std::string> args) {
  const pid_t pid = kme::testing::spawn_program(KME_CLI_BINARY, args, dir, "kme", nullptr);
  return kme::testing::finish_program(pid, dir, "kme", std::chrono::seconds(60));
}

int lines_with(const std::string& text, const std::string& what) {
  std::istringstream in(text);
  std::string line;
  int n = 0;
  while (std::getline(in, line)) n += line.find(what) != std::string::npos;
  return n;
}

TEST(ServoCli, ScanListsIdsModelsFirmwareAndPositions) {
  ScratchDir dir;
  EmuProcess emu({"servo", "--protocol", "2", "--robot", "op3"}, dir.path);
  ASSERT_TRUE(emu.ok()) << emu.stop();
  auto r = kme(dir.path, {"servo", "scan", "--port", emu.device(), "--protocol", "2", "--baud", "1000000"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out.rfind("PROTOCOL", 0), 0u) << r.out;
  EXPECT_EQ(lines_with(r.out, "Dynamixel 2.0   1000000"), 20) << r.out;
  EXPECT_EQ(lines_with(r.out, "XM430-W350"), 20) << r.out;
  EXPECT_NE(r.out.find("   20  XM430-W350         45      2048      0.0"), std::string::npos) << r.out;
  // JSON, with the other protocols tried too (nothing else answers)
  r = kme(dir.path, {"servo", "scan", "--port", emu.device(), "--ids", "1-3", "--timeout-ms", "50", "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(lines_with(r.out, "\"model\": \"XM430-W350\""), 3) << r.out;
  EXPECT_EQ(lines_with(r.out, "\"model_number\": 1020"), 3) << r.out;
}

TEST(ServoCli, ScanOfAProtocol1AndAFeetechBus) {
  ScratchDir dir;
  EmuProcess bioloid({"servo", "--protocol", "1", "--robot", "bioloid-a"}, dir.path);
  ASSERT_TRUE(bioloid.ok()) << bioloid.stop();
  auto r = kme(dir.path, {"servo", "scan", "--port", bioloid.device(), "--ids", "1-18", "--timeout-ms", "50",
                          "--baud", "1000000"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(lines_with(r.out, "Dynamixel 1.0   1000000"), 18) << r.out;
  EXPECT_EQ(lines_with(r.out, "AX-12A"), 18) << r.out;
  EXPECT_EQ(lines_with(r.out, "Feetech"), 0) << r.out;  // the same framing, but no Feetech model
  EXPECT_NE(r.out.find("      512      0.0"), std::string::npos) << r.out;
  bioloid.stop();
  EmuProcess so({"servo", "--protocol", "feetech", "--robot", "so101"}, dir.path);
  ASSERT_TRUE(so.ok()) << so.stop();
  r = kme(dir.path, {"servo", "scan", "--port", so.device(), "--ids", "0-8", "--timeout-ms", "50", "--baud", "1000000"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(lines_with(r.out, "Feetech STS     1000000"), 6) << r.out;
  EXPECT_EQ(lines_with(r.out, "Dynamixel"), 0) << r.out;
}

TEST(ServoCli, AnEchoingAdapterIsSaidSoNotTakenForServosOrBadWiring) {
  // a half-duplex adapter without echo cancellation hands back every request; with Dynamixel 1.0
  // and Feetech framing, an echoed request reads like a status packet
  ScratchDir dir;
  {
    EmuProcess so({"servo", "--protocol", "feetech", "--robot", "so101", "--echo"}, dir.path);
    ASSERT_TRUE(so.ok()) << so.stop();
    auto r = kme(dir.path, {"servo", "scan", "--port", so.device(), "--ids", "0-8", "--timeout-ms", "50", "--baud",
                            "1000000", "--protocol", "feetech"});
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(lines_with(r.out, "Feetech STS     1000000"), 6) << r.out;
    EXPECT_NE(r.out.find("STS3215"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("      2048      0.0"), std::string::npos) << r.out;
    EXPECT_NE(r.err.find("note: the adapter echoes what it sends"), std::string::npos) << r.err;
  }
  // servos unpowered: only the echo comes back. The port and the adapter work; the servos are silent
  std::vector<std::string> args = {"servo", "--protocol", "feetech", "--robot", "so101", "--echo"};
  for (int id = 1; id <= 6; ++id) args.insert(args.end(), {"--fault", std::to_string(id) + ":missing"});
  EmuProcess silent(args, dir.path);
  ASSERT_TRUE(silent.ok()) << silent.stop();
  auto r = kme(dir.path, {"servo", "scan", "--port", silent.device(), "--ids", "0-8", "--timeout-ms", "30", "--baud",
                          "1000000", "--protocol", "feetech"});
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.err.find("the adapter echoed"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("so the port and the adapter work: check the servos' power"), std::string::npos) << r.err;
}

TEST(ServoCli, NobodyAtThatBaudRateSaysWhatWasTried) {
  ScratchDir dir;
  EmuProcess emu({"servo", "--protocol", "2", "--robot", "op3"}, dir.path);
  ASSERT_TRUE(emu.ok()) << emu.stop();
  auto r = kme(dir.path, {"servo", "scan", "--port", emu.device(), "--protocol", "2", "--baud", "115200"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("no servo answered on " + emu.device() + " (2 at 115200 baud)"), std::string::npos) << r.err;
  r = kme(dir.path, {"servo", "scan", "--port", "/nonexistent/ttyUSB7"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("cannot open serial port /nonexistent/ttyUSB7"), std::string::npos) << r.err;
}

// the wait for each answer in the commands that change a servo: the emulator is another process,
// which a loaded machine may not run within the default 20 ms (an answer that never comes still
// fails as fast as this)
constexpr const char* kPatient = "200";

TEST(ServoCli, SetIdSetBaudAndTorque) {
  ScratchDir dir;
  const fs::path state = dir.path / "state";
  EmuProcess emu({"servo", "--protocol", "2", "--robot", "op3", "--state", state.string()}, dir.path);
  ASSERT_TRUE(emu.ok()) << emu.stop();
  const std::string port = emu.device();
  auto r = kme(dir.path, {"servo", "set-id", "--port", port, "--timeout-ms", kPatient, "3", "30"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "servo 3 (XM430-W350) is now id 30\n");
  r = kme(dir.path, {"servo", "set-id", "--port", port, "--timeout-ms", kPatient, "4", "30"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("id 30 is taken by another servo"), std::string::npos) << r.err;
  r = kme(dir.path, {"servo", "set-id", "--port", port, "--timeout-ms", kPatient, "3", "31"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("no servo 3 answers"), std::string::npos) << r.err;
  r = kme(dir.path, {"servo", "set-baud", "--port", port, "--timeout-ms", kPatient, "1", "57600"});
  ASSERT_EQ(r.code, 0) << r.err;
  r = kme(dir.path, {"servo", "scan", "--port", port, "--protocol", "2", "--baud", "57600", "--ids", "1-20", "--timeout-ms", "100"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(lines_with(r.out, "XM430-W350"), 1) << r.out;
  EXPECT_NE(r.out.find("57600    1  XM430-W350"), std::string::npos) << r.out;
  r = kme(dir.path, {"servo", "set-baud", "--port", port, "2", "250000"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("cannot talk at 250000 baud"), std::string::npos) << r.err;
  r = kme(dir.path, {"servo", "torque", "on", "--port", port, "--timeout-ms", kPatient, "2", "30"});
  ASSERT_EQ(r.code, 0) << r.err;
  // once the emulator has rewritten its state file (every 50 ms)
  kme::testing::eventually([&] {
    const std::string now = kme::testing::slurp(state);
    return now.find("id 2 model XM430-W350 torque 1") != std::string::npos &&
           now.find("id 30 model XM430-W350 torque 1") != std::string::npos;
  });
  const std::string st = kme::testing::slurp(state);
  EXPECT_NE(st.find("id 2 model XM430-W350 torque 1"), std::string::npos) << st;
  EXPECT_NE(st.find("id 30 model XM430-W350 torque 1"), std::string::npos) << st;
  EXPECT_NE(st.find("id 5 model XM430-W350 torque 0"), std::string::npos) << st;
  // every servo that answers at 1 Mbaud (60 ms, not the default 20: under the sanitizers the
  // emulated servo 11's answer came later; each absent id costs the whole wait)
  r = kme(dir.path, {"servo", "torque", "off", "--port", port, "--timeout-ms", "60"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(lines_with(r.out, "torque off"), 19) << r.out;
}

}  // namespace
}  // namespace kme::hwtest
