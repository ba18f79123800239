// A status line whose size never depends on its text: a label `lines` lines high (text that needs
// more is cut, the whole of it in the tooltip) that never widens its layout. Status texts change
// all the time (playing, idle, synced, differing): a label that grew with them moved the buttons and
// the pose table under the user's next click (issue 25).
#pragma once

#include <QLabel>

namespace kme::editor {

class StatusLabel final : public QLabel {
  Q_OBJECT
 public:
  // chars > 0: it asks for room for that many characters whatever it says (a flow layout then
  // places it the same way for every text); 0: as wide as its layout makes it
  explicit StatusLabel(int lines, int chars = 0, QWidget* parent = nullptr);
  QSize sizeHint() const override;
  QSize minimumSizeHint() const override;
  // the text, and the same as the tooltip (where a cut one can be read whole)
  void setStatus(const QString& text);

 protected:
  void changeEvent(QEvent* event) override;  // a new font: the height follows

 private:
  void fixHeight();
  int lines_, chars_;
};

}  // namespace kme::editor
