#include "setup_model.hpp"

#include "aramis/model/json_reader.hpp"
#include "aramis/model/phantom_description.hpp"

namespace aramis::gui {

std::vector<int> SetUpModel::trackIds() const {
  std::vector<int> ids;
  for (const model::Track& t : setup().tracks) ids.push_back(t.id);
  return ids;
}

kinematics::InstrumentJoints armInstrumentJoints(const hal::InstrumentServos& servo) {
  kinematics::InstrumentJoints j;
  j.roll_rad = servo.shaft_roll_rad;
  j.pitch_rad = servo.wrist_rad;
  j.yaw_rad = 0.5 * (servo.finger1_rad + servo.finger2_rad);
  return j;
}

std::vector<ConsolePlacement> loadConsole(const std::string& name_or_path) {
  const model::JsonReader root = model::JsonReader::fromFile(model::resolveModel("gui", name_or_path));
  root.expectSchema("aramis.gui-console/1");
  const model::JsonReader list = root.child("phantoms");
  std::vector<ConsolePlacement> out;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const model::JsonReader p = list.element(i);
    const auto base = p.numbers<3>("base_mm");
    const std::string device = p.string("device");
    const model::JsonReader device_file = model::JsonReader::fromFile(model::resolveModel("devices", device));
    out.push_back(
        {device, kinematics::translation(kinematics::Vector3(base[0], base[1], base[2])),
         model::loadPhantomGeometry(model::resolveModel("phantoms", device_file.string("model", "premium15")))});
  }
  return out;
}

}  // namespace aramis::gui
