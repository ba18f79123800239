// The robot's hardware goes away mid-motion (the Nao's LoLA socket, on its emulator): the server
// stops commanding, says why to every request that would move the robot, and a player ends with
// the reason instead of hanging.
#include <signal.h>

#include "fault_util.hpp"

namespace kme::faults {
namespace {

#ifdef KME_EMU_BINARY
// kme-emu lola serving a socket in `dir`; its first line of output is that socket
struct LolaEmu {
  pid_t pid = -1;
  std::string socket;
  explicit LolaEmu(const fs::path& dir) {
    std::string error;
    pid = testing::spawn_program(KME_EMU_BINARY, {"lola", "--socket", (dir / "robocup").string(), "--physics", "kinematic"},
                                 dir, "emu", &error);
    EXPECT_GT(pid, 0) << error;
    eventually([&] {
      auto out = testing::slurp(dir / "emu.out");
      if (auto nl = out.find('\n'); nl != std::string::npos) socket = out.substr(0, nl);
      return !socket.empty();
    }, 20s);
  }
};

TEST(FaultBackend, TheHardwareGoneMidMotionStopsItAndEveryoneIsToldWhy) {
  Scratch dir;
  LolaEmu emu(dir.path);
  ASSERT_FALSE(emu.socket.empty()) << testing::slurp(dir.path / "emu.err");
  testing::ServerProcess server({"--robot", "nao-v6", "--backend", "lola", "--device", emu.socket});
  ASSERT_TRUE(server.ok()) << server.first_line();
  Observer observer(server.port());
  ASSERT_TRUE(observer.ok);
  const auto robot = find_robot("nao-v6").robot.value();
  const pid_t play = start_play(dir.path, long_motion(dir.path, robot, 1.0, 4.0), server.port());
  ASSERT_TRUE(eventually([&] { return observer.moving(); }, 10s));
  kill(emu.pid, SIGKILL);
  testing::finish_program(emu.pid, dir.path, "emu", 5s);
  // the player ends (not hangs) and says the hardware failed, and how
  auto run = testing::finish_program(play, dir.path, "play", 15s);
  EXPECT_FALSE(run.timed_out);
  EXPECT_NE(run.code, 0);
  EXPECT_NE(run.err.find("a hardware fault stopped the motion"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("lola"), std::string::npos) << run.err;
  // the server lives on, refuses to command, and says why
  auto stop = observer.c.request("stop");
  ASSERT_TRUE(stop);
  EXPECT_TRUE(stop->is_error);
  EXPECT_EQ(stop->error_code, 503);
  EXPECT_FALSE(observer.moving());
  EXPECT_TRUE(observer.c.ping());
}
#endif

}  // namespace
}  // namespace kme::faults
