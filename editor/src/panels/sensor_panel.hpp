// A live table of whatever sensors the robot reports (name, value), updated while connected.
#pragma once

#include <QHash>
#include <QWidget>

#include "robot_link.hpp"

class QLabel;
class QTableWidget;

namespace kme::editor {

class SensorPanel final : public QWidget {
  Q_OBJECT
 public:
  explicit SensorPanel(RobotLink* link, QWidget* parent = nullptr);
  QTableWidget* table() const { return table_; }
  int updates() const { return updates_; }

 private:
  void show(const SensorValues& values);

  QTableWidget* table_;
  QLabel* note_;
  QHash<QString, int> rowOf_;
  int updates_ = 0;
};

}  // namespace kme::editor
