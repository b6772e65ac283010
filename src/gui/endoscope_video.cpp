#include "endoscope_video.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "aramis/control/link_settings.hpp"
#include "aramis/model/config_error.hpp"
#include "aramis/model/setup.hpp"

namespace aramis::gui {

V4l2VideoSource::V4l2VideoSource(const hal::V4l2CameraConfig& config)
    : camera_(std::make_unique<hal::V4l2Camera>(config)) {}

V4l2VideoSource::~V4l2VideoSource() = default;

bool V4l2VideoSource::poll() {
  if (!camera_->poll(frame_)) return false;
  const QImage view(frame_.rgb.data(), frame_.width, frame_.height, frame_.width * 3, QImage::Format_RGB888);
  image_ = view.copy();  // the frame's buffer is refilled by the next poll
  return true;
}

bool V4l2VideoSource::lost() const { return camera_->lost(); }

std::string V4l2VideoSource::fault() const { return camera_->fault(); }

std::unique_ptr<VideoSource> openV4l2Source(const hal::V4l2CameraConfig& config) {
  try {
    return std::make_unique<V4l2VideoSource>(config);
  } catch (const hal::LinkError& e) {
    return std::make_unique<FailedVideoSource>(e.what());
  }
}

EndoscopeVideo::EndoscopeVideo(std::unique_ptr<VideoSource> left, std::unique_ptr<VideoSource> right)
    : left_(std::move(left)), right_(std::move(right)) {}

std::unique_ptr<EndoscopeVideo> EndoscopeVideo::open(const control::EndoscopeVideoSettings& settings) {
  if (!settings.enabled()) return nullptr;
  return std::make_unique<EndoscopeVideo>(openV4l2Source(settings.camera(false)),
                                          settings.stereo() ? openV4l2Source(settings.camera(true)) : nullptr);
}

std::unique_ptr<EndoscopeVideo> EndoscopeVideo::openForSetUp(const model::SetUp& setup) {
  try {
    return open(control::LinkSettings::load(setup).endoscope_video);
  } catch (const model::ConfigError& e) {
    return std::make_unique<EndoscopeVideo>(std::make_unique<FailedVideoSource>(e.what()));
  }
}

bool EndoscopeVideo::poll() {
  bool changed = false;
  if (left_->poll()) {
    ++frames_[0];
    changed = true;
  }
  if (right_ && right_->poll()) {
    ++frames_[1];
    changed = true;
  }
  return changed;
}

const VideoSource& EndoscopeVideo::source(bool right_eye) const { return right_eye && right_ ? *right_ : *left_; }

bool EndoscopeVideo::live() const {
  for (const VideoSource* s : {left_.get(), right_.get()})
    if (s != nullptr && (s->lost() || s->image().isNull())) return false;
  return true;
}

const QImage& EndoscopeVideo::image(bool right_eye) const { return source(right_eye).image(); }

std::uint64_t EndoscopeVideo::frameCount(bool right_eye) const { return frames_[right_eye && right_ ? 1 : 0]; }

std::string EndoscopeVideo::notice() const {
  std::string faults;
  for (const VideoSource* s : {left_.get(), right_.get()})
    if (s != nullptr && s->lost()) faults += (faults.empty() ? "" : "; ") + s->fault();
  if (!faults.empty()) return "ENDOSCOPE VIDEO LOST (" + faults + "): this is the simulation";
  if (!live()) return "Waiting for the endoscope video: this is the simulation";
  return {};
}

EyeImageFit fitToEyeHeight(const QSize& image, const QRect& viewport) {
  if (image.isEmpty() || viewport.isEmpty()) return {viewport};
  const double scaled_w = static_cast<double>(image.width()) * viewport.height() / image.height();
  if (scaled_w <= viewport.width()) {
    const int w = static_cast<int>(std::lround(scaled_w));
    return {QRect(viewport.x() + (viewport.width() - w) / 2, viewport.y(), w, viewport.height())};
  }
  const double shown = viewport.width() / scaled_w;  // the fraction of the image's width the eye shows
  return {viewport, 0.5 - 0.5 * shown, 0.5 + 0.5 * shown};
}

}  // namespace aramis::gui
