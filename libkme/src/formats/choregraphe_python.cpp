// Choregraphe motions: the reader of the Python export of a timeline ("choregraphe-py", .py),
// its names, times and keys lists into keys per joint (choregraphe_keys.hpp makes the motion).
#include <algorithm>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "choregraphe_keys.hpp"
#include "kme/numbers.hpp"

namespace kme::detail::choregraphe {

namespace {

// ---- the Python export -----------------------------------------------------------------------

// a statement's text, read from left to right
class Scanner {
 public:
  explicit Scanner(std::string_view text) : s_(text) {}
  void skip() {
    while (pos_ < s_.size() && (s_[pos_] == ' ' || s_[pos_] == '\t')) ++pos_;
  }
  bool eat(char c) {
    skip();
    if (pos_ >= s_.size() || s_[pos_] != c) return false;
    ++pos_;
    return true;
  }
  bool eat(std::string_view word) {
    skip();
    if (s_.substr(pos_, word.size()) != word) return false;
    pos_ += word.size();
    return true;
  }
  bool at_end() {
    skip();
    return pos_ >= s_.size();
  }
  // a Python number literal: [+-]digits[.digits][(e|E)[+-]digits]
  std::optional<double> number() {
    skip();
    const std::size_t from = pos_;
    std::size_t i = pos_, digits = 0;
    auto digit = [&](std::size_t k) { return k < s_.size() && s_[k] >= '0' && s_[k] <= '9'; };
    if (i < s_.size() && (s_[i] == '+' || s_[i] == '-')) ++i;
    while (digit(i)) ++i, ++digits;
    if (i < s_.size() && s_[i] == '.') {
      ++i;
      while (digit(i)) ++i, ++digits;
    }
    if (digits == 0) return std::nullopt;
    if (i < s_.size() && (s_[i] == 'e' || s_[i] == 'E')) {
      std::size_t k = i + 1;
      if (k < s_.size() && (s_[k] == '+' || s_[k] == '-')) ++k;
      if (!digit(k)) return std::nullopt;
      while (digit(k)) ++k;
      i = k;
    }
    pos_ = i;
    return parse_double(s_.substr(from, i - from));
  }
  // "at column 12 ('abc')" for messages
  std::string where() {
    skip();
    return "at column " + std::to_string(pos_ + 1) +
           (pos_ < s_.size() ? " ('" + excerpt(s_.substr(pos_), 12) + "')" : std::string(" (the end)"));
  }
  std::string_view rest() const { return s_.substr(pos_); }
  // the next character continues a name ("keysX")
  bool word_goes_on() const {
    if (pos_ >= s_.size()) return false;
    const char c = s_[pos_];
    return c == '_' || (c >= '0' && c <= '9') || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z');
  }

