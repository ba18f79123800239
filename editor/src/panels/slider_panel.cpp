#include "panels/slider_panel.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <tuple>

#include <QComboBox>
#include <QCoreApplication>
#include <QDoubleSpinBox>
#include <QScrollBar>
#include <QTimer>
#include <QWheelEvent>
#include <QGridLayout>
#include <QGroupBox>
#include <QLabel>
#include <QPainter>
#include <QStyleOptionSlider>
#include <QScrollArea>
#include <QResizeEvent>
#include <QSettings>
#include <QSignalBlocker>
#include <QToolButton>
#include <QSlider>
#include <QVBoxLayout>

#include "document.hpp"
#include "robot_sync.hpp"

namespace kme::editor {

namespace {
QColor toQColor(const kme::Color& c) { return QColor(c.r, c.g, c.b); }

// grid column of a chain: the robot faces the user, so its right side is on the screen's left
int columnOf(const kme::Chain& chain) {
  if (chain.side == "right") return 0;
  if (chain.side == "left") return 2;
  return 1;
}

QString sideText(const kme::Chain& chain) {
  if (chain.side == "right") return QStringLiteral(" — robot's right");
  if (chain.side == "left") return QStringLiteral(" — robot's left");
  return {};
}

// a slider with a mark under its groove: where the robot's joint is commanded
class MarkedSlider final : public QSlider {
 public:
  MarkedSlider() : QSlider(Qt::Horizontal) {}
  void setMark(double value) {  // slider units; NaN: none
    if (value == mark_ || (std::isnan(value) && std::isnan(mark_))) return;
    mark_ = value;
    update();
  }

 protected:
  void paintEvent(QPaintEvent* event) override {
    QSlider::paintEvent(event);
    if (!std::isfinite(mark_)) return;
    QStyleOptionSlider opt;
    initStyleOption(&opt);
    const QRect groove = style()->subControlRect(QStyle::CC_Slider, &opt, QStyle::SC_SliderGroove, this);
    const QRect handle = style()->subControlRect(QStyle::CC_Slider, &opt, QStyle::SC_SliderHandle, this);
    const int span = groove.width() - handle.width();
    const int v = static_cast<int>(std::lround(std::clamp(mark_, double(minimum()), double(maximum()))));
    const int x = groove.x() + handle.width() / 2 + QStyle::sliderPositionFromValue(minimum(), maximum(), v, span);
    QPainter p(this);
    p.setRenderHint(QPainter::Antialiasing);
    p.setPen(Qt::NoPen);
    p.setBrush(QColor(0xD0, 0x60, 0x00));
    const int y = height() - 1;
    const QPoint tri[3] = {QPoint(x - 4, y), QPoint(x + 4, y), QPoint(x, y - 6)};
    p.drawPolygon(tri, 3);
  }

 private:
  double mark_ = std::numeric_limits<double>::quiet_NaN();
};
}  // namespace

SliderPanel::SliderPanel(Document* document, QWidget* parent) : QWidget(parent), document_(document) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  scroll_ = new QScrollArea(this);
  scroll_->setWidgetResizable(true);
  scroll_->setFrameShape(QFrame::NoFrame);
  layout->addWidget(scroll_);
  connect(document_, &Document::robotChanged, this, &SliderPanel::rebuild);
  connect(document_, &Document::poseChanged, this, &SliderPanel::refreshValues);
  connect(document_, &Document::couplingsChanged, this, &SliderPanel::refreshCouplings);
  rebuild();
}

QSize SliderPanel::sizeHint() const {
  return body_ ? body_->sizeHint() + QSize(4, 4) : QWidget::sizeHint();
}

void SliderPanel::setCentreWidget(QWidget* widget) {
  centre_ = widget;
  rebuild();
}

// a chain's box in its colour; the selected one (from the 3D view) with a thicker, darker frame
QString SliderPanel::chainStyle(const QColor& colour, bool selected) {
  return QStringLiteral("QGroupBox { border: %5px solid %1; border-radius: 5px; margin-top: 0;"
                        " background: rgba(%2, %3, %4, %6); }")
      .arg(selected ? colour.darker(140).name() : colour.name())
      .arg(colour.red())
      .arg(colour.green())
      .arg(colour.blue())
      .arg(selected ? 4 : 2)
      .arg(selected ? 70 : 28);
}

