#include "aramis/hal/v4l2_camera.hpp"

#include <fcntl.h>
#include <linux/videodev2.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>
#include <utility>

namespace aramis::hal {

namespace {

constexpr std::array<std::pair<PixelFormat, std::uint32_t>, 4> kCameraFormats{{
    {PixelFormat::Yuyv, V4L2_PIX_FMT_YUYV},
    {PixelFormat::Rgb24, V4L2_PIX_FMT_RGB24},
    {PixelFormat::Bgr24, V4L2_PIX_FMT_BGR24},
    {PixelFormat::Grey, V4L2_PIX_FMT_GREY},
}};

std::uint8_t clampToByte(int v) { return static_cast<std::uint8_t>(std::clamp(v, 0, 255)); }

// BT.601 limited range in 8.8 fixed point: 298 = 1.164 * 256, 409 = 1.596 * 256, 100 = 0.391 * 256,
// 208 = 0.813 * 256, 516 = 2.018 * 256; +128 rounds. The chroma terms are shared by a YUYV pair.
struct ChromaTerms {
  int r, g, b;
};

ChromaTerms chromaTerms(int u, int v) {
  const int d = u - 128, e = v - 128;
  return {409 * e, -100 * d - 208 * e, 516 * d};
}

void lumaToRgb(int y, const ChromaTerms& t, std::uint8_t* rgb) {
  const int c = 298 * (y - 16) + 128;
  rgb[0] = clampToByte((c + t.r) >> 8);
  rgb[1] = clampToByte((c + t.g) >> 8);
  rgb[2] = clampToByte((c + t.b) >> 8);
}

// Y0 U Y1 V: two pixels share U and V; an odd width's last pixel takes the first luma of its pair.
void convertYuyvRow(const std::uint8_t* s, std::size_t width, std::uint8_t* d) {
  std::size_t x = 0;
  for (; x + 1 < width; x += 2, s += 4, d += 6) {
    const ChromaTerms t = chromaTerms(s[1], s[3]);
    lumaToRgb(s[0], t, d);
    lumaToRgb(s[2], t, d + 3);
  }
  if (x < width) lumaToRgb(s[0], chromaTerms(s[1], s[3]), d);
}

void convertCameraRow(PixelFormat format, const std::uint8_t* s, int width, std::uint8_t* d) {
  const auto w = static_cast<std::size_t>(width);
  switch (format) {
    case PixelFormat::Yuyv: convertYuyvRow(s, w, d); return;
    case PixelFormat::Rgb24: std::copy(s, s + 3 * w, d); return;
    case PixelFormat::Bgr24:
      for (std::size_t x = 0; x < w; ++x) {
        d[3 * x] = s[3 * x + 2];
        d[3 * x + 1] = s[3 * x + 1];
        d[3 * x + 2] = s[3 * x];
      }
      return;
    case PixelFormat::Grey:
      for (std::size_t x = 0; x < w; ++x) d[3 * x] = d[3 * x + 1] = d[3 * x + 2] = s[x];
      return;
  }
}

}  // namespace

const char* toString(PixelFormat format) {
  switch (format) {
    case PixelFormat::Yuyv: return "YUYV";
    case PixelFormat::Rgb24: return "RGB24";
    case PixelFormat::Bgr24: return "BGR24";
    case PixelFormat::Grey: return "GREY";
  }
  return "?";
}

std::uint32_t fourcc(PixelFormat format) {
  for (const auto& [f, code] : kCameraFormats)
    if (f == format) return code;
  return 0;
}

std::optional<PixelFormat> pixelFormatFromFourcc(std::uint32_t code) {
  for (const auto& [f, c] : kCameraFormats)
    if (c == code) return f;
  return std::nullopt;
}

std::string fourccName(std::uint32_t code) {
  std::string name;
  for (int i = 0; i < 4; ++i) {
    const auto c = static_cast<char>((code >> (8 * i)) & 0xFFU);
    name += c >= 0x20 && c < 0x7F ? c : '?';
  }
  return name;
}

std::size_t packedRowBytes(PixelFormat format, int width) {
  const auto w = static_cast<std::size_t>(std::max(0, width));
  switch (format) {
    case PixelFormat::Yuyv: return 4 * ((w + 1) / 2);
    case PixelFormat::Rgb24:
    case PixelFormat::Bgr24: return 3 * w;
    case PixelFormat::Grey: return w;
  }
  return 0;
}

bool convertToRgb(PixelFormat format, const std::uint8_t* src, std::size_t src_bytes, int width, int height,
                  std::size_t bytes_per_line, std::uint8_t* dst) {
  if (width <= 0 || height <= 0) return false;
  const std::size_t row = packedRowBytes(format, width);
  const auto rows = static_cast<std::size_t>(height);
  if (bytes_per_line < row || src_bytes < bytes_per_line * (rows - 1) + row) return false;
  for (std::size_t y = 0; y < rows; ++y)
    convertCameraRow(format, src + y * bytes_per_line, width, dst + y * 3 * static_cast<std::size_t>(width));
  return true;
}

std::string captureCapabilityProblem(std::uint32_t capabilities, std::uint32_t device_caps) {
  const std::uint32_t caps = (capabilities & V4L2_CAP_DEVICE_CAPS) != 0 ? device_caps : capabilities;
  std::string missing;
  if ((caps & V4L2_CAP_VIDEO_CAPTURE) == 0) missing = "not a video capture device (no V4L2_CAP_VIDEO_CAPTURE)";
  if ((caps & V4L2_CAP_STREAMING) == 0)
    missing += std::string(missing.empty() ? "" : "; ") + "cannot stream (no V4L2_CAP_STREAMING)";
  return missing;
}

V4l2Camera::V4l2Camera(V4l2CameraConfig config)
    : config_(std::move(config)), watchdog_(config_.lost_after, FrameWatchdog::Clock::now()) {
  fd_.reset(::open(config_.device.c_str(), O_RDWR | O_NONBLOCK | O_CLOEXEC));
  if (!fd_.valid()) {
    const int error = errno;
    fail("open", error);
  }
  try {
    queryCapabilities();
    chooseFormat();
    mapBuffers();
    startStreaming();
  } catch (...) {
    release();
    throw;
  }
  watchdog_ = FrameWatchdog(config_.lost_after, FrameWatchdog::Clock::now());
}

V4l2Camera::~V4l2Camera() { release(); }

void V4l2Camera::release() noexcept {
  if (streaming_) {
    int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    (void)xioctl(VIDIOC_STREAMOFF, &type);
    streaming_ = false;
  }
  for (const Mapping& m : mappings_) ::munmap(m.start, m.length);
  if (!mappings_.empty() && fd_.valid()) {
    v4l2_requestbuffers none{};  // frees the driver's buffers
    none.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    none.memory = V4L2_MEMORY_MMAP;
    (void)xioctl(VIDIOC_REQBUFS, &none);
  }
  mappings_.clear();
  fd_.reset();
}

std::string V4l2Camera::where() const { return config_.key + ": " + config_.device; }

void V4l2Camera::fail(const std::string& step, int error, const std::string& what) const {
  std::string cause = what.empty() ? errnoText(error) : what + (error != 0 ? " (" + errnoText(error) + ")" : "");
  throw CameraError(where() + ": " + step + ": " + cause);
}

int V4l2Camera::xioctl(unsigned long request, void* arg) const {
  int r = 0;
  do {
    r = ::ioctl(fd_.get(), request, arg);
  } while (r < 0 && errno == EINTR);
  last_error_ = r < 0 ? errno : 0;
  return r;
}

void V4l2Camera::queryCapabilities() {
  v4l2_capability cap{};
  if (xioctl(VIDIOC_QUERYCAP, &cap) < 0)
    fail("VIDIOC_QUERYCAP", last_error_, last_error_ == ENOTTY || last_error_ == EINVAL ? "not a V4L2 device" : "");
  const std::string problem = captureCapabilityProblem(cap.capabilities, cap.device_caps);
  const auto* driver = reinterpret_cast<const char*>(cap.driver);
  if (!problem.empty())
    fail("VIDIOC_QUERYCAP", 0, problem + ", driver " + std::string(driver, ::strnlen(driver, sizeof(cap.driver))));
}

// Asks for `wanted` at the configured size; true when the driver answers with a format this class converts.
bool V4l2Camera::tryFormat(PixelFormat wanted) {
  v4l2_format f{};
  f.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  f.fmt.pix.width = static_cast<std::uint32_t>(config_.width);
  f.fmt.pix.height = static_cast<std::uint32_t>(config_.height);
  f.fmt.pix.pixelformat = fourcc(wanted);
  f.fmt.pix.field = V4L2_FIELD_NONE;
  if (xioctl(VIDIOC_S_FMT, &f) < 0) {
    if (last_error_ == EINVAL) return false;  // older drivers refuse a format instead of choosing another
    fail("VIDIOC_S_FMT " + std::string(toString(wanted)), last_error_);
  }
  const std::optional<PixelFormat> chosen = pixelFormatFromFourcc(f.fmt.pix.pixelformat);
  if (!chosen) return false;
  format_.width = static_cast<int>(f.fmt.pix.width);
  format_.height = static_cast<int>(f.fmt.pix.height);
  format_.pixel_format = *chosen;
  format_.bytes_per_line = std::max<std::size_t>(f.fmt.pix.bytesperline, packedRowBytes(*chosen, format_.width));
  format_.image_bytes = f.fmt.pix.sizeimage;
  return format_.width > 0 && format_.height > 0;
}

void V4l2Camera::chooseFormat() {
  for (const auto& [format, code] : kCameraFormats)
    if (tryFormat(format)) return;
  v4l2_format f{};
  f.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  const bool known = xioctl(VIDIOC_G_FMT, &f) == 0;
  fail("VIDIOC_S_FMT", 0,
       "the driver offers " + (known ? fourccName(f.fmt.pix.pixelformat) : std::string("an unknown format")) +
           ", not YUYV, RGB24, BGR24 or GREY");
}

void V4l2Camera::mapBuffers() {
  v4l2_requestbuffers req{};
  req.count = static_cast<std::uint32_t>(std::max(2, config_.buffers));
  req.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  req.memory = V4L2_MEMORY_MMAP;
  if (xioctl(VIDIOC_REQBUFS, &req) < 0)
    fail("VIDIOC_REQBUFS", last_error_, last_error_ == EINVAL ? "no mmap streaming" : "");
  if (req.count < 2) fail("VIDIOC_REQBUFS", 0, "the driver gave " + std::to_string(req.count) + " buffer(s), 2 needed");
  for (std::uint32_t i = 0; i < req.count; ++i) {
    v4l2_buffer b{};
    b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    b.memory = V4L2_MEMORY_MMAP;
    b.index = i;
    if (xioctl(VIDIOC_QUERYBUF, &b) < 0) fail("VIDIOC_QUERYBUF " + std::to_string(i), last_error_);
    void* start = ::mmap(nullptr, b.length, PROT_READ | PROT_WRITE, MAP_SHARED, fd_.get(), b.m.offset);
    if (start == MAP_FAILED) {
      const int error = errno;
      fail("mmap buffer " + std::to_string(i), error);
    }
    mappings_.push_back({start, b.length});
  }
  format_.buffers = static_cast<int>(mappings_.size());
}

void V4l2Camera::startStreaming() {
  for (std::size_t i = 0; i < mappings_.size(); ++i) {
    v4l2_buffer b{};
    b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    b.memory = V4L2_MEMORY_MMAP;
    b.index = static_cast<std::uint32_t>(i);
    if (xioctl(VIDIOC_QBUF, &b) < 0) fail("VIDIOC_QBUF " + std::to_string(i), last_error_);
  }
  int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  if (xioctl(VIDIOC_STREAMON, &type) < 0) fail("VIDIOC_STREAMON", last_error_);
  streaming_ = true;
}

void V4l2Camera::requeue(int index) {
  v4l2_buffer b{};
  b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  b.memory = V4L2_MEMORY_MMAP;
  b.index = static_cast<std::uint32_t>(index);
  if (xioctl(VIDIOC_QBUF, &b) < 0 && failure_.empty()) failure_ = where() + ": VIDIOC_QBUF: " + errnoText(last_error_);
}

int V4l2Camera::dequeueNewest(std::uint32_t& bytes_used, std::uint32_t& sequence) {
  int newest = -1;
  for (;;) {
    pollfd p{fd_.get(), POLLIN, 0};
    if (::poll(&p, 1, 0) <= 0) return newest;  // nothing more now (or EINTR: the next refresh asks again)
    if ((p.revents & (POLLERR | POLLHUP | POLLNVAL)) != 0) {
      if (newest < 0 && failure_.empty()) failure_ = where() + ": poll: the device reports an error (unplugged?)";
      return newest;
    }
    v4l2_buffer b{};
    b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    b.memory = V4L2_MEMORY_MMAP;
    if (xioctl(VIDIOC_DQBUF, &b) < 0) {
      if (last_error_ == EIO) ++dropped_;  // a damaged frame (signal loss); the watchdog catches a lasting one
      if (last_error_ != EAGAIN && last_error_ != EIO && failure_.empty())
        failure_ = where() + ": VIDIOC_DQBUF: " + errnoText(last_error_);
      return newest;
    }
    if (newest >= 0) {
      requeue(newest);
      ++dropped_;
    }
    newest = static_cast<int>(b.index);
    bytes_used = (b.flags & V4L2_BUF_FLAG_ERROR) != 0 ? 0 : b.bytesused;
    sequence = b.sequence;
  }
}

bool V4l2Camera::poll(VideoFrame& out) {
  if (!streaming_ || !failure_.empty()) return false;
  std::uint32_t bytes = 0, sequence = 0;
  const int index = dequeueNewest(bytes, sequence);
  if (index < 0 || static_cast<std::size_t>(index) >= mappings_.size()) return false;
  const Mapping& m = mappings_[static_cast<std::size_t>(index)];
  out.width = format_.width;
  out.height = format_.height;
  out.rgb.resize(static_cast<std::size_t>(format_.width) * static_cast<std::size_t>(format_.height) * 3);
  const bool ok = convertToRgb(format_.pixel_format, static_cast<const std::uint8_t*>(m.start),
                               std::min<std::size_t>(bytes, m.length), format_.width, format_.height,
                               format_.bytes_per_line, out.rgb.data());
  requeue(index);
  if (!ok) {
    ++dropped_;  // a short or failed frame
    return false;
  }
  out.sequence = sequence;
  ++frames_;
  watchdog_.frame(FrameWatchdog::Clock::now());
  return true;
}

bool V4l2Camera::lost() const { return !failure_.empty() || watchdog_.lost(FrameWatchdog::Clock::now()); }

std::string V4l2Camera::fault() const {
  if (!failure_.empty()) return failure_;
  if (!watchdog_.lost(FrameWatchdog::Clock::now())) return {};
  return where() + ": no frame for " + std::to_string(watchdog_.limit().count()) + " ms" +
         (watchdog_.anyFrame() ? "" : " since streaming started");
}

}  // namespace aramis::hal
