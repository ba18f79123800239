// body_scene.cpp - the 3D view's scene: poses, ghost, decor, camera, picking.
#include "body_scene.hpp"

#include <algorithm>
#include <cmath>

#include "kme/body/geometry.hpp"
#include "kme/body/scene.hpp"

namespace kme::editor {

namespace {

constexpr double kTiltShown = 0.25;  // rad: a live torso tilted more than this is drawn tilted (fallen)
constexpr double kGhostDistance = 0.004;  // m: a live body nearer than this to the edited one is not drawn
constexpr double kGhostAngle = 0.04;      // rad: ... and turned less than this
constexpr double kZoomStep = 0.85;        // the distance to the lookat after a notch of the wheel up
constexpr double kNearest = 0.05, kFarthest = 20;  // m: how near and far the camera may zoom

bool has_ground_plane(const mjModel* m) {
  for (int g = 0; g < m->ngeom; ++g)
    if (m->geom_bodyid[g] == 0 && m->geom_type[g] == mjGEOM_PLANE) return true;
  return false;
}

body::Vec3 cross(const double a[3], const double b[3]) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}


double heading(const body::Mat3& r) { return std::atan2(r[3], r[0]); }  // of the x axis, about z

// turn the state's free root about z by `turn` around the point (px, py), then shift it by (dx, dy)
void move_placement(body::BodyState& s, double px, double py, double turn, double dx, double dy) {
  const int root = s.body().root_body();
  const body::Vec3 r = s.body_position(root);
  const body::Quat q = s.body_quaternion(root);
  const double c = std::cos(turn), sn = std::sin(turn);
  const double rx = r[0] - px, ry = r[1] - py;
  const mjtNum qz[4] = {std::cos(turn / 2), 0, 0, std::sin(turn / 2)};
  const mjtNum qq[4] = {q[0], q[1], q[2], q[3]};
  mjtNum out[4];
  mju_mulQuat(out, qz, qq);
  s.set_root({px + c * rx - sn * ry + dx, py + sn * rx + c * ry + dy, r[2]}, {out[0], out[1], out[2], out[3]});
}


}  // namespace

std::unique_ptr<BodyScene> BodyScene::create(const RobotDescription& robot, std::string* error) {
  auto model = body::BodyModel::load(robot, error);
  if (!model) return nullptr;
  return std::unique_ptr<BodyScene>(new BodyScene(std::move(model)));
}

BodyScene::BodyScene(body::BodyModelPtr model) : model_(std::move(model)), edited_(model_), live_(model_) {
  const mjModel* m = model_->model();
  mjv_defaultCamera(&camera_);
  mjv_defaultOption(&options_);
  mjv_defaultScene(&scene_);
  // the robot twice (pose and ghost), a ground of our own where the model has none, the decor
  mjv_makeScene(m, &scene_, 2 * m->ngeom + 300);
  // no mirror image of the robot in a shiny floor: it confuses the picture (and costs a second pass)
  scene_.flags[mjRND_REFLECTION] = 0;
  setPose(model_->robot().rest_pose());
  setPreset(Preset::front);
}

BodyScene::~BodyScene() { mjv_freeScene(&scene_); }


bool BodyScene::anchorTo(body::BodyState& state, int foot) const {
  if (foot < 0 || model_->root_qpos() < 0 || static_cast<std::size_t>(foot) >= places_.size()) return false;
  const FootPlace& place = places_[static_cast<std::size_t>(foot)];
  if (!place.carries) return false;
  const int b = model_->feet()[static_cast<std::size_t>(foot)].body;
  const body::Vec3 p = state.body_position(b);
  const double turn = place.yaw - heading(state.body_rotation(b));
  move_placement(state, p[0], p[1], turn, place.x - p[0], place.y - p[1]);
  return true;
}

void BodyScene::resetPlacement() {
  places_.clear();
  anchor_ = -1;
  setPose(edited_.pose(), lying_ ? std::optional<std::array<double, 2>>(lying_angles_) : std::nullopt);
}