QWidget* SliderPanel::chainBox(int chain) const {
  const auto& robot = document_->robot();
  if (!body_ || chain < 0 || chain >= static_cast<int>(robot.chains.size())) return nullptr;
  return body_->findChild<QWidget*>(QStringLiteral("chain_") + QString::fromStdString(robot.chains[static_cast<std::size_t>(chain)].name));
}

bool SliderPanel::isChainOpen(int chain) const {
  auto* box = chainBox(chain);
  auto* fold = box ? box->findChild<QToolButton*>() : nullptr;
  return fold && fold->isChecked();
}

void SliderPanel::setChainNote(int chain, const QString& note) {
  auto* box = chainBox(chain);
  auto* fold = box ? box->findChild<QToolButton*>() : nullptr;
  if (!fold) return;
  const auto& c = document_->robot().chains[static_cast<std::size_t>(chain)];
  const QString text = QString::fromStdString(c.name) + sideText(c) + (note.isEmpty() ? QString() : QStringLiteral("  ·  ") + note);
  if (fold->text() != text) fold->setText(text);
}

void SliderPanel::setChainOpen(int chain, bool open) {
  auto* box = chainBox(chain);
  if (auto* fold = box ? box->findChild<QToolButton*>() : nullptr) fold->setChecked(open);
}

void SliderPanel::selectChain(int chain) {
  const auto& robot = document_->robot();
  if (chain >= static_cast<int>(robot.chains.size())) chain = -1;
  selectedChain_ = chain;
  for (std::size_t c = 0; c < robot.chains.size(); ++c) {
    auto* box = chainBox(static_cast<int>(c));
    if (!box) continue;
    box->setStyleSheet(chainStyle(toQColor(robot.chains[c].color), static_cast<int>(c) == chain));
  }
  // the picked chain's sliders open and in view, all of them
  if (auto* box = chainBox(chain)) {
    setChainOpen(chain, true);
    body_->layout()->activate();
    scroll_->ensureWidgetVisible(box, 8, 8);
  }
  emit chainSelected(chain);
}

QWidget* SliderPanel::makeChainBox(int c) {
  const auto& robot = document_->robot();
  const auto& chain = robot.chains[c];
  const QColor colour = toQColor(chain.color);
  auto* box = new QGroupBox;
  const QString name = QString::fromStdString(chain.name);
  box->setObjectName(QStringLiteral("chain_") + name);
  box->setStyleSheet(chainStyle(colour, false));
  auto* outer = new QVBoxLayout(box);
  outer->setContentsMargins(6, 2, 6, 4);
  outer->setSpacing(0);
  // the chain's name folds its sliders away (kept per robot)
  auto* fold = new QToolButton;
  fold->setObjectName(QStringLiteral("fold_") + name);
  fold->setText(name + sideText(chain));
  fold->setToolTip(QStringLiteral("show or hide the sliders of %1").arg(name));
  fold->setToolButtonStyle(Qt::ToolButtonTextBesideIcon);
  fold->setArrowType(Qt::DownArrow);
  fold->setAutoRaise(true);
  fold->setCheckable(true);
  fold->setChecked(true);
  fold->setStyleSheet(QStringLiteral("QToolButton { font-weight: bold; color: %1; border: none; }").arg(colour.darker(160).name()));
  outer->addWidget(fold, 0, Qt::AlignLeft);
  auto* content = new QWidget;
  content->setObjectName(QStringLiteral("joints_") + name);
  outer->addWidget(content);
  connect(fold, &QToolButton::toggled, this, [this, content, fold](bool open) {
    content->setVisible(open);
    fold->setArrowType(open ? Qt::DownArrow : Qt::RightArrow);
    if (!updating_) saveFolds();
  });
  auto* grid = new QGridLayout(content);
  grid->setContentsMargins(2, 2, 2, 2);
  grid->setVerticalSpacing(3);
  grid->setColumnStretch(1, 1);
  int line = 0;
  for (int j : chain.joints) {
    const auto& joint = robot.joints[j];
    Row row;
    row.label = new QLabel(QString::fromStdString(joint.name));
    row.label->setStyleSheet(QStringLiteral("font-weight: normal;"));
    row.slider = new MarkedSlider;
    row.slider->setObjectName(QStringLiteral("slider_") + QString::fromStdString(joint.name));
    row.slider->setRange(static_cast<int>(std::ceil(joint.min * sliderScale)),
                         static_cast<int>(std::floor(joint.max * sliderScale)));
    const int step = joint.step > 0 ? std::max(1, static_cast<int>(std::lround(joint.step * sliderScale))) : 10;
    row.slider->setSingleStep(step);
    row.slider->setPageStep(step * 10);
    row.slider->setMinimumWidth(60);
    QPalette pal = row.slider->palette();
    pal.setColor(QPalette::Highlight, colour);
    row.slider->setPalette(pal);
    row.spin = new QDoubleSpinBox;
    row.spin->setObjectName(QStringLiteral("value_") + QString::fromStdString(joint.name));
    row.spin->setRange(joint.min, joint.max);
    row.spin->setDecimals(3);
    row.spin->setSingleStep(joint.step > 0 ? joint.step : 0.01);
    row.spin->setKeyboardTracking(false);
    row.spin->setAlignment(Qt::AlignRight);
    row.spin->setStyleSheet(QStringLiteral("font-weight: normal;"));
    const QString tip = QStringLiteral("%1: %2 … %3 rad").arg(QString::fromStdString(joint.name)).arg(joint.min, 0, 'f', 3).arg(joint.max, 0, 'f', 3);
    for (QWidget* w : {static_cast<QWidget*>(row.label), static_cast<QWidget*>(row.slider), static_cast<QWidget*>(row.spin)})
      w->setToolTip(tip);
    grid->addWidget(row.label, line, 0);
    grid->addWidget(row.slider, line, 1);
    grid->addWidget(row.spin, line, 2);
    ++line;

    connect(row.slider, &QSlider::sliderPressed, document_, &Document::beginDrag);
    connect(row.slider, &QSlider::sliderReleased, document_, &Document::endDrag);
    connect(row.slider, &QSlider::valueChanged, this, [this, j](int v) {
      if (!updating_) document_->setJoint(j, v / sliderScale);
    });
    connect(row.spin, &QDoubleSpinBox::valueChanged, this, [this, j](double v) {
      if (!updating_) document_->setJoint(j, v);
    });
    rows_[j] = row;
  }
  return box;
}

