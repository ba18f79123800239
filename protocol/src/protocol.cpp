#include "kme/protocol/protocol.hpp"

#include <cmath>

#include "kme/numbers.hpp"

namespace kme::protocol {

std::string error_line(int code, const std::string& text) {
  // an error text stays on one line
  std::string clean = text;
  for (auto& c : clean)
    if (c == '\n' || c == '\r' || c == '\0') c = ' ';
  return "error " + std::to_string(code) + " " + clean;
}

std::string error_line(const Error& e) { return error_line(e.code, e.text); }

void LineFramer::feed(std::string_view bytes, std::vector<Line>& out) {
  for (char c : bytes) {
    if (c == '\n') {
      if (discarding_) {
        discarding_ = false;
      } else {
        // drop \r before \n and NULs around the line
        std::string_view t = buffer_;
        while (!t.empty() && (t.back() == '\r' || t.back() == '\0')) t.remove_suffix(1);
        while (!t.empty() && t.front() == '\0') t.remove_prefix(1);
        out.push_back({std::string(t), false});
      }
      buffer_.clear();
      continue;
    }
    if (discarding_) continue;
    // a NUL between lines (the original server's "\n\0") is not part of the next line
    if (c == '\0' && buffer_.empty()) continue;
    // the terminator counts towards the limit
    if (buffer_.size() + 1 >= max_) {
      out.push_back({std::string(), true});
      buffer_.clear();
      discarding_ = true;
      continue;
    }
    buffer_.push_back(c);
  }
}

Message parse(std::string_view line) {
  Message m;
  while (!line.empty() && (line.back() == ' ' || line.back() == '\t')) line.remove_suffix(1);
  while (!line.empty() && (line.front() == ' ' || line.front() == '\t')) line.remove_prefix(1);
  // "error <code> <text>"
  if (line.rfind("error ", 0) == 0) {
    m.word = "error";
    m.is_error = true;
    auto rest = line.substr(6);
    auto space = rest.find(' ');
    // a code is three digits; anything else (1e300, -5, nan) is kept as 0, never cast
    m.error_code = static_cast<int>(parse_integer(rest.substr(0, space), 0, 999).value_or(0));
    m.error_text = space == std::string_view::npos ? "" : std::string(rest.substr(space + 1));
    return m;
  }
  auto percent = line.find('%');
  m.word = std::string(line.substr(0, percent));
  if (percent == std::string_view::npos) return m;
  auto rest = line.substr(percent + 1);
  while (true) {
    auto next = rest.find('%');
    m.fields.emplace_back(rest.substr(0, next));
    if (next == std::string_view::npos) break;
    rest.remove_prefix(next + 1);
  }
  return m;
}

std::optional<double> parse_number(const std::string& field, const std::string& what, Error* error) {
  auto v = parse_double(field);
  if (!v) {
    if (error) *error = {malformed, what + " '" + excerpt(field) + "' is not a number"};
    return std::nullopt;
  }
  if (!std::isfinite(*v)) {
    if (error && !std::isnan(*v) && spells_too_large(field))
      *error = {not_finite, what + " '" + excerpt(field) + "' is beyond the range of numbers (about 1.8e308)"};
    else if (error)
      *error = {not_finite, what + " is " + excerpt(field) + ", not a finite number"};
    return std::nullopt;
  }
  return v;
}

std::optional<PoseValues> parse_pose(const std::vector<std::string>& fields, std::size_t first, std::size_t joints,
                                     bool allow_partial, Error* error) {
  if (fields.size() < first || fields.size() - first != joints) {
    if (error)
      *error = {wrong_count, "expected " + std::to_string(joints) + " joint values, got " +
                                 std::to_string(fields.size() < first ? 0 : fields.size() - first)};
    return std::nullopt;
  }
  PoseValues values(joints);
  for (std::size_t j = 0; j < joints; ++j) {
    const auto& f = fields[first + j];
    if (allow_partial && (f.empty() || f == "-")) continue;
    auto v = parse_number(f, "value " + std::to_string(j + 1), error);
    if (!v) return std::nullopt;
    values[j] = *v;
  }
  return values;
}

std::string pose_line(std::string_view word, const std::vector<double>& values) {
  std::string out(word);
  for (double v : values) out += "%" + format_double(v);
  return out;
}

std::string pose_line(std::string_view word, const PoseValues& values) {
  std::string out(word);
  for (const auto& v : values) out += "%" + (v ? format_double(*v) : std::string());
  return out;
}

std::string legacy_play_line(const std::vector<double>& values, double seconds) {
  std::string out = "play";
  for (double v : values) out += "%" + format_fixed(v, 3);
  return out + "%" + format_fixed(seconds, 2);
}

std::vector<std::string> pose_shape_fields(const Pose& pose) {
  std::vector<std::string> out;
  if (pose.interpolation == Interpolation::linear && !pose.has_handles()) return out;
  out.emplace_back(to_string(pose.interpolation));
  for (std::size_t j = 0; j < pose.handles.size(); ++j) {
    const auto& h = pose.handles[j];
    if (!h) continue;
    out.push_back(std::to_string(j) + ":" + format_double(h->in.dt) + ":" + format_double(h->in.dvalue) + ":" +
                  format_double(h->out.dt) + ":" + format_double(h->out.dvalue));
  }
  return out;
}

bool parse_handle_fields(const std::vector<std::string>& fields, std::size_t first, std::size_t joints, Pose* pose,
                         Error* error) {
  for (std::size_t i = first; i < fields.size(); ++i) {
    const std::string& f = fields[i];
    const std::string what = "handle '" + excerpt(f) + "'";
    std::vector<std::string> parts;
    for (std::size_t cut = 0;;) {
      const auto next = f.find(':', cut);
      parts.push_back(f.substr(cut, next == std::string::npos ? std::string::npos : next - cut));
      if (next == std::string::npos) break;
      cut = next + 1;
    }
    if (parts.size() != 5) {
      if (error) *error = {malformed, what + " is not <joint>:<in dt>:<in dvalue>:<out dt>:<out dvalue>"};
      return false;
    }
    const auto joint = parse_double(parts[0]);
    if (!joint || *joint < 0 || *joint >= static_cast<double>(joints) || *joint != static_cast<double>(static_cast<long>(*joint))) {
      if (error) *error = {malformed, what + ": the joint must be an index 0.." + std::to_string(joints - 1)};
      return false;
    }
    double v[4];
    for (int k = 0; k < 4; ++k) {
      auto n = parse_number(parts[static_cast<std::size_t>(k) + 1], what, error);
      if (!n) return false;
      v[k] = *n;
    }
    if (v[0] > 0 || v[2] < 0) {
      if (error) *error = {out_of_range, what + ": the in handle's dt must be <= 0 and the out handle's >= 0"};
      return false;
    }
    pose->handles.resize(joints);
    pose->handles[static_cast<std::size_t>(*joint)] = JointHandles{{v[0], v[1]}, {v[2], v[3]}};
  }
  return true;
}

bool parse_pose_shape(const std::vector<std::string>& fields, std::size_t first, std::size_t joints, Pose* pose,
                      Error* error) {
  pose->interpolation = Interpolation::linear;
  if (first >= fields.size()) return true;
  auto kind = parse_interpolation(fields[first]);
  if (!kind) {
    if (error)
      *error = {malformed, "interpolation '" + excerpt(fields[first]) + "' unknown (" + interpolation_names() + ")"};
    return false;
  }
  pose->interpolation = *kind;
  return parse_handle_fields(fields, first + 1, joints, pose, error);
}

std::string join(std::string_view word, const std::vector<std::string>& fields) {
  std::string out(word);
  for (const auto& f : fields) out += "%" + f;
  return out;
}

}  // namespace kme::protocol
