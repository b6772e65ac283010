// The endoscope's V4L2 cameras (include/aramis/hal/v4l2_camera.hpp) without a video device (none here, and no
// v4l2loopback or vivid module): the pixel conversion against an independent floating-point BT.601 over random
// pixels and at known colours, the format and capability checks, the watchdog's lost camera, the errors of
// opening what is not a capture node (real open and ioctl calls), and links.endoscope_video of the set-up file.
// The streaming path (REQBUFS, mmap, QBUF, STREAMON, DQBUF) is not exercised here: that needs a real node.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <linux/videodev2.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>

#include "aramis/control/link_settings.hpp"
#include "aramis/hal/v4l2_camera.hpp"
#include "aramis/model/config_error.hpp"
#include "hal_test_support.hpp"

namespace aramis::test {
namespace {

using hal::PixelFormat;

struct Rgb {
  int r, g, b;
};

// BT.601 limited range in floating point (ITU-R BT.601: Y' 16..235, Cb, Cr 16..240), rounded and clamped.
Rgb referenceYuv(int y, int u, int v) {
  const double c = (y - 16) * 255.0 / 219.0, d = (u - 128) * 255.0 / 224.0, e = (v - 128) * 255.0 / 224.0;
  const auto to8 = [](double x) { return static_cast<int>(std::lround(std::clamp(x, 0.0, 255.0))); };
  return {to8(c + 1.402 * e), to8(c - 0.344136 * d - 0.714136 * e), to8(c + 1.772 * d)};
}

std::vector<std::uint8_t> randomBytes(std::size_t n, std::uint32_t seed) {
  std::mt19937 gen(seed);
  std::uniform_int_distribution<int> byte(0, 255);
  std::vector<std::uint8_t> out(n);
  for (auto& b : out) b = static_cast<std::uint8_t>(byte(gen));
  return out;
}

Rgb at(const std::vector<std::uint8_t>& rgb, int width, int x, int y) {
  const std::size_t i =
      3 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x));
  return {rgb[i], rgb[i + 1], rgb[i + 2]};
}

// Random pixels in rows padded beyond the pixels (bytes_per_line > the row), as drivers do.
struct Picture {
  int width, height;
  std::size_t bytes_per_line;
  std::vector<std::uint8_t> src;
};

Picture randomPicture(PixelFormat f, int width, int height, std::uint32_t seed) {
  const std::size_t bpl = hal::packedRowBytes(f, width) + 12;
  return {width, height, bpl, randomBytes(bpl * static_cast<std::size_t>(height), seed)};
}

std::vector<std::uint8_t> convert(PixelFormat f, const Picture& p) {
  std::vector<std::uint8_t> out(static_cast<std::size_t>(p.width * p.height * 3), 0);
  EXPECT_TRUE(hal::convertToRgb(f, p.src.data(), p.src.size(), p.width, p.height, p.bytes_per_line, out.data()));
  return out;
}

TEST(V4l2Convert, YuyvMatchesFloatingPointBt601LimitedRangeWithinOneLevelOverRandomPixels) {
  const Picture p = randomPicture(PixelFormat::Yuyv, 64, 48, 601);
  const std::vector<std::uint8_t> rgb = convert(PixelFormat::Yuyv, p);
  int worst = 0, clamped = 0;
  for (int y = 0; y < p.height; ++y)
    for (int x = 0; x < p.width; ++x) {
      const std::uint8_t* pair = p.src.data() + static_cast<std::size_t>(y) * p.bytes_per_line + 4 * (x / 2);
      const Rgb want = referenceYuv(pair[2 * (x % 2)], pair[1], pair[3]);
      const Rgb got = at(rgb, p.width, x, y);
      worst = std::max({worst, std::abs(got.r - want.r), std::abs(got.g - want.g), std::abs(got.b - want.b)});
      for (const int c : {want.r, want.g, want.b}) clamped += c == 0 || c == 255;
    }
  EXPECT_LE(worst, 1) << "8.8 fixed point against floating point";
  EXPECT_GT(clamped, 100) << "random YUV leaves the RGB cube often: the clamping is exercised";
}

