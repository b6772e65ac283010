#include "aramis/hal/simulated_pedals.hpp"

#include <algorithm>
#include <stdexcept>

namespace aramis::hal {

std::vector<std::string> standardPedals() { return {kPedalStartStop, kPedalClutch, kPedalOffset, kPedalEmergencyStop}; }

std::vector<std::string> consolePedals() {
  std::vector<std::string> names = standardPedals();
  names.emplace_back(kPedalSnap);
  names.emplace_back(kPedalSkill);
  return names;
}

namespace {
void addName(std::vector<std::string>& names, const std::string& n) {
  if (std::find(names.begin(), names.end(), n) == names.end()) names.push_back(n);
}
[[noreturn]] void unknown(const std::string& pedal) { throw std::out_of_range("unknown foot pedal '" + pedal + "'"); }
}  // namespace

ScriptedFootPedals::ScriptedFootPedals(const std::vector<io::MasterScriptRow>& script,
                                       const std::vector<std::string>& extra)
    : names_(standardPedals()) {
  for (const auto& n : extra) addName(names_, n);
  for (const auto& r : script) {
    if (r.device.rfind("pedal-", 0) != 0) continue;
    const std::string name = r.device.substr(6);
    addName(names_, name);
    changes_[name].push_back({r.t_s, r.button});
  }
}

bool ScriptedFootPedals::pressed(const std::string& pedal) const {
  if (std::find(names_.begin(), names_.end(), pedal) == names_.end()) unknown(pedal);
  const auto it = changes_.find(pedal);
  if (it == changes_.end()) return false;
  const double t = t_s_.load(std::memory_order_acquire);
  const auto& c = it->second;
  const auto after = std::upper_bound(c.begin(), c.end(), t, [](double v, const Change& x) { return v < x.t_s; });
  return after == c.begin() ? false : (after - 1)->down;
}

MemoryFootPedals::MemoryFootPedals(std::vector<std::string> names)
    : names_(std::move(names)), state_(std::make_unique<std::atomic<bool>[]>(names_.size())) {
  for (std::size_t i = 0; i < names_.size(); ++i) state_[i].store(false);
}

std::size_t MemoryFootPedals::index(const std::string& pedal) const {
  const auto it = std::find(names_.begin(), names_.end(), pedal);
  if (it == names_.end()) unknown(pedal);
  return static_cast<std::size_t>(it - names_.begin());
}

bool MemoryFootPedals::pressed(const std::string& pedal) const {
  return state_[index(pedal)].load(std::memory_order_acquire);
}
void MemoryFootPedals::set(const std::string& pedal, bool down) {
  state_[index(pedal)].store(down, std::memory_order_release);
}
void MemoryFootPedals::toggle(const std::string& pedal) {
  std::atomic<bool>& s = state_[index(pedal)];
  bool expected = s.load(std::memory_order_relaxed);
  while (!s.compare_exchange_weak(expected, !expected, std::memory_order_acq_rel)) {
  }
}

}  // namespace aramis::hal
