#include "endoscope_view.hpp"

#include <Inventor/SbViewportRegion.h>
#include <Inventor/actions/SoGLRenderAction.h>
#include <Inventor/elements/SoGLCacheContextElement.h>
#include <Inventor/misc/SoContextHandler.h>
#include <Inventor/nodes/SoCamera.h>
#include <Inventor/nodes/SoDirectionalLight.h>
#include <Inventor/nodes/SoGroup.h>
#include <Inventor/nodes/SoPerspectiveCamera.h>
#include <Inventor/nodes/SoSeparator.h>
#include <Inventor/system/gl.h>

#include <QAction>
#include <QActionGroup>
#include <QElapsedTimer>
#include <QGLWidget>
#include <QGuiApplication>
#include <QLabel>
#include <QLayout>
#include <QScreen>
#include <QVBoxLayout>
#include <QWindow>
#include <array>
#include <cstdint>
#include <utility>

#include "aramis/view/coin_conversions.hpp"
#include "endoscope_video.hpp"
#include "overlay_painter.hpp"

namespace aramis::gui {

namespace {

constexpr float kNearMm = 1.0f;
constexpr float kFarMm = 5000.0f;
constexpr float kEndoLightIntensity = 1.0f;  // the endoscope brings its own light along its view axis
constexpr std::uint64_t kNeverUploaded = ~std::uint64_t{0};

constexpr std::pair<EndoscopeMode, const char*> kEndoscopeModeNames[] = {
    {EndoscopeMode::Mono, "mono"},
    {EndoscopeMode::Anaglyph, "anaglyph"},
    {EndoscopeMode::SideBySide, "side-by-side"},
    {EndoscopeMode::QuadBuffer, "quad-buffer"},
    {EndoscopeMode::InterleavedRows, "interleaved-rows"},
    {EndoscopeMode::InterleavedColumns, "interleaved-columns"},
};

bool overlayEmpty(const ConsoleOverlay& o) {
  return o.masters.empty() && o.instrument_force_n.empty() && !o.estop && o.skill_run.empty();
}

// A stereo visual where asked for (quad-buffer); Qt falls back to mono where the display has none, and under
// Xvfb that fallback loses the stencil buffer, so the other modes use a canvas that does not ask for stereo.
QGLFormat endoscopeFormat(bool stereo) {
  QGLFormat format;
  format.setDoubleBuffer(true);
  format.setDepth(true);
  format.setStencil(true);  // interleaved stereo
  format.setStencilBufferSize(8);
  format.setStereo(stereo);
  return format;
}

// Marks with stencil 1 the pixels of the right eye: the odd rows (or columns) of the screen, counted from the
// canvas' position on it, so that the left eye lands on the display's even lines.
void markRightEyeStencil(bool rows, const QSize& size, const QPoint& on_screen) {
  glClearStencil(0);
  glClear(GL_STENCIL_BUFFER_BIT);
  glPushAttrib(GL_ALL_ATTRIB_BITS);
  glViewport(0, 0, size.width(), size.height());
  glMatrixMode(GL_PROJECTION);
  glPushMatrix();
  glLoadIdentity();
  glOrtho(0.0, size.width(), 0.0, size.height(), -1.0, 1.0);
  glMatrixMode(GL_MODELVIEW);
  glPushMatrix();
  glLoadIdentity();
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_LIGHTING);
  glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
  glEnable(GL_STENCIL_TEST);
  glStencilFunc(GL_ALWAYS, 1, 1);
  glStencilOp(GL_REPLACE, GL_REPLACE, GL_REPLACE);
  glBegin(GL_LINES);
  const int n = rows ? size.height() : size.width();
  for (int i = 0; i < n; ++i) {
    const int screen = rows ? on_screen.y() + size.height() - 1 - i : on_screen.x() + i;  // GL rows go up
    if (screen % 2 == 0) continue;
    const float at = static_cast<float>(i) + 0.5f;
    if (rows) {
      glVertex2f(0.0f, at);
      glVertex2f(static_cast<float>(size.width()), at);
    } else {
      glVertex2f(at, 0.0f);
      glVertex2f(at, static_cast<float>(size.height()));
    }
  }
  glEnd();
  glMatrixMode(GL_PROJECTION);
  glPopMatrix();
  glMatrixMode(GL_MODELVIEW);
  glPopMatrix();
  glPopAttrib();
}

// The texture's columns u0 .. u1 over the unit square.
void drawTexturedQuad(GLuint texture, float u0 = 0.0f, float u1 = 1.0f) {
  glBindTexture(GL_TEXTURE_2D, texture);
  glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_REPLACE);
  glBegin(GL_QUADS);  // the image's first row (top) is the texture's row 0
  glTexCoord2f(u0, 1.0f);
  glVertex2f(0.0f, 0.0f);
  glTexCoord2f(u1, 1.0f);
  glVertex2f(1.0f, 0.0f);
  glTexCoord2f(u1, 0.0f);
  glVertex2f(1.0f, 1.0f);
  glTexCoord2f(u0, 0.0f);
  glVertex2f(0.0f, 1.0f);
  glEnd();
  glBindTexture(GL_TEXTURE_2D, 0);
}

