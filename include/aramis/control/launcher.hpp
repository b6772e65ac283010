#pragma once
// Launcher (docs/control.md "Launching the set-up", docs/bringup.md): the one code path from a set-up file's
// link settings (docs/formats/setup.md "Link settings") to the devices of a ControlUnit. Every command and the
// GUI get their links here: aramis --setup, aramis-cli teleop / keyframes --execute / rt-bench / skill apply
// --execute. Per device the file says real or simulated:
//   - robots, one per track: a MELFA controller on the network (R3 over TCP, MXT over UDP), a Kuka KR6/2 server
//     on a serial line, or its simulator (aramis-simrobot on free loopback ports; aramis-simkuka on a
//     pseudo-terminal for a kr6 track);
//   - masters: the PHANToM device files of links.phantoms (kernel driver device node or simulated);
//   - forces: a forwarder on the second computer sending to links.force.udp_port (remote), aramis-forced started
//     here on links.force.can (local), or the simulated amplifier chain (aramis-simamp -> aramis-forced);
//   - pedals: a USB foot switch through Linux input events, or the in-memory pedal set.
//
// Connecting is deliberate and in steps (a GUI shows each device's state between them):
//   connect (every device, or one) -> servosOn() (robots) -> attach(unit) -> unit.start() -> waitReady()
// Nothing moves before unit.start(), and a robot thread starts from the joints it measures, so nothing jumps.
// A device that cannot be connected raises LaunchError naming the device and its set-up key (aramis-cli: exit
// 5) and leaves the others as they are; simulate(i) lets a user run that device by its simulator instead.
//
// Ownership: the launcher owns every link, simulator process and sensor for its whole life; a unit gets
// borrowing proxies, so a unit can be stopped and replaced (servos off, on again) while the links and the
// simulated controllers (and their postures) stay. A unit attached must be stopped before detach(), disconnect
// or the launcher's destruction. Not thread-safe: one thread (the GUI's or the command's) calls every method;
// while a unit runs, devices() reads the robots' states through the unit's exchange, never the links.
#include <sys/types.h>

#include <chrono>
#include <cstddef>
#include <filesystem>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "aramis/control/control_unit.hpp"
#include "aramis/control/link_settings.hpp"
#include "aramis/hal/foot_pedals.hpp"
#include "aramis/hal/hand_stylus.hpp"

namespace aramis::control {

enum class DeviceKind { Robot, Master, Forces, Pedals };
enum class DeviceState { Disconnected, Connecting, Connected, ServosOn, RealTime, Fault };
const char* toString(DeviceKind k);
const char* toString(DeviceState s);

struct DeviceStatus {
  DeviceKind kind = DeviceKind::Robot;
  int track = 0;      // robots: the track id; 0 otherwise
  std::string name;   // "track 1 (right)", "phantom-right", "forces", "pedals"
  std::string key;    // its set-up key: "links.robots[track 1]", "links.phantoms[0]", "links.force", "links.pedals"
  std::string where;  // what it talks to: "192.168.0.11 tcp 10001 udp 10000", "/dev/ttyS0", "simulated ..."
  bool simulated = false;
  DeviceState state = DeviceState::Disconnected;
  std::string fault;  // the last fault ("" none)
};

// A device that could not be made: what() is the whole message ("track 2 (left): ... (set-up key
// links.robots[track 2].controller)").
class LaunchError : public std::runtime_error {
 public:
  LaunchError(std::string device, std::string key, const std::string& cause);
  const std::string& device() const { return device_; }
  const std::string& key() const { return key_; }

