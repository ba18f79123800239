// Retargeting a motion onto another robot by a joint map; see kme/retarget.hpp.
#include "kme/retarget.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "kme/numbers.hpp"

namespace kme {

namespace {

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) out += (i ? ", " : "") + names[i];
  return out;
}

// "+", "-", "1", "-1"
std::optional<double> sign_of(std::string_view word) {
  if (word == "+" || word == "1" || word == "+1") return 1.0;
  if (word == "-" || word == "-1") return -1.0;
  return std::nullopt;
}

}  // namespace

std::optional<JointMap> parse_joint_map(std::string_view text, const std::string& file, Diagnostics& diagnostics) {
  JointMap map;
  std::istringstream in{std::string(text)};
  std::string line;
  int number = 0;
  bool ok = true;
  const auto error = [&](const std::string& what) {
    diagnostics.error(file, number, what);
    ok = false;
  };
  while (std::getline(in, line)) {
    ++number;
    // the words before a comment
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::istringstream words(line);
    std::vector<std::string> w;
    for (std::string word; words >> word;) w.push_back(word);
    if (w.empty()) continue;
    if (w.size() < 2 || w.size() > 5) {
      error("expected TO FROM [SIGN [OFFSET [SCALE]]], got " + std::to_string(w.size()) + " words");
      continue;
    }
    JointMapEntry e;
    e.to = w[0];
    e.from = w[1];
    e.line = number;
    if (w.size() > 2) {
      const auto s = sign_of(w[2]);
      if (!s) {
        error("sign '" + excerpt(w[2]) + "' is not + or -");
        continue;
      }
      e.sign = *s;
    }
    const auto number_at = [&](std::size_t i, const char* what, double& out) {
      if (i >= w.size()) return true;
      const auto v = parse_double(w[i]);
      if (!v || !std::isfinite(*v)) {
        error(std::string(what) + " '" + excerpt(w[i]) + "' is not a number");
        return false;
      }
      out = *v;
      return true;
    };
    if (!number_at(3, "offset", e.offset) || !number_at(4, "scale", e.scale)) continue;
    const bool twice = std::any_of(map.entries.begin(), map.entries.end(), [&](const auto& o) { return o.to == e.to; });
    if (twice) {
      error(e.to + " is mapped twice (a target joint comes from one joint)");
      continue;
    }
    map.entries.push_back(std::move(e));
  }
  if (ok && map.entries.empty()) {
    diagnostics.error(file, 0, "the map names no joint (lines: TO FROM [SIGN [OFFSET [SCALE]]])");
    ok = false;
  }
  return ok ? std::optional<JointMap>(std::move(map)) : std::nullopt;
}

std::optional<JointMap> read_joint_map(const std::string& path, Diagnostics& diagnostics) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    diagnostics.error(path, 0, "cannot open the joint map for reading (does it exist?)");
    return std::nullopt;
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (text.str().size() > (1u << 20)) {
    diagnostics.error(path, 0, "larger than 1 MiB; not a joint map");
    return std::nullopt;
  }
  return parse_joint_map(text.str(), path, diagnostics);
}

JointMap map_by_name(const std::vector<std::string>& from_joints, const RobotDescription& to) {
  JointMap map;
  for (const auto& joint : to.joints)
    if (std::find(from_joints.begin(), from_joints.end(), joint.name) != from_joints.end())
      map.entries.push_back({joint.name, joint.name});
  return map;
}

