#pragma once
// The link settings of a set-up (the optional "links" object of the set-up file,
// docs/formats/setup.md): where each robot controller is and how fast its thread
// runs, the PHANToM rate, where the forwarded forces arrive and which CAN source
// the forwarder reads, and which simulators stand in for the hardware. The
// ControlUnit and control::Launcher (every command and the GUI) read every address,
// port and rate from here; none is a constant in code.
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "aramis/control/control_unit.hpp"
#include "aramis/hal/kuka/kuka_kr6.hpp"
#include "aramis/hal/v4l2_camera.hpp"
#include "aramis/model/json_reader.hpp"
#include "aramis/model/setup.hpp"

namespace aramis::control {

// One robot's link. A MELFA track (robot type melfa6sl) talks to its controller over Ethernet, a Kuka KR6/2
// track (robot type kr6) to the server on its controller over a serial line (docs/protocols/kuka.md).
struct RobotLinkSettings {
  int track = 0;
  bool simulated = true;                 // a simulator stands in (the track's own key, else simulators.robots)
  std::string key;                       // where it is set in the file: "links.robots[track N]"
  std::string controller = "127.0.0.1";  // IPv4 address of the controller (real hardware)
  std::uint16_t tcp_port = 10001;        // R3 data link
  std::uint16_t udp_port = 10000;        // MXT real-time link
  std::chrono::milliseconds reply_timeout{500};
  std::uint32_t max_consecutive_lost = 10;
  hal::KukaLinkConfig kuka;  // kr6 tracks: serial device, baud rate, watchdog ("serial", "baud", "kuka_link")
};

// A PHANToM of the master console: a device file (docs/formats/phantom-device.md) whose backend says whether it is
// the kernel driver's device node or the simulated master.
struct PhantomLinkSettings {
  std::filesystem::path device;  // resolved device file
  std::string key;               // "links.phantoms[N]"
  bool simulated = false;        // the simulated master of the file's PHANToM model, whatever its backend
};

// The foot pedals: the simulated pedal set (pressed on screen, by keys or by a script) or a USB foot switch read
// through Linux input events (docs/protocols/pedals.md).
struct PedalLinkSettings {
  bool simulated = true;
  std::string device;                             // evdev node, e.g. /dev/input/by-id/usb-...-event-kbd
  std::vector<std::pair<std::string, int>> keys;  // pedal name -> input event key code
};

// A real endoscope's video (docs/protocols/v4l2.md): the V4L2 capture node of each optic, shown by the endoscope
// view instead of the rendered scene (docs/gui.md "The endoscope view"). No left node: no video, the view renders.
struct EndoscopeVideoSettings {
  std::string left;   // e.g. /dev/video0; "" without video
  std::string right;  // "" for a mono endoscope
  int width = 1280;   // the size asked of each camera
  int height = 720;
  std::chrono::milliseconds lost_after{500};  // a camera without a frame for this long is lost

  bool enabled() const { return !left.empty(); }
  bool stereo() const { return !right.empty(); }
  // The camera of the left or right optic, named by its key ("links.endoscope_video.left").
  hal::V4l2CameraConfig camera(bool right_optic) const;
};

struct ForceLinkSettings {
  bool measure = true;                     // start force acquisition with the unit
  std::string receive_host = "127.0.0.1";  // where the datagrams are received (docs/protocols/force.md)
  std::uint16_t udp_port = 0;              // 0: an ephemeral port, handed to the forwarder
  std::string can = "socketcan:can0";      // the forwarder's CAN source (hardware)
  std::string forwarder = "remote";        // remote: aramis-forced runs on the second computer; local: started here
  std::filesystem::path amplifiers;        // amplifier file (CAN IDs, calibration); empty: the defaults of 3.9
  double rate_hz = 1220.0;                 // nominal frame rate per instrument
  ForceLinkOptions link;                   // silence limit, fade, thread period
};

struct SimulatorSettings {
  bool robots = true;     // default of every track's "simulated": a simulator on ephemeral loopback ports
  bool amplifier = true;  // aramis-simamp over a private seqpacket socket, aramis-forced forwarding over UDP
  std::string force_profile = "constant:0,0,0";  // aramis-simamp --profile
  std::vector<int> instruments{1, 2, 3};         // instruments the simulated amplifier sends for
};

struct LinkSettings {
  std::vector<RobotLinkSettings> robots;            // one per track of the set-up
  std::chrono::nanoseconds robot_thread_period{0};  // 0: from each controller's cycle (3 ms for 7.11 ms)
  std::chrono::nanoseconds phantom_period{1000000};
  ForceLinkSettings force;
  SimulatorSettings simulators;
  std::vector<PhantomLinkSettings> phantoms;  // empty: the application's own choice (the GUI's console file)
  PedalLinkSettings pedals;
  EndoscopeVideoSettings endoscope_video;

  const RobotLinkSettings& robot(int track) const;  // throws ConfigError for a track without settings
  // The unit's loop options from these settings (rates and periods); the rest as `base`.
  ControlUnitOptions unitOptions(ControlUnitOptions base = {}) const;
  // Every device by its simulator, whatever the file says (aramis-cli's `sim` choices; no endoscope video).
  void simulateAll();

  // The set-up's "links" object; every key optional, unknown keys refused (ConfigError naming file and key).
  // A set-up made in code (no file) gets the defaults.
  static LinkSettings load(const model::SetUp& setup);
  static LinkSettings parse(const model::JsonReader& links, const model::SetUp& setup);
};

}  // namespace aramis::control
