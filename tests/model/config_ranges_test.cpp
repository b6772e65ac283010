// Every configuration file a site edits by hand (set-up with its links, robot, instrument,
// PHANToM model and device, Kuka link, amplifiers) refuses a value outside its documented range
// (docs/formats/*.md) with a ConfigError that names the file and the key. Each case takes the
// shipped file, puts one value out of range and loads it; the unchanged copy must load, so a
// refusal is the value's doing.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "aramis/control/link_settings.hpp"
#include "aramis/hal/force_amplifier.hpp"
#include "aramis/hal/kuka/kuka_kr6.hpp"
#include "aramis/hal/phantom_factory.hpp"
#include "aramis/model/config_error.hpp"
#include "aramis/model/instrument_description.hpp"
#include "aramis/model/phantom_description.hpp"
#include "aramis/model/robot_description.hpp"
#include "aramis/model/scene.hpp"
#include "aramis/model/setup.hpp"

namespace aramis {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const fs::path kModels = fs::path(ARAMIS_TEST_DATA_DIR) / ".." / ".." / "models";

json readJson(const fs::path& file) {
  std::ifstream in(file);
  return json::parse(in);
}

using Loader = std::function<void(const fs::path&)>;

struct Case {
  std::string pointer;  // JSON pointer of the value to replace
  json value;           // out of range
  std::string key;      // what the message must name
};

class ConfigRanges : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("aramis_config_ranges_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) +
            "_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Writes `doc` into the test's folder under `name`.
  fs::path write(const std::string& name, const json& doc) {
    const fs::path f = dir_ / name;
    std::ofstream(f) << doc.dump(2);
    return f;
  }

  void expectRanges(const json& base, const std::string& name, const Loader& load, const std::vector<Case>& cases) {
    ASSERT_NO_THROW(load(write(name, base))) << name << " as shipped must load";
    for (const Case& c : cases) {
      json doc = base;
      doc[json::json_pointer(c.pointer)] = c.value;
      const fs::path f = write(name, doc);
      try {
        load(f);
        ADD_FAILURE() << name << c.pointer << " = " << c.value.dump() << " was accepted";
      } catch (const model::ConfigError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find(c.key), std::string::npos) << c.pointer << ": " << what;
        EXPECT_NE(what.find(name), std::string::npos) << c.pointer << ": " << what;
      }
    }
  }

  fs::path dir_;
};

TEST_F(ConfigRanges, PhantomModelAndDevice) {
  expectRanges(readJson(kModels / "phantoms" / "premium15.json"), "phantom.json",
               [](const fs::path& f) { (void)model::loadPhantomGeometry(f); },
               {{"/lengths_mm/l1", 1e6, "l1"},
                {"/lengths_mm/l3", -1.0, "l3"},
                {"/joints/0/min", -1e5, "min"},
                {"/max_force_n", 1e4, "max_force_n"},
                {"/singularity_radius_mm", 5000.0, "singularity_radius_mm"},
                {"/servo_rate_hz", 1e9, "servo_rate_hz"},
                {"/servo_rate_hz", 0.0, "servo_rate_hz"}});
  json device = readJson(kModels / "devices" / "phantom-right.json");
  expectRanges(device, "device.json", [](const fs::path& f) { (void)hal::makePhantomDevice(f); },
               {{"/simulated/record_capacity", 1e12, "record_capacity"},
                {"/simulated/record_capacity", 1.5, "record_capacity"}});
}

TEST_F(ConfigRanges, RobotAndInstrument) {
  expectRanges(readJson(kModels / "robots" / "melfa6sl.json"), "robot.json",
               [](const fs::path& f) { (void)model::RobotDescription::load(f); },
               {{"/joints/0/max_speed", 1e9, "max_speed"},
                {"/joints/0/max_speed", 0.0, "max_speed"},
                {"/joints/1/min", -1e6, "min"}});
  expectRanges(readJson(kModels / "instruments" / "endowrist.json"), "instrument.json",
               [](const fs::path& f) { (void)model::InstrumentDescription::load(f); },
               {{"/shaft_length", 1e7, "shaft_length"},
                {"/shaft_diameter", -8.0, "shaft_diameter"},
                {"/joints/roll/max_speed", 1e9, "max_speed"}});
  // The camera's view cone and stereo baseline: (0, 180) deg and (0, 30] mm.
  expectRanges(readJson(kModels / "instruments" / "endoscope.json"), "endoscope.json",
               [](const fs::path& f) { (void)model::InstrumentDescription::load(f); },
               {{"/field_of_view", 180.0, "field_of_view"},
                {"/stereo_baseline", 0.0, "stereo_baseline"},
                {"/stereo_baseline", -5.5, "stereo_baseline"},
                {"/stereo_baseline", 30.5, "stereo_baseline"},
                {"/stereo_baseline", 1e9, "stereo_baseline"},
                {"/stereo_baseline", "5.5", "stereo_baseline"}});
  // A baseline belongs to a camera: refused on an instrument with a wrist.
  json wristed = readJson(kModels / "instruments" / "endowrist.json");
  wristed["stereo_baseline"] = 5.5;
  EXPECT_THROW((void)model::InstrumentDescription::load(write("wristed.json", wristed)), model::ConfigError);
}

