// import.cpp - kme robot import: a description guessed from a MuJoCo model's tree, names and axes.
#include "kme/body/import.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <cstdlib>
#include <sstream>
#include <fstream>
#include <map>
#include <numbers>
#include <set>

#include <pugixml.hpp>
#include <unistd.h>

#include "import_internal.hpp"
#include "kme/body/model.hpp"

namespace kme::body {

namespace {

namespace fs = std::filesystem;
using detail::ImportedJoint;

std::string lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

const char* name_of(const mjModel* m, int type, int id) {
  const char* n = mj_id2name(m, type, id);
  return n ? n : "";
}

bool contains_any(const std::string& text, std::initializer_list<const char*> words) {
  const std::string t = lower(text);
  return std::any_of(words.begin(), words.end(), [&](const char* w) { return t.find(w) != std::string::npos; });
}

// the words of a name, lower case: "l_sho_pitch_link" -> l, sho, pitch, link
std::vector<std::string> tokens_of(const std::string& text) {
  std::vector<std::string> out(1);
  for (char c : lower(text)) {
    if (std::isalnum(static_cast<unsigned char>(c)))
      out.back() += c;
    else if (!out.back().empty())
      out.emplace_back();
  }
  if (out.back().empty()) out.pop_back();
  return out;
}

// one of the words is a token of text (for abbreviations a substring would find everywhere:
// "el" of ROBOTIS's l_el is in "pelvis" and "wheel")
bool has_token(const std::string& text, std::initializer_list<const char*> words) {
  const auto tokens = tokens_of(text);
  return std::any_of(words.begin(), words.end(),
                     [&](const char* w) { return std::find(tokens.begin(), tokens.end(), w) != tokens.end(); });
}

// a body's name as a chain's, without its side and "link" words: l_tail_2_link -> Tail_2
std::string chain_word(const std::string& body) {
  std::string out;
  for (const auto& t : tokens_of(body)) {
    if (t == "l" || t == "r" || t == "left" || t == "right" || t == "link") continue;
    out += (out.empty() ? "" : "_") + t;
  }
  if (!out.empty()) out[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(out[0])));
  return out;
}

// ---- URDF limits MuJoCo does not keep (effort, velocity) ----

struct UrdfLimit {
  double effort = 0, velocity = 0;
};

std::map<std::string, UrdfLimit> urdf_limits(const std::string& path) {
  std::map<std::string, UrdfLimit> out;
  pugi::xml_document doc;
  if (!doc.load_file(path.c_str())) return out;
  for (auto j : doc.child("robot").children("joint")) {
    auto limit = j.child("limit");
    if (!limit) continue;
    out[j.attribute("name").value()] = UrdfLimit{std::fabs(limit.attribute("effort").as_double(0)),
                                                 std::fabs(limit.attribute("velocity").as_double(0))};
  }
  return out;
}

// ---- mirror partners by name: L/R prefixes, left/right, _l/_r ----

std::vector<std::string> swapped_names(const std::string& n) {
  std::vector<std::string> out;
  auto swap_at = [&](std::size_t pos, const std::string& from, const std::string& to) {
    std::string s = n;
    s.replace(pos, from.size(), to);
    out.push_back(s);
  };
  // "LShoulderPitch" <-> "RShoulderPitch"
  if (n.size() > 1 && (n[0] == 'L' || n[0] == 'R') && std::isupper(static_cast<unsigned char>(n[1])))
    swap_at(0, n.substr(0, 1), n[0] == 'L' ? "R" : "L");
  // "l_hip" <-> "r_hip", "L_hip"
  if (n.size() > 2 && (n[1] == '_' || n[1] == '-') && std::strchr("lrLR", n[0]))
    swap_at(0, n.substr(0, 1), std::string(1, n[0] == 'l' ? 'r' : n[0] == 'r' ? 'l' : n[0] == 'L' ? 'R' : 'L'));
  // "hip_l" <-> "hip_r", "hip_l_pitch"
  for (std::size_t p = 1; p + 1 < n.size() + 1; ++p) {
    if ((n[p - 1] != '_' && n[p - 1] != '-') || !std::strchr("lrLR", n[p])) continue;
    if (p + 1 < n.size() && n[p + 1] != '_' && n[p + 1] != '-') continue;
    swap_at(p, n.substr(p, 1), std::string(1, n[p] == 'l' ? 'r' : n[p] == 'r' ? 'l' : n[p] == 'L' ? 'R' : 'L'));
  }
  // "left_knee" <-> "right_knee", "LeftKnee", "LEFT"
  for (auto [a, b] : {std::pair{"left", "right"}, {"Left", "Right"}, {"LEFT", "RIGHT"}}) {
    for (auto [from, to] : {std::pair{a, b}, {b, a}})
      if (auto p = n.find(from); p != std::string::npos) swap_at(p, from, to);
  }
  return out;
}

// "L", "R" or "" from a name's side tokens
std::string side_of_name(const std::string& n) {
  for (const std::string& s : swapped_names(n)) {
    // the swap changed a side token: which one was there
    for (std::size_t i = 0; i < n.size() && i < s.size(); ++i)
      if (n[i] != s[i]) return std::tolower(static_cast<unsigned char>(n[i])) == 'l' ? "L" : "R";
  }
  return "";
}

}  // namespace

