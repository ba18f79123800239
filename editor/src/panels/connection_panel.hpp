// Host, port (default 50000), connect/disconnect, the connection state, the round-trip latency
// and which robot the server drives.
#pragma once

#include <QWidget>

class QLabel;
class QLineEdit;
class QPushButton;
class QSpinBox;

namespace kme::editor {

class RobotLink;
enum class LinkState;

class ConnectionPanel final : public QWidget {
  Q_OBJECT
 public:
  explicit ConnectionPanel(RobotLink* link, QWidget* parent = nullptr);
  void setEndpoint(const QString& host, int port);
  QString host() const;
  int port() const;
  QPushButton* connectButton() const { return connect_; }
  QLabel* stateLabel() const { return state_; }
  QLabel* latencyLabel() const { return latency_; }
  QPushButton* controlButton() const { return control_; }

 private:
  void onState(LinkState state, const QString& text);

  RobotLink* link_;
  QLineEdit* host_;
  QSpinBox* port_;
  QPushButton* connect_;
  QPushButton* control_;
  QLabel* state_;
  QLabel* latency_;
  QLabel* robot_;
  double shownMs_ = -1;  // the round trip the latency label shows (-1: none)
  void showLatency(double ms);
};

}  // namespace kme::editor
