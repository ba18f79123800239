// What the editor's 3D view draws, without Qt or OpenGL: the robot's body model (kme::body) in the
// edited pose, the live robot as a ghost, the ground, the centre of mass projected on it and the
// support polygon coloured by the stability margin; a camera with presets, picking a body under
// the mouse and the ray through a pixel (for dragging). BodyView renders it with MuJoCo's
// renderer; the tests use it alone (mjv_ functions need no OpenGL).
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "kme/body/balance.hpp"
#include "kme/body/state.hpp"

namespace kme::editor {

class BodyScene {
 public:
  // nullptr and why when the robot has no model (<model>) or it does not load
  static std::unique_ptr<BodyScene> create(const RobotDescription& robot, std::string* error);
  ~BodyScene();
  BodyScene(const BodyScene&) = delete;
  BodyScene& operator=(const BodyScene&) = delete;

  const body::BodyModelPtr& model() const { return model_; }
  const body::BodyState& edited() const { return edited_; }
  const body::Balance& balance() const { return balance_; }

  // the edited pose (description values, wire order), standing on its soles. From one pose to the
  // next a foot that carries in both stays where it was on the ground (its place and heading), so
  // the robot does not slide under a drag that keeps its feet; resetPlacement() recentres it
  // Given `lying` (the torso's roll and pitch, rad: as a simulation found the robot in this pose,
  // or as a lying start lays it), it lies so on the ground instead, where it is, with no support
  // polygon (balance().margin is -infinity, lyingShown() true)
  void setPose(std::span<const double> values, std::optional<std::array<double, 2>> lying = {});
  bool lyingShown() const { return lying_; }
  void resetPlacement();
  // the live robot (its measured joints; NaN keeps the reference pose's), standing on its soles or,
  // given the torso's roll and pitch (the IMU's angle.x / angle.y), tilted so and lying on the ground
  void setLive(std::span<const double> values, std::optional<std::array<double, 2>> torso_roll_pitch = {});
  void clearLive();
  bool hasLive() const { return live_shown_; }
  // some body of the live robot is elsewhere than in the edited pose (then the ghost shows it)
  bool liveDiffers() const { return live_differs_; }
  const body::BodyState& live() const { return live_; }

  // the bodies of a chain drawn highlighted (-1: none)
  void setHighlightChain(int chain) { highlight_ = chain; }
  int highlightChain() const { return highlight_; }
  // the body under the mouse, the one a drag would grab, drawn lit (-1: none); of the live robot's
  // ghost while picking the live robot
  void setHoverBody(int body) { hover_ = body; }
  int hoverBody() const { return hover_; }
  // (cyan, opaque: not the amber of the chain chosen, nor the translucent blue of the ghost)
  static constexpr float kHoverEmission = 0.3f;
  static constexpr float kHoverShare = 0.65f;  // of the tint in the body's colour
  static constexpr std::array<float, 3> kHoverTint{0.05f, 0.75f, 1.0f};
  // bodies drawn red: those that collide in the edited pose (kme check's self-collision)
  void setAlertBodies(std::vector<int> bodies) { alert_ = std::move(bodies); }
  const std::vector<int>& alertBodies() const { return alert_; }
  static constexpr std::array<float, 4> kAlertColour{0.92f, 0.12f, 0.08f, 1.0f};

  // ---- camera ----
  enum class Preset { front, side, top, three_quarter };
  // aspect: the view's width / height, so the whole robot fits across too; top: the share of the
  // view's height at its top kept clear of the robot (for the info lines drawn over the picture)
  void setPreset(Preset preset, double aspect = 1.0, double top = 0.0);
  // mouse moves as fractions of the view's height (MuJoCo's mjv_moveCamera)
  void rotate(double dx, double dy);
  void pan(double dx, double dy);
  // the wheel: `steps` notches (> 0: closer, the wheel turned up) toward the point under (relx, rely):
  // the robot's body there, else the point on the plane through the lookat facing the camera; the
  // lookat moves toward it as the distance shrinks, so it stays under the cursor (Blender's zoom to
  // the mouse position; MuJoCo's own zoom goes toward the lookat)
  void zoomAt(double relx, double rely, double aspect, double steps);
  const mjvCamera& camera() const { return camera_; }

  // ---- the scene for mjr_render: the edited pose, then the ghost, then the balance decor ----
  void update();
  mjvScene* scene() { return &scene_; }
  const mjvScene* scene() const { return &scene_; }
  const mjvOption& options() const { return options_; }
  // geoms of the scene that belong to the ghost: [ghostBegin, ghostEnd); only bodies of the live
  // robot that are elsewhere than the edited pose has them (> 4 mm or 0.04 rad) have one
  int ghostBegin() const { return ghost_begin_; }
  int ghostEnd() const { return ghost_end_; }

  // ---- picking (after update(); relx, rely from the bottom left, 0..1; aspect = width / height) ----
  struct Pick {
    int body = -1;           // the model's body, -1: none (the ground, or nothing)
    body::Vec3 point{};      // where the ray met it (world)
  };
  Pick pick(double relx, double rely, double aspect) const;
  // pick the live robot's bodies instead of the edited pose's (the hand on the simulator)
  void setPickLive(bool live) { pick_live_ = live; }
  // the ray through a pixel: origin and unit direction (world)
  void ray(double relx, double rely, double aspect, body::Vec3& origin, body::Vec3& direction) const;
  // where the ray through a pixel meets the plane through `point` facing the camera
  body::Vec3 onViewPlane(double relx, double rely, double aspect, const body::Vec3& point) const;

  static constexpr std::array<float, 4> kGhostColour{0.25f, 0.55f, 1.0f, 0.35f};
  static constexpr std::array<float, 4> kHighlightEmission{0.45f, 0.35f, 0.0f, 0.0f};

 private:
  BodyScene(body::BodyModelPtr model);
  body::BodyModelPtr model_;
  body::BodyState edited_, live_;
  body::Balance balance_;
  // where each foot that carried the last pose shown is on the ground (xy, heading); a foot that
  // carries the next one too keeps that place (the one that held it before first)
  struct FootPlace {
    bool carries = false;
    double x = 0, y = 0, yaw = 0;
  };
  std::vector<FootPlace> places_;
  int anchor_ = -1;  // the foot (index into feet()) the edited pose was placed by
  bool anchorTo(body::BodyState& state, int foot) const;
  // the root turned by roll (about x), then pitch (about y), its lowest point on the ground at (x, y)
  static void lie(body::BodyState& state, double roll, double pitch, double x, double y);
  bool lying_ = false;
  std::array<double, 2> lying_angles_{};
  bool live_shown_ = false, live_differs_ = false;
  std::vector<bool> differs_;  // per body: the live one is elsewhere
  void compareLive();
  int highlight_ = -1, hover_ = -1;
  std::vector<int> alert_;
  void lightHover();
  bool pick_live_ = false;
  mjvCamera camera_;
  mjvOption options_;
  mjvScene scene_;
  int ghost_begin_ = 0, ghost_end_ = 0;
};

}  // namespace kme::editor
