// "Check in simulation": the physics check of kme check --sim (kme::analysis::simulate) on the
// edited motion, run in a worker thread, its report in a dock beside the pose table: fell or not,
// the end state, the findings (a click selects the finding's pose), tracking and torque per joint.
// A thin view: the analysis is the library's, the same as the command line's.
//
// installSimCheck(window) is all the main window needs: the editor's core knows nothing of
// MuJoCo, the program links this part when the analysis library is built.
#pragma once

#include <memory>

#include <QDockWidget>

class QAction;
class QComboBox;
class QLabel;
class QTableWidget;
class QThread;

namespace kme::analysis {
struct SimReport;
}

namespace kme::editor {

class MainWindow;

class SimCheckDock final : public QDockWidget {
  Q_OBJECT
 public:
  explicit SimCheckDock(MainWindow* window);
  ~SimCheckDock() override;

  QAction* checkAction() const { return check_; }
  // "Try on the simulated robot": the connected kme-server (sim backend) lays its robot down in
  // pose 1 as the start says (or stands it up), plays the motion there, and the check of the same
  // start gives the verdict here
  QAction* tryAction() const { return try_; }
  QComboBox* startChoice() const { return start_; }
  QLabel* summary() const { return summary_; }
  QTableWidget* findings() const { return findings_; }
  QTableWidget* joints() const { return joints_; }
  bool running() const { return thread_ != nullptr; }
  // the report shown is of another motion, or of this one before an edit
  bool stale() const { return stale_; }
  // the last report (nullptr before the first check ends)
  const analysis::SimReport* report() const { return report_.get(); }

  // runs the check on the document's motion now (what the action does)
  void check();
  // lays the connected simulated robot down (or stands it up), plays the motion on it, and checks
  void tryOnRobot();

 signals:
  void checked();  // a report is shown

 private:
  void show(std::shared_ptr<analysis::SimReport> report, const QString& robot);
  void markStale(const QString& why);

  MainWindow* window_;
  QAction* check_ = nullptr;
  QAction* try_ = nullptr;
  QString tried_;  // what tryOnRobot did, said before the verdict of the check it started
  QComboBox* start_ = nullptr;
  QLabel* summary_ = nullptr;
  QTableWidget* findings_ = nullptr;
  QTableWidget* joints_ = nullptr;
  QThread* thread_ = nullptr;
  std::shared_ptr<analysis::SimReport> report_;
  bool stale_ = false;
};

SimCheckDock* installSimCheck(MainWindow* window);

}  // namespace kme::editor
