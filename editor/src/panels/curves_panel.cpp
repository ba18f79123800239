#include "panels/curves_panel.hpp"

#include <algorithm>
#include <cmath>

#include <QHBoxLayout>
#include <QLabel>
#include <QListWidget>
#include <QPainter>
#include <QPixmap>
#include <QSplitter>
#include <QToolButton>
#include <QVBoxLayout>

#include "curves_view.hpp"
#include "document.hpp"
#include "robot_controller.hpp"
#include "robot_link.hpp"
#include "scrubber.hpp"

namespace kme::editor {

CurvesPanel::CurvesPanel(Document* document, RobotLink* link, RobotController* controller, QWidget* parent)
    : QWidget(parent), document_(document), controller_(controller), view_(new CurvesView(document)),
      scrubber_(new Scrubber(document, link, controller, this)), list_(new QListWidget), status_(new QLabel) {
  setObjectName(QStringLiteral("curvesPanel"));
  auto* left = new QWidget;
  auto* leftLayout = new QVBoxLayout(left);
  leftLayout->setContentsMargins(0, 0, 0, 0);
  leftLayout->setSpacing(2);
  auto* buttons = new QHBoxLayout;
  auto button = [&](const QString& text, const QString& tip) {
    auto* b = new QToolButton;
    b->setText(text);
    b->setToolTip(tip);
    buttons->addWidget(b);
    return b;
  };
  auto* moving = button(QStringLiteral("Moving"), QStringLiteral("plot the joints that move most in this motion"));
  auto* none = button(QStringLiteral("None"), QStringLiteral("plot no joint"));
  auto* fit = button(QStringLiteral("Fit"), QStringLiteral("the whole motion in time (the wheel zooms, a double-click fits)"));
  buttons->addStretch(1);
  leftLayout->addLayout(buttons);
  list_->setObjectName(QStringLiteral("curvesJoints"));
  list_->setToolTip(QStringLiteral("the joints plotted"));
  leftLayout->addWidget(list_, 1);
  left->setMinimumWidth(150);
  left->setMaximumWidth(240);

  auto* right = new QWidget;
  auto* rightLayout = new QVBoxLayout(right);
  rightLayout->setContentsMargins(0, 0, 0, 0);
  rightLayout->setSpacing(2);
  rightLayout->addWidget(view_, 1);
  status_->setObjectName(QStringLiteral("curvesStatus"));
  status_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  status_->setMinimumWidth(100);
  statusRow_ = new QHBoxLayout;
  statusRow_->setContentsMargins(0, 0, 0, 0);
  statusRow_->addWidget(status_, 1);
  rightLayout->addLayout(statusRow_);

  auto* split = new QSplitter(Qt::Horizontal);
  split->addWidget(left);
  split->addWidget(right);
  split->setStretchFactor(1, 1);
  split->setChildrenCollapsible(false);
  auto* layout = new QHBoxLayout(this);
  layout->setContentsMargins(2, 2, 2, 2);
  layout->addWidget(split);

  connect(moving, &QToolButton::clicked, this, [this] { showMovingJoints(); });
  connect(none, &QToolButton::clicked, this, [this] { showJoints({}); });
  connect(fit, &QToolButton::clicked, view_, &CurvesView::fit);
  connect(list_, &QListWidget::itemChanged, this, &CurvesPanel::onItemChanged);
  connect(view_, &CurvesView::hovered, this, [this](const QString& text) {
    if (text.isEmpty()) showPlayheadStatus();
    else status_->setText(text);
  });
  connect(view_, &CurvesView::scrubbed, this, [this](double t, bool final) {
    scrubber_->scrub(view_->model(), t, final);
    showPlayheadStatus();
  });
  connect(view_, &CurvesView::jointsShownChanged, this, &CurvesPanel::fillList);
  connect(scrubber_, &Scrubber::message, this, &CurvesPanel::message);
  connect(document_, &Document::robotChanged, this, [this] {
    fillList();
    showMovingJoints();
  });
  connect(document_, &Document::motionReset, this, [this] { showMovingJoints(); });
  connect(controller_, &RobotController::timeScaleChanged, view_, &CurvesView::setTimeScale);
  // a selected pose puts the playhead on its key (nothing moves); a playback drags it along
  connect(document_, &Document::currentRowChanged, this, [this](int row) {
    if (row >= 0 && controller_->playing() == RobotController::Playing::idle) view_->setPlayhead(view_->model().keyTime(row));
    showPlayheadStatus();
  });
  connect(controller_, &RobotController::playingChanged, this, [this](RobotController::Playing p) {
    if (p == RobotController::Playing::motion) progressPose_ = -1;
  });
  connect(link, &RobotLink::progress, this, [this](int pose, double elapsed, double) {
    if (controller_->playing() != RobotController::Playing::motion) return;
    const auto& m = view_->model();
    // approaching pose 1: the playhead crosses its ease-in block, up to 0 s (a longer ease-in, the
    // robot far away, waits there)
    if (pose == 0) {
      progressPose_ = pose;
      view_->setPlayhead(std::min(0.0, elapsed - m.easeIn()));
      return showPlayheadStatus();
    }
    // the server's clock includes the ease-in from where the robot was: re-align at every new pose
    if (pose != progressPose_) {
      progressPose_ = pose;
      progressOffset_ = m.keyTime(pose - 1) - elapsed;
    }
    view_->setPlayhead(std::clamp(elapsed + progressOffset_, m.keyTime(pose - 1), m.keyTime(pose)));
    showPlayheadStatus();
  });
  fillList();
  showMovingJoints();
  view_->setTimeScale(controller_->timeScale());
}

void CurvesPanel::fillList() {
  filling_ = true;
  const auto shown = view_->model().joints();
  list_->clear();
  const auto& robot = document_->robot();
  std::vector<bool> listed(robot.size(), false);
  auto add = [&](int j, const QString& chain) {
    auto* item = new QListWidgetItem(QString::fromStdString(robot.joints[j].name), list_);
    item->setData(Qt::UserRole, j);
    item->setToolTip(chain.isEmpty() ? item->text() : QStringLiteral("%1 (%2)").arg(item->text(), chain));
    item->setFlags(Qt::ItemIsEnabled | Qt::ItemIsUserCheckable | Qt::ItemIsSelectable);
    item->setCheckState(std::find(shown.begin(), shown.end(), j) != shown.end() ? Qt::Checked : Qt::Unchecked);
    listed[j] = true;
  };
  auto chainOf = [&](int j) { return QString::fromStdString(robot.joints[j].chain); };
  // the joints plotted first (in the legend's order), then the others by chain
  for (int j : shown) add(j, chainOf(j));
  for (const auto& chain : robot.chains)
    for (int j : chain.joints)
      if (!listed[j]) add(j, QString::fromStdString(chain.name));
  for (std::size_t j = 0; j < robot.size(); ++j)
    if (!listed[j]) add(static_cast<int>(j), {});
  filling_ = false;
  refreshSwatches();
}

void CurvesPanel::addStatusWidget(QWidget* widget, int stretch) { statusRow_->addWidget(widget, stretch); }

std::vector<int> CurvesPanel::shownJoints() const { return view_->model().joints(); }

void CurvesPanel::showJoints(const std::vector<int>& joints) {
  view_->setJoints(joints);
  fillList();
  list_->scrollToTop();
  showPlayheadStatus();
}

void CurvesPanel::showMovingJoints(int count) {
  const auto& m = document_->motion();
  std::vector<std::pair<double, int>> travel;
  for (std::size_t j = 0; j < m.joints.size(); ++j) {
    double lo = INFINITY, hi = -INFINITY;
    for (const auto& p : m.poses)
      if (j < p.values.size() && p.values[j]) {
        lo = std::min(lo, *p.values[j]);
        hi = std::max(hi, *p.values[j]);
      }
    if (hi - lo > 1e-6) travel.emplace_back(hi - lo, static_cast<int>(j));
  }
  std::stable_sort(travel.begin(), travel.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  std::vector<int> joints;
  for (std::size_t i = 0; i < travel.size() && static_cast<int>(i) < count; ++i) joints.push_back(travel[i].second);
  std::sort(joints.begin(), joints.end());
  showJoints(joints);
}

void CurvesPanel::onItemChanged(QListWidgetItem* item) {
  if (filling_) return;
  auto joints = view_->model().joints();
  const int j = item->data(Qt::UserRole).toInt();
  std::erase(joints, j);
  if (item->checkState() == Qt::Checked) joints.push_back(j);
  view_->setJoints(joints);
  refreshSwatches();
}

// a checked joint shows its curve's colour
void CurvesPanel::refreshSwatches() {
  const auto shown = view_->model().joints();
  filling_ = true;
  for (int i = 0; i < list_->count(); ++i) {
    auto* item = list_->item(i);
    auto it = std::find(shown.begin(), shown.end(), item->data(Qt::UserRole).toInt());
    QPixmap swatch(14, 14);
    swatch.fill(Qt::transparent);
    if (it != shown.end()) {
      QPainter p(&swatch);
      p.fillRect(QRect(1, 5, 12, 4), CurvesView::color(static_cast<int>(it - shown.begin())));
    }
    item->setIcon(QIcon(swatch));
  }
  filling_ = false;
}

void CurvesPanel::showPlayheadStatus() {
  const auto& m = view_->model();
  if (m.poseCount() == 0) return status_->setText(QStringLiteral("No poses"));
  const double t = view_->playhead();
  QString text = QStringLiteral("Playhead %1 s of %2 s").arg(t, 0, 'f', 2).arg(m.duration(), 0, 'f', 2);
  const int s = m.segmentAt(t);
  if (t < 0) {
    text += QStringLiteral(" · the ease-in to pose 1");
  } else if (s >= 0) {
    const auto seg = m.segment(s);
    text += QStringLiteral(" · pose %1 → %2 (%3)").arg(seg.pose).arg(seg.pose + 1).arg(QString::fromStdString(std::string(kme::to_string(seg.kind))));
  }
  if (m.timeScale() != 1.0) text += QStringLiteral(" · times at playback scale × %1").arg(m.timeScale(), 0, 'f', 2);
  status_->setText(text);
}

}  // namespace kme::editor
