// body_view.cpp - MuJoCo's renderer in an OpenGL window inside the widget.
#include "body_view.hpp"

#include <cmath>
#include <stdexcept>

#include <QGuiApplication>
#include <QLabel>
#include <QMouseEvent>
#include <QOffscreenSurface>
#include <QOpenGLContext>
#include <QOpenGLFunctions>
#include <QOpenGLPaintDevice>
#include <QWindow>
#include <QPainter>
#include <QTimer>
#include <QWheelEvent>

#include "body_scene.hpp"

namespace kme::editor {

namespace {

constexpr int kOffscreenStep = 256;  // the offscreen buffer grows in steps of this many pixels
constexpr double kClickSlop = 4;     // px a click may move and stay a click

// MuJoCo's default error handler ends the program: ours throws, so the view can say what failed
void throw_mujoco_error(const char* text) { throw std::runtime_error(text ? text : "MuJoCo error"); }

int rounded_up(int v) { return std::max(kOffscreenStep, (v + kOffscreenStep - 1) / kOffscreenStep * kOffscreenStep); }

QLabel* overlay_label(QWidget* parent, const QString& style) {
  auto* l = new QLabel(parent);
  l->setAttribute(Qt::WA_TransparentForMouseEvents);
  l->setStyleSheet(style);
  l->setTextFormat(Qt::RichText);
  l->hide();
  return l;
}

}  // namespace

bool openGLAvailable(QString* why) {
  // tried once: the display does not change while the program runs (the editor asks before it
  // makes the dock, and each view again)
  static const QString problem = [] {
    QOpenGLContext context;
    const QString platform = QGuiApplication::platformName();
    if (!context.create()) return QStringLiteral("no OpenGL on the '%1' display").arg(platform);
    QOffscreenSurface surface;
    surface.setFormat(context.format());
    surface.create();
    if (!surface.isValid() || !context.makeCurrent(&surface))
      return QStringLiteral("an OpenGL context cannot be used on the '%1' display").arg(platform);
    context.doneCurrent();
    return QString();
  }();
  if (why) *why = problem;
  return problem.isEmpty();
}

// the window MuJoCo draws into, with its own OpenGL context: a frame is drawn into its back buffer
// and swapped. A new picture is drawn at the next turn of the event loop (several asked for before
// then are one), not after the 5 ms a QOpenGLWindow's update waits to gather them, which capped the
// view at 50 frames a second on a software rasteriser. Input passes through to the view.
class BodySurface final : public QWindow {
 public:
  explicit BodySurface(BodyView* view) : view_(view) {
    setSurfaceType(QWindow::OpenGLSurface);
    setFlag(Qt::WindowTransparentForInput);
    // MuJoCo needs depth (and stencil for its reflections) in the window's framebuffer
    QSurfaceFormat format = QSurfaceFormat::defaultFormat();
    format.setDepthBufferSize(24);
    format.setStencilBufferSize(8);
    setFormat(format);
  }

  // the window's size in device pixels (what OpenGL draws)
  QSize pixelSize() const {
    const qreal ratio = devicePixelRatio();
    return {std::max(1, static_cast<int>(std::lround(width() * ratio))),
            std::max(1, static_cast<int>(std::lround(height() * ratio)))};
  }

  QOpenGLContext* context() const { return context_.isValid() ? const_cast<QOpenGLContext*>(&context_) : nullptr; }
  bool makeCurrent() { return context_.isValid() && handle() && context_.makeCurrent(this); }
  void doneCurrent() {
    if (context_.isValid()) context_.doneCurrent();
  }

  // input that reaches the window all the same (a window system that does not let it through):
  // the view's, at the same place (the window covers the view from its top left)
  bool event(QEvent* event) override {
    switch (event->type()) {
      case QEvent::MouseButtonPress:
      case QEvent::MouseButtonRelease:
      case QEvent::MouseButtonDblClick:
      case QEvent::MouseMove: {
        const auto* m = static_cast<QMouseEvent*>(event);
        QMouseEvent copy(m->type(), m->position(), m->globalPosition(), m->button(), m->buttons(), m->modifiers());
        QCoreApplication::sendEvent(view_, &copy);
        return true;
      }
      case QEvent::Wheel: {
        const auto* w = static_cast<QWheelEvent*>(event);
        QWheelEvent copy(w->position(), w->globalPosition(), w->pixelDelta(), w->angleDelta(), w->buttons(), w->modifiers(),
                         w->phase(), w->inverted());
        QCoreApplication::sendEvent(view_, &copy);
        return true;
      }
      case QEvent::Leave: {
        QEvent leave(QEvent::Leave);
        QCoreApplication::sendEvent(view_, &leave);
        return true;
      }
      default:
        return QWindow::event(event);
    }
  }

