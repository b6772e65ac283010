#pragma once
// A PHANToM back end chosen by configuration (docs/hal.md "The simulator"): a device file with
// schema "aramis.phantom-device/1" (docs/formats/phantom-device.md) whose "backend" is
//   simulated                 SimulatedPhantom (optional "script": docs/formats/console-script.md)
//   kernel                    KernelDriverPhantom (the ported driver of thesis A.6)
//   openhaptics-unavailable   a placeholder whose open() fails with a LinkError saying
//                             that the OpenHaptics HD API is not part of this build
#include <filesystem>
#include <memory>

#include "aramis/hal/hand_stylus.hpp"
#include "aramis/hal/phantom_device.hpp"

namespace aramis::hal {

// Throws ConfigError naming the file and the key for a bad file (unknown backend, missing
// calibration, unreadable script, ...). Relative paths in the file are relative to it. `simulated`: the
// simulated master of the file's PHANToM model whatever its backend (every device simulated).
std::unique_ptr<PhantomDevice> makePhantomDevice(const std::filesystem::path& device_file, bool simulated = false);

struct PhantomDeviceOptions {
  bool simulated = false;            // as above
  std::shared_ptr<HandStylus> hand;  // set: a simulated master whose file names no script follows it
};
struct MadePhantomDevice {
  std::unique_ptr<PhantomDevice> device;
  std::shared_ptr<HandStylus> hand;  // options.hand if the device follows it; nullptr for a real or scripted master
};
MadePhantomDevice makePhantomDevice(const std::filesystem::path& device_file, const PhantomDeviceOptions& options);

}  // namespace aramis::hal