void BodyScene::lie(body::BodyState& state, double roll, double pitch, double x, double y) {
  // the root turned by pitch (about y) after roll (about x), then laid on the ground at (x, y)
  mjtNum qx[4] = {std::cos(roll / 2), std::sin(roll / 2), 0, 0};
  mjtNum qy[4] = {std::cos(pitch / 2), 0, std::sin(pitch / 2), 0};
  mjtNum q[4];
  mju_mulQuat(q, qy, qx);
  state.set_root({0, 0, 0}, {q[0], q[1], q[2], q[3]});
  const double lowest = body::lowest_robot_z(state.model(), state.data());
  if (std::isfinite(lowest)) state.set_root({x, y, -lowest}, {q[0], q[1], q[2], q[3]});
}

void BodyScene::setPose(std::span<const double> values, std::optional<std::array<double, 2>> lying) {
  lying_ = lying.has_value() && model_->root_qpos() >= 0;
  if (lying_) {
    lying_angles_ = *lying;
    // lying as the robot would (a simulation found it so, or the motion starts lying): no feet
    // carry it, so no support polygon and no margin; the feet's places are kept for the next pose
    edited_.set_pose(values);
    const body::Vec3 at = edited_.body_position(model_->root_body());
    lie(edited_, (*lying)[0], (*lying)[1], at[0], at[1]);
    balance_ = body::Balance{};
    balance_.margin = -INFINITY;
    compareLive();
    return;
  }
  if (model_->root_qpos() >= 0) edited_.set_root({0, 0, 0}, {1, 0, 0, 0});  // as the IK's start
  edited_.set_pose(values);
  body::rest_on_ground(edited_);
  balance_ = model_->feet().empty() ? body::Balance{} : body::balance(edited_);
  // a foot that carried the last pose and carries this one stays where it was
  const auto& feet = balance_.support.feet;
  places_.resize(model_->feet().size());
  int by = -1;
  auto carries = [&](int f) { return std::find(feet.begin(), feet.end(), f) != feet.end(); };
  if (anchor_ >= 0 && carries(anchor_) && places_[static_cast<std::size_t>(anchor_)].carries) by = anchor_;
  for (int f : feet)
    if (by < 0 && places_[static_cast<std::size_t>(f)].carries) by = f;
  if (by >= 0 && anchorTo(edited_, by)) balance_ = body::balance(edited_);
  anchor_ = by >= 0 ? by : (feet.empty() ? -1 : feet.front());
  // the places for the next pose: the feet that carry this one
  for (std::size_t f = 0; f < places_.size(); ++f) {
    places_[f].carries = carries(static_cast<int>(f)) && model_->root_qpos() >= 0;
    if (!places_[f].carries) continue;
    const int b = model_->feet()[f].body;
    const body::Vec3 p = edited_.body_position(b);
    places_[f] = {true, p[0], p[1], heading(edited_.body_rotation(b))};
  }
  compareLive();
}

void BodyScene::setLive(std::span<const double> values, std::optional<std::array<double, 2>> torso_roll_pitch) {
  live_shown_ = true;
  if (model_->root_qpos() >= 0) live_.set_root({0, 0, 0}, {1, 0, 0, 0});
  live_.set_pose(values);
  const bool tilted = torso_roll_pitch && std::hypot((*torso_roll_pitch)[0], (*torso_roll_pitch)[1]) > kTiltShown;
  if (!tilted || model_->root_qpos() < 0) {
    body::rest_on_ground(live_);
    // standing: on the foot the edited pose keeps in place, where it is (the same pose coincides)
    const auto feet = body::support_polygon(live_).feet;
    if (std::find(feet.begin(), feet.end(), anchor_) != feet.end()) anchorTo(live_, anchor_);
    compareLive();
    return;
  }
  // lying where the edited robot is
  const body::Vec3 at = edited_.body_position(model_->root_body());
  lie(live_, (*torso_roll_pitch)[0], (*torso_roll_pitch)[1], at[0], at[1]);
  compareLive();
}

