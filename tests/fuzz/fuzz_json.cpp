// The bounded JSON reader and the readers on top of it: tasks (with repeat blocks), key-frame programs, scenes,
// set-ups, robot descriptions and study files (with the schedule they give).
// Anything but a ConfigError escaping is a finding.
#include <cstddef>
#include <cstdint>

#include "aramis/model/config_error.hpp"
#include "aramis/model/json_reader.hpp"
#include "aramis/model/robot_description.hpp"
#include "aramis/model/scene.hpp"
#include "aramis/model/setup.hpp"
#include "aramis/skill/task.hpp"
#include "aramis/study/study_design.hpp"
#include "aramis/trajectory/keyframe_plan.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = aramis::fuzz::text(data, size);
  try {
    const aramis::model::JsonReader r = aramis::model::JsonReader::fromText(text, "fuzz.json");
    try {
      (void)aramis::skill::parseTask(r.raw(), "fuzz.json");
    } catch (const aramis::model::ConfigError&) {
    }
  } catch (const aramis::model::ConfigError&) {
  }
  try {
    (void)aramis::trajectory::parseKeyFrames(text, "fuzz.json");
  } catch (const aramis::model::ConfigError&) {
  }
  // The same bytes as a scene, a set-up and a robot file.
  const auto& file = aramis::fuzz::writeInput(data, size, ".json");
  try {
    (void)aramis::model::Scene::load(file);
  } catch (const aramis::model::ConfigError&) {
  }
  try {
    (void)aramis::model::SetUp::load(file);
  } catch (const aramis::model::ConfigError&) {
  }
  try {
    (void)aramis::model::RobotDescription::load(file);
  } catch (const aramis::model::ConfigError&) {
  }
  try {
    (void)aramis::study::schedule(aramis::study::loadStudy(file), 1);
  } catch (const aramis::model::ConfigError&) {
  }
  return 0;
}