RetargetResult retarget(const Motion& motion, const RobotDescription& to, const JointMap& map) {
  RetargetResult out;
  // where each target joint comes from
  std::vector<const JointMapEntry*> source_of(to.size(), nullptr);
  std::vector<int> column(to.size(), -1);
  for (const auto& e : map.entries) {
    const int t = to.index_of(e.to);
    const auto f = std::find(motion.joints.begin(), motion.joints.end(), e.from);
    if (t < 0) out.diagnostics.error("", e.line, "robot " + to.name + " has no joint " + e.to);
    if (f == motion.joints.end()) out.diagnostics.error("", e.line, "the motion has no joint " + e.from);
    if (t < 0 || f == motion.joints.end()) continue;
    source_of[static_cast<std::size_t>(t)] = &e;
    column[static_cast<std::size_t>(t)] = static_cast<int>(f - motion.joints.begin());
  }
  if (out.diagnostics.has_errors()) return out;

  // the poses, joint by joint, clamped to the target's limits
  Motion m;
  m.robot = to.name;
  m.joints = to.joint_names();
  m.comment = motion.comment;
  m.goal = motion.goal;
  m.start = motion.start;
  std::vector<int> clamped(to.size(), 0);
  std::vector<double> worst(to.size(), 0.0);
  for (const Pose& p : motion.poses) {
    Pose q;
    q.name = p.name;
    q.time = p.time;
    q.interpolation = p.interpolation;
    q.source_line = p.source_line;
    q.values.assign(to.size(), std::nullopt);
    for (std::size_t t = 0; t < to.size(); ++t) {
      const int c = column[t];
      if (c < 0 || static_cast<std::size_t>(c) >= p.values.size() || !p.values[static_cast<std::size_t>(c)]) continue;
      const JointMapEntry& e = *source_of[t];
      const double v = e.offset + e.sign * e.scale * *p.values[static_cast<std::size_t>(c)];
      const double kept = to.joints[t].clamp(v);
      if (kept != v) {
        ++clamped[t];
        worst[t] = std::max(worst[t], std::abs(kept - v));
      }
      q.values[t] = kept;
      // a Bezier handle's height maps as the value does (less the offset)
      if (static_cast<std::size_t>(c) < p.handles.size() && p.handles[static_cast<std::size_t>(c)]) {
        if (q.handles.empty()) q.handles.assign(to.size(), std::nullopt);
        JointHandles h = *p.handles[static_cast<std::size_t>(c)];
        h.in.dvalue *= e.sign * e.scale;
        h.out.dvalue *= e.sign * e.scale;
        q.handles[t] = h;
      }
    }
    // a stiffness goes with its joint
    for (std::size_t t = 0; t < to.size(); ++t) {
      const int c = column[t];
      if (c < 0 || static_cast<std::size_t>(c) >= p.stiffness.size() || !p.stiffness[static_cast<std::size_t>(c)]) continue;
      if (q.stiffness.empty()) q.stiffness.assign(to.size(), std::nullopt);
      q.stiffness[t] = p.stiffness[static_cast<std::size_t>(c)];
    }
    m.poses.push_back(std::move(q));
  }

  // one motor for two joints: the follower takes its leader's value
  std::vector<std::string> followed;
  for (const DefaultCoupling& dc : to.default_couplings) {
    if (!dc.mechanical || dc.left < 0 || dc.right < 0) continue;
    const auto lead = static_cast<std::size_t>(dc.left_dominant ? dc.left : dc.right);
    const auto follow = static_cast<std::size_t>(dc.left_dominant ? dc.right : dc.left);
    const double s = dc.kind == CouplingKind::mirrored ? -1.0 : 1.0;
    bool changed = false;
    for (Pose& q : m.poses) {
      if (!q.values[lead]) continue;
      const double v = to.joints[follow].clamp(s * *q.values[lead]);
      changed = changed || !q.values[follow] || std::abs(*q.values[follow] - v) > 1e-9;
      q.values[follow] = v;
    }
    if (changed) followed.push_back(to.joints[follow].name + " (follows " + to.joints[lead].name + ", one motor)");
  }

  // the report
  std::vector<std::string> dropped, unmapped, unset, mapped, limited;
  for (const auto& name : motion.joints)
    if (std::none_of(map.entries.begin(), map.entries.end(), [&](const auto& e) { return e.from == name; }))
      (to.index_of(name) >= 0 ? unmapped : dropped).push_back(name);
  for (std::size_t t = 0; t < to.size(); ++t) {
    if (column[t] < 0 && std::none_of(followed.begin(), followed.end(), [&](const auto& f) { return f.starts_with(to.joints[t].name + " "); }))
      unset.push_back(to.joints[t].name);
    if (const JointMapEntry* e = source_of[t]; e && (e->from != e->to || e->sign != 1 || e->offset != 0 || e->scale != 1))
      mapped.push_back(e->to + " = " + (e->offset != 0 ? format_double(e->offset) + (e->sign < 0 ? " - " : " + ")
                                                       : std::string(e->sign < 0 ? "-" : "")) +
                       (e->scale != 1 ? format_double(e->scale) + " * " : "") + e->from);
    if (clamped[t] > 0)
      limited.push_back(to.joints[t].name + " in " + std::to_string(clamped[t]) + " pose" + (clamped[t] > 1 ? "s" : "") +
                        " (by up to " + format_fixed(worst[t], 3) + " rad)");
  }
  if (!mapped.empty()) out.report.push_back("mapped: " + joined(mapped));
  if (!dropped.empty()) out.report.push_back("dropped (robot " + to.name + " has no such joint): " + joined(dropped));
  if (!unmapped.empty()) out.report.push_back("dropped (not in the map): " + joined(unmapped));
  if (!unset.empty()) out.report.push_back("unset (nothing maps onto them; they hold where they are): " + joined(unset));
  if (!followed.empty()) out.report.push_back("followers set from their leader: " + joined(followed));
  if (!limited.empty()) out.report.push_back("clamped to robot " + to.name + "'s limits: " + joined(limited));
  out.motion = std::move(m);
  return out;
}

