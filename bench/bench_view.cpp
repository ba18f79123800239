// bench_view.cpp - the editor's 3D view (MuJoCo's renderer in an OpenGL window inside the widget)
// frames per second, at 1600x1000 with software OpenGL: run it under a virtual X server,
//
//   xvfb-run -a -s "-screen 0 1600x1000x24" bench_view [--frames N] [--write PATH]
//
// 1. the view alone at 1600x1000, redrawn as fast as it goes: the same pose every frame (what a
//    redraw of an idle picture costs) and a new pose with a moving ghost every frame (playback),
//    against MuJoCo's own mjr_render of the same scene (the view's, with its ground and balance
//    marks) into MuJoCo's offscreen buffer in the same OpenGL context (no labels, no swap), and of
//    the plain robot scene MuJoCo makes itself;
// 2. the editor as a user has it (1600x1000 window, the 3D view docked): the frames it draws while
//    idle and while it plays the wave motion on a kme-server (ideal backend) it started.
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <thread>

#include <QAction>
#include <QApplication>
#include <QElapsedTimer>
#include <QOpenGLContext>
#include <QOpenGLFunctions>
#include <QStyleFactory>

#include "body_view/body_dock.hpp"
#include "body_view/body_scene.hpp"
#include "body_view/body_view.hpp"
#include "document.hpp"
#include "editor_actions.hpp"
#include "file_actions.hpp"
#include "kme/interpolation/trajectory.hpp"
#include "kme/testing/server_process.hpp"
#include "main_window.hpp"
#include "report.hpp"
#include "robot_controller.hpp"
#include "robot_link.hpp"

namespace {

using namespace kme;
using kme::bench::fixed;
using Clock = std::chrono::steady_clock;

const char* const kSection = "view";

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

double process_cpu_s() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

struct Rate {
  double fps = 0;     // frames per wall-clock second
  double cpu_ms = 0;  // process CPU per frame
};

// n redraws of the view, each drawn (paintGL ran) and finished (glFinish) before the next
template <class Before>
Rate redraw(editor::BodyView& view, int n, Before&& before) {
  const auto t0 = Clock::now();
  const double c0 = process_cpu_s();
  for (int i = 0; i < n; ++i) {
    before(i);
    const quint64 drawn = view.framesRendered();
    view.update();
    while (view.framesRendered() == drawn) QCoreApplication::processEvents(QEventLoop::AllEvents, 5);
    view.makeCurrent();
    view.context()->functions()->glFinish();
    view.doneCurrent();
  }
  const double wall = seconds_since(t0);
  return {n / wall, 1000 * (process_cpu_s() - c0) / n};
}

// MuJoCo's offscreen buffer of width x height (samples: multisampling) in the view's context, made
// current for the scope
struct OffscreenTarget {
  editor::BodyView& view;
  mjrContext con;
  OffscreenTarget(editor::BodyView& v, const mjModel* m, int width, int height, int samples) : view(v) {
    view.makeCurrent();
    mjModel* copy = mj_copyModel(nullptr, m);
    copy->vis.global.offwidth = width;
    copy->vis.global.offheight = height;
    copy->vis.quality.offsamples = samples;
    mjr_defaultContext(&con);
    mjr_makeContext(copy, &con, mjFONTSCALE_100);
    mj_deleteModel(copy);
  }
  ~OffscreenTarget() {
    mjr_freeContext(&con);
    view.doneCurrent();
  }
  // one frame of `scn` rendered and finished
  void render(mjvScene* scn, int width, int height) {
    mjr_setBuffer(mjFB_OFFSCREEN, &con);
    mjr_render({0, 0, width, height}, scn, &con);
    view.context()->functions()->glFinish();
  }
};

// MuJoCo alone in the view's context: the plain robot scene rendered offscreen, finished
Rate bare_mujoco(editor::BodyView& view, editor::BodyScene& scene, int n, int width, int height, int samples = 4,
                 bool shadows = true) {
  const mjModel* m = scene.model()->model();
  OffscreenTarget target(view, m, width, height, samples);
  mjvScene scn;
  mjv_defaultScene(&scn);
  mjv_makeScene(m, &scn, 2 * m->ngeom + 300);
  scn.flags[mjRND_REFLECTION] = 0;
  scn.flags[mjRND_SHADOW] = shadows;
  mjvOption opt;
  mjv_defaultOption(&opt);
  mjvCamera cam = scene.camera();
  const auto t0 = Clock::now();
  const double c0 = process_cpu_s();
  for (int i = 0; i < n; ++i) {
    mjv_updateScene(m, const_cast<mjData*>(scene.edited().data()), &opt, nullptr, &cam, mjCAT_ALL, &scn);
    target.render(&scn, width, height);
  }
  const double wall = seconds_since(t0);
  mjv_freeScene(&scn);
  return {n / wall, 1000 * (process_cpu_s() - c0) / n};
}

// MuJoCo alone in the view's context with the view's own scene (the same geoms: the robot, its
// ground, the balance marks; the ghost when there is one) into MuJoCo's offscreen buffer, finished
template <class Before>
Rate same_scene_mujoco(editor::BodyView& view, editor::BodyScene& scene, int n, int width, int height, int samples,
                       Before&& before) {
  OffscreenTarget target(view, scene.model()->model(), width, height, samples);
  const auto t0 = Clock::now();
  const double c0 = process_cpu_s();
  for (int i = 0; i < n; ++i) {
    before(i);
    scene.update();
    scene.scene()->flags[mjRND_SHADOW] = samples > 0;
    target.render(scene.scene(), width, height);
  }
  const double wall = seconds_since(t0);
  return {n / wall, 1000 * (process_cpu_s() - c0) / n};
}

}  // namespace

