// The pose-sequence editor: a table (name, time, values) with Store / Insert / Update / Capture /
// Delete / Swap / Move buttons. Selecting a row makes it the document's current pose (the
// controller loads it into the sliders); the playback cursor is a marked row.
#pragma once

#include <QList>
#include <QWidget>

class QCheckBox;
class QDoubleSpinBox;
class QTableView;

namespace kme::editor {

class Document;
class PoseTableModel;
struct EditorActions;

class SequencePanel final : public QWidget {
  Q_OBJECT
 public:
  SequencePanel(Document* document, const EditorActions& actions, QWidget* parent = nullptr);
  QTableView* table() const { return table_; }
  PoseTableModel* model() const { return model_; }
  QCheckBox* sendSelectedBox() const { return sendSelected_; }
  QDoubleSpinBox* newPoseTimeBox() const { return newTime_; }
  QList<int> selectedRows() const;
  void setCursorRow(int row);  // the playback cursor

 signals:
  void sendSelectedToggled(bool on);

 private:
  void selectRow(int row);
  void fitColumns();

  Document* document_;
  PoseTableModel* model_;
  QTableView* table_;
  QCheckBox* sendSelected_;
  QDoubleSpinBox* newTime_;
  bool selecting_ = false;
};

}  // namespace kme::editor