TEST_F(ConfigRanges, EndoscopeCameraKeysAreReadAsShipped) {
  const json shipped = readJson(kModels / "instruments" / "endoscope.json");
  const model::InstrumentDescription d = model::InstrumentDescription::load(write("endoscope.json", shipped));
  ASSERT_TRUE(d.field_of_view_deg.has_value());
  ASSERT_TRUE(d.stereo_baseline_mm.has_value());
  EXPECT_DOUBLE_EQ(*d.field_of_view_deg, shipped.at("field_of_view").get<double>());
  EXPECT_DOUBLE_EQ(*d.stereo_baseline_mm, shipped.at("stereo_baseline").get<double>());
  json mono = shipped;
  mono.erase("stereo_baseline");
  EXPECT_FALSE(model::InstrumentDescription::load(write("mono.json", mono)).stereo_baseline_mm.has_value());
  EXPECT_FALSE(
      model::InstrumentDescription::load(write("endowrist.json", readJson(kModels / "instruments" / "endowrist.json")))
          .field_of_view_deg.has_value());
}

TEST_F(ConfigRanges, SetUpAndItsLinks) {
  const json setup = readJson(kModels / "setups" / "default.json");
  expectRanges(setup, "setup.json", [](const fs::path& f) { (void)model::SetUp::load(f); },
               {{"/tracks/0/port/0", 1e9, "port"},
                {"/tracks/0/mount/position/1", -1e8, "position"},
                {"/tracks/0/excentricity", json{{"dx", 1e6}}, "dx"}});
  expectRanges(setup, "links.json", [](const fs::path& f) { (void)control::LinkSettings::load(model::SetUp::load(f)); },
               {{"/links/robot_thread_period_ms", 1e-6, "robot_thread_period_ms"},
                {"/links/phantom_rate_hz", 1e9, "phantom_rate_hz"},
                {"/links/robot_defaults/reply_timeout_ms", 1e-9, "reply_timeout_ms"},
                {"/links/robot_defaults/max_consecutive_lost", 1e12, "max_consecutive_lost"},
                {"/links/robot_defaults/max_consecutive_lost", 0, "max_consecutive_lost"},
                {"/links/force/period_ms", 1e-9, "period_ms"},
                {"/links/force/rate_hz", 1e9, "rate_hz"},
                {"/links/force/silence_ms", 0, "silence_ms"}});
}

TEST_F(ConfigRanges, Scene) {
  expectRanges(readJson(fs::path(ARAMIS_TEST_DATA_DIR) / "scenes" / "knot_default.json"), "scene.json",
               [](const fs::path& f) { (void)model::Scene::load(f); },
               {{"/tracks/1/pose/0", 1e6, "pose"},
                {"/obstacles/0/radius", 1e7, "radius"},
                {"/obstacles/0/center/2", -1e9, "center"},
                {"/obstacles/1/half/0", 1e5, "half"}});
}

TEST_F(ConfigRanges, KukaLinkAndAmplifiers) {
  const json kuka = {{"schema", "aramis.kuka-link/1"}, {"device", "/dev/ttyS0"}, {"baud", 115200},
                     {"reply_timeout_ms", 100},        {"watchdog_cycles", 3},   {"send_period_fraction", 0.5}};
  expectRanges(kuka, "kuka.json", [](const fs::path& f) { (void)hal::KukaLinkConfig::load(f); },
               {{"/reply_timeout_ms", 0.2, "reply_timeout_ms"},
                {"/reply_timeout_ms", 1e12, "reply_timeout_ms"},
                {"/watchdog_cycles", 1e12, "watchdog_cycles"},
                {"/watchdog_cycles", 2.5, "watchdog_cycles"}});
  const json amps = json::parse(R"({"schema": "aramis.amplifiers/1", "instruments": [
      {"instrument": 1, "can_id": "0x610", "full_scale_n": [10, 10, 10], "offset_n": [0, 0, 0]}]})");
  expectRanges(amps, "amplifiers.json", [](const fs::path& f) { (void)hal::AmplifierConfig::load(f); },
               {{"/instruments/0/full_scale_n/1", 1e9, "full_scale_n"}, {"/instruments/0/offset_n", 1e9, "offset_n"}});
}

}  // namespace
}  // namespace aramis