TEST(V4l2Convert, KnownLimitedRangeColoursAreExact) {
  // Y U Y V pairs, both pixels of a pair alike: black, white, red, green, blue, 50 % grey (BT.601 studio levels).
  const std::vector<std::pair<std::array<int, 3>, Rgb>> colours = {
      {{16, 128, 128}, {0, 0, 0}},  {{235, 128, 128}, {255, 255, 255}}, {{81, 90, 240}, {255, 0, 0}},
      {{145, 54, 34}, {0, 255, 0}}, {{41, 240, 110}, {0, 0, 255}},      {{126, 128, 128}, {128, 128, 128}},
      {{0, 128, 128}, {0, 0, 0}},   {{255, 128, 128}, {255, 255, 255}},
  };
  for (const auto& [yuv, want] : colours) {
    const std::array<std::uint8_t, 4> pair{static_cast<std::uint8_t>(yuv[0]), static_cast<std::uint8_t>(yuv[1]),
                                           static_cast<std::uint8_t>(yuv[0]), static_cast<std::uint8_t>(yuv[2])};
    std::array<std::uint8_t, 6> rgb{};
    ASSERT_TRUE(hal::convertToRgb(PixelFormat::Yuyv, pair.data(), pair.size(), 2, 1, 4, rgb.data()));
    for (int px = 0; px < 2; ++px) {
      const auto i = static_cast<std::size_t>(3 * px);
      // Green and blue at 8-bit studio levels are 1 off the exact corner; everything else is exact.
      const int tolerance = (want.g == 255 && want.r == 0) || (want.b == 255 && want.r == 0) ? 1 : 0;
      EXPECT_NEAR(rgb[i], want.r, tolerance) << "Y " << yuv[0] << " U " << yuv[1] << " V " << yuv[2];
      EXPECT_NEAR(rgb[i + 1], want.g, tolerance) << "Y " << yuv[0] << " U " << yuv[1] << " V " << yuv[2];
      EXPECT_NEAR(rgb[i + 2], want.b, tolerance) << "Y " << yuv[0] << " U " << yuv[1] << " V " << yuv[2];
    }
  }
}

TEST(V4l2Convert, Rgb24Bgr24AndGreyAreRearrangedByteForByteOverRandomPixels) {
  for (const PixelFormat f : {PixelFormat::Rgb24, PixelFormat::Bgr24, PixelFormat::Grey}) {
    const Picture p = randomPicture(f, 37, 23, 24 + static_cast<std::uint32_t>(f));
    const std::vector<std::uint8_t> rgb = convert(f, p);
    int wrong = 0;
    for (int y = 0; y < p.height; ++y)
      for (int x = 0; x < p.width; ++x) {
        const std::uint8_t* s = p.src.data() + static_cast<std::size_t>(y) * p.bytes_per_line;
        const auto sx = static_cast<std::size_t>(x);
        Rgb want{};
        if (f == PixelFormat::Rgb24) want = {s[3 * sx], s[3 * sx + 1], s[3 * sx + 2]};
        if (f == PixelFormat::Bgr24) want = {s[3 * sx + 2], s[3 * sx + 1], s[3 * sx]};
        if (f == PixelFormat::Grey) want = {s[sx], s[sx], s[sx]};
        const Rgb got = at(rgb, p.width, x, y);
        wrong += got.r != want.r || got.g != want.g || got.b != want.b;
      }
    EXPECT_EQ(wrong, 0) << hal::toString(f);
  }
}

TEST(V4l2Convert, OddYuyvWidthsShareTheLastPairAndShortBuffersAreRefused) {
  // Width 3: pixels 0, 1 from the first pair, pixel 2 from the second pair's first luma.
  const std::array<std::uint8_t, 8> src{16, 128, 235, 128, 81, 90, 0, 240};
  std::array<std::uint8_t, 9> rgb{};
  ASSERT_TRUE(hal::convertToRgb(PixelFormat::Yuyv, src.data(), src.size(), 3, 1, 8, rgb.data()));
  EXPECT_EQ(rgb[0], 0);
  EXPECT_EQ(rgb[3], 255);
  EXPECT_EQ(rgb[6], 255);
  EXPECT_EQ(rgb[7], 0);
  std::array<std::uint8_t, 9> untouched{};
  untouched.fill(7);
  EXPECT_FALSE(hal::convertToRgb(PixelFormat::Yuyv, src.data(), 7, 3, 1, 8, untouched.data())) << "one byte short";
  EXPECT_FALSE(hal::convertToRgb(PixelFormat::Yuyv, src.data(), src.size(), 3, 1, 6, untouched.data()))
      << "bytes_per_line shorter than a row";
  EXPECT_FALSE(hal::convertToRgb(PixelFormat::Rgb24, src.data(), src.size(), 0, 1, 8, untouched.data()));
  EXPECT_EQ(untouched[0], 7) << "a refused frame leaves the output alone";
  // Two rows need bytes_per_line + one row, not two full lines.
  std::vector<std::uint8_t> two(16 + 6);
  std::vector<std::uint8_t> out(12);
  EXPECT_TRUE(hal::convertToRgb(PixelFormat::Rgb24, two.data(), two.size(), 2, 2, 16, out.data()));
  EXPECT_FALSE(hal::convertToRgb(PixelFormat::Rgb24, two.data(), two.size() - 1, 2, 2, 16, out.data()));
}

