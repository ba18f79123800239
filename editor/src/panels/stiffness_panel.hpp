// Stiffness on/off for the whole robot, and a check box per joint chain (paper III.C: design with
// a single chain while the others are limp and can be moved by hand).
#pragma once

#include <vector>

#include <QWidget>

class QCheckBox;
class QLabel;
class QRadioButton;
class QToolButton;
class QVBoxLayout;

namespace kme::editor {

class Document;
class RobotLink;

class StiffnessPanel final : public QWidget {
  Q_OBJECT
 public:
  StiffnessPanel(Document* document, RobotLink* link, QWidget* parent = nullptr);
  QRadioButton* onButton() const { return on_; }
  QRadioButton* offButton() const { return off_; }
  QCheckBox* chainBox(int chain) const { return chains_.at(chain); }
  // the chains Record records (record/): a ● beside each chain, ticked by the user
  QToolButton* recordBox(int chain) const { return records_.at(chain); }
  std::vector<int> recordChains() const;
  void setRecordChains(const std::vector<int>& chains);

 signals:
  void recordChainsChanged();

 private:
  void rebuild();
  void refresh();
  void setAll(bool on);
  void setChain(int chain, bool on);

  Document* document_;
  RobotLink* link_;
  QRadioButton* on_;
  QRadioButton* off_;
  QLabel* note_;
  QWidget* chainArea_;
  std::vector<QCheckBox*> chains_;
  std::vector<QToolButton*> records_;
  bool updating_ = false;
};

}  // namespace kme::editor
