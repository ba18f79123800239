// Private: the server state and the sessions, shared by server.cpp, events.cpp, session.cpp and
// commands*.cpp. Everything here runs on the one io_context thread, so nothing needs a lock.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <asio.hpp>

#include "kme/motion.hpp"
#include "kme/protocol/protocol.hpp"
#include "kme/runtime/behaviour_host.hpp"
#include "kme/runtime/control_loop.hpp"
#include "kme/server/net/server.hpp"

namespace kme::server {

using Clock = std::chrono::steady_clock;
class Session;

// a periodic stream a session subscribed to
struct Subscription {
  double hz = 0;  // 0 = off
  Clock::time_point next{};
};

// an original-dialect `play`/`pose` waiting for the one before it to end (docs/protocol.md: the
// original client's Play sends every row at once and expects them played in turn)
struct QueuedPlay {
  PoseValues values;
  double seconds = 0;  // after the 0.2 s rule
};
inline constexpr std::size_t max_queued_plays = 10000;

// a plan (goto/play/motion_run) a session started and gets events for
struct TrackedPlan {
  std::uint64_t id = 0;
  bool motion = false;          // motion_run: progress events too
  int last_index = -2;          // pose index of the last progress event
  Clock::time_point last_progress{};
  int unseen_ticks = 0;         // ticks since a newer plan runs and no end record was found
};

struct NetServer::Impl {
  Impl(ControlLoop& loop, NetOptions options);

  ControlLoop& loop;
  NetOptions options;
  asio::io_context io;
  asio::ip::tcp::acceptor acceptor{io};
  asio::steady_timer timer{io};
  asio::steady_timer accept_retry{io};
  std::optional<asio::signal_set> signals;
  int bound_port = 0;
  int stop_signal = 0;
  bool stopping = false;

  int next_id = 1;
  std::map<int, std::shared_ptr<Session>> sessions;
  int controller = 0;  // id of the session in control, 0 = none, kPeerController = the external peer
  static constexpr int kPeerController = -1;
  // the controller beside the sessions (the DDS bridge, server.cpp), and its name in events
  std::unique_ptr<ExternalPeer> peer;
  ExternalPeerOptions peer_options;
  // "client 3", or the peer's name: who holds control, for messages and logs
  std::string holder_text(int holder) const;
  // the `control` reply's and events' word for a holder: its id, or the peer's name
  std::string holder_word(int holder) const;
  // the peer takes control (when free and allowed, or handed over); false and *why when not
  bool peer_may_command(std::string* why);
  // a client hands control to the peer (give_control%<name>): the robot holds until it commands
  void give_control_to_peer(Session& from);
  void poll_peer(const Snapshot& s);  // each tick
  // what all sessions hold together (limits.cpp)
  std::size_t uploaded_poses = 0;
  std::size_t queued_plays = 0;
  Clock::time_point next_idle_check{};
  // refused connections, logged at most once a second
  std::uint64_t refused = 0;
  Clock::time_point refused_logged{};

  // what the last tick saw
  std::uint64_t seen_buttons = 0;
  std::uint64_t seen_falls = 0;
  std::uint64_t seen_ends = 0;
  bool seen_failure = false;
  std::uint64_t seen_faults = 0;
  std::uint64_t seen_fault_changes = 0;
  Clock::time_point fault_logged_at{}, fault_seen_at{};
  // the faults clients were told in the last 5 s, and when (one per same_fault)
  std::vector<std::pair<std::string, Clock::time_point>> faults_told;
  Clock::time_point next_tick{};

  // the behaviour running on the robot (commands_behaviour.cpp): its host, the session that started
  // it (0 once that one has gone, for a detached one), whether it outlives its session, the node
  // last told in events
  std::unique_ptr<BehaviourHost> behaviour;
  int behaviour_owner = 0;
  bool behaviour_detached = false;
  int behaviour_node = -1;
  // one step at the tick's snapshot, events for a new node and for the end
  void step_behaviour(const Snapshot& s);
  // ends it (stopped, holding the robot) and tells the sessions
  void stop_behaviour(const std::string& why);
  void tell_all(const std::string& event);  // every extended session

