// What `kme check` finds in the edited motion, for the pose table (a mark and the messages on the
// pose's row), the Curves view (a bar in its findings lane) and the 3D view, and the "fix this"
// actions (stretch a pose's transition, clamp a pose to its limits), each one undo step.
//
// The analysis itself needs the body layer (MuJoCo), which the editor's core does not link: the 3D
// view's dock gives a Provider (kme::analysis::analyze on its body model) and the Fixers
// (kme::analysis::stretch_pose, clamp). Without one there are no findings and no fixes.
#pragma once

#include <functional>
#include <optional>
#include <vector>

#include <QObject>
#include <QString>
#include <QTimer>

#include "kme/check.hpp"
#include "kme/motion.hpp"

namespace kme::editor {

class Document;

class MotionFindings final : public QObject {
  Q_OBJECT
 public:
  using Provider = std::function<std::vector<kme::Finding>(const kme::Motion&)>;
  // the fixed motion and what was done ("time 0.300 s -> 0.751 s"), or nullopt and why not
  using Fixer = std::function<std::optional<kme::Motion>(const kme::Motion&, int pose, QString* what)>;
  struct Fixers {
    Fixer stretch, clamp;
  };

  explicit MotionFindings(Document* document);

  void setProvider(Provider provider, Fixers fixers = {});
  bool available() const { return static_cast<bool>(provider_); }

  const std::vector<kme::Finding>& all() const { return findings_; }
  std::vector<kme::Finding> forPose(int row) const;
  // the messages of a pose's findings, one a line ("" when none)
  QString text(int row) const;
  // a finding there that stretching fixes (velocity, acceleration, torque) / clamping (limit)
  bool canStretch(int row) const;
  bool canClamp(int row) const;

  // "fix this": one undo step each; "" or why nothing was done
  QString stretchPose(int row);
  QString clampPose(int row);

  // the analysis runs shortly after an edit (edits in a row run it once); now, for tests
  void refreshNow();

 signals:
  void changed();

 private:
  QString apply(const Fixer& fixer, int row, const QString& verb);

  Document* document_;
  Provider provider_;
  Fixers fixers_;
  std::vector<kme::Finding> findings_;
  QTimer timer_;
};

}  // namespace kme::editor
