// Choregraphe motions: the reader of the timeline itself in a behaviour (.xar), an animation
// (.anim) or a QiSDK animation (.qianim), its curves into keys per joint (choregraphe_keys.hpp
// makes the motion).
#include <algorithm>
#include <cmath>
#include <optional>
#include <pugixml.hpp>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "choregraphe_keys.hpp"
#include "kme/numbers.hpp"

namespace kme::detail::choregraphe {

namespace {

// ---- the timeline: .xar, .anim, .qianim ------------------------------------------------------

// one timeline of a file: its curves and where its frame rate and range are said
struct Timeline {
  pugi::xml_node curves;  // <ActuatorList> (xar, anim) or <Animation> (qianim)
  pugi::xml_node clock;   // the element with fps, start_frame, end_frame
  std::string label;      // the box's name (xar), "animation" otherwise
};

// the frame rate and the range Choregraphe plays (a .qianim: each curve its own rate, from frame 0)
struct Clock {
  double fps = 25;
  long long start = 0;
  std::optional<double> end;  // s after the start: where the timeline stops
};

// the rate every curve of a .qianim has, 0 when they differ (poses are then named by number)
double shared_rate(pugi::xml_node curves) {
  std::optional<double> rate;
  for (auto c : curves.children("ActuatorCurve")) {
    const auto f = parse_double(c.attribute("fps").value());
    if (!f || (rate && *rate != *f)) return 0;
    rate = f;
  }
  return rate.value_or(0);
}

class TimelineReader {
 public:
  TimelineReader(std::string_view text, const std::string& file, Diagnostics& diags)
      : text_(text), file_(file), diags_(diags), error_(file, diags), lines_(text) {}
  void read(const RobotDescription* robot, const MotionReadOptions& options, MotionReadResult& result);

 private:
  int line_at(std::ptrdiff_t offset) const { return lines_.line_at(offset); }
  int line_of(pugi::xml_node node) const { return line_at(node.offset_debug()); }
  std::vector<Timeline> find_timelines(pugi::xml_node root);
  std::optional<std::size_t> choose(const std::vector<Timeline>& timelines, const std::string& wanted);
  std::optional<Clock> clock_of(pugi::xml_node clock);
  std::vector<Track> read_tracks(pugi::xml_node curves, const Clock& clock);
  std::optional<Track> read_curve(pugi::xml_node curve, const Clock& clock);
  std::optional<double> unit_scale(pugi::xml_node curve, const std::string& joint);
  bool read_key(pugi::xml_node node, const Clock& clock, double scale, Key& key);
  void keep_played(Track& track, const Clock& clock);
  void say_left_out(const Clock& clock);

