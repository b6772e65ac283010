#include "aramis/control/link_settings.hpp"

#include <arpa/inet.h>

#include <cmath>
#include <initializer_list>

#include "aramis/hal/evdev_pedals.hpp"
#include "aramis/model/config_error.hpp"

namespace aramis::control {

namespace {

// Refuses keys outside `known` (a typo must not silently fall back to a default).
void onlyKeys(const model::JsonReader& j, std::initializer_list<const char*> known) {
  if (!j.raw().is_object()) j.fail("expected an object");
  for (const auto& item : j.raw().items()) {
    bool ok = false;
    for (const char* k : known) ok = ok || item.key() == k;
    if (!ok) j.fail("unknown key '" + item.key() + "'");
  }
}

std::uint16_t port(const model::JsonReader& j, const std::string& key, std::uint16_t fallback) {
  const double v = j.number(key, fallback);
  if (v < 0 || v > 65535 || v != std::floor(v)) j.child(key).fail("a port is a whole number 0..65535");
  return static_cast<std::uint16_t>(v);
}

std::string ipv4(const model::JsonReader& j, const std::string& key, const std::string& fallback) {
  std::string v = j.string(key, fallback);
  in_addr a{};
  if (::inet_pton(AF_INET, v.c_str(), &a) != 1) j.child(key).fail("'" + v + "' is not an IPv4 address");
  return v;
}

std::chrono::nanoseconds fromMs(double ms) {
  return std::chrono::nanoseconds(static_cast<std::int64_t>(std::llround(ms * 1e6)));
}

hal::KukaLinkConfig parseKuka(const model::JsonReader& j, const model::SetUp& setup, hal::KukaLinkConfig k) {
  if (j.has("kuka_link")) {
    std::filesystem::path file = j.string("kuka_link");
    if (file.is_relative()) file = setup.file.parent_path() / file;
    k = hal::KukaLinkConfig::load(file);
  }
  k.device = j.string("serial", k.device);
  if (k.device.empty()) j.child("serial").fail("a serial device path");
  k.baud = j.integer("baud", k.baud);
  if (k.baud < 1200 || k.baud > 4000000) j.child("baud").fail("a baud rate 1200 .. 4000000");
  return k;
}

RobotLinkSettings parseRobot(const model::JsonReader& j, const model::SetUp& setup, RobotLinkSettings r) {
  r.simulated = j.boolean("simulated", r.simulated);
  r.kuka = parseKuka(j, setup, r.kuka);
  r.controller = ipv4(j, "controller", r.controller);
  r.tcp_port = port(j, "tcp_port", r.tcp_port);
  r.udp_port = port(j, "udp_port", r.udp_port);
  r.reply_timeout = std::chrono::milliseconds(
      std::llround(j.numberIn("reply_timeout_ms", static_cast<double>(r.reply_timeout.count()), 1.0, 60000.0)));
  r.max_consecutive_lost =
      static_cast<std::uint32_t>(j.integer("max_consecutive_lost", static_cast<int>(r.max_consecutive_lost)));
  if (r.max_consecutive_lost < 1 || r.max_consecutive_lost > 1000)
    j.child("max_consecutive_lost").fail("must be a whole number 1 .. 1000");
  return r;
}

ForceLinkSettings parseForce(const model::JsonReader& j, const model::SetUp& setup) {
  onlyKeys(j, {"measure", "receive_host", "udp_port", "can", "forwarder", "amplifiers", "rate_hz", "silence_ms",
               "fade_ms", "period_ms"});
  ForceLinkSettings f;
  f.measure = j.boolean("measure", f.measure);
  f.receive_host = ipv4(j, "receive_host", f.receive_host);
  f.udp_port = port(j, "udp_port", f.udp_port);
  f.can = j.string("can", f.can);
  if (f.can.rfind("socketcan:", 0) != 0 && f.can.rfind("seqpacket:", 0) != 0)
    j.child("can").fail("expected socketcan:IFACE or seqpacket:PATH, not '" + f.can + "'");
  f.forwarder = j.string("forwarder", f.forwarder);
  if (f.forwarder != "remote" && f.forwarder != "local")
    j.child("forwarder").fail("expected remote (on the second computer) or local, not '" + f.forwarder + "'");
  if (j.has("amplifiers")) {
    f.amplifiers = j.string("amplifiers");
    if (f.amplifiers.is_relative()) f.amplifiers = setup.file.parent_path() / f.amplifiers;
  }
  f.rate_hz = j.numberIn("rate_hz", f.rate_hz, 1.0, 10000.0);
  f.link.silence_s = j.numberIn("silence_ms", f.link.silence_s * 1e3, 1.0, 60000.0) * 1e-3;
  f.link.fade_s = j.numberIn("fade_ms", f.link.fade_s * 1e3, 1.0, 60000.0) * 1e-3;
  f.link.period = fromMs(j.numberIn("period_ms", static_cast<double>(f.link.period.count()) * 1e-6, 0.1, 1000.0));
  return f;
}

std::vector<PhantomLinkSettings> parsePhantoms(const model::JsonReader& list) {
  std::vector<PhantomLinkSettings> out;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const model::JsonReader e = list.element(i);
    onlyKeys(e, {"device"});
    PhantomLinkSettings p;
    p.key = "links.phantoms[" + std::to_string(i) + "]";
    try {
      p.device = model::resolveModel("devices", e.string("device"));
    } catch (const model::ConfigError& error) {
      e.child("device").fail(error.what());
    }
    out.push_back(p);
  }
  return out;
}

// A key code: a number, or one of the names of linux/input-event-codes.h a foot switch sends (KEY_A..KEY_Z,
// KEY_F1..KEY_F12, BTN_0..BTN_9, KEY_SPACE, KEY_ENTER, KEY_LEFT/RIGHT/UP/DOWN, BTN_LEFT/RIGHT/MIDDLE).
int keyCode(const model::JsonReader& j) {
  if (j.raw().is_number_integer()) {
    const auto v = j.raw().get<long long>();
    if (v < 1 || v > 0x2ff) j.fail("a key code 1 .. 767");
    return static_cast<int>(v);
  }
  if (!j.raw().is_string()) j.fail("a key code (number) or key name (string)");
  const auto name = j.raw().get<std::string>();
  const int code = hal::evdevKeyCode(name);
  if (code < 0) j.fail("unknown key name '" + name + "' (a number, KEY_A..KEY_Z, KEY_F1..KEY_F12, BTN_0..BTN_9, ...)");
  return code;
}

PedalLinkSettings parsePedals(const model::JsonReader& j) {
  onlyKeys(j, {"simulated", "device", "keys"});
  PedalLinkSettings p;
  p.simulated = j.boolean("simulated", !j.has("device"));
  if (!p.simulated) {
    p.device = j.string("device");
    if (p.device.empty()) j.child("device").fail("an input event device path (/dev/input/...)");
  }
  if (!j.has("keys")) {
    p.keys = hal::defaultPedalKeys();
    return p;
  }
  const model::JsonReader keys = j.child("keys");
  if (!keys.raw().is_object()) keys.fail("expected an object {pedal: key}");
  for (const auto& item : keys.raw().items()) p.keys.emplace_back(item.key(), keyCode(keys.child(item.key())));
  return p;
}

std::string videoDevice(const model::JsonReader& j, const std::string& key) {
  const std::string device = j.string(key);
  if (device.empty() || device.front() != '/')
    j.child(key).fail("a V4L2 device path (/dev/videoN), not '" + device + "'");
  return device;
}

EndoscopeVideoSettings parseEndoscopeVideo(const model::JsonReader& j) {
  onlyKeys(j, {"left", "right", "width", "height", "lost_after_ms"});
  EndoscopeVideoSettings v;
  if (!j.has("left")) j.fail("'left' names the left (or only) optic's V4L2 device");
  v.left = videoDevice(j, "left");
  if (j.has("right")) v.right = videoDevice(j, "right");
  if (v.right == v.left) j.child("right").fail("the right optic's device is the left one's ('" + v.left + "')");
  for (const auto& [key, value] : {std::pair{"width", &v.width}, std::pair{"height", &v.height}}) {
    *value = j.integer(key, *value);
    if (*value < 16 || *value > 8192) j.child(key).fail("a size in pixels 16 .. 8192, not " + std::to_string(*value));
  }
  const int lost = j.integer("lost_after_ms", static_cast<int>(v.lost_after.count()));
  if (lost < 20 || lost > 60000) j.child("lost_after_ms").fail("20 .. 60000 ms, not " + std::to_string(lost));
  v.lost_after = std::chrono::milliseconds(lost);
  return v;
}

SimulatorSettings parseSimulators(const model::JsonReader& j) {
  onlyKeys(j, {"robots", "amplifier", "force_profile", "instruments"});
  SimulatorSettings s;
  s.robots = j.boolean("robots", s.robots);
  s.amplifier = j.boolean("amplifier", s.amplifier);
  s.force_profile = j.string("force_profile", s.force_profile);
  if (j.has("instruments")) {
    const model::JsonReader a = j.child("instruments");
    s.instruments.clear();
    for (std::size_t i = 0; i < a.size(); ++i) {
      const double k = a.element(i).asNumber();
      if (k < 1 || k > 4 || k != std::floor(k)) a.element(i).fail("instruments are 1..4");
      s.instruments.push_back(static_cast<int>(k));
    }
    if (s.instruments.empty()) a.fail("at least one instrument");
  }
  return s;
}

}  // namespace