void SliderPanel::rebuild() {
  if (centre_) centre_->setParent(nullptr);  // survives the old body
  if (body_) {
    // the old widgets must not edit the new robot's joints while they wait to be deleted
    for (auto* child : body_->findChildren<QWidget*>()) child->blockSignals(true);
    scroll_->takeWidget();
    body_->deleteLater();
  }
  const auto& robot = document_->robot();
  rows_.assign(robot.size(), Row{});
  selectedChain_ = -1;
  body_ = new QWidget;
  for (std::size_t c = 0; c < robot.chains.size(); ++c)
    if (!robot.chains[c].joints.empty()) makeChainBox(static_cast<int>(c))->setParent(body_);
  bool sides = std::any_of(robot.chains.begin(), robot.chains.end(), [](const auto& c) { return c.side != "centre"; });
  const auto header = [&](const QString& text, const char* name) {
    auto* l = new QLabel(text, body_);
    l->setObjectName(QLatin1String(name));
    l->setStyleSheet(QStringLiteral("font-weight: bold; color: #404040;"));
  };
  if (sides) {
    header(QStringLiteral("◀  ROBOT'S RIGHT side"), "headerRight");
    header(QStringLiteral("front view: the robot faces you"), "headerCentre");
    header(QStringLiteral("ROBOT'S LEFT side  ▶"), "headerLeft");
  } else {
    header(QStringLiteral("%1 — %2 joints").arg(QString::fromStdString(robot.name)).arg(robot.size()), "headerCentre");
  }
  if (centre_) centre_->setParent(body_);
  restoreFolds();
  wide_ = false;
  place(wideEnough());
  scroll_->setWidget(body_);
  QTimer::singleShot(0, this, &SliderPanel::guardWheel);  // after the coupling panel rebuilt too
  refreshCouplings();
  refreshValues();
  refreshMarks();
}

int SliderPanel::wideWidth() const {
  // three columns side by side: the widest box of each column, the spacing, the scroll bar
  if (!body_) return 0;
  int widest = 0;
  for (auto* box : body_->findChildren<QGroupBox*>(Qt::FindDirectChildrenOnly)) widest = std::max(widest, box->sizeHint().width());
  if (centre_) widest = std::max(widest, centre_->sizeHint().width());
  return 3 * widest + 2 * 10 + scroll_->verticalScrollBar()->sizeHint().width() + 12;
}

