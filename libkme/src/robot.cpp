#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>

#include "kme/robot.hpp"

#include <limits>


namespace kme {

namespace fs = std::filesystem;

std::string Color::hex() const {
  static const char* digits = "0123456789ABCDEF";
  std::string out = "#";
  for (std::uint8_t c : {r, g, b}) {
    out += digits[c >> 4];
    out += digits[c & 15];
  }
  return out;
}

namespace {

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// FLTK's default colour map, which the original editor's numeric colours index
Color fltk_color(int index) {
  // first 16: named colours (foreground, background2, inactive, selection, ...)
  static const Color named[16] = {{0, 0, 0},       {255, 0, 0},     {0, 255, 0},   {255, 255, 0},
                                  {0, 0, 255},     {255, 0, 255},   {0, 255, 255}, {255, 255, 255},
                                  {85, 85, 85},    {198, 113, 113}, {113, 198, 113}, {142, 142, 56},
                                  {113, 113, 198}, {142, 56, 142},  {56, 142, 142}, {0, 0, 128}};
  if (index < 16) return named[index];
  // 32..55: grey ramp from black to white
  if (index < 32) return {128, 128, 128};
  if (index < 56) {
    auto v = static_cast<std::uint8_t>((index - 32) * 255 / 23);
    return {v, v, v};
  }
  // 56..255: colour cube of 5 red x 8 green x 5 blue levels
  int c = index - 56;
  int g = c % 8, r = (c / 8) % 5, b = c / 40;
  return {static_cast<std::uint8_t>(r * 255 / 4), static_cast<std::uint8_t>(g * 255 / 7),
          static_cast<std::uint8_t>(b * 255 / 4)};
}

}  // namespace

std::optional<Color> Color::parse(std::string_view text) {
  while (!text.empty() && (text.front() == ' ' || text.front() == '\t')) text.remove_prefix(1);
  while (!text.empty() && (text.back() == ' ' || text.back() == '\t')) text.remove_suffix(1);
  if (text.size() == 7 && text[0] == '#') {
    int v[6];
    for (int i = 0; i < 6; ++i)
      if ((v[i] = hex_digit(text[i + 1])) < 0) return std::nullopt;
    return Color{static_cast<std::uint8_t>(v[0] * 16 + v[1]), static_cast<std::uint8_t>(v[2] * 16 + v[3]),
                 static_cast<std::uint8_t>(v[4] * 16 + v[5])};
  }
  if (!text.empty() && text.size() <= 3 &&
      std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; })) {
    int index = std::atoi(std::string(text).c_str());
    if (index <= 255) return fltk_color(index);
  }
  return std::nullopt;
}

std::string_view to_string(CouplingKind kind) {
  switch (kind) {
    case CouplingKind::none: return "none";
    case CouplingKind::matching: return "matching";
    case CouplingKind::mirrored: return "mirrored";
  }
  return "none";
}

int RobotDescription::index_of(std::string_view joint_name) const {
  for (std::size_t i = 0; i < joints.size(); ++i)
    if (joints[i].name == joint_name) return static_cast<int>(i);
  return -1;
}

int RobotDescription::chain_index(std::string_view chain_name) const {
  for (std::size_t i = 0; i < chains.size(); ++i)
    if (chains[i].name == chain_name) return static_cast<int>(i);
  return -1;
}

std::vector<double> RobotDescription::rest_pose() const {
  std::vector<double> out;
  out.reserve(joints.size());
  for (const auto& j : joints) out.push_back(j.rest);
  return out;
}

std::vector<std::string> RobotDescription::joint_names() const {
  std::vector<std::string> out;
  out.reserve(joints.size());
  for (const auto& j : joints) out.push_back(j.name);
  return out;
}

RobotLoadResult load_robot_file(const std::string& path) {
  RobotLoadResult result;
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    result.diagnostics.error(path, 0, "is a directory, not a robot description");
    return result;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    result.diagnostics.error(path, 0, "cannot open robot description (check the path or use a bundled robot name)");
    return result;
  }
  // a description is a few kilobytes; refuse what cannot be one (/dev/zero, a disk image)
  constexpr std::size_t limit = 16u << 20;
  // sized by the file where it has a size (a 13 KB description costs 13 KB, not 16 MiB of zeros);
  // a pipe or device grows in chunks up to the limit
  std::string text;
  if (auto size = fs::file_size(path, ec); !ec) text.reserve(static_cast<std::size_t>(std::min<std::uintmax_t>(size, limit)) + 1);
  char chunk[1 << 16];
  while (text.size() <= limit && in.read(chunk, sizeof chunk).gcount() > 0)
    text.append(chunk, static_cast<std::size_t>(in.gcount()));
  if (text.size() > limit) {
    result.diagnostics.error(path, 0, "is larger than 16 MiB; not a robot description");
    return result;
  }
  result = load_robot_text(text, path);
  if (result.robot) {
    result.robot->source_file = path;
    if (result.robot->name.empty()) result.robot->name = fs::path(path).stem().string();
    // the physics model path is relative to the description file
    if (!result.robot->model_file.empty() && fs::path(result.robot->model_file).is_relative())
      result.robot->model_file = (fs::absolute(path).parent_path() / result.robot->model_file).lexically_normal().string();
  }
  return result;
}