void BodyScene::clearLive() {
  live_shown_ = false;
  live_differs_ = false;
}

void BodyScene::compareLive() {
  live_differs_ = false;
  if (!live_shown_) return;
  const mjModel* m = model_->model();
  const mjData* a = edited_.data();
  const mjData* b = live_.data();
  differs_.assign(static_cast<std::size_t>(m->nbody), false);
  for (int k = 1; k < m->nbody; ++k) {
    double dp = 0;
    for (int c = 0; c < 3; ++c) dp += (a->xpos[3 * k + c] - b->xpos[3 * k + c]) * (a->xpos[3 * k + c] - b->xpos[3 * k + c]);
    double dot = 0;
    for (int c = 0; c < 4; ++c) dot += a->xquat[4 * k + c] * b->xquat[4 * k + c];
    const double angle = 2 * std::acos(std::min(1.0, std::fabs(dot)));
    const bool d = std::sqrt(dp) > kGhostDistance || angle > kGhostAngle;
    differs_[static_cast<std::size_t>(k)] = d;
    live_differs_ = live_differs_ || d;
  }
}

void BodyScene::setPreset(Preset preset, double aspect, double top) {
  const mjModel* m = model_->model();
  const mjData* d = edited_.data();
  // look at the middle of the robot, from far enough to see all of it
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (int g = 0; g < m->ngeom; ++g) {
    if (m->geom_bodyid[g] == 0) continue;
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], d->geom_xpos[3 * g + k] - m->geom_rbound[g]);
      hi[k] = std::max(hi[k], d->geom_xpos[3 * g + k] + m->geom_rbound[g]);
    }
  }
  if (!std::isfinite(lo[0])) lo[0] = lo[1] = lo[2] = hi[0] = hi[1] = hi[2] = 0;
  camera_.type = mjCAMERA_FREE;
  for (int k = 0; k < 3; ++k) camera_.lookat[k] = 0.5 * (lo[k] + hi[k]);
  // far enough for the robot's box to fit the view: its height the vertical field of view and its
  // width (what the camera sees across) the horizontal one, with a little room around
  const double half_x = 0.5 * (hi[0] - lo[0]), half_y = 0.5 * (hi[1] - lo[1]), half_z = 0.5 * (hi[2] - lo[2]);
  const double up = preset == Preset::top ? half_x : half_z;
  const double across = preset == Preset::top ? half_y : std::max(half_x, half_y);
  const double depth = preset == Preset::top ? half_z : std::min(half_x, half_y);
  const double t = std::tan(0.5 * m->vis.global.fovy * mjPI / 180);
  top = std::clamp(top, 0.0, 0.5);
  camera_.distance = std::max(0.3, 1.15 * std::max(up / (t * (1 - top)), across / (t * std::max(0.1, aspect))) + depth);
  switch (preset) {
    case Preset::front:  // in front of the robot (it faces +x): its left side on the screen's right
      camera_.azimuth = 180;
      camera_.elevation = -8;
      break;
    case Preset::side:  // from its left
      camera_.azimuth = -90;
      camera_.elevation = -8;
      break;
    case Preset::top:  // from above, its front towards the bottom of the screen
      camera_.azimuth = 180;
      camera_.elevation = -89;
      break;
    case Preset::three_quarter:
      camera_.azimuth = 150;
      camera_.elevation = -15;
      break;
  }
  // the band at the top kept clear: the lookat moves up the screen (MuJoCo's camera up vector) by
  // that share of the half-height seen there, so the robot is in the middle of the rest
  const double az = camera_.azimuth * mjPI / 180, el = camera_.elevation * mjPI / 180;
  const double screen_up[3] = {-std::sin(el) * std::cos(az), -std::sin(el) * std::sin(az), std::cos(el)};
  for (int k = 0; k < 3; ++k) camera_.lookat[k] += screen_up[k] * top * t * camera_.distance;
}

