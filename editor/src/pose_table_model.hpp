// The pose sequence as a table: name, transition time, interpolation kind, one column per joint
// shown (JointColumns: the user's choice and order). Name, time, kind and values are edited in
// place (an empty value unsets the joint: the pose leaves it where it is); every edit goes
// through the Document (one undo step each). Values a pose changes against the pose before it
// are tinted, and so are the headers of joints that move in the motion; unset cells are empty. A
// balance column shows each pose's static stability margin where a provider computes it (the 3D
// view's body model).
#pragma once

#include <array>
#include <functional>
#include <optional>
#include <vector>

#include <QAbstractTableModel>
#include <QColor>

#include "kme/motion.hpp"

namespace kme::editor {

class Document;
class JointColumns;

class PoseTableModel final : public QAbstractTableModel {
  Q_OBJECT
 public:
  enum Column { nameColumn = 0, timeColumn = 1, kindColumn = 2, balanceColumn = 3, firstJointColumn = 4 };

  // a pose's balance as the body model measures it (motion_balance.hpp)
  struct PoseBalance {
    double margin = 0;     // m, < 0: the CoM outside the support polygon; -inf: no support
    QColor colour;         // the 3D view's colour for it
    QString support;       // the feet that carry it
  };
  // per pose of the motion (one value each, or none when it cannot tell)
  using BalanceProvider = std::function<std::vector<PoseBalance>(const kme::Motion&)>;
  void setBalanceProvider(BalanceProvider provider);
  bool hasBalance() const { return static_cast<bool>(provider_); }
  const std::vector<PoseBalance>& balance() const { return balance_; }
  void refreshBalance();
  // poses a simulation found the robot lying (or sitting, kneeling) in, with where it started: their
  // Margin cell says "lying" instead of judging them as if they stood on their soles. Cleared by an
  // edit of the motion (it would be stale)
  // angles: per pose, the torso's roll and pitch (rad) the simulation found it lying at when it
  // reached the pose (the 3D view draws it so); empty, or NaN for a pose, when not known
  void setLying(std::vector<char> lying, QString why, std::vector<std::array<double, 2>> angles = {});
  bool lying(int row) const { return row >= 0 && row < static_cast<int>(lying_.size()) && lying_[row]; }
  std::optional<std::array<double, 2>> lyingAngles(int row) const;

  explicit PoseTableModel(Document* document, QObject* parent = nullptr);
  JointColumns* columns() const { return columns_; }
  // the joint shown in a column, -1 for name, time, kind and balance
  int jointOf(int column) const;
  int columnOf(int joint) const;  // -1 when hidden

  int rowCount(const QModelIndex& parent = {}) const override;
  int columnCount(const QModelIndex& parent = {}) const override;
  QVariant data(const QModelIndex& index, int role = Qt::DisplayRole) const override;
  QVariant headerData(int section, Qt::Orientation orientation, int role = Qt::DisplayRole) const override;
  Qt::ItemFlags flags(const QModelIndex& index) const override;
  bool setData(const QModelIndex& index, const QVariant& value, int role = Qt::EditRole) override;

  // the playback cursor (-1: none), drawn as a marked row
  int cursorRow() const { return cursor_; }
  void setCursorRow(int row);

 signals:
  void lyingChanged();  // setLying, or an edit cleared it

 private:
  void onMotionEdited(int focusRow, bool structural);
  QVariant balanceData(int row, int role) const;

  Document* document_;
  JointColumns* columns_;
  int cursor_ = -1;
  BalanceProvider provider_;
  std::vector<PoseBalance> balance_;
  std::vector<char> lying_;
  QString lyingWhy_;
  std::vector<std::array<double, 2>> lyingAngles_;
};

}  // namespace kme::editor
