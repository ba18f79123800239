// cartesian_drag.cpp - IK drags and typed targets in the 3D view, as undo steps or a hand.
#include "cartesian_drag.hpp"

#include <algorithm>
#include <cmath>

#include <QTimer>
#include <QUndoStack>

#include "body_scene.hpp"
#include "kme/body/geometry.hpp"
#include "kme/body/motion_balance.hpp"
#include "document.hpp"
#include "robot_link.hpp"
#include "undo_commands.hpp"

namespace kme::editor {

namespace {

constexpr double kReached = 0.001;  // m: a target nearer than this counts as reached
constexpr double kUnmoved = 1e-9;   // rad: a joint the solve changed by less than this did not move
constexpr double kOnFloor = 0.005;  // m above the floor that still counts as touching (balance.hpp's)
constexpr double kIntoFloor = 0.001;  // m below the floor a lying drag may push a body

body::Quat conjugate(const body::Quat& q) { return {q[0], -q[1], -q[2], -q[3]}; }

body::Quat multiply(const body::Quat& a, const body::Quat& b) {
  mjtNum qa[4] = {a[0], a[1], a[2], a[3]}, qb[4] = {b[0], b[1], b[2], b[3]}, r[4];
  mju_mulQuat(r, qa, qb);
  return {r[0], r[1], r[2], r[3]};
}

// R^T (p - o) with R of quaternion q
body::Vec3 into_frame(const body::Vec3& p, const body::Vec3& o, const body::Quat& q) {
  const mjtNum v[3] = {p[0] - o[0], p[1] - o[1], p[2] - o[2]};
  const mjtNum qc[4] = {q[0], -q[1], -q[2], -q[3]};
  mjtNum r[3];
  mju_rotVecQuat(r, v, qc);
  return {r[0], r[1], r[2]};
}

}  // namespace

// ---- the undo step --------------------------------------------------------------------------

// ---- the drag -------------------------------------------------------------------------------

CartesianDrag::CartesianDrag(Document* document, RobotLink* link, QObject* parent)
    : QObject(parent), document_(document), link_(link), pending_(new QTimer(this)) {
  pending_->setSingleShot(true);
  pending_->setInterval(0);
  connect(pending_, &QTimer::timeout, this, &CartesianDrag::solveNow);
}

CartesianDrag::~CartesianDrag() = default;

void CartesianDrag::setScene(BodyScene* scene) {
  if (active()) finish();
  scene_ = scene;
  if (!scene_) {
    solver_.reset();
    model_.reset();
    return;
  }
  if (model_ != scene_->model()) {
    model_ = scene_->model();
    solver_ = std::make_unique<body::IkSolver>(model_);
  }
}

std::vector<bool> CartesianDrag::lockedJoints() const {
  const RobotDescription& robot = model_->robot();
  std::vector<bool> locked(robot.size(), false);
  for (int c : lockedChains)
    if (c >= 0 && c < static_cast<int>(robot.chains.size()))
      for (int j : robot.chains[static_cast<std::size_t>(c)].joints) locked[static_cast<std::size_t>(j)] = true;
  // connected: a limp joint is the hand's, not the IK's
  if (link_ && link_->isConnected() && link_->stiffness().size() == robot.size())
    for (std::size_t j = 0; j < robot.size(); ++j)
      if (link_->stiffness()[j] == 0) locked[j] = true;
  return locked;
}

body::IkOptions CartesianDrag::optionsFor(int body) const {
  body::IkOptions o;
  if (!model_) return o;
  const RobotDescription& robot = model_->robot();
  const int chain = model_->chain_of_body(body);
  bool isFoot = false;
  for (const auto& f : model_->feet()) isFoot = isFoot || f.body == body;
  if (handMode) {
    // only the grabbed chain moves; the root and the rest stay as the robot has them
    o.locked.assign(robot.size(), true);
    if (chain >= 0)
      for (int j : robot.chains[static_cast<std::size_t>(chain)].joints) o.locked[static_cast<std::size_t>(j)] = false;
    return o;
  }
  o.keep_feet = keepFeet || keepCom;
  o.keep_com = keepCom;
  o.locked = lockedJoints();
  if (isFoot) o.free_feet.push_back(body);
  // mirror mode: the dragged chain's joints lead their mirror partners
  std::vector<bool> tied(robot.size(), false);
  if (mirror && chain >= 0) {
    for (int j : robot.chains[static_cast<std::size_t>(chain)].joints) {
      const int p = robot.mirror_index.size() > static_cast<std::size_t>(j) ? robot.mirror_index[static_cast<std::size_t>(j)] : -1;
      if (p < 0 || p == j) continue;
      o.ties.push_back({j, p, robot.joints[static_cast<std::size_t>(j)].mirror_sign});
      tied[static_cast<std::size_t>(j)] = tied[static_cast<std::size_t>(p)] = true;
    }
    // the mirrored foot follows: it cannot stay
    if (isFoot)
      for (const auto& f : model_->feet()) o.free_feet.push_back(f.body);
  }
  // the couplings the user switched on (the mirror mode's ties win where both tie a joint)
  const Couplings& couplings = document_->couplings();
  for (std::size_t k = 0; k < couplings.pairs().size(); ++k) {
    const CouplingState& s = couplings.state(k);
    if (s.kind == CouplingKind::none) continue;
    const JointPair& pair = couplings.pairs()[k];
    const int dominant = s.left_dominant ? pair.left : pair.right;
    const int follower = s.left_dominant ? pair.right : pair.left;
    if (dominant < 0 || follower < 0 || tied[static_cast<std::size_t>(dominant)] || tied[static_cast<std::size_t>(follower)])
      continue;
    o.ties.push_back({dominant, follower, s.kind == CouplingKind::mirrored ? -1 : 1});
  }
  if (lyingNow()) {
    // lying: the torso stays as it lies (its root does not float), so neither feet nor CoM apply;
    // the chains on the floor stay, but the dragged one and the chains tied to it
    o.keep_feet = o.keep_com = false;
    o.free_feet.clear();
    const auto chain_of_joint = [&](int j) { return robot.chain_index(robot.joints[static_cast<std::size_t>(j)].chain); };
    std::vector<bool> involved(robot.chains.size(), false);
    if (chain >= 0) involved[static_cast<std::size_t>(chain)] = true;
    for (bool grew = true; grew;) {
      grew = false;
      for (const body::SharedMotor& t : o.ties) {
        const int a = chain_of_joint(t.dominant), b = chain_of_joint(t.follower);
        if (a < 0 || b < 0 || involved[static_cast<std::size_t>(a)] == involved[static_cast<std::size_t>(b)]) continue;
        involved[static_cast<std::size_t>(a)] = involved[static_cast<std::size_t>(b)] = true;
        grew = true;
      }
    }
    for (int c : chainsOnFloor())
      if (!involved[static_cast<std::size_t>(c)])
        for (int j : robot.chains[static_cast<std::size_t>(c)].joints) o.locked[static_cast<std::size_t>(j)] = true;
  }
  return o;
}

bool CartesianDrag::lyingNow() const { return !handMode && scene_ && scene_->lyingShown(); }

std::vector<int> CartesianDrag::chainsOnFloor() const {
  std::vector<int> chains;
  if (!scene_) return chains;
  const mjModel* m = model_->model();
  const body::BodyState& st = scene_->edited();
  for (int g = 0; g < m->ngeom; ++g) {
    const int b = m->geom_bodyid[g];
    if (b == 0 || body::geom_lowest_z(m, st.data(), g) > kOnFloor) continue;
    const int c = model_->chain_of_body(b);
    if (c >= 0 && std::find(chains.begin(), chains.end(), c) == chains.end()) chains.push_back(c);
  }
  return chains;
}

double CartesianDrag::lowestAsLying(const std::vector<double>& pose) const {
  body::BodyState s(model_);
  s.set_pose(pose);
  s.set_root(*rootPos_, rootQuat_);
  return body::lowest_robot_z(model_->model(), s.data());
}

// A body pushed into the floor would lift the lying robot off the bodies that carry it (the view
// lays each pose on its lowest point): the result goes back along the way from the start until
// nothing is below the floor, and its error is measured again there.
void CartesianDrag::keepAboveFloor(body::IkResult& result, const body::IkTarget& target) {
  atFloor_ = false;
  if (!rootPos_ || start_.size() != result.pose.size() || lowestAsLying(result.pose) >= -kIntoFloor) return;
  atFloor_ = true;
  const auto between = [&](double f) {
    std::vector<double> v = start_;
    for (std::size_t j = 0; j < v.size(); ++j)
      if (std::isfinite(result.pose[j]) && std::isfinite(start_[j])) v[j] = start_[j] + f * (result.pose[j] - start_[j]);
    return v;
  };
  double lo = 0, hi = 1;
  for (int k = 0; k < 16; ++k) {
    const double mid = 0.5 * (lo + hi);
    (lowestAsLying(between(mid)) >= -kIntoFloor ? lo : hi) = mid;
  }
  result.pose = between(lo);
  // how far the grab point is from the target now
  body::BodyState s(model_);
  s.set_pose(result.pose);
  s.set_root(*rootPos_, rootQuat_);
  const body::Vec3 o = s.body_position(target.body);
  const body::Mat3 r = s.body_rotation(target.body);
  const body::Vec3& p = target.point;
  const body::Vec3 at{o[0] + r[0] * p[0] + r[1] * p[1] + r[2] * p[2], o[1] + r[3] * p[0] + r[4] * p[1] + r[5] * p[2],
                      o[2] + r[6] * p[0] + r[7] * p[1] + r[8] * p[2]};
  const body::Vec3 goal = s.from_root(target.position);
  result.error = std::hypot(at[0] - goal[0], at[1] - goal[1], at[2] - goal[2]);
  if (!result.position_errors.empty()) result.position_errors.front() = result.error;
  result.converged = false;
}

void CartesianDrag::begin(int body, const body::Vec3& point) {
  if (!scene_ || !solver_ || body <= 0) return;
  if (handMode && !scene_->hasLive()) {
    emit message(QStringLiteral("Hand: the live robot is not shown (connect to a simulated robot, Live ghost on)"), true);
    return;
  }
  const body::BodyState& st = handMode ? scene_->live() : scene_->edited();
  body_ = body;
  start_ = handMode ? st.pose() : document_->pose();
  const int root = model_->root_body();
  rootPos_ = st.body_position(root);
  rootQuat_ = st.body_quaternion(root);
  local_ = into_frame(point, st.body_position(body), st.body_quaternion(body));
  target_ = into_frame(point, *rootPos_, rootQuat_);
  keepQuat_.reset();
  lying_ = lyingNow();
  atFloor_ = false;
  for (const auto& f : model_->feet())
    if (f.body == body && !lying_) keepQuat_ = multiply(conjugate(rootQuat_), st.body_quaternion(body));  // a foot stays level
  if (!handMode) {
    document_->beginDrag();
    serial_ = document_->dragSerial();
  }
}

void CartesianDrag::move(const body::Vec3& target) {
  if (!active() || !rootPos_) return;
  target_ = into_frame(target, *rootPos_, rootQuat_);
  pending_->start();  // the newest target is solved once the events queued now are handled
}

void CartesianDrag::finish() {
  if (!active()) return;
  if (pending_->isActive()) {
    pending_->stop();
    solveNow();
  }
  if (!handMode) document_->endDrag();
  body_ = -1;
  rootPos_.reset();
}

void CartesianDrag::solveNow() {
  if (!active() || !solver_) return;
  body::IkTarget t;
  t.body = body_;
  t.point = local_;
  t.position = target_;
  t.orientation = keepQuat_;
  last_ = solveTarget(t);
  if (lying_) keepAboveFloor(last_, t);
  const RobotDescription& robot = model_->robot();
  if (handMode) {
    const int chain = model_->chain_of_body(body_);
    std::vector<std::pair<int, double>> held;
    if (chain >= 0)
      for (int j : robot.chains[static_cast<std::size_t>(chain)].joints) held.emplace_back(j, last_.pose[static_cast<std::size_t>(j)]);
    for (const auto& [j, v] : held)
      if (std::find(handJoints_.begin(), handJoints_.end(), j) == handJoints_.end()) handJoints_.push_back(j);
    if (link_) link_->simHand(held);
  } else {
    applyEdit(last_.pose);
  }
  QString text = QStringLiteral("%1: %2")
                     .arg(QString::fromStdString(model_->body_name(body_)))
                     .arg(last_.error <= kReached ? QStringLiteral("on target")
                                                  : QStringLiteral("%1 mm short (out of reach)").arg(1000 * last_.error, 0, 'f', 1));
  if (handMode) text += QStringLiteral(" (hand)");
  else if (atFloor_) text += QStringLiteral(" (stopped at the floor)");
  else if (lying_) text += QStringLiteral(" (lying: the bodies on the floor stay)");
  else if (wholeBody_) text += QStringLiteral(" (whole body)");
  emit solved(text);
}

// The dragged chain first: what a person expects of dragging a hand is the arm moving, not the
// body leaning. Only when that chain (with what is tied to it) cannot reach the target, or the
// centre of mass would leave the feet it stood on, the whole body helps (feet, CoM kept).
body::IkResult CartesianDrag::solveTarget(const body::IkTarget& target) {
  const body::IkOptions whole = optionsFor(target.body);
  wholeBody_ = false;
  if (handMode) return solver_->solve(start_, std::span(&target, 1), whole);
  const RobotDescription& robot = model_->robot();
  const int chain = model_->chain_of_body(target.body);
  if (chain >= 0) {
    std::vector<bool> moves(robot.size(), false);
    for (int j : robot.chains[static_cast<std::size_t>(chain)].joints) moves[static_cast<std::size_t>(j)] = true;
    for (const body::SharedMotor& t : whole.ties)
      if (moves[static_cast<std::size_t>(t.dominant)] || moves[static_cast<std::size_t>(t.follower)])
        moves[static_cast<std::size_t>(t.dominant)] = moves[static_cast<std::size_t>(t.follower)] = true;
    body::IkOptions alone = whole;
    alone.keep_feet = alone.keep_com = false;
    alone.free_feet.clear();
    for (std::size_t j = 0; j < robot.size(); ++j)
      if (!moves[j]) alone.locked[j] = true;
    body::IkResult r = solver_->solve(start_, std::span(&target, 1), alone);
    bool good = r.error <= kReached;
    if (good && keepCom && !lying_ && !model_->feet().empty()) {
      // standing as the result would, the CoM still over the feet it had
      body::BodyState s(model_);
      const double before = body::standing_balance(s, start_).margin;
      const double after = body::standing_balance(s, r.pose).margin;
      good = after >= std::min(before, whole.com_margin) - 1e-4;
    }
    if (good) {
      wholeBody_ = false;
      return r;
    }
  }
  wholeBody_ = true;
  return solver_->solve(start_, std::span(&target, 1), whole);
}

void CartesianDrag::applyEdit(const std::vector<double>& pose) {
  const std::vector<double>& now = document_->pose();
  if (pose.size() != now.size()) return;
  JointValuesCommand::Values before, after;
  const bool started = start_.size() == pose.size();
  for (std::size_t j = 0; j < pose.size(); ++j) {
    if (!std::isfinite(pose[j])) continue;
    // what the solve left alone comes back through the model a few ulps off: it keeps its value
    // exactly, so it is neither edited nor sent to the robot
    const double from = started ? start_[j] : now[j];
    const double value = std::fabs(pose[j] - from) <= kUnmoved ? from : model_->robot().joints[j].clamp(pose[j]);
    if (value == now[j]) continue;
    before.emplace_back(static_cast<int>(j), from);
    after.emplace_back(static_cast<int>(j), value);
  }
  if (after.empty()) return;
  const QString name = QString::fromStdString(model_->body_name(body_ > 0 ? body_ : model_->root_body()));
  document_->undoStack()->push(new JointValuesCommand(document_, JointValuesCommand::Origin::cartesianDrag, -1, before, after,
                                                      serial_, QStringLiteral("Move %1").arg(name)));
}

QString CartesianDrag::reach(const QString& name, const body::Vec3& position, bool keepOrientation) {
  if (!scene_ || !solver_) return QStringLiteral("no body model");
  std::string error;
  auto t = body::make_target(*model_, name.toStdString(), position, &error);
  if (!t) return QString::fromStdString(error);
  const body::BodyState& st = scene_->edited();
  if (keepOrientation) {
    const int root = model_->root_body();
    t->orientation = multiply(conjugate(st.body_quaternion(root)), st.body_quaternion(t->body));
  }
  start_ = document_->pose();
  body_ = t->body;
  serial_ = 0;  // one step of its own
  lying_ = lyingNow();
  rootPos_ = st.body_position(model_->root_body());
  rootQuat_ = st.body_quaternion(model_->root_body());
  last_ = solveTarget(*t);
  if (lying_) keepAboveFloor(last_, *t);
  applyEdit(last_.pose);
  body_ = -1;
  rootPos_.reset();
  if (last_.error > kReached)
    return QStringLiteral("%1 cannot reach there: the nearest pose is %2 mm short").arg(name).arg(1000 * last_.error, 0, 'f', 1);
  return {};
}

void CartesianDrag::letGo() {
  if (!handJoints_.empty() && link_) link_->simRelease(handJoints_);
  handJoints_.clear();
}

}  // namespace kme::editor