namespace detail {

// ---- what the tree says ----

struct Describer {
  const mjModel* m;
  mjData* d;
  std::string path;
  std::vector<ImportedJoint>& joints;
  std::vector<std::string>& notes;
  RobotDescription& robot;
  std::vector<int> joint_of_mj;  // per model joint: index into joints, -1

  // joints in actuator order when every joint has one actuator, else in tree order
  void collect_joints() {
    const auto urdf = urdf_limits(path);
    std::vector<int> order;
    std::vector<int> actuated(static_cast<std::size_t>(m->njnt), -1);
    for (int a = 0; a < m->nu; ++a)
      if (m->actuator_trntype[a] == mjTRN_JOINT && actuated[static_cast<std::size_t>(m->actuator_trnid[2 * a])] < 0)
        actuated[static_cast<std::size_t>(m->actuator_trnid[2 * a])] = a;
    for (int a = 0; a < m->nu; ++a)
      if (m->actuator_trntype[a] == mjTRN_JOINT && actuated[static_cast<std::size_t>(m->actuator_trnid[2 * a])] == a)
        order.push_back(m->actuator_trnid[2 * a]);
    std::vector<int> tree;
    for (int j = 0; j < m->njnt; ++j)
      if (m->jnt_type[j] == mjJNT_HINGE || m->jnt_type[j] == mjJNT_SLIDE) tree.push_back(j);
    const bool by_actuators = !order.empty() && std::all_of(tree.begin(), tree.end(), [&](int j) {
      return actuated[static_cast<std::size_t>(j)] >= 0;
    });
    if (!by_actuators) order = tree;

    int key = mj_name2id(m, mjOBJ_KEY, "rest");
    if (key < 0 && m->nkey > 0) key = 0;
    const mjtNum* rest = key >= 0 ? m->key_qpos + static_cast<std::size_t>(key) * m->nq : m->qpos0;
    joint_of_mj.assign(static_cast<std::size_t>(m->njnt), -1);
    for (int j : order) {
      if (m->jnt_type[j] != mjJNT_HINGE && m->jnt_type[j] != mjJNT_SLIDE) continue;
      ImportedJoint ij;
      ij.mj = j;
      ij.name = name_of(m, mjOBJ_JOINT, j);
      if (ij.name.empty()) {
        notes.push_back("skipped joint " + std::to_string(j) + " of body '" + name_of(m, mjOBJ_BODY, m->jnt_bodyid[j]) +
                        "': it has no name (name it in the model to pose it)");
        continue;
      }
      const bool hinge = m->jnt_type[j] == mjJNT_HINGE;
      if (m->jnt_limited[j]) {
        ij.min = m->jnt_range[2 * j];
        ij.max = m->jnt_range[2 * j + 1];
      } else {
        ij.min = hinge ? -std::numbers::pi : -1.0;
        ij.max = -ij.min;
        notes.push_back("joint '" + ij.name + "' has no range in the model; " + (hinge ? "-pi..pi" : "-1..1 m") +
                        " written");
      }
      ij.rest = std::clamp(static_cast<double>(rest[m->jnt_qposadr[j]]), ij.min, ij.max);
      const int a = actuated[static_cast<std::size_t>(j)];
      if (a >= 0 && m->actuator_forcelimited[a])
        ij.effort = std::max(std::fabs(m->actuator_forcerange[2 * a]), std::fabs(m->actuator_forcerange[2 * a + 1]));
      ij.servo = a >= 0 && m->actuator_forcelimited[a] && m->actuator_biastype[a] == mjBIAS_AFFINE;
      if (auto it = urdf.find(ij.name); it != urdf.end()) {
        if (ij.effort == 0) ij.effort = it->second.effort;
        ij.velocity = it->second.velocity;
      }
      ij.hinge = hinge;
      ij.body = m->jnt_bodyid[j];
      for (int k = 0; k < 3; ++k) {
        ij.anchor[static_cast<std::size_t>(k)] = d->xanchor[3 * j + k];
        ij.axis[static_cast<std::size_t>(k)] = d->xaxis[3 * j + k];
      }
      joint_of_mj[static_cast<std::size_t>(j)] = static_cast<int>(joints.size());
      joints.push_back(std::move(ij));
    }
  }

