// One slider and numeric field per joint, laid out like the robot's body as seen from the front
// when the panel is wide enough: the robot faces you, so its left side is on the right of the
// screen (and labelled so); in a narrow side panel the chains stack in one column, the robot's
// rows in turn, right before left. Each chain is a box in its colour from the robot description,
// folded away by a click on its name (kept per robot). The area scrolls for big robots.
// While connected, a mark under each slider shows the robot's commanded value, and the fields of
// joints whose slider differs from the robot are tinted (RobotSync).
#pragma once

#include <vector>

#include <QWidget>

class QColor;
class QDoubleSpinBox;
class QGridLayout;
class QLabel;
class QScrollArea;
class QSlider;

namespace kme::editor {

class Document;
class RobotSync;

class SliderPanel final : public QWidget {
  Q_OBJECT
 public:
  explicit SliderPanel(Document* document, QWidget* parent = nullptr);

  // shown in the middle of the body (between the arms and legs): the coupling panel
  void setCentreWidget(QWidget* widget);
  // the robot's values to mark (nullptr: none)
  void setSync(RobotSync* sync);
  bool isMarkedDifferent(int joint) const { return rows_.at(joint).different; }

  int sliderCount() const { return static_cast<int>(rows_.size()); }
  QSlider* slider(int joint) const { return rows_.at(joint).slider; }
  QDoubleSpinBox* spinBox(int joint) const { return rows_.at(joint).spin; }

  static constexpr double sliderScale = 1000.0;  // slider units per radian
  QSize sizeHint() const override;  // the whole body when it fits (the scroll area caps its hint)
  // a chain picked in the 3D view: its box stands out, opens and scrolls into view (-1: none)
  void selectChain(int chain);
  int selectedChain() const { return selectedChain_; }
  QWidget* chainBox(int chain) const;
  bool isChainOpen(int chain) const;
  void setChainOpen(int chain, bool open);
  // a word after the chain's name ("limp": the connection and stiffness are a tab away)
  void setChainNote(int chain, const QString& note);
  bool isRobotShaped() const { return wide_; }  // three columns like the body (else one)
  QScrollArea* scrollArea() const { return scroll_; }

 signals:
  void chainSelected(int chain);

 protected:
  // the mouse wheel scrolls the panel; it changes a slider, field or drop-down only when that has focus
  bool eventFilter(QObject* watched, QEvent* event) override;
  void resizeEvent(QResizeEvent* event) override;

 private:
  struct Row {
    QLabel* label = nullptr;
    QSlider* slider = nullptr;
    QDoubleSpinBox* spin = nullptr;
    bool different = false;  // tinted: the slider differs from the robot
  };
  void rebuild();
  QWidget* makeChainBox(int chain);
  static QString chainStyle(const QColor& colour, bool selected);
  void refreshValues();
  void refreshCouplings();
  void refreshMarks();
  void guardWheel();
  void place(bool wide);
  int wideWidth() const;
  bool wideEnough() const;
  QString foldKey() const;
  void saveFolds() const;
  void restoreFolds();

  Document* document_;
  RobotSync* sync_ = nullptr;
  QScrollArea* scroll_ = nullptr;
  QWidget* body_ = nullptr;
  QWidget* centre_ = nullptr;
  std::vector<Row> rows_;  // by joint (wire order)
  bool updating_ = false;
  int selectedChain_ = -1;
  bool wide_ = false;
};

}  // namespace kme::editor