  void log(const std::string& line) const;
  void accept();
  // limits.cpp: room for a connection from `address` (making it by closing an idle observer), or
  // the reason it has none; the idle timeout; memory given back once a big session has gone
  bool make_room(const std::string& address, std::string* why);
  void refuse(asio::ip::tcp::socket socket, const std::string& line);
  void close_idle(Clock::time_point now);
  void trim_memory();
  // heartbeat.cpp: holds the robot when the client in control has gone silent mid-motion
  void watch_heartbeat(const Snapshot& s, Clock::time_point now);
  std::vector<double> watched_target;  // the target the last tick saw
  void start_ticks();
  void tick();  // events.cpp
  void shutdown();
  void session_closed(Session& s, const std::string& why);

  // control (see docs/protocol.md, Control): may `s` command the robot? takes control when free
  // (and for original-dialect sessions always); else fills a 403
  bool may_command(Session& s, protocol::Error* error);
  void take_control(Session& s);
  // access.cpp: is `s` allowed to command at all (the token, the original dialect)? else a 403
  bool may_control(const Session& s, protocol::Error* error) const;
  void release_control(Session& s);
  // sends a control event to every extended session but `skip` and `skip_too` (ids, 0 = none)
  void tell_control(int skip, int skip_too, const std::string& event);
  Session* find(int id);
};

class Session : public std::enable_shared_from_this<Session> {
 public:
  Session(NetServer::Impl& server, asio::ip::tcp::socket socket, int id);
  void start();
  // queue a line (the terminator is added: "\n", or "\n\0" for original-dialect sessions)
  void send(const std::string& line);
  // queue a periodic line unless output is backed up (newest wins); false if skipped
  bool send_stream(const std::string& line);
  // close now (output not yet sent is dropped)
  void close(const std::string& why);
  // close once the queued output is sent (the `disconnect` request)
  void close_after_flush();
  bool closed() const { return closed_; }
  // closed, or closing once its output is sent: it no longer counts against the session caps
  bool closing() const { return closed_ || close_when_flushed_; }
  // when close_after_flush() was called (limits.cpp closes one whose peer never reads it)
  Clock::time_point closing_since() const { return closing_since_; }

  const int id;
  std::string peer;
  std::string address;  // peer without the port (the per-address cap counts by it)
  std::string client_name;
  bool extended = false;  // hello%1 received
  bool authorised = false;  // may command (no token on the server, or its hello carried it; access.cpp)
  bool heartbeating = false;  // sent `heartbeat`: its silence while the robot moves holds it (heartbeat.cpp)
  bool held_for_silence = false;  // the robot was held for its silence; cleared by its next line
  Motion uploaded;
  // a behaviour being uploaded (behaviour_line, behaviour_motion): its text and its motions by name
  std::string behaviour_text;
  std::vector<std::pair<std::string, Motion>> behaviour_motions;
  std::vector<TrackedPlan> plans;
  Subscription pose_sub, sensors_sub, target_sub;
  // subscribe%pose%<hz>%stamped: every measured cycle (decimated to the rate on the loop's clock)
  // as event%pose_at%<time>%v1%…, none missed while the session keeps up
  bool pose_stamped = false;
  std::uint64_t stamped_after = 0;   // the last loop cycle looked at
  double stamped_next = 0;           // loop time (s) of the next sample to send
  double stamped_last = -1;          // loop time of the last one sent (a paused clock repeats none)
  std::vector<double> last_target;  // the last event%target sent (only changes are sent)
  Clock::time_point quiet_since;  // original dialect: last time a line came in or a pose went out
  Clock::time_point last_heard;   // last time a line came in (idle rules, limits.cpp)
  Clock::time_point connected_at;  // accepted (the hello deadline, limits.cpp)
  // original dialect: the play/pose of this session that runs (0 = none) and those waiting for it
  std::uint64_t play_plan = 0;
  int play_unseen_ticks = 0;  // ticks since a newer plan runs and play_plan's end was not seen
  std::deque<QueuedPlay> play_queue;
  // the tick saw play_plan end: start the next queued pose when it completed, else drop the queue
  void play_ended(bool completed);
  // forget the queued poses (the one running, if any, is left to the caller)
  void clear_plays();
  // forget the uploaded motion (keeps the server-wide count right)
  void clear_upload();
  // motion_run_at: the start waiting for its time, and the plan whose start the tick reports
  // (event%started%<wall>); cancel_start drops a waiting one (told as event%done%stopped)
  std::unique_ptr<asio::steady_timer> start_timer;
  std::uint64_t start_plan = 0;
  void cancel_start(const std::string& why);
  // close once an `error <code> <text>` line is sent (idle, evicted)
  void close_with_error(int code, const std::string& text);

