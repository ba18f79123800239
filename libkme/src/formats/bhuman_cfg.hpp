// B-Human's configuration files (keyframeMotionEngine.cfg), shared by the reader
// (bhuman_keyframes.cpp) and the in-place writer (bhuman_keyframes_write.cpp): the streaming syntax
// (`name = value;`, `{...}` records, `[...]` arrays, `//` and `/* */` comments) with each value's
// line and bytes, B-Human's angle units, its limbs, and which blocks each motion plays.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "kme/diagnostics.hpp"

namespace kme::detail::bhuman {

inline constexpr int kMaxDepth = 64;                        // records and arrays nested deeper are refused
inline constexpr double kIgnore = 20000, kOff = 10000;      // JointAngles::ignore and ::off
inline constexpr double kMaxDuration = 3600e3;              // ms: KME's longest transition

struct Field;
struct Value {
  enum class Kind { word, record, array } kind = Kind::word;
  std::string word;
  int line = 0;
  // bytes of the file it spans: a word as written (a string with its quotes), a record from '{' to
  // past its '}', an array from '[' to past its ']'
  std::size_t begin = 0, end = 0;
  std::vector<Field> fields;  // a record's, in file order
  std::vector<Value> items;   // an array's
  const Value* field(std::string_view name) const;
};
struct Field {
  std::string name;
  Value value;
};

// the whole file as one record; nullopt with the error (file:line) in diags
std::optional<Value> parse_cfg(std::string_view text, const std::string& file, Diagnostics& diags);

// a number with B-Human's optional unit: deg, rad or pi (times pi); a bare number is radians; the
// markers 20000 (ignore) and 10000 (off) as written
std::optional<double> angle_of(const std::string& word);

// the limbs' joints, as KME names them (B-Human's Joints.h order), and their names in the files
inline constexpr std::array<std::array<const char*, 6>, 4> kLimbs = {{
    {"LShoulderPitch", "LShoulderRoll", "LElbowYaw", "LElbowRoll", "LWristYaw", "LHand"},
    {"RShoulderPitch", "RShoulderRoll", "RElbowYaw", "RElbowRoll", "RWristYaw", "RHand"},
    {"LHipYawPitch", "LHipRoll", "LHipPitch", "LKneePitch", "LAnklePitch", "LAnkleRoll"},
    {"RHipYawPitch", "RHipRoll", "RHipPitch", "RKneePitch", "RAnklePitch", "RAnkleRoll"},
}};
inline constexpr std::array<const char*, 4> kLimbNames = {"leftArm", "rightArm", "leftLeg", "rightLeg"};
inline constexpr std::array<const char*, 2> kHead = {"HeadYaw", "HeadPitch"};

// keyframeBlock, the file's record of blocks; nullptr, with the error in diags, when it has none
const Value* keyframe_blocks(const Value& top, const std::string& file, Diagnostics& diags);
// the blocks by name (a motion may play thousands: no search per block), the first of a name
using BlocksByName = std::unordered_map<std::string_view, const Value*>;
BlocksByName blocks_by_name(const Value& blocks);

// a motion of the file and the blocks it plays in turn (`motions`; without it, each block is one)
struct PlayedMotion {
  std::string name;
  std::vector<std::string> blocks;
  int line = 0;
};
std::vector<PlayedMotion> played_motions(const Value& top, const Value& blocks);

}  // namespace kme::detail::bhuman