  // ---- chains: one per branch of the tree with two or more joints ----

  // the description joints in body b's subtree
  int joints_below(int b) const {
    int n = 0;
    for (const auto& j : joints)
      for (int at = j.body; at > 0; at = m->body_parentid[at])
        if (at == b) {
          ++n;
          break;
        }
    return n;
  }

  std::vector<int> children(int b) const {
    std::vector<int> out;
    for (int c = b + 1; c < m->nbody; ++c)
      if (m->body_parentid[c] == b && joints_below(c) > 0) out.push_back(c);
    return out;
  }

  // assigns chain `chain` to the joints of body b and its subtree, splitting where it branches
  void grow(int b, int chain, std::vector<std::vector<int>>& chains) {
    for (int j = m->body_jntadr[b]; j >= 0 && j < m->body_jntadr[b] + m->body_jntnum[b]; ++j)
      if (const int ij = joint_of_mj[static_cast<std::size_t>(j)]; ij >= 0) {
        if (chain < 0) {
          chains.emplace_back();
          chain = static_cast<int>(chains.size()) - 1;
        }
        chains[static_cast<std::size_t>(chain)].push_back(ij);
      }
    const auto kids = children(b);
    // a branching with limbs of their own (two joints or more each) starts new chains
    int limbs = 0;
    for (int c : kids) limbs += joints_below(c) >= 2;
    for (int c : kids) grow(c, (limbs >= 2 && joints_below(c) >= 2) ? -1 : chain, chains);
  }