std::vector<std::string> bundled_map_paths() {
  std::vector<std::string> paths;
  for (const auto& robots : robot_search_path()) {
    std::error_code ec;
    const auto dir = std::filesystem::path(robots).parent_path() / "maps";
    for (const auto& entry : std::filesystem::directory_iterator(dir, ec))
      if (entry.path().extension() == ".map") paths.push_back(entry.path().lexically_normal().string());
  }
  std::sort(paths.begin(), paths.end());
  return paths;
}

std::string bundled_map_path(const std::string& name) {
  for (const auto& path : bundled_map_paths())
    if (std::filesystem::path(path).stem() == name) return path;
  return {};
}

std::string bundled_map_for(const std::vector<std::string>& from_joints, const RobotDescription& to) {
  for (const auto& path : bundled_map_paths()) {
    Diagnostics ignored;  // (a bundled map that does not read fits nothing; its tests say why)
    const auto map = read_joint_map(path, ignored);
    if (!map) continue;
    const bool fits = std::all_of(map->entries.begin(), map->entries.end(), [&](const JointMapEntry& e) {
      return std::find(from_joints.begin(), from_joints.end(), e.from) != from_joints.end() && to.index_of(e.to) >= 0;
    });
    if (fits) return path;
  }
  return {};
}

ChosenMap choose_joint_map(const std::vector<std::string>& from_joints, const RobotDescription& to,
                           const std::string& given) {
  ChosenMap out;
  out.file = given;
  std::error_code ec;
  // a name that is no file: the bundled map of that name
  if (!given.empty() && !std::filesystem::exists(given, ec) && !bundled_map_path(given).empty()) {
    out.file = bundled_map_path(given);
    out.bundled = true;
  }
  if (out.file.empty()) {
    JointMap by_name = map_by_name(from_joints, to);
    if (!by_name.entries.empty()) {
      out.map = std::move(by_name);
      return out;
    }
    out.file = bundled_map_for(from_joints, to);
    out.bundled = true;
    if (out.file.empty()) {
      out.error = "no joint of the motion is named as a joint of robot " + to.name +
                  ", and no bundled map fits both; give a joint map (docs/retarget.md)";
      return out;
    }
  }
  out.map = read_joint_map(out.file, out.diagnostics);
  if (!out.map) out.error = out.diagnostics.first_error();
  return out;
}

}  // namespace kme
