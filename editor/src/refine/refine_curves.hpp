// The refined motion's curve of one joint over the original's, both as the robot plays them
// (CurvesModel: libkme's resolver, the same curves as the Curves dock); a small plot for the
// Refine dialog, nothing to edit.
#pragma once

#include <QWidget>

#include "curves_model.hpp"

namespace kme::editor {

class RefineCurves final : public QWidget {
  Q_OBJECT
 public:
  explicit RefineCurves(QWidget* parent = nullptr);

  // the two motions (the same robot, the same poses); `joint`: the joint shown (wire order)
  void setMotions(const kme::Motion& original, const kme::Motion& refined, const kme::RobotDescription& robot);
  void setJoint(int joint);
  int joint() const { return joint_; }
  bool hasMotions() const { return hasMotions_; }
  // the plotted samples (for the tests): the original's and the refined curve's values of the joint
  const CurvesModel& original() const { return original_; }
  const CurvesModel& refined() const { return refined_; }

  QSize sizeHint() const override { return {520, 220}; }
  QSize minimumSizeHint() const override { return {300, 160}; }

 protected:
  void paintEvent(QPaintEvent* event) override;

 private:
  CurvesModel original_, refined_;
  int joint_ = 0;
  bool hasMotions_ = false;
};

}  // namespace kme::editor
