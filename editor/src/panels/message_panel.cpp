#include "panels/message_panel.hpp"

#include <QDateTime>
#include <QFrame>
#include <QHBoxLayout>
#include <QLabel>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QVBoxLayout>

namespace kme::editor {

MessagePanel::MessagePanel(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 2, 4, 2);
  banner_ = new QFrame;
  banner_->setObjectName(QStringLiteral("recoveryBanner"));
  banner_->setStyleSheet(QStringLiteral("#recoveryBanner { background: #FFF3C0; border: 1px solid #D0A000; border-radius: 4px; }"));
  auto* b = new QHBoxLayout(banner_);
  bannerText_ = new QLabel;
  bannerText_->setWordWrap(true);
  recover_ = new QPushButton(QStringLiteral("Recover"));
  recover_->setObjectName(QStringLiteral("recoverButton"));
  discard_ = new QPushButton(QStringLiteral("Discard"));
  b->addWidget(bannerText_, 1);
  b->addWidget(recover_);
  b->addWidget(discard_);
  banner_->hide();
  layout->addWidget(banner_);
  log_ = new QPlainTextEdit;
  log_->setObjectName(QStringLiteral("messages"));
  log_->setReadOnly(true);
  log_->setMaximumBlockCount(1000);
  log_->setPlaceholderText(QStringLiteral("Messages: file problems, connection changes and robot errors appear here."));
  layout->addWidget(log_, 1);
  connect(recover_, &QPushButton::clicked, this, &MessagePanel::recoverRequested);
  connect(discard_, &QPushButton::clicked, this, &MessagePanel::discardRequested);
}

void MessagePanel::add(const QString& text, bool isError) {
  const QString time = QDateTime::currentDateTime().toString(QStringLiteral("hh:mm:ss"));
  const QString colour = isError ? QStringLiteral("#B00020") : QStringLiteral("#202020");
  log_->appendHtml(QStringLiteral("<span style='color:#808080'>%1</span> <span style='color:%2'>%3%4</span>")
                       .arg(time, colour, isError ? QStringLiteral("<b>⚠</b> ") : QString(), text.toHtmlEscaped()));
}

void MessagePanel::addLines(const QStringList& lines, bool isError) {
  for (const auto& l : lines) add(QStringLiteral("    ") + l, isError && l.contains(QLatin1String("error")));
}

QString MessagePanel::text() const { return log_->toPlainText(); }

void MessagePanel::offerRecovery(const QString& description) {
  bannerText_->setText(QStringLiteral("<b>Unsaved work was found</b> from an editor session that ended unexpectedly: %1")
                           .arg(description.toHtmlEscaped()));
  banner_->show();
}

void MessagePanel::hideRecovery() { banner_->hide(); }
bool MessagePanel::recoveryOffered() const { return !banner_->isHidden(); }

}  // namespace kme::editor