 private:
  void read();
  void handle_bytes(std::size_t n);
  void handle_line(const protocol::LineFramer::Line& line);
  void flush_set();
  void write();

  // commands.cpp / commands_robot.cpp: one handler per request; each sends exactly one reply
  void dispatch(const protocol::Message& m);
  void cmd_hello(const protocol::Message& m);
  void cmd_set(const protocol::Message& m);
  void cmd_goto(const protocol::Message& m, const std::string& word);
  void cmd_motion_add(const protocol::Message& m);
  void cmd_motion_run(const protocol::Message& m);
  // motion_run's and motion_run_at's scale, from and approach (the first `count` fields), checked
  // against the upload; false after replying with the error
  struct RunRequest {
    double scale = 1, approach = 0;
    std::size_t from = 0;
  };
  bool parse_run(const protocol::Message& m, std::size_t count, RunRequest* run);
  // posts it to the loop and tracks it; 0 when the velocity limits stretch it beyond 48 h
  std::uint64_t start_run(const RunRequest& run, double* planned);
  static std::string too_long(double planned);
  // commands_fleet.cpp: the wall clock, and a motion started at an agreed time (fleets)
  void cmd_clock(const protocol::Message& m);
  void cmd_motion_run_at(const protocol::Message& m);
  void cmd_motion_handles(const protocol::Message& m);
  void cmd_stiffness(const protocol::Message& m);
  void cmd_motion_stiffness(const protocol::Message& m);
  // the uploaded pose fields[0] names, or nullptr after replying with an error (usage: its syntax)
  Pose* uploaded_pose(const protocol::Message& m, const char* usage);
  void cmd_stiffness_all(const protocol::Message& m, double value);
  void cmd_subscribe(const protocol::Message& m);
  void cmd_button(const protocol::Message& m);
  void cmd_sim_hand(const protocol::Message& m);
  void cmd_sim_release(const protocol::Message& m);
  void cmd_sim_reset(const protocol::Message& m);
  void cmd_sim_time(const protocol::Message& m);  // sim_pause, sim_resume, sim_time_factor
  void cmd_status(const protocol::Message& m);
  void cmd_control(const protocol::Message& m, const std::string& word);
  void cmd_give_control(const protocol::Message& m);
  // commands_behaviour.cpp: behaviour_clear, behaviour_line, behaviour_motion, behaviour_run, behaviour_stop
  void cmd_behaviour(const protocol::Message& m, const std::string& word);
  bool commanding_allowed();  // control + backend health; sends the error when refused
  void reply_error(const protocol::Error& e);
  void reply_error(int code, const std::string& text);
  bool expect_fields(const protocol::Message& m, std::size_t min, std::size_t max, const std::string& usage);
  void track(std::uint64_t plan, bool motion);

  NetServer::Impl& server_;
  asio::ip::tcp::socket socket_;
  protocol::LineFramer framer_;
  std::array<char, 65536> buffer_{};
  std::vector<protocol::LineFramer::Line> lines_;
  std::string pending_;  // queued, not yet handed to the socket
  std::string writing_;  // handed to async_write
  bool write_busy_ = false;
  bool close_when_flushed_ = false;
  Clock::time_point closing_since_{};
  bool closed_ = false;
  // `set` requests of one read are merged and sent to the loop once: a backlog is never replayed
  PoseValues set_values_;
  bool set_pending_ = false;
  int errors_logged_ = 0;
};

// wire.cpp: formatting shared by the handlers and the events
std::string seconds_text(double s);  // shortest text of s rounded to microseconds
std::string sensors_line(const std::string& word, const std::vector<std::string>& names,
                         const std::vector<double>& values);
std::string legacy_pose_line(const std::vector<double>& values);  // "pose%0.253%..." (3 decimals)
bool valid_name(const std::string& s);  // a short name that is safe to echo: [A-Za-z0-9_.-]{1,63}
bool tokens_equal(const std::string& a, const std::string& b);  // access.cpp, constant time

}  // namespace kme::server
