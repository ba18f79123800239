// kme/client/recorder.hpp - recording by demonstration over a Connection (`kme record`, tests):
// the chosen joints go limp (the server ramps them), a person moves them by hand (on the
// simulator: sim_hand), and the server's stamped pose events (subscribe%pose%<hz>%stamped) are
// kept with the loop's own timestamps. finish() waits until every recorded joint is within
// hold_tolerance of the target the server holds it at, then ramps stiffness back to what it was:
// the robot never jumps. kme::reduce_to_keyframes turns the samples into an editable motion.
//
//   Recorder r(connection, hello.joints);
//   r.start({2, 3, 4, 5}, 50);             // LArm limp, 50 Hz
//   while (!done) r.poll(Millis(50));      // samples(), button_pressed()
//   r.finish(Millis(10000), say);          // stiffness back, holding where the arm is
//   kme::reduce_to_keyframes(r.samples(), r.joint_names(), 0.01);
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "kme/client/client.hpp"
#include "kme/diagnostics.hpp"
#include "kme/interpolation/reduce.hpp"
#include "kme/robot.hpp"

namespace kme::client {

// the time and joint values of `event%pose_at%<t>%v1%…%vN`; nullopt for another message
struct StampedPose {
  double time = 0;
  std::vector<double> values;
};
std::optional<StampedPose> as_stamped_pose(const protocol::Message& m);

// how evenly the samples came, on the server's clock
struct RecordTiming {
  std::size_t samples = 0;
  double period = 0;          // s the samples should be apart: 1/rate, or the loop's period if longer
  std::size_t dropped = 0;    // samples missing from gaps longer than 1.5 periods
  double largest_gap = 0;     // s between two samples, the largest
  double jitter_rms = 0;      // s: RMS of (gap - period) over the gaps of one period
  double duration = 0;        // s from the first sample to the last
};

// the gaps of a recording's sample times (s, increasing) against the period it should have
RecordTiming record_timing(const std::vector<double>& times, double period);

// the recorded joint furthest from the target the server holds it at, when that is more than
// tolerance (the wait before stiffness comes back); nullopt when every one is within it
struct HoldGap {
  int joint = -1;       // wire index
  double off_by = 0;    // rad
};
std::optional<HoldGap> hold_gap(const std::vector<double>& measured, const std::vector<double>& target,
                                const std::vector<int>& recorded, double tolerance);

// ---- the steps of a recording, shared by Recorder (`kme record`, which polls the connection) and
// the editor's Record (which polls its own events and runs each step on its link's thread) ----

// what start_recording noted before anything changed
struct RecordStart {
  std::vector<double> stiffness_before;  // every joint's, wire order
  double loop_period = 0;                // s (0: unknown)
};
// checks the joints (wire indices) and the rate (0 < hz <= 100), takes control, notes each joint's
// stiffness and subscribes to stamped poses at `rate` Hz; nothing is limp yet
Result<RecordStart> start_recording(Connection& c, const std::vector<int>& recorded, double rate);
// the recorded joints limp (the server ramps them); a hand moves them from now on
Status make_limp(Connection& c, const std::vector<int>& recorded);
// the stamped samples stop; resume_hz > 0: the plain measured-pose stream at that rate instead
Status stop_samples(Connection& c, double resume_hz = 0);
// the recorded joint furthest from the target the server holds it at (get_pose vs get_target,
// hold_gap), nullopt when every one is within tolerance: stiffness may come back
Result<std::optional<HoldGap>> check_hold(Connection& c, const std::vector<int>& recorded, double tolerance);
// the recorded joints' stiffness back to what start_recording noted (RecordStart::stiffness_before)
Status restore_stiffness(Connection& c, const std::vector<int>& recorded, const std::vector<double>& before);
// "waiting for LElbowRoll (0.123 rad from its hold) before it is made stiff again"
std::string hold_wait_text(const std::string& joint, double off_by);
// "LElbowRoll is 0.2 rad from where the robot would hold it; it stays limp (…)"
std::string stays_limp_text(const std::string& joint, double off_by);
// a stamped pose of `joints` values as a row of the recording: the recorded joints' values, NaN
// elsewhere; false (nothing kept) for a pose of another size or not newer than the last sample
bool append_sample(JointSamples& samples, const StampedPose& pose, const std::vector<int>& recorded,
                   std::size_t joints);
// the recording as an editable motion of `robot` (the samples' columns are its joints): the times
// shifted so the first pose is reached in first_pose_time s from wherever the robot is, linear
// keyframes within `tolerance` (kme::reduce_to_keyframes: linear, or spline where that needs fewer), clamped to the joint limits (a limp joint
// can be pushed a little past one; `clamped` says where). Fewer than 2 samples: no poses
ReducedMotion recorded_motion(const JointSamples& samples, const RobotDescription& robot, double tolerance,
                              Diagnostics* clamped = nullptr, double first_pose_time = 1.0);

class Recorder {
 public:
  // joints: the server's joint names in wire order (hello)
  Recorder(Connection& connection, std::vector<std::string> joints);

  // takes control, notes each joint's stiffness, subscribes to stamped poses at `rate` Hz and
  // makes `recorded` (wire indices) limp; the others stay as they are
  Status start(const std::vector<int>& recorded, double rate);
  // takes the events that came within `timeout` (the samples, a button press)
  Status poll(Millis timeout);
  bool button_pressed() const { return button_; }
  bool recording() const { return started_ && !finished_; }

  // stops the samples, waits (at most `hold_timeout`) until every recorded joint is within
  // hold_tolerance of the target the server holds it at, saying which one it waits for, then
  // ramps their stiffness back to what it was before start(). A joint still beyond after the
  // timeout stays limp: the error names it
  Status finish(Millis hold_timeout, const std::function<void(const std::string&)>& say = {});
  double hold_tolerance = 0.1;  // rad (the anchors' leader/follower rule)

  // the samples: one row per stamped pose, every joint a column, NaN where not recorded
  const JointSamples& samples() const { return samples_; }
  const std::vector<std::string>& joint_names() const { return joints_; }
  const std::vector<int>& recorded() const { return recorded_; }
  RecordTiming timing() const;

 private:
  Connection& c_;
  std::vector<std::string> joints_;
  std::vector<int> recorded_;
  std::vector<double> stiffness_before_;
  JointSamples samples_;
  double rate_ = 50, loop_period_ = 0;
  bool started_ = false, finished_ = false, button_ = false;
  void take(const protocol::Message& m);
};

}  // namespace kme::client
