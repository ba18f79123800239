// Simulator ▸ Refine…: kme refine (kme::analysis::refine) on the open motion, in a worker thread.
// The goal and start default to the motion's own (as kme refine takes them), with the budget, the
// trials per candidate and the seed; a progress bar counts the rollouts, a line says the generation
// and the best success rate against the seed's; Cancel stops at the next generation with the best
// so far. At the end a before/after summary and the refined curve of a chosen joint over the
// original; Apply replaces the document's poses as one undo step, Discard leaves the motion as it
// was. Only the simulation library runs: the connected robot never moves.
//
// installRefine(window) puts the action in the Simulator menu (the program links this part when the
// analysis library is built).
#pragma once

#include <atomic>
#include <memory>

#include <QDialog>

#include "kme/motion.hpp"
#include "kme/robot.hpp"

class QAction;
class QCheckBox;
class QComboBox;
class QLabel;
class QLineEdit;
class QProgressBar;
class QPushButton;
class QSpinBox;
class QThread;

namespace kme::analysis {
struct RefineReport;
}

namespace kme::editor {

class MainWindow;
class RefineCurves;

class RefineDialog final : public QDialog {
  Q_OBJECT
 public:
  explicit RefineDialog(MainWindow* window);
  ~RefineDialog() override;

  QComboBox* goalChoice() const { return goal_; }
  QComboBox* startChoice() const { return start_; }
  QSpinBox* budget() const { return budget_; }
  QSpinBox* trials() const { return trials_; }
  QSpinBox* seed() const { return seed_; }
  QLineEdit* joints() const { return joints_; }
  QCheckBox* varyTime() const { return varyTime_; }
  QCheckBox* varyJoints() const { return varyJoints_; }
  QProgressBar* progress() const { return progress_; }
  QLabel* status() const { return status_; }
  QLabel* summary() const { return summary_; }
  QComboBox* jointChoice() const { return plotJoint_; }
  RefineCurves* curves() const { return curves_; }
  QPushButton* startButton() const { return startButton_; }
  QPushButton* cancelButton() const { return cancelButton_; }
  QPushButton* applyButton() const { return applyButton_; }
  QPushButton* discardButton() const { return discardButton_; }

  bool running() const { return thread_ != nullptr; }
  // the last run's report (nullptr before one ends)
  const analysis::RefineReport* report() const { return report_.get(); }

  // what the buttons do: start a run on the document's motion ("" or why not), ask the run to stop
  // at its next generation, replace the document's poses by the refined ones (one undo step; "" or
  // why not)
  QString start();
  void cancel();
  QString apply();

 signals:
  void progressed(int generation, qint64 rollouts);  // after each generation of the run
  void finished();                                   // a run ended (report() is its report)

 protected:
  // closing (Discard, Esc, the title bar) while a run is in progress stops it first
  void closeEvent(QCloseEvent* event) override;
  void reject() override;

 private:
  void onProgress(int generation, long candidates, long rollouts, long rejected, double best, double seedRate);
  void onFinished();
  void showReport();
  void setRunning(bool running);
  QString fail(const QString& why);  // shown in red; returns `why`

  MainWindow* window_;
  QComboBox* goal_ = nullptr;
  QComboBox* start_ = nullptr;
  QSpinBox* budget_ = nullptr;
  QSpinBox* trials_ = nullptr;
  QSpinBox* seed_ = nullptr;
  QLineEdit* joints_ = nullptr;
  QCheckBox* varyTime_ = nullptr;
  QCheckBox* varyJoints_ = nullptr;
  QProgressBar* progress_ = nullptr;
  QLabel* status_ = nullptr;
  QLabel* summary_ = nullptr;
  QComboBox* plotJoint_ = nullptr;
  RefineCurves* curves_ = nullptr;
  QPushButton* startButton_ = nullptr;
  QPushButton* cancelButton_ = nullptr;
  QPushButton* applyButton_ = nullptr;
  QPushButton* discardButton_ = nullptr;
  QWidget* form_ = nullptr;

  QThread* thread_ = nullptr;
  bool closeAfterRun_ = false;
  std::shared_ptr<std::atomic<bool>> cancel_;
  kme::Motion seed_motion_;  // what the run started from (Apply checks the document still holds it)
  kme::RobotDescription robot_;
  std::shared_ptr<analysis::RefineReport> report_;
};

// the Simulator menu's "Refine…" (objectName actionRefine): opens a RefineDialog on the open motion
QAction* installRefine(MainWindow* window);

}  // namespace kme::editor
