#include "panels/store_scope_button.hpp"

#include <cmath>

#include <QMenu>

#include "document.hpp"
#include "robot_link.hpp"

namespace kme::editor {

StoreScopeButton::StoreScopeButton(Document* document, RobotLink* link, QWidget* parent)
    : QToolButton(parent), document_(document), link_(link) {
  setObjectName(QStringLiteral("storeScope"));
  setPopupMode(QToolButton::InstantPopup);
  setMinimumHeight(28);
  auto* menu = new QMenu(this);
  connect(menu, &QMenu::aboutToShow, this, &StoreScopeButton::fillMenu);
  setMenu(menu);
  connect(link_, &RobotLink::stiffnessChanged, this, &StoreScopeButton::refresh);
  connect(link_, &RobotLink::stateChanged, this, &StoreScopeButton::refresh);
  connect(document_, &Document::robotChanged, this, [this] {
    chains_.clear();
    if (scope_ == Scope::chains) scope_ = Scope::all;
    refresh();
  });
  refresh();
}

void StoreScopeButton::setScope(Scope scope) {
  scope_ = scope;
  refresh();
}

void StoreScopeButton::setChosenChains(const QStringList& chains) {
  chains_ = chains;
  scope_ = Scope::chains;
  refresh();
}

void StoreScopeButton::fillMenu() {
  auto* m = menu();
  m->clear();
  auto radio = [&](const QString& text, Scope s, const QString& tip) {
    auto* a = m->addAction(text);
    a->setCheckable(true);
    a->setChecked(scope_ == s);
    a->setToolTip(tip);
    connect(a, &QAction::triggered, this, [this, s] { setScope(s); });
  };
  radio(QStringLiteral("All joints"), Scope::all, QStringLiteral("every pose stores every joint"));
  radio(QStringLiteral("Stiff joints only"), Scope::stiff,
        QStringLiteral("poses store the joints whose stiffness is on (all joints while not connected)"));
  m->addSection(QStringLiteral("Chosen chains"));
  for (const auto& chain : document_->robot().chains) {
    const QString name = QString::fromStdString(chain.name);
    auto* a = m->addAction(name);
    a->setCheckable(true);
    a->setChecked(scope_ == Scope::chains && chains_.contains(name));
    connect(a, &QAction::toggled, this, [this, name](bool on) {
      QStringList next = scope_ == Scope::chains ? chains_ : QStringList();
      next.removeAll(name);
      if (on) next << name;
      setChosenChains(next);
    });
  }
}

void StoreScopeButton::refresh() {
  const auto& robot = document_->robot();
  std::vector<bool> mask(robot.size(), true);
  QString text = QStringLiteral("Store: all joints");
  if (scope_ == Scope::stiff) {
    const auto& stiffness = link_->stiffness();
    bool known = link_->isConnected() && stiffness.size() == robot.size();
    for (std::size_t j = 0; known && j < robot.size(); ++j) mask[j] = std::isfinite(stiffness[j]) && stiffness[j] > 0;
    text = known ? QStringLiteral("Store: stiff joints (%1)").arg(std::count(mask.begin(), mask.end(), true))
                 : QStringLiteral("Store: stiff joints (offline: all)");
  } else if (scope_ == Scope::chains) {
    for (std::size_t j = 0; j < robot.size(); ++j) mask[j] = chains_.contains(QString::fromStdString(robot.joints[j].chain));
    text = chains_.isEmpty() ? QStringLiteral("Store: no chain chosen") : QStringLiteral("Store: %1").arg(chains_.join(QStringLiteral(", ")));
  }
  setText(text + QStringLiteral(" ▾"));
  setToolTip(QStringLiteral("which joints Store, Insert, Capture and Update write; a new pose leaves the others unset "
                            "(playback holds them where they are), Update leaves them as they were"));
  document_->setStoreMask(std::move(mask));
}

}  // namespace kme::editor
