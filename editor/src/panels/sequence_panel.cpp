#include "panels/sequence_panel.hpp"

#include <algorithm>

#include <QAction>
#include <QCheckBox>
#include <QDoubleSpinBox>
#include <QFrame>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QItemSelectionModel>
#include <QLabel>
#include <QMenu>
#include <QSignalBlocker>
#include <QTableView>
#include <QToolButton>
#include <QVBoxLayout>

#include "document.hpp"
#include "editor_actions.hpp"
#include "joint_columns.hpp"
#include "motion_findings.hpp"
#include "panels/flow_layout.hpp"
#include "panels/kind_delegate.hpp"
#include "pose_table_model.hpp"

namespace kme::editor {

SequencePanel::SequencePanel(Document* document, const EditorActions& a, QWidget* parent)
    : QWidget(parent), document_(document), model_(new PoseTableModel(document, this)) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);
  // the buttons reflow onto more lines when the window is narrow
  auto* bar = new QWidget;
  auto* buttons = new FlowLayout(bar, 4);
  buttons->setContentsMargins(0, 0, 0, 0);
  auto button = [&](QAction* action, bool bold) {
    auto* b = new QToolButton;
    b->setDefaultAction(action);
    b->setToolButtonStyle(Qt::ToolButtonTextOnly);
    b->setMinimumHeight(28);
    if (bold) b->setStyleSheet(QStringLiteral("font-weight: bold;"));
    buttons->addWidget(b);
  };
  button(a.store, true);
  button(a.insert, true);
  button(a.update, true);
  button(a.capture, true);
  auto* sep = new QFrame;
  sep->setFrameShape(QFrame::VLine);
  sep->setFixedSize(10, 28);
  buttons->addWidget(sep);
  button(a.remove, false);
  button(a.swap, false);
  button(a.up, false);
  button(a.down, false);
  auto* timeBox = new QWidget;
  auto* timeLayout = new QHBoxLayout(timeBox);
  timeLayout->setContentsMargins(16, 0, 16, 0);
  timeLayout->addWidget(new QLabel(QStringLiteral("new poses take")));
  newTime_ = new QDoubleSpinBox;
  newTime_->setObjectName(QStringLiteral("newPoseTime"));
  newTime_->setRange(0.0, 60.0);
  newTime_->setDecimals(2);
  newTime_->setSingleStep(0.1);
  newTime_->setSuffix(QStringLiteral(" s"));
  newTime_->setValue(document_->newPoseTime());
  newTime_->setToolTip(QStringLiteral("transition time given to stored, inserted and captured poses"));
  timeLayout->addWidget(newTime_);
  buttons->addWidget(timeBox);
  sendSelected_ = new QCheckBox(QStringLiteral("send selected pose to robot"));
  sendSelected_->setObjectName(QStringLiteral("sendSelected"));
  sendSelected_->setToolTip(QStringLiteral("when checked, selecting a pose moves the robot there as a timed transition (its own time when the robot stands at the pose before it, else at least 1 s); unchecked, selecting never moves the robot"));
  sendSelected_->setMinimumHeight(28);
  buttons->addWidget(sendSelected_);
  columnsButton_ = new QToolButton;
  columnsButton_->setObjectName(QStringLiteral("columnsButton"));
  columnsButton_->setToolTip(QStringLiteral("choose the joint columns of the table (remembered for this robot); drag a header to move its column"));
  columnsButton_->setPopupMode(QToolButton::InstantPopup);
  columnsButton_->setMinimumHeight(28);
  auto* columnsMenu = new QMenu(columnsButton_);
  connect(columnsMenu, &QMenu::aboutToShow, this, [this, columnsMenu] { fillColumnsMenu(columnsMenu); });
  columnsButton_->setMenu(columnsMenu);
  buttons->addWidget(columnsButton_);
  layout->addWidget(bar);

  table_ = new QTableView;
  table_->setObjectName(QStringLiteral("poseTable"));
  table_->setModel(model_);
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->setSelectionMode(QAbstractItemView::ExtendedSelection);
  table_->setEditTriggers(QAbstractItemView::DoubleClicked | QAbstractItemView::EditKeyPressed |
                          QAbstractItemView::AnyKeyPressed);
  table_->setAlternatingRowColors(true);
  table_->verticalHeader()->setDefaultSectionSize(22);
  table_->horizontalHeader()->setDefaultSectionSize(72);
  table_->horizontalHeader()->setHighlightSections(false);
  table_->horizontalHeader()->setSectionsMovable(true);
  table_->horizontalHeader()->setContextMenuPolicy(Qt::CustomContextMenu);
  connect(table_->horizontalHeader(), &QHeaderView::sectionMoved, this, &SequencePanel::onSectionMoved);
  connect(table_->horizontalHeader(), &QWidget::customContextMenuRequested, this, [this](const QPoint& at) {
    QMenu menu;
    fillColumnsMenu(&menu);
    menu.exec(table_->horizontalHeader()->mapToGlobal(at));
  });
  table_->setColumnWidth(PoseTableModel::nameColumn, 150);
  table_->setItemDelegateForColumn(PoseTableModel::kindColumn, new KindDelegate(table_));
  table_->setContextMenuPolicy(Qt::CustomContextMenu);
  connect(table_, &QWidget::customContextMenuRequested, this, &SequencePanel::showCellMenu);
  layout->addWidget(table_, 1);

  connect(newTime_, &QDoubleSpinBox::valueChanged, document_, &Document::setNewPoseTime);
  connect(sendSelected_, &QCheckBox::toggled, this, &SequencePanel::sendSelectedToggled);
  connect(table_->selectionModel(), &QItemSelectionModel::currentRowChanged, this, [this](const QModelIndex& current) {
    if (!selecting_) document_->setCurrentRow(current.isValid() ? current.row() : -1);
  });
  connect(document_, &Document::currentRowChanged, this, &SequencePanel::selectRow);
  // a click on the row already selected loads it into the sliders again (after a slider edit or a
  // capture the sliders differ from it, and Send to Robot sends the sliders)
  connect(table_, &QAbstractItemView::clicked, this, [this](const QModelIndex& index) {
    if (index.isValid() && index.row() == document_->currentRow()) document_->loadPoseIntoSliders(index.row());
  });
  connect(model_, &QAbstractItemModel::modelReset, this, [this] {
    fitColumns();
    refreshColumnsButton();
    selectRow(document_->currentRow());
  });
  fitColumns();
  refreshColumnsButton();
}

