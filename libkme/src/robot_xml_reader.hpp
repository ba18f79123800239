// Private to libkme: the reader of robot descriptions (robot_xml.cpp reads the joints and the
// file, robot_xml_structure.cpp the chains, couplings, mirror map and feet between them).
#pragma once

#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include <pugixml.hpp>

#include "kme/diagnostics.hpp"
#include "kme/robot.hpp"

namespace kme::robot_xml {

class Reader {
 public:
  Reader(std::string_view text, std::string file) : text_(text), file_(std::move(file)) {
    for (std::size_t i = 0; i < text_.size(); ++i)
      if (text_[i] == '\n') newlines_.push_back(i);
  }

  RobotLoadResult read();

 private:
  int line_of(const pugi::xml_node& node) const { return line_at(static_cast<std::size_t>(node.offset_debug())); }
  int line_at(std::size_t offset) const {
    if (offset > text_.size()) return 0;
    // newlines before the offset, by binary search (a large file stays fast)
    return 1 + static_cast<int>(std::lower_bound(newlines_.begin(), newlines_.end(), offset) - newlines_.begin());
  }
  static std::string text_of(const pugi::xml_node& node) {
    std::string s = node.child_value();
    auto b = s.find_first_not_of(" \t\r\n");
    auto e = s.find_last_not_of(" \t\r\n");
    return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
  }
  void error(const pugi::xml_node& node, std::string msg) { diags_.error(file_, line_of(node), std::move(msg)); }
  void warn(const pugi::xml_node& node, std::string msg) { diags_.warn(file_, line_of(node), std::move(msg)); }
  // a warning that may repeat once per joint or element: the first few are kept, then one summary
  // line per kind (a 16 MiB file of unknown elements makes a few lines, not a million)
  void warn_repeated(const char* kind, const pugi::xml_node& node, std::string msg) {
    if (++repeated_[kind] <= max_repeated_warnings) warn(node, std::move(msg));
  }
  void summarise_repeated();
  // joint index by name, chain index by name: hash lookups keep a large file linear
  int joint_index(std::string_view name) const {
    auto it = joint_by_name_.find(std::string(name));
    return it == joint_by_name_.end() ? -1 : it->second;
  }
  void index_joints(const RobotDescription& robot) {
    joint_by_name_.clear();
    for (std::size_t i = 0; i < robot.joints.size(); ++i) joint_by_name_.emplace(robot.joints[i].name, static_cast<int>(i));
  }
  int chain_index(const std::string& name) const {
    auto it = chain_by_name_.find(name);
    return it == chain_by_name_.end() ? -1 : it->second;
  }
  void add_chain(RobotDescription& robot, Chain chain) {
    chain_by_name_.emplace(chain.name, static_cast<int>(robot.chains.size()));
    robot.chains.push_back(std::move(chain));
  }
  void check_plausible(const pugi::xml_node& node, const Joint& j, const std::string& who);
  void warn_unexpanded_entities(pugi::xml_document& doc);

  std::optional<double> number(const pugi::xml_node& parent, const char* tag, bool required, const std::string& who);
  void read_joint(const pugi::xml_node& node, RobotDescription& robot, std::vector<int>& index_order);
  void read_chains(const pugi::xml_node& root, RobotDescription& robot);
  void derive_chains(RobotDescription& robot);
  void resolve_couplings(RobotDescription& robot, const std::vector<pugi::xml_node>& joint_nodes);
  void resolve_mirror(RobotDescription& robot, const std::vector<pugi::xml_node>& joint_nodes, bool native);
  void read_default_couplings(const pugi::xml_node& root, RobotDescription& robot);
  void read_feet(const pugi::xml_node& root, RobotDescription& robot);

  std::string_view text_;
  std::string file_;
  std::vector<std::size_t> newlines_;
  Diagnostics diags_;
  static constexpr int max_repeated_warnings = 20;
  std::map<std::string, int> repeated_;  // warnings of each repeated kind so far
  std::unordered_map<std::string, int> joint_by_name_;
  std::unordered_map<std::string, int> chain_by_name_;
};

// "coupled"/"matching", "mirrored", "None"/"none"/"" (nullopt: none of them)
std::optional<CouplingKind> parse_coupling(const std::string& s);
// the sign a joint's value takes in the sagittal mirror, by its name (rolls and yaws change sign)
int mirror_sign_from_name(const std::string& name);
// "RKneePitch" for "LKneePitch" and back; "" for a name of no side
std::string swapped_side(const std::string& name);

}  // namespace kme::robot_xml
