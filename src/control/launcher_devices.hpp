#pragma once
// The devices of a Launcher (include/aramis/control/launcher.hpp), one class per kind; private to the control
// layer. Each owns its link (and its simulator, if any) and hands a ControlUnit a borrowing proxy.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "aramis/control/launcher.hpp"
#include "aramis/hal/child_process.hpp"

namespace aramis::control {

struct Launcher::Device {
  virtual ~Device() = default;
  Device() = default;
  Device(const Device&) = delete;
  Device& operator=(const Device&) = delete;

  virtual void connect() = 0;              // throws LaunchError
  virtual void disconnect() noexcept = 0;  // also ends its simulator
  virtual bool connected() const = 0;
  virtual void servosOn() {}
  virtual void servosOff() noexcept {}
  virtual void attach(ControlUnit& unit) = 0;
  // The state while no unit runs (the link's own) or through `unit`'s exchange while it runs.
  virtual DeviceState state(const ControlUnit* unit) const = 0;
  virtual std::string where() const = 0;
  virtual std::vector<pid_t> pids() const { return {}; }

  DeviceKind kind = DeviceKind::Robot;
  int track = 0;
  std::string name, key;
  bool simulated = false;
  std::string fault;
};

struct DeviceContext {
  const model::SetUp& setup;
  const LinkSettings& settings;
  const LaunchOptions& options;
};

std::unique_ptr<Launcher::Device> makeRobotDevice(const DeviceContext& c, const RobotLinkSettings& r);
std::unique_ptr<Launcher::Device> makeMasterDevice(const DeviceContext& c, const PhantomLinkSettings& p);
std::unique_ptr<Launcher::Device> makeForceDevice(const DeviceContext& c);
std::unique_ptr<Launcher::Device> makePedalDevice(const DeviceContext& c);
hal::FootPedals* pedalsOf(const Launcher::Device& d);
std::shared_ptr<hal::HandStylus> handStylusOf(const Launcher::Device& d);  // a master's, if it follows one
std::uint16_t forcePortOf(const Launcher::Device& d);

// A helper program of the simulated set-up (aramis-simamp, aramis-forced, aramis-simkuka), found by
// hal::ChildProcess::locate(program, env_var) and started with `args`: stdout read until its ready line, stderr
// appended to `log` (empty: inherited), SIGTERM when the thread that started it ends.
std::unique_ptr<hal::ChildProcess> startHelper(const std::string& program, const char* env_var,
                                               std::vector<std::string> args, const std::filesystem::path& log);

}  // namespace aramis::control
