// Coupling drop-downs per symmetric joint pair: none / matching / mirrored, and which side
// leads (dominant). L/R HipYawPitch on the Nao is coupled by default (libkme Couplings).
#pragma once

#include <vector>

#include <QWidget>

class QComboBox;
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

 private:
  void rebuild();
  void refresh();
  void edited(int pair);

  Document* document_;
  QWidget* body_ = nullptr;
  std::vector<QComboBox*> kinds_, dominants_;
  bool updating_ = false;
};

}  // namespace kme::editor
