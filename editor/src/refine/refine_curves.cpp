#include "refine/refine_curves.hpp"

#include <algorithm>
#include <cmath>

#include <QPainter>
#include <QPainterPath>

namespace kme::editor {
namespace {

const QColor originalColor(120, 120, 130), refinedColor(31, 119, 180), gridColor(232, 232, 236), textColor(90, 90, 100);

// a step of about a fifth of `span` on a 1-2-5 scale
double niceStep(double span) {
  const double raw = span / 5;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0})
    if (m * p >= raw) return m * p;
  return 10 * p;
}

}  // namespace

RefineCurves::RefineCurves(QWidget* parent) : QWidget(parent) {
  setObjectName(QStringLiteral("refineCurves"));
  setAutoFillBackground(true);
  setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Expanding);
}

void RefineCurves::setMotions(const kme::Motion& original, const kme::Motion& refined, const kme::RobotDescription& robot) {
  original_.setMotion(original, robot);
  refined_.setMotion(refined, robot);
  hasMotions_ = true;
  setJoint(joint_);
}

void RefineCurves::setJoint(int joint) {
  joint_ = joint;
  original_.setJoints({joint});
  refined_.setJoints({joint});
  update();
}

void RefineCurves::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.setRenderHint(QPainter::Antialiasing);
  p.fillRect(rect(), Qt::white);
  if (!hasMotions_ || joint_ < 0 || joint_ >= static_cast<int>(original_.robot().size())) {
    p.setPen(textColor);
    p.drawText(rect(), Qt::AlignCenter, QStringLiteral("The refined curves appear here when a run ends."));
    return;
  }
  // the two curves over the longer duration, the values of both in view
  const double t1 = std::max({original_.duration(), refined_.duration(), 0.1});
  const auto a = original_.sample(0, t1, 240), b = refined_.sample(0, t1, 240);
  const auto j = static_cast<std::size_t>(joint_);
  double v0 = INFINITY, v1 = -INFINITY;
  for (const auto* s : {&a, &b})
    for (const auto& row : s->rows) {
      v0 = std::min(v0, row[j]);
      v1 = std::max(v1, row[j]);
    }
  if (v1 - v0 < 0.1) {
    const double mid = (v0 + v1) / 2;
    v0 = mid - 0.05;
    v1 = mid + 0.05;
  }
  const double pad = 0.08 * (v1 - v0);
  v0 -= pad;
  v1 += pad;
  const QFontMetrics fm(font());
  const QRectF plot(fm.horizontalAdvance(QStringLiteral("-0.00 rad")) + 10, fm.height() + 10, 0, 0);
  const QRectF area(plot.left(), plot.top(), width() - plot.left() - 12, height() - plot.top() - fm.height() - 10);
  const auto x = [&](double t) { return area.left() + area.width() * t / t1; };
  const auto y = [&](double v) { return area.bottom() - area.height() * (v - v0) / (v1 - v0); };

  // the grid: values on the left, seconds below
  p.setPen(gridColor);
  p.drawRect(area);
  const double vs = niceStep(v1 - v0), ts = niceStep(t1);
  for (double v = std::ceil(v0 / vs) * vs; v <= v1; v += vs) {
    p.setPen(gridColor);
    p.drawLine(QPointF(area.left(), y(v)), QPointF(area.right(), y(v)));
    p.setPen(textColor);
    p.drawText(QRectF(0, y(v) - fm.height() / 2.0, area.left() - 6, fm.height()), Qt::AlignRight | Qt::AlignVCenter,
               QString::number(std::fabs(v) < vs / 100 ? 0.0 : v, 'f', vs < 0.1 ? 2 : 1));
  }
  for (double t = 0; t <= t1 + 1e-9; t += ts) {
    p.setPen(gridColor);
    p.drawLine(QPointF(x(t), area.top()), QPointF(x(t), area.bottom()));
    p.setPen(textColor);
    p.drawText(QRectF(x(t) - 30, area.bottom() + 3, 60, fm.height()), Qt::AlignHCenter | Qt::AlignTop,
               QStringLiteral("%1 s").arg(t, 0, 'f', ts < 1 ? 1 : 0));
  }

  // a curve and its keyframes
  const auto curve = [&](const CurvesModel::Samples& s, const CurvesModel& model, const QPen& pen) {
    QPainterPath path;
    for (std::size_t i = 0; i < s.times.size(); ++i) {
      const QPointF at(x(s.times[i]), y(s.rows[i][j]));
      if (i == 0) path.moveTo(at);
      else path.lineTo(at);
    }
    p.setPen(pen);
    p.setBrush(Qt::NoBrush);
    p.drawPath(path);
    p.setBrush(pen.color());
    for (const auto& k : model.keys()) p.drawEllipse(QPointF(x(k.time), y(k.value)), 2.6, 2.6);
  };
  curve(a, original_, QPen(originalColor, 1.5, Qt::DashLine));
  curve(b, refined_, QPen(refinedColor, 2.0));

  // the legend over the plot
  const QString name = QString::fromStdString(original_.robot().joints[j].name);
  double lx = area.left();
  const auto legend = [&](const QString& text, const QPen& pen) {
    p.setPen(pen);
    p.drawLine(QPointF(lx, fm.height() / 2.0 + 4), QPointF(lx + 22, fm.height() / 2.0 + 4));
    p.setPen(textColor);
    p.drawText(QPointF(lx + 27, fm.ascent() + 2), text);
    lx += 27 + fm.horizontalAdvance(text) + 16;
  };
  p.setPen(textColor);
  p.drawText(QPointF(lx, fm.ascent() + 2), name + QStringLiteral(" (rad):"));
  lx += fm.horizontalAdvance(name + QStringLiteral(" (rad):")) + 12;
  legend(QStringLiteral("original"), QPen(originalColor, 1.5, Qt::DashLine));
  legend(QStringLiteral("refined"), QPen(refinedColor, 2.0));
}

}  // namespace kme::editor
