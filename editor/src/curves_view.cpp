#include "curves_view.hpp"

#include <algorithm>
#include <cmath>

#include <QActionGroup>
#include <QContextMenuEvent>
#include <QHelpEvent>
#include <QMenu>
#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>
#include <QToolTip>
#include <QWheelEvent>

#include "curves_lanes.hpp"
#include "document.hpp"
#include "motion_findings.hpp"

namespace kme::editor {

namespace {
QString kindName(kme::Interpolation k) { return QString::fromLatin1(kme::to_string(k).data(), static_cast<int>(kme::to_string(k).size())); }

// a step of 1, 2 or 5 x 10^n giving about `count` ticks over `span`
double niceStep(double span, int count) {
  const double raw = span / std::max(1, count);
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (raw <= m * p) return m * p;
  return 10 * p;
}

const QColor stretchFill(255, 236, 214), stretchLine(214, 120, 20), gridColor(232, 232, 236), keyLine(205, 205, 212);
}  // namespace

CurvesView::CurvesView(Document* document, QWidget* parent) : QWidget(parent), document_(document) {
  setObjectName(QStringLiteral("curvesView"));
  setMouseTracking(true);
  setFocusPolicy(Qt::ClickFocus);
  setAutoFillBackground(false);
  connect(document_, &Document::motionEdited, this, &CurvesView::rebuild);
  connect(document_->findings(), &MotionFindings::changed, this, qOverload<>(&QWidget::update));
  connect(document_, &Document::motionReset, this, [this] {
    zoomed_ = false;
    playhead_ = 0;
    rebuild();
  });
  connect(document_, &Document::robotChanged, this, [this] {
    model_.setJoints({});
    rebuild();
    emit jointsShownChanged();
  });
  rebuild();
}

QColor CurvesView::color(int index) {
  static const QColor palette[] = {QColor(31, 119, 180), QColor(214, 39, 40),  QColor(44, 160, 44),
                                   QColor(148, 103, 189), QColor(255, 127, 14), QColor(23, 190, 207),
                                   QColor(140, 86, 75),  QColor(227, 119, 194), QColor(127, 127, 127),
                                   QColor(188, 189, 34)};
  return palette[static_cast<std::size_t>(std::max(0, index)) % std::size(palette)];
}

int CurvesView::shownIndex(int joint) const {
  const auto& j = model_.joints();
  auto it = std::find(j.begin(), j.end(), joint);
  return it == j.end() ? -1 : static_cast<int>(it - j.begin());
}

void CurvesView::setJoints(const std::vector<int>& joints) {
  model_.setJoints(joints);
  if (!rangeFrozen_) range_ = shownRange();
  update();
}

void CurvesView::setTimeScale(double scale) {
  if (!(scale > 0) || scale == timeScale_) return;
  const double old = timeScale_;
  timeScale_ = scale;
  playhead_ *= scale / old;
  rebuild();
}

void CurvesView::rebuild() {
  const auto joints = model_.joints();
  model_.setMotion(document_->motion(), document_->robot(), timeScale_);
  model_.setJoints(joints);
  if (!rangeFrozen_) range_ = shownRange();
  if (!zoomed_ && drag_ == Drag::none) fit();  // the axis stays put under a drag (it fits at the release)
  playhead_ = std::clamp(playhead_, -model_.easeIn(), model_.duration());
  update();
}

void CurvesView::fit() {
  zoomed_ = false;
  const double d = std::max({model_.duration(), traceEnd_, 0.5});
  const double pad = 0.02 * (d + model_.easeIn());
  t0_ = -model_.easeIn() - pad;
  t1_ = d + pad;
  update();
}

void CurvesView::setTrace(Trace trace) {
  trace_ = std::move(trace);
  traceEnd_ = 0;
  for (const auto& [joint, points] : trace_)
    if (!points.empty()) traceEnd_ = std::max(traceEnd_, points.back().x());
  if (!rangeFrozen_) range_ = shownRange();
  if (!zoomed_) fit();
  update();
}

std::pair<double, double> CurvesView::shownRange() const {
  auto r = model_.valueRange();
  if (model_.poseCount() == 0 && !trace_.empty()) r = {1e9, -1e9};
  for (const auto& [joint, points] : trace_)
    for (const QPointF& q : points) r = {std::min(r.first, q.y()), std::max(r.second, q.y())};
  if (r.second - r.first < 0.1) r = {(r.first + r.second) / 2 - 0.05, (r.first + r.second) / 2 + 0.05};
  return r;
}

// the samples: thin, in the joint's colour where it is plotted (grey where not), under the curves
void CurvesView::paintTrace(QPainter& p, const CurvesMapping& m) const {
  for (const auto& [joint, points] : trace_) {
    const int shown = shownIndex(joint);
    QColor c = shown >= 0 ? color(shown) : QColor(120, 120, 130);
    c.setAlpha(150);
    QPolygonF screen;
    for (const QPointF& q : points) screen << m.toScreen(q.x(), q.y());
    p.setPen(QPen(c, 3.0, Qt::SolidLine, Qt::RoundCap, Qt::RoundJoin));
    p.drawPolyline(screen);
  }
}

void CurvesView::setPlayhead(double t) {
  if (!std::isfinite(t)) return;
  playhead_ = std::clamp(t, -model_.easeIn(), model_.duration());
  update();
}

CurvesMapping CurvesView::mapping() const {
  const double pad = 0.08 * (range_.second - range_.first);
  return CurvesMapping::layout(size(), t0_, t1_, range_.first - pad, range_.second + pad);
}

// ---- painting --------------------------------------------------------------------------------

void CurvesView::paintAxes(QPainter& p, const CurvesMapping& m) const {
  const QFontMetrics fm(font());
  // values: horizontal grid and labels (rad)
  const double vs = niceStep(m.v1 - m.v0, std::max(3, static_cast<int>(m.plot.height() / 32)));
  p.setFont(font());
  for (double v = std::ceil(m.v0 / vs) * vs; v <= m.v1 + 1e-9; v += vs) {
    const double y = m.y(v);
    p.setPen(gridColor);
    p.drawLine(QPointF(m.plot.left(), y), QPointF(m.plot.right(), y));
    p.setPen(QColor(90, 90, 100));
    const QString label = QString::number(std::abs(v) < vs * 1e-6 ? 0.0 : v, 'f', vs < 0.1 ? 2 : 1);
    p.drawText(QRectF(0, y - 8, m.plot.left() - 6, 16), Qt::AlignRight | Qt::AlignVCenter, label);
  }
  p.save();
  p.translate(12, m.plot.center().y());
  p.rotate(-90);
  p.drawText(QRectF(-60, -10, 120, 20), Qt::AlignCenter, QStringLiteral("rad"));
  p.restore();
  // time: ticks on the ruler, labels under the pose blocks
  const double ts = niceStep(m.t1 - m.t0, std::max(2, static_cast<int>(m.plot.width() / 80)));
  const double axisY = m.blocks.bottom();
  for (double t = std::ceil(m.t0 / ts) * ts; t <= m.t1 + 1e-9; t += ts) {
    const double x = m.x(t);
    p.setPen(QColor(150, 150, 160));
    p.drawLine(QPointF(x, m.ruler.bottom() - 5), QPointF(x, m.ruler.bottom()));
    p.setPen(QColor(90, 90, 100));
    p.drawText(QRectF(x - 40, axisY, 80, fm.height() + 2), Qt::AlignCenter,
               QString::number(std::abs(t) < ts * 1e-6 ? 0.0 : t, 'f', ts < 1 ? 1 : 0) + QStringLiteral(" s"));
  }
}

// a segment a velocity limit stretches: shaded, its designed end dashed (its block says why)
void CurvesView::paintSegments(QPainter& p, const CurvesMapping& m) const {
  for (const auto& s : model_.segments()) {
    if (!s.stretched) continue;
    const double x0 = std::max(m.plot.left(), m.x(s.start)), x1 = std::min(m.plot.right(), m.x(s.end));
    if (x1 <= m.plot.left() || x0 >= m.plot.right()) continue;
    p.fillRect(QRectF(x0, m.plot.top(), x1 - x0, m.plot.height()), stretchFill);
    p.setPen(QPen(stretchLine, 1, Qt::DashLine));
    const double xn = m.x(s.nominalEnd);
    if (xn > m.plot.left() && xn < m.plot.right()) p.drawLine(QPointF(xn, m.plot.top()), QPointF(xn, m.plot.bottom()));
  }
}

void CurvesView::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), palette().base());
  const auto m = mapping();
  const QFontMetrics fm(font());
  painted_.clear();
  p.fillRect(m.ruler, QColor(242, 242, 246));
  p.fillRect(m.plot, Qt::white);
  if (model_.poseCount() == 0) {
    p.setPen(QColor(110, 110, 120));
    if (trace_.empty())
      return p.drawText(m.plot, Qt::AlignCenter, QStringLiteral("No poses yet: store poses to see their curves"));
    // a recording into an empty motion: its samples alone
    paintAxes(p, m);
    p.setClipRect(m.plot);
    p.setRenderHint(QPainter::Antialiasing, true);
    return paintTrace(p, m);
  }
  paintSegments(p, m);
  paintFindingLane(p, m, document_->findings()->all(), font());
  paintPoseBlocks(p, m, model_, document_->currentRow(), font());
  paintAxes(p, m);
  p.setClipRect(m.plot.united(m.ruler));
  // keyframe times: a line per pose, its number on the ruler where it has room (the selected one
  // always; each pose's block below says it too)
  const int current = document_->currentRow();
  double numbersEnd = -1e9;
  for (int k = 0; k < model_.poseCount(); ++k) {
    const double x = m.x(model_.keyTime(k));
    if (x < m.plot.left() - 1 || x > m.plot.right() + 1) continue;
    p.setPen(QPen(k == current ? QColor(120, 140, 200) : keyLine, 1, Qt::DotLine));
    p.drawLine(QPointF(x, m.plot.top()), QPointF(x, m.plot.bottom()));
    const QString number = QString::number(k + 1);
    const double w = fm.horizontalAdvance(number) + 4;
    const bool nextIsCurrent = k + 1 == current && std::abs(m.x(model_.keyTime(k + 1)) - x) < w + 2;
    if ((x - w / 2 < numbersEnd || nextIsCurrent) && k != current) continue;
    numbersEnd = x + w / 2;
    p.setPen(k == current ? QColor(20, 60, 170) : QColor(100, 100, 110));
    p.drawText(QRectF(x - 20, m.ruler.top() + 1, 40, 14), Qt::AlignCenter, number);
  }
  // the resolved curves, one sample per pixel (and every keyframe time), over a recording's samples
  p.setRenderHint(QPainter::Antialiasing, true);
  paintTrace(p, m);
  const double a = std::max(m.t0, 0.0 - 1e-9), b = m.t1;
  const auto samples = model_.sample(a, b, std::max(2, static_cast<int>(m.plot.width())));
  const auto& joints = model_.joints();
  for (std::size_t i = 0; i < joints.size(); ++i) {
    std::vector<QPointF> line;
    QPolygonF screen;
    for (std::size_t k = 0; k < samples.times.size(); ++k) {
      const double v = samples.rows[k][joints[i]];
      line.emplace_back(samples.times[k], v);
      screen << m.toScreen(samples.times[k], v);
    }
    const bool selected = joints[i] == selectedJoint_;
    p.setPen(QPen(color(static_cast<int>(i)), selected ? 2.6 : 1.8));
    p.drawPolyline(screen);
    painted_.push_back(std::move(line));
  }
  // Bezier handles: a line from the key, a square (hollow while it is the default)
  for (const auto& h : model_.handles()) {
    const QColor c = color(shownIndex(h.joint));
    const QPointF key = m.toScreen(h.keyTime, h.keyValue), at = m.toScreen(h.time, h.value);
    p.setPen(QPen(c.lighter(130), 1));
    p.drawLine(key, at);
    p.setPen(QPen(c.darker(120), 1.2));
    p.setBrush(h.given ? QBrush(c) : QBrush(Qt::white));
    p.drawRect(QRectF(at.x() - 3.5, at.y() - 3.5, 7, 7));
  }
  // keyframes: filled points; the selected one ringed; a clamped one (beyond a limit) red-ringed
  for (const auto& k : model_.keys()) {
    const QColor c = color(shownIndex(k.joint));
    const QPointF at = m.toScreen(k.time, k.value);
    const bool selected = k.pose == selectedPose_ && k.joint == selectedJoint_;
    p.setPen(QPen(k.clamped ? QColor(220, 30, 30) : Qt::white, k.clamped ? 2.0 : 1.5));
    p.setBrush(c);
    p.drawEllipse(at, selected ? 6.0 : 4.5, selected ? 6.0 : 4.5);
    if (selected) {
      p.setPen(QPen(c.darker(140), 1.2));
      p.setBrush(Qt::NoBrush);
      p.drawEllipse(at, 9.0, 9.0);
    }
  }
  p.setBrush(Qt::NoBrush);
  // legend: above the ruler, one entry per joint shown
  p.setClipping(false);
  double lx = m.legend.left();
  for (std::size_t i = 0; i < joints.size(); ++i) {
    const QString name = QString::fromStdString(model_.robot().joints[joints[i]].name);
    const int w = fm.horizontalAdvance(name) + 24;
    if (lx + w > m.legend.right()) break;
    const double cy = m.legend.center().y();
    p.setPen(QPen(color(static_cast<int>(i)), 2.5));
    p.drawLine(QPointF(lx, cy), QPointF(lx + 16, cy));
    p.setPen(joints[i] == selectedJoint_ ? QColor(0, 0, 0) : QColor(60, 60, 70));
    p.drawText(QRectF(lx + 20, m.legend.top(), w, m.legend.height()), Qt::AlignLeft | Qt::AlignVCenter, name);
    lx += w + 12;
  }
  p.setClipRect(m.plot.united(m.ruler).united(m.blocks));
  if (joints.empty()) {
    p.setPen(QColor(110, 110, 120));
    p.drawText(m.plot, Qt::AlignCenter, QStringLiteral("Choose joints to plot in the list"));
  }
  // playhead
  p.setRenderHint(QPainter::Antialiasing, false);
  const double px = m.x(playhead_);
  p.setPen(QPen(QColor(200, 30, 40), 1.5));
  p.drawLine(QPointF(px, m.ruler.top()), QPointF(px, m.blocks.bottom()));
  p.setRenderHint(QPainter::Antialiasing, true);
  p.setBrush(QColor(200, 30, 40));
  p.drawPolygon(QPolygonF({QPointF(px - 6, m.ruler.top() + 12), QPointF(px + 6, m.ruler.top() + 12), QPointF(px, m.ruler.bottom())}));
  p.setPen(QColor(200, 30, 40));
  p.drawText(QRectF(px + 8, m.ruler.top() + 2, 80, 18), Qt::AlignLeft | Qt::AlignVCenter,
             QString::number(playhead_, 'f', 2) + QStringLiteral(" s"));
  p.setClipping(false);
  p.setPen(QColor(190, 190, 198));
  p.setBrush(Qt::NoBrush);
  p.drawRect(m.plot.adjusted(0, 0, -1, 0));
}

