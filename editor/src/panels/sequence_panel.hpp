// The pose-sequence editor: a table (name, time, values) with Store / Insert / Update / Capture /
// Delete / Swap / Move buttons. Selecting a row makes it the document's current pose (the
// controller loads it into the sliders); the playback cursor is a marked row. The joint columns
// are the user's choice (Columns menu, also on the header's right-click) and are reordered by
// dragging their headers (JointColumns remembers both per robot).
#pragma once

#include <QList>
#include <QWidget>

class QCheckBox;
class QDoubleSpinBox;
class QMenu;
class QToolButton;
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
  QToolButton* columnsButton() const { return columnsButton_; }
  void fillColumnsMenu(QMenu* menu);  // what to show: all, only moving, reset, each joint
  QList<int> selectedRows() const;
  void setCursorRow(int row);  // the playback cursor

 signals:
  void sendSelectedToggled(bool on);

 private:
  void selectRow(int row);
  void fitColumns();
  void onSectionMoved(int logical, int from, int to);
  void refreshColumnsButton();
  void showCellMenu(const QPoint& at);

  Document* document_;
  PoseTableModel* model_;
  QTableView* table_;
  QCheckBox* sendSelected_;
  QDoubleSpinBox* newTime_;
  QToolButton* columnsButton_;
  bool selecting_ = false;
};

}  // namespace kme::editor
