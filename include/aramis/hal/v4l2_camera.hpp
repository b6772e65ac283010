#pragma once
// A video capture node of a real endoscope (one optic of a stereo endoscope, or a mono one) read through the
// Linux V4L2 API with raw ioctls (docs/protocols/v4l2.md; no libv4l): the node is queried (a capture device that
// streams), asked for a size in YUYV (RGB24, BGR24 and GREY are taken too, whatever the driver chooses is
// reported), streamed through mmap buffers and read without blocking: poll() takes the newest frame there is and
// converts it to packed RGB888. A camera that delivers no frame for `lost_after` is lost (lost(), fault()), not
// hung; the device going away (ENODEV) is lost at once. Every error names the set-up key, the device and the step.
//
// Headless: no Qt, no Coin (the GUI turns a VideoFrame into its image, src/gui/endoscope_video.hpp).
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "aramis/hal/posix_io.hpp"
#include "aramis/hal/robot.hpp"

namespace aramis::hal {

// The pixel formats the camera converts (V4L2_PIX_FMT_YUYV, _RGB24, _BGR24, _GREY).
enum class PixelFormat { Yuyv, Rgb24, Bgr24, Grey };
const char* toString(PixelFormat format);
std::uint32_t fourcc(PixelFormat format);
std::optional<PixelFormat> pixelFormatFromFourcc(std::uint32_t fourcc);
// "YUYV", "MJPG", ... (the four characters; a non-printable one as '?').
std::string fourccName(std::uint32_t fourcc);
// Bytes of one row's pixels without padding (YUYV: 2 per pixel, width rounded up to a whole pair).
std::size_t packedRowBytes(PixelFormat format, int width);

// One image in packed RGB888: `width * 3` bytes per row, top row first.
struct VideoFrame {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;
  std::uint32_t sequence = 0;  // the driver's frame counter
};

// Converts `height` rows of `width` pixels in `format`, rows `bytes_per_line` apart in `src` (`src_bytes`
// long), to packed RGB888 in `dst` (width * height * 3 bytes). YUYV is BT.601 limited range (Y 16..235,
// Cb/Cr 16..240; R = 1.164 (Y-16) + 1.596 (Cr-128), ...) in 8.8 fixed point, clamped to 0..255; GREY is taken
// as full-range luma (R = G = B = Y). False (dst untouched) when `src` is too short for the rows or
// `bytes_per_line` shorter than a row.
bool convertToRgb(PixelFormat format, const std::uint8_t* src, std::size_t src_bytes, int width, int height,
                  std::size_t bytes_per_line, std::uint8_t* dst);

// What V4L2_CAP_* bits a node must have (capture, streaming); "" when `caps` (the device's own capabilities:
// device_caps where V4L2_CAP_DEVICE_CAPS is set, else capabilities) have them, else what is missing.
std::string captureCapabilityProblem(std::uint32_t capabilities, std::uint32_t device_caps);

// A camera that stops delivering: lost once no frame arrived for `limit` since the last one (or since the
// stream started). Pure bookkeeping over the caller's clock, so that it is testable without a device.
class FrameWatchdog {
 public:
  using Clock = std::chrono::steady_clock;
  FrameWatchdog(std::chrono::milliseconds limit, Clock::time_point started) : limit_(limit), last_(started) {}
  void frame(Clock::time_point at) {
    last_ = at;
    frames_ = true;
  }
  bool lost(Clock::time_point now) const { return now - last_ > limit_; }
  bool anyFrame() const { return frames_; }
  std::chrono::milliseconds limit() const { return limit_; }

 private:
  std::chrono::milliseconds limit_;
  Clock::time_point last_;
  bool frames_ = false;
};

// The error of a camera: "KEY: DEVICE: STEP: cause", e.g. "links.endoscope_video.left: /dev/video3:
// VIDIOC_QUERYCAP: not a V4L2 device (Inappropriate ioctl for device)".
class CameraError : public LinkError {
 public:
  using LinkError::LinkError;
};

struct V4l2CameraConfig {
  std::string device;  // /dev/videoN (best a stable /dev/v4l/by-id/... or by-path link)
  std::string key;     // where the set-up names it, e.g. "links.endoscope_video.left"
  int width = 1280;    // asked for; the driver may choose another size (format() says which)
  int height = 720;
  std::chrono::milliseconds lost_after{500};  // no frame for this long: lost
  int buffers = 4;                            // mmap buffers asked for (the driver may give more or fewer)
};

// What the driver chose.
struct CameraFormat {
  int width = 0;
  int height = 0;
  PixelFormat pixel_format = PixelFormat::Yuyv;
  std::size_t bytes_per_line = 0;
  std::size_t image_bytes = 0;
  int buffers = 0;
};

class V4l2Camera {
 public:
  // Opens, sets the format, maps the buffers and starts streaming; throws CameraError.
  explicit V4l2Camera(V4l2CameraConfig config);
  ~V4l2Camera();  // STREAMOFF, munmap, close
  V4l2Camera(const V4l2Camera&) = delete;
  V4l2Camera& operator=(const V4l2Camera&) = delete;

  // The newest frame the driver has (older ones queued meanwhile are dropped), converted into `out`; false when
  // none arrived since the last call (never blocks) or the camera is lost.
  bool poll(VideoFrame& out);
  // No frame for config.lost_after, or the device failed (unplugged: ENODEV); fault() says which.
  bool lost() const;
  std::string fault() const;

  const CameraFormat& format() const { return format_; }
  const V4l2CameraConfig& config() const { return config_; }
  std::uint64_t frames() const { return frames_; }    // frames converted
  std::uint64_t dropped() const { return dropped_; }  // frames skipped for a newer one, or short

 private:
  struct Mapping {
    void* start = nullptr;
    std::size_t length = 0;
  };
  [[noreturn]] void fail(const std::string& step, int error, const std::string& what = "") const;
  int xioctl(unsigned long request, void* arg) const;
  void queryCapabilities();
  void chooseFormat();
  bool tryFormat(PixelFormat wanted);
  void mapBuffers();
  void startStreaming();
  void release() noexcept;
  // Takes every filled buffer, keeps the newest; its index or -1. Marks the camera failed on a hard error.
  int dequeueNewest(std::uint32_t& bytes_used, std::uint32_t& sequence);
  void requeue(int index);
  std::string where() const;

  V4l2CameraConfig config_;
  UniqueFd fd_;
  CameraFormat format_;
  std::vector<Mapping> mappings_;
  bool streaming_ = false;
  FrameWatchdog watchdog_;
  std::string failure_;         // a hard error while streaming (the device went away)
  mutable int last_error_ = 0;  // errno of the last failed xioctl
  std::uint64_t frames_ = 0;
  std::uint64_t dropped_ = 0;
};

}  // namespace aramis::hal