TEST(V4l2Formats, FourccsNamesAndCapabilities) {
  for (const PixelFormat f : {PixelFormat::Yuyv, PixelFormat::Rgb24, PixelFormat::Bgr24, PixelFormat::Grey})
    EXPECT_EQ(hal::pixelFormatFromFourcc(hal::fourcc(f)), f) << hal::toString(f);
  EXPECT_EQ(hal::fourcc(PixelFormat::Yuyv), static_cast<std::uint32_t>(V4L2_PIX_FMT_YUYV));
  EXPECT_EQ(hal::fourccName(V4L2_PIX_FMT_YUYV), "YUYV");
  EXPECT_EQ(hal::fourccName(V4L2_PIX_FMT_MJPEG), "MJPG");
  EXPECT_FALSE(hal::pixelFormatFromFourcc(V4L2_PIX_FMT_MJPEG).has_value());
  EXPECT_EQ(hal::fourccName(0x01020341U), "A???");
  const std::uint32_t capture = V4L2_CAP_VIDEO_CAPTURE | V4L2_CAP_STREAMING;
  EXPECT_EQ(hal::captureCapabilityProblem(capture, 0), "");
  EXPECT_EQ(hal::captureCapabilityProblem(capture | V4L2_CAP_DEVICE_CAPS | V4L2_CAP_VIDEO_OUTPUT, capture), "");
  // With DEVICE_CAPS the node's own capabilities count: a metadata node of a capture driver is refused.
  EXPECT_NE(hal::captureCapabilityProblem(capture | V4L2_CAP_DEVICE_CAPS, V4L2_CAP_META_CAPTURE | V4L2_CAP_STREAMING)
                .find("not a video capture device"),
            std::string::npos);
  EXPECT_NE(hal::captureCapabilityProblem(V4L2_CAP_VIDEO_CAPTURE | V4L2_CAP_READWRITE, 0).find("cannot stream"),
            std::string::npos);
}

TEST(V4l2Watchdog, ACameraWithoutFramesForTheLimitIsLostAndRecoversWithTheNextFrame) {
  using namespace std::chrono_literals;
  const auto t0 = hal::FrameWatchdog::Clock::time_point{} + 10s;
  hal::FrameWatchdog w(200ms, t0);
  EXPECT_FALSE(w.lost(t0 + 200ms)) << "the limit itself is not yet lost";
  EXPECT_TRUE(w.lost(t0 + 201ms)) << "no first frame within the limit";
  EXPECT_FALSE(w.anyFrame());
  w.frame(t0 + 300ms);
  EXPECT_TRUE(w.anyFrame());
  EXPECT_FALSE(w.lost(t0 + 450ms));
  EXPECT_TRUE(w.lost(t0 + 501ms));
  w.frame(t0 + 600ms);
  EXPECT_FALSE(w.lost(t0 + 601ms)) << "frames again: no longer lost";
}

std::string openError(const std::string& device) {
  hal::V4l2CameraConfig c;
  c.device = device;
  c.key = "links.endoscope_video.left";
  try {
    hal::V4l2Camera camera(c);
  } catch (const hal::CameraError& e) {
    return e.what();
  }
  return "(opened)";
}