 private:
  std::string_view s_;
  std::size_t pos_ = 0;
};

// the lists the export builds, one entry per append in file order; an entry that is not read
// (said) keeps its place, so that the others still pair up
template <class T>
struct Entry {
  T value{};
  int line = 0;
  bool ok = true;
};
struct PyLists {
  std::vector<Entry<std::string>> names;
  std::vector<Entry<std::vector<double>>> times;
  std::vector<Entry<std::vector<Key>>> keys;
  std::size_t numbers = 0;  // times and keys read, at most 2 x kMaxKeys
  int other_types = 0, other_type_line = 0;
  bool too_many() const { return numbers > 2 * kMaxKeys; }
};

// "[1.0, 2.0]" -> the numbers; "" or what is wrong
std::string parse_times(Scanner& s, std::vector<double>& out, PyLists& lists) {
  if (!s.eat('[')) return "expected '[' " + s.where();
  if (s.eat(']')) return "";
  while (true) {
    const auto x = s.number();
    if (!x) return "expected a time in seconds " + s.where();
    if (++lists.numbers > 2 * kMaxKeys) return "more than " + std::to_string(kMaxKeys) + " keys, the most KME reads";
    out.push_back(*x);
    if (s.eat(']')) return "";
    if (!s.eat(',')) return "expected ',' or ']' " + s.where();
    if (s.eat(']')) return "";
  }
}

// "[3, dt, da]" -> the handle; "" or what is wrong
std::string parse_handle(Scanner& s, Handle& h, PyLists& lists, int line) {
  std::optional<double> type, dt, da;
  if (!s.eat('[') || !(type = s.number()) || !s.eat(',') || !(dt = s.number()) || !s.eat(',') || !(da = s.number()) ||
      !s.eat(']'))
    return "expected a handle [type, dtime, dangle] " + s.where();
  if (*type != 3.0 && lists.other_types++ == 0) lists.other_type_line = line;
  h = {*dt, *da};
  return "";
}

// "[a, [a, [3, dt, da], [3, dt, da]], ...]" -> the keys; "" or what is wrong
std::string parse_keys(Scanner& s, std::vector<Key>& out, PyLists& lists, int line) {
  if (!s.eat('[')) return "expected '[' " + s.where();
  if (s.eat(']')) return "";
  while (true) {
    if (++lists.numbers > 2 * kMaxKeys) return "more than " + std::to_string(kMaxKeys) + " keys, the most KME reads";
    Key k;
    k.line = line;
    std::optional<double> angle;
    if (s.eat('[')) {
      if (!(angle = s.number()) || !s.eat(','))
        return "expected a key [angle, [type, dtime, dangle], [...]] " + s.where();
      if (auto e = parse_handle(s, k.in, lists, line); !e.empty()) return e;
      if (!s.eat(',')) return "expected ',' before the second handle " + s.where();
      if (auto e = parse_handle(s, k.out, lists, line); !e.empty()) return e;
      if (!s.eat(']')) return "expected ']' after a key's two handles " + s.where();
      k.in_side = k.out_side = Side::given;
    } else if (!(angle = s.number())) {
      return "expected an angle or a key [angle, [type, dtime, dangle], [type, dtime, dangle]] " + s.where();
    }
    k.value = *angle;
    out.push_back(k);
    if (s.eat(']')) return "";
    if (!s.eat(',')) return "expected ',' or ']' " + s.where();
    if (s.eat(']')) return "";
  }
}

// X.append(...) of one of the three lists, its entry added (not ok when wrong); "" or what is wrong
std::string parse_append(Scanner& s, std::string_view list, PyLists& lists, int line) {
  std::string error;
  bool* ok = nullptr;
  if (list == "names") {
    lists.names.push_back({"", line, true});
    ok = &lists.names.back().ok;
    s.skip();
    const std::string_view rest = s.rest();
    const char quote = rest.empty() ? '\0' : rest.front();
    const std::size_t end = quote == '"' || quote == '\'' ? rest.find(quote, 1) : std::string_view::npos;
    if (end == std::string_view::npos || end == 1) {
      error = "expected a joint name in quotes " + s.where();
    } else {
      lists.names.back().value = std::string(rest.substr(1, end - 1));
      s = Scanner(rest.substr(end + 1));
    }
  } else if (list == "times") {
    lists.times.push_back({{}, line, true});
    ok = &lists.times.back().ok;
    error = parse_times(s, lists.times.back().value, lists);
  } else {
    lists.keys.push_back({{}, line, true});
    ok = &lists.keys.back().ok;
    error = parse_keys(s, lists.keys.back().value, lists, line);
  }
  if (error.empty() && (!s.eat(')') || !s.at_end())) error = "expected ')' and the end of the line " + s.where();
  *ok = error.empty();
  return error;
}

// lines of the export KME has no use for: the imports, the proxy and its call, try/except, and
// the DAInamite course's def/return around the lists
bool ignored_line(std::string_view t) {
  for (std::string_view start : {"from ", "import ", "try:", "except", "print", "pass", "def ", "return"})
    if (t.starts_with(start)) return true;
  return t.find("ALProxy(") != std::string_view::npos || t.find(".angleInterpolation") != std::string_view::npos;
}

// the text before a comment ('#' outside quotes), and how many brackets it leaves open
std::string_view code_of(std::string_view line, int& open) {
  char quote = 0;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quote) {
      if (c == quote) quote = 0;
    } else if (c == '"' || c == '\'') {
      quote = c;
    } else if (c == '#') {
      return line.substr(0, i);
    } else if (c == '(' || c == '[') {
      ++open;
    } else if (c == ')' || c == ']') {
      --open;
    }
  }
  return line;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

// one statement (the lines of a bracket left open joined): what it adds to the lists
void read_statement(std::string_view text, int line, PyLists& lists, const std::string& file, Diagnostics& diags,
                    Errors& error) {
  const std::string_view t = trim(text);
  if (t.empty() || ignored_line(t)) return;
  for (std::string_view list : {"names", "times", "keys"}) {
    Scanner s(t);
    if (!s.eat(list) || s.word_goes_on()) continue;
    if (s.eat('=')) {
      if (!(s.eat("list()") || (s.eat('[') && s.eat(']'))) || !s.at_end()) break;
      const bool had = list == "names"   ? !lists.names.empty()
                       : list == "times" ? !lists.times.empty()
                                         : !lists.keys.empty();
      if (had)
        diags.warn(file, line,
                   std::string(list) + " is made anew: Python forgets what was appended before; KME reads it all");
      return;
    }
    if (!s.eat(".append") || !s.eat('(')) break;
    if (auto fault = parse_append(s, list, lists, line); !fault.empty())
      error(line, std::string(list) + ".append: " + fault +
                      (lists.too_many() ? "; the rest of the file is not read" : "; this joint is skipped"));
    return;
  }
  diags.warn(file, line,
             "'" + excerpt(t) + "' is not a line of a Choregraphe export (names, times or keys .append); ignored",
             "choregraphe-py other", "lines that are not part of a Choregraphe export, ignored");
}

// joint i's three lists -> its track; false when they do not make one (said, unless said already)
bool make_track(const PyLists& lists, std::size_t i, Errors& error, Track& track) {
  const auto& name = lists.names[i];
  const auto& times = lists.times[i];
  const auto& keys = lists.keys[i];
  if (!name.ok || !times.ok || !keys.ok) return false;
  const std::string who = excerpt(name.value) + " (names.append at line " + std::to_string(name.line) + ")";
  if (times.value.size() != keys.value.size() || keys.value.empty()) {
    error(keys.line, who + ": " + std::to_string(times.value.size()) + " times (line " + std::to_string(times.line) +
                         ") and " + std::to_string(keys.value.size()) +
                         " keys; each key needs its time; joint skipped");
    return false;
  }
  track.joint = name.value;
  track.line = name.line;
  track.keys = keys.value;
  for (std::size_t k = 0; k < track.keys.size(); ++k) {
    Key& key = track.keys[k];
    key.time = times.value[k];
    const std::string which = who + ": key " + std::to_string(k + 1) + ": ";
    if (!plausible(key.time) || key.time < 0 || (k > 0 && key.time - track.keys[k - 1].time <= kMerge)) {
      error(times.line, which + "time " + format_double(key.time) + " s is not " +
                            (k > 0 ? "after the one before (" + format_double(track.keys[k - 1].time) + " s)"
                                   : std::string("a time from the start")) +
                            "; times increase, in seconds from the start; joint skipped");
      return false;
    }
    if (!plausible(key.value) || !plausible(key.in.dt) || !plausible(key.in.dvalue) || !plausible(key.out.dt) ||
        !plausible(key.out.dvalue)) {
      error(keys.line, which + "an angle or handle is not a number of at most 1e6; joint skipped");
      return false;
    }
    // [angle, [type, dTime, dAngle] before the key, [type, dTime, dAngle] after it]
    if (key.in.dt > 0 || key.out.dt < 0) {
      error(keys.line, which + "its first handle's dTime must be 0 or less (before the key) and its second's 0 or more "
                               "(after it), not " + format_double(key.in.dt) + " and " + format_double(key.out.dt) +
                               "; joint skipped");
      return false;
    }
  }
  return true;
}

// the lists -> one track per joint; none (said) when they do not pair up
std::vector<Track> tracks_of(const PyLists& lists, const std::string& file, Diagnostics& diags, Errors& error) {
  if (lists.names.empty()) {
    if (!diags.has_errors())
      diags.error(file, 0, "no names.append(\"JOINT\") lines: is this a Choregraphe Python export?");
    return {};
  }
  // the three lists pair up by place, as ALMotion takes them
  const std::size_t count = std::min({lists.names.size(), lists.times.size(), lists.keys.size()});
  if (lists.names.size() != count || lists.times.size() != count || lists.keys.size() != count) {
    const int at = count < lists.names.size()   ? lists.names[count].line
                   : count < lists.times.size() ? lists.times[count].line
                                                : lists.keys[count].line;
    diags.error(file, at,
                std::to_string(lists.names.size()) + " names, " + std::to_string(lists.times.size()) + " times and " +
                    std::to_string(lists.keys.size()) +
                    " keys lists: each joint needs one names.append, one times.append and one keys.append, "
                    "and joint " +
                    std::to_string(count + 1) + " lacks one, so they do not pair up; not read");
    return {};
  }
  if (lists.other_types > 0)
    diags.warn(file, lists.other_type_line,
               std::to_string(lists.other_types) + " handle" + (lists.other_types > 1 ? "s have" : " has") +
                   " a type other than 3 (Choregraphe's); read as the Bezier handle [dtime, dangle] given");
  std::vector<Track> tracks;
  std::unordered_map<std::string, int> named;  // joint -> the line of its names.append
  for (std::size_t i = 0; i < count; ++i) {
    Track track;
    if (!make_track(lists, i, error, track)) continue;
    if (const auto [twin, first] = named.emplace(track.joint, track.line); !first) {
      error(track.line, excerpt(track.joint) + " again (first at line " + std::to_string(twin->second) +
                            "); each joint has one list of keys; this one skipped");
      continue;
    }
    resolve_tangents(track.keys);
    tracks.push_back(std::move(track));
  }
  return tracks;
}

}  // namespace