// `texture` over `viewport` (GL pixels). An overlay is blended (premultiplied alpha) over every pixel, stencil
// off; an eye's video image is opaque and keeps the mode's stencil test, colour mask and draw buffer.
void drawScreenQuad(GLuint texture, const QRect& viewport, bool overlay, float u0 = 0.0f, float u1 = 1.0f) {
  glPushAttrib(GL_ALL_ATTRIB_BITS);
  glViewport(viewport.x(), viewport.y(), viewport.width(), viewport.height());
  glMatrixMode(GL_PROJECTION);
  glPushMatrix();
  glLoadIdentity();
  glOrtho(0.0, 1.0, 0.0, 1.0, -1.0, 1.0);
  glMatrixMode(GL_MODELVIEW);
  glPushMatrix();
  glLoadIdentity();
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_LIGHTING);
  glDisable(GL_CULL_FACE);
  if (overlay) {
    glDisable(GL_STENCIL_TEST);
    glEnable(GL_BLEND);
    glBlendFunc(GL_ONE, GL_ONE_MINUS_SRC_ALPHA);  // premultiplied alpha
  } else {
    glDisable(GL_BLEND);
  }
  glEnable(GL_TEXTURE_2D);
  drawTexturedQuad(texture, u0, u1);
  glMatrixMode(GL_PROJECTION);
  glPopMatrix();
  glMatrixMode(GL_MODELVIEW);
  glPopMatrix();
  glPopAttrib();
}

}  // namespace

const char* toString(EndoscopeMode mode) {
  for (const auto& [m, name] : kEndoscopeModeNames)
    if (m == mode) return name;
  return "mono";
}

// The endoscope's own root over the main window's scene: camera, the endoscope's light (along its view axis),
// then the scene's children other than its cameras (the same nodes, referenced, not copied).
struct EndoscopeScene {
  explicit EndoscopeScene(SoGroup* source_root) : source(source_root) {
    source->ref();
    root = new SoSeparator;
    root->ref();
    root->setName("endoscope");
    camera = new SoPerspectiveCamera;
    camera->viewportMapping = SoCamera::LEAVE_ALONE;  // aspectRatio set per eye: heightAngle stays vertical
    camera->nearDistance = kNearMm;
    camera->farDistance = kFarMm;
    root->addChild(camera);
    light = new SoDirectionalLight;
    light->intensity = kEndoLightIntensity;
    root->addChild(light);
    content = new SoGroup;
    root->addChild(content);
    action = std::make_unique<SoGLRenderAction>(SbViewportRegion(1, 1));
    action->setCacheContext(SoGLCacheContextElement::getUniqueCacheContext());
    action->setTransparencyType(SoGLRenderAction::DELAYED_BLEND);
    sync();
  }
  ~EndoscopeScene() {
    root->unref();
    source->unref();
  }
  EndoscopeScene(const EndoscopeScene&) = delete;
  EndoscopeScene& operator=(const EndoscopeScene&) = delete;

  // Follows the source's children (a group added to the main window's scene later is drawn too).
  void sync() {
    std::vector<SoNode*> wanted;
    for (int i = 0; i < source->getNumChildren(); ++i)
      if (!source->getChild(i)->isOfType(SoCamera::getClassTypeId())) wanted.push_back(source->getChild(i));
    bool same = static_cast<int>(wanted.size()) == content->getNumChildren();
    for (std::size_t i = 0; same && i < wanted.size(); ++i) same = content->getChild(static_cast<int>(i)) == wanted[i];
    if (same) return;
    content->removeAllChildren();
    for (SoNode* n : wanted) content->addChild(n);
  }

