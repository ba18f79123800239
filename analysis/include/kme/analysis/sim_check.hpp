// kme/analysis/sim_check.hpp - the physics check: a motion played on the robot's MuJoCo model
// exactly as kme-server plays it (its control loop, lock-step, with the sim backend), faster than
// real time, from a chosen start (standing, a pose, face up, face down). What it reports: did it
// fall (and when, in which pose), tracking error and torques per joint, foot slip, the final torso
// height and orientation, and how near the end pose it ended.
//
//   kme::analysis::SimCheckOptions o;            // standing at the rest pose
//   kme::analysis::SimReport r = kme::analysis::simulate(motion, body, o);
//   if (!r.error.empty()) ...                    // the model or the loop did not start
//   if (r.fell) ... r.fall_time, r.fall_pose
//
// kme robust (robust.hpp) runs the same with a SimPerturbation per trial.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "kme/body/model.hpp"
#include "kme/motion.hpp"

namespace kme::analysis {

// where the robot is when the motion starts
struct SimStart {
  enum class Kind { standing, face_up, face_down, side_left, side_right };
  Kind kind = Kind::standing;
  // its joints (description order): empty = the rest pose. Standing: the lower sole on the floor;
  // lying: the torso flat on the floor with the joints at these angles (kme check --sim and kme
  // robust lay the robot in the motion's first pose by default)
  std::vector<double> pose;
  bool lying() const { return kind != Kind::standing; }
};
// "standing", "face up", "face down", "on its left side", "on its right side"
const char* to_string(SimStart::Kind kind);
// a lying start's kind and the rest of its text, as kme check --sim --start and a .kmotion's
// "start" write it: "face-down@3" is face_down and "@3" (kme::lying_start_words); nullopt when
// the text starts with no lying word
struct LyingText {
  SimStart::Kind kind;
  std::string_view rest;
};
std::optional<LyingText> split_lying(std::string_view text);
// pose k (0-based) of the motion as a whole pose: its unset joints at the robot's rest pose
std::vector<double> whole_pose(const Motion& motion, const RobotDescription& robot, std::size_t k);
// a start as kme check --sim --start and a .kmotion's "start" write it, for this motion: standing,
// pose:N (standing at pose N, 1-based), a pose file, or a lying word (face-up, face-down, side-left,
// side-right) in the motion's first pose, LYING:rest (in the rest pose), LYING@N (pose N) or
// LYING:FILE. `read_pose_file` reads a file's joints (description order) and reports its own
// errors; without it a file is an error. nullopt: not a start, and *error says why (not the text)
using PoseFileReader = std::function<std::vector<double>(const std::string& path)>;
std::optional<SimStart> parse_start(std::string_view text, const Motion& motion, const RobotDescription& robot,
                                    const PoseFileReader& read_pose_file, std::string* error);
// the start's text: `given`, else the motion's own ("start"), else "standing"
std::string start_text(std::string_view given, const Motion& motion);

// what the motion is for, and so what success is (docs/safety.md "Goals")
enum class SimGoal {
  automatic,  // stand_up from a lying start, else stay_up (kme robust: end_pose)
  stay_up,    // no fall
  stand_up,   // upright at the end and for `hold` seconds before it (SimCheckOptions)
  end_pose,   // no fall, the plan ended, and every joint within end_tolerance of the last pose
};
const char* to_string(SimGoal goal);  // "auto", "stay-up", "stand-up", "end-pose"
std::optional<SimGoal> goal_named(std::string_view word);  // to_string's words; nullopt for another
// automatic resolved for a start; `robust`: its default when standing is end_pose
SimGoal resolve_goal(SimGoal goal, const SimStart& start, bool robust = false);
// the goal: `given` (to_string's words); "auto" or "" takes the motion's own goal when it names one
SimGoal goal_for(std::string_view given, const Motion& motion);

// a randomized robot for one robustness trial; the defaults are the model as it is
struct SimPerturbation {
  std::vector<double> body_mass;                  // per model body: mass and inertia scale (empty: 1)
  std::vector<std::array<double, 3>> body_com;    // per model body: centre of mass offset, m (empty: 0)
  double friction = 1;                            // scale of every geom's sliding friction
  std::vector<double> servo_strength;             // per joint: gain and force limit scale (empty: 1)
  std::vector<double> servo_damping;              // per joint: damping scale (empty: 1)
  int latency_cycles = 0;                         // commands reach the servos this many cycles late
  double position_noise = 0;                      // rad, standard deviation on the measured joint angles
  double imu_noise = 0;                           // standard deviation on the IMU readings (m/s², rad/s, rad)
  std::uint64_t noise_seed = 0;
  std::vector<double> start_offset;               // rad per joint added to the start pose (empty: 0)
  // a lying start only: the torso tilted further about the world's x and y (rad), dropped from higher (m)
  double start_roll = 0, start_pitch = 0, start_drop = 0;
};

struct SimCheckOptions {
  SimStart start;
  double rate = 100;           // Hz, the control loop's (kme-server's default)
  double time_scale = 1;       // the motion's times times this (kme play --scale)
  double settle = 1.0;         // s simulated after the motion has ended (does it stay up?)
  bool stop_at_fall = false;   // end the run 0.5 s after a fall (robustness trials)
  // thresholds: each broken one is a finding
  double max_tracking = 0.25;  // rad: peak |commanded - measured| of a joint
  double max_slip = 0.05;      // m: how far a loaded foot slid over the floor
  double end_tolerance = 0.1;  // rad: every joint this near the last pose at the end
  SimGoal goal = SimGoal::automatic;
  // upright: the torso at least this fraction of its standing height (the model at its rest pose
  // on its soles) and within upright_tilt of vertical; sitting or kneeling is not upright
  double upright_height = 0.75;
  double upright_tilt = 0.436;  // rad (25 degrees)
  double hold = 1.0;            // s: a stand-up is upright this long before the end (at most settle)
  double torque_window = 5.0;  // s: RMS torque over this window against the nominal torque
  bool keep_series = false;    // fill SimReport::series
};

struct SimJoint {
  std::string name;
  double peak_error = 0, peak_error_time = 0, rms_error = 0;  // rad: |commanded - measured|
  double peak_torque = 0, peak_torque_time = 0;               // N m, the servo's actual force
  // N m, the highest RMS over torque_window; after the run the last torque is held for one window
  // (as kme check's static torque check)
  double rms_torque = 0;
  double saturated = 0;       // fraction of cycles at the servo's force limit (>= 98 %)
  double effort = 0;          // N m, the servo's force limit in the model (at stiffness 1)
  double stall = 0, nominal = 0;  // N m from the description (0 = unknown)
  double end_error = 0;       // rad: |measured - last pose| at the end
};

struct SimFoot {
  std::string name;           // the foot's body in the model
  double slip = 0;            // m: distance the loaded sole slid over the floor
  double peak_slip_speed = 0; // m/s
  double loaded = 0;          // fraction of the cycles it bore at least 10 % of the weight
};

// a broken threshold, in the shape of kme check's findings (kind, pose, time, message)
struct SimFinding {
  std::string kind;           // fall, tracking, torque, slip, end_pose
  int pose = -1;              // 0-based pose being played, -1 = none (before or after)
  double time = 0;            // s since the motion started
  std::string subject;        // joint or foot, "" = the robot
  double value = 0, limit = 0;
  std::string unit;
  std::string message;
};

struct SimSeries {
  std::vector<double> time, torso_height;
  std::vector<int> pose;
  // per cycle: the robot stands on its feet (they bear 80 % of its weight or more, the torso within
  // 45 degrees of upright); 0 while it lies, sits, kneels or is in the air
  std::vector<char> on_feet;
  // per cycle: the torso's roll (about x) and pitch (about y), rad, as MujocoSim::torso_angles and
  // the live robot's sensors give them (the editor's 3D view draws a pose lying as it was found)
  std::vector<double> roll, pitch;
};

// the stretches [from, to) of the motion's time (s since it started) in which a run found the robot
// off its feet, gaps under 0.2 s joined; kme check judges balance, ZMP and torque only outside them
// (AnalysisOptions::off_feet)
// `from`: the run's time that is time 0 of the caller's trajectory (kme check's starts at the
// first pose, which the run reaches at first_pose_time)
std::vector<std::array<double, 2>> off_feet_intervals(const SimSeries& series, double from = 0);
// s: when the run reached the motion's first pose (began its second segment); its end for one pose
double first_pose_time(const SimSeries& series);

struct SimReport {
  std::string error;          // not simulated: why (then nothing else is filled)
  std::string start;          // "standing", "face up", "face down" (+ " at a pose")
  double planned = 0;         // s the server planned for the motion (ease-in included)
  double played = 0;          // s until the plan ended (the joints arrived)
  double simulated = 0;       // s simulated in all (played + settle, or until the fall)
  std::size_t cycles = 0;
  double wall = 0;            // s of wall time
  bool completed = false;     // the plan ran to its end
  // from upright to down: the torso more than 45 degrees from vertical and below 60 % of its
  // standing height (a deep bow tilts it past 45 degrees without falling)
  bool fell = false;
  double fall_time = 0;
  int fall_pose = -1;
  bool started_upright = true, ended_upright = true;  // upright as SimCheckOptions says
  SimGoal goal = SimGoal::stay_up;  // the goal judged (automatic resolved)
  bool goal_met = false;
  double stood_up_time = -1;  // s: since when it has been upright to the end (-1: not upright at the end)
  std::string posture;        // at the end: "upright", "sitting or kneeling", "lying on its back", ...
  std::string verdict;        // one line: "stood up at 4.20 s", "did not stand up: torso at 0.056 m, ..."
  double standing_height = 0; // m: the torso standing at rest, what upright_height is a fraction of
  double torso_height = 0;    // m at the end
  double roll = 0, pitch = 0, yaw = 0;  // rad, the torso at the end
  double end_error = 0;       // rad: the largest joint's distance from the last pose at the end
  std::string end_joint;
  std::vector<SimJoint> joints;
  std::vector<SimFoot> feet;
  std::vector<SimFinding> findings;  // by time
  SimSeries series;
  bool ok() const { return error.empty() && findings.empty(); }
};

// how the robot rests, from the world-up components of its torso's axes (x forward, y left, z up):
// "upright" (when `upright`), "sitting or kneeling", "lying on its back", ..., "bent over", "upside down"
std::string posture_of(const std::array<double, 3>& up, bool upright, double tilt_limit);

// Plays the motion on the body's model. `perturbation` (optional) randomizes the robot.
SimReport simulate(const Motion& motion, const body::BodyModelPtr& body, const SimCheckOptions& options,
                   const SimPerturbation* perturbation = nullptr);

}  // namespace kme::analysis