// ---- interaction -----------------------------------------------------------------------------

void CurvesView::scrubTo(double x, bool final) {
  const auto m = mapping();
  playhead_ = std::clamp(m.timeAt(x), 0.0, model_.duration());
  update();
  emit scrubbed(playhead_, final);
}

void CurvesView::mousePressEvent(QMouseEvent* event) {
  if (event->button() != Qt::LeftButton) return QWidget::mousePressEvent(event);
  const auto m = mapping();
  pressed_ = hitTest(model_, m, event->position(), playhead_);
  pressAt_ = event->position();
  moved_ = false;
  lockAxis_ = 0;
  switch (pressed_.kind) {
    case CurvesHit::Kind::ruler:
    case CurvesHit::Kind::playhead:
      drag_ = Drag::scrub;
      scrubTo(event->position().x(), false);
      break;
    case CurvesHit::Kind::key:
    case CurvesHit::Kind::handle:
      drag_ = pressed_.kind == CurvesHit::Kind::key ? Drag::key : Drag::handle;
      selectedPose_ = pressed_.pose;
      selectedJoint_ = pressed_.joint;
      origin_ = document_->motion();
      originModel_.setMotion(origin_, document_->robot(), timeScale_);
      originModel_.setJoints(model_.joints());
      rangeFrozen_ = true;
      document_->setCurrentRow(pressed_.pose);
      document_->beginDrag();
      update();
      break;
    case CurvesHit::Kind::kindLabel:
      showKindMenu(pressed_.segment, -1, event->globalPosition().toPoint());
      break;
    case CurvesHit::Kind::poseBlock:
      // the pose in the table and the sliders; a click on the selected one loads it again
      if (pressed_.pose == document_->currentRow()) document_->loadPoseIntoSliders(pressed_.pose);
      else document_->setCurrentRow(pressed_.pose);
      break;
    case CurvesHit::Kind::blockEdge:
      drag_ = Drag::retime;
      origin_ = document_->motion();
      originModel_.setMotion(origin_, document_->robot(), timeScale_);
      originModel_.setJoints(model_.joints());
      rangeFrozen_ = true;
      document_->beginDrag();
      break;
    default:
      selectedPose_ = selectedJoint_ = -1;
      update();
      break;
  }
}