// right-click: the kind of the selected poses, or unset the joint under the mouse in them
void SequencePanel::showCellMenu(const QPoint& at) {
  const QModelIndex index = table_->indexAt(at);
  if (!index.isValid()) return;
  auto rows = selectedRows();
  if (!rows.contains(index.row())) rows = {index.row()};
  QMenu menu;
  // "fix this": what kme check finds in the pose under the mouse, one undo step each
  auto* findings = document_->findings();
  const int row = index.row();
  if (findings->canStretch(row))
    menu.addAction(QStringLiteral("Fix: stretch the transition into pose %1 (as little as its limits need)").arg(row + 1), this,
                   [this, findings, row] {
                     const QString error = findings->stretchPose(row);
                     if (!error.isEmpty()) emit document_->message(error, true);
                   });
  if (findings->canClamp(row))
    menu.addAction(QStringLiteral("Fix: clamp pose %1 to its joints' limits").arg(row + 1), this, [this, findings, row] {
      const QString error = findings->clampPose(row);
      if (!error.isEmpty()) emit document_->message(error, true);
    });
  if (!menu.isEmpty()) menu.addSeparator();
  auto* kinds = menu.addMenu(rows.size() == 1 ? QStringLiteral("Kind of pose %1").arg(rows.first() + 1)
                                              : QStringLiteral("Kind of the %1 selected poses").arg(rows.size()));
  for (auto kind : kme::all_interpolations) {
    const QString name = QString::fromStdString(std::string(kme::to_string(kind)));
    kinds->addAction(name, this, [this, rows, kind, name] {
      std::vector<std::pair<int, kme::Pose>> poses;
      for (int r : rows) {
        kme::Pose p = document_->motion().poses[r];
        p.interpolation = kind;
        poses.emplace_back(r, std::move(p));
      }
      document_->replacePoses(std::move(poses), QStringLiteral("Kind %1 for %2 pose(s)").arg(name).arg(rows.size()));
    });
  }
  const int joint = model_->jointOf(index.column());
  if (joint >= 0) {
    const QString name = QString::fromStdString(document_->robot().joints[joint].name);
    menu.addAction(QStringLiteral("Unset %1 in %2 pose(s) (playback leaves it where it is)").arg(name).arg(rows.size()), this,
                   [this, rows, joint, name] {
                     std::vector<std::pair<int, kme::Pose>> poses;
                     for (int r : rows) {
                       kme::Pose p = document_->motion().poses[r];
                       p.values[joint] = std::nullopt;
                       poses.emplace_back(r, std::move(p));
                     }
                     document_->replacePoses(std::move(poses), QStringLiteral("Unset %1 in %2 pose(s)").arg(name).arg(rows.size()));
                   });
  }
  menu.exec(table_->viewport()->mapToGlobal(at));
}

