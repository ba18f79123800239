// kme play FILE --server A --server B ...: one motion on several robots at once (a dance, a demo).
// Each server gets the motion read for its robot; its wall clock is measured against this
// machine's (the best of 8 round trips); then each is asked to start at one agreed moment, in its
// own clock (motion_run_at, protocol 7), and says when its loop took the motion (event%started).
// Reported: the offsets, each server's start after the agreed moment and the skew between them.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "commands_play.hpp"
#include "commands_robot.hpp"
#include "kme/client/client.hpp"
#include "kme/numbers.hpp"
#include "kme/protocol/protocol.hpp"

namespace kme::cli {

namespace {

using client::Millis;

double wall_now() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

std::string ms(double seconds) { return format_fixed(seconds * 1000, 2) + " ms"; }
std::string signed_ms(double seconds) { return (seconds >= 0 ? "+" : "") + ms(seconds); }

// one server of the fleet and how its run goes
struct Member {
  std::unique_ptr<Session> session;
  std::size_t poses = 0;
  client::Connection::ClockOffset clock;
  double started = NAN;  // on this machine's clock
  std::string ended;     // "completed", "stopped", ... ("" while it runs)
};

void stop_all(std::vector<Member>& fleet) {
  for (auto& m : fleet)
    if (m.ended.empty()) (void)m.session->connection.stop(Millis(2000));
}

}  // namespace

int run_play_fleet(const PlayOptions& o) {
  std::vector<Member> fleet;
  // connect, read the motion for each robot, upload it
  for (const std::string& address : o.servers) {
    ServerOptions one = o.server;
    one.server = address;
    Member m;
    m.session = open_session(one, "kme play (fleet)");
    if (m.session->info.protocol_version < 7)
      fail(m.session->where() + ": kme-server speaks protocol " + std::to_string(m.session->info.protocol_version) +
           ", which cannot start at an agreed time (update it, or play on one server)");
    std::optional<RobotDescription> robot;
    const Motion motion = load_for_server(o, *m.session, &robot);
    const PlaybackMotion played = played_motion(motion, robot ? &*robot : nullptr, o.play, o.file);
    if (played.motion.poses.size() > protocol::max_motion_poses)
      fail(o.file + ": " + std::to_string(played.motion.poses.size()) + " poses to play, more than a server takes", exit_usage);
    m.poses = played.motion.poses.size();
    take_control_if(*m.session, o.take_control);
    if (auto up = m.session->connection.upload_motion(played.motion, m.session->timeout); !up)
      m.session->fail_with(up.error(), "uploading the motion");
    if (auto drained = m.session->connection.poll_events(Millis(0)); !drained) m.session->fail_with(drained.error());
    fleet.push_back(std::move(m));
  }

  // the clocks: each server's offset from this machine's, measured
  double round_trips = 0;
  for (auto& m : fleet) {
    auto clock = m.session->connection.clock_offset(8, m.session->timeout);
    if (!clock) m.session->fail_with(clock.error(), "measuring its clock");
    m.clock = *clock;
    round_trips += clock->rtt;
  }
  // the moment: time for every request to arrive (each one round trip, with room to spare)
  const double start = wall_now() + 0.5 + 4 * round_trips;
  SignalGuard guard;
  for (auto& m : fleet) {
    auto wait = m.session->connection.run_motion_at(o.play.time_scale, 0, o.play.approach, start + m.clock.offset,
                                                     m.session->timeout);
    if (!wait) {
      stop_all(fleet);
      m.session->fail_with(wait.error(), "motion_run_at");
    }
  }
  if (!o.quiet) {
    std::cerr << "kme: " << fleet.size() << " servers start in " << format_fixed(start - wall_now(), 2)
              << " s; clock offsets:";
    for (auto& m : fleet)
      std::cerr << " " << m.session->where() << " " << signed_ms(m.clock.offset) << " (round trip " << ms(m.clock.rtt) << ")";
    std::cerr << std::endl;
  }

  // until every server has ended: their starts, their ends
  std::size_t running = fleet.size();
  while (running > 0) {
    if (const int sig = caught_signal()) {
      stop_all(fleet);
      return error_exit("interrupted: the motion stopped on every server; the robots hold their poses",
                        sig == SIGTERM ? 128 + SIGTERM : exit_interrupted);
    }
    for (auto& m : fleet) {
      if (!m.ended.empty()) continue;
      auto events = m.session->connection.poll_events(Millis(10));
      if (!events) {
        stop_all(fleet);
        m.session->fail_with(events.error(), "while playing");
      }
      for (const auto& e : *events) {
        if (client::event_kind(e) == "started" && e.fields.size() > 1) {
          if (auto at = parse_double(e.fields[1])) m.started = *at - m.clock.offset;
        } else if (auto how = client::as_done(e)) {
          m.ended = *how;
          --running;
          if (*how != "completed") {
            stop_all(fleet);
            return error_exit(m.session->where() + ": the motion was " + *how +
                                  " before it completed; stopped on every server",
                              exit_not_completed);
          }
        } else if (client::event_kind(e) == "fault") {
          stop_all(fleet);
          return error_exit(m.session->where() + ": a hardware fault: " + (e.fields.size() > 1 ? e.fields[1] : "?") +
                            "; stopped on every server");
        }
      }
    }
  }

  // the starts, on this machine's clock
  double first = INFINITY, last = -INFINITY, error = 0;
  std::string each;
  for (auto& m : fleet) {
    error = std::max(error, m.clock.rtt / 2);
    if (std::isnan(m.started)) {
      each += " " + m.session->where() + " (start not reported)";
      continue;
    }
    first = std::min(first, m.started);
    last = std::max(last, m.started);
    each += " " + m.session->where() + " " + signed_ms(m.started - start);
  }
  if (!o.quiet) {
    std::cerr << "kme: completed on " << fleet.size() << " servers; started after the agreed moment:" << each << std::endl;
    if (std::isfinite(first))
      std::cerr << "kme: start skew " << ms(last - first) << " (clocks measured to within " << ms(error) << ")" << std::endl;
  }
  for (auto& m : fleet) m.session->connection.disconnect();
  return exit_ok;
}

}  // namespace kme::cli
