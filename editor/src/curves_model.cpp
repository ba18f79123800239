#include "curves_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "kme/interpolation/bezier.hpp"

namespace kme::editor {

namespace {
constexpr double nan = std::numeric_limits<double>::quiet_NaN();

const kme::JointHandles* handlesOf(const kme::Pose& pose, int joint) {
  return joint < static_cast<int>(pose.handles.size()) && pose.handles[joint] ? &*pose.handles[joint] : nullptr;
}

double poseTime(const kme::Pose& pose) { return std::isfinite(pose.time) && pose.time > 0 ? pose.time : 0.0; }

// a pose's handles of a joint, made explicit (the defaults: a third of the neighbouring gap, flat)
kme::JointHandles explicitHandles(const kme::Motion& m, int pose, int joint) {
  if (const auto* h = handlesOf(m.poses[pose], joint)) return *h;
  const double in = poseTime(m.poses[pose]);
  const double out = pose + 1 < static_cast<int>(m.poses.size()) ? poseTime(m.poses[pose + 1]) : in;
  return kme::JointHandles{{-in / 3.0, 0.0}, {out / 3.0, 0.0}};
}
}  // namespace

// ---- mapping --------------------------------------------------------------------------------

CurvesMapping CurvesMapping::layout(QSizeF size, double t0, double t1, double v0, double v1) {
  constexpr double left = 58, right = 14, legendHeight = 18, rulerHeight = 22, findingsHeight = 16, blocksHeight = 34,
                   axisHeight = 18;
  CurvesMapping m;
  const double w = std::max(10.0, size.width() - left - right);
  m.legend = QRectF(left, 0, w, legendHeight);
  m.ruler = QRectF(left, legendHeight, w, rulerHeight);
  m.findings = QRectF(left, legendHeight + rulerHeight, w, findingsHeight);
  const double top = m.findings.bottom();
  const double plotHeight = std::max(10.0, size.height() - top - blocksHeight - axisHeight);
  m.plot = QRectF(left, top, w, plotHeight);
  m.blocks = QRectF(left, top + plotHeight, w, blocksHeight);
  m.t0 = t0;
  m.t1 = t1 > t0 ? t1 : t0 + 1.0;
  m.v0 = v0;
  m.v1 = v1 > v0 ? v1 : v0 + 1.0;
  return m;
}

double CurvesMapping::x(double t) const { return plot.left() + (t - t0) / (t1 - t0) * plot.width(); }
double CurvesMapping::y(double v) const { return plot.bottom() - (v - v0) / (v1 - v0) * plot.height(); }
QPointF CurvesMapping::toScreen(double t, double v) const { return {x(t), y(v)}; }
double CurvesMapping::timeAt(double px) const { return t0 + (px - plot.left()) / plot.width() * (t1 - t0); }
double CurvesMapping::valueAt(double py) const { return v0 + (plot.bottom() - py) / plot.height() * (v1 - v0); }

// ---- model ----------------------------------------------------------------------------------

void CurvesModel::setMotion(const kme::Motion& motion, const kme::RobotDescription& robot, double timeScale) {
  motion_ = motion;
  robot_ = robot;
  timeScale_ = timeScale > 0 && std::isfinite(timeScale) ? timeScale : 1.0;
  limits_ = kme::joint_limits(robot_);
  if (motion_.joints != robot_.joint_names()) {
    motion_ = kme::Motion{};
    motion_.robot = robot_.name;
    motion_.joints = robot_.joint_names();
  }
  kme::ResolveOptions options;
  options.time_scale = timeScale_;
  trajectory_ = kme::resolve(motion_, limits_, options);
  std::erase_if(joints_, [&](int j) { return j < 0 || j >= static_cast<int>(robot_.size()); });
  updateRange();
}

void CurvesModel::setJoints(std::vector<int> joints) {
  std::erase_if(joints, [&](int j) { return j < 0 || j >= static_cast<int>(robot_.size()); });
  joints_ = std::move(joints);
  updateRange();
}

double CurvesModel::keyTime(int pose) const {
  if (pose <= 0 || trajectory_.segments() == 0) return 0.0;
  const auto s = std::min<std::size_t>(static_cast<std::size_t>(pose - 1), trajectory_.segments() - 1);
  return trajectory_.segment(s).end();
}

double CurvesModel::easeIn() const {
  return motion_.poses.empty() ? 0.0 : poseTime(motion_.poses.front()) * timeScale_;
}

double CurvesModel::keyValue(int pose, int joint) const {
  const std::size_t n = trajectory_.joints();
  if (joint < 0 || static_cast<std::size_t>(joint) >= n) return nan;
  if (pose <= 0 || trajectory_.segments() == 0) return trajectory_.start_pose()[joint];
  const auto s = std::min<std::size_t>(static_cast<std::size_t>(pose - 1), trajectory_.segments() - 1);
  const double v = trajectory_.prepared().knot(s, static_cast<std::size_t>(joint));  // as Trajectory::keyframe
  return std::isnan(v) ? trajectory_.start_pose()[joint] : v;
}

bool CurvesModel::sets(int pose, int joint) const {
  if (pose < 0 || pose >= poseCount() || joint < 0) return false;
  const auto& v = motion_.poses[pose].values;
  return joint < static_cast<int>(v.size()) && v[joint] && std::isfinite(*v[joint]);
}

std::vector<CurveKey> CurvesModel::keys() const {
  std::vector<CurveKey> out;
  for (int j : joints_)
    for (int p = 0; p < poseCount(); ++p) {
      if (!sets(p, j)) continue;
      CurveKey k{p, j, keyTime(p), keyValue(p, j), false};
      k.clamped = std::abs(k.value - *motion_.poses[p].values[j]) > 1e-12;
      out.push_back(k);
    }
  return out;
}

CurveSegment CurvesModel::segment(int s) const {
  CurveSegment out;
  if (s < 0 || s >= static_cast<int>(trajectory_.segments())) return out;
  const auto& info = trajectory_.segment(static_cast<std::size_t>(s));
  out.index = s;
  out.pose = static_cast<int>(info.pose);
  out.kind = info.kind;
  out.start = info.start;
  out.end = info.end();
  out.nominalEnd = info.start + info.nominal;
  out.stretched = info.stretched() && info.duration - info.nominal > 1e-9;
  out.limitingJoint = info.limiting_joint;
  if (out.limitingJoint >= 0 && out.limitingJoint < static_cast<int>(limits_.vmax.size()))
    out.limitingSpeed = limits_.vmax[out.limitingJoint];
  return out;
}

std::vector<CurveSegment> CurvesModel::segments() const {
  std::vector<CurveSegment> out;
  for (int s = 0; s < static_cast<int>(trajectory_.segments()); ++s) out.push_back(segment(s));
  return out;
}

int CurvesModel::segmentAt(double t) const {
  const auto count = trajectory_.segments();
  if (count == 0) return -1;
  return static_cast<int>(std::min(trajectory_.segment_at(std::max(0.0, t)), count - 1));
}

std::vector<CurveHandle> CurvesModel::handles() const {
  std::vector<CurveHandle> out;
  for (int s = 0; s < static_cast<int>(trajectory_.segments()); ++s) {
    const auto& info = trajectory_.segment(static_cast<std::size_t>(s));
    if (info.kind != kme::Interpolation::bezier) continue;
    const int p = static_cast<int>(info.pose);
    const kme::Pose& pose = motion_.poses[p];
    const kme::Pose& before = motion_.poses[p - 1];
    for (int j : joints_) {
      // a joint that holds has no handles here; a shared motor's follower moves with its dominant
      if (!sets(p, j) || limits_.follows[j] >= 0) continue;
      const auto* in = handlesOf(pose, j);
      const bool outUsed = sets(p - 1, j);
      const auto* out_ = outUsed ? handlesOf(before, j) : nullptr;
      double h[kme::kernel::Bezier::size];
      kme::kernel::Bezier::normalize(poseTime(pose), out_ ? out_->out.dt : nan, out_ ? out_->out.dvalue : 0.0,
                                     in ? in->in.dt : nan, in ? in->in.dvalue : 0.0, h);
      const double a = keyValue(p - 1, j), b = keyValue(p, j);
      if (outUsed)
        out.push_back({p - 1, j, true, info.start + h[0] * info.duration, a + h[2], info.start, a, out_ != nullptr});
      out.push_back({p, j, false, info.start + h[1] * info.duration, b + h[3], info.end(), b, in != nullptr});
    }
  }
  return out;
}

CurvesModel::Samples CurvesModel::sample(double t0, double t1, int count) const {
  Samples out;
  if (!(t1 > t0) || count < 2) count = 2;
  std::vector<double> times;
  times.reserve(static_cast<std::size_t>(count) + static_cast<std::size_t>(poseCount()));
  for (int i = 0; i < count; ++i) times.push_back(t0 + (t1 - t0) * i / (count - 1));
  for (int p = 0; p < poseCount(); ++p) {
    const double k = keyTime(p);
    if (k > t0 && k < t1) times.push_back(k);
  }
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end()), times.end());
  out.times = times;
  out.rows.reserve(times.size());
  std::vector<double> row(trajectory_.joints());
  for (double t : times) {
    trajectory_.value(t, row);
    out.rows.push_back(row);
  }
  return out;
}