  // a new picture at the next turn of the event loop
  void requestFrame() {
    if (frame_asked_) return;
    frame_asked_ = true;
    QMetaObject::invokeMethod(this, [this] {
      frame_asked_ = false;
      drawFrame();
    }, Qt::QueuedConnection);
  }

  // the picture drawn into the back buffer and read back (null: nothing can be drawn)
  QImage grab() {
    if (!prepare()) return {};
    view_->paintGL();
    const QSize size = pixelSize();
    QImage image(size, QImage::Format_RGBA8888);
    auto* f = context_.functions();
    f->glPixelStorei(GL_PACK_ALIGNMENT, 4);
    f->glReadPixels(0, 0, size.width(), size.height(), GL_RGBA, GL_UNSIGNED_BYTE, image.bits());
    return image.mirrored();
  }

 protected:
  void exposeEvent(QExposeEvent*) override {
    if (isExposed()) drawFrame();
  }
  void resizeEvent(QResizeEvent*) override {
    if (isExposed()) requestFrame();
  }

 private:
  // the context made (at the first frame) and current on this window
  bool prepare() {
    if (!isExposed() || !handle()) return false;
    if (context_.isValid()) return context_.makeCurrent(this);
    if (made_) return false;  // it could not be made: once is enough
    made_ = true;
    context_.setFormat(requestedFormat());
    if (!context_.create() || !context_.makeCurrent(this)) return false;
    view_->initializeGL();
    return true;
  }
  void drawFrame() {
    if (!prepare()) return;
    view_->paintGL();
    context_.swapBuffers(this);
    ++view_->frames_;
  }

