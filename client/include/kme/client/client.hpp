// kme::client: a kme-server client without Qt (docs/protocol.md, extended dialect), for the kme
// command line tool, tests and the editor.
//
// One Connection is one TCP session. It is not thread-safe: use it from one thread (the editor
// can watch fd() with a QSocketNotifier and call poll_events(0)). Every call returns its errors
// as values; nothing throws across this API.
//
//   Connection c;
//   if (auto ok = c.connect("127.0.0.1", 50000, std::chrono::seconds(3)); !ok) { ... ok.error().message() ... }
//   auto hello = c.hello("my tool");          // robot name, joint names (wire order), versions
//   auto pose = c.get_pose();                 // Result<std::vector<double>>
//   c.send_target(values);                    // slider stream: fire and forget
//   auto events = c.poll_events(std::chrono::milliseconds(100));
//
// Replies are matched to requests by order (the server answers every request with exactly one
// line, in order): the connection counts the requests outstanding, so the replies to
// fire-and-forget sends, and late replies to requests that timed out, are dropped when they
// arrive instead of being taken for the reply to a later request. `event%…` lines that arrive
// while a call waits are queued for poll_events(), never lost (up to max_queued_events).
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "kme/motion.hpp"
#include "kme/protocol/protocol.hpp"

namespace kme::client {

using Millis = std::chrono::milliseconds;
inline constexpr int default_port = 50000;
inline constexpr Millis default_timeout{5000};

// ---- errors and results ---------------------------------------------------------------------

struct Error {
  enum class Kind {
    server,      // the server answered `error <code> <text>`
    connect,     // the TCP connection could not be made (text: "connection refused", …)
    lost,        // the connection broke or the server closed it
    timeout,     // no reply in time (the connection stays usable)
    protocol,    // the server sent something this client does not understand
    invalid,     // the call's arguments are wrong (e.g. a pose with the wrong number of joints)
  };
  Kind kind = Kind::protocol;
  int code = 0;      // the server's code for Kind::server (403, 409, …), else 0
  std::string text;  // what went wrong, one line

  // "error 403: another client controls the robot", "connection lost", "timed out after 5 s", …
  std::string message() const;
};

// a value or an Error
template <class T>
class Result {
 public:
  Result(T value) : value_(std::move(value)) {}  // NOLINT: implicit on purpose
  Result(Error error) : error_(std::move(error)) {}  // NOLINT
  bool ok() const { return value_.has_value(); }
  explicit operator bool() const { return ok(); }
  T& value() { return *value_; }
  const T& value() const { return *value_; }
  T& operator*() { return *value_; }
  const T& operator*() const { return *value_; }
  T* operator->() { return &*value_; }
  const T* operator->() const { return &*value_; }
  // only meaningful when !ok()
  const Error& error() const { return error_; }

