#include "curves_lanes.hpp"

#include <algorithm>
#include <cmath>

#include <QBrush>
#include <QFont>
#include <QFontMetrics>
#include <QPainter>
#include <QPen>

namespace kme::editor {

namespace {
QString text(std::string_view s) { return QString::fromUtf8(s.data(), static_cast<int>(s.size())); }

// a finding found along the trajectory lasts from start to end; the others are at their moment
bool lastsAnInterval(const kme::Finding& f) {
  return f.kind == kme::FindingKind::collision || f.kind == kme::FindingKind::balance || f.kind == kme::FindingKind::zmp ||
         f.kind == kme::FindingKind::torque;
}

const QColor barFill(226, 60, 48), barText(255, 255, 255), laneFill(248, 244, 244);

// where a finding is drawn, in pixels (at least minimumWidth wide), unclipped; false if it is about
// no time of the motion
bool spanOf(const kme::Finding& f, const CurvesMapping& map, double minimumWidth, double& x0, double& x1) {
  if (f.pose < 0 || !std::isfinite(f.time)) return false;
  const bool along = lastsAnInterval(f) && std::isfinite(f.start) && std::isfinite(f.end);
  x0 = map.x(along ? f.start : f.time);
  x1 = map.x(along ? std::max(f.end, f.start) : f.time);
  if (x1 - x0 < minimumWidth) {
    const double mid = 0.5 * (x0 + x1);
    x0 = mid - minimumWidth / 2;
    x1 = mid + minimumWidth / 2;
  }
  return true;
}
}  // namespace

std::vector<FindingBar> findingBars(const std::vector<kme::Finding>& findings, const CurvesMapping& map,
                                    double minimumWidth) {
  struct Span {
    double x0, x1;
    int index;
  };
  std::vector<Span> spans;
  for (std::size_t i = 0; i < findings.size(); ++i) {
    double x0 = 0, x1 = 0;
    if (!spanOf(findings[i], map, minimumWidth, x0, x1)) continue;
    x0 = std::max(x0, map.plot.left());
    x1 = std::min(x1, map.plot.right());
    if (x1 <= x0) continue;
    spans.push_back({x0, x1, static_cast<int>(i)});
  }
  std::sort(spans.begin(), spans.end(), [](const Span& a, const Span& b) { return a.x0 < b.x0; });
  std::vector<FindingBar> bars;
  for (const Span& s : spans) {
    if (bars.empty() || s.x0 > bars.back().x1 + 2.0) bars.push_back({s.x0, s.x1, {}, {}});
    FindingBar& bar = bars.back();
    bar.x1 = std::max(bar.x1, s.x1);
    bar.findings.push_back(s.index);
    const QString kind = text(kme::to_string(findings[static_cast<std::size_t>(s.index)].kind));
    if (!bar.kinds.contains(kind)) bar.kinds << kind;
  }
  return bars;
}

std::vector<PoseBlock> poseBlocks(const CurvesModel& model) {
  std::vector<PoseBlock> blocks;
  if (model.poseCount() == 0) return blocks;
  blocks.push_back({0, -1, -model.easeIn(), 0.0});
  for (const CurveSegment& s : model.segments()) blocks.push_back({s.pose, s.index, s.start, s.end});
  return blocks;
}

QString blockTitle(const CurvesModel& model, const PoseBlock& block) {
  const auto& poses = model.motion().poses;
  if (block.pose < 0 || block.pose >= static_cast<int>(poses.size())) return {};
  const QString name = QString::fromStdString(poses[static_cast<std::size_t>(block.pose)].name);
  return name.isEmpty() ? QString::number(block.pose + 1) : QStringLiteral("%1 %2").arg(block.pose + 1).arg(name);
}

QString blockDetail(const CurvesModel& model, const PoseBlock& block) {
  if (block.easeIn())
    return QStringLiteral("ease-in ≥ %1 s").arg(std::max(model.easeIn(), 0.0), 0, 'f', 2);
  const CurveSegment s = model.segment(block.segment);
  QString out = QStringLiteral("%1 s · %2").arg(s.nominalEnd - s.start, 0, 'f', 2).arg(text(kme::to_string(s.kind)));
  if (s.stretched) {
    out += QStringLiteral(" ×%1").arg((s.end - s.start) / std::max(1e-9, s.nominalEnd - s.start), 0, 'f', 2);
    if (s.limitingJoint >= 0) out += QStringLiteral(" ") + QString::fromStdString(model.robot().joints[s.limitingJoint].name);
  }
  return out;
}

QString describeFindingsAt(const std::vector<kme::Finding>& findings, const CurvesMapping& map, double x, int lines) {
  QStringList out;
  int more = 0;
  for (const FindingBar& bar : findingBars(findings, map))
    if (x >= bar.x0 - 1 && x <= bar.x1 + 1) {
      for (int i : bar.findings) {
        double x0 = 0, x1 = 0;
        const auto& f = findings[static_cast<std::size_t>(i)];
        if (!spanOf(f, map, 6.0, x0, x1) || x < x0 - 1 || x > x1 + 1) continue;  // in the bar, not under the mouse
        if (out.size() < lines) out << QString::fromStdString(f.message);
        else ++more;
      }
      if (out.isEmpty())  // between the findings of a merged bar: the bar's kinds
        out << QStringLiteral("%1 findings here (%2): zoom in with the wheel to tell them apart")
                   .arg(bar.findings.size())
                   .arg(bar.kinds.join(QStringLiteral(", ")));
    }
  if (more > 0) out << QStringLiteral("… and %1 more").arg(more);
  return out.join(QLatin1Char('\n'));
}

// ---- painting --------------------------------------------------------------------------------

void paintFindingLane(QPainter& p, const CurvesMapping& map, const std::vector<kme::Finding>& findings, const QFont& font) {
  p.save();
  p.fillRect(map.findings, laneFill);
  const QFontMetrics fm(font);
  p.setFont(font);
  for (const FindingBar& bar : findingBars(findings, map)) {
    const QRectF r(bar.x0, map.findings.top() + 2, bar.x1 - bar.x0, map.findings.height() - 4);
    p.fillRect(r, barFill);
    const QString label = fm.elidedText(bar.kinds.join(QStringLiteral(" · ")), Qt::ElideRight, static_cast<int>(r.width() - 4));
    if (label.size() < 2) continue;  // no room for a word
    p.setPen(barText);
    p.drawText(r.adjusted(2, 0, -2, 0), Qt::AlignLeft | Qt::AlignVCenter, label);
  }
  p.restore();
}

void paintPoseBlocks(QPainter& p, const CurvesMapping& map, const CurvesModel& model, int currentRow, const QFont& font) {
  p.save();
  const QFontMetrics fm(font);
  p.setFont(font);
  const double half = map.blocks.height() / 2;
  for (const PoseBlock& b : poseBlocks(model)) {
    const double x0 = std::max(map.plot.left(), map.x(b.start)), x1 = std::min(map.plot.right(), map.x(b.end));
    if (x1 <= x0 + 0.5) continue;
    const QRectF cell(x0, map.blocks.top() + 1, x1 - x0, map.blocks.height() - 2);
    const bool selected = b.pose == currentRow;
    const bool stretched = !b.easeIn() && model.segment(b.segment).stretched;
    // the ease-in hatched (a lower bound, from wherever the robot is); a stretched one in orange
    QColor fill = b.easeIn() ? QColor(238, 238, 242) : stretched ? QColor(255, 236, 214) : QColor(232, 240, 252);
    if (selected) fill = QColor(196, 214, 246);
    p.setPen(QPen(selected ? QColor(40, 80, 180) : QColor(196, 198, 208), selected ? 1.6 : 1.0));
    p.setBrush(fill);
    p.drawRect(cell.adjusted(0.5, 0.5, -0.5, -0.5));
    if (b.easeIn()) p.fillRect(cell.adjusted(1, 1, -1, -1), QBrush(QColor(200, 200, 210), Qt::BDiagPattern));
    const int room = static_cast<int>(cell.width() - 6);
    if (room < fm.horizontalAdvance(QStringLiteral("99"))) continue;
    p.setPen(selected ? QColor(10, 30, 110) : QColor(40, 44, 60));
    p.drawText(QRectF(cell.left() + 3, cell.top(), cell.width() - 6, half), Qt::AlignLeft | Qt::AlignVCenter,
               fm.elidedText(blockTitle(model, b), Qt::ElideRight, room));
    p.setPen(stretched ? QColor(170, 90, 10) : QColor(90, 96, 120));
    p.drawText(QRectF(cell.left() + 3, cell.top() + half - 1, cell.width() - 6, half), Qt::AlignLeft | Qt::AlignVCenter,
               fm.elidedText(blockDetail(model, b), Qt::ElideRight, room));
  }
  p.restore();
}

}  // namespace kme::editor
