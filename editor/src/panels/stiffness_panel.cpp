#include "panels/stiffness_panel.hpp"

#include <algorithm>
#include <cmath>

#include <QButtonGroup>
#include <QCheckBox>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QRadioButton>
#include <QToolButton>
#include <QVBoxLayout>

#include "document.hpp"
#include "robot_link.hpp"

namespace kme::editor {

StiffnessPanel::StiffnessPanel(Document* document, RobotLink* link, QWidget* parent)
    : QWidget(parent), document_(document), link_(link) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(6, 6, 6, 6);
  auto* all = new QHBoxLayout;
  all->addWidget(new QLabel(QStringLiteral("Whole robot:")));
  on_ = new QRadioButton(QStringLiteral("stiff (on)"));
  on_->setObjectName(QStringLiteral("stiffnessOn"));
  off_ = new QRadioButton(QStringLiteral("limp (off)"));
  off_->setObjectName(QStringLiteral("stiffnessOff"));
  auto* group = new QButtonGroup(this);
  group->setExclusive(false);  // both unchecked when only some chains are stiff
  group->addButton(on_);
  group->addButton(off_);
  all->addWidget(on_);
  all->addWidget(off_);
  all->addStretch(1);
  layout->addLayout(all);
  chainArea_ = new QWidget;
  layout->addWidget(chainArea_);
  new QGridLayout(chainArea_);
  chainArea_->layout()->setContentsMargins(0, 0, 0, 0);
  note_ = new QLabel;
  note_->setWordWrap(true);
  note_->setStyleSheet(QStringLiteral("color: #606060;"));
  layout->addWidget(note_);

  connect(on_, &QRadioButton::clicked, this, [this] { setAll(true); });
  connect(off_, &QRadioButton::clicked, this, [this] { setAll(false); });
  connect(document_, &Document::robotChanged, this, &StiffnessPanel::rebuild);
  connect(link_, &RobotLink::stiffnessChanged, this, &StiffnessPanel::refresh);
  connect(link_, &RobotLink::stateChanged, this, &StiffnessPanel::refresh);
  rebuild();
}

void StiffnessPanel::rebuild() {
  for (auto* c : chains_) delete c;
  chains_.clear();
  for (auto* r : records_) delete r;
  records_.clear();
  auto* grid = static_cast<QGridLayout*>(chainArea_->layout());
  const auto& robot = document_->robot();
  for (std::size_t c = 0; c < robot.chains.size(); ++c) {
    const auto& chain = robot.chains[c];
    auto* box = new QCheckBox(QString::fromStdString(chain.name));
    box->setObjectName(QStringLiteral("stiff_") + QString::fromStdString(chain.name));
    const QColor colour(chain.color.r, chain.color.g, chain.color.b);
    box->setStyleSheet(QStringLiteral("QCheckBox { color: %1; font-weight: bold; }").arg(colour.darker(140).name()));
    box->setToolTip(QStringLiteral("stiffness of the %1 chain (%2 joints)").arg(box->text()).arg(chain.joints.size()));
    // a small body, as in the joint area: the robot's right side on the left of the screen
    const int col = chain.side == "right" ? 0 : chain.side == "left" ? 2 : 1;
    int row = 0;
    while (grid->itemAtPosition(row, 2 * col)) ++row;
    row = std::max(row, chain.row);
    while (grid->itemAtPosition(row, 2 * col)) ++row;
    grid->addWidget(box, row, 2 * col);
    const int index = static_cast<int>(c);
    connect(box, &QCheckBox::clicked, this, [this, index](bool on) { setChain(index, on); });
    chains_.push_back(box);
    // beside it, whether Record records the chain (limp while recording, stiff again after)
    auto* rec = new QToolButton;
    rec->setObjectName(QStringLiteral("record_") + QString::fromStdString(chain.name));
    rec->setCheckable(true);
    rec->setAutoRaise(true);
    rec->setMaximumHeight(box->sizeHint().height());  // the rows stay as tall as the check boxes
    rec->setText(QStringLiteral("●"));
    rec->setStyleSheet(QStringLiteral("QToolButton { color: #B8B8B8; padding: 0 2px; } QToolButton:checked { color: #D02020; }"));
    rec->setToolTip(QStringLiteral("record %1: Record makes it limp after a countdown, records it as you move it by "
                                   "hand, and makes it stiff again").arg(box->text()));
    connect(rec, &QToolButton::toggled, this, &StiffnessPanel::recordChainsChanged);
    grid->addWidget(rec, row, 2 * col + 1);
    records_.push_back(rec);
  }
  refresh();
  emit recordChainsChanged();
}

std::vector<int> StiffnessPanel::recordChains() const {
  std::vector<int> out;
  for (std::size_t c = 0; c < records_.size(); ++c)
    if (records_[c]->isChecked()) out.push_back(static_cast<int>(c));
  return out;
}

void StiffnessPanel::setRecordChains(const std::vector<int>& chains) {
  for (std::size_t c = 0; c < records_.size(); ++c)
    records_[c]->setChecked(std::find(chains.begin(), chains.end(), static_cast<int>(c)) != chains.end());
}

void StiffnessPanel::refresh() {
  updating_ = true;
  const bool connected = link_->isConnected();
  const auto& s = link_->stiffness();
  const auto& robot = document_->robot();
  int stiffJoints = 0, known = 0;
  for (std::size_t c = 0; c < chains_.size() && c < robot.chains.size(); ++c) {
    bool all = !robot.chains[c].joints.empty();
    for (int j : robot.chains[c].joints) {
      bool stiff = j < static_cast<int>(s.size()) && s[j] > 0;
      all = all && stiff;
    }
    chains_[c]->setChecked(connected && all);
    chains_[c]->setEnabled(connected);
  }
  for (double v : s) {
    if (std::isfinite(v)) ++known;
    if (v > 0) ++stiffJoints;
  }
  on_->setEnabled(connected);
  off_->setEnabled(connected);
  on_->setChecked(connected && known > 0 && stiffJoints == known);
  off_->setChecked(connected && known > 0 && stiffJoints == 0);
  if (!connected) note_->setText(QStringLiteral("Connect to a robot to change stiffness."));
  else if (stiffJoints == 0) note_->setText(QStringLiteral("Limp: sliders do not move the robot; move it by hand and Capture."));
  else note_->setText(QStringLiteral("Slider changes go to the stiff joints at once."));
  updating_ = false;
}

void StiffnessPanel::setAll(bool on) {
  if (updating_) return;
  // stiffening holds each joint where it is (the server's limp targets follow the measured
  // angles, and so do the sliders): nothing moves
  link_->setStiffnessAll(on);
}

void StiffnessPanel::setChain(int chain, bool on) {
  if (updating_) return;
  const auto& c = document_->robot().chains.at(chain);
  link_->setStiffnessChain(QString::fromStdString(c.name), c.joints, on);
}

}  // namespace kme::editor
