#include "panels/kind_delegate.hpp"

#include <QComboBox>

#include "kme/motion.hpp"

namespace kme::editor {

QWidget* KindDelegate::createEditor(QWidget* parent, const QStyleOptionViewItem&, const QModelIndex&) const {
  auto* box = new QComboBox(parent);
  box->setObjectName(QStringLiteral("kindEditor"));
  for (auto kind : kme::all_interpolations)
    box->addItem(QString::fromStdString(std::string(kme::to_string(kind))), static_cast<int>(kind));
  connect(box, &QComboBox::activated, this, [this, box] {
    auto* self = const_cast<KindDelegate*>(this);
    emit self->commitData(box);
    emit self->closeEditor(box);
  });
  return box;
}

void KindDelegate::setEditorData(QWidget* editor, const QModelIndex& index) const {
  auto* box = static_cast<QComboBox*>(editor);
  box->setCurrentIndex(std::max(0, box->findData(index.data(Qt::EditRole).toInt())));
}

void KindDelegate::setModelData(QWidget* editor, QAbstractItemModel* model, const QModelIndex& index) const {
  auto* box = static_cast<QComboBox*>(editor);
  model->setData(index, box->currentData().toInt(), Qt::EditRole);
}

}  // namespace kme::editor
