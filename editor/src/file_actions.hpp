// The File menu's work: new / open / save / save as / export / recent files / robot choice, the
// unsaved-changes prompt and the dialogs. The questions go through replaceable hooks so tests
// (and scripts) can answer them without modal dialogs.
#pragma once

#include <functional>
#include <optional>

#include <QObject>
#include <QString>
#include <QStringList>

#include "document.hpp"

class QMenu;
class QWidget;

namespace kme::editor {

class FileActions final : public QObject {
  Q_OBJECT
 public:
  enum class Answer { save, discard, cancel };
  enum class ExportKind { originalKme, mirrored, timeScaled };

  FileActions(Document* document, QWidget* window);

  // ---- hooks (defaults: dialogs) ----
  // a path to open (save=false) or to write (save=true); "" = cancelled
  std::function<QString(const QString& caption, const QString& filter, bool save, const QString& suggestion)> askPath;
  std::function<Answer(const QString& question)> askSave;
  // time-scaled export: the factor to bake into the file, nullopt = cancelled
  std::function<std::optional<double>(double playbackScale)> askTimeScale;
  std::function<double()> playbackScale = [] { return 1.0; };
  // the original .kme export of a motion with other kinds than linear: the resampling step in
  // seconds (at least 0.2, as kme convert --resample-ms), nullopt = cancelled
  std::function<std::optional<double>(double suggested)> askResampleStep;
  // after an export: what the file could not hold exactly (the loss report, the resampling and
  // its deviation), shown in the export's own dialog; not called when everything was kept
  std::function<void(const QString& title, const QStringList& lines)> showExportReport;
  // a file holding several motions (a ROBOTIS action file's pages): the one to open, "" = cancelled
  std::function<QString(const QString& file, const QStringList& motions)> askMotion;

  // ---- operations (true: done) ----
  bool maybeSave();  // unsaved changes: save, discard or cancel
  void newFile();
  bool openDialog();
  bool openPath(const QString& path);  // asks about unsaved changes first
 private:
  void installExportDialogs();  // the default askResampleStep and showExportReport
  // opens path; a file of several motions asks which one (askMotion) and opens that
  bool openAsking(const QString& path);

 public:
  bool save();
  bool saveAs();
  // report: what the file does not hold goes to showExportReport too (Save As), not only Messages
  bool saveTo(const QString& path, bool report = false);
  bool exportFile(ExportKind kind, const QString& path = {}, std::optional<double> scale = {});
  // the motion for the executor a robot controller embeds (.kmx, as kme compile writes it: only
  // what the executor accepts); path "" asks
  bool exportExecutor(const QString& path = {});
  bool chooseRobot(const QString& nameOrPath);
  bool chooseRobotFile();
  // the motion moved onto another robot (Document::retargetOnto), said in Messages
  bool retargetOnto(const QString& nameOrPath);

  // recent files (QSettings "recentFiles"), newest first
  QStringList recentFiles() const;
  void fillRecentMenu(QMenu* menu);
  void fillRobotMenu(QMenu* menu);
  // File > Retarget onto: every bundled robot but the editor's
  void fillRetargetMenu(QMenu* menu);

 signals:
  void message(const QString& text, bool isError);
  void messageLines(const QStringList& lines, bool isError);
  void status(const QString& text);

 private:
  void addRecent(const QString& path);
  bool report(const LoadReport& r);

  Document* document_;
  QWidget* window_;
};

}  // namespace kme::editor
