#include "motion_findings.hpp"

#include "document.hpp"

namespace kme::editor {

namespace {

bool stretchable(kme::FindingKind k) {
  return k == kme::FindingKind::velocity || k == kme::FindingKind::acceleration || k == kme::FindingKind::torque;
}

}  // namespace

MotionFindings::MotionFindings(Document* document) : QObject(document), document_(document) {
  timer_.setSingleShot(true);
  timer_.setInterval(120);
  connect(&timer_, &QTimer::timeout, this, &MotionFindings::refreshNow);
  connect(document_, &Document::motionReset, this, &MotionFindings::refreshNow);
  connect(document_, &Document::robotChanged, this, &MotionFindings::refreshNow);
  connect(document_, &Document::motionEdited, this, [this] { timer_.start(); });
}

void MotionFindings::setProvider(Provider provider, Fixers fixers) {
  provider_ = std::move(provider);
  fixers_ = std::move(fixers);
  refreshNow();
}

void MotionFindings::refreshNow() {
  timer_.stop();
  const kme::Motion& motion = document_->motion();
  findings_ = provider_ && !motion.poses.empty() ? provider_(motion) : std::vector<kme::Finding>{};
  emit changed();
}

std::vector<kme::Finding> MotionFindings::forPose(int row) const {
  std::vector<kme::Finding> out;
  for (const auto& f : findings_)
    if (f.pose == row) out.push_back(f);
  return out;
}

QString MotionFindings::text(int row) const {
  QStringList lines;
  for (const auto& f : findings_)
    if (f.pose == row)
      lines << QStringLiteral("%1: %2%3")
                   .arg(QString::fromStdString(std::string(kme::to_string(f.kind))), QString::fromStdString(f.message),
                        f.fix.empty() ? QString() : QStringLiteral(" — fix: ") + QString::fromStdString(f.fix));
  return lines.join(QLatin1Char('\n'));
}

bool MotionFindings::canStretch(int row) const {
  if (!fixers_.stretch) return false;
  for (const auto& f : findings_)
    if (f.pose == row && stretchable(f.kind)) return true;
  return false;
}

bool MotionFindings::canClamp(int row) const {
  if (!fixers_.clamp) return false;
  for (const auto& f : findings_)
    if (f.pose == row && f.kind == kme::FindingKind::limit) return true;
  return false;
}

QString MotionFindings::stretchPose(int row) { return apply(fixers_.stretch, row, QStringLiteral("Stretch")); }
QString MotionFindings::clampPose(int row) { return apply(fixers_.clamp, row, QStringLiteral("Clamp")); }

QString MotionFindings::apply(const Fixer& fixer, int row, const QString& verb) {
  const kme::Motion& motion = document_->motion();
  if (!fixer) return QStringLiteral("no fixes without the robot's body model");
  if (row < 0 || row >= static_cast<int>(motion.poses.size())) return QStringLiteral("no such pose");
  QString what;
  const std::optional<kme::Motion> fixed = fixer(motion, row, &what);
  if (!fixed) return what.isEmpty() ? QStringLiteral("nothing to fix in pose %1").arg(row + 1) : what;
  // the poses it changed, replaced in one undo step
  std::vector<std::pair<int, kme::Pose>> poses;
  for (std::size_t p = 0; p < fixed->poses.size() && p < motion.poses.size(); ++p)
    if (!(fixed->poses[p] == motion.poses[p])) poses.emplace_back(static_cast<int>(p), fixed->poses[p]);
  if (poses.empty()) return QStringLiteral("nothing to fix in pose %1").arg(row + 1);
  const QString error = document_->replacePoses(std::move(poses), QStringLiteral("%1 pose %2: %3").arg(verb).arg(row + 1).arg(what));
  if (error.isEmpty()) refreshNow();
  return error;
}

}  // namespace kme::editor
