// kme-server --view: GLFW window + MuJoCo renderer (mjv_/mjr_), fed from the control loop's
// thread-safe accessors each frame (see viewer.hpp).
#include "kme/server/viewer.hpp"
#include "kme/body/balance.hpp"
#include "kme/body/scene.hpp"
#include "kme/body/state.hpp"

#include <GLFW/glfw3.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

namespace kme::server {
namespace {

using Clock = std::chrono::steady_clock;

// the last GLFW error, for the messages (GLFW reports on the main thread)
std::string g_glfw_error;
void on_glfw_error(int /*code*/, const char* text) { g_glfw_error = text ? text : "unknown error"; }

// mju_error would exit the whole server: while the viewer sets up OpenGL it throws instead
void throw_mujoco_error(const char* text) { throw std::runtime_error(text ? text : "MuJoCo error"); }

bool has_env(const char* name) {
  const char* v = std::getenv(name);
  return v && *v;
}

}  // namespace

struct Viewer::Impl {
  Impl(const ControlLoop& l, ViewerOptions o) : loop(l), options(std::move(o)) {
    mjv_defaultCamera(&cam);
    mjv_defaultOption(&opt);
    mjv_defaultPerturb(&pert);
    mjv_defaultScene(&scn);
    mjr_defaultContext(&con);
  }
  ~Impl();

  const ControlLoop& loop;
  ViewerOptions options;
  bool glfw_up = false, scene_made = false;
  GLFWwindow* window = nullptr;
  // the robot's body (kme::body): the model drawn and the pose shown; m and d are its
  std::unique_ptr<body::BodyState> state;
  const mjModel* m = nullptr;
  mjData* d = nullptr;
  mjvCamera cam;
  mjvOption opt;
  mjvPerturb pert;
  mjvScene scn;
  mjrContext con;

  std::vector<double> qpos;  // copy buffer
  body::Balance balance;     // of the pose shown

  // mouse
  bool left = false, right = false, middle = false;
  double last_x = 0, last_y = 0;

  // overlay
  double fps = 0;
  int frames = 0;
  Clock::time_point fps_since = Clock::now();

  bool prepare(std::string* error);
  void aim_camera();
  void update(Snapshot& s, bool& simulated, double& time);
  void draw();
};

Viewer::Impl::~Impl() {
  if (window) {
    glfwMakeContextCurrent(window);
    mjr_freeContext(&con);
  }
  if (scene_made) mjv_freeScene(&scn);
  if (window) glfwDestroyWindow(window);
  if (glfw_up) glfwTerminate();
}

// the robot's body from its description (joints mapped by the body layer)
bool Viewer::Impl::prepare(std::string* error) {
  std::string why;
  auto model = body::BodyModel::load(loop.robot(), &why);
  if (!model) {
    if (error) *error = "--view: " + why;
    return false;
  }
  state = std::make_unique<body::BodyState>(model);
  m = state->model();
  d = state->data();
  return true;
}

// a three-quarter view from the robot's front right (the wave's arm), the whole robot in frame
void Viewer::Impl::aim_camera() {
  cam.type = mjCAMERA_FREE;
  const int torso = m->nbody > 1 ? 1 : 0;
  cam.lookat[0] = d->xpos[3 * torso + 0];
  cam.lookat[1] = d->xpos[3 * torso + 1];
  cam.lookat[2] = 0.8 * std::max(0.1, static_cast<double>(d->xpos[3 * torso + 2]));
  cam.distance = 1.35;
  cam.azimuth = 150;
  cam.elevation = -12;
}

// the robot's state into d: the simulator's qpos, or the kinematic pose from the snapshot
void Viewer::Impl::update(Snapshot& s, bool& simulated, double& time) {
  s = loop.snapshot();
  time = s.time;
  simulated = loop.copy_sim_state(qpos, time) && qpos.size() == static_cast<std::size_t>(m->nq);
  if (simulated) {
    state->set_qpos(qpos);
    body::SupportOptions floor;
    floor.ground_z = 0;  // the simulator's floor
    balance = body::balance(*state, floor);
  } else {
    // the kinematic pose from the measured angles, resting on its soles
    state->set_pose(s.position);
    body::rest_on_ground(*state);
    balance = body::balance(*state);
  }
  mju_zero(d->qvel, m->nv);
  d->time = time;
}

void Viewer::Impl::draw() {
  Snapshot s;
  bool simulated = false;
  double time = 0;
  update(s, simulated, time);

  int width = 0, height = 0;
  glfwGetFramebufferSize(window, &width, &height);
  const mjrRect viewport{0, 0, width, height};
  mjv_updateScene(m, d, &opt, &pert, &cam, mjCAT_ALL, &scn);
  body::add_balance_overlay(&scn, balance);
  mjr_render(viewport, &scn, &con);

  // overlay: what is shown, and what the loop does
  ++frames;
  const double since = std::chrono::duration<double>(Clock::now() - fps_since).count();
  if (since >= 0.5) {
    fps = frames / since;
    frames = 0;
    fps_since = Clock::now();
  }
  std::string state_text;
  char buf[160];
  if (s.hardware_failed) {
    state_text = "hardware failed";
  } else if (s.moving) {
    // poses numbered from 1, as kme play and the editor show them
    std::snprintf(buf, sizeof buf, "moving: pose %d, %.1f / %.1f s", s.pose_index + 1, s.elapsed, s.duration);
    state_text = buf;
  } else {
    state_text = "holding";
  }
  const auto& names = loop.sensor_names();
  for (std::size_t i = 0; i < names.size() && i < s.sensors.size(); ++i)
    if (names[i] == "sim.fallen" && s.sensors[i] > 0.5) state_text += ", fallen";
  const RobotDescription& robot = loop.robot();
  const std::string backend =
      options.backend + (simulated ? " (MuJoCo physics)" : " (kinematic pose, no physics)");
  std::snprintf(buf, sizeof buf, "%.2f s", time);
  char margin[64] = "no support";
  if (balance.supported()) std::snprintf(margin, sizeof margin, "%+.0f mm", 1000 * balance.margin);
  const std::string values = robot.name + " (" + std::to_string(robot.size()) + " joints)\n" + backend + "\n" +
                             buf + "\n" + state_text + "\n" + margin + "\n" + std::to_string(static_cast<int>(std::lround(fps)));
  mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport, "robot\nbackend\ntime\nstate\nCoM margin\nfps", values.c_str(), &con);
  mjr_overlay(mjFONT_NORMAL, mjGRID_BOTTOMLEFT, viewport, "left drag\nright drag\nscroll",
              "rotate\nmove\nzoom", &con);
}

