// Choregraphe motions: what both readers share (choregraphe_keys.hpp): the handles of keys without
// one (bezier_auto), a joint's curve cut at other joints' times, and the motion made of keys per
// joint, for the robot chosen.
#include <algorithm>
#include <array>
#include <cmath>
#include <span>

#include "choregraphe_keys.hpp"
#include "kme/interpolation/bezier.hpp"
#include "kme/numbers.hpp"

namespace kme::detail::choregraphe {

namespace {

struct Point {
  double x, y;
};
Point lerp(Point a, Point b, double t) { return {a.x + (b.x - a.x) * t, a.y + (b.y - a.y) * t}; }
// the polar form of the cubic with control points p at (a, b, c): its pieces' control points
Point blossom(const std::array<Point, 4>& p, double a, double b, double c) {
  const Point q0 = lerp(p[0], p[1], a), q1 = lerp(p[1], p[2], a), q2 = lerp(p[2], p[3], a);
  return lerp(lerp(q0, q1, b), lerp(q1, q2, b), c);
}

bool same_keys(const Track& a, const Track& b) {
  if (a.keys.size() != b.keys.size()) return false;
  for (std::size_t i = 0; i < a.keys.size(); ++i)
    if (std::abs(a.keys[i].time - b.keys[i].time) > kMerge || std::abs(a.keys[i].value - b.keys[i].value) > 1e-6)
      return false;
  return true;
}

// the robot: the one given, else the bundled one with these joints (less RHipYawPitch, which is
// LHipYawPitch's motor); false after saying why there is none
bool choose_robot(const std::vector<Track>& tracks, const RobotDescription* robot, const std::string& file,
                  const Shape& shape, MotionReadResult& result) {
  if (robot) {
    result.robot = *robot;
    result.choice = RobotChoice::given;
    return true;
  }
  std::vector<std::string> names, but_rhyp;
  for (const auto& t : tracks) {
    names.push_back(t.joint);
    if (t.joint != "RHipYawPitch") but_rhyp.push_back(t.joint);
  }
  result.robot = bundled_robot_with_joints(names);
  if (!result.robot && but_rhyp.size() < names.size() && !but_rhyp.empty())
    result.robot = bundled_robot_with_joints(but_rhyp);
  if (!result.robot) {
    result.diagnostics.error(file, tracks.front().line,
                             "no bundled robot has the joints of this motion (" + some_names(names) +
                                 "); say --robot (a description with these NAOqi joint names)");
    return false;
  }
  result.choice = RobotChoice::joint_names;
  result.robot_note = shape.joints_from;
  return true;
}

// one motor drives both HipYawPitch joints: whichever the file gives, both get it (the robot
// plays LHipYawPitch's when they differ, said); joints the robot lacks are dropped, said once
void fit_to_robot(std::vector<Track>& tracks, const RobotDescription& r, const std::string& file, Diagnostics& diags) {
  auto find = [&](std::string_view name) {
    for (auto& t : tracks)
      if (t.joint == name) return &t;
    return static_cast<Track*>(nullptr);
  };
  const bool robot_l = r.index_of("LHipYawPitch") >= 0, robot_r = r.index_of("RHipYawPitch") >= 0;
  Track* left = find("LHipYawPitch");
  Track* right = find("RHipYawPitch");
  if (left && right && robot_l && !same_keys(*left, *right))
    diags.warn(file, right->line,
               "RHipYawPitch's keys differ from LHipYawPitch's (line " + std::to_string(left->line) +
                   "); one motor drives both, and robot " + r.name + " plays LHipYawPitch's");
  if (left && !right && robot_r) {
    Track copy = *left;
    copy.joint = "RHipYawPitch";
    tracks.push_back(std::move(copy));
  } else if (right && !left && robot_l) {
    Track copy = *right;
    copy.joint = "LHipYawPitch";
    tracks.push_back(std::move(copy));
  }
  std::vector<std::string> dropped;
  const bool rhyp_is_lhyp = robot_l && !robot_r;
  std::erase_if(tracks, [&](const Track& t) {
    if (r.index_of(t.joint) >= 0) return false;
    if (!(t.joint == "RHipYawPitch" && rhyp_is_lhyp)) dropped.push_back(t.joint);
    return true;
  });
  if (!dropped.empty())
    diags.warn(file, 0,
               "robot " + r.name + " has no " + some_names(dropped) +
                   (dropped.size() > 4 ? " (" + std::to_string(dropped.size()) + " joints)" : "") + ": " +
                   (dropped.size() > 1 ? "those joints are" : "that joint is") + " not kept");
}

// the poses' times: every key's, those within kMerge of the first of a run made one
std::vector<double> pose_times(const std::vector<Track>& tracks) {
  std::vector<double> all;
  for (const auto& t : tracks)
    for (const auto& k : t.keys) all.push_back(k.time);
  std::sort(all.begin(), all.end());
  std::vector<double> times;
  for (double t : all)
    if (times.empty() || t - times.back() > kMerge) times.push_back(t);
  return times;
}

// one joint's keys into the poses at `times` (joint j): at its keys, and between two of them on its
// own curve (cut_segment); before its first key and after its last the joint stays unset
void place_track(Track& track, std::size_t j, const std::vector<double>& times, Motion& motion) {
  auto set = [&](std::size_t p, const Key& k) {
    Pose& pose = motion.poses[p];
    pose.values[j] = k.value;
    pose.handles[j] = JointHandles{k.in, k.out};
    if (k.line > 0 && (pose.source_line == 0 || k.line < pose.source_line)) pose.source_line = k.line;
  };
  std::vector<std::size_t> at(track.keys.size());
  for (std::size_t i = 0; i < at.size(); ++i)
    at[i] =
        static_cast<std::size_t>(std::upper_bound(times.begin(), times.end(), track.keys[i].time) - times.begin()) - 1;
  for (std::size_t i = 0; i + 1 < at.size(); ++i) {
    if (at[i + 1] - at[i] < 2) continue;
    const std::span<const double> inner(times.data() + at[i] + 1, at[i + 1] - at[i] - 1);
    const auto cuts = cut_segment(track.keys[i], track.keys[i + 1], inner);
    for (std::size_t c = 0; c < cuts.size(); ++c) set(at[i] + 1 + c, cuts[c]);
  }
  for (std::size_t i = 0; i < at.size(); ++i) set(at[i], track.keys[i]);
}

// joints whose first key comes after the first pose play differently from the start, said once
void say_late_joints(const std::vector<Track>& tracks, double first, const RobotDescription& r, const std::string& file,
                     Diagnostics& diags) {
  const Track* latest = nullptr;
  std::size_t late = 0;
  for (const auto& t : tracks) {
    // a copied RHipYawPitch is LHipYawPitch's motor: counted once
    if (t.keys.front().time - first <= kMerge || (t.joint == "RHipYawPitch" && r.index_of("LHipYawPitch") >= 0))
      continue;
    ++late;
    if (!latest || t.keys.front().time > latest->keys.front().time) latest = &t;
  }
  if (!latest) return;
  diags.warn(file, latest->keys.front().line > 0 ? latest->keys.front().line : latest->line,
             std::to_string(late) + (late > 1 ? " joints have" : " joint has") + " a first key after the first pose (" +
                 latest->joint + " at " + format_double(latest->keys.front().time) +
                 " s): KME holds such a joint where the robot is until the pose before its first key and moves it "
                 "there in that one segment; ALMotion moves it from the start all the way to its first key");
}

}  // namespace

void resolve_tangents(std::vector<Key>& keys) {
  const std::size_t n = keys.size();
  for (std::size_t i = 0; i < n; ++i) {
    Key& k = keys[i];
    const Key* prev = i > 0 ? &keys[i - 1] : nullptr;
    const Key* next = i + 1 < n ? &keys[i + 1] : nullptr;
    const double gap_in = prev ? k.time - prev->time : 0.0, gap_out = next ? next->time - k.time : 0.0;
    const double rise_in = prev ? k.value - prev->value : 0.0, rise_out = next ? next->value - k.value : 0.0;
    double beta = 0.0;
    if (prev && next && (k.value < next->value || k.value < prev->value) &&
        (k.value > next->value || k.value > prev->value)) {
      beta = (next->value - prev->value) / (next->time - prev->time);
      if (const double h = kAlpha * gap_out * beta; std::abs(h) > std::abs(rise_out)) beta *= rise_out / h;
      if (const double h = kAlpha * gap_in * beta; std::abs(h) > std::abs(rise_in)) beta *= rise_in / h;
    }
    auto side = [&](Side s, Handle& h, double gap, double rise, double sign) {
      if (s == Side::automatic) h = {sign * kAlpha * gap, sign * kAlpha * gap * beta};
      if (s == Side::linear) h = {sign * kAlpha * gap, sign * kAlpha * rise};
      if (s == Side::constant) h = {sign * kAlpha * gap, 0.0};
    };
    side(k.in_side, k.in, gap_in, rise_in, -1.0);
    side(k.out_side, k.out, gap_out, rise_out, +1.0);
  }
}

std::vector<Key> cut_segment(Key& a, Key& b, std::span<const double> at) {
  const double span = b.time - a.time;
  double h[kernel::Bezier::size];
  kernel::Bezier::normalize(span, a.out.dt, a.out.dvalue, b.in.dt, b.in.dvalue, h);
  const std::array<Point, 4> p = {{{0, a.value}, {h[0], a.value + h[2]}, {h[1], b.value + h[3]}, {1, b.value}}};
  std::vector<Key> cuts(at.size());
  std::vector<double> u(at.size() + 2, 0.0);
  u.back() = 1.0;
  for (std::size_t k = 0; k < at.size(); ++k) {
    u[k + 1] = kernel::Bezier::solve(h[0], h[1], std::clamp((at[k] - a.time) / span, 0.0, 1.0));
    cuts[k].time = at[k];
  }
  for (std::size_t k = 0; k + 1 < u.size(); ++k) {
    Key& left = k == 0 ? a : cuts[k - 1];
    Key& right = k == at.size() ? b : cuts[k];
    const double u0 = u[k], u1 = u[k + 1];
    const Point q0 = blossom(p, u0, u0, u0), q1 = blossom(p, u0, u0, u1);
    const Point q2 = blossom(p, u0, u1, u1), q3 = blossom(p, u1, u1, u1);
    left.out = {(q1.x - q0.x) * span, q1.y - q0.y};
    right.in = {(q2.x - q3.x) * span, q2.y - q3.y};
    if (&right != &b) right.value = q3.y;
    left.out_side = right.in_side = Side::given;
  }
  return cuts;
}

std::string some_names(const std::vector<std::string>& names) {
  std::string out;
  for (std::size_t i = 0; i < names.size() && i < 4; ++i) out += (i ? ", " : "") + excerpt(names[i]);
  return out + (names.size() > 4 ? ", ..." : "");
}

void build_motion(std::vector<Track> tracks, const std::string& file, const RobotDescription* robot, const Shape& shape,
                  MotionReadResult& result) {
  auto& diags = result.diagnostics;
  if (tracks.empty()) {
    if (!diags.has_errors()) diags.error(file, 0, "no joint has keys: nothing to read");
    return;
  }
  if (!choose_robot(tracks, robot, file, shape, result)) return;
  const RobotDescription& r = *result.robot;
  fit_to_robot(tracks, r, file, diags);
  const std::vector<double> times = pose_times(tracks);
  if (tracks.empty() || too_many_values(times.size(), r.size())) {
    diags.error(file, 0,
                tracks.empty() ? "robot " + r.name + " has none of this motion's joints; say --robot"
                               : too_many_values_message(r.size()) + "; not read");
    result.robot.reset();
    return;
  }
  Motion motion;
  motion.robot = r.name;
  motion.joints = r.joint_names();
  motion.poses.resize(times.size());
  for (std::size_t p = 0; p < times.size(); ++p) {
    Pose& pose = motion.poses[p];
    // the gap to the pose before, to the nanosecond (0.16, not 0.16000000000000003)
    pose.time = std::round((times[p] - (p ? times[p - 1] : 0.0)) * 1e9) / 1e9;
    pose.name = shape.fps > 0 ? "frame " + std::to_string(std::llround(times[p] * shape.fps) + shape.start_frame)
                              : "pose " + std::to_string(p + 1);
    pose.interpolation = Interpolation::bezier;
    pose.values.assign(r.size(), std::nullopt);
    pose.handles.assign(r.size(), std::nullopt);
  }
  for (auto& track : tracks) place_track(track, static_cast<std::size_t>(r.index_of(track.joint)), times, motion);
  say_late_joints(tracks, times.front(), r, file, diags);
  result.motion = std::move(motion);
}

}  // namespace kme::detail::choregraphe
