#include "panels/coupling_panel.hpp"

#include <QComboBox>
#include <QHBoxLayout>
#include <QPushButton>
#include <QSettings>
#include <QUndoStack>
#include <QGridLayout>
#include <QGroupBox>
#include <QLabel>
#include <QVBoxLayout>

#include "document.hpp"

namespace kme::editor {

namespace {
// "LShoulderPitch"/"RShoulderPitch" -> "ShoulderPitch"; other pairs keep both names
QString pairName(const std::string& a, const std::string& b) {
  if (a.size() > 1 && a.size() == b.size() && a.substr(1) == b.substr(1)) {
    std::string common = a.substr(1);                         // LShoulderPitch / RShoulderPitch
    if (common.size() > 1 && common[0] == '_') common.erase(0, 1);  // l_sho_pitch / r_sho_pitch (OP3, Bioloid)
    return QString::fromStdString(common);
  }
  return QString::fromStdString(a + " / " + b);
}
}  // namespace

CouplingPanel::CouplingPanel(Document* document, QWidget* parent) : QWidget(parent), document_(document) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  connect(document_, &Document::robotChanged, this, &CouplingPanel::rebuild);
  connect(document_, &Document::couplingsChanged, this, [this] {
    refresh();
    save();
  });
  rebuild();
}

static QString settingsKey(const kme::RobotDescription& robot, int left) {
  return QStringLiteral("couplings/%1/%2")
      .arg(QString::fromStdString(robot.name), QString::fromStdString(robot.joints[static_cast<std::size_t>(left)].name));
}

void CouplingPanel::save() const {
  if (restoring_) return;
  QSettings settings;
  const auto& robot = document_->robot();
  const auto& couplings = document_->couplings();
  for (std::size_t k = 0; k < couplings.pairs().size(); ++k) {
    const auto& s = couplings.state(k);
    settings.setValue(settingsKey(robot, couplings.pairs()[k].left),
                      QStringLiteral("%1,%2").arg(static_cast<int>(s.kind)).arg(s.left_dominant ? 1 : 0));
  }
}

void CouplingPanel::restore() {
  QSettings settings;
  const auto& robot = document_->robot();
  const auto& pairs = document_->couplings().pairs();
  restoring_ = true;  // (what is restored is saved already; saving half of it would lose the rest)
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const QStringList parts = settings.value(settingsKey(robot, pairs[k].left)).toString().split(QLatin1Char(','));
    if (parts.size() != 2 || kinds_[k]->property("mechanical").toBool()) continue;
    bool ok = false;
    const int kind = parts[0].toInt(&ok);
    if (!ok || kind < 0 || kind > static_cast<int>(kme::CouplingKind::mirrored)) continue;
    kme::CouplingState s;
    s.kind = static_cast<kme::CouplingKind>(kind);
    s.left_dominant = parts[1] != QLatin1String("0");
    document_->applyCouplingState(static_cast<int>(k), s);  // no undo step: the editor starts so
  }
  restoring_ = false;
  refresh();
}

void CouplingPanel::coupleAll() {
  const auto& pairs = document_->couplings().pairs();
  document_->undoStack()->beginMacro(QStringLiteral("couple all symmetric pairs"));
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    if (kinds_[k]->property("mechanical").toBool()) continue;
    kme::CouplingState s;
    s.kind = pairs[k].offered;
    s.left_dominant = true;
    document_->setCoupling(static_cast<int>(k), s);
  }
  document_->undoStack()->endMacro();
}

void CouplingPanel::uncoupleAll() {
  const auto& pairs = document_->couplings().pairs();
  document_->undoStack()->beginMacro(QStringLiteral("uncouple all pairs"));
  for (std::size_t k = 0; k < pairs.size(); ++k)
    if (!kinds_[k]->property("mechanical").toBool()) document_->setCoupling(static_cast<int>(k), kme::CouplingState{});
  document_->undoStack()->endMacro();
}

