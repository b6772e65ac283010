#include "aramis/model/scene.hpp"

#include <cmath>

#include "aramis/model/json_reader.hpp"
#include "room_point.hpp"

namespace aramis::model {

namespace {

int trackId(const JsonReader& where, const std::string& key) {
  int id = 0;
  if (!parseCanonicalInt(key, id) || id < 1 || id > 4)
    where.fail("track key '" + key + "' must be 1 (right), 2 (left), 3 (assistant) or 4 (camera)");
  return id;
}

SceneTrackState parseTrack(const JsonReader& j, int id) {
  SceneTrackState s;
  s.id = id;
  const auto p = j.numbers<7>("pose");
  for (std::size_t i = 0; i < 3; ++i)
    if (!(std::abs(p[i]) <= kRoomMm)) j.child("pose").fail("x, y, z must lie within +-10000 mm");
  const double norm = std::sqrt(p[3] * p[3] + p[4] * p[4] + p[5] * p[5] + p[6] * p[6]);
  if (std::abs(norm - 1.0) > 1e-3)
    j.child("pose").fail("quaternion qw,qx,qy,qz is not a unit quaternion (length " + std::to_string(norm) + ")");
  const kinematics::Quaternion q(p[3] / norm, p[4] / norm, p[5] / norm, p[6] / norm);
  s.basis_T_tip = kinematics::makeTransform(q.toRotationMatrix(), {p[0], p[1], p[2]});
  const double grip = j.number("grip");
  if (grip != 0.0 && grip != 1.0) j.child("grip").fail("grip must be 0 (open) or 1 (closed)");
  s.grip_closed = grip == 1.0;
  return s;
}

SceneObstacle parseObstacle(const JsonReader& j) {
  SceneObstacle o;
  const std::string type = j.string("type");
  o.center_mm = roomPoint(j, "center");
  if (type == "sphere") {
    o.type = SceneObstacle::Type::Sphere;
    o.radius_mm = j.numberIn("radius", 0.0, kRoomMm);
    if (!(o.radius_mm > 0.0)) j.child("radius").fail("radius must be positive");
  } else if (type == "box") {
    o.type = SceneObstacle::Type::Box;
    o.half_mm = roomPoint(j, "half");
    if ((o.half_mm.array() <= 0.0).any()) j.child("half").fail("half extents must be positive");
    if (j.has("q")) {
      const auto q = j.unitQuaternion("q");
      o.orientation = kinematics::Quaternion(q[0], q[1], q[2], q[3]);
    }
  } else {
    j.child("type").fail("unknown obstacle type '" + type + "' (sphere or box)");
  }
  return o;
}

// "robots": {"1": {"robot": "melfa6sl", "instrument": "endowrist", "mount": {"position": [..], "quaternion": [..]}}}
void applyRobot(const JsonReader& j, Track& track) {
  try {
    if (j.has("robot")) track.robot = RobotDescription::loadNamed(j.string("robot"));
    if (j.has("instrument")) track.instrument = InstrumentDescription::loadNamed(j.string("instrument"));
  } catch (const ConfigError& e) {
    j.fail(e.what());
  }
  if (j.has("mount")) {
    const JsonReader m = j.child("mount");
    kinematics::Transform t = kinematics::translation(roomPoint(m, "position"));
    if (m.has("quaternion")) {
      const auto q = m.unitQuaternion("quaternion");
      t.linear() = kinematics::Quaternion(q[0], q[1], q[2], q[3]).toRotationMatrix();
    }
    track.mounting.basis_T_mount = t;
    track.mounting.displacement = kinematics::Transform::Identity();
  }
  if (j.has("home")) {
    const auto v = j.numbers<kinematics::kRobotDof>("home");
    for (int i = 0; i < kinematics::kRobotDof; ++i) track.home[i] = kinematics::deg2rad(v[static_cast<std::size_t>(i)]);
  }
  if (const std::string v = track.robot.chain.limitViolation(track.home); !v.empty())
    j.fail("home posture of the robot: " + v);
}

Track& setupTrack(SetUp& setup, const JsonReader& where, int id) {
  for (Track& t : setup.tracks)
    if (t.id == id) return t;
  where.fail("the set-up '" + setup.name + "' has no track " + std::to_string(id));
}

}  // namespace

bool SceneObstacle::contains(const kinematics::Vector3& p_mm) const {
  if (type == Type::Sphere) return (p_mm - center_mm).squaredNorm() <= radius_mm * radius_mm;
  const kinematics::Vector3 local = orientation.conjugate() * (p_mm - center_mm);
  return (local.array().abs() <= half_mm.array()).all();
}

kinematics::Transform SceneObstacle::basisTBox() const {
  return kinematics::makeTransform(type == Type::Box ? orientation.toRotationMatrix() : kinematics::Matrix3::Identity(),
                                   center_mm);
}

kinematics::Vector3 SceneObstacle::boundingHalf() const {
  return type == Type::Box ? half_mm : kinematics::Vector3::Constant(radius_mm);
}

const SceneTrackState& Scene::track(int id) const {
  const auto it = tracks.find(id);
  if (it == tracks.end()) throw ConfigError(file.string() + ".tracks: no track " + std::to_string(id));
  return it->second;
}

bool Scene::insideObstacle(const kinematics::Vector3& p_mm) const {
  for (const SceneObstacle& o : obstacles)
    if (o.contains(p_mm)) return true;
  return false;
}

Scene Scene::load(const std::filesystem::path& file, const std::string& setup) {
  const JsonReader root = JsonReader::fromFile(file);
  if (!root.raw().is_object()) root.fail("expected a JSON object");
  if (root.has("schema")) root.expectSchema("aramis.scene/1");
  Scene s;
  s.file = file;
  const JsonReader tracks = root.child("tracks");
  if (!tracks.raw().is_object() || tracks.raw().empty()) tracks.fail("expected an object of tracks {\"1\": {...}}");
  for (const auto& item : tracks.raw().items()) {
    const int id = trackId(tracks, item.key());
    s.tracks[id] = parseTrack(tracks.child(item.key()), id);
  }
  s.thread_end_mm = roomPoint(root, "thread_end");
  if (root.has("obstacles")) {
    const JsonReader obstacles = root.child("obstacles");
    for (std::size_t i = 0; i < obstacles.size(); ++i) s.obstacles.push_back(parseObstacle(obstacles.element(i)));
  }
  try {
    s.setup = SetUp::loadNamed(setup);
  } catch (const ConfigError& e) {
    root.fail(std::string("set-up: ") + e.what());
  }
  if (root.has("ports")) {
    const JsonReader ports = root.child("ports");
    if (!ports.raw().is_object()) ports.fail("expected an object {\"1\": [x, y, z], ...}");
    for (const auto& item : ports.raw().items())
      setupTrack(s.setup, ports, trackId(ports, item.key())).port_mm = roomPoint(ports, item.key());
  }
  if (root.has("robots")) {
    const JsonReader robots = root.child("robots");
    if (!robots.raw().is_object()) robots.fail("expected an object {\"1\": {\"robot\": ..., \"mount\": ...}, ...}");
    for (const auto& item : robots.raw().items())
      applyRobot(robots.child(item.key()), setupTrack(s.setup, robots, trackId(robots, item.key())));
  }
  for (const auto& [id, state] : s.tracks) setupTrack(s.setup, tracks, id);  // every scene track has an arm
  return s;
}

}  // namespace aramis::model