  // a chain's name from its joints' and bodies' names, its side from names or positions
  void name_chains(const std::vector<std::vector<int>>& groups) {
    static const std::array<std::array<std::uint8_t, 3>, 8> palette = {{{0x3F, 0x6F, 0xD8},
                                                                        {0xD8, 0x55, 0x3F},
                                                                        {0x2F, 0x9F, 0xC0},
                                                                        {0xD8, 0x90, 0x2F},
                                                                        {0xC8, 0xA0, 0x40},
                                                                        {0x6F, 0xA8, 0x3F},
                                                                        {0x9F, 0x5F, 0xC8},
                                                                        {0x80, 0x80, 0x80}}};
    std::set<std::string> used;
    for (std::size_t g = 0; g < groups.size(); ++g) {
      std::string words, side;
      double y = 0, z = 0;
      for (int ij : groups[g]) {
        const ImportedJoint& j = joints[static_cast<std::size_t>(ij)];
        words += " " + j.name + " " + name_of(m, mjOBJ_BODY, j.body);
        if (side.empty()) side = side_of_name(j.name);
        y += j.anchor[1] / static_cast<double>(groups[g].size());
        z += j.anchor[2] / static_cast<double>(groups[g].size());
      }
      if (side.empty() && std::fabs(y) > 0.01) side = y > 0 ? "L" : "R";
      std::string kind;
      int row = 1;
      if (contains_any(words, {"head", "neck"})) kind = "Head", row = 0;
      // (the short words ROBOTIS, Dynamixel kits and others use: sho, el, ank, as whole words)
      else if (contains_any(words, {"shoulder", "elbow", "wrist", "arm", "hand"}) ||
               has_token(words, {"sho", "el", "elb", "wr", "grip", "gripper"}))
        kind = "Arm", row = 1;
      else if (contains_any(words, {"hip", "knee", "ankle", "leg", "thigh", "shin", "foot", "tibia"}) ||
               has_token(words, {"ank", "kn", "calf", "shank"}))
        kind = "Leg", row = 2;
      else if (contains_any(words, {"waist", "torso", "trunk", "spine", "chest", "pelvis"})) kind = "Torso", row = 1;
      else kind = groups.size() == 1 ? "Body" : chain_word(name_of(m, mjOBJ_BODY, joints[static_cast<std::size_t>(groups[g][0])].body));
      if (kind.empty()) kind = "Chain";
      std::string name = (kind == "Head" || kind == "Torso" || side.empty()) ? kind : side + kind;
      for (int k = 2; used.count(name); ++k) name = (side.empty() ? kind : side + kind) + " " + std::to_string(k);
      used.insert(name);
      Chain c;
      c.name = name;
      const auto& p = palette[g % palette.size()];
      c.color = Color{p[0], p[1], p[2]};
      c.side = side == "L" ? "left" : side == "R" ? "right" : "centre";
      c.row = row;
      (void)z;
      robot.chains.push_back(c);
      for (int ij : groups[g]) {
        joints[static_cast<std::size_t>(ij)].chain = name;
        joints[static_cast<std::size_t>(ij)].color = c.color;
      }
    }
  }

  // every tree of the world that holds joints, the first joint's first
  void guess_chains() {
    std::vector<std::vector<int>> groups;
    std::vector<int> trees;
    for (const auto& j : joints)
      if (const int t = m->body_rootid[j.body]; std::find(trees.begin(), trees.end(), t) == trees.end()) trees.push_back(t);
    for (int t : trees) grow(t, -1, groups);
    name_chains(groups);
  }

  // ---- mirror pairs and signs ----

  // the sign a mirrored motion of joint a has on joint b (sagittal plane y = 0)
  int axis_sign(const ImportedJoint& a, const ImportedJoint& b, bool* clear) const {
    // a rotation axis is a pseudo-vector: it mirrors to -M u; a translation to M u
    const double mu[3] = {a.axis[0], -a.axis[1], a.axis[2]};
    double dot = 0;
    for (int k = 0; k < 3; ++k) dot += mu[k] * b.axis[static_cast<std::size_t>(k)];
    if (a.hinge) dot = -dot;
    *clear = std::fabs(dot) > 0.9;
    return dot >= 0 ? +1 : -1;
  }