void CurvesView::dragTo(QPointF at, bool shift) {
  const auto m = mapping();
  const QPointF d = at - pressAt_;
  if (!moved_ && std::abs(d.x()) + std::abs(d.y()) < 3) return;  // a click is not a drag
  moved_ = true;
  if (shift && lockAxis_ == 0) lockAxis_ = std::abs(d.x()) >= std::abs(d.y()) ? 1 : 2;
  if (!shift) lockAxis_ = 0;
  // the origin's key or handle plus the mouse's travel, so the point does not jump to the cursor
  const double dt = m.timeAt(at.x()) - m.timeAt(pressAt_.x()), dv = m.valueAt(at.y()) - m.valueAt(pressAt_.y());
  const int pose = pressed_.pose, joint = pressed_.joint;
  PoseChanges changes;
  QString text;
  if (drag_ == Drag::retime) {
    changes = retimePose(origin_, originModel_, pose, originModel_.keyTime(pose) + dt);
    text = QStringLiteral("Retime pose %1").arg(pose + 1);
  } else if (const QString name = QString::fromStdString(document_->robot().joints[joint].name); drag_ == Drag::key) {
    const double t = originModel_.keyTime(pose) + dt, v = originModel_.keyValue(pose, joint) + dv;
    changes = moveKey(origin_, originModel_, pose, joint, t, v, lockAxis_ != 2, lockAxis_ != 1);
    text = QStringLiteral("Move key %1 of pose %2").arg(name).arg(pose + 1);
  } else {
    for (const auto& h : originModel_.handles())
      if (h.pose == pose && h.joint == joint && h.out == pressed_.out)
        changes = moveHandle(origin_, originModel_, pose, joint, h.out, h.time + (lockAxis_ == 2 ? 0 : dt),
                             h.value + (lockAxis_ == 1 ? 0 : dv));
    text = QStringLiteral("Move Bezier handle %1 of pose %2").arg(name).arg(pose + 1);
  }
  bool differs = false;
  for (const auto& [i, p] : changes) differs = differs || !(document_->motion().poses[i] == p);
  if (differs) document_->replacePoses(std::move(changes), text, true);
}

