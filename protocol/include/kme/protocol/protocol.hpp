// The KME wire protocol (docs/protocol.md): line framing, message parsing and formatting.
// Pure functions and small classes: no sockets here, so both ends can be unit-tested.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "kme/motion.hpp"

namespace kme::protocol {

inline constexpr int version = 7;  // docs/protocol.md, Versions
inline constexpr std::size_t max_line_bytes = 4096;  // including the terminator
inline constexpr std::size_t max_motion_poses = 10000;

// error codes of docs/protocol.md
enum Code : int {
  malformed = 400,
  wrong_count = 401,
  not_finite = 402,
  not_in_control = 403,
  unknown_command = 404,
  idle = 408,
  conflict = 409,
  too_long = 413,
  out_of_range = 422,
  too_many_sessions = 429,
  not_supported = 501,
  backend_failed = 503,
  server_full = 507,
};

struct Error {
  int code = malformed;
  std::string text;
};
// "error <code> <text>"
std::string error_line(int code, const std::string& text);
std::string error_line(const Error& e);

// splits a byte stream into lines: \n ends a line, \r before it and \0 around it are dropped;
// a line longer than max_line_bytes is reported once as overlong and skipped up to its end
class LineFramer {
 public:
  struct Line {
    std::string text;
    bool overlong = false;  // text is empty; the line was discarded
  };
  explicit LineFramer(std::size_t max_bytes = max_line_bytes) : max_(max_bytes) {}
  void feed(std::string_view bytes, std::vector<Line>& out);
  // bytes held for an unfinished line
  std::size_t pending() const { return buffer_.size(); }

 private:
  std::size_t max_;
  std::string buffer_;
  bool discarding_ = false;
};

// a line split at '%': word is what comes before the first '%' (the whole line if none)
struct Message {
  std::string word;
  std::vector<std::string> fields;
  bool is_error = false;  // "error <code> <text>"
  int error_code = 0;
  std::string error_text;
};
Message parse(std::string_view line);

// a finite number, or an Error naming the field
std::optional<double> parse_number(const std::string& field, const std::string& what, Error* error);

// joint values from fields[first, first + joints); allow_partial lets "" or "-" leave a joint unset
std::optional<PoseValues> parse_pose(const std::vector<std::string>& fields, std::size_t first, std::size_t joints,
                                     bool allow_partial, Error* error);

// "word%v1%...%vN" with shortest round-trip numbers (unset joints as empty fields)
std::string pose_line(std::string_view word, const std::vector<double>& values);
std::string pose_line(std::string_view word, const PoseValues& values);
// the original client's format: values with 3 decimals, the time with 2 ("play%0.253%...%1.00")
std::string legacy_play_line(const std::vector<double>& values, double seconds);
// version 2: a pose's interpolation kind and Bezier handles after motion_add's values and time:
//   motion_add%v1%...%vN%t[%<kind>[%<joint>:<in dt>:<in dvalue>:<out dt>:<out dvalue>]...]
// (joint: 0-based wire index); a linear pose without handles is written as in version 1.
// the fields after the time, for pose's kind and handles ("" fields when linear without handles)
std::vector<std::string> pose_shape_fields(const Pose& pose);
// reads fields[first, end) into pose.interpolation and pose.handles (joints: the robot's count);
// no fields leave the pose linear without handles. false and *error on a bad field
bool parse_pose_shape(const std::vector<std::string>& fields, std::size_t first, std::size_t joints, Pose* pose,
                      Error* error);
// handle fields alone (motion_handles%<index>%<handle>...): appended to pose.handles
bool parse_handle_fields(const std::vector<std::string>& fields, std::size_t first, std::size_t joints, Pose* pose,
                         Error* error);

// "word%f1%f2..." joining fields
std::string join(std::string_view word, const std::vector<std::string>& fields);

}  // namespace kme::protocol
