// The 3D view's widget: MuJoCo's renderer (mjr_) in an OpenGL window of its own (a QWindow with
// its context, in a window container), so a frame is MuJoCo's render and the window's swap, with
// nothing of Qt's composition between (a QOpenGLWidget's framebuffer, composed into the top-level
// window by Qt, doubled a frame's cost on a software rasteriser: docs/benchmarks.md). With
// hardware OpenGL MuJoCo draws into its multisampled offscreen framebuffer, blitted (resolved) into
// the window's; with software OpenGL (Mesa llvmpipe under Xvfb: no multisampling) straight into
// the window's. The window takes no input: the mouse reaches this widget through it (what a window
// system delivers to it all the same is passed on), and the keyboard focus stays with the widgets.
// The lines over the picture are labels painted into the frame.
//
// Mouse: left drag on the robot drags that body (signals; CartesianDrag turns them into poses),
// left drag elsewhere (or with Shift) orbits, right drag pans, the wheel zooms toward the point
// under the mouse (up: closer); a click on a body selects its chain; the body a drag would grab is
// lit while the mouse is over it (picked at most every kHoverMs). Renders only when asked
// (update()), so an idle editor costs nothing. Where there is no OpenGL (the offscreen platform)
// there is no window: the labels are shown as widgets, and the picture is not drawn.
#pragma once

#include <QImage>
#include <QOpenGLExtraFunctions>
#include <QPixmap>
#include <QWidget>

#include <mujoco/mujoco.h>

#include "kme/body/state.hpp"

class QLabel;
class QOpenGLContext;
class QTimer;
class QWindow;

namespace kme::editor {

class BodyScene;
class BodySurface;

// whether this display gives OpenGL contexts (the 3D view needs one; tried once); why not in `why`
bool openGLAvailable(QString* why);

class BodyView final : public QWidget, protected QOpenGLExtraFunctions {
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
  // a new picture, drawn when Qt next paints (hides QWidget::update: the picture is the window's)
  void update();
  // the picture as drawn now, labels included (null: no OpenGL)
  QImage grabFramebuffer();
  // the window MuJoCo draws into (nullptr: no OpenGL here)
  QWindow* glWindow() const;
  // the OpenGL context (nullptr: none yet, or no OpenGL), made current for this thread's calls
  QOpenGLContext* context() const;
  void makeCurrent();
  void doneCurrent();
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
  void resizeEvent(QResizeEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  void wheelEvent(QWheelEvent* event) override;
  void leaveEvent(QEvent* event) override;

 private:
  friend class BodySurface;
  // called by the window with its context current
  void initializeGL();
  void paintGL();
  void paintLabels();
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
  // the window MuJoCo draws into (owned by container_; nullptr: no OpenGL here)
  BodySurface* surface_ = nullptr;
  QWidget* container_ = nullptr;
  // the labels as painted into the frame (with a window they are never shown as widgets)
  bool infoShown_ = false, bannerShown_ = false, placeholderShown_ = false;
  QPixmap infoPicture_, bannerPicture_, placeholderPicture_;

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