 private:
  std::string device_, key_;
};

struct LaunchOptions {
  std::map<int, kinematics::Joints> initial;   // where simulated robots start; default the set-up's home posture
  bool robots = true;                          // false: no robot devices
  bool forces = true;                          // false: no force device even if links.force.measure
  bool masters = true;                         // false: no PHANToMs even if links.phantoms names some
  bool pedals = true;                          // false: no pedal device
  bool instruments = true;                     // a simulated instrument per track (the instrument interface)
  bool hand_masters = false;                   // a simulated master without a script follows a hal::HandStylus
  std::string force_profile;                   // overrides simulators.force_profile when not empty
  std::filesystem::path log_dir;               // where the simulators' stderr goes (empty: inherited)
  std::chrono::milliseconds force_wait{1000};  // a real force source must deliver within this after connect
};

class Launcher {
 public:
  // Reads nothing from the network yet: every device starts disconnected.
  Launcher(const model::SetUp& setup, LinkSettings settings, LaunchOptions options = {});
  ~Launcher();  // disconnects everything, ends every simulator
  Launcher(const Launcher&) = delete;
  Launcher& operator=(const Launcher&) = delete;

  std::size_t size() const;
  std::vector<DeviceStatus> devices() const;
  DeviceStatus device(std::size_t i) const;

  // Connects every device not yet connected, in file order; throws LaunchError for the first that fails (the
  // ones before it stay connected, the failed one shows the fault).
  void connectAll();
  bool connect(std::size_t i);  // false: device(i).fault says why
  void disconnect(std::size_t i);
  void disconnectAll() noexcept;
  // The user's choice for a device that is missing: its simulator from now on (disconnected first).
  void simulate(std::size_t i);
  // Every connected robot; throws LaunchError (the robots already on stay on).
  void servosOn();
  void servosOff() noexcept;  // only while no unit runs
  bool allConnected() const;

  // Hands every connected device to `unit` (before unit.start()); the unit may run with some devices missing.
  void attach(ControlUnit& unit);
  // After unit.start(): every robot thread streams and every simulated instrument's force arrived; throws
  // LaunchError naming the device after `timeout`.
  void waitReady(std::chrono::milliseconds timeout = std::chrono::milliseconds(5000)) const;
  // After waitReady() and before the first command: every track of `start` measures its posture within
  // `tolerance_deg` on every joint, else the unit is stopped and LaunchError names the track, joint and offset
  // (a robot elsewhere would be driven to the start at its speed limit by the first command).
  void requireStartPosture(const std::map<int, kinematics::Joints>& start, double tolerance_deg = 0.5) const;
  void detach();  // after the attached unit stopped (the links stay connected)
  ControlUnit* attached() const { return unit_; }

  // The CLI's single step: connectAll, servosOn, attach, collision gate (with `rules`), unit.start(), waitReady.
  // Throws LaunchError before anything moved.
  void launch(ControlUnit& unit, const collision::CollisionRules& rules = {});

  hal::FootPedals* pedals() const;  // nullptr without a pedal device
  // With LaunchOptions::hand_masters: the stylus that master `master_index` (the order of links.phantoms) follows, once
  // connected as a simulated master whose device file names no script; the same object across reconnects of that
  // master. nullptr for a real or scripted master, one not connected, without the option, or an index past the
  // masters. The GUI thread writes it; the unit's PHANToM thread reads it (hal/hand_stylus.hpp).
  std::shared_ptr<hal::HandStylus> handStylus(std::size_t master_index) const;
  const LinkSettings& settings() const { return settings_; }
  const model::SetUp& setup() const { return setup_; }
  bool forces() const;                    // a force device is connected
  std::uint16_t forcePort() const;        // where the force datagrams arrive (0 without)
  std::vector<pid_t> helperPids() const;  // simulator processes still running

  struct Device;

 private:
  Device& at(std::size_t i) const;
  void connectDevice(Device& d);
  DeviceStatus status(const Device& d) const;
  bool forcesArrived() const;

  model::SetUp setup_;
  LinkSettings settings_;
  LaunchOptions options_;
  std::vector<std::unique_ptr<Device>> devices_;
  ControlUnit* unit_ = nullptr;
};

}  // namespace aramis::control
