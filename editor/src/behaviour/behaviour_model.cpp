#include "behaviour/behaviour_model.hpp"

#include <QBrush>
#include <QColor>
#include <QDir>
#include <QFileInfo>
#include <QFont>
#include <QUndoCommand>

#include <fstream>
#include <sstream>

#include "kme/behaviour_file.hpp"
#include "kme/formats/motion_file.hpp"
#include "kme/robot.hpp"

namespace kme::editor {

namespace bt = behaviour_text;

namespace {

// a condition's row: its internal id from this base on (a node's is its index in the tree)
constexpr quintptr kConditionBase = quintptr(1) << 24;

QString q(const std::string& s) { return QString::fromStdString(s); }

// the text before and after one edit; undo gives back the very text
class TextCommand final : public QUndoCommand {
 public:
  TextCommand(BehaviourModel* model, const QString& what, std::string before, std::string after, std::size_t lineBefore,
              std::size_t lineAfter)
      : QUndoCommand(what), model_(model), before_(std::move(before)), after_(std::move(after)),
        lineBefore_(lineBefore), lineAfter_(lineAfter) {}
  void undo() override { model_->applyText(before_, lineBefore_); }
  void redo() override { model_->applyText(after_, lineAfter_); }

 private:
  BehaviourModel* model_;
  std::string before_, after_;
  std::size_t lineBefore_, lineAfter_;
};

// a motion node's parameters: its file and what follows it
std::pair<std::string, std::string> motionParts(const std::string& rest) {
  const std::size_t end = rest.find_first_of(" \t");
  if (end == std::string::npos) return {rest, {}};
  const std::size_t more = rest.find_first_not_of(" \t", end);
  return {rest.substr(0, end), more == std::string::npos ? std::string() : rest.substr(more)};
}

// the keywords whose line has no parameter to edit
bool takesParameters(const std::string& keyword) {
  return keyword != "sequence" && keyword != "loop" && keyword != "choose" && keyword != "otherwise" && keyword != "stop";
}

}  // namespace

BehaviourModel::BehaviourModel(QObject* parent) : QAbstractItemModel(parent) { newBehaviour(); }

void BehaviourModel::newBehaviour() {
  path_.clear();
  undo_.clear();
  applyText("kme-behaviour 1\nwait 1\n", 2);
  emit pathChanged(path_);
}

bool BehaviourModel::load(const QString& path, QString* error) {
  std::ifstream in(path.toStdString(), std::ios::binary);
  if (!in) {
    if (error) *error = QStringLiteral("%1: cannot open file").arg(path);
    return false;
  }
  std::ostringstream s;
  s << in.rdbuf();
  const std::string text = s.str();
  const auto r = bt::read(text, QFileInfo(path).fileName().toStdString());
  if (!r.ok) {
    if (error) *error = q(r.errors);
    return false;
  }
  path_ = path;
  undo_.clear();
  applyText(text, r.tree.nodes.size() > 1 ? r.tree.nodes[1].line : 0);
  emit pathChanged(path_);
  return true;
}

bool BehaviourModel::save(const QString& path, QString* error) {
  // in another folder: the motions written relative to the new one (one undo step)
  const QString from = path_.isEmpty() ? QDir::currentPath() : QFileInfo(path_).absolutePath();
  const QString to = QFileInfo(path).absolutePath();
  if (QDir(from) != QDir(to)) {
    const auto e = bt::rebase_motions(text_, source().toStdString(), tree_, from.toStdString(), to.toStdString());
    if (e.ok && e.text != text_) apply(e, QStringLiteral("Motion paths for %1").arg(to), 0);
  }
  if (const std::string e = write_file_atomically(path.toStdString(), text_); !e.empty()) {
    if (error) *error = q(e);
    return false;
  }
  path_ = path;
  undo_.setClean();
  emit pathChanged(path_);
  return true;
}

QString BehaviourModel::source() const {
  return path_.isEmpty() ? QStringLiteral("untitled.kbeh") : QFileInfo(path_).fileName();
}

void BehaviourModel::applyText(const std::string& text, std::size_t line) {
  auto r = bt::read(text, source().toStdString());
  if (!r.ok) return;  // never: every text here was read
  beginResetModel();
  text_ = text;
  tree_ = std::move(r.tree);
  lines_ = bt::lines_of(text_);
  endResetModel();
  emit edited(line);
}

// ---- rows ----

int BehaviourModel::nodeOf(const QModelIndex& index) const {
  if (!index.isValid() || index.internalId() >= kConditionBase) return -1;
  return static_cast<int>(index.internalId());
}

int BehaviourModel::conditionOf(const QModelIndex& index) const {
  if (!index.isValid() || index.internalId() < kConditionBase) return -1;
  return static_cast<int>(index.internalId() - kConditionBase);
}

std::size_t BehaviourModel::lineOf(const QModelIndex& index) const {
  if (const int n = nodeOf(index); n > 0) return tree_.nodes[static_cast<std::size_t>(n)].line;
  if (const int c = conditionOf(index); c >= 0) return tree_.conditions[static_cast<std::size_t>(c)].line;
  return 0;
}

QModelIndex BehaviourModel::indexOfLine(std::size_t line, int column) const {
  for (int c = 0; c < conditionCount(); ++c)
    if (tree_.conditions[static_cast<std::size_t>(c)].line == line) return createIndex(c, column, kConditionBase + c);
  for (std::size_t n = 1; n < tree_.nodes.size(); ++n)
    if (tree_.nodes[n].line == line) return createIndex(rowOfNode(static_cast<int>(n)), column, static_cast<quintptr>(n));
  return {};
}

int BehaviourModel::rowOfNode(int node) const {
  const auto& n = tree_.nodes[static_cast<std::size_t>(node)];
  int row = n.parent == 0 ? conditionCount() : 0;
  for (int c = tree_.nodes[static_cast<std::size_t>(n.parent)].first_child; c >= 0 && c != node;
       c = tree_.nodes[static_cast<std::size_t>(c)].next_sibling)
    ++row;
  return row;
}

bool BehaviourModel::isMotion(const QModelIndex& index) const {
  const int n = nodeOf(index);
  return n > 0 && tree_.nodes[static_cast<std::size_t>(n)].op == exec::behaviour::Op::motion;
}

QString BehaviourModel::motionPath(const QModelIndex& index) const {
  if (!isMotion(index)) return {};
  const QString written = q(tree_.nodes[static_cast<std::size_t>(nodeOf(index))].motion);
  const QDir folder = path_.isEmpty() ? QDir::current() : QFileInfo(path_).dir();
  return QDir::cleanPath(folder.absoluteFilePath(written));
}

std::string BehaviourModel::content(std::size_t line) const {
  return line >= 1 && line <= lines_.size() ? bt::split_line(lines_[line - 1]).content : std::string();
}

// ---- edits ----

bool BehaviourModel::refuse(const QString& error) {
  lastError_ = error;
  emit refused(error);
  return false;
}

bool BehaviourModel::apply(const bt::Edit& e, const QString& what, std::size_t lineBefore) {
  if (!e.ok) return refuse(q(e.error));
  lastError_.clear();
  undo_.push(new TextCommand(this, what, text_, e.text, lineBefore, e.line));
  return true;
}

bool BehaviourModel::insertNode(const QModelIndex& anchor, Place place, Kind kind, const QString& motion) {
  const int node = nodeOf(anchor);
  const int at = node > 0 ? node : 0;
  const auto where = node > 0 ? place : Place::child;  // no node chosen (or a condition): at the top level
  const std::string file = motion.isEmpty() ? std::string("motion.kmotion") : motion.toStdString();
  const auto e = bt::insert(text_, source().toStdString(), tree_, at, where, kind, file);
  return apply(e, QStringLiteral("Add %1").arg(q(bt::kind_name(kind))), lineOf(anchor));
}

bool BehaviourModel::removeRow(const QModelIndex& index) {
  const std::size_t line = lineOf(index);
  if (const int c = conditionOf(index); c >= 0)
    return apply(bt::remove_condition(text_, source().toStdString(), tree_, c), QStringLiteral("Delete condition"), line);
  const int n = nodeOf(index);
  if (n <= 0) return refuse(QStringLiteral("Select a node to delete"));
  return apply(bt::remove(text_, source().toStdString(), tree_, n),
               QStringLiteral("Delete %1").arg(q(bt::split_keyword(content(line)).first)), line);
}

bool BehaviourModel::moveNode(const QModelIndex& index, int direction) {
  if (nodeOf(index) <= 0) return refuse(QStringLiteral("Select a node to move"));
  return apply(bt::move(text_, source().toStdString(), tree_, nodeOf(index), direction),
               direction < 0 ? QStringLiteral("Move up") : QStringLiteral("Move down"), lineOf(index));
}

bool BehaviourModel::indentNode(const QModelIndex& index) {
  if (nodeOf(index) <= 0) return refuse(QStringLiteral("Select a node to indent"));
  return apply(bt::indent(text_, source().toStdString(), tree_, nodeOf(index)), QStringLiteral("Indent"), lineOf(index));
}

bool BehaviourModel::outdentNode(const QModelIndex& index) {
  if (nodeOf(index) <= 0) return refuse(QStringLiteral("Select a node to outdent"));
  return apply(bt::outdent(text_, source().toStdString(), tree_, nodeOf(index)), QStringLiteral("Outdent"), lineOf(index));
}

bool BehaviourModel::addCondition() {
  return apply(bt::add_condition(text_, source().toStdString(), tree_), QStringLiteral("Add condition"), 0);
}

bool BehaviourModel::setMotionFile(const QModelIndex& index, const QString& file) {
  if (!isMotion(index)) return refuse(QStringLiteral("Select a motion node"));
  const auto rest = motionParts(bt::split_keyword(content(lineOf(index))).second).second;
  return setLine(lineOf(index), QStringLiteral("motion %1%2").arg(file, rest.empty() ? QString() : QLatin1Char(' ') + q(rest)));
}

bool BehaviourModel::setLine(std::size_t line, const QString& content) {
  return apply(bt::set_content(text_, source().toStdString(), line, content.toStdString()),
               QStringLiteral("Edit line %1").arg(line), line);
}

void BehaviourModel::setRunningLine(std::size_t line) {
  if (line == running_) return;
  const QModelIndex before = indexOfLine(running_), after = indexOfLine(line);
  running_ = line;
  for (const QModelIndex& i : {before, after})
    if (i.isValid()) emit dataChanged(i.siblingAtColumn(0), i.siblingAtColumn(columns - 1));
}

// ---- QAbstractItemModel ----

QModelIndex BehaviourModel::index(int row, int column, const QModelIndex& parent) const {
  if (row < 0 || column < 0 || column >= columns) return {};
  int first = -1;
  if (!parent.isValid()) {
    if (row < conditionCount()) return createIndex(row, column, kConditionBase + static_cast<quintptr>(row));
    row -= conditionCount();
    first = tree_.nodes.empty() ? -1 : tree_.nodes[0].first_child;
  } else if (const int p = nodeOf(parent); p > 0) {
    first = tree_.nodes[static_cast<std::size_t>(p)].first_child;
  }
  for (int c = first, r = 0; c >= 0; c = tree_.nodes[static_cast<std::size_t>(c)].next_sibling, ++r)
    if (r == row) return createIndex(parent.isValid() ? row : row + conditionCount(), column, static_cast<quintptr>(c));
  return {};
}

QModelIndex BehaviourModel::parent(const QModelIndex& child) const {
  const int n = nodeOf(child);
  if (n <= 0) return {};
  const int p = tree_.nodes[static_cast<std::size_t>(n)].parent;
  if (p <= 0) return {};
  return createIndex(rowOfNode(p), 0, static_cast<quintptr>(p));
}

int BehaviourModel::rowCount(const QModelIndex& parent) const {
  if (parent.isValid() && parent.column() != 0) return 0;
  int first = -1, count = 0;
  if (!parent.isValid()) first = tree_.nodes.empty() ? -1 : tree_.nodes[0].first_child, count = conditionCount();
  else if (const int p = nodeOf(parent); p > 0) first = tree_.nodes[static_cast<std::size_t>(p)].first_child;
  for (int c = first; c >= 0; c = tree_.nodes[static_cast<std::size_t>(c)].next_sibling) ++count;
  return count;
}

int BehaviourModel::columnCount(const QModelIndex&) const { return columns; }

QVariant BehaviourModel::data(const QModelIndex& index, int role) const {
  const std::size_t line = lineOf(index);
  if (line == 0) return {};
  const auto [keyword, rest] = bt::split_keyword(content(line));
  const bool motion = isMotion(index);
  const bool condition = conditionOf(index) >= 0;
  if (role == Qt::DisplayRole || role == Qt::EditRole) {
    if (condition) {
      const std::size_t colon = rest.find(':');
      const std::string name = rest.substr(0, colon), test = colon == std::string::npos ? std::string() : rest.substr(colon + 1);
      if (index.column() == nodeColumn) return QStringLiteral("condition %1").arg(q(name));
      if (index.column() == parametersColumn) return q(test).trimmed();
      return {};
    }
    if (index.column() == nodeColumn) return q(keyword);
    if (index.column() == parametersColumn) return q(motion ? motionParts(rest).second : rest);
    if (index.column() == fileColumn && motion) return q(motionParts(rest).first);
    return {};
  }
  if (role == Qt::ToolTipRole) {
    QString tip = QStringLiteral("line %1: %2").arg(line).arg(q(content(line)));
    if (motion) tip += QStringLiteral("\n%1\nDouble-click the file to open it in the pose editor").arg(motionPath(index));
    if (index.column() == parametersColumn && flags(index).testFlag(Qt::ItemIsEditable))
      tip += QStringLiteral("\nDouble-click to edit; the reader checks it");
    return tip;
  }
  // the node the robot runs now
  if (line == running_ && !condition) {
    if (role == Qt::BackgroundRole) return QBrush(QColor(255, 214, 102));
    if (role == Qt::FontRole) {
      QFont f;
      f.setBold(true);
      return f;
    }
  }
  if (role == Qt::ForegroundRole && condition) return QBrush(QColor(90, 90, 150));
  return {};
}

bool BehaviourModel::setData(const QModelIndex& index, const QVariant& value, int role) {
  if (role != Qt::EditRole || index.column() != parametersColumn || !flags(index).testFlag(Qt::ItemIsEditable)) return false;
  if (value.toString() == data(index, Qt::EditRole).toString()) return true;  // nothing changed
  const std::size_t line = lineOf(index);
  const auto [keyword, rest] = bt::split_keyword(content(line));
  const QString v = value.toString().trimmed();
  QString text;
  if (conditionOf(index) >= 0) text = QStringLiteral("condition %1: %2").arg(q(rest.substr(0, rest.find(':'))), v);
  else if (isMotion(index)) text = QStringLiteral("motion %1 %2").arg(q(motionParts(rest).first), v).trimmed();
  else text = QStringLiteral("%1 %2").arg(q(keyword), v).trimmed();
  return setLine(line, text);
}

Qt::ItemFlags BehaviourModel::flags(const QModelIndex& index) const {
  if (!index.isValid()) return Qt::NoItemFlags;
  Qt::ItemFlags f = Qt::ItemIsEnabled | Qt::ItemIsSelectable;
  if (index.column() == parametersColumn &&
      (conditionOf(index) >= 0 || takesParameters(bt::split_keyword(content(lineOf(index))).first)))
    f |= Qt::ItemIsEditable;
  return f;
}

QVariant BehaviourModel::headerData(int section, Qt::Orientation orientation, int role) const {
  if (orientation != Qt::Horizontal || role != Qt::DisplayRole) return {};
  switch (section) {
    case nodeColumn: return QStringLiteral("Node");
    case parametersColumn: return QStringLiteral("Parameters / condition");
    case fileColumn: return QStringLiteral("Motion file");
    default: return {};
  }
}

// ---- Play ----

kme::client::Status uploadAndRun(kme::client::Connection& c, const std::string& text, const std::string& path) {
  using kme::client::Error;
  const RobotDescription robot = robot_for_joints(c.info().robot, c.info().joints);
  const LoadedBehaviour b = load_behaviour_text(text, path, &robot);
  if (b.diagnostics.has_errors()) return Error{Error::Kind::invalid, 0, b.diagnostics.first_error() + "; not played"};
  if (b.robot->joint_names() != c.info().joints)
    return Error{Error::Kind::invalid, 0, "its motions are for robot '" + b.robot->name + "', the server drives '" + c.info().robot + "'"};
  if (auto up = c.upload_behaviour(text, b.motions, b.motion_names); !up) return up;
  if (auto run = c.run_behaviour(false); !run) return run.error();
  return kme::client::Done{};
}

}  // namespace kme::editor