// --- mouse: as in MuJoCo's simulate (shift: horizontal plane) ---

namespace {

Viewer::Impl& of(GLFWwindow* w) { return *static_cast<Viewer::Impl*>(glfwGetWindowUserPointer(w)); }

void on_button(GLFWwindow* w, int /*button*/, int /*action*/, int /*mods*/) {
  Viewer::Impl& v = of(w);
  v.left = glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS;
  v.right = glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS;
  v.middle = glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_MIDDLE) == GLFW_PRESS;
  glfwGetCursorPos(w, &v.last_x, &v.last_y);
}

void on_cursor(GLFWwindow* w, double x, double y) {
  Viewer::Impl& v = of(w);
  const double dx = x - v.last_x, dy = y - v.last_y;
  v.last_x = x;
  v.last_y = y;
  if (!v.left && !v.right && !v.middle) return;
  int width = 0, height = 0;
  glfwGetWindowSize(w, &width, &height);
  if (height <= 0) return;
  const bool shift = glfwGetKey(w, GLFW_KEY_LEFT_SHIFT) == GLFW_PRESS ||
                     glfwGetKey(w, GLFW_KEY_RIGHT_SHIFT) == GLFW_PRESS;
  const int action = v.right  ? (shift ? mjMOUSE_MOVE_H : mjMOUSE_MOVE_V)
                     : v.left ? (shift ? mjMOUSE_ROTATE_H : mjMOUSE_ROTATE_V)
                              : mjMOUSE_ZOOM;
  mjv_moveCamera(v.m, action, dx / height, dy / height, &v.scn, &v.cam);
}

void on_scroll(GLFWwindow* w, double /*xoffset*/, double yoffset) {
  Viewer::Impl& v = of(w);
  // wheel up (away from you) zooms in
  mjv_moveCamera(v.m, mjMOUSE_ZOOM, 0, 0.05 * yoffset, &v.scn, &v.cam);
}

}  // namespace

// --- life cycle ---

