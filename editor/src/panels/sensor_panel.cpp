#include "panels/sensor_panel.hpp"

#include "number_text.hpp"

#include <QHeaderView>
#include <QLabel>
#include <QTableWidget>
#include <QVBoxLayout>

namespace kme::editor {

SensorPanel::SensorPanel(RobotLink* link, QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  note_ = new QLabel(QStringLiteral("Not connected: no sensor data."));
  note_->setWordWrap(true);
  note_->setStyleSheet(QStringLiteral("color: #606060;"));
  layout->addWidget(note_);
  table_ = new QTableWidget(0, 2);
  table_->setObjectName(QStringLiteral("sensors"));
  table_->setHorizontalHeaderLabels({QStringLiteral("Sensor"), QStringLiteral("Value")});
  table_->horizontalHeader()->setSectionResizeMode(0, QHeaderView::Stretch);
  table_->horizontalHeader()->setSectionResizeMode(1, QHeaderView::ResizeToContents);
  table_->verticalHeader()->hide();
  table_->verticalHeader()->setDefaultSectionSize(20);
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->setSelectionMode(QAbstractItemView::NoSelection);
  layout->addWidget(table_, 1);
  connect(link, &RobotLink::sensorsChanged, this, &SensorPanel::show);
  connect(link, &RobotLink::stateChanged, this, [this](LinkState s, const QString&) {
    if (s == LinkState::connected) {
      note_->setText(QStringLiteral("Waiting for sensor data…"));
      return;
    }
    table_->setRowCount(0);
    rowOf_.clear();
    note_->setText(s == LinkState::reconnecting ? QStringLiteral("The server is gone: sensor data stopped.")
                                                : QStringLiteral("Not connected: no sensor data."));
  });
}

void SensorPanel::show(const SensorValues& values) {
  ++updates_;
  note_->setText(values.empty() ? QStringLiteral("This robot backend reports no sensors.")
                                : QStringLiteral("%1 sensors, updated 5 times a second").arg(values.size()));
  for (const auto& [name, value] : values) {
    auto it = rowOf_.find(name);
    int row;
    if (it == rowOf_.end()) {
      row = table_->rowCount();
      table_->insertRow(row);
      table_->setItem(row, 0, new QTableWidgetItem(name));
      auto* item = new QTableWidgetItem;
      item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
      table_->setItem(row, 1, item);
      rowOf_.insert(name, row);
    } else {
      row = *it;
    }
    table_->item(row, 1)->setText(fixedText(value, 3));
  }
}

}  // namespace kme::editor
