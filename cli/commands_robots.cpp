// kme robots, kme robot: the robots KME knows and what a description holds.
#include <cstdio>
#include <iostream>
#include <memory>

#include "cli_common.hpp"
#include "kme/numbers.hpp"

namespace kme::cli {

namespace {

// ---- kme robots ---------------------------------------------------------------------------

int run_robots(bool json) {
  auto names = bundled_robot_names();
  if (names.empty()) {
    std::string path;
    for (const auto& dir : robot_search_path()) path += (path.empty() ? "" : ":") + dir;
    fail("no bundled robots found (searched " + path + "; set KME_ROBOT_PATH)");
  }
  auto list = nlohmann::json::array();
  std::size_t width = 4;
  for (const auto& n : names) width = std::max(width, n.size());
  if (!json) std::cout << pad("NAME", width) << "  JOINTS  DESCRIPTION\n";
  bool broken = false;
  for (const auto& name : names) {
    auto loaded = find_robot(name);
    if (!loaded.robot) {
      broken = true;
      std::cerr << "warning: " << error_line(loaded.diagnostics, "", false) << "\n";
      continue;
    }
    const auto& r = *loaded.robot;
    if (json) {
      list.push_back({{"name", name}, {"joints", r.size()}, {"description", r.description}, {"file", r.source_file}});
    } else {
      std::string d = r.description.empty() ? r.manufacturer + " " + r.type : r.description;
      for (auto& c : d)
        if (c == '\n' || c == '\r' || c == '\t') c = ' ';
      std::cout << pad(name, width) << "  " << pad_left(std::to_string(r.size()), 6) << "  " << d << "\n";
    }
  }
  if (json) std::cout << list.dump(2) << "\n";
  return broken ? error_exit("a bundled robot description could not be read (see the warning above)") : exit_ok;
}

// ---- kme robot ----------------------------------------------------------------------------

int run_robot(const std::string& name_or_path, bool json) {
  auto loaded = find_robot(name_or_path);
  if (!loaded.robot || loaded.diagnostics.has_errors()) {
    auto line = error_line(loaded.diagnostics, "", false);
    fail(line.empty() ? name_or_path + ": cannot load the robot description" : line);
  }
  const auto& r = *loaded.robot;
  const auto& diags = loaded.diagnostics;

  if (json) {
    auto joints = nlohmann::json::array();
    for (std::size_t i = 0; i < r.size(); ++i) {
      const auto& j = r.joints[i];
      nlohmann::json jj = {{"index", i},
                           {"name", j.name},
                           {"min", j.min},
                           {"max", j.max},
                           {"chain", j.chain},
                           {"mirror_partner", j.mirror_partner},
                           {"mirror_sign", j.mirror_sign},
                           {"max_velocity", j.max_velocity},
                           {"rest", j.rest},
                           {"coupled_with", j.coupling_partner},
                           {"coupling", std::string(to_string(j.coupling_kind))}};
      if (j.legacy_min) jj["legacy_min"] = *j.legacy_min;
      if (j.legacy_max) jj["legacy_max"] = *j.legacy_max;
      joints.push_back(jj);
    }
    auto couplings = nlohmann::json::array();
    for (const auto& c : r.default_couplings)
      couplings.push_back({{"left", r.joints[c.left].name},
                           {"right", r.joints[c.right].name},
                           {"kind", std::string(to_string(c.kind))},
                           {"dominant", c.left_dominant ? "left" : "right"}});
    nlohmann::json doc = {{"name", r.name},
                          {"file", r.source_file},
                          {"legacy_format", r.legacy_format},
                          {"manufacturer", r.manufacturer},
                          {"type", r.type},
                          {"description", r.description},
                          {"limits", r.limits_note},
                          {"joints", joints},
                          {"default_couplings", couplings},
                          {"warnings", to_json(diags, false)}};
    std::cout << doc.dump(2) << "\n";
    return exit_ok;
  }

  print_warnings(diags, name_or_path);
  std::cout << "robot:        " << r.name << "\n"
            << "file:         " << r.source_file << " ("
            << (r.legacy_format ? "original KME robot config" : "KME robot description") << ")\n";
  if (!r.manufacturer.empty()) std::cout << "manufacturer: " << r.manufacturer << "\n";
  if (!r.type.empty()) std::cout << "type:         " << r.type << "\n";
  if (!r.description.empty()) std::cout << "description:  " << r.description << "\n";
  std::cout << "limits:       " << r.limits_note << "\n"
            << "joints:       " << r.size() << "\n\n";

  std::size_t name_w = 4, chain_w = 5, mirror_w = 6;
  for (const auto& j : r.joints) {
    name_w = std::max(name_w, j.name.size());
    chain_w = std::max(chain_w, j.chain.size());
    mirror_w = std::max(mirror_w, j.mirror_partner.size() + 3);
  }
  std::cout << pad_left("#", 3) << "  " << pad("NAME", name_w) << "  " << pad_left("MIN", 8) << "  "
            << pad_left("MAX", 8) << "  " << pad("CHAIN", chain_w) << "  " << pad("MIRROR", mirror_w) << "  "
            << pad_left("MAX VEL", 7) << "  COUPLING\n";
  for (std::size_t i = 0; i < r.size(); ++i) {
    const auto& j = r.joints[i];
    std::string coupling =
        j.coupling_partner.empty() ? "-" : j.coupling_partner + " (" + std::string(to_string(j.coupling_kind)) + ")";
    std::cout << pad_left(std::to_string(i), 3) << "  " << pad(j.name, name_w) << "  "
              << pad_left(format_fixed(j.min, 4), 8) << "  " << pad_left(format_fixed(j.max, 4), 8) << "  "
              << pad(j.chain, chain_w) << "  " << pad(j.mirror_partner + (j.mirror_sign < 0 ? " -1" : " +1"), mirror_w)
              << "  " << pad_left(j.max_velocity > 0 ? format_fixed(j.max_velocity, 2) : "-", 7) << "  " << coupling
              << "\n";
  }
  for (const auto& c : r.default_couplings)
    std::cout << "\ndefault coupling: " << r.joints[c.left].name << " and " << r.joints[c.right].name << " ("
              << to_string(c.kind) << ", " << (c.left_dominant ? r.joints[c.left].name : r.joints[c.right].name)
              << " leads)\n";
  return exit_ok;
}

}  // namespace

void add_robot_commands(CLI::App& app, std::vector<Command>& commands) {
  {
    auto json = std::make_shared<bool>(false);
    auto* sub = app.add_subcommand("robots", "list the bundled robots");
    sub->add_flag("--json", *json, "print JSON: a list of {name, joints, description, file}");
    sub->footer("Robots are looked up in $KME_ROBOT_PATH, then <kme>/../share/kme/robots (build/share/kme in a build). "
                "Exit status: 0 listed, 1 a description could not be read.");
    commands.push_back({sub, [json] { return run_robots(*json); }});
  }
  {
    struct Options {
      std::string robot;
      bool json = false;
    };
    auto o = std::make_shared<Options>();
    auto* sub = app.add_subcommand("robot", "show a robot's joints, limits, chains and mirror map");
    sub->add_option("ROBOT", o->robot, "a bundled robot name (see 'kme robots') or a robot description file");
    sub->add_flag("--json", o->json, "print JSON: the description, its joints and its warnings");
    sub->footer("Warnings about the description go to stderr. Exit status: 0 read, 1 the description has "
                "errors (file:line shown), 2 usage error.");
    commands.push_back({sub, [o] {
                          if (o->robot.empty()) fail("kme robot: ROBOT is required (or: kme robot import MODEL)", exit_usage);
                          return run_robot(o->robot, o->json);
                        }});
  }
}

}  // namespace kme::cli