namespace {

// a bundled robot, read once per file version: finding a motion's robot by its joints tries every
// bundled robot, and every reader and command asks again (each read parses the XML)
RobotLoadResult load_bundled(const fs::path& file, const std::string& name) {
  struct Entry {
    fs::file_time_type modified;
    std::uintmax_t size = 0;
    RobotLoadResult result;
  };
  static std::mutex mutex;
  static std::map<std::string, Entry> cache;
  std::error_code ec;
  const auto modified = fs::last_write_time(file, ec);
  const auto size = ec ? 0 : fs::file_size(file, ec);
  const std::string key = file.string() + "\n" + name;
  {
    std::lock_guard lock(mutex);
    if (const auto it = cache.find(key); !ec && it != cache.end() && it->second.modified == modified && it->second.size == size)
      return it->second.result;
  }
  auto result = load_robot_file(file.string());
  if (result.robot) result.robot->name = name;
  if (!ec) {
    std::lock_guard lock(mutex);
    cache[key] = Entry{modified, size, result};
  }
  return result;
}

}  // namespace

std::vector<std::string> robot_search_path() {
  std::vector<std::string> dirs;
  if (const char* env = std::getenv("KME_ROBOT_PATH")) {
    std::stringstream ss(env);
    for (std::string dir; std::getline(ss, dir, ':');)
      if (!dir.empty()) dirs.push_back(dir);
  }
  std::error_code ec;
  auto exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) dirs.push_back((exe.parent_path() / ".." / "share" / "kme" / "robots").lexically_normal().string());
  return dirs;
}

std::vector<std::string> bundled_robot_names() {
  std::vector<std::string> names;
  for (const auto& dir : robot_search_path()) {
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(dir, ec)) {
      auto p = entry.path();
      if (p.extension() == ".xml" && p.stem().extension() == ".robot") {
        auto name = p.stem().stem().string();
        if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
      }
    }
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::optional<RobotDescription> bundled_robot_for_joints(const std::vector<std::string>& joints) {
  for (const auto& bundled : bundled_robot_names()) {
    auto loaded = find_robot(bundled);
    if (loaded.robot && loaded.robot->joint_names() == joints) return std::move(loaded.robot);
  }
  return std::nullopt;
}

RobotDescription robot_for_joints(const std::string& name, const std::vector<std::string>& joints) {
  if (auto bundled = bundled_robot_for_joints(joints)) {
    bundled->name = name;
    return std::move(*bundled);
  }
  RobotDescription robot;
  robot.name = name;
  robot.limits_note = "unknown: only the joint names are known";
  for (std::size_t i = 0; i < joints.size(); ++i) {
    Joint j;
    j.name = joints[i];
    j.min = -std::numeric_limits<double>::infinity();
    j.max = std::numeric_limits<double>::infinity();
    j.mirror_partner = j.name;
    robot.joints.push_back(std::move(j));
    robot.layout.push_back(static_cast<int>(i));
    robot.mirror_index.push_back(static_cast<int>(i));
  }
  return robot;
}

RobotLoadResult find_robot(const std::string& name_or_path) {
  std::error_code ec;
  bool looks_like_path = name_or_path.find('/') != std::string::npos || name_or_path.ends_with(".xml");
  if (looks_like_path || fs::is_regular_file(name_or_path, ec)) return load_robot_file(name_or_path);
  for (const auto& dir : robot_search_path()) {
    auto candidate = fs::path(dir) / (name_or_path + ".robot.xml");
    if (fs::is_regular_file(candidate, ec)) return load_bundled(candidate, name_or_path);
  }
  RobotLoadResult result;
  std::string known;
  for (const auto& n : bundled_robot_names()) known += (known.empty() ? "" : ", ") + n;
  result.diagnostics.error("", 0,
                           "unknown robot '" + name_or_path + "' (bundled robots: " +
                               (known.empty() ? "none found" : known) + "; or give a path to a description file)");
  return result;
}

}  // namespace kme