std::unique_ptr<Viewer> Viewer::open(const ControlLoop& loop, const ViewerOptions& options, std::string* error) {
  auto fail = [&](std::string message) -> std::unique_ptr<Viewer> {
    if (error) *error = std::move(message);
    return nullptr;
  };
  const RobotDescription& robot = loop.robot();
  if (robot.model_file.empty())
    return fail("--view needs a physics model to draw robot '" + robot.name + "' (<model> in its description " +
                robot.source_file + ")");
  if (!has_env("DISPLAY") && !has_env("WAYLAND_DISPLAY")) return fail("--view needs a display (DISPLAY is not set)");

  std::unique_ptr<Viewer> viewer(new Viewer);
  viewer->impl_ = std::make_unique<Impl>(loop, options);
  Impl& v = *viewer->impl_;
  g_glfw_error.clear();
  glfwSetErrorCallback(on_glfw_error);
  if (!glfwInit()) {
    const char* display = std::getenv("DISPLAY");
    return fail("--view needs a display (cannot open " +
                (display ? "DISPLAY '" + std::string(display) + "'" : std::string("the display")) + ": " +
                g_glfw_error + ")");
  }
  v.glfw_up = true;
  if (!v.prepare(error)) return nullptr;

  // a window of 16:10, at most 1200 wide and 80% of the screen
  int width = 1200, height = 750;
  if (const GLFWvidmode* mode = glfwGetVideoMode(glfwGetPrimaryMonitor())) {
    width = std::min(width, mode->width * 4 / 5);
    height = std::min(width * 5 / 8, mode->height * 4 / 5);
  }
  // anti-aliased; software OpenGL (Mesa llvmpipe, as under Xvfb) gets a window without it and
  // no shadows, which cost it three quarters of its frame rate
  bool software = false;
  for (int attempt = 0; attempt < 2 && !v.window; ++attempt) {
    glfwWindowHint(GLFW_SAMPLES, software ? 0 : 4);
    glfwWindowHint(GLFW_VISIBLE, GLFW_FALSE);
    v.window = glfwCreateWindow(width, height, options.title.c_str(), nullptr, nullptr);
    if (!v.window) return fail("--view: cannot open a window (" + g_glfw_error + ")");
    glfwMakeContextCurrent(v.window);
    const char* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    const std::string name = renderer ? renderer : "";
    if (!software && (name.find("llvmpipe") != std::string::npos || name.find("softpipe") != std::string::npos ||
                      name.find("swrast") != std::string::npos || name.find("Software") != std::string::npos)) {
      software = true;
      glfwDestroyWindow(v.window);
      v.window = nullptr;
    }
  }
  glfwSwapInterval(0);  // paced by run()

  // MuJoCo's renderer; an OpenGL it cannot use is reported, not fatal
  mjv_makeScene(v.m, &v.scn, 2000);
  v.scene_made = true;
  void (*previous)(const char*) = mju_user_error;
  mju_user_error = throw_mujoco_error;
  try {
    mjr_makeContext(v.m, &v.con, mjFONTSCALE_150);
  } catch (const std::exception& e) {
    mju_user_error = previous;
    return fail(std::string("--view: MuJoCo cannot render with this OpenGL: ") + e.what());
  }
  mju_user_error = previous;

  if (software) v.scn.flags[mjRND_SHADOW] = 0;
  glfwSetWindowUserPointer(v.window, &v);
  glfwSetMouseButtonCallback(v.window, on_button);
  glfwSetCursorPosCallback(v.window, on_cursor);
  glfwSetScrollCallback(v.window, on_scroll);

  Snapshot s;
  bool simulated = false;
  double time = 0;
  v.update(s, simulated, time);
  v.aim_camera();
  glfwShowWindow(v.window);
  return viewer;
}

Viewer::~Viewer() = default;

bool Viewer::run(const std::function<bool()>& keep_going) {
  Impl& v = *impl_;
  const double fps = v.options.max_fps > 1 ? v.options.max_fps : 60;
  const auto frame = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / fps));
  auto next = Clock::now();
  while (true) {
    glfwPollEvents();
    if (glfwWindowShouldClose(v.window)) return true;
    if (keep_going && !keep_going()) return false;
    v.draw();
    glfwSwapBuffers(v.window);
    // wait for the next frame, handling input meanwhile
    next += frame;
    const auto now = Clock::now();
    if (next < now) next = now;
    while (Clock::now() < next) {
      const double wait = std::chrono::duration<double>(next - Clock::now()).count();
      if (wait > 0) glfwWaitEventsTimeout(wait);
      if (glfwWindowShouldClose(v.window)) return true;
    }
  }
}

}  // namespace kme::server
