#include "kme/client/fleet.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "client_internal.hpp"
#include "kme/numbers.hpp"

namespace kme::client {

using detail::make_error;

namespace {

double wall_now() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

std::string ms(double seconds) { return format_fixed(seconds * 1000, 2) + " ms"; }
std::string signed_ms(double seconds) { return (seconds >= 0 ? "+" : "") + ms(seconds); }

// the error with the server it came from in front
Error at(const FleetPlayer::Member& m, const Error& e, const std::string& doing) {
  Error out = e;
  out.text = m.endpoint.to_string() + ": " + (doing.empty() ? "" : doing + ": ") + e.message();
  out.kind = e.kind;
  return out;
}

}  // namespace

Status FleetPlayer::add(const std::string& address, const std::string& client_name, Millis timeout) {
  std::string error;
  auto endpoint = parse_endpoint(address, &error);
  if (!endpoint) return make_error(Error::Kind::invalid, "'" + address + "': " + error);
  auto m = std::make_unique<Member>();
  m->endpoint = *endpoint;
  if (auto c = m->connection.connect(*endpoint, timeout); !c) {
    std::string text = "cannot connect to " + endpoint->to_string() + ": " + c.error().message();
    if (c.error().text == "connection refused") text += " (is kme-server running?)";
    return make_error(Error::Kind::connect, text);
  }
  auto hello = m->connection.hello(client_name, timeout);
  if (!hello) return at(*m, hello.error(), "hello");
  m->info = *hello;
  if (m->info.protocol_version < 7)
    return make_error(Error::Kind::invalid, m->endpoint.to_string() + ": kme-server speaks protocol " +
                                                std::to_string(m->info.protocol_version) +
                                                ", which cannot start at an agreed time (update it)");
  members_.push_back(std::move(m));
  return Done{};
}

Status FleetPlayer::upload(const MotionFor& motion_for, bool take_control) {
  for (auto& m : members_) {
    std::string why;
    const auto motion = motion_for(m->info, &why);
    if (!motion) return make_error(Error::Kind::invalid, m->endpoint.to_string() + ": " + why);
    if (take_control)
      if (auto t = m->connection.take_control(); !t) return at(*m, t.error(), "take_control");
    if (auto up = m->connection.upload_motion(*motion); !up) return at(*m, up.error(), "uploading the motion");
    // whatever ended before this run must not be taken for its end
    if (auto drained = m->connection.poll_events(Millis(0)); !drained) return at(*m, drained.error(), "");
  }
  return Done{};
}

Status FleetPlayer::start(double time_scale, double approach) {
  // the clocks: each server's offset from this machine's, measured
  double round_trips = 0;
  for (auto& m : members_) {
    auto clock = m->connection.clock_offset(8);
    if (!clock) return at(*m, clock.error(), "measuring its clock");
    m->clock = *clock;
    round_trips += clock->rtt;
  }
  // the moment: time for every request to arrive (each one round trip, with room to spare)
  moment_ = wall_now() + 0.5 + 4 * round_trips;
  for (auto& m : members_) {
    auto wait = m->connection.run_motion_at(time_scale, 0, approach, moment_ + m->clock.offset);
    if (!wait) {
      stop();
      return at(*m, wait.error(), "motion_run_at");
    }
  }
  return Done{};
}

bool FleetPlayer::running() const {
  return std::any_of(members_.begin(), members_.end(), [](const auto& m) { return m->ended.empty(); });
}

Status FleetPlayer::poll(Millis timeout) {
  for (auto& m : members_) {
    if (!m->ended.empty()) continue;
    auto events = m->connection.poll_events(timeout);
    if (!events) {
      stop();
      return at(*m, events.error(), "while playing");
    }
    for (const auto& e : *events) {
      if (event_kind(e) == "started" && e.fields.size() > 1) {
        if (auto t = parse_double(e.fields[1])) m->started = *t - m->clock.offset;
      } else if (auto how = as_done(e)) {
        m->ended = *how;
      } else if (event_kind(e) == "fault") {
        m->ended = "fault: " + (e.fields.size() > 1 ? e.fields[1] : std::string("?"));
      }
    }
    if (!m->ended.empty() && m->ended != "completed") {
      stop();
      return make_error(Error::Kind::server, m->endpoint.to_string() + ": the motion was " + m->ended +
                                                 " before it completed; stopped on every server");
    }
  }
  return Done{};
}

void FleetPlayer::stop() {
  for (auto& m : members_)
    if (m->ended.empty()) {
      (void)m->connection.stop(Millis(2000));
      m->ended = "stopped";
    }
}

bool FleetPlayer::completed() const {
  return !members_.empty() &&
         std::all_of(members_.begin(), members_.end(), [](const auto& m) { return m->ended == "completed"; });
}

std::string FleetPlayer::schedule() const {
  std::string text = std::to_string(members_.size()) + " servers start in " + format_fixed(moment_ - wall_now(), 2) +
                     " s; clock offsets:";
  for (const auto& m : members_)
    text += " " + m->endpoint.to_string() + " " + signed_ms(m->clock.offset) + " (round trip " + ms(m->clock.rtt) + ")";
  return text;
}

std::string FleetPlayer::report() const {
  double first = INFINITY, last = -INFINITY, error = 0;
  std::string each;
  for (const auto& m : members_) {
    error = std::max(error, m->clock.rtt / 2);
    if (std::isnan(m->started)) {
      each += " " + m->endpoint.to_string() + " (start not reported)";
      continue;
    }
    first = std::min(first, m->started);
    last = std::max(last, m->started);
    each += " " + m->endpoint.to_string() + " " + signed_ms(m->started - moment_);
  }
  std::string text = (completed() ? "completed on " : "ended on ") + std::to_string(members_.size()) +
                     " servers; started after the agreed moment:" + each;
  if (std::isfinite(first)) text += "; start skew " + ms(last - first) + " (clocks measured to within " + ms(error) + ")";
  return text;
}

}  // namespace kme::client
