// Robot descriptions: joints, limits, chains, couplings and the sagittal mirror map.
//
// Two on-disk forms are read by the same loader:
//  - the original KME robot config (Robot/manufacturer/type/JointNumber/Joint{...}), exactly as
//    the original tool wrote it;
//  - KME's own description, a documented superset of it (docs/formats.md): <Robot kmeFormat="1">
//    with chains, mirror map, rest pose, velocity limits, physics model and layout hints.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "kme/diagnostics.hpp"

namespace kme {

struct Color {
  std::uint8_t r = 0x80, g = 0x80, b = 0x80;
  std::string hex() const;  // "#RRGGBB"
  // "#RRGGBB" or an FLTK colour index ("54"), as the original configs use
  static std::optional<Color> parse(std::string_view text);
  bool operator==(const Color&) const = default;
};

// how a coupled joint follows its dominant partner
enum class CouplingKind { none, matching, mirrored };
std::string_view to_string(CouplingKind kind);

struct Joint {
  std::string name;
  double min = 0;  // enforced lower limit (rad)
  double max = 0;  // enforced upper limit (rad)
  // the original config's bounds, kept when the description enforces other (documented) ones
  std::optional<double> legacy_min, legacy_max;
  double step = 0;  // slider step, 0 = continuous
  Color color;
  std::string chain;             // name of the chain this joint belongs to
  std::string coupling_partner;  // symmetric partner a coupling may be offered with, "" = none
  CouplingKind coupling_kind = CouplingKind::none;  // the coupling the config offers
  std::string mirror_partner;    // joint this one becomes in the sagittal mirror (itself if central)
  int mirror_sign = +1;          // +1 keep sign, -1 negate when mirroring
  double rest = 0;               // rest pose value (rad)
  double max_velocity = 0;       // rad/s, 0 = unknown
  double max_acceleration = 0;   // rad/s², 0 = unknown
  double max_effort = 0;         // N·m, 0 = unknown
  // the motor at the joint (docs/robot-torques.md): sustained (nominal) and stall torque, N·m;
  // 0 = unknown (`kme check` then takes the effort for the stall torque and, without a
  // max_acceleration, derives the acceleration limit from the model, see check.hpp)
  double nominal_torque = 0;
  double stall_torque = 0;
  // the joint in the physics model (<model>) that this one is: its name there ("" = the same
  // name), and model angle = model_offset + model_sign * value (<modelJoint sign offset>)
  std::string model_joint;
  int model_sign = +1;
  double model_offset = 0;
  int source_line = 0;           // line of <Joint> in the description file

  const std::string& model_joint_name() const { return model_joint.empty() ? name : model_joint; }

  bool within_limits(double v) const { return v >= min && v <= max; }
  double clamp(double v) const { return v < min ? min : (v > max ? max : v); }
};

struct Chain {
  std::string name;
  Color color;
  std::string side = "centre";  // layout hint: robot's "left", "right" or "centre"
  int row = 0;                  // layout hint: 0 top (head), larger further down
  std::vector<int> joints;      // joint indices (wire order) in slider layout order
};

// a coupling switched on when the robot is chosen (Nao: L/R HipYawPitch share one motor)
struct DefaultCoupling {
  int left = -1, right = -1;
  CouplingKind kind = CouplingKind::matching;
  bool left_dominant = true;
  // one motor drives both joints: the server always commands the follower from the dominant
  bool mechanical = false;
};

// a foot for balance (support polygon): a body of the physics model and the geom that is its
// sole ("" = every collision geom of the body)
struct Foot {
  std::string body;
  std::string geom;
  int source_line = 0;
};

// One joint's place on the robot's hardware (ros2_control's joint ComponentInfo): which servo
// drives it and how servo positions become joint angles. A backend converts with
//   servo_position = centre + sign * ticks_per_radian * ratio * (angle - offset)
// where centre and (unless given here) ticks_per_radian come from the servo model.
struct HardwareJoint {
  std::string name;              // a joint of the robot
  int joint = -1;                // its index (wire order)
  int id = -1;                   // servo id on the bus, -1 = none given (e.g. LoLA maps by name)
  std::string model;             // servo model ("XM430-W350"); "" = the block's model
  double offset = 0;             // rad: the joint angle when the servo is at its centre
  int sign = +1;                 // -1: the servo turns the other way round
  double ticks_per_radian = 0;   // 0 = the model's own resolution
  double ratio = 1;              // transmission: servo radians per joint radian
  std::map<std::string, std::string> parameters;  // <param name="...">value</param>
  int source_line = 0;
};

// A <hardware backend="..."> block of a description (ros2_control's HardwareInfo): the settings
// one backend needs for this robot. Numbers are checked here; names (models, protocols,
// parameters) are the backend's to check, which reports them with source_file:source_line.
struct HardwareInfo {
  std::string backend;           // "dynamixel", "feetech", "lola", ...
  std::string device;            // serial port or socket path ("" = the backend's default)
  int baud = 0;                  // bits per second, 0 = the backend's default
  std::string protocol;          // e.g. "1.0", "2.0", "sts", "scs"
  std::string model;             // default servo model of the joints
  std::map<std::string, std::string> parameters;  // <param name="...">value</param>
  std::vector<HardwareJoint> joints;
  std::string source_file;
  int source_line = 0;