  void find_mirror() {
    std::vector<int> partner(joints.size(), -1);
    auto index_of = [&](const std::string& n) {
      for (std::size_t i = 0; i < joints.size(); ++i)
        if (joints[i].name == n) return static_cast<int>(i);
      return -1;
    };
    // by name
    for (std::size_t i = 0; i < joints.size(); ++i) {
      if (partner[i] >= 0) continue;
      for (const std::string& s : swapped_names(joints[i].name))
        if (const int p = index_of(s); p >= 0 && p != static_cast<int>(i) && partner[static_cast<std::size_t>(p)] < 0) {
          partner[i] = p;
          partner[static_cast<std::size_t>(p)] = static_cast<int>(i);
          break;
        }
    }
    // by position: the anchor mirrored within 5 mm
    for (std::size_t i = 0; i < joints.size(); ++i) {
      if (partner[i] >= 0 || std::fabs(joints[i].anchor[1]) < 0.005) continue;
      for (std::size_t k = 0; k < joints.size(); ++k) {
        if (k == i || partner[k] >= 0) continue;
        const auto &a = joints[i].anchor, &b = joints[k].anchor;
        if (std::hypot(a[0] - b[0], a[1] + b[1], a[2] - b[2]) < 0.005 && joints[i].hinge == joints[k].hinge) {
          bool clear = false;
          axis_sign(joints[i], joints[k], &clear);
          if (!clear) continue;
          partner[i] = static_cast<int>(k);
          partner[k] = static_cast<int>(i);
          notes.push_back("mirror pair '" + joints[i].name + "' / '" + joints[k].name + "' found from their positions");
          break;
        }
      }
    }
    for (std::size_t i = 0; i < joints.size(); ++i) {
      ImportedJoint& j = joints[i];
      const int p = partner[i] >= 0 ? partner[i] : static_cast<int>(i);
      j.mirror = p;
      bool clear = false;
      j.mirror_sign = axis_sign(j, joints[static_cast<std::size_t>(p)], &clear);
      if (!clear) {
        notes.push_back("joint '" + j.name + "' mirrors to '" + joints[static_cast<std::size_t>(p)].name +
                        "' but their axes are not mirror images; mirror sign +1 written (check <mirrorSign>)");
        j.mirror_sign = +1;
      }
    }
    // both joints of a pair with one sign (an involution): the lower index decides
    for (std::size_t i = 0; i < joints.size(); ++i)
      if (joints[i].mirror > static_cast<int>(i)) joints[static_cast<std::size_t>(joints[i].mirror)].mirror_sign = joints[i].mirror_sign;
  }

  // ---- shared motors: joint equality constraints q1 = +-q2 ----

  void shared_motors() {
    for (int e = 0; e < m->neq; ++e) {
      if (m->eq_type[e] != mjEQ_JOINT || m->eq_obj2id[e] < 0) continue;
      const int a = joint_of_mj[static_cast<std::size_t>(m->eq_obj1id[e])];
      const int b = joint_of_mj[static_cast<std::size_t>(m->eq_obj2id[e])];
      const mjtNum* c = m->eq_data + static_cast<std::size_t>(e) * mjNEQDATA;
      const bool one_to_one = std::fabs(c[0]) < 1e-9 && std::fabs(std::fabs(c[1]) - 1) < 1e-9 && std::fabs(c[2]) < 1e-9 &&
                              std::fabs(c[3]) < 1e-9 && std::fabs(c[4]) < 1e-9;
      if (a < 0 || b < 0) continue;
      if (!one_to_one) {
        notes.push_back("equality constraint between '" + joints[static_cast<std::size_t>(a)].name + "' and '" +
                        joints[static_cast<std::size_t>(b)].name + "' is not one to one; not a shared motor");
        continue;
      }
      DefaultCoupling dc;
      dc.left = a;
      dc.right = b;
      dc.kind = c[1] > 0 ? CouplingKind::matching : CouplingKind::mirrored;
      dc.left_dominant = true;
      dc.mechanical = true;
      robot.default_couplings.push_back(dc);
      notes.push_back("'" + joints[static_cast<std::size_t>(b)].name + "' shares a motor with '" +
                      joints[static_cast<std::size_t>(a)].name + "' (equality constraint), which drives it");
    }
  }