  SoGroup* source;
  SoSeparator* root = nullptr;
  SoPerspectiveCamera* camera = nullptr;
  SoDirectionalLight* light = nullptr;
  SoGroup* content = nullptr;
  std::unique_ptr<SoGLRenderAction> action;
  GLuint overlay_texture = 0;
  QSize overlay_size;
  std::array<GLuint, 2> video_textures{};         // left, right eye
  std::array<std::uint64_t, 2> video_uploaded{};  // EndoscopeVideo::frameCount of each texture's image
};

class EndoscopeCanvas : public QGLWidget {
 public:
  EndoscopeCanvas(EndoscopeView& view, bool stereo, QWidget* parent)
      : QGLWidget(endoscopeFormat(stereo), parent), view_(view), stereo_(stereo) {}
  bool askedForStereo() const { return stereo_; }

 protected:
  void paintGL() override { view_.paintFrame(); }

 private:
  EndoscopeView& view_;
  bool stereo_;
};

EndoscopeView::EndoscopeView(SoGroup* scene_root, const SetUpModel& model, QWidget* parent)
    : QWidget(parent), model_(model) {
  setWindowFlag(Qt::Window, true);
  setWindowTitle(QString::fromUtf8("ARAMIS — endoscope"));
  for (const model::Track& t : model_.setup().tracks) {
    if (!t.instrument.field_of_view_deg) continue;
    camera_track_ = t.id;
    fov_deg_ = *t.instrument.field_of_view_deg;
    baseline_mm_ = t.instrument.stereo_baseline_mm.value_or(0.0);
    arm_.emplace(t.kinematics());
    break;
  }
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  if (hasCamera()) {
    scene_ = std::make_unique<EndoscopeScene>(scene_root);
    canvas_ = new EndoscopeCanvas(*this, false, this);
    layout->addWidget(canvas_);
  } else {
    no_camera_ = new QLabel(tr("The set-up '%1' has no camera instrument (no instrument with a field_of_view): "
                               "there is no endoscope view.")
                                .arg(QString::fromStdString(model_.setup().name)),
                            this);
    no_camera_->setObjectName("no_camera");
    no_camera_->setAlignment(Qt::AlignCenter);
    no_camera_->setWordWrap(true);
    layout->addWidget(no_camera_);
  }
  buildActions();
  resize(kDefaultWidth, kDefaultHeight);
  refresh();
}

EndoscopeView::~EndoscopeView() { releaseCanvas(); }

// Frees what the canvas' context holds: the overlay texture, Coin's display lists and textures.
void EndoscopeView::releaseCanvas() {
  if (canvas_ == nullptr || !canvas_->isValid()) return;
  canvas_->makeCurrent();
  if (scene_->overlay_texture != 0) glDeleteTextures(1, &scene_->overlay_texture);
  scene_->overlay_texture = 0;
  for (GLuint& t : scene_->video_textures)
    if (t != 0) glDeleteTextures(1, &t);
  scene_->video_textures = {};
  SoContextHandler::destructingContext(scene_->action->getCacheContext());
  canvas_->doneCurrent();
}

// Quad-buffer needs a canvas with a stereo visual, the other modes one without; false when the display has no
// stereo visual (the canvas stays as it was).
bool EndoscopeView::useCanvas(bool stereo) {
  if (canvas_->askedForStereo() == stereo) return true;
  auto* next = new EndoscopeCanvas(*this, stereo, this);
  EndoscopeCanvas* previous = canvas_;
  canvas_ = next;
  if (stereo && glQuery(GL_STEREO) == 0) {
    canvas_ = previous;
    delete next;
    return false;
  }
  canvas_ = previous;
  releaseCanvas();
  layout()->replaceWidget(previous, next);
  delete previous;
  canvas_ = next;
  scene_->action->setCacheContext(SoGLCacheContextElement::getUniqueCacheContext());
  overlay_dirty_ = true;
  canvas_->show();
  return true;
}