void SequencePanel::refreshColumnsButton() {
  columnsButton_->setText(QStringLiteral("Columns %1/%2").arg(model_->columns()->count()).arg(document_->robot().size()));
}

// a header dragged elsewhere: the columns' order changes in the model (the view keeps no order
// of its own); name and time stay first
void SequencePanel::onSectionMoved(int, int from, int to) {
  auto* header = table_->horizontalHeader();
  {
    const QSignalBlocker block(header);
    header->moveSection(to, from);
  }
  const int first = PoseTableModel::firstJointColumn;
  if (from < first) return;
  model_->columns()->move(from - first, std::max(to, first) - first);
}

void SequencePanel::fillColumnsMenu(QMenu* menu) {
  menu->clear();
  auto* columns = model_->columns();
  auto* moving = menu->addAction(QStringLiteral("Only joints that move in this motion"));
  moving->setCheckable(true);
  moving->setChecked(columns->movingOnly());
  connect(moving, &QAction::toggled, columns, &JointColumns::setMovingOnly);
  menu->addAction(QStringLiteral("Show all joints"), columns, &JointColumns::showAll);
  menu->addAction(QStringLiteral("All joints in wire order"), columns, &JointColumns::resetOrder);
  const auto& robot = document_->robot();
  auto add = [&](int j) {
    const QString name = QString::fromStdString(robot.joints[j].name);
    auto* a = menu->addAction(columns->moves(j) ? name + QStringLiteral("  (moves)") : name);
    a->setCheckable(true);
    a->setChecked(columns->isChosen(j));
    connect(a, &QAction::toggled, columns, [columns, j](bool on) { columns->setChosen(j, on); });
  };
  // by chain, as on the robot; joints of no chain last
  std::vector<bool> listed(robot.size(), false);
  for (const auto& chain : robot.chains) {
    if (chain.joints.empty()) continue;
    menu->addSection(QString::fromStdString(chain.name));
    for (int j : chain.joints) {
      add(j);
      listed[j] = true;
    }
  }
  if (std::find(listed.begin(), listed.end(), false) != listed.end()) menu->addSection(QStringLiteral("Other joints"));
  for (std::size_t j = 0; j < listed.size(); ++j)
    if (!listed[j]) add(static_cast<int>(j));
}

// joint columns as wide as their names, so no header is cut off
void SequencePanel::fitColumns() {
  const QFontMetrics fm(table_->horizontalHeader()->font());
  for (int c = PoseTableModel::timeColumn; c < model_->columnCount(); ++c) {
    int width = 0;
    for (const auto& line : model_->headerData(c, Qt::Horizontal).toString().split(QLatin1Char('\n')))
      width = std::max(width, fm.horizontalAdvance(line));
    table_->setColumnWidth(c, std::max(58, width + 14));
  }
  table_->setColumnWidth(PoseTableModel::nameColumn, 150);
  table_->setColumnHidden(PoseTableModel::balanceColumn, !model_->hasBalance());  // no body model: no margins
  table_->setColumnWidth(PoseTableModel::kindColumn, std::max(96, fm.horizontalAdvance(QStringLiteral("minimum-jerk ⌇")) + 18));
}

void SequencePanel::selectRow(int row) {
  selecting_ = true;
  auto* sel = table_->selectionModel();
  if (row < 0) {
    sel->clear();
  } else if (sel->currentIndex().row() != row || !sel->isRowSelected(row, {})) {
    sel->setCurrentIndex(model_->index(row, 0), QItemSelectionModel::ClearAndSelect | QItemSelectionModel::Rows);
    table_->scrollTo(model_->index(row, 0));
  }
  selecting_ = false;
}

QList<int> SequencePanel::selectedRows() const {
  QList<int> rows;
  for (const auto& i : table_->selectionModel()->selectedRows()) rows << i.row();
  std::sort(rows.begin(), rows.end());
  return rows;
}

void SequencePanel::setCursorRow(int row) {
  model_->setCursorRow(row);
  if (row >= 0) table_->scrollTo(model_->index(row, 0));
}

}  // namespace kme::editor