int main(int argc, char** argv) {
  QApplication app(argc, argv);
  QApplication::setStyle(QStyleFactory::create(QStringLiteral("Fusion")));
  int frames = 60;
  std::string write_path, command = "bench_view";
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    command += " " + arg;
    if (i + 1 < argc && (arg == "--frames" || arg == "--write")) {
      const std::string v = argv[++i];
      command += " " + v;
      if (arg == "--frames") frames = std::max(5, std::atoi(v.c_str()));
      if (arg == "--write") write_path = v;
    } else {
      std::fprintf(stderr, "usage: %s [--frames N] [--write PATH] (under xvfb-run -a -s \"-screen 0 1600x1000x24\")\n", argv[0]);
      return 2;
    }
  }
  if (qEnvironmentVariableIsEmpty("DISPLAY") || QGuiApplication::platformName() != QLatin1String("xcb")) {
    std::fprintf(stderr, "bench_view: needs an X display; run it under xvfb-run -a -s \"-screen 0 1600x1000x24\"\n");
    return 2;
  }
  const auto started = Clock::now();
  const std::string load_before = kme::bench::load_average();
  const auto robot = *find_robot("nao-rc").robot;
  std::string error;
  auto scene = editor::BodyScene::create(robot, &error);
  if (!scene) {
    std::fprintf(stderr, "bench_view: %s\n", error.c_str());
    return 1;
  }
  // the wave motion, for poses as playback shows them
  const auto wave = read_motion_file(KME_DATA_DIR "/motions/wave.kmotion", &robot);
  if (!wave.motion) {
    std::fprintf(stderr, "bench_view: cannot read wave.kmotion\n");
    return 1;
  }
  const Trajectory t = resolve(*wave.motion, joint_limits(robot));
  std::vector<double> pose(robot.size()), ghost(robot.size());

  // 1. the view alone at 1600x1000
  constexpr int W = 1600, H = 1000;
  editor::BodyView view;
  view.setScene(scene.get());
  view.resize(W, H);
  view.show();
  for (int i = 0; i < 20 && view.framesRendered() == 0; ++i) {
    QCoreApplication::processEvents();
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  if (!view.rendering()) {
    std::fprintf(stderr, "bench_view: the view does not draw: %s\n", qPrintable(view.glProblem()));
    return 1;
  }
  const QString renderer = view.renderer();
  scene->setPreset(editor::BodyScene::Preset::three_quarter, static_cast<double>(W) / H);
  scene->setPose(robot.rest_pose());
  redraw(view, 5, [](int) {});  // warm up
  const Rate idle = redraw(view, frames, [](int) {});
  const Rate play = redraw(view, frames, [&](int i) {
    t.value(i / 30.0, pose);
    t.value(i / 30.0 - 0.15, ghost);  // the robot a little behind
    scene->setPose(pose);
    scene->setLive(ghost);
  });
  // the baselines draw as the view does: without shadows and multisampling on a software renderer
  const bool soft = view.softwareRenderer();
  const Rate same_play = same_scene_mujoco(view, *scene, frames, W, H, soft ? 0 : 4, [&](int i) {
    t.value(i / 30.0, pose);
    t.value(i / 30.0 - 0.15, ghost);
    scene->setPose(pose);
    scene->setLive(ghost);
  });
  scene->clearLive();
  scene->setPose(robot.rest_pose());
  const Rate same_idle = same_scene_mujoco(view, *scene, frames, W, H, soft ? 0 : 4, [](int) {});
  const Rate bare = bare_mujoco(view, *scene, frames, W, H, soft ? 0 : 4, !soft);
  const Rate full = bare_mujoco(view, *scene, std::max(5, frames / 3), W, H, 4, true);  // what a GPU is asked to do
  view.hide();
  // a frame's cost against MuJoCo's own render of the same scene: its wall-clock time over theirs
  const double idle_cost = same_idle.fps / idle.fps, play_cost = same_play.fps / play.fps;
  std::printf("view 1600x1000 (%s): idle redraw %.1f fps (%.1f ms CPU), playback %.1f fps (%.1f ms CPU); "
              "mjr_render of the same scene %.1f / %.1f fps (%.1f / %.1f ms CPU): a frame costs %.2fx / %.2fx; "
              "bare mjr_render %.1f fps (%.1f ms CPU)\n",
              qPrintable(renderer), idle.fps, idle.cpu_ms, play.fps, play.cpu_ms, same_idle.fps, same_play.fps,
              same_idle.cpu_ms, same_play.cpu_ms, idle_cost, play_cost, bare.fps, bare.cpu_ms);

  // 2. the editor: idle, then playing the wave motion on a kme-server
  kme::testing::ServerProcess server({"--robot", "nao-rc", "--backend", "ideal"});
  if (!server.ok()) {
    std::fprintf(stderr, "bench_view: kme-server did not start: %s\n", server.first_line().c_str());
    return 1;
  }
  editor::MainWindow window;
  window.files()->askSave = [](const QString&) { return editor::FileActions::Answer::discard; };
  auto* dock = editor::installBodyView(&window);
  window.files()->openPath(QStringLiteral(KME_DATA_DIR "/motions/wave.kmotion"));
  window.resize(W, H);
  window.show();
  window.connectTo(QStringLiteral("127.0.0.1"), server.port());
  auto spin = [](double seconds) {
    QElapsedTimer timer;
    timer.start();
    while (timer.elapsed() < seconds * 1000) {
      QCoreApplication::processEvents(QEventLoop::AllEvents, 20);
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  };
  for (int i = 0; i < 200 && !window.link()->isConnected(); ++i) spin(0.05);
  window.link()->setStiffnessAll(true);
  spin(2.0);
  const QSize dock_size = dock->view()->size();
  quint64 f0 = dock->view()->framesRendered();
  double c0 = process_cpu_s();
  spin(3.0);
  const double idle_fps = (dock->view()->framesRendered() - f0) / 3.0;
  const double idle_cpu = 100 * (process_cpu_s() - c0) / 3.0;
  bool done = false;
  QObject::connect(window.link(), &editor::RobotLink::motionDone, [&](const QString&) { done = true; });
  f0 = dock->view()->framesRendered();
  c0 = process_cpu_s();
  const auto p0 = Clock::now();
  window.controller()->play();
  while (!done && seconds_since(p0) < 30) spin(0.05);
  const double played = seconds_since(p0);
  const double play_fps = (dock->view()->framesRendered() - f0) / played;
  const double play_cpu = 100 * (process_cpu_s() - c0) / played;
  std::printf("editor (3D view %dx%d): idle %.1f fps (%.0f %% CPU), playing wave.kmotion %.1f s: %.1f fps (%.0f %% CPU)\n",
              dock_size.width(), dock_size.height(), idle_fps, idle_cpu, played, play_fps, play_cpu);

  if (!write_path.empty()) {
    std::ostringstream out;
    out << "## The editor's 3D view (`bench/bench_view.cpp`)\n\n"
        << "MuJoCo's renderer in the editor's 3D view: an OpenGL window of its own (a `QWindow` in a window container) "
           "that MuJoCo draws straight into and that is swapped, with no framebuffer of Qt's and no composition between; "
           "a new picture is drawn at the next turn of the event loop. Under Xvfb "
           "with software OpenGL (" << renderer.toStdString() << "), the bundled Nao (`nao-rc`). On a software "
           "rasteriser the view draws without shadows and multisampling (with both, MuJoCo's own render of the "
           "robot at 1600×1000 takes " << fixed(full.cpu_ms, 0) << " ms of CPU instead of " << fixed(bare.cpu_ms, 0)
        << "). Frames per second of wall clock; CPU is the whole process's (Qt, MuJoCo, the software rasteriser).\n\n"
        << "- date: " << kme::bench::today_utc(true) << "\n"
        << "- machine: " << std::thread::hardware_concurrency() << " cores (nproc), " << kme::bench::cpu_model()
        << "; load average " << load_before << " at the start, " << kme::bench::load_average()
        << " at the end (shared machine)\n"
        << "- build: " << kme::bench::compiler() << ", " << kme::bench::build_config() << "\n"
        << "- command: `xvfb-run -a -s \"-screen 0 1600x1000x24\" " << command
        << "` (or `cmake --build build --target bench-view`); " << fixed(seconds_since(started), 1) << " s\n\n"
        << "**The view at 1600×1000**, redrawn " << frames
        << " times as fast as it goes (each frame finished with `glFinish` before the next), against MuJoCo's own "
           "`mjr_render` of the same scene (the view's: the robot, its ground, the balance marks and, for playback, "
           "the same poses and ghost) into MuJoCo's offscreen buffer in the same OpenGL context. The view's frame "
           "also holds the labels painted over the picture and the swap that presents it to the X server. "
           "**Cost** is the view's frame time over MuJoCo's (the aim: at most 1.2×). Before 2026-12-25 the view was "
           "a `QOpenGLWidget`: Qt composed its framebuffer into the window with OpenGL, and a frame cost about 2× (32 "
           "fps, 56 ms of CPU, against 62 fps for MuJoCo's render of the same scene; 29 fps with the blit from "
           "MuJoCo's offscreen buffer it did before that). A `QOpenGLWindow` (measured on the way) cost 1.3×: its "
           "update waits 5 ms to gather others, which capped it at 50 fps.\n\n"
        << "| frame | fps | CPU ms / frame | MuJoCo's render of the same scene: fps | CPU ms / frame | cost |\n"
        << "|---|---:|---:|---:|---:|---:|\n"
        << "| the same pose each frame (an idle picture redrawn) | " << fixed(idle.fps, 1) << " | " << fixed(idle.cpu_ms, 1)
        << " | " << fixed(same_idle.fps, 1) << " | " << fixed(same_idle.cpu_ms, 1) << " | " << fixed(idle_cost, 2) << "× |\n"
        << "| a new pose and a moving ghost each frame (playback) | " << fixed(play.fps, 1) << " | " << fixed(play.cpu_ms, 1)
        << " | " << fixed(same_play.fps, 1) << " | " << fixed(same_play.cpu_ms, 1) << " | " << fixed(play_cost, 2) << "× |\n\n"
        << "MuJoCo's render of the plain robot scene it makes itself (no ground of ours, no marks): "
        << fixed(bare.fps, 1) << " fps, " << fixed(bare.cpu_ms, 1) << " ms of CPU. With hardware OpenGL the view "
           "renders into MuJoCo's multisampled offscreen buffer and blits (resolves) it into the window: not measured "
           "here (no GPU on this machine).\n\n"
        << "**The editor** (a 1600×1000 window, the 3D view docked at " << dock_size.width() << "×" << dock_size.height()
        << "), connected to a kme-server (ideal backend) it started: the frames its view drew while idle for 3 s, and "
           "while playing `wave.kmotion` (" << fixed(played, 1) << " s; the sliders and the ghost follow the robot).\n\n"
        << "| editor | frames per second | process CPU |\n|---|---:|---:|\n"
        << "| idle | " << fixed(idle_fps, 1) << " | " << fixed(idle_cpu, 0) << " % |\n"
        << "| playing | " << fixed(play_fps, 1) << " | " << fixed(play_cpu, 0) << " % |\n\n"
        << "The view draws only when its picture changes (the pose, the ghost, the camera), so an idle editor draws "
           "nothing (its CPU is the connection: heartbeats, the 20 Hz pose and 5 Hz sensor streams); during playback it "
           "follows the commanded pose (25 Hz) and the measured one (20 Hz), as fast as the machine lets it.\n";
    if (!kme::bench::publish_section("bench_view", write_path, kSection, out.str())) return 1;
  }
  return 0;
}
