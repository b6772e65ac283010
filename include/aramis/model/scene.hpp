#pragma once
// A scene (SCENE.json, docs/formats/scene.md): the initial condition of a task (each track's
// tip pose and grip, thesis 5.7.4), the loose end of the thread, obstacles no instrument tip may enter and,
// optionally, ports and robots that replace those of the default set-up.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "aramis/kinematics/frame.hpp"
#include "aramis/model/setup.hpp"

namespace aramis::model {

struct SceneTrackState {
  int id = 0;
  kinematics::Transform basis_T_tip = kinematics::Transform::Identity();  // frame V, basis frame 0
  bool grip_closed = false;
};

struct SceneObstacle {
  enum class Type { Sphere, Box };
  Type type = Type::Sphere;
  kinematics::Vector3 center_mm = kinematics::Vector3::Zero();
  double radius_mm = 0.0;                                                   // sphere
  kinematics::Vector3 half_mm = kinematics::Vector3::Zero();                // box
  kinematics::Quaternion orientation = kinematics::Quaternion::Identity();  // box

  // Closed containment of a point (mm, basis frame).
  bool contains(const kinematics::Vector3& p_mm) const;
  // The box itself, or the cube around the sphere (for the collision model of the robots).
  kinematics::Transform basisTBox() const;
  kinematics::Vector3 boundingHalf() const;
};

struct Scene {
  std::filesystem::path file;
  std::map<int, SceneTrackState> tracks;  // by track id
  kinematics::Vector3 thread_end_mm = kinematics::Vector3::Zero();
  std::vector<SceneObstacle> obstacles;
  SetUp setup;  // the default set-up ("default") with the scene's ports and robots applied

  const SceneTrackState& track(int id) const;  // throws ConfigError naming the file
  bool insideObstacle(const kinematics::Vector3& p_mm) const;

  // Throws ConfigError "FILE.key[index].key: problem" for malformed input. `setup` names the set-up the
  // optional "ports" and "robots" modify.
  static Scene load(const std::filesystem::path& file, const std::string& setup = "default");
};

}  // namespace aramis::model
