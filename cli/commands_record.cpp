// kme record: recording by demonstration on a kme-server (kme::client::Recorder), reduced to
// keyframes (kme::reduce_to_keyframes) and written in any motion format.
#include <chrono>
#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>

#include "cli_common.hpp"
#include "commands_robot.hpp"
#include "kme/client/recorder.hpp"
#include "kme/formats/motion_file.hpp"
#include "kme/interpolation/reduce.hpp"
#include "kme/numbers.hpp"
#include "server_session.hpp"

namespace kme::cli {

namespace {

constexpr double kFirstPoseTime = 1.0;  // s: the recording's first pose is reached from wherever the robot is

struct RecordOptions {
  ServerOptions server;
  std::string out, format, raw, robot;
  std::vector<std::string> chains, joints;
  double rate = 50, tolerance = 0.01, duration = 0, hold_timeout = 10;
};

// the wire indices of --chains and --joints; fails naming what the robot lacks
std::vector<int> recorded_joints(const RecordOptions& o, const RobotDescription& robot) {
  std::vector<int> out;
  const auto add = [&](int j) {
    if (std::find(out.begin(), out.end(), j) == out.end()) out.push_back(j);
  };
  for (const std::string& name : o.chains) {
    const int c = robot.chain_index(name);
    if (c < 0) {
      std::vector<std::string> names;
      for (const auto& ch : robot.chains) names.push_back(ch.name);
      fail("--chains: " + robot.name + " has no chain '" + excerpt(name) + "' (its chains: " + joined(names, 20) + ")",
           exit_usage);
    }
    for (int j : robot.chains[static_cast<std::size_t>(c)].joints) add(j);
  }
  for (const std::string& name : o.joints) {
    const int j = robot.index_of(name);
    if (j < 0) fail("--joints: " + robot.name + " has no joint '" + excerpt(name) + "'", exit_usage);
    add(j);
  }
  if (out.empty()) fail("say what to record: --chains LArm,RArm or --joints LShoulderPitch,…", exit_usage);
  return out;
}

// --raw: the samples as CSV, time (s, the server's clock) and the recorded joints
std::string samples_csv(const client::Recorder& r) {
  std::string text = "time";
  for (int j : r.recorded()) text += "," + r.joint_names()[static_cast<std::size_t>(j)];
  text += "\n";
  const JointSamples& s = r.samples();
  for (std::size_t i = 0; i < s.times.size(); ++i) {
    text += format_double(s.times[i]);
    for (int j : r.recorded()) text += "," + format_double(s.rows[i][static_cast<std::size_t>(j)]);
    text += "\n";
  }
  return text;
}

int run_record(const RecordOptions& o) {
  // where it goes is checked before anything moves: a recording is never lost to a bad name
  const MotionFormat format = format_of(o.out, format_option(o.format, "--out-format"), "--out-format");
  auto s = open_session(o.server, "kme record");
  const RobotDescription robot = *robot_option(o.robot.empty() ? s->info.robot : o.robot);
  if (robot.joint_names() != s->info.joints)
    fail("the server's robot (" + s->info.robot + ", " + std::to_string(s->info.joints.size()) +
         " joints) is not " + robot.name + "; say --robot");
  const std::vector<int> recorded = recorded_joints(o, robot);

  SignalGuard guard;
  client::Recorder r(s->connection, s->info.joints);
  if (auto started = r.start(recorded, o.rate); !started) s->fail_with(started.error(), "starting the recording");
  std::vector<std::string> names;
  for (int j : recorded) names.push_back(robot.joints[static_cast<std::size_t>(j)].name);
  std::cerr << "kme: recording " << joined(names, 6) << " at " << human_number(o.rate)
            << " Hz: they are limp now, move them by hand; "
            << (o.duration > 0 ? "it ends after " + human_number(o.duration) + " s, or at " : std::string("it ends at "))
            << "Ctrl-C or a press of the robot's button\n";
  const auto t0 = std::chrono::steady_clock::now();
  std::string ended = "Ctrl-C";
  for (;;) {
    if (caught_signal()) break;
    if (r.button_pressed()) {
      ended = "the button";
      break;
    }
    if (o.duration > 0 && std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() >= o.duration) {
      ended = human_number(o.duration) + " s";
      break;
    }
    if (auto polled = r.poll(client::Millis(50)); !polled) s->fail_with(polled.error(), "recording");
  }
  std::cerr << "kme: recording ended (" << ended << "); making the joints stiff again where they are\n";
  const client::Status held = r.finish(client::Millis(static_cast<long>(o.hold_timeout * 1000)),
                                       [](const std::string& text) { std::cerr << "kme: " << text << "\n"; });

  // the samples are written whatever the end was
  const client::RecordTiming timing = r.timing();
  if (!o.raw.empty())
    if (auto e = write_file_atomically(o.raw, samples_csv(r)); !e.empty()) std::cerr << "kme: " << e << "\n";
  if (timing.samples < 2) fail("recorded " + std::to_string(timing.samples) + " samples: too few for a motion");
  // the first pose reached in 1 s, within the limits (a hand or gravity can push a limp joint past one)
  Diagnostics clamped;
  ReducedMotion reduced = client::recorded_motion(r.samples(), robot, o.tolerance, &clamped, kFirstPoseTime);
  print_warnings(clamped, o.out);
  reduced.motion.comment = "recorded by demonstration (kme record)";
  Diagnostics written;
  std::vector<std::string> losses;
  if (auto e = write_motion_file(o.out, reduced.motion, &robot, format, &written, &losses); !e.empty()) fail(e);
  print_warnings(written, o.out);
  print_losses(o.out, format, losses);
  std::cerr << "kme: " << timing.samples << " samples in " << human_number(timing.duration) << " s of the server's clock ("
            << timing.dropped << " dropped, gap jitter " << format_fixed(timing.jitter_rms * 1000, 3) << " ms RMS); "
            << reduced.motion.poses.size() << " " << to_string(reduced.kind) << " keyframes within " << human_number(o.tolerance) << " rad (largest "
            << format_fixed(reduced.largest_error, 4) << " rad"
            << (reduced.joint >= 0 ? ", " + r.joint_names()[static_cast<std::size_t>(reduced.joint)] + " at " +
                                         human_number(reduced.time) + " s"
                                   : std::string())
            << "); wrote " << o.out << (o.raw.empty() ? "" : " and " + o.raw) << "\n";
  if (!held) s->fail_with(held.error(), "making the joints stiff again");
  s->connection.disconnect();
  return exit_ok;
}

}  // namespace

void add_record_command(CLI::App& app, std::vector<Command>& commands) {
  auto o = std::make_shared<RecordOptions>();
  auto* sub = app.add_subcommand("record", "record a motion by moving the limp robot by hand, reduced to keyframes");
  sub->add_option("OUT", o->out, "the motion to write (any format kme writes, by its extension)")->required();
  add_server_options(sub, o->server);
  sub->add_option("--chains", o->chains, "chains to record (made limp): LArm,RArm, …")->delimiter(',');
  sub->add_option("--joints", o->joints, "joints to record (made limp): LShoulderPitch,…")->delimiter(',');
  sub->add_option("--rate", o->rate, "samples per second, on the server's clock (at most 100)")
      ->check(CLI::Range(0.1, 100.0));
  sub->add_option("--tolerance", o->tolerance, "rad: the keyframes' linear replay stays this close to every sample")
      ->check(CLI::Range(1e-6, 1.0));
  sub->add_option("--duration", o->duration, "seconds to record (default: until Ctrl-C or the robot's button)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--raw", o->raw, "also write the samples as CSV (time, then the recorded joints)");
  sub->add_option("--hold-timeout", o->hold_timeout,
                  "seconds to wait at the end for every recorded joint to be within 0.1 rad of its hold")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--robot", o->robot, "the robot description, if not the server's own (name or file)");
  add_out_format_option(sub, &o->format);
  sub->footer(
      "The chosen joints go limp (ramped over 0.5 s), the others stay as they are. Move them by hand (on the\n"
      "simulator: kme-server's sim_hand). Samples carry the server's own timestamps (subscribe%pose%HZ%stamped).\n"
      "At the end each recorded joint is made stiff again where it is, once it is within 0.1 rad of the pose the\n"
      "server holds it at (it waits, and says for which joint); never a jump. The recording becomes linear\n"
      "keyframes (spline ones where they need fewer than linear) whose replay stays within --tolerance of\n"
      "every sample; the first is reached in 1 s.\n"
      "Exit status: 0 written, 1 the server could not be reached or refused, a joint stayed limp (the motion is\n"
      "still written), or the file could not be written, 2 usage error.");
  commands.push_back({sub, [o] { return run_record(*o); }});
}

}  // namespace kme::cli
