// The editor of the pose table's Kind column: a combo box of the interpolation kinds; choosing
// one commits it at once (one undo step).
#pragma once

#include <QStyledItemDelegate>

namespace kme::editor {

class KindDelegate final : public QStyledItemDelegate {
  Q_OBJECT
 public:
  using QStyledItemDelegate::QStyledItemDelegate;
  QWidget* createEditor(QWidget* parent, const QStyleOptionViewItem& option, const QModelIndex& index) const override;
  void setEditorData(QWidget* editor, const QModelIndex& index) const override;
  void setModelData(QWidget* editor, QAbstractItemModel* model, const QModelIndex& index) const override;
};

}  // namespace kme::editor
