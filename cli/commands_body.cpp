// kme ik: Cartesian posing for scripts, on the robot's body model (kme::body::IkSolver); kme
// robot import; kme balance (commands_balance.cpp).
#include "commands_body.hpp"

#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>

#include "kme/numbers.hpp"

#if KME_HAVE_BODY
#include "kme/body/ik.hpp"
#include "kme/body/import.hpp"
#endif

namespace kme::cli {

#if KME_HAVE_BODY
namespace {

using json = nlohmann::ordered_json;

constexpr double kReachTolerance = 0.001;  // m: a target farther than this is not reached (exit 3)

const char* const robot_help = "the robot: a bundled name (nao-rc, nao-v6, nao-academics) or a description file";

// the body model of a robot, or a failure that says why
body::BodyModelPtr body_of(const RobotDescription& robot) {
  std::string error;
  auto model = body::BodyModel::load(robot, &error);
  if (!model) fail(error);
  return model;
}

// a pose file as `kme capture --json` writes it ({"HeadYaw": 0.1, ...}) or as `kme ik --json`
// does ({"pose": {...}, ...}): description values, NaN for joints it does not name
std::vector<double> read_pose(const std::string& path, const RobotDescription& robot) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path + ": cannot open for reading (does it exist?)");
  std::stringstream text;
  text << in.rdbuf();
  json doc;
  try {
    doc = json::parse(text.str());
  } catch (const json::parse_error& e) {
    fail(path + ": not JSON: " + e.what());
  }
  if (doc.is_object() && doc.contains("pose") && doc["pose"].is_object()) doc = doc["pose"];
  if (!doc.is_object())
    fail(path + ": expected a JSON object of joint name -> radians (as kme capture --json writes)");
  std::vector<double> pose(robot.size(), NAN);
  for (const auto& [name, value] : doc.items()) {
    const int j = robot.index_of(name);
    if (j < 0) fail(path + ": joint '" + name + "' is not a joint of robot '" + robot.name + "'");
    if (!value.is_number() || !std::isfinite(value.get<double>()))
      fail(path + ": joint '" + name + "': expected a number of radians, got " + value.dump());
    pose[static_cast<std::size_t>(j)] = value.get<double>();
  }
  return pose;
}

// "BODY=X,Y,Z" (metres, root frame)
body::IkTarget parse_target(const std::string& text, const body::BodyModel& model) {
  const auto eq = text.rfind('=');
  const auto usage = "--target '" + text + "': expected BODY=X,Y,Z (metres in the root body's frame)";
  if (eq == std::string::npos || eq == 0) fail(usage, exit_usage);
  body::Vec3 p{};
  std::stringstream numbers(text.substr(eq + 1));
  std::string field;
  int n = 0;
  while (std::getline(numbers, field, ',')) {
    auto v = parse_double(field);
    if (n >= 3 || !v || !std::isfinite(*v)) fail(usage, exit_usage);
    p[static_cast<std::size_t>(n++)] = *v;
  }
  if (n != 3) fail(usage, exit_usage);
  std::string error;
  auto t = body::make_target(model, text.substr(0, eq), p, &error);
  if (!t) fail("--target: " + error);
  return *t;
}

// --lock NAME: a joint or a chain of the robot
void lock(const std::string& name, const RobotDescription& robot, std::vector<bool>& locked) {
  if (const int j = robot.index_of(name); j >= 0) {
    locked[static_cast<std::size_t>(j)] = true;
    return;
  }
  if (const int c = robot.chain_index(name); c >= 0) {
    for (int j : robot.chains[static_cast<std::size_t>(c)].joints) locked[static_cast<std::size_t>(j)] = true;
    return;
  }
  fail("--lock '" + name + "': not a joint or chain of robot '" + robot.name + "'", exit_usage);
}

std::string millimetres(double metres) { return format_fixed(1000 * metres, 2) + " mm"; }

// ---- kme ik ---------------------------------------------------------------------------------

struct IkOptions {
  std::string robot, pose;
  std::vector<std::string> targets, locks;
  bool keep_feet = false, keep_com = false, json = false;
};

