#include "aramis/trajectory/planning_config.hpp"

#include "aramis/model/json_reader.hpp"

namespace aramis::trajectory {

PlanningConfig PlanningConfig::load(const std::filesystem::path& file) {
  const model::JsonReader root = model::JsonReader::fromFile(file);
  root.expectSchema("aramis.planning/1");
  PlanningConfig c;
  c.interpolation.ramp_s = root.number("ramp_s");
  if (!(c.interpolation.ramp_s >= 0.0 && c.interpolation.ramp_s <= 10.0))
    root.child("ramp_s").fail("must be between 0 and 10 s");
  c.interpolation.sigmoid_n = root.number("sigmoid_n");
  if (!(c.interpolation.sigmoid_n >= 0.5 && c.interpolation.sigmoid_n <= 50.0))
    root.child("sigmoid_n").fail("must be between 0.5 and 50");
  c.tip_speed_max_mm_s = root.numberIn("tip_speed_max_mm_s", 0.1, 10000.0);
  return c;
}

PlanningConfig PlanningConfig::loadNamed(const std::string& name_or_path) {
  return load(model::resolveModel("planning", name_or_path));
}

}  // namespace aramis::trajectory
