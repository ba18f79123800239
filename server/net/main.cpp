// kme-server: owns the robot (a backend behind the control loop) and serves KME clients over TCP
// (docs/protocol.md). With --view the main thread shows the robot in a window (GLFW wants the main
// thread) and the network runs in a second thread; closing the window leaves the server running.
// Backends are found by name (kme/server/hardware_backends.hpp); their settings come from the
// robot description's <hardware> block, --device overriding its port or socket (docs/hardware.md).
#include <atomic>
#include <cstdlib>
#include <cmath>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include <CLI/CLI.hpp>
#include <unistd.h>

#include "kme/protocol/protocol.hpp"

#include "kme/robot.hpp"
#include "kme/runtime/control_loop.hpp"
#include "kme/runtime/hardware.hpp"
#include "kme/server/hardware_backends.hpp"
#include "kme/server/net/server.hpp"
#ifdef KME_HAVE_VIEWER
#include "kme/server/viewer.hpp"
#endif
#ifdef KME_HAVE_DDS
#include "kme/server/dds_bridge.hpp"
#endif

namespace {

// serves until stopped (signal), with the viewer window on this thread when --view got one
void serve(kme::server::NetServer& server, kme::server::ControlLoop& loop, const std::string& backend, bool view) {
  if (!view) return (void)server.run();
#ifdef KME_HAVE_VIEWER
  std::string error;
  auto viewer = kme::server::Viewer::open(loop, {backend, "kme-server: " + loop.robot().name + " (" + backend + ")"},
                                          &error);
  if (!viewer) {
    std::cerr << "kme-server: " << error << "; running without the viewer" << std::endl;
    return (void)server.run();
  }
  std::atomic<bool> served{false};
  std::thread net([&] {
    server.run();
    served = true;
  });
  if (viewer->run([&] { return !served.load(); }))
    std::cerr << "kme-server: viewer closed; still serving (stop with Ctrl+C)" << std::endl;
  viewer.reset();
  net.join();
#else
  (void)loop;
  (void)backend;
  std::cerr << "kme-server: --view: this kme-server was built without the viewer (GLFW not found at build time; "
               "apt install libglfw3-dev and rebuild); running without the viewer"
            << std::endl;
  server.run();
#endif
}

// --device: the description's <hardware> block for the backend, with its port or socket replaced
// (a block is made when the description has none)
void override_device(kme::RobotDescription& robot, const std::string& backend, const std::string& device) {
  for (auto& h : robot.hardware)
    if (h.backend == backend) return (void)(h.device = device);
  kme::HardwareInfo info;
  info.backend = backend;
  info.device = device;
  robot.hardware.push_back(std::move(info));
}

// what the command line asks for
struct Settings {
  std::string robot_name = "nao-rc";
  std::string backend;
  std::string device;
  kme::server::NetOptions net;
  kme::server::LoopOptions loop;
  bool view = false, realtime = false, insecure = false;
  int rt_priority = 80;
  std::string token_file;
  // ROS 2 over DDS (docs/ros2.md)
  bool dds = false, dds_control = false;
  int dds_domain = 0;
  std::string dds_namespace = "kme";
  double dds_rate = 0;
};

// the options into o; -1 to go on, else the exit status (0 after --help or --version, 2 a usage error)
int parse_options(int argc, char** argv, const kme::server::HardwareRegistry& backends, Settings& o) {
  o.backend = backends.find("sim") ? "sim" : "ideal";
  CLI::App app{"kme-server: drives a robot (simulated, ideal or real) for KME clients over TCP"};
  app.set_version_flag("--version", std::string(KME_SERVER_VERSION));
  std::string backend_help = "Backends (--backend):";
  for (const auto& b : backends.all()) backend_help += "\n  " + b.name + ": " + b.summary;
  app.footer(backend_help + "\nSettings of real hardware come from the robot description's <hardware> block; see "
                            "docs/hardware.md.");
  app.add_option("--robot", o.robot_name, "robot description: a bundled name or a file")->capture_default_str();
  app.add_option("--backend", o.backend, "robot backend (see below)")
      ->check(CLI::IsMember(backends.names()))
      ->capture_default_str();
  app.add_option("--device", o.device,
                 "serial port or socket path of the hardware, instead of the one in the robot's <hardware> block");
  app.add_option("--listen", o.net.listen, "address to listen on")->capture_default_str();
  app.add_option("--port", o.net.port, "first port tried")->check(CLI::Range(1, 65535))->capture_default_str();
  app.add_option("--port-tries", o.net.port_tries, "how many ports to try from --port upward")
      ->check(CLI::Range(1, 65535))
      ->capture_default_str();
  app.add_option("--rate", o.loop.rate_hz, "control rate (Hz)")->check(CLI::Range(1.0, 1000.0))->capture_default_str();
  app.add_option("--time-factor", o.loop.time_factor, "1 = real time, 4 = four times faster, 0 = as fast as possible (clients change it with sim_time_factor)")
      ->check(CLI::Range(0.0, 1000.0))
      ->capture_default_str();
  app.add_option("--velocity-scale", o.loop.velocity_scale, "fraction of each joint's maximum velocity allowed")
      ->check(CLI::Range(0.01, 1.0))
      ->capture_default_str();
  app.add_option("--max-acceleration", o.loop.default_max_acceleration,
                 "rad/s² a joint's speed may change by, for joints whose description gives no <maxAcceleration>")
      ->check(CLI::Range(0.1, 100000.0))
      ->capture_default_str();
  app.add_flag("--rt", o.realtime,
               "run the control loop at real-time priority (SCHED_FIFO; needs root, CAP_SYS_NICE or an rtprio "
               "limit; without them a warning and normal priority)");
  app.add_option("--rt-priority", o.rt_priority, "SCHED_FIFO priority with --rt")
      ->check(CLI::Range(1, 99))
      ->capture_default_str();
  // resource caps (docs/protocol.md, Limits)
  app.add_option("--max-sessions", o.net.max_sessions, "connections at once (one more is refused with error 429)")
      ->check(CLI::Range(1, 10000))
      ->capture_default_str()
      ->group("Limits");
  app.add_option("--max-sessions-per-address", o.net.max_sessions_per_address,
                 "connections at once from one remote address (loopback peers, this machine's own clients and ssh "
                 "tunnels, share one address: only --max-sessions bounds them)")
      ->check(CLI::Range(1, 10000))
      ->capture_default_str()
      ->group("Limits");
  app.add_option("--max-strangers", o.net.max_strangers,
                 "with --token: sessions without the token (and newcomers still to say hello) at once; one more "
                 "closes the quietest of them")
      ->check(CLI::Range(1, 10000))
      ->capture_default_str()
      ->group("Limits");
  app.add_option("--hello-timeout", o.net.hello_timeout_s,
                 "with --token: seconds a new connection has to say hello before it is closed (0 = no deadline; "
                 "not applied to the original dialect with --allow-original)")
      ->check(CLI::Range(0.0, 1e6))
      ->capture_default_str()
      ->group("Limits");
  app.add_option("--evict-idle", o.net.evict_idle_s,
                 "when the server is full, a session not in control that has sent nothing for this many seconds is "
                 "closed to make room for a new connection")
      ->check(CLI::Range(0.0, 1e6))
      ->capture_default_str()
      ->group("Limits");
  app.add_option("--max-uploaded-poses", o.net.max_uploaded_poses, "motion_add poses kept across all sessions")
      ->check(CLI::Range(1, 100000000))
      ->capture_default_str()
      ->group("Limits");
  app.add_option("--max-queued-plays", o.net.max_queued_plays_total,
                 "original-dialect play lines waiting across all sessions")
      ->check(CLI::Range(1, 100000000))
      ->capture_default_str()
      ->group("Limits");
  app.add_option("--token", o.token_file,
                 "file holding the token a client must give to command the robot (hello%1%<name>%token=<token>); "
                 "or set KME_TOKEN. Without one, anyone who can connect may command")
      ->group("Access");
  app.add_flag("--allow-original", o.net.allow_original,
               "with a token: original-dialect clients (which cannot give one) may command too")
      ->group("Access");
  app.add_flag("--insecure", o.insecure,
               "listen on an address other machines can reach without a token (anyone there may move the robot)")
      ->group("Access");
  app.add_option("--heartbeat-timeout", o.net.heartbeat_timeout_s,
                 "seconds of silence from the client in control (once it sends heartbeats) after which a running "
                 "motion or moving target is held (0 = off)")
      ->check(CLI::Range(0.0, 60.0))
      ->capture_default_str()
      ->group("Access");
  app.add_flag("--require-heartbeat", o.net.require_heartbeat,
               "every extended client in control must send heartbeats, not only those that started to")
      ->group("Access");
  app.add_option("--idle-timeout", o.net.idle_timeout_s,
                 "seconds after which an extended session not in control that sends nothing is closed (0 = never)")
      ->check(CLI::Range(0.0, 1e6))
      ->capture_default_str()
      ->group("Limits");
  app.add_flag("--view", o.view,
               "show the robot live in a window (sim: the physics; ideal: the kinematic pose); "
               "closing it leaves the server running");
  app.add_flag("--dds", o.dds,
               "ROS 2 without ROS: publish joint_states and take joint_trajectory over DDS (docs/ros2.md)")
      ->group("ROS 2");
  app.add_option("--domain", o.dds_domain, "with --dds: the DDS domain (ROS_DOMAIN_ID)")
      ->check(CLI::Range(0, 232))
      ->capture_default_str()
      ->group("ROS 2");
  app.add_option("--namespace", o.dds_namespace, "with --dds: trajectories are taken on <namespace>/joint_trajectory")
      ->capture_default_str()
      ->group("ROS 2");
  app.add_option("--dds-rate", o.dds_rate, "with --dds: joint_states per second (0 = every control cycle)")
      ->check(CLI::Range(0.0, 1000.0))
      ->capture_default_str()
      ->group("ROS 2");
  app.add_flag("--dds-control", o.dds_control,
               "with --dds: a trajectory takes control when no client holds it (else a client hands control over "
               "with give_control%dds)")
      ->group("ROS 2");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);  // prints help/version, or the error
    return rc == 0 ? 0 : 2;      // a usage error
  }
  return -1;
}