 private:
  std::optional<T> value_;
  Error error_;
};

struct Done {};
using Status = Result<Done>;  // success carries nothing

// ---- addresses ------------------------------------------------------------------------------

struct Endpoint {
  std::string host;  // "127.0.0.1", "localhost", "::1" (no brackets)
  int port = default_port;
  // "127.0.0.1:50000", "[::1]:50000"
  std::string to_string() const;
};
// "HOST", "HOST:PORT", "[V6]", "[V6]:PORT", ":PORT" (127.0.0.1); nullopt and *error on a bad one
std::optional<Endpoint> parse_endpoint(std::string_view text, std::string* error = nullptr,
                                       int fallback_port = default_port);

// ---- what the server says -------------------------------------------------------------------

struct ServerInfo {  // the hello reply
  int protocol_version = 0;
  std::string server_version;
  std::string robot;                // robot name
  std::vector<std::string> joints;  // joint names in wire order
  std::string client_id;            // this session's id (control events name clients by it)
};

// where sim_reset puts the simulated robot
enum class SimPlacement { standing, face_up, face_down, side_left, side_right };

struct ServerStatus {  // the status reply
  double time = 0;     // loop clock, s (simulated time on sim)
  std::uint64_t cycle = 0;
  double rate = 0;     // Hz
  std::string backend;
  bool moving = false;
  std::uint64_t overruns = 0;
  bool paused = false;      // simulated time stands still (sim_pause)
  double time_factor = 1;   // the simulated time's pace
  bool fallen = false;      // sim: the robot lies fallen now
  std::uint64_t falls = 0;  // sim: falls so far
  std::map<std::string, std::string> fields;  // every key=value, including ones not above
};

using Sensors = std::vector<std::pair<std::string, double>>;

// typed views of `event%…` messages (nullopt when the message is another kind)
struct ProgressEvent {
  int pose = 0;        // index of the pose being played (0-based, in the uploaded motion)
  double elapsed = 0;  // s since the motion started
  double duration = 0; // s, the whole run
};
std::optional<ProgressEvent> as_progress(const protocol::Message& m);
// "completed", "stopped" or "preempted"
std::optional<std::string> as_done(const protocol::Message& m);
// who holds control after an `event%control%…`: the client id (`lost%<id>`, `holder%<id>`) or
// "none" (`free`); nullopt for other messages
std::optional<std::string> as_control(const protocol::Message& m);
// the joint values of `event%<kind>%v1%…%vN` (kind "pose": measured, "target": commanded); nullopt
// for another kind or a value that is not a number
std::optional<std::vector<double>> as_joint_values(const protocol::Message& m, std::string_view kind);
// the event's kind: "pose", "target", "progress", "done", "control", "button", …; "" if not an event
std::string event_kind(const protocol::Message& m);
// key=value fields from `first` on (sensors, status); nullopt on a field that is not key=number
std::optional<Sensors> parse_named_values(const std::vector<std::string>& fields, std::size_t first);

// ---- the connection -------------------------------------------------------------------------

class Connection {
 public:
  Connection() = default;
  ~Connection();
  Connection(Connection&& other) noexcept;
  Connection& operator=(Connection&& other) noexcept;
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;

  // TCP connect (TCP_NODELAY), trying each address the host resolves to. A failure is a
  // Kind::connect error whose text is "connection refused", "timed out", "unknown host 'x'", …
  Status connect(const std::string& host, int port, Millis timeout = default_timeout);
  Status connect(const Endpoint& endpoint, Millis timeout = default_timeout) {
    return connect(endpoint.host, endpoint.port, timeout);
  }
  // sends `hello%1%<client_name>` (with `%token=<token>` when a token is set, or else the
  // environment's KME_TOKEN) and switches the session to the extended dialect
  Result<ServerInfo> hello(const std::string& client_name, Millis timeout = default_timeout);
  // the token a kme-server started with --token wants before it lets this client command
  void set_token(std::string token) { token_ = std::move(token); }

  // liveness (docs/protocol.md, Heartbeat): once hello found a server of protocol 3 or later, the
  // connection sends `heartbeat` whenever it has written nothing for this long, from any call
  // that waits (requests, poll_events) or from heartbeat(). A client that stops calling (stopped,
  // hung) lets the server hold the robot. 0 = never.
  void set_heartbeat_interval(Millis interval) { heartbeat_interval_ = interval; }
  // false: only heartbeat() sends them (a GUI calls it from its own thread's timer, so a hung
  // window stops them even while a network thread runs on)
  void set_automatic_heartbeat(bool automatic) { automatic_heartbeat_ = automatic; }
  Status heartbeat();  // sends one now if one is due
  // sends `disconnect` (the robot holds its pose) and closes
  void disconnect();
  // closes without a word
  void close();

  bool is_open() const { return fd_ >= 0; }
  // after hello: what the server said
  const ServerInfo& info() const { return info_; }
  std::size_t joint_count() const { return info_.joints.size(); }
  // the socket, for a GUI event loop (readable: call poll_events(0)); -1 when closed
  int fd() const { return fd_; }

  // one request, one reply (its own, `ok%…` or an error line, parsed; an error line is returned as
  // a Message with is_error set, not as an Error: the typed helpers below turn it into one).
  // Events arriving meanwhile are queued. On timeout the late reply is dropped when it comes.
  Result<protocol::Message> request(const std::string& line, Millis timeout = default_timeout);
  // several requests written at once (in flight together, a window at a time), replies in order
  Result<std::vector<protocol::Message>> request_all(const std::vector<std::string>& lines,
                                                     Millis timeout = default_timeout);
  // fire and forget (slider `set` streams): its reply is dropped when it arrives. An error reply
  // is counted and kept (dropped_errors(), last_dropped_error()) instead.
  Status send(const std::string& line);