MotionReadResult read_python(std::string_view text, const std::string& file, const RobotDescription* robot,
                             const MotionReadOptions&) {
  MotionReadResult result;
  auto& diags = result.diagnostics;
  if (text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3);
  PyLists lists;
  Errors error(file, diags);
  LineCursor lines(text);
  TextLine line;
  std::string statement;  // a statement over several lines (a bracket left open), joined
  int open = 0, first = 0;
  while (!lists.too_many() && lines.next(line)) {
    if (!is_text(line.text)) {
      error(line.number, "not a text line; skipped");
      continue;
    }
    const std::string_view code = code_of(line.text, open);
    if (open <= 0 && statement.empty()) {
      read_statement(code, line.number, lists, file, diags, error);
    } else {
      if (statement.empty()) first = line.number;
      statement.append(code).push_back(' ');
      if (open <= 0) {
        read_statement(statement, first, lists, file, diags, error);
        statement.clear();
      }
    }
    open = std::max(open, 0);
  }
  if (!statement.empty() && !lists.too_many())
    diags.error(file, first, "a bracket opened here is never closed; the statement is not read");
  auto tracks = lists.too_many() ? std::vector<Track>{} : tracks_of(lists, file, diags, error);
  lists = {};
  error.finish();
  if (!tracks.empty()) build_motion(std::move(tracks), file, robot, {"the joints of its names.append lines"}, result);
  return result;
}

}  // namespace kme::detail::choregraphe