  // ---- feet: sole geoms, else the ends of leg chains, else bodies named foot ----

  void find_feet() {
    std::set<int> bodies;
    for (int g = 0; g < m->ngeom; ++g)
      if (m->geom_bodyid[g] != 0 && contains_any(name_of(m, mjOBJ_GEOM, g), {"sole"}))
        if (bodies.insert(m->geom_bodyid[g]).second)
          robot.feet.push_back(Foot{name_of(m, mjOBJ_BODY, m->geom_bodyid[g]), name_of(m, mjOBJ_GEOM, g), 0});
    if (!robot.feet.empty()) return;
    for (const Chain& c : robot.chains) {
      if (c.name.find("Leg") == std::string::npos) continue;
      // the deepest body of the chain's subtree with collision geoms
      int deepest = -1, depth = -1;
      for (const auto& j : joints) {
        if (j.chain != c.name) continue;
        for (int b = j.body; b < m->nbody; ++b) {
          int at = b, n = 0;
          bool below = false;
          for (; at > 0; at = m->body_parentid[at], ++n) below = below || at == j.body;
          bool solid = false;
          for (int g = 0; g < m->ngeom; ++g) solid = solid || (m->geom_bodyid[g] == b && (m->geom_contype[g] || m->geom_conaffinity[g]));
          if (below && solid && n > depth) deepest = b, depth = n;
        }
      }
      if (deepest > 0 && bodies.insert(deepest).second) robot.feet.push_back(Foot{name_of(m, mjOBJ_BODY, deepest), "", 0});
    }
    if (!robot.feet.empty()) return;
    for (int b = 1; b < m->nbody; ++b)
      if (contains_any(name_of(m, mjOBJ_BODY, b), {"foot"})) robot.feet.push_back(Foot{name_of(m, mjOBJ_BODY, b), "", 0});
  }
};

}  // namespace detail

namespace {

std::string robot_name(const mjModel* m, const std::string& path, const std::string& given) {
  std::string n = given;
  if (n.empty()) n = m->names[0] ? std::string(m->names) : std::string();
  if (n.empty() || n == "MuJoCo Model") n = fs::path(path).stem().string();
  for (auto& c : n)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_' && c != '.') c = '-';
  return n;
}

}  // namespace

// A URDF loads with its root link fused into the world (MuJoCo's fusestatic) and meshes found
// relative to it; a copy that says fusestatic="false" and names the mesh folder keeps the root a
// body of its own (the one that floats in the simulator copy). "" when it is not a URDF.
std::string urdf_copy(const std::string& path, std::string* error) {
  pugi::xml_document doc;
  if (!doc.load_file(path.c_str()) || !doc.child("robot")) return "";
  auto robot = doc.child("robot");
  auto mj = robot.child("mujoco");
  if (!mj) mj = robot.prepend_child("mujoco");
  auto compiler = mj.child("compiler");
  if (!compiler) compiler = mj.append_child("compiler");
  compiler.remove_attribute("fusestatic");
  compiler.append_attribute("fusestatic") = "false";
  if (!compiler.attribute("meshdir"))
    compiler.append_attribute("meshdir") = fs::absolute(path).parent_path().string().c_str();
  // a file of our own, made atomically with a name nobody can guess or plant a link at (mkstemp,
  // mode 0600); the caller removes it whatever the load does
  std::string copy = (fs::temp_directory_path() / "kme-import-XXXXXX").string();
  const int fd = ::mkstemp(copy.data());
  if (fd < 0) {
    if (error) *error = "cannot create a temporary copy of " + path + " in " + fs::temp_directory_path().string();
    return "";
  }
  std::ostringstream text;
  doc.save(text);
  const std::string bytes = text.str();
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n <= 0) break;
    done += static_cast<std::size_t>(n);
  }
  const bool closed = ::close(fd) == 0;
  if (done != bytes.size() || !closed) {
    std::error_code ec;
    fs::remove(copy, ec);
    if (error) *error = "cannot write a temporary copy of " + path + " to " + copy;
    return "";
  }
  return copy;
}

