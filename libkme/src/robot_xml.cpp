// Reading robot descriptions: the original KME config and KME's superset of it.
#include <algorithm>
#include <cmath>
#include <climits>
#include <map>
#include <set>
#include <unordered_map>

#include <pugixml.hpp>

#include "kme/numbers.hpp"
#include "kme/robot.hpp"
#include "robot_hardware.hpp"
#include "robot_xml_reader.hpp"

namespace kme {

namespace robot_xml {

// what a robot description may plausibly say (docs/formats.md): a bound beyond +-1000 (rad, or m
// for a linear joint) or a speed outside 0.01..1000 rad/s is a unit mistake or a hostile file, and
// would let one transition last 1e300 s
constexpr double max_plausible_bound = 1000;
constexpr double min_plausible_velocity = 0.01;
constexpr double max_plausible_velocity = 1000;
// an acceleration below 0.1 rad/s² takes 10 s to reach 1 rad/s; above 1e5 it is no limit at all
constexpr double min_plausible_acceleration = 0.1;
constexpr double max_plausible_acceleration = 1e5;

bool is_none(const std::string& s) { return s.empty() || s == "None" || s == "none"; }

std::optional<double> Reader::number(const pugi::xml_node& parent, const char* tag, bool required,
                                     const std::string& who) {
  auto node = parent.child(tag);
  if (!node) {
    if (required) error(parent, who + ": missing <" + tag + ">");
    return std::nullopt;
  }
  auto text = text_of(node);
  auto value = parse_double(text);
  if (!value || !std::isfinite(*value)) {
    error(node, who + ": <" + tag + "> is '" + excerpt(text) + "', expected a finite number");
    return std::nullopt;
  }
  return value;
}

void Reader::read_joint(const pugi::xml_node& node, RobotDescription& robot, std::vector<int>& index_order) {
  Joint j;
  j.source_line = line_of(node);
  j.name = text_of(node.child("name"));
  if (!node.child("name") || j.name.empty()) {
    error(node, "joint without a <name>");
    j.name = "?";
  } else {
    // a name travels in '%'-separated protocol lines and in file headers: no '%', no control
    // bytes or blanks, and short enough to read (a '%' in a name made the hello unusable)
    bool plain = j.name.size() <= 100;
    for (const char ch : j.name) {
      const auto c = static_cast<unsigned char>(ch);
      plain = plain && ch != '%' && ch != ',' && c > 0x20 && c != 0x7f;
    }
    if (!plain) {
      error(node.child("name"), "joint name '" + excerpt(j.name) +
                                    "' cannot be used: a name has at most 100 characters and no '%', ',', blank or "
                                    "control character (it travels in protocol lines and file headers)");
      j.name = "?";
    }
  }
  const std::string who = "joint '" + j.name + "'";

  // bounds: in the native form minBound/maxBound are the enforced limits, legacy* the original ones
  auto lo = number(node, "minBound", true, who);
  auto hi = number(node, "maxBound", true, who);
  j.min = lo.value_or(0);
  j.max = hi.value_or(0);
  if (lo && hi && *lo > *hi)
    error(node, who + ": minBound " + format_double(*lo) + " is greater than maxBound " + format_double(*hi));
  j.legacy_min = number(node, "legacyMinBound", false, who);
  j.legacy_max = number(node, "legacyMaxBound", false, who);

  j.step = number(node, "step", false, who).value_or(0);
  if (j.step < 0) error(node.child("step"), who + ": <step> must not be negative");

  if (auto c = node.child("color")) {
    if (auto color = Color::parse(text_of(c)))
      j.color = *color;
    else
      warn_repeated("colour", c, who + ": colour '" + excerpt(text_of(c)) + "' not understood (use #RRGGBB); grey used");
  }

  // offered coupling; a partner of None with a type is an oddity of the original files
  j.coupling_partner = text_of(node.child("coupledWith"));
  if (is_none(j.coupling_partner)) j.coupling_partner.clear();
  auto type_text = text_of(node.child("couplingType"));
  auto kind = parse_coupling(type_text);
  if (!kind) {
    error(node.child("couplingType"), who + ": couplingType '" + excerpt(type_text) +
                                          "' unknown (use None, coupled or mirrored)");
  } else {
    j.coupling_kind = *kind;
  }
  if (j.coupling_partner.empty() && j.coupling_kind != CouplingKind::none) {
    warn_repeated("coupling without partner", node.child("couplingType"),
         who + ": couplingType '" + type_text + "' without a partner (coupledWith None); ignored");
    j.coupling_kind = CouplingKind::none;
  }

  // index order: position of this joint's value in files and messages
  // (a value beyond INT_MAX is out of range like any index >= N, and never cast)
  int index = -1;
  if (auto n = number(node, "indexOrder", true, who)) {
    if (*n != std::floor(*n) || *n < 0)
      error(node.child("indexOrder"), who + ": indexOrder must be a whole number >= 0");
    else if (*n > static_cast<double>(INT_MAX))
      error(node.child("indexOrder"), who + ": indexOrder " + format_double(*n) + " is out of range");
    else
      index = static_cast<int>(*n);
  }

  // KME superset fields
  j.chain = text_of(node.child("chain"));
  j.rest = number(node, "rest", false, who).value_or(0);
  j.max_velocity = number(node, "maxVelocity", false, who).value_or(0);
  j.max_acceleration = number(node, "maxAcceleration", false, who).value_or(0);
  j.max_effort = number(node, "maxEffort", false, who).value_or(0);
  if (j.max_velocity < 0) error(node.child("maxVelocity"), who + ": maxVelocity must not be negative");
  if (j.max_acceleration < 0) error(node.child("maxAcceleration"), who + ": maxAcceleration must not be negative");
  if (j.max_effort < 0) error(node.child("maxEffort"), who + ": maxEffort must not be negative");
  j.nominal_torque = number(node, "nominalTorque", false, who).value_or(0);
  j.stall_torque = number(node, "stallTorque", false, who).value_or(0);
  for (const auto& [tag, v] : {std::pair{"nominalTorque", j.nominal_torque}, std::pair{"stallTorque", j.stall_torque}})
    if (v < 0) error(node.child(tag), who + ": " + tag + " must not be negative (0 = unknown)");
  if (j.nominal_torque > 0 && j.stall_torque > 0 && j.nominal_torque > j.stall_torque)
    error(node.child("nominalTorque"), who + ": nominalTorque " + format_double(j.nominal_torque) +
                                           " is above stallTorque " + format_double(j.stall_torque) +
                                           " (a motor cannot sustain more than it stalls at)");
  check_plausible(node, j, who);
  if (auto mj = node.child("modelJoint")) {
    j.model_joint = text_of(mj);
    const auto sign = mj.attribute("sign");
    if (sign) {
      auto value = parse_double(sign.value());
      if (!value || (*value != 1 && *value != -1))
        error(mj, who + ": <modelJoint sign> is '" + excerpt(sign.value()) + "', expected 1 or -1");
      else
        j.model_sign = *value < 0 ? -1 : +1;
    }
    if (const auto offset = mj.attribute("offset")) {
      auto value = parse_double(offset.value());
      if (!value || !std::isfinite(*value))
        error(mj, who + ": <modelJoint offset> is '" + excerpt(offset.value()) + "', expected a finite number (rad)");
      else
        j.model_offset = *value;
    }
  }

  static const std::set<std::string> known = {"name",          "minBound",     "maxBound",       "step",
                                              "color",         "coupledWith",  "couplingType",   "indexOrder",
                                              "chain",         "mirrorPartner", "mirrorSign",    "rest",
                                              "maxVelocity",   "maxEffort",    "legacyMinBound", "legacyMaxBound",
                                              "modelJoint",    "nominalTorque", "stallTorque",  "maxAcceleration"};
  for (auto child : node.children())
    if (child.type() == pugi::node_element && !known.count(child.name()))
      warn_repeated("unknown element", child, who + ": unknown element <" + excerpt(child.name()) + "> ignored");

  index_order.push_back(index);
  robot.joints.push_back(std::move(j));
}

void Reader::check_plausible(const pugi::xml_node& node, const Joint& j, const std::string& who) {
  for (const char* tag : {"minBound", "maxBound", "legacyMinBound", "legacyMaxBound", "rest"}) {
    auto n = node.child(tag);
    auto v = n ? parse_double(text_of(n)) : std::nullopt;
    if (v && std::isfinite(*v) && std::abs(*v) > max_plausible_bound)
      error(n, who + ": <" + tag + "> " + format_double(*v) + " is not a plausible joint position (radians, or metres "
                     "for a linear joint: at most +-1000)");
  }
  if (auto n = node.child("maxVelocity"); n && j.max_velocity == 0)
    warn_repeated("maxVelocity 0", n, who + ": maxVelocity 0 means unknown: kme-server uses its default speed for this joint "
                  "(leave the element out, or give the joint's real speed)");
  else if (n && j.max_velocity > 0 && j.max_velocity < min_plausible_velocity)
    error(n, who + ": maxVelocity " + format_double(j.max_velocity) + " rad/s is not plausible (at least 0.01; a "
                   "transition of 1 rad would take " + format_double(1 / j.max_velocity) + " s)");
  else if (n && j.max_velocity > max_plausible_velocity)
    error(n, who + ": maxVelocity " + format_double(j.max_velocity) + " rad/s is not plausible (at most 1000)");
  if (auto n = node.child("maxAcceleration"); n && j.max_acceleration == 0)
    warn_repeated("maxAcceleration 0", n, who + ": maxAcceleration 0 means unknown: kme-server uses its default "
                  "acceleration for this joint (leave the element out, or give the joint's real one)");
  else if (n && j.max_acceleration > 0 && j.max_acceleration < min_plausible_acceleration)
    error(n, who + ": maxAcceleration " + format_double(j.max_acceleration) + " rad/s² is not plausible (at least 0.1; "
                   "reaching 1 rad/s would take " + format_double(1 / j.max_acceleration) + " s)");
  else if (n && j.max_acceleration > max_plausible_acceleration)
    error(n, who + ": maxAcceleration " + format_double(j.max_acceleration) + " rad/s² is not plausible (at most 100000)");
}

void Reader::summarise_repeated() {
  for (const auto& [kind, count] : repeated_)
    if (count > max_repeated_warnings)
      diags_.warn(file_, 0, std::to_string(count - max_repeated_warnings) + " more warnings of the kind '" + kind +
                                "' not shown (" + std::to_string(count) + " in all)");
}

// pugixml expands the five predefined entities and character references only; a DTD's own
// entities (<!ENTITY x "...">) stay as the literal "&x;" in names and values
void Reader::warn_unexpanded_entities(pugi::xml_document& doc) {
  for (auto n = doc.first_child(); n; n = n.next_sibling())
    if (n.type() == pugi::node_doctype && std::string_view(n.value()).find("ENTITY") != std::string_view::npos)
      warn(n, "the DOCTYPE declares entities, which KME does not expand: a reference such as &name; is read "
              "as those literal characters (write the values out)");
  // an entity reference left in any text or attribute, however deep: iteratively, no recursion
  struct Walker : pugi::xml_tree_walker {
    Reader* reader;
    static bool has_reference(std::string_view t) {
      for (auto amp = t.find('&'); amp != std::string_view::npos; amp = t.find('&', amp + 1)) {
        auto semi = t.find(';', amp);
        if (semi != std::string_view::npos && semi > amp + 1 && semi - amp < 64 &&
            t.substr(amp + 1, semi - amp - 1).find_first_of(" \t<&") == std::string_view::npos)
          return true;
      }
      return false;
    }
    bool for_each(pugi::xml_node& node) override {
      if (node.type() == pugi::node_pcdata && has_reference(node.value()))
        reader->warn_repeated("entity reference", node.parent(),
                              "'" + excerpt(node.value()) + "' contains an entity reference KME does not expand");
      for (auto a : node.attributes())
        if (has_reference(a.value()))
          reader->warn_repeated("entity reference", node,
                                "attribute " + excerpt(a.name()) + "='" + excerpt(a.value()) +
                                    "' contains an entity reference KME does not expand");
      return true;
    }
  } walker;
  walker.reader = this;
  doc.traverse(walker);
}

// The original configs are Nao configs, and the Nao's two HipYawPitch joints are one motor led by
// LHipYawPitch (robot-facts); the configs do not say so (RHipYawPitch's "coupled" without a partner
// is all they hint). Their robot gets the mechanical coupling a native description states, so the
// mirror, the checks and kme-server treat the motor alike whichever file describes the robot.
void add_original_shared_motor(RobotDescription& robot) {
  const int l = robot.index_of("LHipYawPitch"), r = robot.index_of("RHipYawPitch");
  if (l < 0 || r < 0) return;
  for (const auto& c : robot.default_couplings)
    if ((c.left == l && c.right == r) || (c.left == r && c.right == l)) return;
  DefaultCoupling shared;
  shared.left = l;
  shared.right = r;
  shared.kind = CouplingKind::matching;
  shared.left_dominant = true;
  shared.mechanical = true;
  robot.default_couplings.push_back(shared);
}

RobotLoadResult Reader::read() {
  RobotLoadResult result;
  pugi::xml_document doc;
  auto parsed = doc.load_buffer(text_.data(), text_.size(), pugi::parse_default | pugi::parse_doctype,
                                 pugi::encoding_utf8);
  if (!parsed) {
    diags_.error(file_, line_at(static_cast<std::size_t>(parsed.offset)),
                 std::string("not a valid XML robot description: ") + parsed.description());
    result.diagnostics = diags_;
    return result;
  }
  auto root = doc.child("Robot");
  if (!root) {
    auto first = doc.document_element();
    diags_.error(file_, first ? line_of(first) : 1,
                 "the root element must be <Robot> (found <" + std::string(first ? first.name() : "") + ">)");
    result.diagnostics = diags_;
    return result;
  }

  RobotDescription robot;
  warn_unexpanded_entities(doc);
  bool native = static_cast<bool>(root.attribute("kmeFormat"));
  if (native) {
    const std::string_view given = root.attribute("kmeFormat").value();
    auto version = parse_integer(given, 1, 1000000);
    if (!version)
      error(root, "kmeFormat '" + excerpt(given) + "' is not a format version (a whole number; this KME writes 1)");
    else if (*version != 1)
      error(root, "kmeFormat " + std::to_string(*version) + " is newer than this KME understands (1); update KME");
  }
  robot.legacy_format = !native;
  robot.name = text_of(root.child("name"));
  robot.manufacturer = text_of(root.child("manufacturer"));
  robot.type = text_of(root.child("type"));
  robot.description = text_of(root.child("description"));
  robot.limits_note = text_of(root.child("limits"));
  robot.model_file = text_of(root.child("model"));
  if (robot.limits_note.empty())
    robot.limits_note = "minBound/maxBound of " + (file_.empty() ? std::string("the description") : file_);

  // joints, in element (= slider layout) order first
  std::vector<pugi::xml_node> element_nodes;
  std::vector<int> index_order;
  for (auto node : root.children("Joint")) {
    element_nodes.push_back(node);
    read_joint(node, robot, index_order);
  }
  if (robot.joints.empty()) error(root, "the robot has no <Joint> elements");

  // joint count declared by the file
  auto declared = number(root, "JointNumber", true, "robot");
  if (declared && *declared != static_cast<double>(robot.joints.size()))
    error(root.child("JointNumber"), "JointNumber says " + format_double(*declared) + " but the file has " +
                                         std::to_string(robot.joints.size()) + " <Joint> elements");

  // duplicate names (one hash lookup per joint)
  {
    std::unordered_map<std::string_view, std::size_t> first;
    for (std::size_t i = 0; i < robot.joints.size(); ++i)
      if (auto [it, fresh] = first.emplace(robot.joints[i].name, i); !fresh)
        error(element_nodes[i], "joint name '" + excerpt(robot.joints[i].name) + "' is used twice (first on line " +
                                    std::to_string(robot.joints[it->second].source_line) + ")");
  }

  // indexOrder must be a permutation of 0..N-1
  const int n = static_cast<int>(robot.joints.size());
  std::vector<int> owner(n, -1);
  for (int e = 0; e < n; ++e) {
    int idx = index_order[e];
    if (idx < 0) continue;
    if (idx >= n) {
      error(element_nodes[e].child("indexOrder"), "joint '" + robot.joints[e].name + "': indexOrder " +
                                                      std::to_string(idx) + " is out of range 0.." + std::to_string(n - 1));
    } else if (owner[idx] >= 0) {
      error(element_nodes[e].child("indexOrder"), "joint '" + robot.joints[e].name + "': indexOrder " +
                                                      std::to_string(idx) + " is already used by '" +
                                                      robot.joints[owner[idx]].name + "'");
    } else {
      owner[idx] = e;
    }
  }
  // a gap only when every index was read (a missing or refused one already has its error)
  const bool all_read = std::find(index_order.begin(), index_order.end(), -1) == index_order.end();
  for (int idx = 0; idx < n && all_read; ++idx)
    if (owner[idx] < 0) error(root, "indexOrder has a gap: no joint has index " + std::to_string(idx));

  std::vector<pugi::xml_node> wire_nodes;  // the <Joint> of each joint in wire order
  if (!diags_.has_errors()) {
    // reorder joints into wire order; layout keeps the element order
    std::vector<Joint> wire(n);
    wire_nodes.resize(n);
    robot.layout.resize(n);
    for (int e = 0; e < n; ++e) {
      wire[index_order[e]] = robot.joints[e];
      wire_nodes[index_order[e]] = element_nodes[e];
      robot.layout[e] = index_order[e];
    }
    robot.joints = std::move(wire);
    index_joints(robot);

    resolve_couplings(robot, wire_nodes);
    resolve_mirror(robot, wire_nodes, native);
    read_chains(root, robot);
    for (std::size_t i = 0; i < robot.joints.size(); ++i) {
      const auto& c = robot.joints[i].chain;
      if (!c.empty() && chain_index(c) < 0)
        error(wire_nodes[i].child("chain"), "joint '" + robot.joints[i].name + "': chain '" + excerpt(c) +
                                                "' is not defined by a <Chain>");
    }
  }
  // every joint's chain exists from here on (derived where the file names none)
  if (!diags_.has_errors()) {
    derive_chains(robot);
    for (int index : robot.layout) robot.chains[chain_index(robot.joints[index].chain)].joints.push_back(index);
    read_default_couplings(root, robot);
    if (!native) add_original_shared_motor(robot);
    read_feet(root, robot);
    read_hardware_blocks(root, robot, diags_, file_, [this](const pugi::xml_node& n) { return line_of(n); });
    for (std::size_t i = 0; i < robot.joints.size(); ++i)
      if (const auto& j = robot.joints[i]; !j.within_limits(j.rest))
        warn_repeated("rest outside limits", wire_nodes[i], "joint '" + j.name + "': rest value " + format_double(j.rest) +
                                                                " is outside its limits");
  }
  summarise_repeated();

  result.diagnostics = diags_;
  if (!diags_.has_errors()) result.robot = std::move(robot);
  return result;
}

}  // namespace robot_xml

RobotLoadResult load_robot_text(std::string_view xml, const std::string& display_name) {
  return robot_xml::Reader(xml, display_name).read();
}

}  // namespace kme
