// kme/client/fleet.hpp - one motion on several kme-servers at one agreed moment (a dance, a
// demo; docs/protocol.md, Fleets), for kme play and the editor alike. Each server gets the motion
// the caller makes for its robot; each server's wall clock is measured against this machine's
// (the best of 8 round trips); then each is asked to start at one moment in its own clock
// (motion_run_at, protocol 7) and says when its loop took the motion (event%started).
//
//   FleetPlayer fleet;
//   for (auto& a : addresses) if (auto s = fleet.add(a, "my tool"); !s) ...;   // connects, hello
//   fleet.upload([](const ServerInfo& robot, std::string* why) { return motion_for(robot); });
//   fleet.start(scale, approach);              // the clocks, the moment, motion_run_at on each
//   while (fleet.running()) fleet.poll(Millis(10));   // starts, ends; stop() on Ctrl-C
//   fleet.report();                            // each start after the moment, the skew
#pragma once

#include <cmath>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "kme/client/client.hpp"

namespace kme::client {

class FleetPlayer {
 public:
  struct Member {
    Endpoint endpoint;
    Connection connection;
    ServerInfo info;
    Connection::ClockOffset clock;
    double started = NAN;  // the loop's start, on this machine's wall clock (s since the epoch)
    std::string ended;     // "completed", "stopped", "preempted", "fault: ..." ("" while it runs)
  };

  // connects to HOST:PORT and says hello; the error names the server
  Status add(const std::string& address, const std::string& client_name, Millis timeout = default_timeout);
  // each server gets motion_for(its hello): nullopt (with *why) refuses that server's robot
  using MotionFor = std::function<std::optional<Motion>(const ServerInfo&, std::string* why)>;
  Status upload(const MotionFor& motion_for, bool take_control = false);
  // measures the clocks, agrees a moment (0.5 s plus four round trips ahead) and schedules the
  // motion there on every server; on an error, what was scheduled is stopped
  Status start(double time_scale, double approach);
  // while some server has not ended
  bool running() const;
  // events of every server for at most `timeout` each: starts and ends; an error (a connection
  // lost) ends the fleet; a server that ends without completing stops the others
  Status poll(Millis timeout);
  void stop();  // every server still running stops and holds

  const std::vector<std::unique_ptr<Member>>& members() const { return members_; }
  double moment() const { return moment_; }  // the agreed start, this machine's wall clock
  // "completed on 3 servers; started after the agreed moment: A +1.20 ms …; start skew 2.10 ms
  // (clocks measured to within 0.03 ms)", or what failed
  std::string report() const;
  // "3 servers start in 0.50 s; clock offsets: A +0.01 ms (round trip 0.05 ms) …"
  std::string schedule() const;
  bool completed() const;  // every server completed

 private:
  std::vector<std::unique_ptr<Member>> members_;
  double moment_ = 0;
};

}  // namespace kme::client
