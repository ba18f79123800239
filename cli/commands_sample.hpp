// kme sample, kme compile, and the playback options they share with kme play: one motion model
// (libkme kme/interpolation) for what the robot is commanded.
#pragma once

#include <string>

#include "cli_common.hpp"
#include "kme/interpolation/joint_limits.hpp"
#include "kme/interpolation/playback.hpp"

namespace kme::cli {

// what of a motion is played, and how fast (kme play, kme sample, kme compile)
struct PlaybackCli {
  int from = 1, to = 0;  // 1-based poses, to = 0: the last
  bool reverse = false;
  int loops = 1;
  bool rest = false;       // return to the robot's rest pose at the end
  double rest_time = 2.0;  // s
  double time_scale = 1.0;  // every transition time times this (2: twice as slow)
  double approach = kme::default_approach_scale;
};
// --from, --to, --reverse, --loop, --rest, --rest-time, --time-scale, --approach-speed (with_speed:
// compile has no --time-scale, the executor takes a time scale when it plays)
void add_playback_options(CLI::App* sub, PlaybackCli& o, bool with_speed = true);
// the motion as played; fails (usage error) for a range outside the motion, naming `file`.
// robot: for --rest (nullptr: --rest fails)
PlaybackMotion played_motion(const Motion& motion, const RobotDescription* robot, const PlaybackCli& o,
                             const std::string& file);

// the motion and its robot, which the commands on a motion's trajectory cannot do without
struct ModelInput {
  LoadedMotion loaded;
  const Motion& motion() const { return *loaded.read.motion; }
  const RobotDescription& robot() const { return *loaded.robot(); }
};
// reads FILE for the robot (--robot, else the one it names or matches); fails when it cannot be
// read, has errors, names no known robot or not that robot's joints ("...; not <command>")
ModelInput load_for_model(const std::string& file, const std::string& robot_name, const std::string& format,
                          const char* command);
// --start-pose: a JSON object joint name -> radians (what `kme capture --json` prints), or a list
// of one value per joint in wire order; fails naming the file and what is wrong
std::vector<double> read_start_pose(const std::string& path, const RobotDescription& robot);

void add_model_commands(CLI::App& app, std::vector<Command>& commands);  // sample, compile

}  // namespace kme::cli
