#pragma once
// A set-up as data (models/setups/*.json, docs/formats/setup.md): which robot
// with which instrument bears which track, where it stands on the gantry, its
// port, its calibration, and the fixed scene objects.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "aramis/kinematics/arm_kinematics.hpp"
#include "aramis/kinematics/frame.hpp"
#include "aramis/kinematics/trocar.hpp"
#include "aramis/model/config_error.hpp"
#include "aramis/model/instrument_description.hpp"
#include "aramis/model/robot_description.hpp"

namespace aramis::model {

// A fixed box of the scene (table, patient surface, gantry beam).
struct SceneBox {
  std::string name;
  kinematics::Transform basis_T_box = kinematics::Transform::Identity();  // centre and orientation
  kinematics::Vector3 half_extent_mm = kinematics::Vector3::Zero();
  std::string color = "#a0a0a0";
};

struct Track {
  int id = 0;                   // 1 right, 2 left, 3 assistant, 4 camera (docs/formats/trajectory.md)
  std::string name;             // "right"
  kinematics::Vector3 port_mm;  // trocar point in the basis frame
  RobotDescription robot;
  InstrumentDescription instrument;
  kinematics::RobotMounting mounting;  // gantry position and calibration displacement
  kinematics::Excentricity excentricity;
  kinematics::Joints home = kinematics::Joints::Zero();  // posture before moving into the situs
  bool robot_roll = false;                               // the robot's last axis turns the shaft

  kinematics::ArmKinematics kinematics() const;
};

// The patient's surface for the masters' virtual contacts (teleop/virtual_contacts.hpp): the tissue below the situs
// as a plane through `point_mm` with the unit `normal` pointing out of the tissue (towards the instruments).
struct PatientSurface {
  kinematics::Vector3 point_mm = kinematics::Vector3::Zero();
  kinematics::Vector3 normal = kinematics::Vector3::UnitY();
};

struct SetUp {
  std::string name;
  std::filesystem::path file;
  kinematics::Vector3 situs_center_mm = kinematics::Vector3(0.0, 1050.0, 0.0);
  // The task frame's x axis (unit; from the first learned track's start towards the second's) of a task lying
  // as the patient lies in this set-up: where a placement of a learned skill (skill/placement.hpp) starts from,
  // with the task's centre at situs_center_mm. The frame's y follows basis up, so x is all that orients it.
  kinematics::Vector3 situs_task_x = kinematics::Vector3::UnitX();
  std::vector<Track> tracks;
  std::vector<SceneBox> scene;
  std::optional<PatientSurface> patient_surface;  // key `patient_surface`

  const Track& track(int id) const;  // throws ConfigError for an unknown id
  static SetUp load(const std::filesystem::path& file);
  static SetUp loadNamed(const std::string& name_or_path);  // "default" or a path
};

}  // namespace aramis::model