void BodyScene::rotate(double dx, double dy) { mjv_moveCamera(model_->model(), mjMOUSE_ROTATE_V, dx, dy, &scene_, &camera_); }
void BodyScene::pan(double dx, double dy) { mjv_moveCamera(model_->model(), mjMOUSE_MOVE_V, dx, dy, &scene_, &camera_); }

void BodyScene::zoomAt(double relx, double rely, double aspect, double steps) {
  const mjModel* m = model_->model();
  mjData* d = const_cast<mjData*>(edited_.data());
  // the scene's camera as the camera is now (a zoom since the last picture moved it)
  mjv_updateCamera(m, d, &camera_, &scene_);
  const body::Vec3 lookat{camera_.lookat[0], camera_.lookat[1], camera_.lookat[2]};
  const Pick picked = pick(relx, rely, aspect);
  const body::Vec3 target = picked.body > 0 ? picked.point : onViewPlane(relx, rely, aspect, lookat);
  // the camera moves along the ray through the cursor: the lookat goes the same share of the way
  // toward the target as the distance shrinks (or away from it as the distance grows)
  const double before = camera_.distance;
  const double after = std::clamp(before * std::pow(kZoomStep, steps), kNearest, kFarthest);
  const double share = 1 - after / before;
  for (int k = 0; k < 3; ++k) camera_.lookat[k] += share * (target[static_cast<std::size_t>(k)] - lookat[static_cast<std::size_t>(k)]);
  camera_.distance = after;
  mjv_updateCamera(m, d, &camera_, &scene_);
}

void BodyScene::update() {
  const mjModel* m = model_->model();
  // the edited pose, solid, with the world (its floor)
  mjv_updateScene(m, const_cast<mjData*>(edited_.data()), &options_, nullptr, &camera_, mjCAT_ALL, &scene_);
  // the chosen chain stands out
  if (highlight_ >= 0) {
    for (int i = 0; i < scene_.ngeom; ++i) {
      mjvGeom& g = scene_.geoms[i];
      if (g.objtype != mjOBJ_GEOM || g.objid < 0) continue;
      if (model_->chain_of_body(m->geom_bodyid[g.objid]) != highlight_) continue;
      g.rgba[0] = 0.55f * g.rgba[0] + 0.45f * 1.0f;
      g.rgba[1] = 0.55f * g.rgba[1] + 0.45f * 0.7f;
      g.rgba[2] = 0.55f * g.rgba[2] + 0.45f * 0.15f;
      g.emission = kHighlightEmission[0];
    }
  }
  // colliding bodies are red
  if (!alert_.empty()) {
    for (int i = 0; i < scene_.ngeom; ++i) {
      mjvGeom& g = scene_.geoms[i];
      if (g.objtype != mjOBJ_GEOM || g.objid < 0) continue;
      if (std::find(alert_.begin(), alert_.end(), m->geom_bodyid[g.objid]) == alert_.end()) continue;
      for (int k = 0; k < 4; ++k) g.rgba[k] = kAlertColour[static_cast<std::size_t>(k)];
    }
  }
  // a ground where the model has none
  if (!has_ground_plane(m) && scene_.ngeom < scene_.maxgeom) {
    mjvGeom* g = scene_.geoms + scene_.ngeom++;
    const mjtNum size[3] = {2, 2, 0.1};
    const mjtNum pos[3] = {0, 0, balance_.supported() ? balance_.support.ground_z : 0};
    const float rgba[4] = {0.25f, 0.32f, 0.25f, 1};
    mjv_initGeom(g, mjGEOM_PLANE, size, pos, nullptr, rgba);
    g->category = mjCAT_DECOR;
  }
  // the live robot: a ghost of its bodies where they are not where the edited pose has them (a
  // ghost over the solid robot would only tint it)
  ghost_begin_ = ghost_end_ = scene_.ngeom;
  if (live_shown_) {
    const mjData* b = live_.data();
    mjv_addGeoms(m, const_cast<mjData*>(b), &options_, nullptr, mjCAT_DYNAMIC, &scene_);
    int kept = ghost_begin_;
    for (int i = ghost_begin_; i < scene_.ngeom; ++i) {
      mjvGeom g = scene_.geoms[i];
      const int bodyid = g.objtype == mjOBJ_GEOM && g.objid >= 0 ? m->geom_bodyid[g.objid] : -1;
      if (bodyid > 0 && !differs_[static_cast<std::size_t>(bodyid)]) continue;
      std::copy(kGhostColour.begin(), kGhostColour.end(), g.rgba);
      g.reflectance = 0;
      g.emission = 0.2f;
      scene_.geoms[kept++] = g;
    }
    scene_.ngeom = ghost_end_ = kept;
  }
  lightHover();
  // the centre of mass over the support polygon, coloured by the margin
  if (!model_->feet().empty()) body::add_balance_overlay(&scene_, balance_);
}