void EndoscopeView::buildActions() {
  setContextMenuPolicy(Qt::ActionsContextMenu);
  auto* group = new QActionGroup(this);
  for (const auto& [mode, name] : kEndoscopeModeNames) {
    auto* a = new QAction(QString::fromLatin1(name), this);
    addAction(a);
    a->setCheckable(true);
    a->setChecked(mode == mode_);
    group->addAction(a);
    mode_actions_[mode] = a;
    connect(a, &QAction::triggered, this, [this, a, m = mode] {
      if (!setMode(m)) a->setText(QString("%1 (not available here)").arg(toString(m)));
    });
  }
  full_screen_action_ = new QAction(tr("Full screen"), this);
  addAction(full_screen_action_);
  full_screen_action_->setCheckable(true);
  full_screen_action_->setShortcut(QKeySequence(Qt::Key_F11));
  connect(full_screen_action_, &QAction::toggled, this, [this](bool on) {
    if (on)
      showFullScreenOn(preferredScreen());
    else
      showNormal();
  });
  auto* leave = new QAction(tr("Leave full screen"), this);
  addAction(leave);
  leave->setShortcut(QKeySequence(Qt::Key_Escape));
  connect(leave, &QAction::triggered, full_screen_action_, [this] { full_screen_action_->setChecked(false); });
}

bool EndoscopeView::setMode(EndoscopeMode mode) {
  if (!hasCamera()) return mode == EndoscopeMode::Mono;
  const bool stereo = mode != EndoscopeMode::Mono;
  bool ok = !stereo || baseline_mm_ > 0.0;
  if (!ok || !useCanvas(mode == EndoscopeMode::QuadBuffer)) return false;
  // What the context has, asked of GL itself (the format's stencil size reads -1, "any", under Xvfb).
  if (mode == EndoscopeMode::InterleavedRows || mode == EndoscopeMode::InterleavedColumns)
    ok = glQuery(GL_STENCIL_BITS) > 0;
  if (!ok) return false;
  mode_ = mode;
  overlay_dirty_ = true;  // the eye's size may change
  if (const auto it = mode_actions_.find(mode_); it != mode_actions_.end()) it->second->setChecked(true);
  refresh();
  return true;
}

int EndoscopeView::glQuery(unsigned int what) {
  if (canvas_ == nullptr || !canvas_->isValid()) return 0;
  canvas_->makeCurrent();
  GLint value = 0;
  if (what == GL_STEREO) {
    GLboolean stereo = GL_FALSE;
    glGetBooleanv(GL_STEREO, &stereo);
    value = stereo == GL_TRUE ? 1 : 0;
  } else {
    glGetIntegerv(what, &value);
  }
  canvas_->doneCurrent();
  return value;
}

void EndoscopeView::setBaselineMm(double baseline_mm) {
  if (!(baseline_mm >= 0.0)) return;
  baseline_mm_ = baseline_mm;
  refresh();
}

void EndoscopeView::setVideo(std::unique_ptr<EndoscopeVideo> video) {
  video_ = std::move(video);
  if (scene_) scene_->video_uploaded.fill(kNeverUploaded);  // another video: its frame counts start again
  video_live_ = false;
  video_notice_.clear();
  pollVideo();
  overlay_dirty_ = true;
  if (canvas_ != nullptr) canvas_->update();
}

void EndoscopeView::pollVideo() {
  if (!video_) return;
  video_->poll();
  video_live_ = video_->live();
  const QString notice = QString::fromStdString(video_->notice());
  if (notice == video_notice_) return;
  video_notice_ = notice;
  overlay_dirty_ = true;
}

void EndoscopeView::setOverlay(const ConsoleOverlay& overlay) {
  overlay_ = overlay;
  overlay_dirty_ = true;
  if (canvas_ != nullptr) canvas_->update();
}

void EndoscopeView::refresh() {
  if (!arm_) return;
  const TrackState s = model_.track(camera_track_);
  camera_.emplace(arm_->tipPose(kinematics::ArmJoints{s.measured, armInstrumentJoints(s.instrument)}), fov_deg_,
                  baseline_mm_);
  pollVideo();
  if (canvas_ != nullptr && isVisible()) canvas_->update();
}

