// Teleoperation programs as data: the shipped ones load, and each kind of
// contradiction is refused naming the file and the key.
#include "aramis/teleop/program.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "aramis/model/config_error.hpp"

using namespace aramis;
using namespace aramis::teleop;

namespace {

std::filesystem::path writeProgram(const std::string& body) {
  const auto file = std::filesystem::temp_directory_path() / ("aramis_program_" + std::to_string(::getpid()) + ".json");
  std::ofstream(file) << body;
  return file;
}

std::string loadError(const std::string& body) {
  try {
    Program::load(writeProgram(body));
  } catch (const model::ConfigError& e) {
    return e.what();
  }
  return "";
}

const std::string kHead = R"({"schema": "aramis.program/1", "name": "t", )";
const std::string kPedals = R"("pedals": {"startstop": "a", "clutch": "b", "estop": "c"})";

}  // namespace

TEST(Program, ShippedProgramsLoad) {
  for (const std::string name : {"two-arms-manual", "four-arms-snap", "two-arms-camera-follow"}) {
    const Program p = Program::loadNamed(name);
    EXPECT_FALSE(p.connections.empty()) << name;
    EXPECT_EQ(p.pedal("estop"), "estop") << name;
    ASSERT_NE(p.connectionOf("phantom-right"), nullptr) << name;
    EXPECT_EQ(p.connectionOf("phantom-right")->first_track, 1) << name;
    EXPECT_LT((p.mapping.basis_R_phantom - thesisBasisRPhantom()).norm(), 1e-12) << name;
  }
  const Program snap = Program::loadNamed("four-arms-snap");
  EXPECT_EQ(snap.connectionOf("phantom-left")->tracks, (std::vector<int>{2, 4}));
  EXPECT_EQ(Program::loadNamed("two-arms-camera-follow").camera.mode, CameraMode::Follow);
}

TEST(Program, ContradictionsNameFileAndKey) {
  struct Case {
    std::string body, expect;
  };
  const std::string c1 = R"("connections": [{"master": "phantom-right", "tracks": [1]}], )";
  const std::vector<Case> cases = {
      {kHead + c1 + R"("pedals": {"startstop": "a"}})", "estop"},
      {kHead + c1 + R"("pedals": {"estop": "a", "jump": "b"}})", "pedals.jump"},
      {kHead + R"("connections": [{"master": "m", "tracks": [1]}, {"master": "m", "tracks": [2]}], )" + kPedals + "}",
       "appears twice"},
      {kHead + R"("connections": [{"master": "m", "tracks": [1, 2], "first": 3}], )" + kPedals + "}", "first"},
      {kHead + R"("connections": [{"master": "m", "tracks": [7]}], )" + kPedals + "}", "tracks[0]"},
      {kHead + c1 + kPedals + R"(, "camera": {"track": 4, "mode": "zoom"}})", "camera.mode"},
      {kHead + c1 + kPedals + R"(, "mapping": {"basis_R_phantom": [[1,0,0],[0,1,0],[0,0,2]]}})", "rotation"},
      {kHead + c1 + kPedals + R"(, "tremor": {"highpass_hz": 9}})", "tremor"},
      {kHead + c1 + kPedals + R"(, "options": {"force_feedback": "yes"}})", "options.force_feedback"},
  };
  for (const Case& c : cases) {
    const std::string message = loadError(c.body);
    EXPECT_NE(message.find(c.expect), std::string::npos) << c.body << "\n -> " << message;
    EXPECT_NE(message.find("aramis_program_"), std::string::npos) << message;
  }
}
