// import_sim.cpp - kme robot import: the description's fields, and a simulator-ready MJCF copy.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <sstream>

#include <pugixml.hpp>

#include "import_internal.hpp"
#include "kme/body/geometry.hpp"
#include "kme/numbers.hpp"

namespace kme::body::detail {

namespace {

namespace fs = std::filesystem;

constexpr double kSaturation = 0.05;      // rad: a servo reaches its effort at this error
constexpr double kDefaultSpeed = 5.0;     // rad/s where the model gives no velocity
constexpr double kMinEffort = 0.5;        // N m, the least an estimated servo gets

int side_rank(const std::string& side) { return side == "left" ? 0 : side == "centre" ? 1 : 2; }

// N m a joint needs to hold what hangs on it, twice over: subtree weight times its reach (zero pose)
double estimated_effort(const mjModel* m, const mjData* d, const ImportedJoint& j) {
  double reach = 0;
  for (int b = j.body; b < m->nbody; ++b) {
    bool below = false;
    for (int at = b; at > 0 && !below; at = m->body_parentid[at]) below = at == j.body;
    if (!below) continue;
    const mjtNum* c = d->xipos + 3 * b;
    reach = std::max(reach, std::hypot(c[0] - j.anchor[0], c[1] - j.anchor[1], c[2] - j.anchor[2]));
  }
  return std::max(kMinEffort, 2 * m->body_subtreemass[j.body] * 9.81 * reach);
}

std::string vec(std::initializer_list<double> v) {
  std::string out;
  for (double x : v) out += (out.empty() ? "" : " ") + format_double(x);
  return out;
}

bool has_floor(const mjModel* m) {
  for (int g = 0; g < m->ngeom; ++g)
    if (m->geom_bodyid[g] == 0 && m->geom_type[g] == mjGEOM_PLANE) return true;
  return false;
}

bool free_root(const mjModel* m, int root) {
  return m->body_jntnum[root] >= 1 && m->jnt_type[m->body_jntadr[root]] == mjJNT_FREE;
}

// every element of the tree below `node` with the tag
void each(pugi::xml_node node, const char* tag, const std::function<void(pugi::xml_node)>& f) {
  for (auto c : node.children()) {
    if (std::string(c.name()) == tag) f(c);
    each(c, tag, f);
  }
}

}  // namespace

void fill_description(RobotDescription& robot, const std::vector<ImportedJoint>& joints,
                      std::vector<std::string>& notes) {
  (void)notes;
  for (std::size_t i = 0; i < joints.size(); ++i) {
    const ImportedJoint& ij = joints[i];
    Joint j;
    j.name = ij.name;
    j.min = ij.min;
    j.max = ij.max;
    j.color = ij.color;
    j.chain = ij.chain;
    j.rest = ij.rest;
    j.max_effort = ij.effort;
    j.max_velocity = ij.velocity;
    j.mirror_partner = joints[static_cast<std::size_t>(ij.mirror)].name;
    j.mirror_sign = ij.mirror_sign;
    if (ij.mirror != static_cast<int>(i)) {
      // a pair is offered as a coupling the way the original configs do: same sign coupled
      j.coupling_partner = j.mirror_partner;
      j.coupling_kind = ij.mirror_sign > 0 ? CouplingKind::matching : CouplingKind::mirrored;
    }
    robot.joints.push_back(j);
  }
  // chains top to bottom, left to right; the sliders in that order
  std::stable_sort(robot.chains.begin(), robot.chains.end(), [](const Chain& a, const Chain& b) {
    return a.row != b.row ? a.row < b.row : side_rank(a.side) < side_rank(b.side);
  });
  for (Chain& c : robot.chains)
    for (std::size_t i = 0; i < robot.joints.size(); ++i)
      if (robot.joints[i].chain == c.name) {
        c.joints.push_back(static_cast<int>(i));
        robot.layout.push_back(static_cast<int>(i));
      }
  robot.mirror_index.clear();
  for (const ImportedJoint& ij : joints) robot.mirror_index.push_back(ij.mirror);
  const bool efforts = std::any_of(joints.begin(), joints.end(), [](const ImportedJoint& j) { return j.effort > 0; });
  robot.limits_note = "the model's joint ranges are enforced" +
                      std::string(efforts ? "; efforts from its force-limited actuators or URDF <limit effort>" : "") +
                      " (" + robot.description + ")";
}

bool needs_sim_copy(const mjModel* m, const mjData* /*d*/, const std::vector<ImportedJoint>& joints,
                    const RobotDescription& robot) {
  if (std::any_of(joints.begin(), joints.end(), [](const ImportedJoint& j) { return !j.servo; })) return true;
  const int root = m->body_rootid[joints.front().body];
  return !robot.feet.empty() && (!free_root(m, root) || !has_floor(m));
}

bool write_sim_model(const mjModel* m, const mjData* d, const std::string& source, std::vector<ImportedJoint> joints,
                     const RobotDescription& robot, const std::string& path, std::string* error,
                     std::vector<std::string>& notes) {
  auto fail = [&](const std::string& why) {
    if (error) *error = why;
    return false;
  };
  // MuJoCo's own MJCF of what it loaded
  const std::string tmp = path + ".saved.tmp";
  char text[1024] = "";
  if (!mj_saveLastXML(tmp.c_str(), m, text, sizeof text))
    return fail("cannot write a simulator model for " + source + ": " + text);
  pugi::xml_document doc;
  const auto parsed = doc.load_file(tmp.c_str());
  std::error_code ec;
  fs::remove(tmp, ec);
  if (!parsed) return fail("cannot read back MuJoCo's MJCF of " + source + ": " + parsed.description());
  auto mujoco = doc.child("mujoco");
  const fs::path source_dir = fs::absolute(source).parent_path();

  // files (meshes, textures) relative to the source, made absolute
  auto compiler = mujoco.child("compiler");
  if (!compiler) compiler = mujoco.prepend_child("compiler");
  const std::string meshdir = compiler.attribute("meshdir").value(), texturedir = compiler.attribute("texturedir").value();
  for (const char* tag : {"mesh", "hfield", "skin", "texture"})
    each(mujoco, tag, [&](pugi::xml_node n) {
      auto f = n.attribute("file");
      if (!f || fs::path(f.value()).is_absolute()) return;
      const fs::path dir = source_dir / (std::string(tag) == "texture" ? texturedir : meshdir);
      f.set_value((dir / f.value()).lexically_normal().string().c_str());
    });
  compiler.remove_attribute("meshdir");
  compiler.remove_attribute("texturedir");
  if (!compiler.attribute("angle")) compiler.append_attribute("angle") = "radian";

  auto world = mujoco.child("worldbody");
  const int root = m->body_rootid[joints.front().body];
  const std::string root_name = mj_id2name(m, mjOBJ_BODY, root) ? mj_id2name(m, mjOBJ_BODY, root) : "";
  const bool standing = !robot.feet.empty();

  // robot geoms touch the floor only (contype 2 / conaffinity 1), as in the bundled Nao
  each(world, "body", [&](pugi::xml_node b) {
    for (auto g : b.children("geom")) {
      g.remove_attribute("contype");
      g.remove_attribute("conaffinity");
      g.append_attribute("contype") = 2;
      g.append_attribute("conaffinity") = 1;
    }
  });
  if (standing && !has_floor(m)) {
    auto floor = world.prepend_child("geom");
    floor.append_attribute("name") = "floor";
    floor.append_attribute("type") = "plane";
    floor.append_attribute("size") = "5 5 0.1";
    floor.append_attribute("contype") = 1;
    floor.append_attribute("conaffinity") = 2;
    floor.append_attribute("rgba") = "0.3 0.36 0.3 1";
    notes.push_back("the simulator model has a floor (a plane at z = 0)");
  }
  if (standing && !free_root(m, root)) {
    pugi::xml_node body;
    each(world, "body", [&](pugi::xml_node b) {
      if (!body && root_name == b.attribute("name").value()) body = b;
    });
    if (!body) return fail("cannot find the root body '" + root_name + "' in MuJoCo's MJCF of " + source);
    if (m->body_jntnum[root] > 0) {
      // a free joint needs a body of its own: wrap the root in one
      auto wrap = world.insert_child_before("body", body);
      wrap.append_attribute("name") = "kme_root";
      auto inertial = wrap.append_child("inertial");
      inertial.append_attribute("pos") = "0 0 0";
      inertial.append_attribute("mass") = "0.001";
      inertial.append_attribute("diaginertia") = "1e-06 1e-06 1e-06";
      wrap.append_child("freejoint").append_attribute("name") = "root";
      wrap.append_move(body);
      body = wrap;
    } else {
      body.prepend_child("freejoint").append_attribute("name") = "root";
    }
    // the lowest sole point on the floor
    const double lowest = lowest_robot_z(m, d);
    std::istringstream pos(body.attribute("pos").as_string("0 0 0"));
    double x = 0, y = 0, z = 0;
    pos >> x >> y >> z;
    if (std::isfinite(lowest)) z -= lowest;
    body.remove_attribute("pos");
    body.append_attribute("pos") = vec({x, y, z}).c_str();
    mujoco.remove_child("keyframe");  // their qpos no longer fits
    notes.push_back("the simulator model's root body '" + root_name + "' floats (a free joint)");
  }

  // a position servo per joint that has none: kp saturates at the effort after 0.05 rad, damping
  // caps the speed, armature keeps the explicit servo stable at the model's timestep
  std::map<std::string, pugi::xml_node> joint_nodes;
  each(world, "joint", [&](pugi::xml_node j) { joint_nodes[j.attribute("name").value()] = j; });
  auto actuator = mujoco.child("actuator");
  if (!actuator) actuator = mujoco.append_child("actuator");
  const double dt = m->opt.timestep;
  int estimated = 0;
  for (ImportedJoint& j : joints) {
    if (j.servo) continue;
    double effort = j.effort;
    if (!(effort > 0)) {
      effort = estimated_effort(m, d, j);
      ++estimated;
    }
    const double kp = effort / kSaturation;
    const double speed = j.velocity > 0 ? j.velocity : kDefaultSpeed;
    auto node = joint_nodes[j.name];
    if (node) {
      const double damping = std::max(node.attribute("damping").as_double(0), effort / speed);
      const double armature = std::max(node.attribute("armature").as_double(0), 2 * kp * dt * dt);
      node.remove_attribute("damping");
      node.remove_attribute("armature");
      node.append_attribute("damping") = format_double(damping).c_str();
      node.append_attribute("armature") = format_double(armature).c_str();
    }
    auto p = actuator.append_child("position");
    p.append_attribute("name") = (mj_name2id(m, mjOBJ_ACTUATOR, j.name.c_str()) >= 0 ? "kme_" + j.name : j.name).c_str();
    p.append_attribute("joint") = j.name.c_str();
    p.append_attribute("kp") = format_double(kp).c_str();
    p.append_attribute("ctrllimited") = "true";
    p.append_attribute("ctrlrange") = vec({j.min, j.max}).c_str();
    p.append_attribute("forcelimited") = "true";
    p.append_attribute("forcerange") = vec({-effort, effort}).c_str();
  }
  if (estimated > 0)
    notes.push_back("the simulator's servo strength of " + std::to_string(estimated) +
                    " joint(s) without an effort in the model is estimated from the weight they carry");

  doc.prepend_child(pugi::node_comment)
      .set_value((" simulator model of " + fs::path(source).filename().string() +
                  ", written by kme robot import: MuJoCo's MJCF of it with position servos (kp = effort / 0.05 rad, "
                  "damping = effort / speed), robot geoms touching only the floor" +
                  std::string(standing ? ", a free root and a floor " : " "))
                     .c_str());
  if (!doc.save_file(path.c_str(), "  ")) return fail("cannot write " + path);
  // it must load
  char check[1024] = "";
  mjModel* back = mj_loadXML(path.c_str(), nullptr, check, sizeof check);
  if (!back) return fail("the simulator model " + path + " does not load: " + check);
  mj_deleteModel(back);
  return true;
}

}  // namespace kme::body::detail
