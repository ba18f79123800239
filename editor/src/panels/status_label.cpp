#include "panels/status_label.hpp"

#include <QEvent>
#include <QFontMetrics>

namespace kme::editor {

StatusLabel::StatusLabel(int lines, int chars, QWidget* parent)
    : QLabel(parent), lines_(lines < 1 ? 1 : lines), chars_(chars < 0 ? 0 : chars) {
  setWordWrap(lines_ > 1);
  setAlignment(Qt::AlignLeft | Qt::AlignVCenter);
  // any width the layout gives (never wider because of the text), one fixed height
  // (Ignored: a layout gives it any width; Fixed with chars: the room for them, in a flow layout too)
  setSizePolicy(chars_ > 0 ? QSizePolicy::Fixed : QSizePolicy::Ignored, QSizePolicy::Fixed);
  setMinimumWidth(40);
  fixHeight();
}

QSize StatusLabel::sizeHint() const {
  if (chars_ == 0) return {QLabel::sizeHint().width(), height()};
  return {fontMetrics().averageCharWidth() * chars_, height()};
}

QSize StatusLabel::minimumSizeHint() const {
  if (chars_ == 0) return {40, height()};
  return sizeHint();
}

void StatusLabel::setStatus(const QString& text) {
  if (this->text() == text) return;
  setText(text);
  setToolTip(text);
}

void StatusLabel::changeEvent(QEvent* event) {
  QLabel::changeEvent(event);
  if (event->type() == QEvent::FontChange || event->type() == QEvent::StyleChange) fixHeight();
}

void StatusLabel::fixHeight() {
  const QFontMetrics metrics(font());
  const QMargins m = contentsMargins();
  setFixedHeight(lines_ * metrics.lineSpacing() + m.top() + m.bottom() + 4);
}

}  // namespace kme::editor
