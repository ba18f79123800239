#include "panels/status_label.hpp"

#include <QEvent>
#include <QFontMetrics>

namespace kme::editor {

StatusLabel::StatusLabel(int lines, QWidget* parent) : QLabel(parent), lines_(lines < 1 ? 1 : lines) {
  setWordWrap(lines_ > 1);
  setAlignment(Qt::AlignLeft | Qt::AlignVCenter);
  // any width the layout gives (never wider because of the text), one fixed height
  setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Fixed);
  setMinimumWidth(40);
  fixHeight();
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