bool SliderPanel::wideEnough() const { return width() >= wideWidth(); }

void SliderPanel::resizeEvent(QResizeEvent* event) {
  QWidget::resizeEvent(event);
  if (body_ && wideEnough() != wide_) place(!wide_);
}

void SliderPanel::place(bool wide) {
  // the widgets stay; only where they sit changes (a new grid)
  wide_ = wide;
  delete body_->layout();
  auto* grid = new QGridLayout(body_);
  grid->setHorizontalSpacing(10);
  grid->setVerticalSpacing(wide ? 8 : 4);
  if (!wide) grid->setContentsMargins(2, 2, 4, 2);
  const auto& robot = document_->robot();
  const auto headerLabel = [&](const char* name) { return body_->findChild<QLabel*>(QLatin1String(name), Qt::FindDirectChildrenOnly); };
  // the rows of the description, each right side, centre, left side (the robot faces you)
  std::set<int> layoutRows;
  for (const auto& c : robot.chains) layoutRows.insert(c.row);
  std::map<int, int> gridRow;
  int next = 1;
  for (int r : layoutRows) gridRow[r] = next++;
  if (!wide) {
    // one column: the chains in the robot's rows, right before left; the couplings after them
    for (const char* name : {"headerRight", "headerCentre", "headerLeft"})
      if (auto* l = headerLabel(name)) l->hide();
    std::vector<std::pair<std::pair<int, int>, std::size_t>> order;
    for (std::size_t c = 0; c < robot.chains.size(); ++c)
      if (!robot.chains[c].joints.empty()) order.push_back({{robot.chains[c].row, columnOf(robot.chains[c])}, c});
    std::stable_sort(order.begin(), order.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    int line = 0;
    for (const auto& [key, c] : order) grid->addWidget(chainBox(static_cast<int>(c)), line++, 0);
    if (centre_) {
      grid->addWidget(centre_, line++, 0);
      centre_->show();
    }
    grid->setRowStretch(line, 1);
    grid->setColumnStretch(0, 1);
    return;
  }
  const bool sides = headerLabel("headerRight") != nullptr;
  for (auto [name, col, align] : {std::tuple{"headerRight", 0, Qt::AlignLeft}, std::tuple{"headerCentre", 1, Qt::AlignHCenter},
                                  std::tuple{"headerLeft", 2, Qt::AlignRight}})
    if (auto* l = headerLabel(name)) {
      l->setAlignment(align);
      grid->addWidget(l, 0, col);
      l->show();
    }
  std::map<std::pair<int, int>, QVBoxLayout*> cells;
  for (std::size_t c = 0; c < robot.chains.size(); ++c) {
    if (robot.chains[c].joints.empty()) continue;
    auto key = std::make_pair(gridRow[robot.chains[c].row], columnOf(robot.chains[c]));
    if (!cells.count(key)) {
      cells[key] = new QVBoxLayout;
      grid->addLayout(cells[key], key.first, key.second, Qt::AlignTop);
    }
    cells[key]->addWidget(chainBox(static_cast<int>(c)));
  }

  // the centre widget goes where the torso is: the middle cells below the head that are free
  if (centre_) {
    int first = -1, span = 0;
    for (int r = 1; r < next; ++r) {
      if (cells.count({r, 1})) {
        if (first >= 0) break;
        continue;
      }
      if (first < 0) first = r;
      ++span;
    }
    if (first < 0) {
      first = next++;
      span = 1;
    }
    grid->addWidget(centre_, first, 1, span, 1, Qt::AlignTop);
    centre_->show();
  }
  grid->setRowStretch(next, 1);
  for (int col = 0; col < 3; ++col) grid->setColumnStretch(col, sides || col == 1 ? 1 : 0);
}

QString SliderPanel::foldKey() const {
  return QStringLiteral("sliders/%1/folded").arg(QString::fromStdString(document_->robot().name));
}

void SliderPanel::saveFolds() const {
  QStringList folded;
  const auto& robot = document_->robot();
  for (std::size_t c = 0; c < robot.chains.size(); ++c)
    if (chainBox(static_cast<int>(c)) && !isChainOpen(static_cast<int>(c))) folded << QString::fromStdString(robot.chains[c].name);
  QSettings().setValue(foldKey(), folded);
}

void SliderPanel::restoreFolds() {
  const QStringList folded = QSettings().value(foldKey()).toStringList();
  const auto& robot = document_->robot();
  updating_ = true;
  for (std::size_t c = 0; c < robot.chains.size(); ++c)
    setChainOpen(static_cast<int>(c), !folded.contains(QString::fromStdString(robot.chains[c].name)));
  updating_ = false;
}

void SliderPanel::guardWheel() {
  if (!body_) return;
  for (auto* w : body_->findChildren<QWidget*>()) {
    if (qobject_cast<QAbstractSlider*>(w) || qobject_cast<QAbstractSpinBox*>(w) || qobject_cast<QComboBox*>(w)) {
      w->setFocusPolicy(Qt::StrongFocus);
      w->removeEventFilter(this);
      w->installEventFilter(this);
    }
  }
}

bool SliderPanel::eventFilter(QObject* watched, QEvent* event) {
  auto* w = qobject_cast<QWidget*>(watched);
  if (event->type() == QEvent::Wheel && w && !w->hasFocus()) {
    QCoreApplication::sendEvent(scroll_->verticalScrollBar(), event);
    return true;
  }
  return QWidget::eventFilter(watched, event);
}

void SliderPanel::refreshValues() {
  updating_ = true;
  const auto& pose = document_->pose();
  for (std::size_t j = 0; j < rows_.size() && j < pose.size(); ++j) {
    if (!rows_[j].slider) continue;
    if (!rows_[j].slider->isSliderDown()) rows_[j].slider->setValue(static_cast<int>(std::lround(pose[j] * sliderScale)));
    rows_[j].spin->setValue(pose[j]);
  }
  updating_ = false;
}

void SliderPanel::setSync(RobotSync* sync) {
  sync_ = sync;
  connect(sync_, &RobotSync::changed, this, &SliderPanel::refreshMarks);
  refreshMarks();
}

void SliderPanel::refreshMarks() {
  const double none = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t j = 0; j < rows_.size(); ++j) {
    auto& row = rows_[j];
    if (!row.slider) continue;
    const double robot = sync_ ? sync_->robotValue(static_cast<int>(j)) : none;
    static_cast<MarkedSlider*>(row.slider)->setMark(std::isfinite(robot) ? robot * sliderScale : none);
    const bool different = sync_ && sync_->differs(static_cast<int>(j));
    if (different == row.different) {
      if (different) row.spin->setToolTip(QStringLiteral("the robot is commanded to %1 rad").arg(robot, 0, 'f', 3));
      continue;
    }
    row.different = different;
    row.spin->setStyleSheet(different ? QStringLiteral("font-weight: normal; background: #FFDDB0;") : QStringLiteral("font-weight: normal;"));
    row.spin->setToolTip(different ? QStringLiteral("the robot is commanded to %1 rad").arg(robot, 0, 'f', 3) : row.slider->toolTip());
  }
}

