// The Behaviour view's model: an open .kbeh as an outline (the named conditions, then the node
// tree), over its text. The text is the truth: every edit is one of kme/behaviour_text.hpp's (whole
// lines changed, the result read by the one reader, kme::exec::behaviour::parse) and one step on the
// model's undo stack holding the text before and after, so undo gives back the very text. What the
// reader refuses is refused: refused(message) with its message, the text and tree unchanged.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <QAbstractItemModel>
#include <QString>
#include <QUndoStack>

#include "kme/behaviour_text.hpp"
#include "kme/client/client.hpp"

namespace kme::editor {

class BehaviourModel final : public QAbstractItemModel {
  Q_OBJECT
 public:
  enum Column { nodeColumn, parametersColumn, fileColumn, columns };
  using Kind = behaviour_text::Kind;
  using Place = behaviour_text::Place;

  explicit BehaviourModel(QObject* parent = nullptr);

  // ---- the document: false and *error (the reader's messages) when it does not read, the model as it was ----
  void newBehaviour();
  bool load(const QString& path, QString* error);
  bool save(const QString& path, QString* error);
  QString path() const { return path_; }
  QString source() const;  // the name the reader's messages give the text
  const std::string& text() const { return text_; }
  const behaviour_text::Tree& tree() const { return tree_; }
  bool modified() const { return !undo_.isClean(); }
  QUndoStack* undoStack() { return &undo_; }
  QString lastError() const { return lastError_; }

  // ---- rows ----
  int nodeOf(const QModelIndex& index) const;       // the tree's node, -1 for a condition's row
  int conditionOf(const QModelIndex& index) const;  // the named condition, -1 for a node's row
  std::size_t lineOf(const QModelIndex& index) const;
  QModelIndex indexOfLine(std::size_t line, int column = nodeColumn) const;  // a node's or condition's
  bool isMotion(const QModelIndex& index) const;
  QString motionPath(const QModelIndex& index) const;  // its file, found from the behaviour's folder

  // ---- edits, each one undo step (false: refused, lastError() says why, nothing changed) ----
  // a new node of a kind: as the anchor's last child (no anchor: at the top level) or after it
  bool insertNode(const QModelIndex& anchor, Place place, Kind kind, const QString& motion = {});
  bool removeRow(const QModelIndex& index);  // a node with what is under it, or a named condition
  bool moveNode(const QModelIndex& index, int direction);
  bool indentNode(const QModelIndex& index);
  bool outdentNode(const QModelIndex& index);
  bool addCondition();
  bool setMotionFile(const QModelIndex& index, const QString& file);
  // a line's content as the reader reads it (indentation and comment kept)
  bool setLine(std::size_t line, const QString& content);

  // ---- the node the robot runs (event%behaviour%node): highlighted; 0 none ----
  void setRunningLine(std::size_t line);
  std::size_t runningLine() const { return running_; }

  // ---- QAbstractItemModel ----
  QModelIndex index(int row, int column, const QModelIndex& parent = {}) const override;
  QModelIndex parent(const QModelIndex& child) const override;
  int rowCount(const QModelIndex& parent = {}) const override;
  int columnCount(const QModelIndex& parent = {}) const override;
  QVariant data(const QModelIndex& index, int role = Qt::DisplayRole) const override;
  bool setData(const QModelIndex& index, const QVariant& value, int role = Qt::EditRole) override;
  Qt::ItemFlags flags(const QModelIndex& index) const override;
  QVariant headerData(int section, Qt::Orientation orientation, int role = Qt::DisplayRole) const override;

  // the undo steps' way in: the text (read already) and the line to select
  void applyText(const std::string& text, std::size_t line);

 signals:
  void refused(const QString& error);
  void edited(std::size_t line);  // after a load, an edit, an undo or redo: the line to select
  void pathChanged(const QString& path);

 private:
  bool apply(const behaviour_text::Edit& e, const QString& what, std::size_t lineBefore);
  bool refuse(const QString& error);
  std::string content(std::size_t line) const;
  int conditionCount() const { return static_cast<int>(tree_.condition_names.size()); }
  int rowOfNode(int node) const;

  std::string text_;
  behaviour_text::Tree tree_;
  std::vector<std::string> lines_;
  QString path_;
  QString lastError_;
  std::size_t running_ = 0;
  QUndoStack undo_;
};

// what Play does on the link's thread: the text read for the server's robot (its motions found
// from path's folder), uploaded with its motions and run (kme::client, as kme play FILE.kbeh does)
kme::client::Status uploadAndRun(kme::client::Connection& connection, const std::string& text, const std::string& path);

}  // namespace kme::editor