int run_ik(const IkOptions& o) {
  const RobotDescription robot = *robot_option(o.robot);
  const auto model = body_of(robot);
  std::vector<double> start = o.pose.empty() ? robot.rest_pose() : read_pose(o.pose, robot);
  std::vector<body::IkTarget> targets;
  std::vector<std::string> names;
  for (const std::string& t : o.targets) {
    targets.push_back(parse_target(t, *model));
    names.push_back(t.substr(0, t.rfind('=')));
  }
  body::IkOptions options;
  options.keep_feet = o.keep_feet;
  options.keep_com = o.keep_com;
  if ((o.keep_feet || o.keep_com) && model->feet().empty())
    fail("--keep-feet/--keep-com: the model of robot '" + robot.name + "' has no feet (name them with <Foot> in " +
         robot.source_file + ")");
  options.locked.assign(robot.size(), false);
  for (const std::string& l : o.locks) lock(l, robot, options.locked);

  body::IkSolver solver(model);
  const body::IkResult r = solver.solve(start, targets, options);

  // what was not reached, in the order given
  std::vector<std::string> problems;
  for (std::size_t i = 0; i < targets.size(); ++i)
    if (r.position_errors[i] > kReachTolerance)
      problems.push_back("target " + names[i] + " not reached: " + millimetres(r.position_errors[i]) + " away");
  if (r.pin_error > kReachTolerance) problems.push_back("the feet moved by " + millimetres(r.pin_error));
  if (o.keep_com && !(r.com_margin >= 0))
    problems.push_back("the centre of mass is " + millimetres(-r.com_margin) + " outside the support polygon");

  if (o.json) {
    json doc;
    json pose = json::object();
    for (std::size_t i = 0; i < robot.size(); ++i) pose[robot.joints[i].name] = r.pose[i];
    doc["pose"] = pose;
    doc["error"] = r.error;
    json per = json::array();
    for (std::size_t i = 0; i < targets.size(); ++i) per.push_back({{"body", names[i]}, {"error", r.position_errors[i]}});
    doc["targets"] = per;
    if (o.keep_feet || o.keep_com) doc["feet_error"] = r.pin_error;
    if (o.keep_com) doc["com_margin"] = r.com_margin;
    doc["reached"] = problems.empty();
    std::cout << doc.dump(2) << "\n";
  } else {
    // a table a person reads: names aligned, 4 decimals (--json keeps every digit)
    for (std::size_t i = 0; i < robot.size(); ++i)
      std::cout << pad(robot.joints[i].name, 16) << " " << pad_left(format_fixed(r.pose[i], 4), 8) << "\n";
    std::cout << "error " << millimetres(r.error);
    if (o.keep_com) std::cout << ", stability margin " << millimetres(r.com_margin);
    std::cout << " (" << r.iterations << " iterations)\n";
  }
  if (!problems.empty()) {
    std::string all;
    for (const auto& p : problems) all += (all.empty() ? "" : "; ") + p;
    return error_exit(all + " (the nearest pose is printed)", exit_findings);
  }
  return exit_ok;
}

// ---- kme robot import -----------------------------------------------------------------------

struct ImportOptions {
  std::string model, name, out;
  bool json = false;
};

int run_import(const ImportOptions& o) {
  body::ImportOptions options;
  options.name = o.name;
  options.out_dir = o.out;
  const body::ImportResult r = body::import_robot(o.model, options);
  if (!r.robot) fail(r.error);
  const RobotDescription& robot = *r.robot;
  std::vector<std::string> chains, feet;
  for (const auto& c : robot.chains) chains.push_back(c.name);
  for (const auto& f : robot.feet) feet.push_back(f.body);
  int pairs = 0;
  for (std::size_t i = 0; i < robot.size(); ++i) pairs += robot.mirror_index[i] > static_cast<int>(i);
  if (o.json) {
    json doc;
    doc["robot"] = robot.name;
    doc["description"] = r.description_path;
    doc["model"] = robot.model_file;
    doc["sim_model"] = r.sim_model_path.empty() ? json(nullptr) : json(r.sim_model_path);
    doc["joints"] = robot.joint_names();
    doc["chains"] = chains;
    doc["mirror_pairs"] = pairs;
    doc["shared_motors"] = robot.default_couplings.size();
    doc["feet"] = feet;
    doc["notes"] = r.notes;
    std::cout << doc.dump(2) << "\n";
    return exit_ok;
  }
  auto list = [](const std::vector<std::string>& v) {
    std::string s;
    for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
    return s.empty() ? std::string("none") : s;
  };
  std::cout << "wrote " << r.description_path << "\n"
            << "  robot:   " << robot.name << ", " << robot.size() << " joints\n"
            << "  chains:  " << list(chains) << "\n"
            << "  mirror:  " << pairs << " pairs\n"
            << "  motors:  " << robot.default_couplings.size() << " shared\n"
            << "  feet:    " << list(feet) << "\n"
            << "  model:   " << robot.model_file
            << (r.sim_model_path.empty() ? "" : " (a simulator-ready copy of " + o.model + ")") << "\n";
  for (const auto& n : r.notes) std::cerr << "kme: note: " << n << "\n";
  std::cout << "try: kme robot " << r.description_path << "; kme-server --robot " << r.description_path
            << " --backend sim\n";
  return exit_ok;
}

}  // namespace