QSize EndoscopeView::eyeSize() const {
  if (canvas_ == nullptr) return {};
  const QSize s = canvas_->size() * canvas_->devicePixelRatio();
  return mode_ == EndoscopeMode::SideBySide ? QSize(s.width() / 2, s.height()) : s;
}

void EndoscopeView::placeCamera(kinematics::Eye eye, double aspect) {
  const kinematics::Transform pose = camera_->eyePose(eye);
  SoPerspectiveCamera* c = scene_->camera;
  c->position = view::toSbVec3f(pose.translation());
  c->orientation = view::toSbRotation(camera_->glRotation());
  c->heightAngle = static_cast<float>(2.0 * camera_->halfFieldOfViewRad());
  c->aspectRatio = static_cast<float>(aspect);
  scene_->light->direction = view::toSbVec3f(pose.linear().col(0));
}

void EndoscopeView::drawEye(kinematics::Eye eye, const QRect& viewport) {
  if (video_live_)
    drawVideoEye(eye == kinematics::Eye::Right, viewport);
  else
    renderEye(eye, viewport);
}

unsigned int EndoscopeView::videoTexture(bool right) {
  const auto i = static_cast<std::size_t>(right ? 1 : 0);
  GLuint& texture = scene_->video_textures[i];
  const std::uint64_t frames = video_->frameCount(right);
  if (texture != 0 && scene_->video_uploaded[i] == frames) return texture;
  QImage image = video_->image(right);
  if (image.format() != QImage::Format_RGB888) image = image.convertToFormat(QImage::Format_RGB888);
  if (texture == 0) glGenTextures(1, &texture);
  glBindTexture(GL_TEXTURE_2D, texture);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);  // QImage rows are padded to 4 bytes
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, image.width(), image.height(), 0, GL_RGB, GL_UNSIGNED_BYTE,
               image.constBits());
  glBindTexture(GL_TEXTURE_2D, 0);
  scene_->video_uploaded[i] = frames;
  return texture;
}

// The optic's image at the eye's height (fitToEyeHeight: the rendering's field), colour mask, draw buffer and
// stencil test as the mode set them (anaglyph, quad-buffer, interleaved).
void EndoscopeView::drawVideoEye(bool right, const QRect& viewport) {
  const EyeImageFit fit = fitToEyeHeight(video_->image(right).size(), viewport);
  drawScreenQuad(videoTexture(right), fit.rect, false, static_cast<float>(fit.u0), static_cast<float>(fit.u1));
}

void EndoscopeView::renderEye(kinematics::Eye eye, const QRect& viewport) {
  placeCamera(eye, static_cast<double>(viewport.width()) / std::max(1, viewport.height()));
  const QSize s = canvas_->size() * canvas_->devicePixelRatio();
  SbViewportRegion region(static_cast<short>(s.width()), static_cast<short>(s.height()));
  region.setViewportPixels(static_cast<short>(viewport.x()), static_cast<short>(viewport.y()),
                           static_cast<short>(viewport.width()), static_cast<short>(viewport.height()));
  scene_->action->setViewportRegion(region);
  scene_->action->apply(scene_->root);
}

void EndoscopeView::renderStereo() {
  const QSize s = canvas_->size() * canvas_->devicePixelRatio();
  const QRect full(0, 0, s.width(), s.height());
  switch (mode_) {
    case EndoscopeMode::Anaglyph:
      glColorMask(GL_TRUE, GL_FALSE, GL_FALSE, GL_TRUE);
      drawEye(kinematics::Eye::Left, full);
      glClear(GL_DEPTH_BUFFER_BIT);
      glColorMask(GL_FALSE, GL_TRUE, GL_TRUE, GL_TRUE);
      drawEye(kinematics::Eye::Right, full);
      glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
      break;
    case EndoscopeMode::QuadBuffer:
      glDrawBuffer(GL_BACK_LEFT);
      glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
      drawEye(kinematics::Eye::Left, full);
      glDrawBuffer(GL_BACK_RIGHT);
      glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
      drawEye(kinematics::Eye::Right, full);
      glDrawBuffer(GL_BACK);  // the overlay into both
      break;
    default: {  // interleaved rows or columns
      markRightEyeStencil(mode_ == EndoscopeMode::InterleavedRows, s, canvas_->mapToGlobal(QPoint(0, 0)));
      glEnable(GL_STENCIL_TEST);
      glStencilOp(GL_KEEP, GL_KEEP, GL_KEEP);
      glStencilFunc(GL_EQUAL, 0, 1);
      drawEye(kinematics::Eye::Left, full);
      glStencilFunc(GL_EQUAL, 1, 1);
      drawEye(kinematics::Eye::Right, full);
      glDisable(GL_STENCIL_TEST);
    }
  }
}