  BodyView* view_;
  QOpenGLContext context_;
  bool made_ = false, frame_asked_ = false;
};

BodyView::BodyView(QWidget* parent) : QWidget(parent) {
  setObjectName(QStringLiteral("bodyView"));
  setMinimumSize(240, 200);
  setFocusPolicy(Qt::StrongFocus);
  mjr_defaultContext(&con_);
  // the window MuJoCo draws into, where the display has OpenGL (the offscreen platform shows no
  // windows, so there is nothing to draw into)
  if (QGuiApplication::platformName() != QLatin1String("offscreen") && openGLAvailable(nullptr)) {
    surface_ = new BodySurface(this);
    container_ = QWidget::createWindowContainer(surface_, this);
    container_->setAttribute(Qt::WA_TransparentForMouseEvents);
    container_->setFocusPolicy(Qt::NoFocus);
    container_->setGeometry(rect());
  }
  // the labels: over the window only as pictures of them, so they are nobody's children then
  // (grabbing a child of a window not shown yet lays out, and resizes, the whole window)
  QWidget* labels = surface_ ? nullptr : this;
  info_ = overlay_label(labels, QStringLiteral("QLabel { background: rgba(255,255,255,200); border-radius: 4px; padding: 3px 6px; }"));
  banner_ = overlay_label(labels, QStringLiteral("QLabel { background: rgba(190,20,10,230); color: white; font-weight: bold;"
                                                 " border-radius: 5px; padding: 6px 10px; }"));
  placeholder_ = overlay_label(labels, QStringLiteral("QLabel { color: #404040; padding: 16px; }"));
  placeholder_->setWordWrap(true);
  placeholder_->setAlignment(Qt::AlignCenter);
  // moves without a button pressed come too: the hover, picked at most every kHoverMs
  setMouseTracking(true);
  hoverTimer_ = new QTimer(this);
  hoverTimer_->setSingleShot(true);
  hoverTimer_->setInterval(kHoverMs);
  connect(hoverTimer_, &QTimer::timeout, this, &BodyView::hoverNow);
}

BodyView::~BodyView() {
  // (the window, a child's, destroys the context after this one: its signal must not reach a
  // BodyView that is gone)
  disconnect(context_gone_);
  if (context_made_ && context()) {
    makeCurrent();
    freeMujocoContext();
    doneCurrent();
  }
  if (surface_) {
    delete info_;
    delete banner_;
    delete placeholder_;
  }
}

void BodyView::setScene(BodyScene* scene, const QString& why) {
  if (context_made_ && context()) {
    makeCurrent();
    freeMujocoContext();
    doneCurrent();
  }
  scene_ = scene;
  hoverTimer_->stop();
  if (scene_) scene_->setHoverBody(-1);
  context_ready_ = false;
  placeholder_->setText(why);
  layoutLabels();
  update();
}

void BodyView::setInfo(const QString& html) {
  // (the same line again is no new picture: an idle view draws nothing)
  if (html == info_->text() && infoShown_ == !html.isEmpty()) return;
  info_->setText(html);
  infoShown_ = !html.isEmpty();
  layoutLabels();
}

QString BodyView::infoText() const { return info_->text(); }

void BodyView::setBanner(const QString& text) {
  if (text == banner_->text() && bannerShown_ == !text.isEmpty()) return;
  banner_->setText(text);
  bannerShown_ = !text.isEmpty();
  layoutLabels();
}

QString BodyView::bannerText() const { return bannerShown_ ? banner_->text() : QString(); }

void BodyView::layoutLabels() {
  info_->adjustSize();
  info_->move(6, 6);
  banner_->adjustSize();
  banner_->move(std::max(6, (width() - banner_->width()) / 2), height() - banner_->height() - 10);
  placeholder_->setGeometry(rect());
  placeholderShown_ = !placeholder_->text().isEmpty() && (!glProblem_.isEmpty() || !scene_);
  if (!surface_) {
    // no window: the labels are widgets over an empty view
    info_->setVisible(infoShown_);
    banner_->setVisible(bannerShown_);
    placeholder_->setVisible(placeholderShown_);
    return;
  }
  // a window: the labels are pictures painted into its frame
  infoPicture_ = infoShown_ ? info_->grab() : QPixmap();
  bannerPicture_ = bannerShown_ ? banner_->grab() : QPixmap();
  placeholderPicture_ = placeholderShown_ ? placeholder_->grab() : QPixmap();
  update();
}

void BodyView::update() {
  if (surface_) surface_->requestFrame();
  else QWidget::update();
}

QOpenGLContext* BodyView::context() const { return surface_ ? surface_->context() : nullptr; }

QWindow* BodyView::glWindow() const { return surface_; }

void BodyView::makeCurrent() {
  if (surface_) surface_->makeCurrent();
}

void BodyView::doneCurrent() {
  if (surface_) surface_->doneCurrent();
}

QImage BodyView::grabFramebuffer() { return surface_ ? surface_->grab() : QImage(); }

void BodyView::resizeEvent(QResizeEvent* event) {
  QWidget::resizeEvent(event);
  if (container_) container_->setGeometry(rect());
  layoutLabels();
  emit resized();
}

QPointF BodyView::relative(const QPointF& p) const {
  return {p.x() / std::max(1, width()), 1.0 - p.y() / std::max(1, height())};
}

double BodyView::aspect() const { return static_cast<double>(std::max(1, width())) / std::max(1, height()); }

double BodyView::infoShare() const {
  // its place (6 px), padding (3 + 3 px) and two lines of text
  const double covered = 6 + 6 + 2 * info_->fontMetrics().lineSpacing();
  return std::min(0.3, covered / std::max(1, height()));
}

void BodyView::initializeGL() {
  initializeOpenGLFunctions();
  gl_initialized_ = true;
  // a new OpenGL context: the first, or one Qt made when the dock floated or docked again. MuJoCo's
  // textures and framebuffers belong to the context they were made in: freed with it (while it is
  // still current), and made again in this one at the next paint (they were drawn into a dead
  // framebuffer: a black view and "OpenGL error 0x506")
  context_made_ = context_ready_ = false;
  off_width_ = off_height_ = 0;
  disconnect(context_gone_);
  context_gone_ = connect(context(), &QOpenGLContext::aboutToBeDestroyed, this, [this] {
    if (!context_made_) return;
    makeCurrent();
    freeMujocoContext();
    doneCurrent();
  }, Qt::DirectConnection);
  const auto* name = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  renderer_ = QString::fromUtf8(name ? name : "");
  software_ = renderer_.contains(QLatin1String("llvmpipe"), Qt::CaseInsensitive) ||
              renderer_.contains(QLatin1String("softpipe"), Qt::CaseInsensitive) ||
              renderer_.contains(QLatin1String("software"), Qt::CaseInsensitive);
  const QSurfaceFormat f = context()->format();
  // MuJoCo 2.2 draws with the fixed-function pipeline and framebuffer objects
  if (f.profile() == QSurfaceFormat::CoreProfile)
    glProblem_ = QStringLiteral("OpenGL core profile: MuJoCo's renderer needs a compatibility context");
  else if (f.majorVersion() < 3 && !context()->hasExtension("GL_ARB_framebuffer_object"))
    glProblem_ = QStringLiteral("OpenGL %1.%2 without framebuffer objects: MuJoCo's renderer cannot draw here")
                     .arg(f.majorVersion())
                     .arg(f.minorVersion());
  if (!glProblem_.isEmpty()) {
    placeholder_->setText(QStringLiteral("The 3D view cannot draw: %1").arg(glProblem_));
    layoutLabels();
  }
}

void BodyView::makeMujocoContext(int width, int height) {
  freeMujocoContext();
  // the offscreen buffer's size comes from the model: a copy with ours
  mjModel* copy = mj_copyModel(nullptr, scene_->model()->model());
  if (!copy) return;
  copy->vis.global.offwidth = off_width_ = rounded_up(width);
  copy->vis.global.offheight = off_height_ = rounded_up(height);
  copy->vis.quality.offsamples = software_ ? 0 : 4;
  auto* previous = mju_user_error;
  mju_user_error = throw_mujoco_error;
  try {
    mjr_makeContext(copy, &con_, mjFONTSCALE_100);
    context_made_ = true;
    context_ready_ = true;
    // (MuJoCo draws into the window's framebuffer, which it must have found complete)
    if (!con_.windowAvailable) throw std::runtime_error("the window's OpenGL framebuffer cannot be drawn into");
  } catch (const std::exception& e) {
    glProblem_ = QString::fromUtf8(e.what());
    placeholder_->setText(QStringLiteral("The 3D view cannot draw: %1").arg(glProblem_));
    context_made_ = true;  // partly made: free it
    context_ready_ = false;
    layoutLabels();
  }
  mju_user_error = previous;
  mj_deleteModel(copy);
}

void BodyView::freeMujocoContext() {
  if (!context_made_) return;
  mjr_freeContext(&con_);
  mjr_defaultContext(&con_);
  context_made_ = context_ready_ = false;
  off_width_ = off_height_ = 0;
}

void BodyView::paintGL() {
  const QSize size = surface_->pixelSize();
  const int w = size.width(), h = size.height();
  const GLuint window = 0;  // the window's own framebuffer
  if (scene_ && glProblem_.isEmpty() && (!context_made_ || w > off_width_ || h > off_height_)) makeMujocoContext(w, h);
  if (!scene_ || !glProblem_.isEmpty() || !context_ready_) {
    glBindFramebuffer(GL_FRAMEBUFFER, window);
    glViewport(0, 0, w, h);
    glClearColor(0.93f, 0.93f, 0.93f, 1);
    glClear(GL_COLOR_BUFFER_BIT);
    paintLabels();
    return;
  }
  scene_->update();
  scene_->scene()->flags[mjRND_SHADOW] = software_ ? 0 : 1;
  const mjrRect viewport{0, 0, w, h};
  if (software_) {
    // a software rasteriser has no multisampling to resolve: MuJoCo draws into the window's own
    mjr_setBuffer(mjFB_WINDOW, &con_);
    mjr_render(viewport, scene_->scene(), &con_);
  } else {
    // MuJoCo renders into its multisampled offscreen buffer, the blit resolves it into the window's
    mjr_setBuffer(mjFB_OFFSCREEN, &con_);
    mjr_render(viewport, scene_->scene(), &con_);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, con_.offFBO);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, window);
    glBlitFramebuffer(0, 0, w, h, 0, 0, w, h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  }
  glBindFramebuffer(GL_FRAMEBUFFER, window);
  glViewport(0, 0, w, h);
  paintLabels();
}

