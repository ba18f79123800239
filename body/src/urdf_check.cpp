// urdf_check.cpp - what a URDF must be before MuJoCo 2.2.2's loader sees it. Its URDF parser
// crashes on some malformed files (a joint of an unknown type was a segfault in kme robot import,
// kme check, the sim backend and the editor), so load_mujoco_model checks these first and turns
// them into an error message with the joint or link and what to do.
#include "urdf_check.hpp"

#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <vector>

#include <pugixml.hpp>

#include "kme/numbers.hpp"

namespace kme::body::detail {

namespace {

// every number of a space-separated attribute is finite ("" when it is absent)
bool finite_numbers(const pugi::xml_attribute& a, std::size_t count) {
  if (!a) return true;
  std::istringstream in(a.value());
  std::string token;
  std::size_t n = 0;
  while (in >> token) {
    const auto v = parse_double(token);
    if (!v || !std::isfinite(*v)) return false;
    ++n;
  }
  return count == 0 || n == count;
}

}  // namespace

std::string urdf_problem(const std::string& path) {
  pugi::xml_document doc;
  if (!doc.load_file(path.c_str())) return "";  // not XML: MuJoCo says why
  const pugi::xml_node robot = doc.child("robot");
  if (!robot) return "";  // MJCF (or anything else): not a URDF
  const std::string where = path + ": ";
  std::set<std::string> links;
  for (auto link : robot.children("link")) {
    const std::string name = link.attribute("name").value();
    if (name.empty()) return where + "a <link> without a name; every link needs name=\"...\"";
    if (!links.insert(name).second) return where + "link '" + name + "' is defined twice";
    for (auto inertial : link.children("inertial")) {
      const auto mass = inertial.child("mass").attribute("value");
      if (mass && !finite_numbers(mass, 1)) return where + "link '" + name + "': its mass is not a finite number";
      if (!finite_numbers(inertial.child("origin").attribute("xyz"), 3) ||
          !finite_numbers(inertial.child("origin").attribute("rpy"), 3))
        return where + "link '" + name + "': its inertial origin needs three finite numbers for xyz and rpy";
      for (const char* k : {"ixx", "ixy", "ixz", "iyy", "iyz", "izz"})
        if (!finite_numbers(inertial.child("inertia").attribute(k), 1))
          return where + "link '" + name + "': inertia " + k + " is not a finite number";
    }
  }
  std::map<std::string, std::string> parent_of;  // child link -> parent link (the tree, checked below)
  static const std::set<std::string> types = {"revolute", "continuous", "prismatic", "fixed", "floating"};
  for (auto joint : robot.children("joint")) {
    const std::string name = joint.attribute("name").value();
    const std::string type = joint.attribute("type").value();
    const std::string what = where + "joint '" + name + "'";
    if (name.empty()) return where + "a <joint> without a name; every joint needs name=\"...\"";
    if (!types.count(type))
      return what + ": type '" + excerpt(type) + "' is not one MuJoCo's URDF reader takes (revolute, continuous, "
                                                 "prismatic, fixed, floating)";
    const std::string parent = joint.child("parent").attribute("link").value();
    const std::string child = joint.child("child").attribute("link").value();
    if (parent.empty() || child.empty()) return what + ": needs <parent link=\"...\"/> and <child link=\"...\"/>";
    if (!links.count(parent)) return what + ": its parent link '" + parent + "' is not defined";
    if (!links.count(child)) return what + ": its child link '" + child + "' is not defined";
    if (!parent_of.emplace(child, parent).second)
      return what + ": link '" + child + "' is already the child of another joint (a URDF is a tree: one parent a link)";
    if (!finite_numbers(joint.child("origin").attribute("xyz"), 3) ||
        !finite_numbers(joint.child("origin").attribute("rpy"), 3))
      return what + ": its origin needs three finite numbers for xyz and rpy";
    if (!finite_numbers(joint.child("axis").attribute("xyz"), 3)) return what + ": its axis needs three finite numbers";
    const auto limit = joint.child("limit");
    for (const char* k : {"lower", "upper", "effort", "velocity"})
      if (!finite_numbers(limit.attribute(k), 1)) return what + ": limit " + k + " is not a finite number";
    if ((type == "revolute" || type == "prismatic") && limit.attribute("lower") && limit.attribute("upper") &&
        limit.attribute("lower").as_double() > limit.attribute("upper").as_double())
      return what + ": its limit lower " + limit.attribute("lower").value() + " is above upper " +
             limit.attribute("upper").value() + " (swap them)";
  }
  // a tree, not too deep: a loop hangs the loader, and MuJoCo's set-up costs about n^3 for a
  // chain of n links (2,000 took 44 s before failing on MJCF's nesting limit); robots are < 30 deep
  std::map<std::string, std::size_t> depth_of;
  for (const auto& [start, unused] : parent_of) {
    // walk up to a link whose depth is known (or the root), then fill in the depths on the way
    std::vector<std::string> path;
    std::string at = start;
    std::size_t depth = 0;
    for (;;) {
      if (const auto known = depth_of.find(at); known != depth_of.end()) {
        depth = known->second;
        break;
      }
      const auto up = parent_of.find(at);
      if (up == parent_of.end()) break;  // the root
      path.push_back(at);
      if (path.size() > parent_of.size()) return where + "the joints make a loop through link '" + start + "' (a URDF is a tree)";
      at = up->second;
    }
    for (auto it = path.rbegin(); it != path.rend(); ++it) depth_of[*it] = ++depth;
    if (depth > max_urdf_depth)
      return where + "link '" + start + "' is " + std::to_string(depth) + " joints from the root; KME takes at "
             "most " + std::to_string(max_urdf_depth) + " (robots are under 30; MuJoCo's set-up grows with the cube of a "
             "chain's length)";
  }
  return "";
}

}  // namespace kme::body::detail
