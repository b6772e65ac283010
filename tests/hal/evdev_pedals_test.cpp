// The USB foot switch through Linux input events (docs/protocols/pedals.md). Where /dev/uinput can be opened
// (root with the uinput module) a virtual keyboard is made and its event node read; where it cannot (this is
// said in the skip message) the same reader is tested against a recorded event stream in a pipe: the records a
// three-pedal switch sends (EV_KEY press, autorepeat, release, with EV_SYN between), split at odd byte counts as
// a stream may deliver them.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <linux/input.h>
#include <linux/uinput.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <cstring>
#include <vector>

#include "aramis/hal/evdev_pedals.hpp"
#include "aramis/hal/robot.hpp"
#include "hal_test_support.hpp"

namespace aramis::test {
namespace {

input_event record(int type, int code, int value) {
  input_event e{};
  e.type = static_cast<__u16>(type);
  e.code = static_cast<__u16>(code);
  e.value = value;
  return e;
}

class EventPipe {
 public:
  EventPipe() {
    EXPECT_EQ(::pipe(fds_), 0);
    path_ = "/proc/self/fd/" + std::to_string(fds_[0]);
  }
  ~EventPipe() {
    closeWriter();
    ::close(fds_[0]);
  }
  EventPipe(const EventPipe&) = delete;
  EventPipe& operator=(const EventPipe&) = delete;
  // Writes the records in pieces of `chunk` bytes.
  void send(const std::vector<input_event>& events, std::size_t chunk) {
    const auto* bytes = reinterpret_cast<const char*>(events.data());
    const std::size_t n = events.size() * sizeof(input_event);
    for (std::size_t at = 0; at < n; at += chunk) {
      const std::size_t len = std::min(chunk, n - at);
      ASSERT_EQ(::write(fds_[1], bytes + at, len), static_cast<ssize_t>(len));
    }
  }
  void closeWriter() {
    if (fds_[1] >= 0) ::close(fds_[1]);
    fds_[1] = -1;
  }
  const std::string& path() const { return path_; }

 private:
  int fds_[2] = {-1, -1};
  std::string path_;
};

TEST(EvdevPedals, RecordedStreamPressesAndReleasesTheMappedPedals) {
  EventPipe pipe;
  hal::EvdevPedals pedals(pipe.path(), hal::defaultPedalKeys());
  EXPECT_EQ(pedals.names(), (std::vector<std::string>{"startstop", "clutch", "offset", "estop"}));
  for (const auto& n : pedals.names()) EXPECT_FALSE(pedals.pressed(n)) << n;
  // clutch down, autorepeat, an unmapped key, startstop down; split every 7 bytes.
  pipe.send({record(EV_KEY, KEY_B, 1), record(EV_SYN, SYN_REPORT, 0), record(EV_KEY, KEY_B, 2),
             record(EV_KEY, KEY_Q, 1), record(EV_KEY, KEY_A, 1), record(EV_SYN, SYN_REPORT, 0)},
            7);
  ASSERT_TRUE(waitFor([&] { return pedals.pressed("startstop"); }));
  EXPECT_TRUE(pedals.pressed("clutch")) << "autorepeat keeps it down";
  EXPECT_FALSE(pedals.pressed("offset"));
  EXPECT_EQ(pedals.events(), 3U) << "only mapped keys count";
  pipe.send({record(EV_KEY, KEY_B, 0), record(EV_SYN, SYN_REPORT, 0)}, sizeof(input_event));
  ASSERT_TRUE(waitFor([&] { return !pedals.pressed("clutch"); }));
  EXPECT_TRUE(pedals.pressed("startstop"));
  EXPECT_THROW(pedals.pressed("nosuch"), std::out_of_range);
  // Unplugged: the stream ends, every pedal is released, the fault says so.
  pipe.closeWriter();
  ASSERT_TRUE(waitFor([&] { return pedals.ended(); }));
  EXPECT_FALSE(pedals.pressed("startstop")) << "released when the device goes away";
  EXPECT_NE(pedals.fault().find("ended"), std::string::npos) << pedals.fault();
}

TEST(EvdevPedals, AMissingDeviceNodeIsALinkErrorNamingIt) {
  try {
    hal::EvdevPedals pedals("/dev/input/aramis-no-such-event", hal::defaultPedalKeys());
    FAIL() << "opened a device that does not exist";
  } catch (const hal::LinkError& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/input/aramis-no-such-event"), std::string::npos) << e.what();
  }
}

TEST(EvdevPedals, KeyNamesFollowTheKernelsCodes) {
  EXPECT_EQ(hal::evdevKeyCode("KEY_A"), KEY_A);
  EXPECT_EQ(hal::evdevKeyCode("KEY_Z"), KEY_Z);
  EXPECT_EQ(hal::evdevKeyCode("KEY_F12"), KEY_F12);
  EXPECT_EQ(hal::evdevKeyCode("BTN_3"), BTN_3);
  EXPECT_EQ(hal::evdevKeyCode("KEY_7"), KEY_7);
  EXPECT_EQ(hal::evdevKeyCode("KEY_PAGEDOWN"), KEY_PAGEDOWN);
  EXPECT_EQ(hal::evdevKeyCode("key_a"), -1);
}

// A virtual foot switch through uinput, read from its /dev/input/eventN node.
TEST(EvdevPedals, VirtualFootSwitchThroughUinput) {
  const int fd = ::open("/dev/uinput", O_WRONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0)
    GTEST_SKIP() << "/dev/uinput cannot be opened here (" << std::strerror(errno)
                 << "): the reader is tested against a recorded event stream instead (RecordedStream...)";
  ioctl(fd, UI_SET_EVBIT, EV_KEY);
  for (int k : {KEY_A, KEY_B, KEY_C, KEY_D}) ioctl(fd, UI_SET_KEYBIT, k);
  uinput_setup us{};
  us.id.bustype = BUS_USB;
  std::strcpy(us.name, "aramis test foot switch");
  ASSERT_EQ(ioctl(fd, UI_DEV_SETUP, &us), 0);
  ASSERT_EQ(ioctl(fd, UI_DEV_CREATE), 0);
  char sys[64] = {};
  ASSERT_GE(ioctl(fd, UI_GET_SYSNAME(sizeof sys), sys), 0);
  std::string node;
  for (const auto& e : std::filesystem::directory_iterator(std::string("/sys/devices/virtual/input/") + sys))
    if (e.path().filename().string().rfind("event", 0) == 0) node = "/dev/input/" + e.path().filename().string();
  ASSERT_FALSE(node.empty());
  ASSERT_TRUE(waitFor([&] { return std::filesystem::exists(node); }));
  hal::EvdevPedals pedals(node, hal::defaultPedalKeys());
  for (const input_event& e : {record(EV_KEY, KEY_C, 1), record(EV_SYN, SYN_REPORT, 0)})
    ASSERT_EQ(::write(fd, &e, sizeof e), static_cast<ssize_t>(sizeof e));
  EXPECT_TRUE(waitFor([&] { return pedals.pressed("offset"); }));
  ioctl(fd, UI_DEV_DESTROY);
  ::close(fd);
  EXPECT_TRUE(waitFor([&] { return pedals.ended(); })) << "unplugged";
  EXPECT_FALSE(pedals.pressed("offset"));
}

}  // namespace
}  // namespace aramis::test
