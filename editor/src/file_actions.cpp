#include "file_actions.hpp"

#include <algorithm>

#include <QActionGroup>
#include <QFileDialog>
#include <QFileInfo>
#include <QInputDialog>
#include <QMenu>
#include <QMessageBox>
#include <QSettings>
#include <QStringList>

#include "kme/formats/motion_file.hpp"
#include "kme/interpolation/executor_file.hpp"
#include "kme/retarget.hpp"

namespace kme::editor {

namespace {
// the file dialogs' filters, from libkme's one list of formats: `first` leads, then the others
QString patternsOf(const kme::MotionFormatInfo& f) {
  QStringList patterns;
  for (const auto& p : kme::motion_file_patterns(f.format)) patterns.append(QString::fromStdString(p));
  return patterns.join(QLatin1Char(' '));
}
QString filterOf(const kme::MotionFormatInfo& f) {
  return QStringLiteral("%1 (%2)").arg(QString::fromStdString(f.title), patternsOf(f));
}
QString filters(kme::MotionFormat first, bool writable_only) {
  QStringList out;
  for (const auto& f : kme::motion_formats())
    if (f.format == first) out.prepend(filterOf(f));
    else if (f.writes || !writable_only) out.append(filterOf(f));
  return out.join(QStringLiteral(";;"));
}
QString openFilter() {
  QStringList all;
  for (const auto& f : kme::motion_formats())
    all.append(patternsOf(f));
  return QStringLiteral("Motions (%1);;%2;;All files (*)").arg(all.join(QLatin1Char(' ')), filters(kme::MotionFormat::native, false));
}
const QString motionFilter = openFilter();
const QString saveFilter = filters(kme::MotionFormat::native, true);
const QString kmeFilter = filters(kme::MotionFormat::legacy_kme, true);

QString withSuffix(const QString& path, const QString& suffix) {
  QFileInfo info(path);
  if (!info.suffix().isEmpty()) return path;
  return path + suffix;
}
}  // namespace

FileActions::FileActions(Document* document, QWidget* window) : QObject(window), document_(document), window_(window) {
  askPath = [this](const QString& caption, const QString& filter, bool save, const QString& suggestion) {
    return save ? QFileDialog::getSaveFileName(window_, caption, suggestion, filter)
                : QFileDialog::getOpenFileName(window_, caption, suggestion, filter);
  };
  askSave = [this](const QString& question) {
    auto b = QMessageBox::question(window_, QStringLiteral("Unsaved changes"), question,
                                   QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel, QMessageBox::Save);
    return b == QMessageBox::Save ? Answer::save : b == QMessageBox::Discard ? Answer::discard : Answer::cancel;
  };
  askMotion = [this](const QString& file, const QStringList& motions) {
    bool ok = false;
    auto choice = QInputDialog::getItem(window_, QStringLiteral("Open one motion"),
                                        QStringLiteral("%1 holds %2 motions. Which one?").arg(file).arg(motions.size()),
                                        motions, 0, false, &ok);
    return ok ? choice : QString();
  };
  askTimeScale = [this](double scale) -> std::optional<double> {
    QStringList items{QStringLiteral("scaled: times × %1 (the playback time scale) written into the file").arg(scale, 0, 'f', 2),
                      QStringLiteral("nominal: the times as designed (× 1)"),
                      QStringLiteral("another factor…")};
    bool ok = false;
    auto choice = QInputDialog::getItem(window_, QStringLiteral("Export time-scaled"),
                                        QStringLiteral("Which transition times go into the file?"), items, 0, false, &ok);
    if (!ok) return std::nullopt;
    if (choice == items[0]) return scale;
    if (choice == items[1]) return 1.0;
    double f = QInputDialog::getDouble(window_, QStringLiteral("Export time-scaled"),
                                       QStringLiteral("Multiply every transition time by (2 = twice as slow):"), scale, 0.01, 100, 2, &ok);
    return ok ? std::optional<double>(f) : std::nullopt;
  };
  installExportDialogs();
}

void FileActions::installExportDialogs() {
  askResampleStep = [this](double suggested) -> std::optional<double> {
    bool ok = false;
    const double ms = QInputDialog::getDouble(
        window_, QStringLiteral("Export as original KME"),
        QStringLiteral("The original KME plays linear poses only: the other kinds are cut into linear steps.\n"
                       "Step in milliseconds (at least 200: the original KME played a shorter time as 1 s):"),
        suggested * 1000, 200, 3600000, 0, &ok);
    return ok ? std::optional<double>(ms / 1000) : std::nullopt;
  };
  showExportReport = [this](const QString& title, const QStringList& lines) {
    QMessageBox box(QMessageBox::Information, title,
                    QStringLiteral("Written. What the file does not hold exactly:"), QMessageBox::Ok, window_);
    box.setInformativeText(lines.join(QStringLiteral("\n\n")));
    box.exec();
  };
}

bool FileActions::report(const LoadReport& r) {
  emit message(r.summary, !r.ok);
  if (!r.messages.isEmpty()) emit messageLines(r.messages, !r.ok);
  emit status(r.summary);
  return r.ok;
}

bool FileActions::maybeSave() {
  if (!document_->isDirty()) return true;
  switch (askSave(QStringLiteral("%1 has unsaved changes. Save them?").arg(document_->displayName()))) {
    case Answer::save: return save();
    case Answer::discard: return true;
    case Answer::cancel: return false;
  }
  return false;
}

void FileActions::newFile() {
  if (!maybeSave()) return;
  document_->newMotion();
  emit status(QStringLiteral("New motion for robot %1").arg(QString::fromStdString(document_->robot().name)));
}

bool FileActions::openDialog() {
  if (!maybeSave()) return false;
  QString dir = document_->filePath().isEmpty() ? QString() : QFileInfo(document_->filePath()).absolutePath();
  QString path = askPath(QStringLiteral("Open motion"), motionFilter, false, dir);
  if (path.isEmpty()) return false;
  return openAsking(path);
}

bool FileActions::openPath(const QString& path) {
  if (!maybeSave()) return false;
  return openAsking(path);
}

bool FileActions::openAsking(const QString& path) {
  const kme::RobotDescription before = document_->robot();
  auto r = document_->open(path);
  if (!r.ok && r.motionsInFile.size() > 1) {
    const QString chosen = askMotion(QFileInfo(path).fileName(), r.motionsInFile);
    if (chosen.isEmpty()) return false;
    r = document_->open(path, chosen);
  }
  if (r.ok) addRecent(document_->filePath());
  // a motion for a robot of other joints: the editor switched to it, and offers the way back
  if (r.ok && r.robotChanged && document_->robot().joint_names() != before.joint_names() &&
      kme::choose_joint_map(document_->motion().joints, before).map)
    r.messages << QStringLiteral("%1 is a motion for %2; the editor was on %3. File > Retarget onto > %3 moves it "
                                 "onto %3 (a new motion: the file stays as it is)")
                      .arg(QFileInfo(path).fileName(), QString::fromStdString(document_->robot().name),
                           QString::fromStdString(before.name));
  return report(r);
}

namespace {
// a file Save cannot write back: a format KME only reads, or one of several motions in a file
bool cannotSaveInPlace(const QString& path) {
  const auto format = kme::format_from_path(path.toStdString());
  return !format || !kme::format_info(*format).writes || kme::format_info(*format).holds_many;
}
}  // namespace

bool FileActions::save() {
  if (!document_->savesInPlace()) return saveAs();
  if (!document_->motionInFile().isEmpty()) {
    // one motion of a file of several, written back into it
    auto error = document_->save();
    if (!error.isEmpty()) {
      emit message(QStringLiteral("Cannot save %1: %2").arg(document_->filePath(), error), true);
      emit status(QStringLiteral("Save failed: %1").arg(error));
      return false;
    }
    emit status(QStringLiteral("Saved motion '%1' into %2").arg(document_->motionInFile(), document_->filePath()));
    return true;
  }
  return saveTo(document_->filePath());
}

bool FileActions::saveAs() {
  QString suggestion = document_->filePath().isEmpty() ? QStringLiteral("motion.kmotion") : document_->filePath();
  // a motion read from a format KME does not write is saved as a .kmotion beside it
  if (!document_->filePath().isEmpty() && cannotSaveInPlace(suggestion)) {
    const QFileInfo from(suggestion);
    suggestion = from.absolutePath() + QLatin1Char('/') + from.completeBaseName() + QStringLiteral(".kmotion");
  }
  QString path = askPath(QStringLiteral("Save motion as"), saveFilter, true, suggestion);
  if (path.isEmpty()) return false;
  // saved into a format that holds less: what it lost, in the dialog (a later Save says it in Messages)
  return saveTo(withSuffix(path, QStringLiteral(".kmotion")), true);
}

bool FileActions::saveTo(const QString& path, bool report) {
  QStringList notes;
  auto error = document_->saveAs(path, &notes);
  if (!error.isEmpty()) {
    emit message(QStringLiteral("Cannot save %1: %2").arg(path, error), true);
    emit status(QStringLiteral("Save failed: %1").arg(error));
    return false;
  }
  if (report && !notes.isEmpty() && showExportReport) showExportReport(QStringLiteral("Save motion as"), notes);
  addRecent(document_->filePath());
  emit status(QStringLiteral("Saved %1").arg(document_->filePath()));
  return true;
}

bool FileActions::exportFile(ExportKind kind, const QString& givenPath, std::optional<double> scale) {
  ExportOptions options;
  QString caption;
  if (kind == ExportKind::originalKme) {
    options.format = kme::MotionFormat::legacy_kme;
    caption = QStringLiteral("Export as original KME");
    if (!document_->motion().all_linear()) {
      const auto step = askResampleStep(kme::default_resample_period);
      if (!step) return false;
      options.resamplePeriod = std::max(*step, kme::default_resample_period);
    }
  } else if (kind == ExportKind::mirrored) {
    options.mirrored = true;
    caption = QStringLiteral("Export mirrored motion");
  } else {
    if (!scale) scale = askTimeScale(playbackScale());
    if (!scale) return false;
    options.timeScale = *scale;
    caption = QStringLiteral("Export time-scaled motion (× %1)").arg(*scale, 0, 'f', 2);
  }
  QString base = document_->filePath().isEmpty() ? QStringLiteral("motion") : QFileInfo(document_->filePath()).completeBaseName();
  QString dir = document_->filePath().isEmpty() ? QString() : QFileInfo(document_->filePath()).absolutePath() + QLatin1Char('/');
  QString suffix = kind == ExportKind::mirrored ? QStringLiteral("-mirrored") : kind == ExportKind::timeScaled ? QStringLiteral("-scaled") : QString();
  QString path = givenPath.isEmpty() ? askPath(caption, kmeFilter, true, dir + base + suffix + QStringLiteral(".kme")) : givenPath;
  if (path.isEmpty()) return false;
  path = withSuffix(path, QStringLiteral(".kme"));
  if (kind != ExportKind::originalKme) options.format.reset();  // by the chosen extension
  QStringList warnings;
  auto error = document_->exportTo(path, options, &warnings);
  if (!warnings.isEmpty()) emit messageLines(warnings, false);
  if (!error.isEmpty()) {
    emit message(QStringLiteral("Cannot export %1: %2").arg(path, error), true);
    return false;
  }
  if (!warnings.isEmpty() && showExportReport) showExportReport(caption, warnings);
  emit message(QStringLiteral("%1: wrote %2").arg(caption, path), false);
  emit status(QStringLiteral("Exported %1").arg(path));
  return true;
}

bool FileActions::exportExecutor(const QString& givenPath) {
  const QString caption = QStringLiteral("Export for the executor");
  const QString base = document_->filePath().isEmpty() ? QStringLiteral("motion") : QFileInfo(document_->filePath()).completeBaseName();
  const QString dir = document_->filePath().isEmpty() ? QString() : QFileInfo(document_->filePath()).absolutePath() + QLatin1Char('/');
  QString path = givenPath.isEmpty()
                     ? askPath(caption, QStringLiteral("KME executor motions (*.kmx)"), true, dir + base + QStringLiteral(".kmx"))
                     : givenPath;
  if (path.isEmpty()) return false;
  path = withSuffix(path, QStringLiteral(".kmx"));
  const kme::Motion motion = document_->motion();
  if (motion.poses.empty()) {
    emit message(QStringLiteral("Cannot export %1: the sequence has no poses").arg(path), true);
    return false;
  }
  const std::string error = kme::write_executor_file(path.toStdString(), motion, document_->robot());
  if (!error.empty()) {
    emit message(QStringLiteral("Cannot export %1: %2").arg(path, QString::fromStdString(error)), true);
    return false;
  }
  emit message(QStringLiteral("%1: wrote %2 (%3 poses for robot %4; load it with kme::exec::Executor::load_file)")
                   .arg(caption, path)
                   .arg(motion.poses.size())
                   .arg(QString::fromStdString(document_->robot().name)),
               false);
  emit status(QStringLiteral("Exported %1").arg(path));
  return true;
}

bool FileActions::chooseRobot(const QString& nameOrPath) {
  auto loaded = kme::find_robot(nameOrPath.toStdString());
  if (!loaded.robot) {
    LoadReport r;
    r.summary = QStringLiteral("Cannot load robot %1: %2").arg(nameOrPath, QString::fromStdString(loaded.diagnostics.first_error()));
    for (const auto& d : loaded.diagnostics.all()) r.messages << QString::fromStdString(d.to_string());
    return report(r);
  }
  // the motion is kept when it has the new robot's joints; else it is replaced by a new one
  if (document_->motion().joints != loaded.robot->joint_names() && !maybeSave()) return false;
  document_->setRobot(*loaded.robot);
  LoadReport r;
  r.ok = true;
  r.summary = QStringLiteral("Robot %1: %2 joints").arg(QString::fromStdString(loaded.robot->name)).arg(loaded.robot->size());
  for (const auto& d : loaded.diagnostics.all()) r.messages << QString::fromStdString(d.to_string());
  return report(r);
}

bool FileActions::retargetOnto(const QString& nameOrPath) {
  auto loaded = kme::find_robot(nameOrPath.toStdString());
  LoadReport r;
  if (!loaded.robot) {
    r.summary = QStringLiteral("Cannot load robot %1: %2").arg(nameOrPath, QString::fromStdString(loaded.diagnostics.first_error()));
    return report(r);
  }
  const QString from = QString::fromStdString(document_->robot().name);
  const QString error = document_->retargetOnto(*loaded.robot, &r.messages);
  r.ok = error.isEmpty();
  r.summary = r.ok ? QStringLiteral("Retargeted the motion from %1 onto %2: %3 poses, not saved yet")
                         .arg(from, QString::fromStdString(loaded.robot->name))
                         .arg(document_->poseCount())
                   : QStringLiteral("Cannot retarget onto %1: %2").arg(nameOrPath, error);
  return report(r);
}

void FileActions::fillRetargetMenu(QMenu* menu) {
  menu->clear();
  for (const auto& name : kme::bundled_robot_names()) {
    if (name == document_->robot().name) continue;
    auto* a = menu->addAction(QString::fromStdString(name));
    connect(a, &QAction::triggered, this, [this, name] { retargetOnto(QString::fromStdString(name)); });
  }
}

bool FileActions::chooseRobotFile() {
  QString path = askPath(QStringLiteral("Robot description"), QStringLiteral("Robot descriptions (*.xml);;All files (*)"), false, {});
  return !path.isEmpty() && chooseRobot(path);
}

QStringList FileActions::recentFiles() const {
  return QSettings().value(QStringLiteral("recentFiles")).toStringList();
}

void FileActions::addRecent(const QString& path) {
  QSettings settings;
  QStringList files = settings.value(QStringLiteral("recentFiles")).toStringList();
  files.removeAll(path);
  files.prepend(path);
  while (files.size() > 10) files.removeLast();
  settings.setValue(QStringLiteral("recentFiles"), files);
}

void FileActions::fillRecentMenu(QMenu* menu) {
  menu->clear();
  const auto files = recentFiles();
  for (const auto& f : files) {
    auto* a = menu->addAction(QFileInfo(f).fileName() + QStringLiteral("  —  ") + QFileInfo(f).absolutePath());
    connect(a, &QAction::triggered, this, [this, f] { openPath(f); });
  }
  if (files.isEmpty()) menu->addAction(QStringLiteral("(no recent files)"))->setEnabled(false);
}

void FileActions::fillRobotMenu(QMenu* menu) {
  menu->clear();
  auto* group = new QActionGroup(menu);
  for (const auto& name : kme::bundled_robot_names()) {
    auto loaded = kme::find_robot(name);
    QString label = QString::fromStdString(name);
    if (loaded.robot) label += QStringLiteral("  (%1 joints)").arg(loaded.robot->size());
    auto* a = menu->addAction(label);
    a->setCheckable(true);
    a->setChecked(name == document_->robot().name);
    group->addAction(a);
    connect(a, &QAction::triggered, this, [this, name] { chooseRobot(QString::fromStdString(name)); });
  }
}

}  // namespace kme::editor
