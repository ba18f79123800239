// Reading robot descriptions, the structure between the joints: chains (given or derived), the
// couplings and default couplings, the mirror map and the feet (robot_xml_reader.hpp).
#include <algorithm>
#include <cctype>
#include <set>

#include "kme/numbers.hpp"
#include "robot_xml_reader.hpp"

namespace kme::robot_xml {

std::optional<CouplingKind> parse_coupling(const std::string& s) {
  std::string t;
  for (char c : s) t += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (t.empty() || t == "none") return CouplingKind::none;
  if (t == "coupled" || t == "matching") return CouplingKind::matching;
  if (t == "mirrored") return CouplingKind::mirrored;
  return std::nullopt;
}

// sagittal mirror by naming convention: L<x> <-> R<x>; rotations about x (roll) and z (yaw)
// change sign, pitch (about y) and anything else keeps it. HipYawPitch ends in Pitch: kept.
int mirror_sign_from_name(const std::string& name) {
  auto ends = [&](std::string_view suffix) { return name.size() >= suffix.size() && name.ends_with(suffix); };
  if (ends("Pitch")) return +1;
  if (ends("Roll") || ends("Yaw")) return -1;
  return +1;
}

std::string swapped_side(const std::string& name) {
  if (name.size() > 1 && (name[0] == 'L' || name[0] == 'R') && std::isupper(static_cast<unsigned char>(name[1])))
    return (name[0] == 'L' ? "R" : "L") + name.substr(1);
  return {};
}

void Reader::resolve_couplings(RobotDescription& robot, const std::vector<pugi::xml_node>& nodes) {
  for (std::size_t i = 0; i < robot.joints.size(); ++i) {
    auto& j = robot.joints[i];
    if (j.coupling_partner.empty()) continue;
    int p = joint_index(j.coupling_partner);
    if (p < 0) {
      error(nodes[i].child("coupledWith"),
            "joint '" + j.name + "': coupledWith names '" + j.coupling_partner + "', which is not a joint of this robot");
    } else if (p == static_cast<int>(i)) {
      error(nodes[i].child("coupledWith"), "joint '" + j.name + "' is coupled with itself");
    } else if (robot.joints[p].coupling_partner != j.name) {
      warn_repeated("coupling one way", nodes[i].child("coupledWith"), "joint '" + j.name + "' is coupled with '" + j.coupling_partner +
                                              "', but that joint is not coupled back");
    }
  }
}

void Reader::resolve_mirror(RobotDescription& robot, const std::vector<pugi::xml_node>& nodes, bool native) {
  robot.mirror_index.assign(robot.joints.size(), -1);
  for (std::size_t i = 0; i < robot.joints.size(); ++i) {
    auto& j = robot.joints[i];
    auto partner_node = nodes[i].child("mirrorPartner");
    if (partner_node) {
      j.mirror_partner = text_of(partner_node);
      auto sign = number(nodes[i], "mirrorSign", true, "joint '" + j.name + "'");
      if (sign && *sign != 1 && *sign != -1)
        error(nodes[i].child("mirrorSign"), "joint '" + j.name + "': mirrorSign must be 1 or -1");
      j.mirror_sign = sign && *sign < 0 ? -1 : +1;
    } else {
      // derive: the coupling partner or the L/R twin, else the joint itself; sign from the name
      if (!j.coupling_partner.empty())
        j.mirror_partner = j.coupling_partner;
      else if (auto twin = swapped_side(j.name); !twin.empty() && joint_index(twin) >= 0)
        j.mirror_partner = twin;
      else
        j.mirror_partner = j.name;
      j.mirror_sign = mirror_sign_from_name(j.name);
      if (native)
        warn_repeated("no mirrorPartner", nodes[i],
                      "joint '" + j.name + "': no <mirrorPartner>; mirror derived as '" + j.mirror_partner +
                          "' with sign " + (j.mirror_sign < 0 ? "-1" : "+1"));
    }
    int p = joint_index(j.mirror_partner);
    if (p < 0)
      error(partner_node ? partner_node : nodes[i],
            "joint '" + j.name + "': mirror partner '" + j.mirror_partner + "' is not a joint of this robot");
    robot.mirror_index[i] = p;
  }
  // the mirror must be an involution: mirroring twice gives the motion back
  for (std::size_t i = 0; i < robot.joints.size(); ++i) {
    int p = robot.mirror_index[i];
    if (p < 0) continue;
    if (robot.mirror_index[p] != static_cast<int>(i) || robot.joints[p].mirror_sign != robot.joints[i].mirror_sign)
      error(nodes[i], "joint '" + robot.joints[i].name + "' mirrors to '" + robot.joints[p].name +
                          "', which does not mirror back with the same sign");
  }
}

void Reader::read_chains(const pugi::xml_node& root, RobotDescription& robot) {
  for (auto c : root.children("Chain")) {
    Chain chain;
    chain.name = c.attribute("name").value();
    if (chain.name.empty()) {
      error(c, "<Chain> without a name attribute");
      continue;
    }
    if (chain_index(chain.name) >= 0) {
      error(c, "chain '" + chain.name + "' defined twice");
      continue;
    }
    if (auto color = Color::parse(c.attribute("color").value()))
      chain.color = *color;
    else if (c.attribute("color"))
      warn_repeated("colour", c, "chain '" + chain.name + "': colour not understood (use #RRGGBB)");
    std::string side = c.attribute("side").as_string("centre");
    if (side == "center") side = "centre";
    if (side != "left" && side != "right" && side != "centre")
      error(c, "chain '" + chain.name + "': side must be left, right or centre");
    chain.side = side;
    chain.row = c.attribute("row").as_int(0);
    add_chain(robot, std::move(chain));
  }
}

// the original configs have no chains: group joints by slider colour and name each group
void Reader::derive_chains(RobotDescription& robot) {
  std::unordered_map<std::uint32_t, std::size_t> chain_of_colour;  // "chain N": N for each slider colour
  for (int index : robot.layout) {
    auto& j = robot.joints[index];
    if (!j.chain.empty()) continue;
    // a name the user recognises from Nao-style joint names: Head, LArm, RLeg, ...
    auto has = [&](std::initializer_list<const char*> words) {
      return std::any_of(words.begin(), words.end(), [&](const char* w) { return j.name.find(w) != std::string::npos; });
    };
    std::string side = j.name.size() > 1 && (j.name[0] == 'L' || j.name[0] == 'R') ? std::string(1, j.name[0]) : "";
    std::string name;
    if (j.name.rfind("Head", 0) == 0) name = "Head";
    else if (!side.empty() && has({"Shoulder", "Elbow", "Wrist", "Hand"})) name = side + "Arm";
    else if (!side.empty() && has({"Hip", "Knee", "Ankle"})) name = side + "Leg";
    // otherwise joints of one slider colour form one chain
    if (name.empty()) {
      const std::uint32_t rgb = (std::uint32_t{j.color.r} << 16) | (std::uint32_t{j.color.g} << 8) | j.color.b;
      auto [it, fresh] = chain_of_colour.emplace(rgb, chain_of_colour.size() + 1);
      name = "chain " + std::to_string(it->second);
    }
    if (chain_index(name) < 0) {
      Chain c;
      c.name = name;
      c.color = j.color;
      c.side = side == "L" ? "left" : side == "R" ? "right" : "centre";
      c.row = name == "Head" ? 0 : name.ends_with("Arm") ? 1 : 2;
      add_chain(robot, std::move(c));
    }
    j.chain = name;
  }
}

void Reader::read_default_couplings(const pugi::xml_node& root, RobotDescription& robot) {
  for (auto c : root.children("DefaultCoupling")) {
    DefaultCoupling d;
    d.left = joint_index(c.attribute("left").value());
    d.right = joint_index(c.attribute("right").value());
    if (d.left < 0 || d.right < 0 || d.left == d.right) {
      error(c, "<DefaultCoupling>: left and right must name two different joints of this robot");
      continue;
    }
    auto kind = parse_coupling(c.attribute("type").as_string("matching"));
    if (!kind || *kind == CouplingKind::none) {
      error(c, "<DefaultCoupling>: type must be matching (coupled) or mirrored");
      continue;
    }
    d.kind = *kind;
    std::string dominant = c.attribute("dominant").as_string("left");
    if (dominant != "left" && dominant != "right") error(c, "<DefaultCoupling>: dominant must be left or right");
    d.left_dominant = dominant != "right";
    d.mechanical = c.attribute("mechanical").as_bool(false);
    // a shared motor has one dominant joint: a follower that follows twice, or leads another
    // shared motor (a chain or a cycle), would be commanded two values
    if (d.mechanical) {
      const int follower = d.left_dominant ? d.right : d.left, leader = d.left_dominant ? d.left : d.right;
      bool clash = false;
      for (const DefaultCoupling& o : robot.default_couplings) {
        if (!o.mechanical) continue;
        const int of = o.left_dominant ? o.right : o.left, ol = o.left_dominant ? o.left : o.right;
        clash = clash || of == follower || of == leader || ol == follower;
      }
      if (clash) {
        error(c, "<DefaultCoupling mechanical=\"true\">: " + robot.joints[static_cast<std::size_t>(follower)].name +
                     " and " + robot.joints[static_cast<std::size_t>(leader)].name +
                     " are already in another shared motor; a motor has one dominant joint and its followers (chains "
                     "and cycles would command one motor two values)");
        continue;
      }
    }
    robot.default_couplings.push_back(d);
  }
}

// <Foot body="LFoot" geom="l_sole"/>: names in the physics model, checked by who loads it
void Reader::read_feet(const pugi::xml_node& root, RobotDescription& robot) {
  for (auto f : root.children("Foot")) {
    Foot foot{f.attribute("body").value(), f.attribute("geom").value(), line_of(f)};
    if (foot.body.empty()) {
      error(f, "<Foot> without a body attribute (a body of the physics model)");
      continue;
    }
    robot.feet.push_back(std::move(foot));
  }
}

}  // namespace kme::robot_xml