// access (docs/protocol.md, Access): a token from --token or KME_TOKEN; no token, no network.
// -1 to go on, else the exit status
int settle_access(Settings& o) {
  if (!o.token_file.empty()) {
    std::string error, warning;
    o.net.token = kme::server::read_token_file(o.token_file, &error, &warning);
    if (o.net.token.empty()) {
      std::cerr << "kme-server: --token: " << error << "\n";
      return 2;
    }
    if (!warning.empty()) std::cerr << "kme-server: warning: --token: " << warning << "\n";
  } else if (const char* env = std::getenv("KME_TOKEN"); env && *env) {
    std::string error;
    if (!kme::server::valid_token(env, &error)) {
      std::cerr << "kme-server: KME_TOKEN: " << error << "\n";
      return 2;
    }
    o.net.token = env;
  }
  if (o.net.token.empty() && !o.insecure && !kme::server::is_loopback_address(o.net.listen)) {
    std::cerr << "kme-server: refusing to listen on " << o.net.listen
              << " without a token: anyone who can reach it could move the robot. Give --token FILE (clients send "
                 "the token; kme and kme-editor read KME_TOKEN), or --insecure on a network you trust, or listen on "
                 "127.0.0.1\n";
    return 2;
  }
  if (o.net.allow_original && o.net.token.empty())
    std::cerr << "kme-server: note: --allow-original has no effect without a token (everyone may command)\n";
  return -1;
}