void CurvesView::mouseMoveEvent(QMouseEvent* event) {
  if (drag_ == Drag::scrub) return scrubTo(event->position().x(), false);
  if (drag_ == Drag::key || drag_ == Drag::handle || drag_ == Drag::retime)
    return dragTo(event->position(), event->modifiers() & Qt::ShiftModifier);
  const auto hit = hitTest(model_, mapping(), event->position(), playhead_);
  setCursor(hit.kind == CurvesHit::Kind::key || hit.kind == CurvesHit::Kind::handle ? Qt::SizeAllCursor
            : hit.kind == CurvesHit::Kind::ruler || hit.kind == CurvesHit::Kind::playhead ? Qt::SplitHCursor
            : hit.kind == CurvesHit::Kind::kindLabel || hit.kind == CurvesHit::Kind::poseBlock ? Qt::PointingHandCursor
            : hit.kind == CurvesHit::Kind::blockEdge                                           ? Qt::SizeHorCursor
                                                      : Qt::ArrowCursor);
  emit hovered(describe(event->position()));
}

void CurvesView::mouseReleaseEvent(QMouseEvent* event) {
  if (event->button() != Qt::LeftButton) return;
  const Drag was = drag_;
  drag_ = Drag::none;
  if (was == Drag::scrub) scrubTo(event->position().x(), true);
  if (was == Drag::key || was == Drag::handle || was == Drag::retime) {
    document_->endDrag();
    rangeFrozen_ = false;
    range_ = model_.valueRange();
    if (!zoomed_) fit();
    update();
  }
}