TEST(V4l2Camera, WhatIsNotACaptureNodeIsRefusedNamingKeyDeviceAndStep) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("aramis_v4l2_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::filesystem::path file = dir / "video0";
  std::ofstream(file) << "not a camera";
  const std::string key = "links.endoscope_video.left: ";
  EXPECT_EQ(openError((dir / "missing").string()),
            key + (dir / "missing").string() + ": open: No such file or directory");
  EXPECT_EQ(openError(file.string()),
            key + file.string() + ": VIDIOC_QUERYCAP: not a V4L2 device (Inappropriate ioctl for device)");
  EXPECT_EQ(openError("/dev/null"),
            key + "/dev/null: VIDIOC_QUERYCAP: not a V4L2 device (Inappropriate ioctl for device)");
  EXPECT_EQ(openError(dir.string()), key + dir.string() + ": open: Is a directory");
  // A CameraError is a LinkError: the launcher's and the view's handlers take it.
  hal::V4l2CameraConfig null_device;
  null_device.device = "/dev/null";
  EXPECT_THROW(hal::V4l2Camera{null_device}, hal::LinkError);
  std::filesystem::remove_all(dir);
}

std::string configError(const std::function<void(nlohmann::json&)>& edit, std::string* file = nullptr) {
  EditedSetUp s(edit);
  if (file != nullptr) *file = s.file();
  try {
    control::LinkSettings::load(s.load());
  } catch (const model::ConfigError& e) {
    return e.what();
  }
  return {};
}

TEST(EndoscopeVideoSettings, LeftRightAndSizeAreReadAndRightIsOptional) {
  EditedSetUp stereo([](nlohmann::json& j) {
    j["links"]["endoscope_video"] = {
        {"left", "/dev/video3"}, {"right", "/dev/video5"}, {"width", 1920}, {"height", 1080}, {"lost_after_ms", 250}};
  });
  const control::EndoscopeVideoSettings v = control::LinkSettings::load(stereo.load()).endoscope_video;
  EXPECT_TRUE(v.enabled());
  EXPECT_TRUE(v.stereo());
  const hal::V4l2CameraConfig right = v.camera(true);
  EXPECT_EQ(right.device, "/dev/video5");
  EXPECT_EQ(right.key, "links.endoscope_video.right");
  EXPECT_EQ(right.width, 1920);
  EXPECT_EQ(right.height, 1080);
  EXPECT_EQ(right.lost_after, std::chrono::milliseconds(250));
  EXPECT_EQ(v.camera(false).device, "/dev/video3");
  EXPECT_EQ(v.camera(false).key, "links.endoscope_video.left");
  EditedSetUp mono([](nlohmann::json& j) { j["links"]["endoscope_video"] = {{"left", "/dev/v4l/by-id/usb-scope"}}; });
  const control::EndoscopeVideoSettings m = control::LinkSettings::load(mono.load()).endoscope_video;
  EXPECT_TRUE(m.enabled());
  EXPECT_FALSE(m.stereo());
  EXPECT_EQ(m.width, 1280) << "the default size";
  EXPECT_EQ(m.lost_after, std::chrono::milliseconds(500));
  EXPECT_FALSE(control::LinkSettings::load(model::SetUp::loadNamed("default")).endoscope_video.enabled())
      << "no key: the view renders";
  control::LinkSettings simulated = control::LinkSettings::load(stereo.load());
  simulated.simulateAll();
  EXPECT_FALSE(simulated.endoscope_video.enabled()) << "every device by its simulator: no video";
}

TEST(EndoscopeVideoSettings, BadValuesAreRefusedNamingFileAndKey) {
  const std::vector<std::pair<nlohmann::json, std::string>> cases = {
      {{{"right", "/dev/video1"}}, "'left' names"},
      {{{"left", ""}}, "links.endoscope_video.left"},
      {{{"left", "video0"}}, "a V4L2 device path"},
      {{{"left", 3}}, "expected a string"},
      {{{"left", "/dev/video0"}, {"right", "/dev/video0"}}, "the right optic's device is the left one's"},
      {{{"left", "/dev/video0"}, {"width", 8}}, "links.endoscope_video.width"},
      {{{"left", "/dev/video0"}, {"height", 720.5}}, "links.endoscope_video.height"},
      {{{"left", "/dev/video0"}, {"lost_after_ms", 0}}, "lost_after_ms"},
      {{{"left", "/dev/video0"}, {"device", "/dev/video1"}}, "unknown key 'device'"},
      {"/dev/video0", "expected an object"},
  };
  for (const auto& [value, expected] : cases) {
    std::string file;
    const std::string error = configError([&](nlohmann::json& j) { j["links"]["endoscope_video"] = value; }, &file);
    EXPECT_NE(error.find(expected), std::string::npos) << "expected '" << expected << "' in: " << error;
    EXPECT_NE(error.find(file), std::string::npos) << "names the file: " << error;
  }
}

}  // namespace
}  // namespace aramis::test
