#include "aramis/hal/evdev_pedals.hpp"

#include <fcntl.h>
#include <linux/input.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <map>
#include <stdexcept>

#include "aramis/hal/robot.hpp"

namespace aramis::hal {

namespace {

const std::map<std::string, int>& keyNames() {
  static const std::map<std::string, int> names = [] {
    std::map<std::string, int> m;
    const char* letters = "QWERTYUIOPASDFGHJKLZXCVBNM";
    const std::array<int, 26> codes{KEY_Q, KEY_W, KEY_E, KEY_R, KEY_T, KEY_Y, KEY_U, KEY_I, KEY_O,
                                    KEY_P, KEY_A, KEY_S, KEY_D, KEY_F, KEY_G, KEY_H, KEY_J, KEY_K,
                                    KEY_L, KEY_Z, KEY_X, KEY_C, KEY_V, KEY_B, KEY_N, KEY_M};
    for (std::size_t i = 0; i < codes.size(); ++i) m[std::string("KEY_") + letters[i]] = codes[i];
    const std::array<int, 10> digits{KEY_0, KEY_1, KEY_2, KEY_3, KEY_4, KEY_5, KEY_6, KEY_7, KEY_8, KEY_9};
    for (int d = 0; d < 10; ++d) {
      m["KEY_" + std::to_string(d)] = digits[static_cast<std::size_t>(d)];
      m["BTN_" + std::to_string(d)] = BTN_0 + d;
    }
    const std::array<int, 12> fkeys{KEY_F1, KEY_F2, KEY_F3, KEY_F4,  KEY_F5,  KEY_F6,
                                    KEY_F7, KEY_F8, KEY_F9, KEY_F10, KEY_F11, KEY_F12};
    for (int f = 0; f < 12; ++f) m["KEY_F" + std::to_string(f + 1)] = fkeys[static_cast<std::size_t>(f)];
    m.insert({{"BTN_LEFT", BTN_LEFT},
              {"BTN_RIGHT", BTN_RIGHT},
              {"BTN_MIDDLE", BTN_MIDDLE},
              {"KEY_SPACE", KEY_SPACE},
              {"KEY_ENTER", KEY_ENTER},
              {"KEY_TAB", KEY_TAB},
              {"KEY_ESC", KEY_ESC},
              {"KEY_LEFT", KEY_LEFT},
              {"KEY_RIGHT", KEY_RIGHT},
              {"KEY_UP", KEY_UP},
              {"KEY_DOWN", KEY_DOWN},
              {"KEY_PAGEUP", KEY_PAGEUP},
              {"KEY_PAGEDOWN", KEY_PAGEDOWN}});
    return m;
  }();
  return names;
}

}  // namespace

int evdevKeyCode(const std::string& name) {
  const auto it = keyNames().find(name);
  return it == keyNames().end() ? -1 : it->second;
}

std::vector<std::pair<std::string, int>> defaultPedalKeys() {
  return {{kPedalStartStop, KEY_A}, {kPedalClutch, KEY_B}, {kPedalOffset, KEY_C}, {kPedalEmergencyStop, KEY_D}};
}

EvdevPedals::EvdevPedals(std::string device, std::vector<std::pair<std::string, int>> keys)
    : device_(std::move(device)), keys_(std::move(keys)), state_(new std::atomic<bool>[keys_.size()]) {
  for (std::size_t i = 0; i < keys_.size(); ++i) state_[i].store(false);
  fd_ = ::open(device_.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) throw LinkError("foot pedals " + device_ + ": cannot open: " + std::strerror(errno));
  if (::pipe2(wake_, O_CLOEXEC | O_NONBLOCK) != 0) {
    ::close(fd_);
    throw LinkError("foot pedals " + device_ + ": no pipe: " + std::strerror(errno));
  }
  readInitialState();
  reader_ = std::thread([this] { readLoop(); });
}

EvdevPedals::~EvdevPedals() {
  const char byte = 1;
  [[maybe_unused]] const ssize_t n = ::write(wake_[1], &byte, 1);
  if (reader_.joinable()) reader_.join();
  for (int fd : {fd_, wake_[0], wake_[1]})
    if (fd >= 0) ::close(fd);
}

void EvdevPedals::readInitialState() {
  struct stat st {};
  if (::fstat(fd_, &st) != 0 || !S_ISCHR(st.st_mode)) return;
  std::array<unsigned char, KEY_MAX / 8 + 1> bits{};
  if (::ioctl(fd_, EVIOCGKEY(bits.size()), bits.data()) < 0) return;
  for (std::size_t i = 0; i < keys_.size(); ++i) {
    const auto code = static_cast<std::size_t>(keys_[i].second);
    state_[i].store((bits[code / 8] >> (code % 8)) & 1U, std::memory_order_release);
  }
}

void EvdevPedals::take(int code, int value) {
  for (std::size_t i = 0; i < keys_.size(); ++i) {
    if (keys_[i].second != code) continue;
    if (value != 2) state_[i].store(value != 0, std::memory_order_release);  // 2: autorepeat of a held key
    events_.fetch_add(1, std::memory_order_acq_rel);
  }
}

void EvdevPedals::readLoop() {
  std::array<input_event, 16> buffer{};
  std::size_t have = 0;  // bytes of a partial record kept from the last read (a stream may split them)
  for (;;) {
    std::array<pollfd, 2> fds{{{fd_, POLLIN, 0}, {wake_[0], POLLIN, 0}}};
    if (::poll(fds.data(), fds.size(), -1) < 0 && errno != EINTR) break;
    if (fds[1].revents != 0) return;
    const ssize_t n = ::read(fd_, reinterpret_cast<char*>(buffer.data()) + have, sizeof(buffer) - have);
    if (n < 0 && (errno == EAGAIN || errno == EINTR)) continue;
    if (n <= 0) {
      if (n < 0) fault_ = device_ + ": " + std::strerror(errno);
      if (n == 0) fault_ = device_ + ": the event stream ended";
      break;
    }
    have += static_cast<std::size_t>(n);
    const std::size_t records = have / sizeof(input_event);
    for (std::size_t r = 0; r < records; ++r)
      if (buffer[r].type == EV_KEY) take(buffer[r].code, buffer[r].value);
    const std::size_t rest = have - records * sizeof(input_event);
    std::memmove(buffer.data(), reinterpret_cast<char*>(buffer.data()) + records * sizeof(input_event), rest);
    have = rest;
  }
  for (std::size_t i = 0; i < keys_.size(); ++i) state_[i].store(false, std::memory_order_release);
  fault_ready_.store(true, std::memory_order_release);
  ended_.store(true, std::memory_order_release);
}

std::string EvdevPedals::fault() const { return fault_ready_.load(std::memory_order_acquire) ? fault_ : ""; }

std::vector<std::string> EvdevPedals::names() const {
  std::vector<std::string> out;
  out.reserve(keys_.size());
  for (const auto& k : keys_) out.push_back(k.first);
  return out;
}

std::size_t EvdevPedals::index(const std::string& pedal) const {
  for (std::size_t i = 0; i < keys_.size(); ++i)
    if (keys_[i].first == pedal) return i;
  throw std::out_of_range("foot pedals " + device_ + ": no pedal '" + pedal + "'");
}

bool EvdevPedals::pressed(const std::string& pedal) const {
  return state_[index(pedal)].load(std::memory_order_acquire);
}

}  // namespace aramis::hal