void CurvesView::mouseDoubleClickEvent(QMouseEvent* event) {
  if (hitTest(model_, mapping(), event->position(), playhead_).kind == CurvesHit::Kind::segment) fit();
}

void CurvesView::wheelEvent(QWheelEvent* event) {
  const auto m = mapping();
  const double at = m.timeAt(event->position().x());
  const double factor = event->angleDelta().y() > 0 ? 1 / 1.25 : 1.25;
  const double span = std::clamp((t1_ - t0_) * factor, 0.05, std::max(1.0, model_.duration() * 1.2));
  const double left = (at - t0_) / (t1_ - t0_);
  t0_ = at - left * span;
  t1_ = t0_ + span;
  zoomed_ = true;
  update();
  event->accept();
}

void CurvesView::contextMenuEvent(QContextMenuEvent* event) {
  const auto hit = hitTest(model_, mapping(), event->pos(), playhead_);
  int segment = hit.segment;
  // a key's menu is the one of the transition into it
  if (hit.kind == CurvesHit::Kind::key && hit.pose > 0) segment = hit.pose - 1;
  if (hit.kind == CurvesHit::Kind::handle) segment = hit.out ? hit.pose : hit.pose - 1;
  if (segment < 0) return;
  const bool onJoint = hit.kind == CurvesHit::Kind::key || hit.kind == CurvesHit::Kind::handle;
  showKindMenu(segment, onJoint ? hit.joint : -1, event->globalPos());
}