  // queued events first; when there are none, waits up to `timeout` for some (0: only what has
  // already arrived). A broken connection is reported once the queue is empty.
  Result<std::vector<protocol::Message>> poll_events(Millis timeout = Millis(0));
  std::size_t queued_events() const { return events_.size(); }
  // events dropped because the queue was full (nobody polled)
  std::uint64_t dropped_events() const { return dropped_events_; }
  std::uint64_t dropped_errors() const { return dropped_errors_; }
  const std::optional<Error>& last_dropped_error() const { return last_dropped_error_; }
  // requests whose replies have not arrived yet (sends and timed-out requests included)
  std::size_t outstanding() const { return outstanding_.size(); }

  // ---- typed requests (after hello) ----
  Result<double> ping(Millis timeout = default_timeout);  // round trip, ms
  Result<std::vector<double>> get_pose(Millis timeout = default_timeout);    // measured
  Result<std::vector<double>> get_target(Millis timeout = default_timeout);  // commanded
  Result<std::vector<double>> get_stiffness(Millis timeout = default_timeout);
  Status set_target(const PoseValues& values, Millis timeout = default_timeout);  // waits for ok%set
  Status send_target(const PoseValues& values);  // slider stream: `set` without waiting
  Result<double> go_to(const PoseValues& values, double seconds, Millis timeout = default_timeout);  // real s
  // motion_clear, then one motion_add per pose (pipelined) with its kind and Bezier handles
  // (protocol version 2; a server of version 1 takes linear motions only). The motion's values
  // must be in the server's wire order (joint names are checked when the motion names them).
  Status upload_motion(const Motion& motion, Millis timeout = default_timeout);
  // play the uploaded motion from pose `from` (0-based) with time scale `scale` (2 = twice as
  // slow); returns the planned duration in s. Progress and the end come as events. approach
  // (0 < a <= 1, protocol version 2) is the ease-in's fraction of the velocity limits (the
  // server's default: kme::default_approach_scale)
  Result<double> run_motion(double scale, std::size_t from, Millis timeout = default_timeout);
  Result<double> run_motion(double scale, std::size_t from, double approach, Millis timeout = default_timeout);
  // fleets (protocol 7): the server's wall clock against this machine's, from the sample of
  // `samples` with the shortest round trip (the offset's error is at most half of it)
  struct ClockOffset {
    double offset = 0;  // s: server's wall clock - this machine's
    double rtt = 0;     // s: that sample's round trip
  };
  Result<ClockOffset> clock_offset(int samples = 8, Millis timeout = default_timeout);
  // play the uploaded motion from pose `from` at `at`, a time on the server's wall clock (s since
  // the epoch, within the next 60 s); the reply is the wait, event%started%<wall>%<s> follows
  Result<double> run_motion_at(double scale, std::size_t from, double approach, double at,
                               Millis timeout = default_timeout);
  Status stop(Millis timeout = default_timeout);
  Status stiffness_all(double stiffness, Millis timeout = default_timeout);
  Status stiffness_chain(const std::string& chain, double stiffness, Millis timeout = default_timeout);
  Status stiffness_joint(const std::string& joint, double stiffness, Millis timeout = default_timeout);
  Result<Sensors> sensors(Millis timeout = default_timeout);
  Result<ServerStatus> status(Millis timeout = default_timeout);
  Status subscribe_pose(double hz, Millis timeout = default_timeout);    // event%pose (measured)
  Status subscribe_target(double hz, Millis timeout = default_timeout);  // event%target, when it changes
  Status subscribe_sensors(double hz, Millis timeout = default_timeout);
  Result<std::string> control(Millis timeout = default_timeout);  // "you", "none" or a client id
  Status take_control(Millis timeout = default_timeout);
  Status release_control(Millis timeout = default_timeout);
  Status button(const std::string& name, Millis timeout = default_timeout);
  Status sim_hand(const std::string& joint, double angle, double strength = 1.0, Millis timeout = default_timeout);
  Status sim_release(const std::string& joint = "all", Millis timeout = default_timeout);
  Status sim_reset(Millis timeout = default_timeout);  // stand the simulated robot up again
  // stand it up again, or lay it on its back / front with its joints as they are (a stand-up)
  Status sim_reset(SimPlacement placement, Millis timeout = default_timeout);
  // lay it down (a lying placement) in this pose: one value per joint in wire order, unset ones as
  // they are (a stand-up's first pose)
  Status sim_reset(SimPlacement placement, const PoseValues& pose, Millis timeout = default_timeout);
  Status sim_pause(bool pause, Millis timeout = default_timeout);  // sim_pause / sim_resume
  Status sim_time_factor(double factor, Millis timeout = default_timeout);  // 1 real time, 0.25 slow
  // ---- behaviours (docs/protocol.md behaviour_*; what kme play FILE.kbeh and the editor send) ----
  // behaviour_clear, each motion (wire order) uploaded and named by behaviour_motion%<name> (the
  // name a motion node finds it by), then the .kbeh text, every line with its comment cut off (so
  // the server's line numbers are the file's); an error names the motion or line it concerns
  Status upload_behaviour(std::string_view text, const std::vector<Motion>& motions,
                          const std::vector<std::string>& names, Millis timeout = default_timeout);
  // behaviour_run[%detached]: runs the uploaded behaviour; returns its node count. Its nodes and its
  // end come as event%behaviour%node%<line>%<keyword> and event%behaviour%end%<how>
  Result<int> run_behaviour(bool detached, Millis timeout = default_timeout);
  Status stop_behaviour(Millis timeout = default_timeout);  // behaviour_stop