void BodyView::paintLabels() {
  if (!infoShown_ && !bannerShown_ && !placeholderShown_) return;
  // what MuJoCo's fixed-function drawing leaves set and Qt's painter does not set itself
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_CULL_FACE);
  glDisable(GL_SCISSOR_TEST);
  glDisable(GL_STENCIL_TEST);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, 0);
  glActiveTexture(GL_TEXTURE0);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
  QOpenGLPaintDevice device(surface_->pixelSize());
  device.setDevicePixelRatio(surface_->devicePixelRatio());
  QPainter painter(&device);
  if (placeholderShown_) painter.drawPixmap(placeholder_->pos(), placeholderPicture_);
  if (infoShown_) painter.drawPixmap(info_->pos(), infoPicture_);
  if (bannerShown_) painter.drawPixmap(banner_->pos(), bannerPicture_);
}

// ---- the mouse ----------------------------------------------------------------------------------

void BodyView::mousePressEvent(QMouseEvent* event) {
  if (!scene_) return;
  // no hover while a button is down: the drag shows what it grabbed
  hoverTimer_->stop();
  setHover(-1);
  pressed_at_ = last_ = event->position();
  moved_ = false;
  press_body_ = -1;
  if (event->button() == Qt::LeftButton) {
    const QPointF r = relative(event->position());
    const auto picked = scene_->pick(r.x(), r.y(), aspect());
    press_body_ = picked.body;
    grab_ = picked.point;
    gesture_ = picked.body > 0 && !(event->modifiers() & Qt::ShiftModifier) ? Gesture::drag : Gesture::orbit;
    if (gesture_ == Gesture::drag) setCursor(Qt::ClosedHandCursor);
  } else if (event->button() == Qt::RightButton) {
    gesture_ = Gesture::pan;
  } else {
    gesture_ = Gesture::none;
  }
}