double CurvesModel::value(int joint, double t) const {
  if (joint < 0 || static_cast<std::size_t>(joint) >= trajectory_.joints()) return nan;
  std::vector<double> row(trajectory_.joints());
  trajectory_.value(t, row);
  return row[joint];
}

kme::PoseValues CurvesModel::poseAt(double t) const {
  const std::size_t n = trajectory_.joints();
  kme::PoseValues out(n);
  if (poseCount() == 0) return out;
  // the pose being approached at t (pose 0 before the first segment)
  int upTo = 0;
  if (trajectory_.segments() > 0 && t > 0) upTo = static_cast<int>(trajectory_.segment(static_cast<std::size_t>(segmentAt(t))).pose);
  std::vector<bool> set(n, false);
  for (int p = 0; p <= upTo; ++p)
    for (std::size_t j = 0; j < n; ++j) set[j] = set[j] || sets(p, static_cast<int>(j));
  for (std::size_t j = 0; j < n; ++j)
    if (limits_.follows[j] >= 0 && set[static_cast<std::size_t>(limits_.follows[j])]) set[j] = true;
  std::vector<double> row(n);
  trajectory_.value(t, row);
  for (std::size_t j = 0; j < n; ++j)
    if (set[j]) out[j] = row[j];
  return out;
}

