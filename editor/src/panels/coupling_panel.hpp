// Coupling drop-downs per symmetric joint pair: none / matching / mirrored, and which side
// leads (dominant). L/R HipYawPitch on the Nao is coupled by default (libkme Couplings).
#pragma once

#include <vector>

#include <QWidget>

class QComboBox;
class QPushButton;
class QGridLayout;

namespace kme::editor {

class Document;

class CouplingPanel final : public QWidget {
  Q_OBJECT
 public:
  explicit CouplingPanel(Document* document, QWidget* parent = nullptr);
  int pairCount() const { return static_cast<int>(kinds_.size()); }
  QComboBox* kindBox(int pair) const { return kinds_.at(pair); }
  QComboBox* dominantBox(int pair) const { return dominants_.at(pair); }
  // every pair coupled as the robot's mirror map offers it (left leads), one undo step; and all
  // off again (but the ones a motor shares)
  void coupleAll();
  void uncoupleAll();
  QPushButton* coupleAllButton() const { return coupleAll_; }

 private:
  void rebuild();
  void refresh();
  void edited(int pair);
  // the couplings are kept per user and robot (QSettings "couplings/<robot>/<left joint>"): chosen
  // once, there at the next start
  void save() const;
  void restore();

  Document* document_;
  QWidget* body_ = nullptr;
  std::vector<QComboBox*> kinds_, dominants_;
  QPushButton* coupleAll_ = nullptr;
  bool updating_ = false;
  bool restoring_ = false;
};

}  // namespace kme::editor