void EndoscopeView::paintFrame() {
  if (!camera_) return;
  scene_->sync();
  const QSize s = canvas_->size() * canvas_->devicePixelRatio();
  const QRect full(0, 0, s.width(), s.height());
  glDrawBuffer(GL_BACK);
  glClearColor(0.06f, 0.05f, 0.05f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  if (mode_ == EndoscopeMode::Mono) {
    drawEye(kinematics::Eye::Centre, full);
    drawOverlay(full);
  } else if (mode_ == EndoscopeMode::SideBySide) {
    const QRect left(0, 0, s.width() / 2, s.height());
    const QRect right(s.width() / 2, 0, s.width() - s.width() / 2, s.height());
    drawEye(kinematics::Eye::Left, left);
    drawEye(kinematics::Eye::Right, right);
    drawOverlay(left);
    drawOverlay(right);
  } else {
    renderStereo();
    drawOverlay(full);
  }
}

// The overlay, painted by QPainter into an image of the eye's size (again only when it or the size changed),
// drawn as one blended texture over the eye's viewport.
void EndoscopeView::drawOverlay(const QRect& viewport) {
  if (overlayEmpty(overlay_) && video_notice_.isEmpty()) return;
  const QSize eye = eyeSize();
  if (overlay_dirty_ || scene_->overlay_size != eye || scene_->overlay_texture == 0) {
    const QImage image = overlayImage(overlay_, eye, video_notice_);
    if (scene_->overlay_texture == 0) glGenTextures(1, &scene_->overlay_texture);
    glBindTexture(GL_TEXTURE_2D, scene_->overlay_texture);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, eye.width(), eye.height(), 0, GL_BGRA, GL_UNSIGNED_BYTE,
                 image.constBits());
    glBindTexture(GL_TEXTURE_2D, 0);
    scene_->overlay_size = eye;
    overlay_dirty_ = false;
  }
  drawScreenQuad(scene_->overlay_texture, viewport, true);
}

QImage EndoscopeView::grabFrame() {
  if (canvas_ == nullptr || !canvas_->isValid()) return {};
  refresh();
  canvas_->makeCurrent();
  paintFrame();
  QImage picture = canvas_->grabFrameBuffer();  // the back buffer just drawn, before any swap
  canvas_->doneCurrent();
  return picture;
}

std::vector<double> EndoscopeView::benchFrames(int frames) {
  std::vector<double> ms;
  if (canvas_ == nullptr || !canvas_->isValid()) return ms;
  for (int i = 0; i < frames; ++i) {
    QElapsedTimer t;
    t.start();
    refresh();
    canvas_->makeCurrent();
    paintFrame();
    glFinish();
    canvas_->swapBuffers();
    ms.push_back(static_cast<double>(t.nsecsElapsed()) * 1e-6);
  }
  canvas_->doneCurrent();
  return ms;
}

std::string EndoscopeView::glRenderer() {
  if (canvas_ == nullptr || !canvas_->isValid()) return {};
  canvas_->makeCurrent();
  const auto* name = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  std::string renderer = name != nullptr ? name : "";
  canvas_->doneCurrent();
  return renderer;
}

QScreen* EndoscopeView::preferredScreen() {
  const QList<QScreen*> screens = QGuiApplication::screens();
  return screens.size() > 1 ? screens.at(1) : QGuiApplication::primaryScreen();
}

void EndoscopeView::showFullScreenOn(QScreen* screen) {
  if (screen == nullptr) screen = QGuiApplication::primaryScreen();
  if (windowHandle() == nullptr) create();
  windowHandle()->setScreen(screen);
  setGeometry(screen->geometry());
  showFullScreen();
  if (full_screen_action_ != nullptr && !full_screen_action_->isChecked()) {
    const QSignalBlocker block(full_screen_action_);
    full_screen_action_->setChecked(true);
  }
}

}  // namespace aramis::gui