  // a parameter's text, or `fallback` when absent
  std::string parameter(std::string_view name, std::string_view fallback = {}) const;
  // "unknown <param name=\"X\"> (known: a, b, c)" for the first parameter not in `known`, "" when
  // there is none (every backend refuses a setting it would ignore)
  std::string unknown_parameter(std::initializer_list<std::string_view> known) const;
  // a number parameter: `fallback` when absent; false when it is not a number within lo..hi
  bool number_parameter(std::string_view name, double fallback, double lo, double hi, double* out) const;
  const HardwareJoint* joint_named(std::string_view joint_name) const;  // nullptr if absent
  // "file:line: " for messages about this block
  std::string where() const;
};

struct RobotDescription {
  std::string name;  // short name ("nao-rc") or the file's stem
  std::string manufacturer;
  std::string type;
  std::string description;
  std::string source_file;
  bool legacy_format = false;  // read from an original KME config
  std::string limits_note;     // which limits are enforced, and where they come from
  std::string model_file;      // absolute path of the physics model, "" if none

  std::vector<Joint> joints;  // in wire order: joints[i] is value i in files and messages
  std::vector<int> layout;    // joint indices in slider layout order (element order of the file)
  std::vector<Chain> chains;
  std::vector<DefaultCoupling> default_couplings;
  std::vector<int> mirror_index;  // mirror_index[i] = joint that i becomes in the mirror
  std::vector<Foot> feet;         // <Foot> elements; empty = found from the model's names
  std::vector<HardwareInfo> hardware;  // <hardware> blocks, at most one per backend

  std::size_t size() const { return joints.size(); }
  int index_of(std::string_view joint_name) const;  // -1 if absent
  int chain_index(std::string_view chain_name) const;
  std::vector<double> rest_pose() const;
  std::vector<std::string> joint_names() const;
  const HardwareInfo* hardware_for(std::string_view backend) const;  // nullptr if none
};

struct RobotLoadResult {
  std::optional<RobotDescription> robot;
  Diagnostics diagnostics;
};

// read a description from a file / from XML text (display_name is used in messages)
RobotLoadResult load_robot_file(const std::string& path);
RobotLoadResult load_robot_text(std::string_view xml, const std::string& display_name);
// a description as KME's own format (kmeFormat 1) that load_robot_text reads back to the same
// description; model_file is written as it is (make it relative to where the file goes first)
std::string write_robot_text(const RobotDescription& robot);

// where bundled robots are looked up: $KME_ROBOT_PATH (':'-separated), then <exe>/../share/kme/robots
// (build/share/kme, which the build keeps, or the installed prefix). Each file is read once per
// version (its time and size): asking again costs no parse
std::vector<std::string> robot_search_path();
// names of the bundled robots found on the search path, sorted
std::vector<std::string> bundled_robot_names();
// a bundled robot by name ("nao-rc") or any description file by path
RobotLoadResult find_robot(const std::string& name_or_path);
// the bundled description with exactly these joints, in this order, if there is one
std::optional<RobotDescription> bundled_robot_for_joints(const std::vector<std::string>& joints);
// a robot known only by its name and joint names (what a kme-server's hello says): the bundled
// description with exactly these joints under this name, else one of the names alone, whose
// limits are unknown (infinite; the server enforces its own)
RobotDescription robot_for_joints(const std::string& name, const std::vector<std::string>& joints);

}  // namespace kme
