#include "kme/behaviour_file.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "kme/formats/motion_file.hpp"

namespace kme {

namespace {

// "file:line: reason" lines of the executor's reader as diagnostics
void add_reader_errors(const std::string& text, const std::string& path, Diagnostics& out) {
  std::istringstream lines(text);
  std::string line;
  const std::string prefix = path + ":";
  while (std::getline(lines, line)) {
    int number = 0;
    std::string message = line;
    if (line.rfind(prefix, 0) == 0) {
      const std::size_t colon = line.find(':', prefix.size());
      if (colon != std::string::npos) {
        number = std::atoi(line.substr(prefix.size(), colon - prefix.size()).c_str());
        message = line.substr(colon + 1 + (colon + 1 < line.size() && line[colon + 1] == ' ' ? 1 : 0));
      }
    }
    out.error(path, number, message);
  }
}

}  // namespace

bool is_behaviour_path(const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  std::string lower;
  for (char c : ext) lower += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return lower == ".kbeh";
}

LoadedBehaviour load_behaviour(const std::string& path, const RobotDescription* robot) {
  LoadedBehaviour out;
  // the text, through the one reader
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    out.diagnostics.error(path, 0, "cannot open file");
    return out;
  }
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return load_behaviour_text(text, path, robot);
}

LoadedBehaviour load_behaviour_text(const std::string& text, const std::string& path, const RobotDescription* robot) {
  LoadedBehaviour out;
  if (text.size() > (std::size_t(1) << 20)) {
    out.diagnostics.error(path, 0, "larger than 1 MiB, not a behaviour");
    return out;
  }
  exec::behaviour::Tree tree;
  std::string errors;
  if (!exec::behaviour::parse(text, path, &tree, &errors)) {
    add_reader_errors(errors, path, out.diagnostics);
    return out;
  }

  // the robot: the user's, else the one the file names
  if (robot) {
    out.robot = *robot;
    out.robot_note = "given";
    if (!tree.robot.empty() && tree.robot != robot->name)
      out.diagnostics.warn(path, 2, "written for robot '" + tree.robot + "', read for '" + robot->name + "'");
  } else if (!tree.robot.empty()) {
    auto found = find_robot(tree.robot);
    if (!found.robot) {
      out.diagnostics.error(path, 0, "robot '" + tree.robot + "' is not known (kme robots lists them)");
      return out;
    }
    out.robot = std::move(found.robot);
    out.robot_note = "named by the behaviour";
  }

  // each motion once, relative to the behaviour's folder
  const std::filesystem::path folder = std::filesystem::path(path).parent_path();
  for (auto& n : tree.nodes) {
    if (n.op != exec::behaviour::Op::motion) continue;
    const std::filesystem::path written(n.motion);
    const std::string file = (written.is_absolute() ? written : folder / written).lexically_normal().string();
    const auto seen = std::find(out.motion_files.begin(), out.motion_files.end(), file);
    if (seen != out.motion_files.end()) {
      n.motion_index = static_cast<int>(seen - out.motion_files.begin());
      continue;
    }
    const std::string name = exec::BehaviourPlayer::motion_name(n.motion);
    if (std::find(out.motion_names.begin(), out.motion_names.end(), name) != out.motion_names.end()) {
      out.diagnostics.error(path, static_cast<int>(n.line),
                            "a second motion called '" + name + "' (" + n.motion + "): the executor finds motions by that name");
      continue;
    }
    MotionReadResult read = read_motion_for_robot(file, out.robot ? &*out.robot : nullptr, nullptr);
    if (!read.motion || read.diagnostics.has_errors()) {
      out.diagnostics.error(path, static_cast<int>(n.line),
                            "motion " + n.motion + ": " + (read.diagnostics.first_error().empty() ? "cannot be read" : read.diagnostics.first_error()));
      continue;
    }
    if (!out.robot && read.robot) {
      out.robot = read.robot;
      out.robot_note = "the robot of its first motion (" + n.motion + ")";
    }
    if (!out.robot || read.motion->joints != out.robot->joint_names()) {
      out.diagnostics.error(path, static_cast<int>(n.line),
                            "motion " + n.motion + " is not for robot '" + (out.robot ? out.robot->name : std::string("?")) +
                                "' (its joints differ; kme retarget carries a motion to another robot)");
      continue;
    }
    n.motion_index = static_cast<int>(out.motions.size());
    out.motions.push_back(std::move(*read.motion));
    out.motion_files.push_back(file);
    out.motion_names.push_back(name);
  }

  // joint conditions name the robot's joints
  for (auto& c : tree.conditions) {
    if (c.test != exec::behaviour::Test::joint_above && c.test != exec::behaviour::Test::joint_below) continue;
    c.index = out.robot ? out.robot->index_of(c.subject) : -1;
    if (c.index < 0)
      out.diagnostics.error(path, static_cast<int>(c.line),
                            "no joint named '" + c.subject + "'" + (out.robot ? " on robot '" + out.robot->name + "'" : std::string()));
  }
  if (!out.robot && !out.diagnostics.has_errors())
    out.diagnostics.error(path, 0, "no robot: name one with 'robot NAME' in the file or --robot");
  out.diagnostics.sort_by_line();
  out.tree = std::move(tree);
  return out;
}

}  // namespace kme
