// The message area: what went wrong or happened (bad files with their file:line diagnostics,
// the server gone, values the robot refused), and the offer to recover work after a crash.
#pragma once

#include <QWidget>

class QLabel;
class QPlainTextEdit;
class QPushButton;
class QFrame;

namespace kme::editor {

class MessagePanel final : public QWidget {
  Q_OBJECT
 public:
  explicit MessagePanel(QWidget* parent = nullptr);
  void add(const QString& text, bool isError);
  void addLines(const QStringList& lines, bool isError);
  QString text() const;  // everything shown, plain

  // the recovery banner
  void offerRecovery(const QString& description);
  void hideRecovery();
  bool recoveryOffered() const;
  QPushButton* recoverButton() const { return recover_; }
  QPushButton* discardButton() const { return discard_; }

 signals:
  void recoverRequested();
  void discardRequested();

 private:
  QPlainTextEdit* log_;
  QFrame* banner_;
  QLabel* bannerText_;
  QPushButton* recover_;
  QPushButton* discard_;
};

}  // namespace kme::editor
