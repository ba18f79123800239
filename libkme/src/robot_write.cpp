// Writing robot descriptions in KME's own format (kmeFormat 1): the reader's fields, in the
// order docs/formats.md shows them, numbers in their shortest exact form.
#include <pugixml.hpp>

#include <sstream>

#include "kme/numbers.hpp"
#include "kme/robot.hpp"

namespace kme {

namespace {

void text(pugi::xml_node parent, const char* tag, const std::string& value) {
  parent.append_child(tag).append_child(pugi::node_pcdata).set_value(value.c_str());
}

void number(pugi::xml_node parent, const char* tag, double value) { text(parent, tag, format_double(value)); }

void params(pugi::xml_node parent, const std::map<std::string, std::string>& values) {
  for (const auto& [name, value] : values) {
    auto p = parent.append_child("param");
    p.append_attribute("name") = name.c_str();
    p.append_child(pugi::node_pcdata).set_value(value.c_str());
  }
}

const char* coupling_name(CouplingKind kind) {
  return kind == CouplingKind::matching ? "coupled" : kind == CouplingKind::mirrored ? "mirrored" : "None";
}

void write_joint(pugi::xml_node root, const RobotDescription& robot, int index) {
  const Joint& j = robot.joints[static_cast<std::size_t>(index)];
  auto n = root.append_child("Joint");
  text(n, "name", j.name);
  number(n, "minBound", j.min);
  number(n, "maxBound", j.max);
  if (j.legacy_min) number(n, "legacyMinBound", *j.legacy_min);
  if (j.legacy_max) number(n, "legacyMaxBound", *j.legacy_max);
  number(n, "step", j.step);
  text(n, "color", j.color.hex());
  text(n, "coupledWith", j.coupling_partner.empty() ? "None" : j.coupling_partner);
  text(n, "couplingType", coupling_name(j.coupling_kind));
  text(n, "indexOrder", std::to_string(index));
  if (!j.chain.empty()) text(n, "chain", j.chain);
  text(n, "mirrorPartner", j.mirror_partner.empty() ? j.name : j.mirror_partner);
  text(n, "mirrorSign", j.mirror_sign < 0 ? "-1" : "1");
  number(n, "rest", j.rest);
  if (j.max_velocity > 0) number(n, "maxVelocity", j.max_velocity);
  if (j.max_acceleration > 0) number(n, "maxAcceleration", j.max_acceleration);
  if (j.max_effort > 0) number(n, "maxEffort", j.max_effort);
  if (j.nominal_torque > 0) number(n, "nominalTorque", j.nominal_torque);
  if (j.stall_torque > 0) number(n, "stallTorque", j.stall_torque);
  if (!j.model_joint.empty() || j.model_sign != 1 || j.model_offset != 0) {
    auto m = n.append_child("modelJoint");
    if (j.model_sign != 1) m.append_attribute("sign") = "-1";
    if (j.model_offset != 0) m.append_attribute("offset") = format_double(j.model_offset).c_str();
    if (!j.model_joint.empty()) m.append_child(pugi::node_pcdata).set_value(j.model_joint.c_str());
  }
}

void write_hardware(pugi::xml_node root, const HardwareInfo& h) {
  auto n = root.append_child("hardware");
  n.append_attribute("backend") = h.backend.c_str();
  if (!h.device.empty()) n.append_attribute("device") = h.device.c_str();
  if (h.baud > 0) n.append_attribute("baud") = h.baud;
  if (!h.protocol.empty()) n.append_attribute("protocol") = h.protocol.c_str();
  if (!h.model.empty()) n.append_attribute("model") = h.model.c_str();
  params(n, h.parameters);
  for (const HardwareJoint& j : h.joints) {
    auto e = n.append_child("joint");
    e.append_attribute("name") = j.name.c_str();
    if (j.id >= 0) e.append_attribute("id") = j.id;
    if (!j.model.empty()) e.append_attribute("model") = j.model.c_str();
    if (j.offset != 0) e.append_attribute("offset") = format_double(j.offset).c_str();
    if (j.sign != 1) e.append_attribute("sign") = "-1";
    if (j.ticks_per_radian > 0) e.append_attribute("ticksPerRadian") = format_double(j.ticks_per_radian).c_str();
    if (j.ratio != 1) e.append_attribute("ratio") = format_double(j.ratio).c_str();
    params(e, j.parameters);
  }
}

}  // namespace

std::string write_robot_text(const RobotDescription& robot) {
  pugi::xml_document doc;
  auto decl = doc.append_child(pugi::node_declaration);
  decl.append_attribute("version") = "1.0";
  decl.append_attribute("encoding") = "UTF-8";
  doc.append_child(pugi::node_comment).set_value(" KME robot description (kmeFormat 1; see docs/formats.md) ");
  auto root = doc.append_child("Robot");
  root.append_attribute("kmeFormat") = "1";
  text(root, "name", robot.name);
  if (!robot.manufacturer.empty()) text(root, "manufacturer", robot.manufacturer);
  if (!robot.type.empty()) text(root, "type", robot.type);
  if (!robot.description.empty()) text(root, "description", robot.description);
  if (!robot.model_file.empty()) text(root, "model", robot.model_file);
  if (!robot.limits_note.empty()) text(root, "limits", robot.limits_note);
  text(root, "JointNumber", std::to_string(robot.size()));
  for (const Chain& c : robot.chains) {
    auto n = root.append_child("Chain");
    n.append_attribute("name") = c.name.c_str();
    n.append_attribute("color") = c.color.hex().c_str();
    n.append_attribute("side") = c.side.c_str();
    n.append_attribute("row") = c.row;
  }
  // element order = slider layout order
  if (robot.layout.size() == robot.size()) {
    for (int index : robot.layout) write_joint(root, robot, index);
  } else {
    for (std::size_t i = 0; i < robot.size(); ++i) write_joint(root, robot, static_cast<int>(i));
  }
  for (const DefaultCoupling& c : robot.default_couplings) {
    auto n = root.append_child("DefaultCoupling");
    n.append_attribute("left") = robot.joints[static_cast<std::size_t>(c.left)].name.c_str();
    n.append_attribute("right") = robot.joints[static_cast<std::size_t>(c.right)].name.c_str();
    n.append_attribute("type") = coupling_name(c.kind);
    n.append_attribute("dominant") = c.left_dominant ? "left" : "right";
    if (c.mechanical) n.append_attribute("mechanical") = "true";
  }
  for (const Foot& f : robot.feet) {
    auto n = root.append_child("Foot");
    n.append_attribute("body") = f.body.c_str();
    if (!f.geom.empty()) n.append_attribute("geom") = f.geom.c_str();
  }
  for (const HardwareInfo& h : robot.hardware) write_hardware(root, h);
  std::ostringstream out;
  doc.save(out, "\t", pugi::format_default, pugi::encoding_utf8);
  return out.str();
}

}  // namespace kme
