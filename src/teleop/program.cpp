#include "aramis/teleop/program.hpp"

#include <algorithm>
#include <array>
#include <set>

#include "aramis/model/json_reader.hpp"

namespace aramis::teleop {

namespace {

MasterConnection parseConnection(const model::JsonReader& j) {
  MasterConnection c;
  c.master = j.string("master");
  const model::JsonReader tracks = j.child("tracks");
  for (std::size_t i = 0; i < tracks.size(); ++i) {
    const double t = tracks.element(i).asNumber();
    if (t != static_cast<int>(t) || t < 1 || t > 4) tracks.element(i).fail("track ids are 1..4");
    c.tracks.push_back(static_cast<int>(t));
  }
  if (c.tracks.empty()) tracks.fail("a master needs at least one track");
  c.first_track = j.integer("first", c.tracks.front());
  if (std::find(c.tracks.begin(), c.tracks.end(), c.first_track) == c.tracks.end())
    j.child("first").fail("must be one of the master's tracks");
  return c;
}

void checkConnections(const model::JsonReader& j, const std::vector<MasterConnection>& all) {
  std::set<std::string> masters;
  std::set<int> firsts;
  for (const MasterConnection& c : all) {
    if (!masters.insert(c.master).second) j.fail("master '" + c.master + "' appears twice");
    if (!firsts.insert(c.first_track).second) j.fail("two masters start on track " + std::to_string(c.first_track));
  }
}

CameraSettings parseCamera(const model::JsonReader& j) {
  CameraSettings c;
  c.track = j.integer("track");
  const std::string mode = j.string("mode", "fixed");
  if (mode == "fixed")
    c.mode = CameraMode::Fixed;
  else if (mode == "operator")
    c.mode = CameraMode::Operator;
  else if (mode == "follow")
    c.mode = CameraMode::Follow;
  else
    j.child("mode").fail("expected fixed, operator or follow, found '" + mode + "'");
  const auto positive = [&j](const char* key, double& v) {
    v = j.number(key, v);
    if (!(v > 0.0)) j.child(key).fail("must be positive");
  };
  positive("follow_margin_deg", c.follow_margin_deg);
  positive("follow_deadband_deg", c.follow_deadband_deg);
  positive("follow_distance_mm", c.follow_distance_mm);
  positive("follow_turn_deg_s", c.follow_turn_deg_s);
  positive("follow_speed_mm_s", c.follow_speed_mm_s);
  return c;
}

ProgramOptions parseOptions(const model::JsonReader& j) {
  ProgramOptions o;
  o.simulation_only = j.boolean("simulation_only", o.simulation_only);
  o.collision_detection = j.boolean("collision_detection", o.collision_detection);
  o.measure_forces = j.boolean("measure_forces", o.measure_forces);
  o.force_feedback = j.boolean("force_feedback", o.force_feedback);
  o.write_data = j.boolean("write_data", o.write_data);
  o.virtual_contacts = j.boolean("virtual_contacts", o.virtual_contacts);
  o.data_set = j.string("data_set", "");
  return o;
}

MappingParams parseMapping(const model::JsonReader& j) {
  MappingParams m;
  m.basis_R_phantom = thesisBasisRPhantom();
  if (j.has("basis_R_phantom")) {
    const model::JsonReader rows = j.child("basis_R_phantom");
    if (rows.size() != 3) rows.fail("expected 3 rows");
    for (std::size_t r = 0; r < 3; ++r) {
      const model::JsonReader row = rows.element(r);
      if (row.size() != 3) row.fail("expected 3 numbers");
      for (std::size_t c = 0; c < 3; ++c)
        m.basis_R_phantom(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = row.element(c).asNumber();
    }
  }
  m.motion_scale = j.number("motion_scale", m.motion_scale);
  m.max_tip_speed_mm_s = j.number("max_tip_speed_mm_s", m.max_tip_speed_mm_s);
  m.workspace_radius_mm = j.number("workspace_radius_mm", m.workspace_radius_mm);
  if (j.has("instrument_offset_mm")) {
    const auto v = j.numbers<3>("instrument_offset_mm");
    m.instrument_offset_mm = {v[0], v[1], v[2]};
  }
  try {
    MasterSlaveMapping check(m);
  } catch (const std::invalid_argument& e) {
    j.fail(e.what());
  }
  return m;
}

TremorFilterParams parseTremor(const model::JsonReader& j) {
  TremorFilterParams t;
  t.enabled = j.boolean("enabled", t.enabled);
  t.highpass_hz = j.number("highpass_hz", t.highpass_hz);
  t.band_min_hz = j.number("band_min_hz", t.band_min_hz);
  t.band_max_hz = j.number("band_max_hz", t.band_max_hz);
  t.initial_hz = j.number("initial_hz", t.initial_hz);
  t.harmonics = j.integer("harmonics", t.harmonics);
  t.amplitude_time_constant_s = j.number("amplitude_time_constant_s", t.amplitude_time_constant_s);
  t.frequency_time_constant_s = j.number("frequency_time_constant_s", t.frequency_time_constant_s);
  try {
    validate(t, 1000.0);
  } catch (const std::invalid_argument& e) {
    j.fail(e.what());
  }
  return t;
}

SkillSettings parseSkill(const model::JsonReader& j) {
  SkillSettings s;
  s.task = j.string("task");
  if (s.task.empty()) j.child("task").fail("names no task");
  SkillExecutionParams& e = s.execution;
  e.release_fraction = j.numberIn("release_force_fraction", e.release_fraction, 0.05, 5.0);
  e.blend_speed_mm_s = j.numberIn("blend_speed_mm_s", e.blend_speed_mm_s, 0.1, 100.0);
  e.blend_min_s = j.numberIn("blend_min_s", e.blend_min_s, 0.0, 10.0);
  s.start_tolerance_mm = j.numberIn("start_tolerance_mm", s.start_tolerance_mm, 0.01, 10.0);
  return s;
}

void parseSections(const model::JsonReader& root, Program& p) {
  if (root.has("camera")) p.camera = parseCamera(root.child("camera"));
  if (root.has("options")) p.options = parseOptions(root.child("options"));
  if (root.has("mapping"))
    p.mapping = parseMapping(root.child("mapping"));
  else
    p.mapping.basis_R_phantom = thesisBasisRPhantom();
  if (root.has("tremor")) p.tremor = parseTremor(root.child("tremor"));
  if (root.has("force_feedback")) {
    const model::JsonReader f = root.child("force_feedback");
    // Ranges (docs/formats/program.md): the PHANToM's own force limit is a few newtons.
    p.force_feedback.amplification = f.numberIn("amplification", p.force_feedback.amplification, 1e-3, 100.0);
    p.force_feedback.fade_in_s = f.numberIn("fade_in_s", p.force_feedback.fade_in_s, 0.0, 60.0);
    p.force_feedback.peak_force_n = f.numberIn("peak_force_n", p.force_feedback.peak_force_n, 0.0, 50.0);
  }
  if (root.has("contacts")) {
    const model::JsonReader c = root.child("contacts");
    p.contacts.hardness_per_mm = c.numberIn("hardness_per_mm", p.contacts.hardness_per_mm, 0.01, 20.0);
    p.contacts.max_force_n = c.numberIn("max_force_n", p.contacts.max_force_n, 0.0, 20.0);
    p.contacts.reach_mm = c.numberIn("reach_mm", p.contacts.reach_mm, 0.0, 100.0);
  }
  if (root.has("snap")) {
    const model::JsonReader s = root.child("snap");
    p.snap.align_threshold_rad = kinematics::deg2rad(
        s.numberIn("align_threshold_deg", kinematics::rad2deg(p.snap.align_threshold_rad), 0.01, 180.0));
    p.snap.align_speed_rad_s =
        kinematics::deg2rad(s.numberIn("align_speed_deg_s", kinematics::rad2deg(p.snap.align_speed_rad_s), 0.0, 720.0));
  }
  if (root.has("skill")) p.skill = parseSkill(root.child("skill"));
  p.move_in_s = root.numberIn("move_in_s", p.move_in_s, 0.01, 60.0);
  p.retract_depth_mm = root.numberIn("retract_depth_mm", p.retract_depth_mm, 0.1, 300.0);
}

constexpr std::array<const char*, kPedalRoles> kPedalRoleNames = {"startstop", "clutch", "offset",
                                                                  "estop",     "snap",   "skill"};
}  // namespace

std::optional<PedalRole> pedalRole(const std::string& name) {
  for (std::size_t i = 0; i < kPedalRoleNames.size(); ++i)
    if (name == kPedalRoleNames[i]) return static_cast<PedalRole>(i);
  return std::nullopt;
}

const char* toString(PedalRole role) {
  return role >= 0 && role < kPedalRoles ? kPedalRoleNames[static_cast<std::size_t>(role)] : "unknown";
}

const char* toString(CameraMode m) {
  switch (m) {
    case CameraMode::Fixed: return "fixed";
    case CameraMode::Operator: return "operator";
    case CameraMode::Follow: return "follow";
  }
  return "unknown";
}

const MasterConnection* Program::connectionOf(const std::string& master) const {
  for (const MasterConnection& c : connections)
    if (c.master == master) return &c;
  return nullptr;
}

std::string Program::pedal(const std::string& role) const {
  const auto it = pedals.find(role);
  return it == pedals.end() ? std::string() : it->second;
}

Program Program::load(const std::filesystem::path& file) { return parse(model::JsonReader::fromFile(file)); }

Program Program::parse(const model::JsonReader& root) {
  root.expectSchema("aramis.program/1");
  Program p;
  p.name = root.string("name");
  const model::JsonReader conns = root.child("connections");
  for (std::size_t i = 0; i < conns.size(); ++i) p.connections.push_back(parseConnection(conns.element(i)));
  checkConnections(conns, p.connections);
  const model::JsonReader pedals = root.child("pedals");
  for (const auto& [role, name] : pedals.raw().items()) {
    if (!pedalRole(role)) pedals.child(role).fail("unknown pedal role (startstop, clutch, offset, estop, snap, skill)");
    p.pedals[role] = pedals.string(role);
  }
  if (p.pedal("estop").empty()) pedals.fail("every program needs an estop pedal");
  if (root.has("activities")) {
    const model::JsonReader a = root.child("activities");
    for (std::size_t i = 0; i < a.size(); ++i)
      p.activities[a.element(i).integer("code")] = a.element(i).string("label");
  }
  parseSections(root, p);
  return p;
}

Program Program::loadNamed(const std::string& name_or_path) {
  return load(model::resolveModel("programs", name_or_path));
}

Program Program::loadNamedWithPatch(const std::string& name_or_path, const nlohmann::json& patch,
                                    const std::string& what) {
  const std::filesystem::path file = model::resolveModel("programs", name_or_path);
  nlohmann::json doc = model::JsonReader::fromFile(file).raw();
  doc.merge_patch(patch);
  return parse(model::JsonReader(doc, file.string() + " with " + what));
}

}  // namespace aramis::teleop