void SliderPanel::refreshCouplings() {
  const auto& robot = document_->robot();
  const auto& couplings = document_->couplings();
  for (std::size_t j = 0; j < rows_.size(); ++j) {
    if (!rows_[j].slider) continue;
    const int k = couplings.pair_of(static_cast<int>(j));
    const bool active = k >= 0 && couplings.state(k).kind != kme::CouplingKind::none;
    const bool follower = couplings.is_follower(static_cast<int>(j));
    rows_[j].slider->setEnabled(!follower);
    rows_[j].spin->setEnabled(!follower);
    QString name = QString::fromStdString(robot.joints[j].name);
    if (active) {
      const auto& p = couplings.pairs()[k];
      const int partner = p.left == static_cast<int>(j) ? p.right : p.left;
      const QString how = couplings.state(k).kind == kme::CouplingKind::mirrored ? QStringLiteral("mirrored") : QStringLiteral("matching");
      const QString other = QString::fromStdString(robot.joints[partner].name);
      rows_[j].label->setText(name + (follower ? QStringLiteral(" ⇐") : QStringLiteral(" ⇄")));
      rows_[j].label->setToolTip(follower ? QStringLiteral("%1 follows %2 (%3 coupling)").arg(name, other, how)
                                          : QStringLiteral("%1 leads %2 (%3 coupling)").arg(name, other, how));
    } else {
      rows_[j].label->setText(name);
    }
  }
}

}  // namespace kme::editor