hal::V4l2CameraConfig EndoscopeVideoSettings::camera(bool right_optic) const {
  hal::V4l2CameraConfig c;
  c.device = right_optic ? right : left;
  c.key = std::string("links.endoscope_video.") + (right_optic ? "right" : "left");
  c.width = width;
  c.height = height;
  c.lost_after = lost_after;
  return c;
}

const RobotLinkSettings& LinkSettings::robot(int track) const {
  for (const auto& r : robots)
    if (r.track == track) return r;
  throw model::ConfigError("no link settings for track " + std::to_string(track));
}

ControlUnitOptions LinkSettings::unitOptions(ControlUnitOptions base) const {
  base.robot_period = robot_thread_period;
  base.phantom_period = phantom_period;
  return base;
}

void LinkSettings::simulateAll() {
  for (auto& r : robots) r.simulated = true;
  simulators.robots = simulators.amplifier = true;
  for (auto& p : phantoms) p.simulated = true;
  pedals.simulated = true;
  endoscope_video = {};
}

namespace {

void parseRobots(const model::JsonReader& j, const model::SetUp& setup, bool simulated,
                 std::vector<RobotLinkSettings>& out) {
  RobotLinkSettings defaults;
  defaults.simulated = simulated;
  if (j.has("robot_defaults")) {
    const model::JsonReader d = j.child("robot_defaults");
    onlyKeys(d, {"simulated", "controller", "tcp_port", "udp_port", "reply_timeout_ms", "max_consecutive_lost",
                 "serial", "baud", "kuka_link"});
    defaults = parseRobot(d, setup, defaults);
  }
  for (const model::Track& t : setup.tracks) {
    RobotLinkSettings r = defaults;
    r.track = t.id;
    r.key = "links.robots[track " + std::to_string(t.id) + "]";
    out.push_back(r);
  }
  if (!j.has("robots")) return;
  const model::JsonReader list = j.child("robots");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const model::JsonReader e = list.element(i);
    onlyKeys(e, {"track", "simulated", "controller", "tcp_port", "udp_port", "reply_timeout_ms", "max_consecutive_lost",
                 "serial", "baud", "kuka_link"});
    const int track = e.integer("track");
    bool found = false;
    for (auto& r : out) {
      if (r.track != track) continue;
      r = parseRobot(e, setup, r);
      found = true;
    }
    if (!found) e.child("track").fail("the set-up has no track " + std::to_string(track));
  }
}

}  // namespace