ImportResult import_robot(const std::string& model_path, const ImportOptions& options) {
  ImportResult result;
  std::string why;
  const std::string urdf = urdf_copy(model_path, &why);
  mjModel* m = load_mujoco_model(urdf.empty() ? model_path : urdf, &why);
  if (!urdf.empty()) {
    std::error_code ec;
    fs::remove(urdf, ec);
  }
  if (!m) {
    result.error = "cannot import " + (urdf.empty() ? why : model_path + ": " + why.substr(why.find(": ") + 2));
    return result;
  }
  mjData* d = mj_makeData(m);
  mj_kinematics(m, d);

  RobotDescription robot;
  robot.name = robot_name(m, model_path, options.name);
  robot.description = "imported by kme robot import from " + fs::path(model_path).filename().string();
  std::vector<detail::ImportedJoint> joints;
  detail::Describer describe{m, d, model_path, joints, result.notes, robot, {}};
  describe.collect_joints();
  if (joints.empty()) {
    result.error = "cannot import " + model_path + ": the model has no named hinge or slide joints";
    mj_deleteData(d);
    mj_deleteModel(m);
    return result;
  }
  describe.guess_chains();
  describe.find_mirror();
  describe.shared_motors();
  describe.find_feet();
  detail::fill_description(robot, joints, result.notes);

  // the model as it is, or a copy the simulator can drive
  const fs::path out_dir = options.out_dir.empty() ? fs::current_path() : fs::path(options.out_dir);
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  const bool needs_copy = detail::needs_sim_copy(m, d, joints, robot);
  std::string model_used = fs::absolute(model_path).lexically_normal().string();
  if (needs_copy) {
    const fs::path sim = out_dir / (robot.name + ".sim.xml");
    if (!detail::write_sim_model(m, d, model_path, joints, robot, sim.string(), &why, result.notes)) {
      result.error = why;
      mj_deleteData(d);
      mj_deleteModel(m);
      return result;
    }
    result.sim_model_path = sim.string();
    model_used = fs::absolute(sim).lexically_normal().string();
  }
  mj_deleteData(d);
  mj_deleteModel(m);

  // check it loads as a body before writing the description
  RobotDescription check = robot;
  check.model_file = model_used;
  check.source_file = (out_dir / (robot.name + ".robot.xml")).string();
  if (!BodyModel::load(check, &why)) {
    result.error = "the imported description does not load: " + why;
    return result;
  }
  // relative when the model is near (the description and the model move together), else absolute
  const fs::path relative = fs::relative(model_used, fs::absolute(out_dir), ec);
  int ups = 0;
  for (const auto& part : relative) ups += part == "..";
  robot.model_file = !ec && !relative.empty() && ups <= 2 ? relative.string() : model_used;
  result.description_path = (out_dir / (robot.name + ".robot.xml")).string();
  const std::string tmp = result.description_path + ".tmp";
  // what is written must be what KME's own reader takes (a joint name with a blank or a '%', an
  // inverted limit...): else nothing is written and the reader's error says why
  const std::string text = write_robot_text(robot);
  const RobotLoadResult reread = load_robot_text(text, result.description_path);
  if (!reread.robot || reread.diagnostics.has_errors()) {
    result.error = "cannot import " + model_path + ": KME could not read the description it would write (" +
                   reread.diagnostics.first_error() + "); nothing written";
    return result;
  }
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    if (!out) {
      result.error = "cannot write " + result.description_path;
      return result;
    }
  }
  fs::rename(tmp, result.description_path, ec);
  if (ec) {
    result.error = "cannot write " + result.description_path + ": " + ec.message();
    return result;
  }
  result.robot = robot;
  return result;
}

}  // namespace kme::body
