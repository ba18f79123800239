#include "pose_table_model.hpp"

#include <cmath>

#include <QBrush>
#include <QColor>
#include <QFont>

#include "document.hpp"

namespace kme::editor {

PoseTableModel::PoseTableModel(Document* document, QObject* parent)
    : QAbstractTableModel(parent), document_(document) {
  connect(document_, &Document::motionReset, this, [this] {
    beginResetModel();
    cursor_ = -1;
    endResetModel();
  });
  connect(document_, &Document::robotChanged, this, [this] {
    beginResetModel();
    endResetModel();
  });
  connect(document_, &Document::motionEdited, this, &PoseTableModel::onMotionEdited);
}

void PoseTableModel::onMotionEdited(int, bool structural) {
  if (structural) {
    beginResetModel();
    if (cursor_ >= rowCount()) cursor_ = -1;
    endResetModel();
  } else if (rowCount() > 0) {
    emit dataChanged(index(0, 0), index(rowCount() - 1, columnCount() - 1));
  }
}

int PoseTableModel::rowCount(const QModelIndex& parent) const {
  return parent.isValid() ? 0 : document_->poseCount();
}

int PoseTableModel::columnCount(const QModelIndex& parent) const {
  return parent.isValid() ? 0 : firstJointColumn + static_cast<int>(document_->motion().joints.size());
}

QVariant PoseTableModel::data(const QModelIndex& index, int role) const {
  if (!index.isValid() || index.row() >= rowCount()) return {};
  const auto& pose = document_->motion().poses[index.row()];
  const int c = index.column();
  if (role == Qt::DisplayRole || role == Qt::EditRole) {
    if (c == nameColumn) return QString::fromStdString(pose.name);
    if (c == timeColumn) return role == Qt::EditRole ? QVariant(pose.time) : QVariant(QString::number(pose.time, 'f', 2));
    const auto& v = pose.values.at(c - firstJointColumn);
    if (!v) return role == Qt::EditRole ? QVariant() : QVariant(QStringLiteral("–"));
    return role == Qt::EditRole ? QVariant(*v) : QVariant(QString::number(*v, 'f', 3));
  }
  if (role == Qt::TextAlignmentRole && c >= timeColumn) return int(Qt::AlignRight | Qt::AlignVCenter);
  // values this pose changes (against the pose before it) stand out
  if (role == Qt::ForegroundRole && c >= firstJointColumn && index.row() > 0 && index.row() != cursor_) {
    const auto& v = pose.values.at(c - firstJointColumn);
    const auto& before = document_->motion().poses[index.row() - 1].values.at(c - firstJointColumn);
    if (v && (!before || std::abs(*v - *before) > 1e-9)) return QBrush(QColor(0x10, 0x40, 0xC0));
  }
  if (role == Qt::BackgroundRole && index.row() == cursor_) return QBrush(QColor(0xFF, 0xE0, 0x70));
  if (role == Qt::FontRole && index.row() == cursor_) {
    QFont f;
    f.setBold(true);
    return f;
  }
  if (role == Qt::ToolTipRole && c >= firstJointColumn) {
    const auto& v = pose.values.at(c - firstJointColumn);
    return QStringLiteral("%1: %2").arg(QString::fromStdString(document_->motion().joints[c - firstJointColumn]),
                                        v ? QString::number(*v, 'f', 6) + QStringLiteral(" rad") : QStringLiteral("not set (holds)"));
  }
  if (role == Qt::ToolTipRole && c == timeColumn) return QStringLiteral("transition time from the previous pose (s)");
  return {};
}

QVariant PoseTableModel::headerData(int section, Qt::Orientation orientation, int role) const {
  if (orientation == Qt::Vertical) {
    if (role == Qt::DisplayRole) return section == cursor_ ? QStringLiteral("▶ %1").arg(section + 1) : QString::number(section + 1);
    return {};
  }
  if (role != Qt::DisplayRole && role != Qt::ToolTipRole) return {};
  if (section == nameColumn) return QStringLiteral("Name");
  if (section == timeColumn) return role == Qt::ToolTipRole ? QStringLiteral("transition time from the previous pose") : QStringLiteral("Time (s)");
  const auto& joints = document_->motion().joints;
  int j = section - firstJointColumn;
  if (j < 0 || j >= static_cast<int>(joints.size())) return {};
  const QString name = QString::fromStdString(joints[j]);
  if (role == Qt::ToolTipRole) return name;
  // "LShoulderPitch" on two lines ("LShoulder" / "Pitch") so more columns fit
  for (int i = 2; i < name.size(); ++i)
    if (name[i].isUpper() && name[i - 1].isLower()) return name.left(i) + QLatin1Char('\n') + name.mid(i);
  return name;
}

Qt::ItemFlags PoseTableModel::flags(const QModelIndex& index) const {
  if (!index.isValid()) return Qt::NoItemFlags;
  return Qt::ItemIsSelectable | Qt::ItemIsEnabled | Qt::ItemIsEditable;
}

bool PoseTableModel::setData(const QModelIndex& index, const QVariant& value, int role) {
  if (!index.isValid() || role != Qt::EditRole) return false;
  const int row = index.row(), c = index.column();
  if (c == nameColumn) {
    QString name = value.toString().trimmed();
    if (name == QString::fromStdString(document_->motion().poses[row].name)) return false;
    return document_->renamePose(row, name).isEmpty();
  }
  bool ok = false;
  double v = value.toDouble(&ok);
  if (!ok) return false;
  if (c == timeColumn) {
    if (v == document_->motion().poses[row].time) return false;
    return document_->retimePose(row, v).isEmpty();
  }
  return document_->setPoseValue(row, c - firstJointColumn, v).isEmpty();
}

void PoseTableModel::setCursorRow(int row) {
  if (row == cursor_) return;
  int old = cursor_;
  cursor_ = row;
  for (int r : {old, row})
    if (r >= 0 && r < rowCount()) {
      emit dataChanged(index(r, 0), index(r, columnCount() - 1));
      emit headerDataChanged(Qt::Vertical, r, r);
    }
}

}  // namespace kme::editor