void CurvesView::showKindMenu(int segment, int joint, QPoint globalPos) {
  const auto s = model_.segment(segment);
  if (s.index < 0) return;
  QMenu menu(this);
  menu.setObjectName(QStringLiteral("curvesKindMenu"));
  menu.addSection(QStringLiteral("Transition pose %1 → %2").arg(s.pose).arg(s.pose + 1));
  auto* group = new QActionGroup(&menu);
  const int pose = s.pose;
  for (auto kind : kme::all_interpolations) {
    auto* a = menu.addAction(kindName(kind));
    a->setCheckable(true);
    a->setChecked(kind == s.kind);
    group->addAction(a);
    connect(a, &QAction::triggered, this, [this, pose, kind] { document_->setPoseKind(pose, kind); });
  }
  if (s.kind == kme::Interpolation::bezier && joint >= 0) {
    menu.addSeparator();
    const QString name = QString::fromStdString(document_->robot().joints[joint].name);
    for (int p : {pose - 1, pose}) {
      auto changes = resetHandles(document_->motion(), p, joint);
      auto* a = menu.addAction(QStringLiteral("Default handles of %1 at pose %2").arg(name).arg(p + 1));
      a->setEnabled(!changes.empty());
      connect(a, &QAction::triggered, this, [this, changes, name, p] {
        document_->replacePoses(changes, QStringLiteral("Default handles of %1 at pose %2").arg(name).arg(p + 1));
      });
    }
  }
  menu.exec(globalPos);
}

