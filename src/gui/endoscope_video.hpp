#pragma once
// A real endoscope's video for the endoscope view (docs/gui.md "The endoscope view", docs/protocols/v4l2.md):
// one VideoSource per optic (a V4L2 camera of links.endoscope_video, or a test's synthetic frames), polled from the
// view's refresh, never blocking. EndoscopeVideo holds the left and, for a stereo endoscope, the right source and
// says whether the view shows them or falls back to the rendered simulation, and what it says on screen then.
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>

#include <QImage>
#include <QRect>
#include <QSize>

#include "aramis/hal/v4l2_camera.hpp"

namespace aramis::model {
struct SetUp;
}

namespace aramis::control {
struct EndoscopeVideoSettings;
}

namespace aramis::gui {

// One optic's frames.
class VideoSource {
 public:
  virtual ~VideoSource() = default;
  VideoSource() = default;
  VideoSource(const VideoSource&) = delete;
  VideoSource& operator=(const VideoSource&) = delete;

  // Takes a newer frame where there is one (never blocks); true when image() changed.
  virtual bool poll() = 0;
  // The latest frame; null before the first.
  virtual const QImage& image() const = 0;
  // Stopped delivering, or could not be opened; fault() says why ("" while it delivers).
  virtual bool lost() const = 0;
  virtual std::string fault() const = 0;
};

// A V4L2 camera (hal::V4l2Camera), its frames as RGB888 images.
class V4l2VideoSource final : public VideoSource {
 public:
  explicit V4l2VideoSource(const hal::V4l2CameraConfig& config);  // throws hal::CameraError
  ~V4l2VideoSource() override;
  bool poll() override;
  const QImage& image() const override { return image_; }
  bool lost() const override;
  std::string fault() const override;

 private:
  std::unique_ptr<hal::V4l2Camera> camera_;
  hal::VideoFrame frame_;
  QImage image_;
};

// A camera that could not be opened (or a set-up whose video settings are wrong): lost from the start.
class FailedVideoSource final : public VideoSource {
 public:
  explicit FailedVideoSource(std::string fault) : fault_(std::move(fault)) {}
  bool poll() override { return false; }
  const QImage& image() const override { return none_; }
  bool lost() const override { return true; }
  std::string fault() const override { return fault_; }

 private:
  std::string fault_;
  QImage none_;
};

// The camera of `config`, or a FailedVideoSource with its error where it cannot be opened.
std::unique_ptr<VideoSource> openV4l2Source(const hal::V4l2CameraConfig& config);

class EndoscopeVideo {
 public:
  // `right` null: a mono endoscope (both eyes see the left optic).
  explicit EndoscopeVideo(std::unique_ptr<VideoSource> left, std::unique_ptr<VideoSource> right = nullptr);
  // The cameras `settings` name; null where the set-up names none.
  static std::unique_ptr<EndoscopeVideo> open(const control::EndoscopeVideoSettings& settings);
  // The cameras of the set-up's links.endoscope_video; null without that key. Bad settings (ConfigError) become
  // a failed source, so that the view says so instead of the application refusing to start.
  static std::unique_ptr<EndoscopeVideo> openForSetUp(const model::SetUp& setup);

  // Polls every source; true when an image changed.
  bool poll();
  bool stereo() const { return right_ != nullptr; }
  // Every source delivers: none lost, each with a first frame.
  bool live() const;
  // An eye's image: the left optic's for the left eye, the centre (mono) and a mono endoscope's right eye.
  const QImage& image(bool right_eye) const;
  // Frames taken so far for an eye's image (the view uploads an image again when its count moved).
  std::uint64_t frameCount(bool right_eye) const;
  // What the view shows over the simulation while the video is not live; "" while it is.
  std::string notice() const;

 private:
  const VideoSource& source(bool right_eye) const;

  std::unique_ptr<VideoSource> left_;
  std::unique_ptr<VideoSource> right_;
  std::array<std::uint64_t, 2> frames_{};
};

// Where an optic's image lands in an eye's viewport, as the rendering does it (its vertical field fills the eye's
// height, the horizontal one follows the eye's aspect): scaled to the viewport's height, centred; an image wider
// than the eye is cropped at both sides (u0 .. u1, the part of its width shown), a narrower one pillarboxed.
struct EyeImageFit {
  QRect rect;  // in the viewport's coordinates
  double u0 = 0.0, u1 = 1.0;
};
EyeImageFit fitToEyeHeight(const QSize& image, const QRect& viewport);

}  // namespace aramis::gui
