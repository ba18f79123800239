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
#include "kme/interpolation/reduce.hpp"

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
