// Choregraphe animations (.qianim), writing: a KME motion as the <Animation> libalmath reads
// (docs/formats.md "Choregraphe motions"). Every transition of a qianim curve is one cubic Bezier
// between two keys, so each KME segment becomes one: a linear one with its handles at thirds on
// the line, a cubic ease with flat handles at thirds, a Bezier one with the pose's own handles;
// minimum-jerk, sine and spline transitions have no Bezier of their own and are resampled into
// linear keys (said). Frames are at 25 fps and written exactly (a qianim frame is a number, not a
// whole one), values in radians (hands dimensionless). A joint gets a key at every pose from the
// first that sets it to the last that does, its value where the motion holds it unset: the curve
// then plays segment by segment as KME does, and nothing is lost but what KME keeps beside the
// curves (pose names, the comment, goal and start).
#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "choregraphe_keys.hpp"
#include "kme/numbers.hpp"

namespace kme::detail::choregraphe {

namespace {

constexpr double kFps = 25;               // Choregraphe's default frame rate
constexpr double kResamplePeriod = 0.04;  // s: a frame, for transitions no Bezier holds exactly

bool bezier_holds(Interpolation kind) {
  return kind == Interpolation::linear || kind == Interpolation::cubic || kind == Interpolation::bezier;
}

// a joint's handles on both sides of one segment (from key a to key b) played as `to` plays it
void segment_handles(const Pose& from, const Pose& to, std::size_t j, double gap, double rise, Handle& out,
                     Handle& in) {
  switch (to.interpolation) {
    case Interpolation::linear:
      out = {gap / 3, rise / 3};
      in = {-gap / 3, -rise / 3};
      return;
    case Interpolation::bezier: {
      const auto given = [j](const Pose& p) -> const std::optional<JointHandles>* {
        return j < p.handles.size() && p.handles[j] ? &p.handles[j] : nullptr;
      };
      out = given(from) ? (*given(from))->out : Handle{gap / 3, 0};
      in = given(to) ? (*given(to))->in : Handle{-gap / 3, 0};
      return;
    }
    default:  // cubic: zero velocity at both ends
      out = {gap / 3, 0};
      in = {-gap / 3, 0};
  }
}

// text in an attribute: & < > " as entities
std::string xml_text(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

// one handle, its time within the segment (libalmath refuses one reaching past the next key)
void tangent(std::string& xml, const char* side, Handle h, double gap, const char* indent) {
  h.dt = std::clamp(h.dt, -gap, gap);
  xml += std::string(indent) + "<Tangent side=\"" + side + "\" abscissaParam=\"" + format_double(h.dt * kFps) +
         "\" ordinateParam=\"" + format_double(h.dvalue) + "\" editor:interpType=\"bezier\"/>\n";
}

}  // namespace

WriteResult write_qianim(const Motion& given, const RobotDescription* robot) {
  WriteResult out;
  Motion motion = given;
  const bool exact = std::all_of(motion.poses.begin(), motion.poses.end(),
                                 [](const Pose& p) { return bezier_holds(p.interpolation); });
  if (!exact && !make_linear_for_writing(motion, robot, kResamplePeriod, "a qianim Bezier curve", out)) return out;
  // times of the poses from the start, in frames
  std::vector<double> frame(motion.poses.size());
  double t = 0;
  // (to a billionth of a frame: the sum of the times otherwise writes 32.824999999999996 for 32.825)
  for (std::size_t p = 0; p < motion.poses.size(); ++p)
    frame[p] = std::round((t += motion.poses[p].time) * kFps * 1e9) / 1e9;
  std::string& xml = out.text;
  xml = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
        "<Animation xmlns:editor=\"http://www.ald.softbankrobotics.com/animation/editor\" typeVersion=\"2.0\" "
        "editor:fps=\"25\">\n";
  const bool nao = std::find(motion.joints.begin(), motion.joints.end(), "LHipYawPitch") != motion.joints.end();
  for (std::size_t j = 0; j < motion.joints.size(); ++j) {
    const std::string& joint = motion.joints[j];
    // (the Nao's RHipYawPitch is LHipYawPitch's motor: NAOqi names it once)
    if (nao && joint == "RHipYawPitch") continue;
    std::size_t first = motion.poses.size(), last = 0;
    for (std::size_t p = 0; p < motion.poses.size(); ++p)
      if (j < motion.poses[p].values.size() && motion.poses[p].values[j]) {
        first = std::min(first, p);
        last = p;
      }
    if (first == motion.poses.size()) continue;  // never set: no curve
    const bool hand = joint == "LHand" || joint == "RHand";
    xml += "    <ActuatorCurve fps=\"25\" actuator=\"" + xml_text(joint) + "\" mute=\"false\" unit=\"" +
           (hand ? "dimensionless" : "radian") + "\">\n";
    double held = *motion.poses[first].values[j];
    Handle in{}, out_next{};
    // a joint first set after the first pose moves from wherever it is in the segment ending at its
    // first key: that key's left handle shapes it (a linear one cannot be, the start being unknown)
    if (first > 0) {
      Handle unused;
      segment_handles(motion.poses[first - 1], motion.poses[first], j, (frame[first] - frame[first - 1]) / kFps, 0,
                      unused, in);
    }
    for (std::size_t p = first; p <= last; ++p) {
      const Pose& pose = motion.poses[p];
      if (j < pose.values.size() && pose.values[j]) held = *pose.values[j];
      Handle out_here{};
      double next = held;
      if (p < last) {
        const Pose& after = motion.poses[p + 1];
        if (j < after.values.size() && after.values[j]) next = *after.values[j];
        segment_handles(pose, after, j, (frame[p + 1] - frame[p]) / kFps, next - held, out_here, out_next);
      }
      xml += "        <Key value=\"" + format_double(held) + "\" frame=\"" + format_double(frame[p]) + "\"";
      if (first == last && first == 0) {
        xml += "/>\n";  // one key at the start: no tangent
        continue;
      }
      xml += ">\n";
      if (p > 0) tangent(xml, "left", in, (frame[p] - frame[p - 1]) / kFps, "            ");
      if (p < last) tangent(xml, "right", out_here, (frame[p + 1] - frame[p]) / kFps, "            ");
      xml += "        </Key>\n";
      in = out_next;
    }
    xml += "    </ActuatorCurve>\n";
  }
  xml += "</Animation>\n";
  return out;
}

}  // namespace kme::detail::choregraphe
