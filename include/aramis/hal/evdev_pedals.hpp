#pragma once
// Foot pedals on a USB foot switch read through Linux input events (evdev, docs/protocols/pedals.md): the switch
// is a keyboard or joystick to the kernel, each pedal one key code. A reader thread takes the `struct
// input_event` records of the device node (EV_KEY: value 1 press, 0 release, 2 autorepeat) and keeps one atomic
// state per pedal, so pressed() is safe from any thread and never blocks. On a character device the current key
// state is read once at open (EVIOCGKEY) so that a pedal held down while ARAMIS starts counts as pressed.
//
// The device going away (unplugged: read fails with ENODEV) releases every pedal and is reported by fault(); a
// teleoperation session treats released pedals as the safe state (no start, no clutch, no snap).
#include <atomic>
#include <memory>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "aramis/hal/foot_pedals.hpp"

namespace aramis::hal {

// A key name of linux/input-event-codes.h a foot switch sends (KEY_A..KEY_Z, KEY_0..KEY_9, KEY_F1..KEY_F12,
// BTN_0..BTN_9, BTN_LEFT/RIGHT/MIDDLE, KEY_SPACE, KEY_ENTER, KEY_TAB, KEY_ESC, KEY_LEFT/RIGHT/UP/DOWN,
// KEY_PAGEUP/PAGEDOWN); -1 for any other name.
int evdevKeyCode(const std::string& name);
// The pedal roles of a three-pedal switch as it is sold (it types a, b, c) plus a fourth: startstop KEY_A,
// clutch KEY_B, offset KEY_C, estop KEY_D.
std::vector<std::pair<std::string, int>> defaultPedalKeys();

class EvdevPedals final : public FootPedals {
 public:
  // Opens `device` (a /dev/input node, or any readable stream of input_event records: a FIFO, a recorded
  // file); throws LinkError naming the device and the cause. `keys`: pedal name -> key code.
  EvdevPedals(std::string device, std::vector<std::pair<std::string, int>> keys);
  ~EvdevPedals() override;
  EvdevPedals(const EvdevPedals&) = delete;
  EvdevPedals& operator=(const EvdevPedals&) = delete;

  std::vector<std::string> names() const override;
  bool pressed(const std::string& pedal) const override;

  // Events taken so far (EV_KEY records of a mapped key) and whether the stream ended or failed.
  std::uint64_t events() const { return events_.load(std::memory_order_acquire); }
  bool ended() const { return ended_.load(std::memory_order_acquire); }
  std::string fault() const;  // "" while the device is readable
  const std::string& device() const { return device_; }

 private:
  void readLoop();
  void take(int code, int value);
  void readInitialState();
  std::size_t index(const std::string& pedal) const;

  std::string device_;
  std::vector<std::pair<std::string, int>> keys_;
  std::unique_ptr<std::atomic<bool>[]> state_;
  int fd_ = -1;
  int wake_[2] = {-1, -1};  // self-pipe: the destructor wakes the reader
  std::atomic<std::uint64_t> events_{0};
  std::atomic<bool> ended_{false};
  std::atomic<bool> fault_ready_{false};
  std::string fault_;  // written once by the reader before fault_ready_
  std::thread reader_;
};

}  // namespace aramis::hal