  std::string_view text_;
  const std::string& file_;
  Diagnostics& diags_;
  Errors error_;  // of a key or a curve
  LineIndex lines_;
  bool qianim_ = false;
  // what is left out, said once each: how many, and the line of the first
  std::vector<std::string> muted_;
  int muted_line_ = 0, constants_ = 0, constant_line_ = 0, duplicates_ = 0, duplicate_line_ = 0;
  int before_start_ = 0, before_line_ = 0, after_end_ = 0, after_line_ = 0;
};

// the timelines with curves, in file order (iteratively: a file nested a million deep is no risk)
std::vector<Timeline> TimelineReader::find_timelines(pugi::xml_node root) {
  std::vector<Timeline> found;
  if (qianim_) {
    if (root.child("ActuatorCurve")) found.push_back({root, root, "animation"});
    return found;
  }
  struct Walker : pugi::xml_tree_walker {
    std::vector<pugi::xml_node> lists;
    bool for_each(pugi::xml_node& node) override {
      if (std::string_view(node.name()) == "ActuatorList" && node.child("ActuatorCurve")) lists.push_back(node);
      return true;
    }
  } walker;
  root.traverse(walker);
  for (auto list : walker.lists) {
    std::string label = std::string_view(root.name()) == "Animation" ? "animation" : "";
    // its box: two levels up in Choregraphe's files (Box > Timeline > ActuatorList); a few more
    // are looked at, never a hostile file's million
    auto up = list.parent();
    for (int level = 0; up && label.empty() && level < 8; ++level, up = up.parent())
      if (std::string_view(up.name()) == "Box") label = up.attribute("name").value();
    if (label.empty()) label = "timeline " + std::to_string(found.size() + 1);
    found.push_back({list, list.parent(), label});
  }
  // a name said before (Choregraphe names every new box "Timeline") gets its number
  std::unordered_map<std::string, int> said;
  for (std::size_t i = 0; i < found.size(); ++i)
    if (said[found[i].label]++ > 0) found[i].label += " (" + std::to_string(i + 1) + ")";
  return found;
}

// the timeline `wanted` names (its label or its number from 1), else the only one; nullopt (said)
std::optional<std::size_t> TimelineReader::choose(const std::vector<Timeline>& timelines, const std::string& wanted) {
  if (timelines.size() == 1 && wanted.empty()) return 0;
  const auto named =
      std::find_if(timelines.begin(), timelines.end(), [&](const Timeline& t) { return t.label == wanted; });
  if (!wanted.empty() && named != timelines.end()) return static_cast<std::size_t>(named - timelines.begin());
  if (const auto number = parse_integer(wanted, 1, static_cast<long long>(timelines.size())))
    return static_cast<std::size_t>(*number - 1);
  std::string list;
  for (std::size_t i = 0; i < timelines.size() && i < 20; ++i) list += (i ? ", " : "") + timelines[i].label;
  diags_.error(file_, 0,
               (wanted.empty() ? "this file holds " : "no timeline '" + excerpt(wanted) + "'; the file holds ") +
                   std::to_string(timelines.size()) + " timeline" + (timelines.size() > 1 ? "s" : "") +
                   " with motion: " + list + (timelines.size() > 20 ? ", ..." : "") +
                   "; say which with --motion NAME (or its number from 1)");
  return std::nullopt;
}

// fps, start_frame and end_frame of a <Timeline> or an .anim's <Animation>; nullopt (said) when
// they are not numbers or Choregraphe plays nothing
std::optional<Clock> TimelineReader::clock_of(pugi::xml_node clock) {
  if (qianim_) return Clock{};
  const auto rate = parse_integer(clock.attribute("fps").as_string("25"), 1, 100000);
  const auto from = parse_integer(clock.attribute("start_frame").as_string("0"), -1000000000, 1000000000);
  const auto to = parse_integer(clock.attribute("end_frame").as_string("-1"), -1000000000, 1000000000);
  if (!rate || !from || !to) {
    diags_.error(file_, line_of(clock),
                 "<" + std::string(clock.name()) +
                     ">: fps (1 to 100000), start_frame and end_frame are whole numbers; not read");
    return std::nullopt;
  }
  if (*to >= 1 && *to <= *from) {
    diags_.error(file_, line_of(clock),
                 "end_frame " + std::to_string(*to) + " is not after start_frame " + std::to_string(*from) +
                     ": Choregraphe plays nothing of it");
    return std::nullopt;
  }
  // end_frame -1 (or 0): to the last key
  return Clock{double(*rate), *from,
               *to >= 1 ? std::optional<double>(double(*to - *from) / double(*rate)) : std::nullopt};
}

// the unit's factor to KME's: degrees to rad; percent (hands 0..1), radian, dimensionless and
// meter as they are; nullopt (said) for a .qianim unit libalmath refuses
std::optional<double> TimelineReader::unit_scale(pugi::xml_node curve, const std::string& joint) {
  const std::string_view unit = curve.attribute("unit").value();
  const bool hand = joint == "LHand" || joint == "RHand";
  if (qianim_) {
    if (unit == "degree") return kDegree;
    if (unit == "radian" || unit == "dimensionless" || unit == "meter") return 1.0;
    error_(line_of(curve),
           joint + ": unit '" + excerpt(unit) + "' is not degree, radian, dimensionless or meter; curve skipped");
    return std::nullopt;
  }
  if (unit == "1") return 1.0;
  if (unit == "0") return kDegree;
  if (unit != "None" && !unit.empty())
    diags_.warn(file_, line_of(curve),
                joint + ": unit '" + excerpt(unit) +
                    "' is neither 0 (degree) nor 1 (percent); "
                    "read as Choregraphe reads it: degrees, a hand 0..1");
  return hand ? 1.0 : kDegree;
}

// one <Key>: frame, value and tangents; false (said) when it is not one Choregraphe plays
bool TimelineReader::read_key(pugi::xml_node node, const Clock& clock, double scale, Key& key) {
  key.line = line_of(node);
  const double fps = clock.fps;
  const auto start = double(clock.start);
  const auto frame = parse_double(node.attribute("frame").value());
  const auto value = parse_double(node.attribute("value").value());
  // a timeline's frames are whole (libqicore keeps them as int); a .qianim's from 0
  if (!frame || (qianim_ ? *frame < 0 : *frame != std::floor(*frame)) || !plausible((*frame - start) / fps)) {
    error_(key.line, std::string("a <Key> needs a frame, ") + (qianim_ ? "a number from 0" : "a whole number") +
                         " within 1e6 s of the start; key skipped");
    return false;
  }
  if (!value || !plausible(*value * scale)) {
    error_(key.line, "a <Key>'s value '" + excerpt(node.attribute("value").value()) +
                         "' is not a number of at most 1e6; key skipped");
    return false;
  }
  key.time = (*frame - start) / fps;
  key.value = *value * scale;
  int count = 0;
  for (auto t : node.children("Tangent")) {
    ++count;
    const std::string_view side = t.attribute("side").value(), type = t.attribute("interpType").value();
    const bool left = side == "left";
    if (!left && side != "right") {
      error_(line_of(t), "a <Tangent>'s side is 'left' or 'right', not '" + excerpt(side) + "'; key skipped");
      return false;
    }
    Side kind = Side::given;
    if (!qianim_ && type == "linear")
      kind = Side::linear;
    else if (!qianim_ && type == "constant")
      kind = Side::constant;
    else if (!qianim_ && type != "bezier") {
      error_(line_of(t), "a <Tangent>'s interpType is bezier, linear or constant, not '" + excerpt(type) +
                             "' (Choregraphe refuses the key); key skipped");
      return false;
    }
    if (kind == Side::constant && constants_++ == 0) constant_line_ = line_of(t);
    Handle h;
    if (kind == Side::given) {
      const auto x = parse_double(t.attribute("abscissaParam").value());
      const auto y = parse_double(t.attribute("ordinateParam").value());
      if (!x || !y || !plausible(*x / fps) || !plausible(*y * scale)) {
        error_(line_of(t),
               "a <Tangent> needs abscissaParam (frames) and ordinateParam, numbers of at most "
               "1e6; key skipped");
        return false;
      }
      h = {*x / fps, *y * scale};
      // a left handle reaches back in time, a right one forward (libalmath's qianim check)
      if (left ? h.dt > 0 : h.dt < 0) {
        error_(line_of(t), std::string("a ") + (left ? "left" : "right") + " <Tangent>'s abscissaParam must be " +
                               (left ? "0 or less" : "0 or more") + ", not " + excerpt(t.attribute("abscissaParam").value()) +
                               " (a handle cannot point the other way in time); key skipped");
        return false;
      }
    }
    (left ? key.in : key.out) = h;
    (left ? key.in_side : key.out_side) = kind;
  }
  if (!qianim_ && count != 0 && (count != 2 || key.in_side == Side::automatic || key.out_side == Side::automatic)) {
    error_(key.line,
           "a <Key> has no <Tangent> or two, a left and a right (Choregraphe refuses the key); "
           "key skipped");
    return false;
  }
  return true;
}

// one <ActuatorCurve> -> its track, keys in s from the start and rad; nullopt when muted or
// unreadable (said)
std::optional<Track> TimelineReader::read_curve(pugi::xml_node curve, const Clock& clock) {
  Track track;
  track.joint = curve.attribute("actuator").value();
  track.line = line_of(curve);
  if (track.joint.empty()) {
    error_(track.line, "an <ActuatorCurve> without an actuator (the joint it moves); curve skipped");
    return std::nullopt;
  }
  const std::string_view mute = curve.attribute("mute").value();
  if (mute == "1" || mute == "true") {
    if (muted_.empty()) muted_line_ = track.line;
    muted_.push_back(track.joint);
    return std::nullopt;
  }
  const auto scale = unit_scale(curve, track.joint);
  if (!scale) return std::nullopt;
  for (auto node : curve.children("Key")) {
    Key key;
    if (read_key(node, clock, *scale, key)) track.keys.push_back(key);
  }
  // by frame; a frame said twice is the first one's (Choregraphe keeps one key a frame)
  std::stable_sort(track.keys.begin(), track.keys.end(), [](const Key& a, const Key& b) { return a.time < b.time; });
  const auto twin = std::unique(track.keys.begin(), track.keys.end(), [&](const Key& a, const Key& b) {
    if (b.time - a.time > kMerge) return false;
    if (duplicates_++ == 0) duplicate_line_ = b.line;
    return true;
  });
  track.keys.erase(twin, track.keys.end());
  // the tangents of all its keys, as Choregraphe computes them before it plays a range of them
  resolve_tangents(track.keys);
  keep_played(track, clock);
  if (track.keys.empty()) return std::nullopt;
  return track;
}

// the keys Choregraphe plays: from start_frame on, and to end_frame, where it stops the motion (a
// segment across it is cut there)
void TimelineReader::keep_played(Track& track, const Clock& clock) {
  auto& keys = track.keys;
  const auto first = std::find_if(keys.begin(), keys.end(), [](const Key& k) { return k.time >= -kMerge; });
  if (first != keys.begin() && before_start_++ == 0) before_line_ = keys.front().line;
  keys.erase(keys.begin(), first);
  if (!clock.end) return;
  const double end = *clock.end;
  auto past = std::find_if(keys.begin(), keys.end(), [&](const Key& k) { return k.time > end + kMerge; });
  if (past == keys.end()) return;
  if (after_end_++ == 0) after_line_ = past->line;
  if (past != keys.begin() && past[-1].time < end - kMerge) {
    const double at[] = {end};
    Key cut = cut_segment(past[-1], *past, at).front();
    cut.line = past->line;
    *past++ = cut;
  }
  keys.erase(past, keys.end());
}

// the curves of one timeline, each joint once
std::vector<Track> TimelineReader::read_tracks(pugi::xml_node curves, const Clock& clock) {
  std::vector<Track> tracks;
  std::unordered_map<std::string, int> seen;  // joint -> the line of its curve
  for (auto curve : curves.children("ActuatorCurve")) {
    Clock own = clock;
    if (qianim_) {
      const auto f = parse_double(curve.attribute("fps").value());
      if (!f || !(*f > 0) || *f > 100000) {
        error_(line_of(curve), "an <ActuatorCurve> of a .qianim needs its fps, above 0; curve skipped");
        continue;
      }
      own.fps = *f;
    }
    auto track = read_curve(curve, own);
    if (!track) continue;
    if (const auto [twin, first] = seen.emplace(track->joint, track->line); !first) {
      error_(track->line, excerpt(track->joint) + " has a second curve (the first at line " +
                              std::to_string(twin->second) + "); this one skipped");
      continue;
    }
    tracks.push_back(std::move(*track));
  }
  return tracks;
}

// what Choregraphe does not play, or KME cannot, said once each
void TimelineReader::say_left_out(const Clock& clock) {
  auto count = [](int n, const char* one, const char* many) { return std::to_string(n) + " " + (n > 1 ? many : one); };
  if (!muted_.empty())
    diags_.warn(file_, muted_line_,
                count(int(muted_.size()), "muted curve", "muted curves") + " (" + some_names(muted_) +
                    ") not read, as Choregraphe does not play them");
  if (constants_ > 0)
    diags_.warn(file_, constant_line_,
                count(constants_, "constant tangent", "constant tangents") +
                    ": Choregraphe steps there, KME has no step and eases (a flat handle a third "
                    "of the gap)");
  if (duplicates_ > 0)
    diags_.warn(file_, duplicate_line_,
                count(duplicates_, "key", "keys") + " at a frame its curve has a key at already; the first is read");
  if (before_start_ > 0)
    diags_.warn(file_, before_line_,
                count(before_start_, "curve has", "curves have") + " keys before start_frame " +
                    std::to_string(clock.start) + ": not read, as Choregraphe plays from start_frame");
  if (after_end_ > 0)
    diags_.warn(file_, after_line_,
                count(after_end_, "curve has", "curves have") +
                    " keys after end_frame: cut there, where Choregraphe stops the motion");
}

void TimelineReader::read(const RobotDescription* robot, const MotionReadOptions& options, MotionReadResult& result) {
  pugi::xml_document doc;
  const auto parsed = doc.load_buffer(text_.data(), text_.size(), pugi::parse_default, pugi::encoding_auto);
  if (!parsed) {
    diags_.error(file_, line_at(parsed.offset),
                 std::string("not well-formed XML: ") + parsed.description() +
                     "; is this a Choregraphe .xar, .anim or .qianim file?");
    return;
  }
  const pugi::xml_node root = doc.document_element();
  const std::string_view root_name = root.name(), version = root.attribute("typeVersion").value();
  qianim_ = root_name == "Animation" && root.attribute("typeVersion");
  if (qianim_ && version != "2.0") {
    diags_.error(file_, line_of(root),
                 "a .qianim animation of typeVersion '" + excerpt(version) + "': KME reads 2.0, the one QiSDK plays");
    return;
  }
  if (root_name != "ChoregrapheProject" && root_name != "Animation")
    diags_.warn(file_, line_of(root),
                "the root element is <" + excerpt(root_name) +
                    ">, not <ChoregrapheProject> (.xar) or <Animation> (.anim, .qianim); "
                    "its timelines are read");
  const auto timelines = find_timelines(root);
  for (const auto& t : timelines) result.motions_in_file.push_back(t.label);
  if (timelines.empty()) {
    diags_.error(file_, line_of(root),
                 "no timeline with motion: no <ActuatorCurve> in an <ActuatorList>" +
                     std::string(qianim_ ? " (a .qianim has them under <Animation>)" : ""));
    return;
  }
  const auto chosen = choose(timelines, options.motion);
  if (!chosen) return;
  const Timeline& t = timelines[*chosen];
  const auto clock = clock_of(t.clock);
  if (!clock) return;
  auto tracks = read_tracks(t.curves, *clock);
  error_.finish();
  say_left_out(*clock);
  const Shape shape{"the joints of its curves", qianim_ ? shared_rate(t.curves) : clock->fps, clock->start};
  build_motion(std::move(tracks), file_, robot, shape, result);
}

}  // namespace

MotionReadResult read_timeline(std::string_view bytes, const std::string& file, const RobotDescription* robot,
                               const MotionReadOptions& options) {
  MotionReadResult result;
  TimelineReader reader(bytes, file, result.diagnostics);
  reader.read(robot, options, result);
  return result;
}

}  // namespace kme::detail::choregraphe
