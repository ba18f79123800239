// bench_editor_idle.cpp - what the editor costs while nothing happens: kme-editor connected to an
// idle kme-server (ideal backend), under a virtual X server,
//
//   xvfb-run -a -s "-screen 0 1280x800x24" bench_editor_idle [--seconds N] [--before PATH [--before-label TEXT]] [--write PATH]
//
// (--before: another kme-editor build, e.g. one of an older commit, measured the same way in the same run)
// 1. the program a user starts: kme-editor on wave.kmotion with --connect, as a child process; its
//    CPU (utime + stime of /proc/PID/stat) over N seconds once it settled, and the server's;
// 2. the same window in this process, to say where the time goes: the paint events per widget
//    while idle, and the frames the 3D view drew.
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <QApplication>
#include <QElapsedTimer>
#include <QPaintEvent>
#include <QScreen>
#include <QStyleFactory>
#include <QWidget>

#include "body_view/body_dock.hpp"
#include "body_view/body_view.hpp"
#include "file_actions.hpp"
#include "kme/testing/server_process.hpp"
#include "main_window.hpp"
#include "report.hpp"
#include "robot_link.hpp"

extern char** environ;

namespace {

using kme::bench::fixed;
using Clock = std::chrono::steady_clock;

const char* const kSection = "editor-idle";
const char* const kMotion = KME_DATA_DIR "/motions/wave.kmotion";

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// a process's CPU seconds so far (utime + stime), -1 when it is gone
double process_cpu_s(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // the fields after the command's closing parenthesis: state is field 3, utime 14, stime 15
  const auto close = text.rfind(')');
  if (close == std::string::npos) return -1;
  std::istringstream fields(text.substr(close + 2));
  std::vector<std::string> f;
  for (std::string s; fields >> s;) f.push_back(s);
  if (f.size() < 13) return -1;
  return (std::stod(f[11]) + std::stod(f[12])) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

// runs the event loop for `seconds`
void spin(double seconds) {
  QElapsedTimer timer;
  timer.start();
  while (timer.elapsed() < seconds * 1000) {
    QCoreApplication::processEvents(QEventLoop::AllEvents, 20);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

// 1. the kme-editor program as a child: its CPU share (%) and the server's over `seconds`
struct ProcessFigures {
  double editor = -1, server = -1;
};
ProcessFigures measure_program(const std::string& editor, double seconds, double settle) {
  kme::testing::ServerProcess server({"--robot", "nao-rc", "--backend", "ideal"});
  if (!server.ok()) {
    std::fprintf(stderr, "bench_editor_idle: kme-server did not start: %s\n", server.first_line().c_str());
    return {};
  }
  // a home of its own: no saved layout or recovery file of the user's changes what it shows
  char home[] = "/tmp/bench_editor_idle_XXXXXX";
  if (!mkdtemp(home)) return {};
  std::vector<std::string> env_text = {std::string("HOME=") + home};
  for (char** e = environ; *e; ++e)
    if (std::string(*e).rfind("HOME=", 0) != 0) env_text.emplace_back(*e);
  std::vector<char*> env;
  for (auto& s : env_text) env.push_back(s.data());
  env.push_back(nullptr);
  std::string program = editor, motion = kMotion, connect = "--connect", to = "127.0.0.1:" + std::to_string(server.port());
  char* argv[] = {program.data(), motion.data(), connect.data(), to.data(), nullptr};
  pid_t pid = -1;
  if (posix_spawn(&pid, program.c_str(), nullptr, nullptr, argv, env.data()) != 0) return {};
  std::this_thread::sleep_for(std::chrono::duration<double>(settle));
  const double e0 = process_cpu_s(pid), s0 = process_cpu_s(server.pid());
  const auto t0 = Clock::now();
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  const double wall = seconds_since(t0);
  const double e1 = process_cpu_s(pid), s1 = process_cpu_s(server.pid());
  kill(pid, SIGTERM);
  waitpid(pid, nullptr, 0);
  std::system((std::string("rm -rf ") + home).c_str());
  if (e0 < 0 || e1 < 0) return {};
  return {100 * (e1 - e0) / wall, 100 * (s1 - s0) / wall};
}

// counts the paint events each widget gets
class PaintCounter final : public QObject {
 public:
  std::map<std::string, int> counts;
  const bool verbose = qEnvironmentVariable("KME_BENCH_VERBOSE") == QLatin1String("1");
  const Clock::time_point started = Clock::now();
  bool eventFilter(QObject* watched, QEvent* event) override {
    if (event->type() == QEvent::Paint && watched->isWidgetType()) {
      std::string name = watched->metaObject()->className();
      if (!watched->objectName().isEmpty()) name += " " + watched->objectName().toStdString();
      ++counts[name];
      // KME_BENCH_VERBOSE=1: every paint event with its region, for finding what repaints
      if (verbose) {
        const QRect r = static_cast<QPaintEvent*>(event)->rect();
        const QObject* parent = watched->parent();
        std::printf("%8.3f paint %s (in %s) %dx%d+%d+%d\n", seconds_since(started), name.c_str(),
                    parent ? parent->metaObject()->className() : "-", r.width(), r.height(), r.x(), r.y());
      }
    }
    return false;
  }
};

// 2. the same window in this process: paint events per widget and the 3D view's frames while idle
struct WindowFigures {
  double seconds = 0;
  double cpu = 0;              // % of a core
  quint64 frames = 0;          // the 3D view's
  std::vector<std::pair<int, std::string>> painted;  // most painted first
  QSize window, view;
};
WindowFigures measure_window(double seconds, double settle) {
  WindowFigures out;
  kme::testing::ServerProcess server({"--robot", "nao-rc", "--backend", "ideal"});
  if (!server.ok()) return out;
  kme::editor::MainWindow window;
  window.files()->askSave = [](const QString&) { return kme::editor::FileActions::Answer::discard; };
  auto* dock = kme::editor::installBodyView(&window);
  window.files()->openPath(QString::fromUtf8(kMotion));
  window.show();
  window.connectTo(QStringLiteral("127.0.0.1"), server.port());
  for (int i = 0; i < 200 && !window.link()->isConnected(); ++i) spin(0.05);
  spin(settle);
  PaintCounter counter;
  qApp->installEventFilter(&counter);
  const quint64 f0 = dock->view()->framesRendered();
  const double c0 = process_cpu_s(getpid());
  const auto t0 = Clock::now();
  spin(seconds);
  out.seconds = seconds_since(t0);
  out.cpu = 100 * (process_cpu_s(getpid()) - c0) / out.seconds;
  out.frames = dock->view()->framesRendered() - f0;
  qApp->removeEventFilter(&counter);
  for (const auto& [name, n] : counter.counts) out.painted.emplace_back(n, name);
  std::sort(out.painted.rbegin(), out.painted.rend());
  out.window = window.size();
  out.view = dock->view()->size();
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  QApplication app(argc, argv);
  QApplication::setStyle(QStyleFactory::create(QStringLiteral("Fusion")));
  double seconds = 30;
  std::string write_path, command = "bench_editor_idle", before, before_label = "the build given as --before";
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    command += " " + arg;
    if (i + 1 < argc && (arg == "--seconds" || arg == "--write" || arg == "--before" || arg == "--before-label")) {
      const std::string v = argv[++i];
      command += " " + (v.find(' ') == std::string::npos ? v : "'" + v + "'");
      if (arg == "--seconds") seconds = std::max(2.0, std::atof(v.c_str()));
      if (arg == "--write") write_path = v;
      if (arg == "--before") before = v;
      if (arg == "--before-label") before_label = v;
    } else {
      std::fprintf(stderr, "usage: %s [--seconds N] [--before PATH [--before-label TEXT]] [--write PATH] (under xvfb-run -a -s \"-screen 0 1280x800x24\")\n", argv[0]);
      return 2;
    }
  }
  if (qEnvironmentVariableIsEmpty("DISPLAY") || QGuiApplication::platformName() != QLatin1String("xcb")) {
    std::fprintf(stderr, "bench_editor_idle: needs an X display; run it under xvfb-run -a -s \"-screen 0 1280x800x24\"\n");
    return 2;
  }
  const auto started = Clock::now();
  const QSize screen = QGuiApplication::primaryScreen()->size();
  const std::string load_before = kme::bench::load_average();
  constexpr double settle = 8;  // s after the start: the window shown, connected, the first streams in
  ProcessFigures old;
  if (!before.empty()) {
    old = measure_program(before, seconds, settle);
    std::printf("%s: kme-editor idle for %.0f s: %.2f %% of a core (kme-server: %.2f %%)\n", before_label.c_str(), seconds,
                old.editor, old.server);
  }
  const ProcessFigures program = measure_program(KME_EDITOR_BINARY, seconds, settle);
  if (program.editor < 0 || (!before.empty() && old.editor < 0)) {
    std::fprintf(stderr, "bench_editor_idle: could not measure kme-editor\n");
    return 1;
  }
  std::printf("this build: kme-editor idle for %.0f s: %.2f %% of a core (kme-server: %.2f %%)\n", seconds, program.editor, program.server);
  const double window_seconds = std::min(seconds, 10.0);
  const WindowFigures window = measure_window(window_seconds, settle);
  std::string painted;
  for (std::size_t k = 0; k < window.painted.size() && k < 6; ++k)
    painted += (k ? ", " : "") + window.painted[k].second + " " + std::to_string(window.painted[k].first);
  if (painted.empty()) painted = "none";
  std::printf("the window in this process, %.0f s: %.2f %% CPU, 3D view frames %llu, paint events: %s\n", window.seconds,
              window.cpu, static_cast<unsigned long long>(window.frames), painted.c_str());

  if (!write_path.empty()) {
    std::ostringstream out;
    out << "## The editor while idle (`bench/bench_editor_idle.cpp`)\n\n"
        << "`kme-editor data/motions/wave.kmotion --connect` to a kme-server (`--robot nao-rc --backend ideal`) that "
           "nobody moves, under Xvfb (" << screen.width() << "×" << screen.height() << ", software OpenGL: the 3D view is drawn on the CPU). CPU is utime + stime from `/proc/PID/stat` over the run, from "
        << fixed(settle, 0) << " s after the start (the window shown and connected), as a share of one core.\n\n"
        << "- date: " << kme::bench::today_utc(true) << "\n"
        << "- machine: " << std::thread::hardware_concurrency() << " cores (nproc), " << kme::bench::cpu_model()
        << "; load average " << load_before << " at the start, " << kme::bench::load_average()
        << " at the end (shared machine)\n"
        << "- build: " << kme::bench::compiler() << ", " << kme::bench::build_config() << "\n"
        << "- command: `xvfb-run -a -s \"-screen 0 " << screen.width() << "x" << screen.height() << "x24\" " << command
        << "` (or `cmake --build build --target bench-editor-idle`); " << fixed(seconds_since(started), 1) << " s\n\n"
        << "| idle for " << fixed(seconds, 0) << " s | kme-editor (% of a core) | kme-server (ideal backend) |\n|---|---:|---:|\n";
    if (!before.empty())
      out << "| " << before_label << " | " << fixed(old.editor, 2) << " % | " << fixed(old.server, 2) << " % |\n";
    out << "| this build | " << fixed(program.editor, 2) << " % | " << fixed(program.server, 2) << " % |\n\n"
        << "The same window in the benchmark's process (" << window.window.width() << "×" << window.window.height()
        << ", the 3D view " << window.view.width() << "×" << window.view.height() << "), idle for "
        << fixed(window.seconds, 0) << " s: " << fixed(window.cpu, 2) << " % CPU, " << window.frames
        << " frames of the 3D view, paint events: " << painted << ".\n";
    if (!kme::bench::publish_section("bench_editor_idle", write_path, kSection, out.str())) return 1;
  }
  return 0;
}