void CurvesModel::updateRange() {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  auto take = [&](double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  };
  if (!joints_.empty()) {
    const auto s = sample(0.0, std::max(duration(), 1e-3), 400);
    for (const auto& row : s.rows)
      for (int j : joints_) take(row[j]);
    for (const auto& k : keys()) take(k.value);
    for (const auto& h : handles()) take(h.value);
  }
  if (!(hi >= lo)) lo = -1, hi = 1;
  const double mid = 0.5 * (lo + hi), half = std::max(0.05, 0.5 * (hi - lo));
  range_ = {mid - half, mid + half};
}

// ---- hit-testing ------------------------------------------------------------------------------

CurvesHit hitTest(const CurvesModel& model, const CurvesMapping& map, QPointF at, double playhead, double radius) {
  CurvesHit hit;
  const int segmentHere = model.segmentAt(map.timeAt(at.x()));
  if (map.ruler.contains(at)) {
    hit.kind = CurvesHit::Kind::ruler;
    return hit;
  }
  if (map.findings.contains(at)) {
    hit.kind = CurvesHit::Kind::findingLane;
    return hit;
  }
  if (map.blocks.contains(at)) {
    const double t = map.timeAt(at.x());
    if (model.poseCount() == 0 || t < -model.easeIn() || t > model.duration()) return hit;
    // a block's right end (the key of its pose) first: it is dragged to retime the pose
    for (int k = 1; k < model.poseCount(); ++k)
      if (std::abs(map.x(model.keyTime(k)) - at.x()) <= 4.0) {
        hit = {CurvesHit::Kind::blockEdge, k, -1, false, k - 1};
        return hit;
      }
    if (t < 0 || segmentHere < 0) {
      hit.kind = CurvesHit::Kind::poseBlock;
      hit.pose = 0;
      return hit;
    }
    const bool lower = at.y() > map.blocks.center().y();
    hit.kind = lower ? CurvesHit::Kind::kindLabel : CurvesHit::Kind::poseBlock;
    hit.segment = segmentHere;
    hit.pose = model.segment(segmentHere).pose;
    return hit;
  }
  if (!map.plot.adjusted(-radius, -radius, radius, radius).contains(at)) return hit;
  auto distance = [&](double t, double v) {
    const QPointF p = map.toScreen(t, v);
    return std::hypot(p.x() - at.x(), p.y() - at.y());
  };
  double best = radius;
  for (const auto& h : model.handles()) {
    const double d = distance(h.time, h.value);
    if (d <= best) {
      best = d;
      hit = {CurvesHit::Kind::handle, h.pose, h.joint, h.out, segmentHere};
    }
  }
  if (hit.kind == CurvesHit::Kind::handle) return hit;
  for (const auto& k : model.keys()) {
    const double d = distance(k.time, k.value);
    if (d <= best) {
      best = d;
      hit = {CurvesHit::Kind::key, k.pose, k.joint, false, segmentHere};
    }
  }
  if (hit.kind == CurvesHit::Kind::key) return hit;
  if (std::isfinite(playhead) && std::abs(map.x(playhead) - at.x()) <= 4.0 && map.plot.contains(at)) {
    hit.kind = CurvesHit::Kind::playhead;
    return hit;
  }
  if (segmentHere >= 0 && map.plot.contains(at)) {
    hit.kind = CurvesHit::Kind::segment;
    hit.segment = segmentHere;
  }
  return hit;
}

// ---- edits --------------------------------------------------------------------------------------

