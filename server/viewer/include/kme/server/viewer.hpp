// kme-server --view: a window in which MuJoCo's renderer draws the robot a ControlLoop drives,
// live. It reads the loop only through its thread-safe accessors and has its own mjModel/mjData,
// loaded from the robot description's model file:
//  - sim backend: the simulator's whole qpos (ControlLoop::copy_sim_state) each frame, i.e. what
//    the physics does (falls included);
//  - ideal backend (no physics): the model posed kinematically from the measured joint angles of
//    the snapshot, joints the description lacks at the model's rest keyframe, the lower foot
//    put on the floor.
// Mouse: left drag rotates, right drag moves, scroll (or middle drag) zooms; shift + drag works
// in the horizontal plane. A text overlay shows robot, backend, time, state and frame rate.
//
// Threads: GLFW wants the main thread; open(), run() and the destructor must all be called there.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "kme/runtime/control_loop.hpp"

namespace kme::server {

struct ViewerOptions {
  std::string backend;            // for the overlay ("sim", "ideal")
  std::string title = "kme-server";
  double max_fps = 60;            // frames are paced to at most this rate
};

class Viewer {
 public:
  // opens the window; nullptr and one line (no "kme-server: " prefix) when it cannot: no display
  // ("--view needs a display (DISPLAY is not set)"), GLFW or OpenGL failing, or a robot without a
  // physics model. The loop must outlive the viewer.
  static std::unique_ptr<Viewer> open(const ControlLoop& loop, const ViewerOptions& options,
                                      std::string* error);
  ~Viewer();
  Viewer(const Viewer&) = delete;
  Viewer& operator=(const Viewer&) = delete;

  // renders until the user closes the window (returns true) or keep_going() returns false
  // (checked at least once a frame; returns false). The window stays open until destruction.
  bool run(const std::function<bool()>& keep_going);

  struct Impl;

 private:
  Viewer() = default;
  std::unique_ptr<Impl> impl_;
};

}  // namespace kme::server
