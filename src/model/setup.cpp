#include "aramis/model/setup.hpp"

#include <cmath>
#include <set>

#include "aramis/model/json_reader.hpp"
#include "room_point.hpp"

namespace aramis::model {

namespace {

// {"position": [x,y,z], "quaternion": [w,x,y,z]} (quaternion optional).
kinematics::Transform parseFrame(const JsonReader& j, const std::string& position_key) {
  kinematics::Transform t = kinematics::translation(roomPoint(j, position_key));
  if (j.has("quaternion")) {
    const auto q = j.unitQuaternion("quaternion");
    t.linear() = kinematics::Quaternion(q[0], q[1], q[2], q[3]).toRotationMatrix();
  }
  return t;
}

kinematics::Joints parseJointsDeg(const JsonReader& j, const std::string& key) {
  const auto v = j.numbers<kinematics::kRobotDof>(key);
  kinematics::Joints q;
  for (int i = 0; i < kinematics::kRobotDof; ++i) q[i] = kinematics::deg2rad(v[static_cast<std::size_t>(i)]);
  return q;
}

Track parseTrack(const JsonReader& j) {
  Track t;
  t.id = j.integer("id");
  if (t.id < 1 || t.id > 4) j.child("id").fail("track ids are 1 (right), 2 (left), 3 (assistant), 4 (camera)");
  t.name = j.string("name");
  t.port_mm = roomPoint(j, "port");
  try {
    t.robot = RobotDescription::loadNamed(j.string("robot"));
    t.instrument = InstrumentDescription::loadNamed(j.string("instrument"));
  } catch (const ConfigError& e) {
    j.fail(e.what());
  }
  t.mounting.basis_T_mount = parseFrame(j.child("mount"), "position");
  if (j.has("calibration")) t.mounting.displacement = parseFrame(j.child("calibration"), "position");
  if (j.has("excentricity")) {
    const JsonReader e = j.child("excentricity");
    t.excentricity = {e.numberIn("dx", 0.0, -500.0, 500.0), e.numberIn("dy", 0.0, -500.0, 500.0)};
  }
  t.home = j.has("home") ? parseJointsDeg(j, "home") : t.robot.home;
  if (const std::string v = t.robot.chain.limitViolation(t.home); !v.empty()) j.child("home").fail(v);
  t.robot_roll = j.boolean("robot_roll", false);
  return t;
}

SceneBox parseBox(const JsonReader& j) {
  SceneBox b;
  b.name = j.string("name");
  b.basis_T_box = parseFrame(j, "center");
  b.half_extent_mm = roomPoint(j, "half");
  if ((b.half_extent_mm.array() <= 0.0).any()) j.child("half").fail("half extents must be positive");
  b.color = j.string("color", b.color);
  return b;
}

}  // namespace

kinematics::ArmKinematics Track::kinematics() const {
  return kinematics::ArmKinematics(robot.chain, mounting, instrument.geometry, port_mm, excentricity, robot_roll);
}

const Track& SetUp::track(int id) const {
  for (const Track& t : tracks)
    if (t.id == id) return t;
  throw ConfigError("set-up '" + name + "' has no track " + std::to_string(id));
}

// A direction that can be a task frame's x: not zero, not within 2.5 deg of basis up or down (the frame's y is
// orthogonalised towards up).
kinematics::Vector3 taskAxis(const JsonReader& root, const std::string& key) {
  const kinematics::Vector3 v = roomPoint(root, key);
  if (!(v.norm() > 1e-9)) root.child(key).fail("a direction of length 0");
  if (std::abs(v.normalized().y()) > 0.999)
    root.child(key).fail("parallel to basis up (the task frame's y needs another direction)");
  return v.normalized();
}

PatientSurface parseSurface(const JsonReader& r) {
  PatientSurface s;
  s.point_mm = roomPoint(r, "point");
  const kinematics::Vector3 n = roomPoint(r, "normal");
  if (!(n.norm() > 1e-9)) r.child("normal").fail("a direction of length 0");
  s.normal = n.normalized();
  return s;
}

SetUp SetUp::load(const std::filesystem::path& file) {
  const JsonReader root = JsonReader::fromFile(file);
  root.expectSchema("aramis.setup/1");
  SetUp s;
  s.name = root.string("name");
  s.file = file;
  if (root.has("situs_center")) s.situs_center_mm = roomPoint(root, "situs_center");
  if (root.has("situs_task_x")) s.situs_task_x = taskAxis(root, "situs_task_x");
  const JsonReader tracks = root.child("tracks");
  std::set<int> ids;
  for (std::size_t i = 0; i < tracks.size(); ++i) {
    s.tracks.push_back(parseTrack(tracks.element(i)));
    if (!ids.insert(s.tracks.back().id).second) tracks.element(i).fail("duplicate track id");
  }
  if (root.has("patient_surface")) s.patient_surface = parseSurface(root.child("patient_surface"));
  if (root.has("scene")) {
    const JsonReader scene = root.child("scene");
    for (std::size_t i = 0; i < scene.size(); ++i) s.scene.push_back(parseBox(scene.element(i)));
  }
  return s;
}

SetUp SetUp::loadNamed(const std::string& name_or_path) { return load(resolveModel("setups", name_or_path)); }

}  // namespace aramis::model
