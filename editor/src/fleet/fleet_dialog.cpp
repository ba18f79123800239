#include "fleet_dialog.hpp"

#include <QAction>
#include <QApplication>
#include <QHBoxLayout>
#include <QSpinBox>
#include <QDialogButtonBox>
#include <QLabel>
#include <QMenu>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QVBoxLayout>

#include "document.hpp"
#include "kme/client/fleet.hpp"
#include "main_window.hpp"
#include "panels/message_panel.hpp"
#include "robot_controller.hpp"
#include "robot_link.hpp"
#ifdef KME_HAVE_DDS
#include "kme/server/dds_discovery.hpp"
#endif

namespace kme::editor {

FleetDialog::FleetDialog(MainWindow* window) : QDialog(window), window_(window) {
  setWindowTitle(QStringLiteral("Play on Several Robots"));
  setObjectName(QStringLiteral("fleetDialog"));
  auto* layout = new QVBoxLayout(this);
  auto* intro = new QLabel(QStringLiteral(
      "The open motion starts on every kme-server below at one agreed moment (their clocks measured against this "
      "machine's). One HOST:PORT per line; each robot must have the motion's joints."));
  intro->setWordWrap(true);
  layout->addWidget(intro);
  addresses_ = new QPlainTextEdit;
  addresses_->setObjectName(QStringLiteral("fleetAddresses"));
  addresses_->setPlaceholderText(QStringLiteral("robot1:50000\nrobot2:50000"));
  if (const QString connected = window->link()->endpoint(); !connected.isEmpty()) addresses_->setPlainText(connected);
  layout->addWidget(addresses_, 1);
#ifdef KME_HAVE_DDS
  // every kme-server --dds announces itself on its domain (docs/ros2.md)
  auto* row = new QHBoxLayout;
  row->addWidget(new QLabel(QStringLiteral("DDS domain")));
  domain_ = new QSpinBox;
  domain_->setObjectName(QStringLiteral("fleetDomain"));
  domain_->setRange(0, 232);
  domain_->setValue(qEnvironmentVariableIntValue("ROS_DOMAIN_ID"));
  row->addWidget(domain_);
  find_ = new QPushButton(QStringLiteral("&Find Servers"));
  find_->setObjectName(QStringLiteral("fleetFind"));
  find_->setToolTip(QStringLiteral("add every kme-server started with --dds --domain N (listens 1.5 s)"));
  row->addWidget(find_);
  row->addStretch(1);
  layout->addLayout(row);
  connect(find_, &QPushButton::clicked, this, &FleetDialog::findServers);
#endif
  status_ = new QLabel(QStringLiteral("Not started."));
  status_->setObjectName(QStringLiteral("fleetStatus"));
  status_->setWordWrap(true);
  status_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  status_->setMinimumHeight(4 * fontMetrics().lineSpacing());  // fixed room: nothing moves when it grows
  status_->setAlignment(Qt::AlignTop | Qt::AlignLeft);
  layout->addWidget(status_);
  auto* buttons = new QDialogButtonBox;
  play_ = buttons->addButton(QStringLiteral("&Play on All"), QDialogButtonBox::ActionRole);
  play_->setObjectName(QStringLiteral("fleetPlay"));
  stop_ = buttons->addButton(QStringLiteral("&Stop All"), QDialogButtonBox::ActionRole);
  stop_->setObjectName(QStringLiteral("fleetStop"));
  stop_->setEnabled(false);
  buttons->addButton(QDialogButtonBox::Close);
  layout->addWidget(buttons);
  connect(play_, &QPushButton::clicked, this, &FleetDialog::startPlaying);
  connect(stop_, &QPushButton::clicked, this, &FleetDialog::stopPlaying);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  resize(560, 320);
}

FleetDialog::~FleetDialog() {
  stopRequested_ = true;
  if (worker_.joinable()) worker_.join();
}

void FleetDialog::say(const QString& text, bool error) {
  status_->setText(text);
  window_->messages()->add(QStringLiteral("Several robots: ") + text, error);
}

void FleetDialog::startPlaying() {
  if (playing()) return;
  if (worker_.joinable()) worker_.join();
  std::vector<std::string> servers;
  for (const QString& line : addresses_->toPlainText().split('\n', Qt::SkipEmptyParts))
    if (const QString a = line.trimmed(); !a.isEmpty()) servers.push_back(a.toStdString());
  const kme::Motion motion = window_->document()->motion();
  if (servers.empty()) return say(QStringLiteral("no server given: one HOST:PORT per line"), true);
  if (motion.poses.empty()) return say(QStringLiteral("the motion has no poses; nothing to play"), true);
  const double scale = window_->controller()->timeScale();
  stopRequested_ = false;
  finished_ = false;
  play_->setEnabled(false);
  stop_->setEnabled(true);
  status_->setText(QStringLiteral("Connecting to %1 servers…").arg(servers.size()));
  worker_ = std::thread([this, servers, motion, scale] {
    // what the thread says, in the dialog's thread
    const auto post = [this](const QString& text, bool error, bool done, bool completed = false) {
      QMetaObject::invokeMethod(this, [this, text, error, done, completed] {
        say(text, error);
        if (!done) return;
        play_->setEnabled(true);
        stop_->setEnabled(false);
        emit finished(completed, text);
      }, Qt::QueuedConnection);
    };
    const auto end = [&](const QString& text, bool error, bool completed = false) {
      finished_ = true;
      post(text, error, true, completed);
    };
    client::FleetPlayer fleet;
    for (const auto& address : servers)
      if (auto added = fleet.add(address, "kme-editor (several robots)"); !added)
        return end(QString::fromStdString(added.error().message()), true);
    // the motion as the editor has it: for robots with its joints, by name and order
    const auto motion_for = [&](const client::ServerInfo& info, std::string* why) -> std::optional<kme::Motion> {
      if (info.joints != motion.joints) {
        *why = "its robot " + info.robot + " has other joints than the motion's (" + std::to_string(info.joints.size()) +
               " against " + std::to_string(motion.joints.size()) + ", or in another order)";
        return std::nullopt;
      }
      return motion;
    };
    // the user asked these robots to move: the fleet takes control of each
    if (auto up = fleet.upload(motion_for, true); !up) return end(QString::fromStdString(up.error().message()), true);
    if (auto started = fleet.start(scale, kme::default_approach_scale); !started)
      return end(QString::fromStdString(started.error().message()), true);
    post(QString::fromStdString(fleet.schedule()), false, false);
    while (fleet.running()) {
      if (stopRequested_) {
        fleet.stop();
        return end(QStringLiteral("stopped on every server; the robots hold their poses"), false);
      }
      if (auto polled = fleet.poll(client::Millis(10)); !polled)
        return end(QString::fromStdString(polled.error().message()), true);
    }
    for (const auto& m : fleet.members()) m->connection.disconnect();
    end(QString::fromStdString(fleet.report()), false, fleet.completed());
  });
}

void FleetDialog::stopPlaying() { stopRequested_ = true; }

void FleetDialog::findServers() {
#ifdef KME_HAVE_DDS
  // (1.5 s on the GUI thread, as a modal wait: the user asked and waits for the list)
  QApplication::setOverrideCursor(Qt::WaitCursor);
  std::string error;
  const auto found = kme::server::discover_servers(domain_->value(), 1.5, &error);
  QApplication::restoreOverrideCursor();
  if (!error.empty()) return say(QString::fromStdString(error), true);
  QStringList have;
  for (const QString& line : addresses_->toPlainText().split('\n', Qt::SkipEmptyParts)) have << line.trimmed();
  int added = 0;
  for (const auto& a : found)
    if (!have.contains(QString::fromStdString(a))) {
      addresses_->appendPlainText(QString::fromStdString(a));
      ++added;
    }
  say(found.empty() ? QStringLiteral("no kme-server announced itself on DDS domain %1 within 1.5 s (started with --dds "
                                     "--domain %1?)").arg(domain_->value())
                    : QStringLiteral("found %1 servers on DDS domain %2 (%3 added)").arg(found.size()).arg(domain_->value()).arg(added),
      found.empty());
#endif
}

QAction* installFleet(MainWindow* window, QMenu* robotMenu) {
  auto* action = new QAction(QStringLiteral("Play on Several &Robots…"), window);
  action->setObjectName(QStringLiteral("actionPlayFleet"));
  action->setToolTip(QStringLiteral("the open motion on several kme-servers at one agreed moment (a dance)"));
  QObject::connect(action, &QAction::triggered, window, [window] {
    auto* dialog = new FleetDialog(window);
    dialog->setAttribute(Qt::WA_DeleteOnClose);
    dialog->open();
  });
  robotMenu->addSeparator();
  robotMenu->addAction(action);
  return action;
}

}  // namespace kme::editor
