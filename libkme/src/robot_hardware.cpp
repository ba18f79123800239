// <hardware> blocks of a robot description (docs/hardware.md): read into HardwareInfo, numbers
// and joint names checked here, backend-specific names left to the backend.
#include "robot_hardware.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "kme/numbers.hpp"

namespace kme {

std::string HardwareInfo::parameter(std::string_view name, std::string_view fallback) const {
  auto it = parameters.find(std::string(name));
  return it == parameters.end() ? std::string(fallback) : it->second;
}

std::string HardwareInfo::unknown_parameter(std::initializer_list<std::string_view> known) const {
  for (const auto& entry : parameters) {
    if (std::find(known.begin(), known.end(), entry.first) != known.end()) continue;
    std::string list;
    for (std::string_view k : known) list += (list.empty() ? "" : ", ") + std::string(k);
    return "unknown <param name=\"" + entry.first + "\"> (known: " + list + ")";
  }
  return "";
}

bool HardwareInfo::number_parameter(std::string_view name, double fallback, double lo, double hi, double* out) const {
  const std::string text = parameter(name);
  if (text.empty()) return (*out = fallback), true;
  const auto v = parse_double(text);
  if (!v || !(*v >= lo && *v <= hi)) return false;
  return (*out = *v), true;
}

const HardwareJoint* HardwareInfo::joint_named(std::string_view joint_name) const {
  for (const auto& j : joints)
    if (j.name == joint_name) return &j;
  return nullptr;
}

std::string HardwareInfo::where() const {
  if (source_file.empty()) return {};
  return source_file + (source_line > 0 ? ":" + std::to_string(source_line) : "") + ": ";
}

const HardwareInfo* RobotDescription::hardware_for(std::string_view backend) const {
  for (const auto& h : hardware)
    if (h.backend == backend) return &h;
  return nullptr;
}

namespace {

std::string trimmed(std::string s) {
  auto b = s.find_first_not_of(" \t\r\n");
  auto e = s.find_last_not_of(" \t\r\n");
  return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

class HardwareReader {
 public:
  HardwareReader(const RobotDescription& robot, Diagnostics& diags, const std::string& file, const LineOf& line_of)
      : robot_(robot), diags_(diags), file_(file), line_of_(line_of) {}

  std::optional<HardwareInfo> read(const pugi::xml_node& node);

 private:
  void error(const pugi::xml_node& n, std::string m) { diags_.error(file_, line_of_(n), std::move(m)); }
  void warn(const pugi::xml_node& n, std::string m) { diags_.warn(file_, line_of_(n), std::move(m)); }
  // a finite number attribute; nullopt (with an error) when malformed, `fallback` when absent
  std::optional<double> number(const pugi::xml_node& n, const char* attr, double fallback, const std::string& who,
                               bool* ok);
  void read_params(const pugi::xml_node& n, std::map<std::string, std::string>& out, const std::string& who);
  void read_joint(const pugi::xml_node& n, HardwareInfo& info, std::set<int>& ids, std::set<int>& joints);

  const RobotDescription& robot_;
  Diagnostics& diags_;
  const std::string& file_;
  const LineOf& line_of_;
};

std::optional<double> HardwareReader::number(const pugi::xml_node& n, const char* attr, double fallback,
                                             const std::string& who, bool* ok) {
  auto a = n.attribute(attr);
  if (!a) return fallback;
  auto v = parse_double(trimmed(a.value()));
  if (!v || !std::isfinite(*v)) {
    error(n, who + ": " + attr + "=\"" + excerpt(a.value()) + "\" is not a finite number");
    *ok = false;
    return std::nullopt;
  }
  return v;
}

void HardwareReader::read_params(const pugi::xml_node& n, std::map<std::string, std::string>& out,
                                 const std::string& who) {
  for (auto p : n.children("param")) {
    std::string name = trimmed(p.attribute("name").value());
    if (name.empty()) {
      error(p, who + ": <param> without a name attribute");
      continue;
    }
    if (out.count(name)) warn(p, who + ": parameter '" + name + "' given twice; the last one counts");
    out[name] = trimmed(p.child_value());
  }
}

void HardwareReader::read_joint(const pugi::xml_node& n, HardwareInfo& info, std::set<int>& ids,
                                std::set<int>& joints) {
  HardwareJoint j;
  j.source_line = line_of_(n);
  j.name = trimmed(n.attribute("name").value());
  const std::string who = "<hardware backend=\"" + info.backend + "\"> joint '" + j.name + "'";
  if (j.name.empty()) {
    error(n, "<hardware backend=\"" + info.backend + "\">: <joint> without a name attribute");
    return;
  }
  j.joint = robot_.index_of(j.name);
  if (j.joint < 0) {
    error(n, who + " is not a joint of this robot");
    return;
  }
  if (!joints.insert(j.joint).second) {
    error(n, who + " is listed twice in this <hardware> block");
    return;
  }
  bool ok = true;
  auto id = number(n, "id", -1, who, &ok);
  if (id && n.attribute("id")) {
    if (*id != std::floor(*id) || *id < 0 || *id > 252) {
      error(n, who + ": id " + format_double(*id) + " must be a whole number 0..252");
      ok = false;
    } else {
      j.id = static_cast<int>(*id);
      if (!ids.insert(j.id).second) {
        error(n, who + ": servo id " + std::to_string(j.id) + " is used by another joint of this block");
        ok = false;
      }
    }
  }
  j.model = trimmed(n.attribute("model").value());
  j.offset = number(n, "offset", 0, who, &ok).value_or(0);
  auto sign = number(n, "sign", 1, who, &ok);
  if (sign && *sign != 1 && *sign != -1) {
    error(n, who + ": sign must be 1 or -1");
    ok = false;
  }
  j.sign = sign && *sign < 0 ? -1 : +1;
  j.ticks_per_radian = number(n, "ticksPerRadian", 0, who, &ok).value_or(0);
  if (n.attribute("ticksPerRadian") && !(j.ticks_per_radian > 0)) {
    error(n, who + ": ticksPerRadian must be greater than 0");
    ok = false;
  }
  j.ratio = number(n, "ratio", 1, who, &ok).value_or(1);
  if (j.ratio == 0) {
    error(n, who + ": ratio must not be 0");
    ok = false;
  }
  static const std::set<std::string> known = {"name", "id", "model", "offset", "sign", "ticksPerRadian", "ratio"};
  for (auto a : n.attributes())
    if (!known.count(a.name()))
      warn(n, who + ": unknown attribute " + std::string(a.name()) + " ignored (backend settings go in <param name=\"" +
                  a.name() + "\">)");
  read_params(n, j.parameters, who);
  if (ok) info.joints.push_back(std::move(j));
}

std::optional<HardwareInfo> HardwareReader::read(const pugi::xml_node& node) {
  HardwareInfo info;
  info.source_file = file_;
  info.source_line = line_of_(node);
  info.backend = trimmed(node.attribute("backend").value());
  if (info.backend.empty()) {
    error(node, "<hardware> without a backend attribute (e.g. backend=\"dynamixel\")");
    return std::nullopt;
  }
  const std::string who = "<hardware backend=\"" + info.backend + "\">";
  info.device = trimmed(node.attribute("device").value());
  info.protocol = trimmed(node.attribute("protocol").value());
  info.model = trimmed(node.attribute("model").value());
  bool ok = true;
  if (auto baud = number(node, "baud", 0, who, &ok); baud && node.attribute("baud")) {
    if (*baud != std::floor(*baud) || *baud <= 0 || *baud > 20'000'000) {
      error(node, who + ": baud " + format_double(*baud) + " must be a whole number of bits per second");
      ok = false;
    } else {
      info.baud = static_cast<int>(*baud);
    }
  }
  static const std::set<std::string> known = {"backend", "device", "baud", "protocol", "model"};
  for (auto a : node.attributes())
    if (!known.count(a.name()))
      warn(node, who + ": unknown attribute " + std::string(a.name()) + " ignored (backend settings go in <param name=\"" +
                     a.name() + "\">)");
  read_params(node, info.parameters, who);
  std::set<int> ids, joints;
  for (auto child : node.children()) {
    if (child.type() != pugi::node_element) continue;
    const std::string tag = child.name();
    if (tag == "joint")
      read_joint(child, info, ids, joints);
    else if (tag != "param")
      warn(child, who + ": unknown element <" + tag + "> ignored (known: <param>, <joint>)");
  }
  if (!ok) return std::nullopt;
  return info;
}

}  // namespace

void read_hardware_blocks(const pugi::xml_node& root, RobotDescription& robot, Diagnostics& diags,
                          const std::string& file, const LineOf& line_of) {
  HardwareReader reader(robot, diags, file, line_of);
  for (auto node : root.children("hardware")) {
    auto info = reader.read(node);
    if (!info) continue;
    if (const HardwareInfo* first = robot.hardware_for(info->backend)) {
      diags.error(file, info->source_line,
                  "a second <hardware backend=\"" + info->backend + "\"> block (the first is on line " +
                      std::to_string(first->source_line) + "); one block per backend");
      continue;
    }
    robot.hardware.push_back(std::move(*info));
  }
}

}  // namespace kme