// the robot description by bundled name or file, its findings said one per line as
// "kme-server: file:line: what"; nullopt when it cannot be used
std::optional<kme::RobotDescription> load_robot(const std::string& name) {
  auto loaded = kme::find_robot(name);
  if (!loaded.robot) {
    // one line per finding, each saying who speaks: "kme-server: file:line: what"
    if (loaded.diagnostics.empty()) std::cerr << "kme-server: cannot load robot '" << name << "'\n";
    for (const auto& d : loaded.diagnostics.all()) {
      std::string where = d.file.empty() ? "" : d.file + (d.line > 0 ? ":" + std::to_string(d.line) : "") + ": ";
      std::cerr << "kme-server: " << where << (d.severity == kme::Severity::warning ? "warning: " : "") << d.message << "\n";
    }
    return std::nullopt;
  }
  for (const auto& d : loaded.diagnostics.all())  // warnings of a description that loaded
    std::cerr << "kme-server: " << d.file << (d.line > 0 ? ":" + std::to_string(d.line) : "") << ": warning: "
              << d.message << "\n";
  return *loaded.robot;
}

// --dds: the ROS 2 bridge beside the TCP sessions; false (said) when it cannot start
bool attach_dds(kme::server::NetServer& server, const kme::RobotDescription& robot, const Settings& o) {
#ifdef KME_HAVE_DDS
  kme::server::DdsOptions options;
  options.domain = o.dds_domain;
  options.ns = o.dds_namespace;
  options.rate_hz = o.dds_rate;
  options.control = o.dds_control;
  // announced for fleets: the address clients reach (a wildcard listener: this host's name)
  std::string host = o.net.listen;
  if (host == "0.0.0.0" || host == "::") {
    char name[256] = "";
    host = gethostname(name, sizeof name - 1) == 0 && name[0] ? name : "localhost";
  }
  if (host.find(':') != std::string::npos) host = "[" + host + "]";
  options.announce = kme::server::announcement(robot.name, host + ":" + std::to_string(server.port()), kme::protocol::version);
  std::string error;
  auto bridge = kme::server::open_dds_bridge(robot, options, &error);
  if (!bridge) {
    std::cerr << "kme-server: --dds: " << error << "\n";
    return false;
  }
  server.attach(std::move(bridge), {"dds", o.dds_control, "start kme-server with --dds-control, or send give_control%dds"});
  std::cerr << "kme-server: DDS domain " << o.dds_domain << ": publishing joint_states, taking "
            << kme::server::trajectory_topic(o.dds_namespace, &error).substr(3)
            << (o.dds_control ? " (trajectories take control when it is free)" : " (trajectories need control: give_control%dds)")
            << std::endl;
  return true;
#else
  (void)server;
  (void)robot;
  (void)o;
  std::cerr << "kme-server: --dds: this kme-server was built without DDS (Cyclone DDS not found at build time; apt "
               "install cyclonedds-dev cyclonedds-tools and rebuild)\n";
  return false;
#endif
}

}  // namespace

