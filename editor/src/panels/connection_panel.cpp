#include "panels/connection_panel.hpp"

#include <algorithm>
#include <cmath>

#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSpinBox>

#include "robot_link.hpp"

namespace kme::editor {

ConnectionPanel::ConnectionPanel(RobotLink* link, QWidget* parent) : QWidget(parent), link_(link) {
  auto* form = new QFormLayout(this);
  form->setContentsMargins(6, 6, 6, 6);
  host_ = new QLineEdit(QStringLiteral("127.0.0.1"));
  host_->setObjectName(QStringLiteral("host"));
  port_ = new QSpinBox;
  port_->setObjectName(QStringLiteral("port"));
  port_->setRange(1, 65535);
  port_->setValue(50000);
  auto* address = new QHBoxLayout;
  address->addWidget(host_, 1);
  address->addWidget(new QLabel(QStringLiteral("port")));
  address->addWidget(port_);
  form->addRow(QStringLiteral("Server"), address);

  connect_ = new QPushButton(QStringLiteral("Connect"));
  connect_->setObjectName(QStringLiteral("connectButton"));
  control_ = new QPushButton(QStringLiteral("Take control"));
  control_->setToolTip(QStringLiteral("Take control of the robot from another client"));
  control_->setEnabled(false);
  auto* buttons = new QHBoxLayout;
  buttons->addWidget(connect_, 1);
  buttons->addWidget(control_);
  form->addRow(buttons);

  state_ = new QLabel;
  state_->setObjectName(QStringLiteral("connectionState"));
  state_->setWordWrap(true);
  latency_ = new QLabel(QStringLiteral("–"));
  latency_->setObjectName(QStringLiteral("latency"));
  // as wide as its widest figure, and fixed: a new figure (each second) lays out nothing (a layout
  // request climbs to the main window, which repaints its docks for it)
  latency_->setFixedSize(latency_->fontMetrics().horizontalAdvance(QStringLiteral("99999.9 ms round trip")) + 4,
                         latency_->sizeHint().height());
  robot_ = new QLabel(QStringLiteral("–"));
  robot_->setWordWrap(true);
  form->addRow(QStringLiteral("State"), state_);
  form->addRow(QStringLiteral("Latency"), latency_);
  form->addRow(QStringLiteral("Robot"), robot_);

  connect(connect_, &QPushButton::clicked, this, [this] {
    if (link_->state() == LinkState::disconnected) link_->connectTo(host(), port());
    else link_->disconnectFrom();
    onState(link_->state(), link_->state() == LinkState::connecting ? QStringLiteral("connecting…") : QString());
  });
  connect(host_, &QLineEdit::returnPressed, connect_, &QPushButton::click);
  connect(control_, &QPushButton::clicked, link_, &RobotLink::takeControl);
  connect(link_, &RobotLink::stateChanged, this, &ConnectionPanel::onState);
  connect(link_, &RobotLink::latencyChanged, this, &ConnectionPanel::showLatency);
  connect(link_, &RobotLink::serverInfoChanged, this, [this](const QString& robot, const QStringList& joints, const QString& v) {
    robot_->setText(QStringLiteral("%1 (%2 joints), server %3").arg(robot).arg(joints.size()).arg(v));
  });
  connect(link_, &RobotLink::controlChanged, this, [this](const QString& holder) {
    control_->setText(holder == QLatin1String("you") || holder == QLatin1String("none") ? QStringLiteral("Take control")
                                                                                          : QStringLiteral("Take control (held by %1)").arg(holder));
  });
  onState(LinkState::disconnected, QString());
}

void ConnectionPanel::setEndpoint(const QString& host, int port) {
  host_->setText(host);
  port_->setValue(port);
}
QString ConnectionPanel::host() const { return host_->text().trimmed(); }
int ConnectionPanel::port() const { return port_->value(); }

void ConnectionPanel::onState(LinkState state, const QString&) {
  static const char* colours[] = {"#909090", "#D0A000", "#20A040", "#D04020"};
  const char* colour = colours[static_cast<int>(state)];
  state_->setText(QStringLiteral("<span style='color:%1; font-size:14pt'>●</span> %2").arg(QLatin1String(colour), toString(state)));
  const bool idle = state == LinkState::disconnected;
  connect_->setText(idle ? QStringLiteral("Connect") : QStringLiteral("Disconnect"));
  host_->setEnabled(idle);
  port_->setEnabled(idle);
  control_->setEnabled(state == LinkState::connected);
  if (state != LinkState::connected) {
    latency_->setText(QStringLiteral("–"));
    shownMs_ = -1;
  }
  if (idle) robot_->setText(QStringLiteral("–"));
}

// the ping's round trip, each second: the label changes only when the figure moves by more than a
// quarter (and 0.2 ms), so an idle connection does not repaint the window every second
void ConnectionPanel::showLatency(double ms) {
  const bool moved = (ms < 0) != (shownMs_ < 0) || std::fabs(ms - shownMs_) > std::max(0.2, 0.25 * shownMs_);
  if (!moved && latency_->text() != QStringLiteral("–")) return;
  shownMs_ = ms;
  latency_->setText(ms < 0 ? QStringLiteral("no answer") : QStringLiteral("%1 ms round trip").arg(ms, 0, 'f', ms < 10 ? 2 : 1));
}

}  // namespace kme::editor