QString CurvesView::describe(QPointF at) const {
  const auto m = mapping();
  const auto hit = hitTest(model_, m, at, playhead_);
  const auto& robot = model_.robot();
  auto jointName = [&](int j) { return QString::fromStdString(robot.joints[j].name); };
  auto poseName = [&](int p) { return QString::fromStdString(model_.motion().poses[p].name); };
  switch (hit.kind) {
    case CurvesHit::Kind::key: {
      const double v = model_.keyValue(hit.pose, hit.joint);
      QString text = QStringLiteral("%1 at pose %2 “%3”, %4 s: %5 rad")
                         .arg(jointName(hit.joint))
                         .arg(hit.pose + 1)
                         .arg(poseName(hit.pose))
                         .arg(model_.keyTime(hit.pose), 0, 'f', 2)
                         .arg(v, 0, 'f', 3);
      const double own = *model_.motion().poses[hit.pose].values[hit.joint];
      if (std::abs(own - v) > 1e-12) text += QStringLiteral(" (the pose says %1: played within the limits)").arg(own, 0, 'f', 3);
      return text + QStringLiteral(" · drag: value and time of the pose (Shift: one of them)");
    }
    case CurvesHit::Kind::handle:
      return QStringLiteral("Bezier %1 handle of %2 at pose %3 · drag to shape the curve (at most half the segment long)")
          .arg(hit.out ? QStringLiteral("out") : QStringLiteral("in"), jointName(hit.joint))
          .arg(hit.pose + 1);
    case CurvesHit::Kind::ruler:
    case CurvesHit::Kind::playhead:
      return QStringLiteral("Click or drag to move the playhead (%1 s): the sliders show the motion there; connected "
                            "with joints stiff, the robot goes there at a safe speed")
          .arg(std::clamp(m.timeAt(at.x()), 0.0, model_.duration()), 0, 'f', 2);
    case CurvesHit::Kind::findingLane:
      return describeFindingsAt(document_->findings()->all(), m, at.x());
    case CurvesHit::Kind::poseBlock: {
      const bool easeIn = m.timeAt(at.x()) < 0 || hit.segment < 0;
      QString text = QStringLiteral("Pose %1 “%2”").arg(hit.pose + 1).arg(poseName(hit.pose));
      if (easeIn)
        text += QStringLiteral(": the ease-in, from wherever the robot is to pose 1, at least %1 s (longer when the "
                               "robot is far: the joints keep to their approach speed); not part of the motion's %2 s")
                    .arg(model_.easeIn(), 0, 'f', 2)
                    .arg(model_.duration(), 0, 'f', 2);
      else
        text += QStringLiteral(", reached at %1 s").arg(model_.keyTime(hit.pose), 0, 'f', 2);
      return text + QStringLiteral(" · click to select it (again: load it into the sliders)");
    }
    case CurvesHit::Kind::blockEdge:
      return QStringLiteral("Pose %1 reached at %2 s · drag to retime it (its time %3 s; the later poses follow)")
          .arg(hit.pose + 1)
          .arg(model_.keyTime(hit.pose), 0, 'f', 2)
          .arg(model_.motion().poses[hit.pose].time, 0, 'f', 2);
    case CurvesHit::Kind::kindLabel:
    case CurvesHit::Kind::segment: {
      const auto s = model_.segment(hit.segment);
      QString text = QStringLiteral("Pose %1 → %2: %3, %4 s")
                         .arg(s.pose)
                         .arg(s.pose + 1)
                         .arg(kindName(s.kind))
                         .arg(s.nominalEnd - s.start, 0, 'f', 2);
      if (s.stretched)
        text += QStringLiteral(", plays %1 s: %2 would exceed its %3 rad/s")
                    .arg(s.end - s.start, 0, 'f', 2)
                    .arg(s.limitingJoint >= 0 ? jointName(s.limitingJoint) : QStringLiteral("a joint"))
                    .arg(s.limitingSpeed, 0, 'f', 2);
      return text + (hit.kind == CurvesHit::Kind::kindLabel ? QStringLiteral(" · click to change the kind")
                                                            : QStringLiteral(" · right-click to change the kind"));
    }
    default:
      return {};
  }
}

bool CurvesView::event(QEvent* event) {
  if (event->type() == QEvent::ToolTip) {
    auto* help = static_cast<QHelpEvent*>(event);
    const QString text = describe(help->pos());
    if (text.isEmpty()) QToolTip::hideText();
    else QToolTip::showText(help->globalPos(), text, this);
    return true;
  }
  return QWidget::event(event);
}

}  // namespace kme::editor