void add_body_commands(CLI::App& app, std::vector<Command>& commands) {
  if (CLI::App* robot = app.get_subcommand("robot")) {
    auto o = std::make_shared<ImportOptions>();
    auto* sub = robot->add_subcommand("import", "write a KME robot description for a MuJoCo model (MJCF or URDF)");
    sub->add_option("MODEL", o->model, "the model: MJCF (.xml) or URDF (.urdf)")->required();
    sub->add_option("--name", o->name, "the robot's name (default: the model's name, else the file's stem)");
    sub->add_option("--out", o->out, "directory for NAME.robot.xml (and NAME.sim.xml when the simulator needs a copy); "
                                     "default: the current directory")
        ->option_text("DIR");
    sub->add_flag("--json", o->json, "print JSON: what was written and guessed");
    sub->footer("Joints and limits come from the model; chains, mirror pairs and signs, shared motors and feet are "
                "guessed (notes on stderr say how); check them with 'kme robot FILE'.");
    // before `kme robot`'s own entry: main runs the first parsed command
    commands.insert(commands.begin(), Command{sub, [o] { return run_import(*o); }});
  }
  {
    auto o = std::make_shared<IkOptions>();
    auto* sub = app.add_subcommand("ik", "Cartesian posing: the pose that puts bodies of the robot at given points");
    sub->add_option("--robot", o->robot, robot_help)->option_text("NAME|FILE")->required();
    sub->add_option("--pose", o->pose,
                    "start pose: a JSON object joint name -> radians, as kme capture --json writes (default: the "
                    "rest pose); joints it does not name start at rest")
        ->option_text("POSE.json");
    sub->add_option("--target", o->targets,
                    "BODY=X,Y,Z: put body (or site) BODY of the robot's model at X,Y,Z metres in the root body's "
                    "frame (repeatable)")
        ->option_text("BODY=X,Y,Z")
        ->required();
    sub->add_flag("--keep-feet", o->keep_feet, "both feet keep their position and orientation; the body rides on them");
    sub->add_flag("--keep-com", o->keep_com,
                  "the centre of mass stays over the support polygon (implies --keep-feet)");
    sub->add_option("--lock", o->locks, "a joint or chain that must not move (repeatable)")->option_text("NAME");
    sub->add_flag("--json", o->json,
                  "print JSON: pose (joint name -> radians), error (m, the largest), per-target errors, reached");
    sub->footer("Exit status 3: a target is farther than 1 mm from where it should be (or the kept feet or centre of "
                "mass could not be kept); the nearest pose found is printed.");
    commands.push_back({sub, [o] { return run_ik(*o); }});
  }
  add_balance_command(app, commands);
}

#else   // built without MuJoCo (KME_WITH_MUJOCO=OFF): the commands exist and say so

void add_body_commands(CLI::App& app, std::vector<Command>& commands) {
  for (const char* name : {"ik", "balance"}) {
    auto* sub = app.add_subcommand(name, "(not available: this kme was built without MuJoCo)");
    sub->allow_extras();
    commands.push_back({sub, [name] {
                          fail(std::string("kme ") + name + " needs the robot's MuJoCo model, and this kme was built "
                               "without MuJoCo (KME_WITH_MUJOCO=OFF); rebuild with libmujoco-dev installed");
                          return exit_failure;
                        }});
  }
}

#endif

}  // namespace kme::cli
