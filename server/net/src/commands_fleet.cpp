// Fleets (docs/protocol.md, Fleets): several servers start one motion at an agreed time. A client
// measures each server's wall clock against its own (`clock`), then asks each for the start in
// that server's clock (`motion_run_at`); the server waits on a timer, posts the motion to the
// loop at that moment, and reports the wall clock of the cycle that took it (`event%started`).
#include <chrono>
#include <cmath>

#include "kme/numbers.hpp"
#include "net_internal.hpp"

namespace kme::server {

using protocol::Error;
using protocol::Message;

namespace {

// the latest start a server waits for: a minute (time enough to reach every server of a fleet)
constexpr double kMaxWait = 60.0;

double wall_now() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

}  // namespace

void Session::cmd_clock(const Message& m) {
  if (!expect_fields(m, 0, 0, "no fields")) return;
  send("clock%" + seconds_text(wall_now()));
}

void Session::cmd_motion_run_at(const Message& m) {
  if (!expect_fields(m, 4, 4, "motion_run_at%<scale>%<from>%<approach>%<wall clock s>")) return;
  RunRequest run;
  if (!parse_run(m, 3, &run)) return;
  Error e;
  const auto at = protocol::parse_number(m.fields[3], "start time", &e);
  if (!at) return reply_error(e);
  const double wait = *at - wall_now();
  if (!(wait >= 0))
    return reply_error(protocol::conflict, "the start time " + seconds_text(*at) + " has passed (" +
                                               seconds_text(-wait) + " s ago on this server's clock); choose a later one");
  if (wait > kMaxWait)
    return reply_error(protocol::out_of_range, "the start time is " + seconds_text(wait) +
                                                   " s away, more than the 60 s a server waits");
  if (!commanding_allowed()) return;
  cancel_start("replaced by a newer motion_run_at");
  start_timer = std::make_unique<asio::steady_timer>(socket_.get_executor());
  start_timer->expires_after(std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(wait)));
  const std::size_t poses = uploaded.poses.size();
  std::weak_ptr<Session> self = weak_from_this();
  start_timer->async_wait([self, run, poses](std::error_code ec) {
    auto s = self.lock();
    if (ec || !s || s->closing()) return;
    s->start_timer.reset();
    // what was agreed must still hold: this session in control, the same upload
    if (s->server_.controller != s->id || s->uploaded.poses.size() != poses || s->server_.seen_failure) {
      s->server_.log("client " + std::to_string(s->id) + ": its motion_run_at did not start (control or upload changed)");
      s->send("event%done%stopped");
      return;
    }
    double planned = 0;
    const auto plan = s->start_run(run, &planned);
    if (plan == 0) return s->send("event%done%stopped");
    s->start_plan = plan;
  });
  // answered now with the wait; event%started tells when the loop took it, and the plan's length
  send("ok%motion_run_at%" + seconds_text(wait));
}

void Session::cancel_start(const std::string& why) {
  if (!start_timer) return;
  start_timer->cancel();
  start_timer.reset();
  server_.log("client " + std::to_string(id) + ": its scheduled start was cancelled (" + why + ")");
  send("event%done%stopped");
}

}  // namespace kme::server