LinkSettings LinkSettings::parse(const model::JsonReader& j, const model::SetUp& setup) {
  onlyKeys(j, {"comment", "robot_defaults", "robots", "robot_thread_period_ms", "phantom_rate_hz", "force",
               "simulators", "phantoms", "pedals", "endoscope_video"});
  LinkSettings s;
  if (j.has("simulators")) s.simulators = parseSimulators(j.child("simulators"));
  parseRobots(j, setup, s.simulators.robots, s.robots);
  if (j.has("phantoms")) s.phantoms = parsePhantoms(j.child("phantoms"));
  if (j.has("pedals")) s.pedals = parsePedals(j.child("pedals"));
  if (!j.has("pedals")) s.pedals.keys = hal::defaultPedalKeys();
  if (j.has("endoscope_video")) s.endoscope_video = parseEndoscopeVideo(j.child("endoscope_video"));
  if (j.has("robot_thread_period_ms"))
    s.robot_thread_period = fromMs(j.numberIn("robot_thread_period_ms", 3.0, 0.1, 1000.0));
  s.phantom_period = fromMs(1e3 / j.numberIn("phantom_rate_hz", 1000.0, 1.0, 10000.0));
  if (j.has("force")) s.force = parseForce(j.child("force"), setup);
  return s;
}

LinkSettings LinkSettings::load(const model::SetUp& setup) {
  if (setup.file.empty())
    return parse(model::JsonReader(nlohmann::json::object(), "set-up '" + setup.name + "': links"), setup);
  const model::JsonReader root = model::JsonReader::fromFile(setup.file);
  if (!root.has("links"))
    return parse(model::JsonReader(nlohmann::json::object(), setup.file.string() + ": links"), setup);
  return parse(root.child("links"), setup);
}

}  // namespace aramis::control
