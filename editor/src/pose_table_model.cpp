#include "pose_table_model.hpp"

#include <cmath>

#include <QBrush>
#include <QColor>
#include <QFont>
#include <QApplication>
#include <QStyle>

#include "document.hpp"
#include "number_text.hpp"
#include "kme/motion.hpp"
#include "joint_columns.hpp"
#include "motion_findings.hpp"

namespace kme::editor {

PoseTableModel::PoseTableModel(Document* document, QObject* parent)
    : QAbstractTableModel(parent), document_(document), columns_(new JointColumns(document, this)) {
  connect(columns_, &JointColumns::changed, this, [this] {
    beginResetModel();
    endResetModel();
  });
  connect(document_, &Document::motionReset, this, [this] {
    beginResetModel();
    cursor_ = -1;
    balance_ = provider_ ? provider_(document_->motion()) : std::vector<PoseBalance>{};
    endResetModel();
  });
  connect(document_, &Document::robotChanged, this, [this] {
    beginResetModel();
    endResetModel();
  });
  connect(document_, &Document::motionEdited, this, &PoseTableModel::onMotionEdited);
  // what kme check finds: a mark and the messages on the pose's row
  connect(document_->findings(), &MotionFindings::changed, this, [this] {
    if (rowCount() > 0) emit dataChanged(index(0, nameColumn), index(rowCount() - 1, nameColumn));
  });
}

void PoseTableModel::setBalanceProvider(BalanceProvider provider) {
  beginResetModel();  // the view shows the column only with a provider
  provider_ = std::move(provider);
  balance_ = provider_ ? provider_(document_->motion()) : std::vector<PoseBalance>{};
  if (balance_.size() != static_cast<std::size_t>(rowCount())) balance_.clear();
  endResetModel();
}

void PoseTableModel::refreshBalance() {
  balance_ = provider_ ? provider_(document_->motion()) : std::vector<PoseBalance>{};
  if (balance_.size() != static_cast<std::size_t>(rowCount())) balance_.clear();
  if (rowCount() > 0) emit dataChanged(index(0, balanceColumn), index(rowCount() - 1, balanceColumn));
}

void PoseTableModel::setLying(std::vector<char> lying, QString why, std::vector<std::array<double, 2>> angles) {
  lying_ = std::move(lying);
  lyingWhy_ = std::move(why);
  lyingAngles_ = std::move(angles);
  if (rowCount() > 0) emit dataChanged(index(0, balanceColumn), index(rowCount() - 1, balanceColumn));
  emit lyingChanged();
}

std::optional<std::array<double, 2>> PoseTableModel::lyingAngles(int row) const {
  if (!lying(row) || row >= static_cast<int>(lyingAngles_.size())) return std::nullopt;
  const auto& a = lyingAngles_[static_cast<std::size_t>(row)];
  if (!std::isfinite(a[0]) || !std::isfinite(a[1])) return std::nullopt;
  return a;
}

void PoseTableModel::onMotionEdited(int, bool structural) {
  if (provider_) balance_ = provider_(document_->motion());
  const bool hadLying = !lying_.empty();
  lying_.clear();  // a simulation of another motion
  lyingAngles_.clear();
  if (hadLying) emit lyingChanged();
  if (structural) {
    beginResetModel();
    if (cursor_ >= rowCount()) cursor_ = -1;
    endResetModel();
  } else if (rowCount() > 0) {
    emit dataChanged(index(0, 0), index(rowCount() - 1, columnCount() - 1));
  }
  if (columnCount() > firstJointColumn) emit headerDataChanged(Qt::Horizontal, firstJointColumn, columnCount() - 1);
}

int PoseTableModel::jointOf(int column) const {
  const int i = column - firstJointColumn;
  return i >= 0 && i < columns_->count() ? columns_->jointAt(i) : -1;
}

int PoseTableModel::columnOf(int joint) const {
  for (int i = 0; i < columns_->count(); ++i)
    if (columns_->jointAt(i) == joint) return firstJointColumn + i;
  return -1;
}

int PoseTableModel::rowCount(const QModelIndex& parent) const {
  return parent.isValid() ? 0 : document_->poseCount();
}

int PoseTableModel::columnCount(const QModelIndex& parent) const {
  return parent.isValid() ? 0 : firstJointColumn + columns_->count();
}

QVariant PoseTableModel::data(const QModelIndex& index, int role) const {
  if (!index.isValid() || index.row() >= rowCount()) return {};
  const auto& motion = document_->motion();
  const auto& pose = motion.poses[index.row()];
  const int c = index.column();
  if (c == balanceColumn) return balanceData(index.row(), role);
  if (c == nameColumn && (role == Qt::DecorationRole || role == Qt::ToolTipRole || role == Qt::BackgroundRole)) {
    const QString found = document_->findings()->text(index.row());
    if (!found.isEmpty()) {
      if (role == Qt::DecorationRole) return QApplication::style()->standardIcon(QStyle::SP_MessageBoxWarning);
      if (role == Qt::ToolTipRole) return QStringLiteral("kme check finds:\n") + found + QStringLiteral("\n(right-click: fix this)");
      if (index.row() != cursor_) return QBrush(QColor(0xFF, 0xD8, 0xD0));
    }
  }
  const int j = jointOf(c);
  if (c >= firstJointColumn && (j < 0 || j >= static_cast<int>(pose.values.size()))) return {};
  if (role == Qt::DisplayRole || role == Qt::EditRole) {
    if (c == nameColumn) return QString::fromStdString(pose.name);
    if (c == timeColumn) return role == Qt::EditRole ? QVariant(pose.time) : QVariant(QString::number(pose.time, 'f', 2));
    if (c == kindColumn) {
      if (role == Qt::EditRole) return static_cast<int>(pose.interpolation);
      return QString::fromStdString(std::string(kme::to_string(pose.interpolation))) +
             (pose.has_handles() ? QStringLiteral(" ⌇") : QString());
    }
    const auto& v = pose.values[j];
    if (!v) return role == Qt::EditRole ? QVariant(QString()) : QVariant(QString());
    return role == Qt::EditRole ? QVariant(*v) : QVariant(fixedText(*v, 3));
  }
  if (role == Qt::TextAlignmentRole && c == kindColumn) return int(Qt::AlignLeft | Qt::AlignVCenter);
  if (role == Qt::TextAlignmentRole && c >= timeColumn) return int(Qt::AlignRight | Qt::AlignVCenter);
  // values this pose changes (against the pose before it) stand out
  const bool changed = [&] {
    if (j < 0 || index.row() == 0) return false;
    const auto& v = pose.values[j];
    const auto& before = motion.poses[index.row() - 1].values.at(j);
    return v && (!before || std::abs(*v - *before) > 1e-9);
  }();
  if (role == Qt::ForegroundRole && changed && index.row() != cursor_) return QBrush(QColor(0x10, 0x40, 0xC0));
  if (role == Qt::BackgroundRole && index.row() == cursor_) return QBrush(QColor(0xFF, 0xE0, 0x70));
  // an unset value is an empty, greyed cell: the pose does not command that joint
  if (role == Qt::BackgroundRole && j >= 0 && !pose.values[j]) return QBrush(QColor(0xEC, 0xEC, 0xEE));
  if (role == Qt::ForegroundRole && c == kindColumn && pose.interpolation != kme::Interpolation::linear)
    return QBrush(QColor(0x60, 0x30, 0xA0));
  if (role == Qt::BackgroundRole && changed) return QBrush(QColor(0xDC, 0xE8, 0xFF));
  // a stiffness this pose sets: the joint's value in italics (the tooltip says it)
  const auto stiffness = j >= 0 && static_cast<std::size_t>(j) < pose.stiffness.size() ? pose.stiffness[j] : std::nullopt;
  if (role == Qt::FontRole && (index.row() == cursor_ || stiffness)) {
    QFont f;
    f.setBold(index.row() == cursor_);
    f.setItalic(stiffness.has_value());
    return f;
  }
  if (role == Qt::ToolTipRole && j >= 0) {
    const auto& v = pose.values[j];
    return QStringLiteral("%1: %2%3")
        .arg(QString::fromStdString(motion.joints[j]),
             v ? QString::number(*v, 'f', 6) + QStringLiteral(" rad")
               : QStringLiteral("not set: the joint holds where it is (type a value to set it)"),
             stiffness ? QStringLiteral("\nstiffness %1 from the transition into this pose on").arg(*stiffness, 0, 'f', 2)
                       : QString());
  }
  if (role == Qt::ToolTipRole && c == nameColumn && pose.has_stiffness()) {
    int set = 0;
    for (const auto& s : pose.stiffness) set += s ? 1 : 0;
    return QStringLiteral("sets the stiffness of %1 joint(s) (in italics) from the transition into it on").arg(set);
  }
  if (role == Qt::ToolTipRole && c == kindColumn)
    return QStringLiteral("how the joints travel from the previous pose to this one (%1)%2")
        .arg(QString::fromStdString(kme::interpolation_names()),
             pose.has_handles() ? QStringLiteral("; ⌇: the pose has Bezier handles (drag them in the Curves view)") : QString());
  if (role == Qt::ToolTipRole && c == timeColumn) return QStringLiteral("transition time from the previous pose (s)");
  return {};
}

QVariant PoseTableModel::balanceData(int row, int role) const {
  const bool known = row >= 0 && row < static_cast<int>(balance_.size());
  if (role == Qt::TextAlignmentRole) return int(Qt::AlignRight | Qt::AlignVCenter);
  // lying on the ground (a simulation says so): not judged as if it stood on its soles
  if (lying(row)) {
    if (role == Qt::DisplayRole) return QStringLiteral("lying");
    if (role == Qt::ForegroundRole) return QBrush(QColor(0x55, 0x55, 0x55));
    if (role == Qt::ToolTipRole)
      return QStringLiteral("the robot lies on the ground in this pose in the simulation check (%1): its balance "
                            "standing on its soles does not apply")
          .arg(lyingWhy_);
    return {};
  }
  if (role == Qt::ToolTipRole) {
    if (!provider_) return QStringLiteral("the static stability margin needs the robot's body model (its <model>)");
    if (!known) return {};
    const auto& b = balance_[row];
    if (!std::isfinite(b.margin)) return QStringLiteral("no foot touches the ground in this pose");
    return QStringLiteral("static stability margin standing on its soles: %1 mm (%2, carried by %3)")
        .arg(1000 * b.margin, 0, 'f', 1)
        .arg(b.margin >= 0 ? QStringLiteral("the centre of mass is inside the support polygon")
                           : QStringLiteral("the centre of mass is OUTSIDE the support polygon: it would fall"))
        .arg(b.support);
  }
  if (!known) return role == Qt::DisplayRole ? QVariant(QStringLiteral("–")) : QVariant();
  const auto& b = balance_[row];
  if (role == Qt::DisplayRole)
    return std::isfinite(b.margin) ? QStringLiteral("%1").arg(1000 * b.margin, 0, 'f', 0) : QStringLiteral("none");
  if (role == Qt::ForegroundRole) return QBrush(b.colour.darker(170));
  if (role == Qt::BackgroundRole && row != cursor_) {
    QColor c = b.colour;
    c.setAlpha(70);
    return QBrush(c);
  }
  return {};
}

QVariant PoseTableModel::headerData(int section, Qt::Orientation orientation, int role) const {
  if (orientation == Qt::Vertical) {
    if (role == Qt::DisplayRole) return section == cursor_ ? QStringLiteral("▶ %1").arg(section + 1) : QString::number(section + 1);
    return {};
  }
  const auto& joints = document_->motion().joints;
  const int j = jointOf(section);
  const bool moving = j >= 0 && columns_->moves(j);
  // the joints that move in this motion stand out
  if (role == Qt::FontRole && moving) {
    QFont f;
    f.setBold(true);
    return f;
  }
  if (role == Qt::ForegroundRole && moving) return QBrush(QColor(0x10, 0x40, 0xC0));
  if (role == Qt::BackgroundRole && moving) return QBrush(QColor(0xDC, 0xE8, 0xFF));
  if (role != Qt::DisplayRole && role != Qt::ToolTipRole) return {};
  if (section == nameColumn) return QStringLiteral("Name");
  if (section == timeColumn) return role == Qt::ToolTipRole ? QStringLiteral("transition time from the previous pose") : QStringLiteral("Time (s)");
  if (section == balanceColumn)
    return role == Qt::ToolTipRole ? QStringLiteral("static stability margin (mm): the centre of mass over the feet's "
                                                    "support polygon, standing on its soles; < 0: it would fall")
                                   : QStringLiteral("Margin\n(mm)");
  if (section == kindColumn) return role == Qt::ToolTipRole ? QStringLiteral("interpolation: how the joints travel from the previous pose") : QStringLiteral("Kind");
  if (j < 0 || j >= static_cast<int>(joints.size())) return {};
  const QString name = QString::fromStdString(joints[j]);
  if (role == Qt::ToolTipRole)
    return moving ? QStringLiteral("%1: changes in %2 of %3 transitions (drag to reorder, right-click to choose columns)")
                        .arg(name)
                        .arg(columns_->changes(j))
                        .arg(std::max(0, document_->poseCount() - 1))
                  : QStringLiteral("%1: the same in every pose (drag to reorder, right-click to choose columns)").arg(name);
  // "LShoulderPitch" on two lines ("LShoulder" / "Pitch") so more columns fit
  for (int i = 2; i < name.size(); ++i)
    if (name[i].isUpper() && name[i - 1].isLower()) return name.left(i) + QLatin1Char('\n') + name.mid(i);
  return name;
}

Qt::ItemFlags PoseTableModel::flags(const QModelIndex& index) const {
  if (!index.isValid()) return Qt::NoItemFlags;
  if (index.column() == balanceColumn) return Qt::ItemIsSelectable | Qt::ItemIsEnabled;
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
  if (c == kindColumn) {
    std::optional<kme::Interpolation> kind;
    bool isNumber = false;
    const int k = value.toInt(&isNumber);
    if (isNumber && value.typeId() != QMetaType::QString) {
      for (auto x : kme::all_interpolations)
        if (static_cast<int>(x) == k) kind = x;
    } else {
      kind = kme::parse_interpolation(value.toString().trimmed().toStdString());
    }
    return kind && document_->setPoseKind(row, *kind).isEmpty();
  }
  const int joint = jointOf(c);
  // an emptied cell unsets the joint
  if (joint >= 0 && value.typeId() == QMetaType::QString && value.toString().trimmed().isEmpty())
    return document_->setPoseValue(row, joint, std::nullopt).isEmpty();
  bool ok = false;
  double v = value.toDouble(&ok);
  if (!ok) return false;
  if (c == timeColumn) {
    if (v == document_->motion().poses[row].time) return false;
    return document_->retimePose(row, v).isEmpty();
  }
  const int j = jointOf(c);
  return j >= 0 && document_->setPoseValue(row, j, v).isEmpty();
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