void CouplingPanel::rebuild() {
  delete body_;
  kinds_.clear();
  dominants_.clear();
  body_ = new QGroupBox(QStringLiteral("Couplings of symmetric joints"), this);
  body_->setObjectName(QStringLiteral("couplings"));
  body_->setToolTip(QStringLiteral("matching: the follower takes the same value; mirrored: the negated value.\n"
                                   "The dominant (leading) side's slider drives its partner."));
  layout()->addWidget(body_);
  auto* grid = new QGridLayout(body_);
  grid->setVerticalSpacing(2);
  grid->setHorizontalSpacing(4);  // (narrow: the panel fits a side column)
  grid->setContentsMargins(4, 4, 4, 4);
  const auto& robot = document_->robot();
  const auto& pairs = document_->couplings().pairs();
  if (pairs.empty()) {
    grid->addWidget(new QLabel(QStringLiteral("This robot offers no symmetric joint pairs.")), 0, 0);
    return;
  }
  auto head = [&](const QString& t, int col) {
    auto* l = new QLabel(t);
    l->setStyleSheet(QStringLiteral("color: #505050;"));
    grid->addWidget(l, 0, col);
  };
  // every pair at once, as the mirror map offers them
  coupleAll_ = new QPushButton(QStringLiteral("Couple all"));
  coupleAll_->setObjectName(QStringLiteral("coupleAll"));
  coupleAll_->setToolTip(QStringLiteral("couple every symmetric pair as the robot's mirror map offers it (matching or "
                                        "mirrored), the left side leading: one undo step"));
  auto* none = new QPushButton(QStringLiteral("Uncouple all"));
  none->setObjectName(QStringLiteral("uncoupleAll"));
  connect(coupleAll_, &QPushButton::clicked, this, &CouplingPanel::coupleAll);
  connect(none, &QPushButton::clicked, this, &CouplingPanel::uncoupleAll);
  auto* all = new QHBoxLayout;
  all->addWidget(coupleAll_);
  all->addWidget(none);
  all->addStretch(1);
  grid->addLayout(all, static_cast<int>(pairs.size()) + 1, 0, 1, 3);
  head(QStringLiteral("pair (L / R)"), 0);
  head(QStringLiteral("coupling"), 1);
  head(QStringLiteral("leads"), 2);
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const auto& left = robot.joints[pairs[k].left].name;
    const auto& right = robot.joints[pairs[k].right].name;
    auto* label = new QLabel(pairName(left, right));
    label->setToolTip(QString::fromStdString(left + " ↔ " + right + ", the description offers " +
                                             std::string(kme::to_string(pairs[k].offered))));
    auto* kind = new QComboBox;
    kind->setObjectName(QStringLiteral("coupling_") + label->text());
    kind->addItem(QStringLiteral("none"), static_cast<int>(kme::CouplingKind::none));
    kind->addItem(QStringLiteral("matching"), static_cast<int>(kme::CouplingKind::matching));
    kind->addItem(QStringLiteral("mirrored"), static_cast<int>(kme::CouplingKind::mirrored));
    auto* dominant = new QComboBox;
    dominant->setObjectName(QStringLiteral("dominant_") + label->text());
    // (short: the panel fits a side column)
    dominant->addItem(QStringLiteral("left"), true);
    dominant->addItem(QStringLiteral("right"), false);
    dominant->setToolTip(QStringLiteral("the leading side: its slider drives its partner's"));
    grid->addWidget(label, static_cast<int>(k) + 1, 0);
    grid->addWidget(kind, static_cast<int>(k) + 1, 1);
    grid->addWidget(dominant, static_cast<int>(k) + 1, 2);
    kinds_.push_back(kind);
    dominants_.push_back(dominant);
    // joints sharing one motor (Nao HipYawPitch) cannot be decoupled: show it, lock it
    for (const auto& d : robot.default_couplings) {
      const bool same = (d.left == pairs[k].left && d.right == pairs[k].right) ||
                        (d.left == pairs[k].right && d.right == pairs[k].left);
      if (!same || !d.mechanical) continue;
      const QString why = QStringLiteral("One motor drives both joints: the robot always moves them together.");
      for (auto* box : {kind, dominant}) {
        box->setToolTip(why);
        box->setProperty("mechanical", true);
      }
      label->setText(label->text() + QStringLiteral(" (one motor)"));
    }
    const int pair = static_cast<int>(k);
    connect(kind, &QComboBox::currentIndexChanged, this, [this, pair] { edited(pair); });
    connect(dominant, &QComboBox::currentIndexChanged, this, [this, pair] { edited(pair); });
  }
  restore();
}

void CouplingPanel::refresh() {
  updating_ = true;
  const auto& couplings = document_->couplings();
  for (std::size_t k = 0; k < kinds_.size() && k < couplings.pairs().size(); ++k) {
    const auto& s = couplings.state(k);
    kinds_[k]->setCurrentIndex(kinds_[k]->findData(static_cast<int>(s.kind)));
    dominants_[k]->setCurrentIndex(s.left_dominant ? 0 : 1);
    const bool locked = kinds_[k]->property("mechanical").toBool();
    kinds_[k]->setEnabled(!locked);
    dominants_[k]->setEnabled(!locked && s.kind != kme::CouplingKind::none);
  }
  updating_ = false;
}

void CouplingPanel::edited(int pair) {
  if (updating_) return;
  kme::CouplingState s;
  s.kind = static_cast<kme::CouplingKind>(kinds_[pair]->currentData().toInt());
  s.left_dominant = dominants_[pair]->currentData().toBool();
  document_->setCoupling(pair, s);
}

}  // namespace kme::editor
