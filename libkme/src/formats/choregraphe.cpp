// Choregraphe motions: the Python export of a timeline ("choregraphe-py", .py), and the timeline
// itself in a behaviour (.xar), an animation (.anim) or a QiSDK animation (.qianim), which KME also
// writes (qianim_write.cpp). This file registers them; the readers are choregraphe_python.cpp and
// choregraphe_timeline.cpp,
// and what they share (keys per joint made a motion) is choregraphe_keys.hpp, which says in short
// what is read (docs/formats.md "Choregraphe motions" in full).
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "choregraphe_keys.hpp"
#include "formats_internal.hpp"

namespace kme::detail {

namespace {

MotionFormatInfo info_of(std::string name, std::vector<std::string> extensions, std::string title, std::string loses) {
  MotionFormatInfo info;
  info.name = std::move(name);
  info.extensions = std::move(extensions);
  info.title = std::move(title);
  info.robots = "NAO (NAOqi joint names: the bundled Nao that has them; hands 0..1; Pepper's joints with --robot)";
  info.loses = std::move(loses);
  info.holds.partial_poses = true;
  info.holds.handles = true;
  info.holds.kinds = {Interpolation::bezier};
  return info;
}

}  // namespace

void register_choregraphe(MotionFormatRegistry& registry) {
  const std::string sparse = "keys are per joint: KME poses at the union of their times";
  registry.add(std::make_unique<SimpleCodec>(
      info_of("choregraphe-py", {".py"}, "Choregraphe Python export", "read only; " + sparse),
      choregraphe::read_python));
  auto timeline = info_of("choregraphe", {".xar", ".anim"}, "Choregraphe timeline",
                          "read only; " + sparse +
                              "; constant tangents (steps) ease; muted curves, behaviour layers "
                              "and labels are not read");
  timeline.aliases = {"xar"};
  timeline.holds_many = true;
  registry.add(std::make_unique<SimpleCodec>(std::move(timeline), choregraphe::read_timeline));
  // written too: every KME segment one Bezier (qianim_write.cpp)
  auto qianim = info_of("qianim", {".qianim"}, "Choregraphe animation (qianim)",
                        sparse + "; labels are not read; written: minimum-jerk, sine and spline transitions "
                                 "resampled into 40 ms linear keys, pose names, the comment, goal and start, stiffness");
  qianim.holds.kinds = {Interpolation::bezier, Interpolation::linear, Interpolation::cubic};
  qianim.holds.resamples_kinds = true;
  registry.add(std::make_unique<SimpleCodec>(std::move(qianim), choregraphe::read_timeline, choregraphe::write_qianim));
}

}  // namespace kme::detail
