// The 3D view's widget: MuJoCo's renderer (mjr_) inside a QOpenGLWidget. MuJoCo's window path
// would bind framebuffer 0, which is not Qt's: with hardware OpenGL it draws into its multisampled
// offscreen framebuffer, blitted (resolved) into the widget's; with software OpenGL (Mesa llvmpipe
// under Xvfb: no multisampling) straight into the widget's framebuffer, as its offscreen target.
//
// Mouse: left drag on the robot drags that body (signals; CartesianDrag turns them into poses),
// left drag elsewhere (or with Shift) orbits, right drag pans, the wheel zooms toward the point
// under the mouse (up: closer); a click on a body selects its chain; the body a drag would grab is
// lit while the mouse is over it (picked at most every kHoverMs). Renders only when asked
// (update()), so an idle editor costs nothing.
#pragma once

#include <QOpenGLExtraFunctions>
#include <QOpenGLWidget>

#include <mujoco/mujoco.h>

#include "kme/body/state.hpp"

class QLabel;
class QTimer;

namespace kme::editor {

class BodyScene;

class BodyView final : public QOpenGLWidget, protected QOpenGLExtraFunctions {
  Q_OBJECT
 public:
  explicit BodyView(QWidget* parent = nullptr);
  ~BodyView() override;

  // the scene drawn (not owned; nullptr: none, with `why` shown instead)
  void setScene(BodyScene* scene, const QString& why = {});
  BodyScene* scene() const { return scene_; }

  // a line over the picture's top left (the margin, what is shown), and a banner (a fall; empty: none)
  void setInfo(const QString& html);
  void setBanner(const QString& text);
  QString bannerText() const;
  QString infoText() const;  // the info line's rich text

  // OpenGL state: "" while fine, else what went wrong (no OpenGL, a renderer MuJoCo cannot use)
  QString glProblem() const { return glProblem_; }
  bool rendering() const { return context_ready_; }
  // a software rasteriser (Mesa's llvmpipe under Xvfb, ...): the view draws without shadows and
  // multisampling then, about three times faster (docs/benchmarks.md)
  bool softwareRenderer() const { return software_; }
  QString renderer() const { return renderer_; }
  quint64 framesRendered() const { return frames_; }
  // the picture in the widget's coordinates for (relx, rely) as MuJoCo wants them
  QPointF relative(const QPointF& widgetPos) const;
  double aspect() const;
  // the share of the view's height at its top the info lines over the picture may cover (two lines)
  double infoShare() const;

 signals:
  void bodyClicked(int body);
  // a drag of a robot body: grabbed at `point` (world); moved: where the grab point should go
  void dragStarted(int body, const kme::body::Vec3& point);
  void dragMoved(const kme::body::Vec3& target);
  void dragFinished();
  void viewChanged();  // the camera moved
  void hoverChanged(int body);  // the body under the mouse (-1: none)
  void resized();

 protected:
  void initializeGL() override;
  void resizeGL(int w, int h) override;
  void paintGL() override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  void wheelEvent(QWheelEvent* event) override;
  void leaveEvent(QEvent* event) override;

 private:
  void makeMujocoContext(int width, int height);
  void freeMujocoContext();
  void layoutLabels();

  BodyScene* scene_ = nullptr;
  mjrContext con_;
  QMetaObject::Connection context_gone_;  // the GL context's aboutToBeDestroyed: frees MuJoCo's objects
  bool context_made_ = false, context_ready_ = false, gl_initialized_ = false;
  int off_width_ = 0, off_height_ = 0;
  QString glProblem_;
  QString renderer_;
  bool software_ = false;
  quint64 frames_ = 0;
  QLabel* info_ = nullptr;
  QLabel* banner_ = nullptr;
  QLabel* placeholder_ = nullptr;

  // the mouse
  enum class Gesture { none, orbit, pan, drag };
  Gesture gesture_ = Gesture::none;
  QPointF pressed_at_, last_;
  bool moved_ = false;
  int press_body_ = -1;
  kme::body::Vec3 grab_{};
  // the hover: where the mouse was last seen, picked when the timer fires
  static constexpr int kHoverMs = 40;
  QTimer* hoverTimer_ = nullptr;
  QPointF hoverAt_;
  void hoverNow();
  void setHover(int body);
};

}  // namespace kme::editor