// the body under the mouse lit and tinted cyan: of the edited pose, or of the ghost while
// picking the live robot (the edited one where the ghost has none: the live body is there)
void BodyScene::lightHover() {
  if (hover_ <= 0) return;
  const mjModel* m = model_->model();
  auto light = [&](int from, int to) {
    int lit = 0;
    for (int i = from; i < to; ++i) {
      mjvGeom& g = scene_.geoms[i];
      if (g.objtype != mjOBJ_GEOM || g.objid < 0 || m->geom_bodyid[g.objid] != hover_) continue;
      for (std::size_t k = 0; k < 3; ++k) g.rgba[k] = (1 - kHoverShare) * g.rgba[k] + kHoverShare * kHoverTint[k];
      g.emission = kHoverEmission;
      ++lit;
    }
    return lit;
  };
  if (!(pick_live_ && live_shown_ && light(ghost_begin_, ghost_end_) > 0)) light(0, ghost_begin_);
}

BodyScene::Pick BodyScene::pick(double relx, double rely, double aspect) const {
  Pick p;
  mjtNum point[3] = {0, 0, 0};
  int geom = -1, skin = -1;
  const mjData* d = pick_live_ && live_shown_ ? live_.data() : edited_.data();
  const int body = mjv_select(model_->model(), d, &options_, aspect, relx, rely, &scene_, point, &geom, &skin);
  if (body <= 0) return p;
  p.body = body;
  p.point = {point[0], point[1], point[2]};
  return p;
}

void BodyScene::ray(double relx, double rely, double aspect, body::Vec3& origin, body::Vec3& direction) const {
  mjtNum head[3], forward[3], up[3];
  mjv_cameraInModel(head, forward, up, &scene_);
  const mjvGLCamera& c = scene_.camera[0];
  const double halfwidth = 0.5 * aspect * (c.frustum_top - c.frustum_bottom);
  const double x = c.frustum_center + (2 * relx - 1) * halfwidth;
  const double y = c.frustum_bottom + rely * (c.frustum_top - c.frustum_bottom);
  const body::Vec3 right = cross(forward, up);
  double len = 0;
  for (int k = 0; k < 3; ++k) {
    direction[k] = c.frustum_near * forward[k] + x * right[k] + y * up[k];
    len += direction[k] * direction[k];
  }
  len = std::sqrt(len);
  for (int k = 0; k < 3; ++k) {
    direction[k] /= len;
    origin[k] = head[k];
  }
}

body::Vec3 BodyScene::onViewPlane(double relx, double rely, double aspect, const body::Vec3& point) const {
  body::Vec3 o, dir;
  ray(relx, rely, aspect, o, dir);
  mjtNum head[3], forward[3], up[3];
  mjv_cameraInModel(head, forward, up, &scene_);
  const double denom = dir[0] * forward[0] + dir[1] * forward[1] + dir[2] * forward[2];
  if (std::fabs(denom) < 1e-9) return point;
  const double t = ((point[0] - o[0]) * forward[0] + (point[1] - o[1]) * forward[1] + (point[2] - o[2]) * forward[2]) / denom;
  return {o[0] + t * dir[0], o[1] + t * dir[1], o[2] + t * dir[2]};
}

}  // namespace kme::editor
