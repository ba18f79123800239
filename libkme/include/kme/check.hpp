// Checks of a motion against a robot: limits, times, speeds, accelerations — everything that needs
// only the description and the resolved trajectory (no physics model). The body checks (self-
// collision, balance, ZMP, torque) stand on these in the analysis layer (analysis/, kme::analysis).
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "kme/diagnostics.hpp"
#include "kme/motion.hpp"
#include "kme/robot.hpp"

namespace kme {

// what a finding is about; the names are those of `kme check --json` (docs/formats.md)
enum class FindingKind { limit, velocity, acceleration, time, collision, balance, zmp, torque };
std::string_view to_string(FindingKind kind);
std::optional<FindingKind> parse_finding_kind(std::string_view name);
std::span<const FindingKind> finding_kinds();  // every kind, in the order above

// one finding of `kme check`, structured for tables, JSON, fixes and the editor's markings
struct Finding {
  FindingKind kind = FindingKind::limit;
  int pose = -1;     // index of the pose (0-based) whose value or transition it is in; -1 = none
  int line = 0;      // that pose's source line, 0 = unknown
  double time = 0;   // s since the trajectory's start: where the worst value is
  double start = 0, end = 0;  // s: the interval it lasts (start == end: an instant)
  std::string subject;        // the joint, or the bodies ("LForeArm / torso"), or "" (the robot)
  int joint = -1;             // the joint's index (wire order), -1 if not about one joint
  // the worst value and what is allowed, in `unit`: a value beyond a bound (limit), a magnitude
  // over a limit (velocity, acceleration, torque), a time, margin or clearance below its minimum
  std::string unit;             // "rad", "rad/s", "rad/s^2", "s", "m", "N m"
  double value = 0, limit = 0;
  double excess() const;  // by how much the value breaks the limit (>= 0, in unit)
  std::string message;          // one line: what, where, by how much
  std::string fix;              // what would fix it ("" = nothing to suggest)
  // findings of one kind in many poses share a group key and say it for all in `summary` (as
  // Diagnostic); group_findings() fills `lines` and `poses` of a grouped one
  std::string group, summary;
  std::vector<int> lines, poses;
  // of a grouped one: how many findings it stands for (1: itself), and how many of those were
  // folded (FindingList: only their place and size kept)
  std::size_t count = 1, folded = 0;
};

// "0.3 mm", "0.0283 rad", "12 rad/s^2": an excess for people, in its unit (metres in mm)
std::string format_amount(double excess, std::string_view unit);

// Findings of one group beyond the first FindingList::kept_per_group: not kept whole (a message, a
// fix, strings: ~800 bytes each) but counted, with where each one is (pose and line, 8 bytes) and
// the first and the worst of them. The mechanism of Diagnostics::kept_per_group, for findings.
struct FoldedFindings {
  std::string group, summary;  // the group's key and words (those of its kept findings)
  FindingKind kind = FindingKind::limit;
  std::string subject, unit;
  std::size_t count = 0;
  double start = 0, end = 0;   // s: the span from the first one's start to the last one's end
  struct Place {
    int pose = -1, line = 0;
    double time = 0, value = 0, limit = 0, excess = 0;
  };
  Place first, worst;          // the first folded one and the worst (by excess) of them
  std::vector<int> poses, lines;  // of each folded one, in order
};

// findings as they are found: of each group the first `kept_per_group` whole, the rest folded
// (count, places, first and worst); findings without a group are always kept whole.
class FindingList {
 public:
  // as Diagnostics; 0 = keep every finding whole (the editor's markings, kme fix)
  static constexpr std::size_t default_kept_per_group = Diagnostics::kept_per_group;
  explicit FindingList(std::size_t kept_per_group = 0) : kept_per_group_(kept_per_group) {}
  void add(Finding f);
  std::vector<Finding>& kept() { return kept_; }
  const std::vector<Finding>& kept() const { return kept_; }
  const std::vector<FoldedFindings>& folded() const { return folded_; }
  std::size_t folded_count() const { return folded_count_; }
  std::size_t count() const { return kept_.size() + folded_count_; }  // every finding
  bool empty() const { return kept_.empty(); }
  std::size_t kept_per_group() const { return kept_per_group_; }

 private:
  std::size_t kept_per_group_;
  std::vector<Finding> kept_;
  std::vector<FoldedFindings> folded_;
  struct Group {
    std::size_t kept = 0;
    std::size_t fold = static_cast<std::size_t>(-1);  // index in folded_
  };
  std::unordered_map<std::string, Group> groups_;
  std::size_t folded_count_ = 0;
};

// the same findings, each group of at least `min_count` told once at its first place with the
// message "48 poses (lines 7-54): <summary>" (Diagnostics::grouped's words), the others as they are.
// Folded findings count in their group (count, folded, poses, lines, the worst); a group of interval
// findings (collision, balance, zmp, torque: events with their own times) is told by its first one
// in full and "; and N more <kind> findings of <subject> (the first at pose P, t=...; the worst ...)".
// Linear in the findings (one pass with a hash map).
std::vector<Finding> group_findings(const std::vector<Finding>& findings, std::size_t min_count = 3);
std::vector<Finding> group_findings(const std::vector<Finding>& findings, const std::vector<FoldedFindings>& folded,
                                    std::size_t min_count = 3);

struct CheckOptions {
  std::string file;          // for the messages
  bool check_speed = true;   // warn where a transition needs more than the joint's max velocity
  // where the robot is when the motion starts (e.g. the end of the motion played before): its first
  // transition is checked from there (a jump is a `time` finding); default: it starts at pose 1
  const std::vector<double>* start_pose = nullptr;
  std::string start_name = "the start pose";  // what the start pose is, for the messages

  // --- what check_findings() adds to check_motion()'s findings ---
  bool check_limits = true, check_times = true;
  bool check_acceleration = false;
  double rate = 100;  // Hz: kme-server's control rate; a transition shorter than a period is a jump
  // rad/s^2 per joint (wire order) where the description gives no maxAcceleration; 0 or missing =
  // not checked (the analysis layer derives them from the model: stall torque / joint inertia)
  std::vector<double> max_acceleration = {};
};

// every finding is a warning: the data stays as it is, limits are enforced at the robot
Diagnostics check_motion(const Motion& motion, const RobotDescription& robot, const CheckOptions& options = {});

// The same checks, structured, and with check_acceleration and check_times the acceleration
// (each kind's peak within a transition, sampled densely, and the velocity step between two control
// cycles where a transition's speed changes at its ends, as a linear one's does) and transitions
// shorter than one control period. motion.joints must be the robot's (check_motion says so as an
// error; here there are no findings then).
std::vector<Finding> check_findings(const Motion& motion, const RobotDescription& robot, const CheckOptions& options = {});
// the same into a FindingList (folding beyond its kept_per_group as they are found)
void check_findings(const Motion& motion, const RobotDescription& robot, const CheckOptions& options, FindingList& out);

// values clamped to the robot's limits, unset joints taken from `fallback`; NaN never leaves here
std::vector<double> robot_targets(const PoseValues& values, const RobotDescription& robot,
                                  const std::vector<double>& fallback);

}  // namespace kme