int main(int argc, char** argv) {
  const auto& backends = kme::server::builtin_hardware();
  Settings o;
  if (const int rc = parse_options(argc, argv, backends, o); rc >= 0) return rc;
  if (const int rc = settle_access(o); rc >= 0) return rc;
  kme::server::NetOptions& net = o.net;
  kme::server::LoopOptions& loop_options = o.loop;
  const std::string& backend = o.backend;

  // a socket per session, plus room for refused connections on their way out, the robot's files,
  // serial ports and the simulator's
  if (std::string warning; !kme::server::ensure_file_limit(static_cast<std::size_t>(net.max_sessions) * 2 + 256, &warning))
    std::cerr << "kme-server: warning: " << warning << "\n";

  auto loaded = load_robot(o.robot_name);
  if (!loaded) return 1;
  kme::RobotDescription robot = *loaded;
  if (!o.device.empty()) override_device(robot, backend, o.device);
  std::string error;
  auto hardware = kme::server::make_hardware(backend, &error);
  if (!hardware) {
    std::cerr << "kme-server: " << error << "\n";
    return 1;
  }
  // hardware that paces the loop sets its rate (LoLA: 83.3 Hz)
  const kme::server::HardwareTiming timing = hardware->timing();
  if (timing.pacing == kme::server::Pacing::hardware && timing.period > 0) loop_options.rate_hz = 1.0 / timing.period;
  if (o.realtime) loop_options.realtime_priority = o.rt_priority;

  net.version = KME_SERVER_VERSION;
  net.backend = backend;
  net.rate_hz = loop_options.rate_hz;
  kme::server::ControlLoop loop(robot, std::move(hardware), loop_options);
  kme::server::NetServer server(loop, net);
  if (!server.bind(&error)) {
    std::cerr << "kme-server: " << error << "\n";
    return 1;
  }
  if (o.dds && !attach_dds(server, robot, o)) return 1;
  if (!loop.start(&error)) {
    std::cerr << "kme-server: cannot start the " << backend << " backend: " << error << "\n";
    return 1;
  }
  server.catch_signals();
  if (o.realtime && loop.scheduling().rfind("SCHED_FIFO", 0) != 0)
    std::cerr << "kme-server: warning: --rt: the control loop runs at " << loop.scheduling() << std::endl;
  std::cout << "listening on " << server.address() << std::endl;
  std::cerr << "kme-server: " << robot.name << " (" << robot.size() << " joints) on " << backend << " at "
            << 1.0 / loop.period() << " Hz"
            << (loop.timing().pacing == kme::server::Pacing::hardware ? " (paced by the hardware)" : "")
            << (o.realtime ? ", " + loop.scheduling() : std::string()) << ", listening on " << server.address()
            << std::endl;
  if (loop.timing().real_time)
    std::cerr << "kme-server: safe state on stop, disconnect or a fault: " << loop.safe_state().describe() << std::endl;

  serve(server, loop, backend, o.view);
  // what runs stops and the robot is left in its safe state, then the hardware is deactivated
  if (!loop.snapshot().hardware_failed)
    loop.shutdown();
  else
    loop.stop();
  std::cerr << "kme-server: stopped" << std::endl;
  return 0;
}