  // at most this many events are kept for poll_events (the oldest go first)
  static constexpr std::size_t max_queued_events = 100000;
  // pipelined requests in flight at once (request_all, upload_motion)
  static constexpr std::size_t pipeline_window = 64;

 private:
  using Clock = std::chrono::steady_clock;
  struct Pending {
    bool wanted = false;  // someone waits for this reply (false: drop it)
    std::uint64_t id = 0;
  };

  // write `data` completely (reading what arrives meanwhile); Kind::lost on failure
  Status write_all(const std::string& data, Clock::time_point deadline);
  // reads what has arrived (waiting until `deadline` for something if nothing has); false and
  // lost_ set when the connection broke
  bool read_some(Clock::time_point deadline, bool wait);
  void handle_line(std::string line);
  Error lost_error() const;
  std::uint64_t enqueue(bool wanted);
  // wait for the reply of request `id`
  Result<protocol::Message> await(std::uint64_t id, Clock::time_point deadline, Millis timeout);
  void abandon(std::uint64_t from_id);  // replies from this id on are no longer wanted
  Status expect_ok(const std::string& line, std::string_view word, Millis timeout);
  Result<protocol::Message> expect(const std::string& line, std::string_view reply_word, Millis timeout);
  Result<std::vector<double>> values_reply(const std::string& line, std::string_view reply_word, Millis timeout);
  Status check_pose(const PoseValues& values) const;
  Status subscribe(std::string_view stream, double hz, Millis timeout);  // subscribe%<stream>%<hz>
  bool heartbeats() const;                       // the server wants them and the interval is set
  Clock::time_point wake_for_heartbeat(Clock::time_point deadline) const;  // the earlier of the two

  int fd_ = -1;
  bool extended_ = false;
  std::string lost_text_;  // why the connection broke ("" while it is fine)
  protocol::LineFramer framer_;
  ServerInfo info_;
  std::deque<Pending> outstanding_;
  std::map<std::uint64_t, protocol::Message> replies_;  // arrived, wanted, not yet picked up
  std::uint64_t next_id_ = 1;
  std::deque<protocol::Message> events_;
  std::uint64_t dropped_events_ = 0;
  std::uint64_t dropped_errors_ = 0;
  std::optional<Error> last_dropped_error_;
  std::uint64_t ping_counter_ = 0;
  std::optional<std::string> token_;
  Millis heartbeat_interval_{200};
  bool automatic_heartbeat_ = true;
  Clock::time_point last_write_{};
};

}  // namespace kme::client