void BodyView::mouseMoveEvent(QMouseEvent* event) {
  if (!scene_) return;
  const QPointF p = event->position();
  // no button: the hover, picked when the timer fires (where the mouse is then)
  if (gesture_ == Gesture::none) {
    hoverAt_ = p;
    if (event->buttons() == Qt::NoButton && !hoverTimer_->isActive()) hoverTimer_->start();
    return;
  }
  const bool first_move = !moved_ && (std::fabs(p.x() - pressed_at_.x()) + std::fabs(p.y() - pressed_at_.y()) > kClickSlop);
  if (!moved_ && !first_move) return;
  moved_ = true;
  const double dx = (p.x() - last_.x()) / std::max(1, height());
  const double dy = (p.y() - last_.y()) / std::max(1, height());
  last_ = p;
  switch (gesture_) {
    case Gesture::orbit:
      scene_->rotate(dx, dy);
      emit viewChanged();
      break;
    case Gesture::pan:
      scene_->pan(dx, dy);
      emit viewChanged();
      break;
    case Gesture::drag: {
      if (first_move) emit dragStarted(press_body_, grab_);
      const QPointF r = relative(p);
      emit dragMoved(scene_->onViewPlane(r.x(), r.y(), aspect(), grab_));
      break;
    }
    case Gesture::none:
      break;
  }
  update();
}

void BodyView::mouseReleaseEvent(QMouseEvent* event) {
  if (!scene_) return;
  const Gesture g = gesture_;
  gesture_ = Gesture::none;
  unsetCursor();
  // the hover again, where the mouse let go
  hoverAt_ = event->position();
  hoverTimer_->start();
  if (event->button() == Qt::LeftButton && !moved_) {
    emit bodyClicked(press_body_);
    return;
  }
  if (g == Gesture::drag && moved_) emit dragFinished();
}

void BodyView::wheelEvent(QWheelEvent* event) {
  if (!scene_) return;
  // a notch is 120; up (away from you) closer, toward what is under the mouse
  const QPointF r = relative(event->position());
  scene_->zoomAt(r.x(), r.y(), aspect(), event->angleDelta().y() / 120.0);
  emit viewChanged();
  update();
}

void BodyView::leaveEvent(QEvent* event) {
  QWidget::leaveEvent(event);
  hoverTimer_->stop();
  setHover(-1);
}

void BodyView::hoverNow() {
  if (!scene_ || gesture_ != Gesture::none) return;
  // (let go outside the view: nothing under the mouse here)
  const QPointF r = relative(hoverAt_);
  setHover(rect().contains(hoverAt_.toPoint()) ? scene_->pick(r.x(), r.y(), aspect()).body : -1);
}

// the body lit, the cursor an open hand over it; a new picture only when the body changes
void BodyView::setHover(int body) {
  if (!scene_ || scene_->hoverBody() == body) return;
  scene_->setHoverBody(body);
  if (gesture_ == Gesture::none) {
    if (body > 0) setCursor(Qt::OpenHandCursor);
    else unsetCursor();
  }
  emit hoverChanged(body);
  update();
}

}  // namespace kme::editor
