#pragma once
// Foot pedals without hardware (thesis 2.4, 3.4.1):
//   ScriptedFootPedals  replays the pedal-NAME rows of a master-console script (docs/formats/console-script.md):
//                       a pedal holds its state from its row until its next row, released
//                       before its first row; the replay time is set with advanceTo().
//   MemoryFootPedals    an in-memory pedal set that a GUI (or a test) presses and releases.
// Both are thread-safe: one thread sets (advanceTo / set), any thread reads pressed().
#include <atomic>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "aramis/hal/foot_pedals.hpp"
#include "aramis/io/master_script.hpp"

namespace aramis::hal {

// startstop, clutch, offset, estop.
std::vector<std::string> standardPedals();
// The console's on-screen pedal set (the GUI's master pad): standardPedals() and snap.
std::vector<std::string> consolePedals();

class ScriptedFootPedals final : public FootPedals {
 public:
  // Pedals: the standard four, those in the script and `extra` (the set-up's own).
  explicit ScriptedFootPedals(const std::vector<io::MasterScriptRow>& script,
                              const std::vector<std::string>& extra = {});
  std::vector<std::string> names() const override { return names_; }
  bool pressed(const std::string& pedal) const override;
  void advanceTo(double t_s) { t_s_.store(t_s, std::memory_order_release); }

 private:
  struct Change {
    double t_s;
    bool down;
  };
  std::vector<std::string> names_;
  std::map<std::string, std::vector<Change>> changes_;  // immutable after construction
  std::atomic<double> t_s_{-1e300};
};

class MemoryFootPedals final : public FootPedals {
 public:
  explicit MemoryFootPedals(std::vector<std::string> names = standardPedals());
  std::vector<std::string> names() const override { return names_; }
  bool pressed(const std::string& pedal) const override;
  void set(const std::string& pedal, bool down);
  void toggle(const std::string& pedal);

 private:
  std::size_t index(const std::string& pedal) const;
  std::vector<std::string> names_;
  std::unique_ptr<std::atomic<bool>[]> state_;
};

}  // namespace aramis::hal