PoseChanges moveKey(const kme::Motion& origin, const CurvesModel& model, int pose, int joint, double time, double value,
                    bool moveTime, bool moveValue) {
  PoseChanges out;
  const int count = static_cast<int>(origin.poses.size());
  if (pose < 0 || pose >= count || joint < 0 || joint >= static_cast<int>(origin.joints.size())) return out;
  kme::Pose p = origin.poses[pose];
  const auto& limits = model.limits();
  if (joint < static_cast<int>(limits.size()) && limits.follows[joint] >= 0) {
    value *= limits.follow_sign[joint];
    joint = limits.follows[joint];
  }
  if (moveValue && std::isfinite(value)) p.values[joint] = model.robot().joints.at(joint).clamp(value);
  // the poses a key drag changes are the same all along (the key's pose and, unless it is the first
  // or the last, the next one), so that the moves of one drag fold into one undo step
  const bool hasNext = pose > 0 && pose + 1 < count;
  std::optional<kme::Pose> next;
  if (hasNext) next = origin.poses[pose + 1];
  if (moveTime && pose > 0 && std::isfinite(time)) {
    // the pose's time grows by the drag, the next pose's time shrinks by as much: later keys stay
    const double delta = (time - model.keyTime(pose)) / model.timeScale();
    const double mine = origin.poses[pose].time;
    const double theirs = hasNext ? origin.poses[pose + 1].time : std::numeric_limits<double>::infinity();
    const double lo = std::min(0.0, minimumPoseTime - mine), hi = std::max(0.0, theirs - minimumPoseTime);
    const double d = std::clamp(delta, lo, hi);
    p.time = mine + d;
    if (next) next->time = theirs - d;
  }
  out.emplace_back(pose, std::move(p));
  if (next) out.emplace_back(pose + 1, std::move(*next));
  return out;
}

PoseChanges moveHandle(const kme::Motion& origin, const CurvesModel& model, int pose, int joint, bool out, double time,
                       double value) {
  PoseChanges changes;
  const int count = static_cast<int>(origin.poses.size());
  if (pose < 0 || pose >= count || joint < 0 || joint >= static_cast<int>(origin.joints.size())) return changes;
  if (!std::isfinite(time) || !std::isfinite(value)) return changes;
  // the bezier segment the handle shapes: towards pose + 1 (out) or from pose - 1 (in)
  const int s = out ? pose : pose - 1;
  if (s < 0 || s >= static_cast<int>(model.trajectory().segments())) return changes;
  const auto seg = model.segment(s);
  const double duration = seg.end - seg.start;
  const double nominal = poseTime(origin.poses[seg.pose]);  // the handle's times are fractions of it
  if (!(duration > 0) || !(nominal > 0)) return changes;
  const double fraction = (time - seg.start) / duration;
  kme::Pose p = origin.poses[pose];
  if (p.handles.size() != origin.joints.size()) p.handles.resize(origin.joints.size());
  kme::JointHandles h = explicitHandles(origin, pose, joint);
  const double dv = value - model.keyValue(pose, joint);
  if (out) h.out = {std::clamp(fraction, 0.0, 0.5) * nominal, dv};
  else h.in = {(std::clamp(fraction, 0.5, 1.0) - 1.0) * nominal, dv};
  p.handles[joint] = h;
  changes.emplace_back(pose, std::move(p));
  return changes;
}

PoseChanges resetHandles(const kme::Motion& motion, int pose, int joint) {
  PoseChanges out;
  if (pose < 0 || pose >= static_cast<int>(motion.poses.size()) || !handlesOf(motion.poses[pose], joint)) return out;
  kme::Pose p = motion.poses[pose];
  p.handles[joint] = std::nullopt;
  if (!p.has_handles()) p.handles.clear();
  out.emplace_back(pose, std::move(p));
  return out;
}

PoseChanges retimePose(const kme::Motion& origin, const CurvesModel& model, int pose, double time) {
  PoseChanges out;
  if (pose <= 0 || pose >= static_cast<int>(origin.poses.size()) || !std::isfinite(time)) return out;
  const double seconds = (time - model.keyTime(pose - 1)) / model.timeScale();
  kme::Pose p = origin.poses[pose];
  p.time = std::max(minimumPoseTime, std::round(seconds * 100.0) / 100.0);
  out.emplace_back(pose, std::move(p));
  return out;
}

PoseChanges setKind(const kme::Motion& motion, int pose, kme::Interpolation kind) {
  PoseChanges out;
  if (pose < 0 || pose >= static_cast<int>(motion.poses.size()) || motion.poses[pose].interpolation == kind) return out;
  kme::Pose p = motion.poses[pose];
  p.interpolation = kind;
  out.emplace_back(pose, std::move(p));
  return out;
}

}  // namespace kme::editor
