// PHANToM back ends (thesis 3.1.3, A.5, A.6; docs/protocols/phantom.md): the simulated device
// against the arm FK as docs/protocols/phantom.md states it, forces against the 8.5 N peak, replay of
// docs/formats/console-script.md scripts, the kernel-driver back end's failures, and the configured factory.
#include <fcntl.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "aramis/hal/kernel_driver_phantom.hpp"
#include "aramis/hal/phantom_factory.hpp"
#include "aramis/hal/robot.hpp"
#include "aramis/hal/simulated_phantom.hpp"
#include "aramis/io/csv.hpp"
#include "aramis/model/config_error.hpp"
#include "aramis/model/phantom_description.hpp"
#include "device_test_support.hpp"
#include "test_support.hpp"

namespace aramis::test {
namespace {

// docs/protocols/phantom.md: x = c1 (l1 c2 + l2 s3), y = s1 (l1 c2 + l2 s3), z = l1 s2 - l2 c3; upside down flips x and
// y.
kinematics::Vector3 specFk(const kinematics::Vector3& q, bool upside_down) {
  const double l1 = 209.55, l2 = 169.545;
  const double d = l1 * std::cos(q[1]) + l2 * std::sin(q[2]);
  const double s = upside_down ? -1.0 : 1.0;
  return {s * std::cos(q[0]) * d, s * std::sin(q[0]) * d, l1 * std::sin(q[1]) - l2 * std::cos(q[2])};
}

hal::SimulatedPhantomConfig premium() {
  hal::SimulatedPhantomConfig c;
  c.geometry = model::loadPhantomGeometry(model::resolveModel("phantoms", "premium15"));
  c.workspace_center_mm = hal::defaultWorkspaceCenter(c.geometry);
  c.record_capacity = 5000;
  return c;
}

TEST(SimulatedPhantom, ScriptedStylusJointsReproduceThePoseBySpecFk) {
  const auto config = premium();
  hal::SimulatedPhantom device(config, [](double t) {
    hal::StylusSample s;
    s.pose = kinematics::translation(
        {60.0 * std::cos(2 * kinematics::kPi * t), 60.0 * std::sin(2 * kinematics::kPi * t), 30.0 * t});
    s.button = t > 0.5;
    return s;
  });
  device.open();
  for (int n = 1; n <= 1000; ++n) {
    const hal::StylusState s = device.servoFrame(kinematics::Vector3::Zero());
    const double t = n / 1000.0;
    ASSERT_EQ(s.frame, static_cast<std::uint64_t>(n));
    EXPECT_DOUBLE_EQ(s.t_s, t);
    const kinematics::Vector3 expected =
        config.workspace_center_mm + kinematics::Vector3(60.0 * std::cos(2 * kinematics::kPi * t),
                                                         60.0 * std::sin(2 * kinematics::kPi * t), 30.0 * t);
    EXPECT_LT((s.pose.translation() - expected).norm(), 1e-9);
    EXPECT_LT((specFk(s.joints_rad, true) - expected).norm(), 1e-6) << "t = " << t;
    EXPECT_EQ(s.button, t > 0.5);
  }
  EXPECT_EQ(device.outsideWorkspace(), 0U);
}

TEST(SimulatedPhantom, PosesOutsideTheWorkspaceAreRefused) {
  hal::SimulatedPhantom device(premium(), [](double t) {
    hal::StylusSample s;
    s.pose = kinematics::translation({t < 0.1 ? 10.0 : 2000.0, 0, 0});
    return s;
  });
  device.open();
  hal::StylusState last_inside;
  for (int n = 1; n < 100; ++n) last_inside = device.servoFrame(kinematics::Vector3::Zero());
  for (int n = 0; n < 50; ++n) {
    const hal::StylusState s = device.servoFrame(kinematics::Vector3::Zero());
    EXPECT_LT((s.pose.translation() - last_inside.pose.translation()).norm(), 1e-12) << "holds the last pose";
    EXPECT_TRUE(s.joints_rad.allFinite());
  }
  EXPECT_EQ(device.outsideWorkspace(), 50U);
}

TEST(SimulatedPhantom, ForcesAreRecordedAndClampedToThePeakForce) {
  hal::SimulatedPhantom device(premium(), hal::StylusScript{});
  device.open();
  Random rng(61);
  std::vector<kinematics::Vector3> asked;
  for (int i = 0; i < 2000; ++i) {
    const kinematics::Vector3 f = rng.unitVector() * rng.uniform(0.0, 20.0);
    asked.push_back(f);
    device.servoFrame(f);
  }
  ASSERT_EQ(device.forces().size(), asked.size());
  EXPECT_EQ(device.peakForceN(), 8.5);
  for (std::size_t i = 0; i < asked.size(); ++i) {
    const hal::ForceRecord& r = device.forces()[i];
    EXPECT_EQ(r.requested_n, asked[i]);
    EXPECT_LE(r.applied_n.norm(), 8.5 + 1e-9);
    if (asked[i].norm() <= 8.5)
      EXPECT_LT((r.applied_n - asked[i]).norm(), 1e-9);
    else
      EXPECT_NEAR(r.applied_n.norm(), 8.5, 1e-9);
    EXPECT_LT(r.applied_n.cross(asked[i]).norm(), 1e-9 * (1 + asked[i].norm())) << "direction kept";
  }
  device.servoFrame(kinematics::Vector3(NAN, 0, 0));
  EXPECT_EQ(device.forces().back().applied_n, kinematics::Vector3::Zero()) << "a non-finite request displays nothing";
  EXPECT_EQ(device.invalidForces(), 1U);
  for (int i = 0; i < 5000; ++i) device.servoFrame(kinematics::Vector3::UnitX());
  EXPECT_GT(device.forcesNotRecorded(), 0U) << "bounded recording, counted overflow";

  const auto dir = makeTempDir("phantom");
  device.writeForcesCsv(dir / "forces.csv");
  const auto rows =
      io::readNumericCsv(dir / "forces.csv", {"t", "fx", "fy", "fz", "requested_fx", "requested_fy", "requested_fz"});
  ASSERT_EQ(rows.size(), device.forces().size());
  EXPECT_NEAR(rows[3].values[4], asked[3].x(), 1e-6);
  std::filesystem::remove_all(dir);
}

void writeScript(const std::filesystem::path& p) {
  std::ofstream(p) << "t,device,x,y,z,qw,qx,qy,qz,button\n"
                      "# a short console script\n"
                      "0.000,phantom-right,0,0,0,1,0,0,0,0\n"
                      "0.000,pedal-startstop,,,,,,,,1\n"
                      "0.010,phantom-left,5,5,5,1,0,0,0,1\n"
                      "0.0105,phantom-right,20,-10,5,0.7071068,0.7071068,0,0,1\n"
                      "0.030,pedal-startstop,,,,,,,,0\n"
                      "0.040,phantom-right,-30,0,10,1,0,0,0,0\n"
                      "0.050,pedal-camera,,,,,,,,1\n";
}

TEST(SimulatedPhantom, ReplaysTheRowsOfItsDeviceHoldingEachPose) {
  const auto dir = makeTempDir("phantom");
  writeScript(dir / "script.csv");
  const auto rows = io::readMasterScript(dir / "script.csv");
  ASSERT_EQ(rows.size(), 7U);
  auto config = premium();
  hal::SimulatedPhantom device(config, rows);
  device.open();
  for (int n = 1; n <= 60; ++n) {
    const hal::StylusState s = device.servoFrame(kinematics::Vector3::Zero());
    const double t = n / 1000.0;
    kinematics::Vector3 offset(0, 0, 0);
    bool button = false;
    if (t >= 0.0105) offset = {20, -10, 5}, button = true;
    if (t >= 0.040) offset = {-30, 0, 10}, button = false;
    EXPECT_LT((s.pose.translation() - config.workspace_center_mm - offset).norm(), 1e-9) << "t = " << t;
    EXPECT_EQ(s.button, button) << "t = " << t;
    if (t >= 0.0105 && t < 0.040) {
      const kinematics::Quaternion expected = kinematics::Quaternion(0.7071068, 0.7071068, 0, 0).normalized();
      EXPECT_NEAR(kinematics::Quaternion(s.pose.rotation()).angularDistance(expected), 0, 1e-6);
    }
  }
  std::filesystem::remove_all(dir);
}

// Activity rows (docs/formats/console-script.md, the current-activity annotation in `button`) and the time order a
// player applies rows in: stable for equal times, whatever the order of the devices in the file.
TEST(MasterScript, ActivityRowsAndTimeOrder) {
  const auto dir = makeTempDir("script");
  std::ofstream(dir / "s.csv") << "t,device,x,y,z,qw,qx,qy,qz,button\n"
                                  "0.5,phantom-right,1,2,3,1,0,0,0,1\n"
                                  "0,activity,,,,,,,,4\n"
                                  "0.5,activity,,,,,,,,0\n"
                                  "0.25,pedal-clutch,,,,,,,,1\n";
  const auto rows = io::readMasterScript(dir / "s.csv");
  ASSERT_EQ(rows.size(), 4U);
  EXPECT_TRUE(rows[1].is_activity);
  EXPECT_FALSE(rows[1].has_pose);
  EXPECT_EQ(rows[1].activity, 4);
  EXPECT_EQ(rows[2].activity, 0);
  EXPECT_TRUE(rows[3].is_pedal);
  EXPECT_FALSE(rows[0].is_pedal || rows[0].is_activity);
  const auto ordered = io::timeOrdered(rows);
  ASSERT_EQ(ordered.size(), 4U);
  const int lines[] = {3, 5, 2, 4};  // by time; the two rows at 0.5 s keep their file order
  for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(ordered[i].line, lines[i]) << i;
  std::filesystem::remove_all(dir);
}

TEST(MasterScript, MalformedScriptsNameFileLineAndProblem) {
  const auto dir = makeTempDir("script");
  const auto expectError = [&](const std::string& body, const std::string& needle) {
    std::ofstream(dir / "s.csv") << "t,device,x,y,z,qw,qx,qy,qz,button\n" << body;
    try {
      io::readMasterScript(dir / "s.csv");
      ADD_FAILURE() << body;
    } catch (const io::CsvError& e) {
      EXPECT_NE(std::string(e.what()).find("s.csv:2:"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expectError("0,phantom-right,0,0,0,1,0,0.1,0,0\n", "quaternion");
  expectError("0,pedal-clutch,0,,,,,,,1\n", "must be empty for a pedal");
  expectError("0,phantom-middle,0,0,0,1,0,0,0,0\n", "device");
  expectError("0,phantom-right,0,0,0,1,0,0,0,2\n", "button");
  expectError("0,phantom-right,0,0,nan,1,0,0,0,0\n", "'z'");
  expectError("0,activity,1,,,,,,,2\n", "must be empty for an activity row");
  expectError("0,activity,,,,,,,,-1\n", "not an activity number");
  expectError("0,activity,,,,,,,,2.5\n", "not an activity number");
  std::ofstream(dir / "s.csv") << "t,device,x,y,z,qw,qx,qy,qz,button\n1,pedal-estop,,,,,,,,1\n1,pedal-estop,,,,,,,,0\n";
  EXPECT_THROW(io::readMasterScript(dir / "s.csv"), io::CsvError);
  std::filesystem::remove_all(dir);
}

TEST(KernelDriverPhantom, AbsentOrForeignDeviceNodesAreClearErrors) {
  hal::KernelPhantomConfig c;
  c.device = "/dev/aramis-no-phantom0";
  hal::KernelDriverPhantom absent(c);
  try {
    absent.open();
    ADD_FAILURE();
  } catch (const hal::LinkError& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/aramis-no-phantom0"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("No such file"), std::string::npos) << e.what();
  }
  const auto dir = makeTempDir("phantom");
  std::ofstream(dir / "not-a-driver") << "x";
  c.device = (dir / "not-a-driver").string();
  hal::KernelDriverPhantom foreign(c);
  try {
    foreign.open();
    ADD_FAILURE();
  } catch (const hal::LinkError& e) {
    EXPECT_NE(std::string(e.what()).find("does not answer the encoder ioctl"), std::string::npos) << e.what();
  }
  EXPECT_THROW(foreign.servoFrame(kinematics::Vector3::Zero()), hal::LinkError);
  std::filesystem::remove_all(dir);
}

TEST(KernelDriverPhantom, CountsAndMotorValuesFollowTheCalibration) {
  hal::KernelPhantomCalibration cal;
  cal.counts_per_rad = {1000, -1000, 2000, 500, 500, 500};
  cal.zero_counts = {10, 20, 30, 0, 0, 0};
  cal.dac_per_sigma = {300, 300, 150};
  cal.dac_limit = 2047;
  hal::PhnEncoders e{{1010, 20 - 1000, 30 + 4000, 250, -250, 0}, 1, 1};
  const kinematics::PhantomEncoders q = hal::KernelDriverPhantom::anglesFromCounts(e, cal);
  EXPECT_DOUBLE_EQ(q[0], 1.0);
  EXPECT_DOUBLE_EQ(q[1], 1.0);
  EXPECT_DOUBLE_EQ(q[2], 2.0);
  EXPECT_DOUBLE_EQ(q[4], -0.5);
  const hal::PhnForces f = hal::KernelDriverPhantom::motorValues({1.0, -2.0, 100.0}, cal, true);
  EXPECT_EQ(f.dac[0], 300);
  EXPECT_EQ(f.dac[1], -600);
  EXPECT_EQ(f.dac[2], 2047) << "saturated at the card's range";
  EXPECT_EQ(f.enable, 1U);
  // The assumed ABI: 'P' ioctls 1 (read 32 bytes) and 2 (write 16 bytes).
  EXPECT_EQ(_IOC_TYPE(hal::kPhnIocGetEncoders), 'P');
  EXPECT_EQ(_IOC_SIZE(hal::kPhnIocGetEncoders), 32U);
  EXPECT_EQ(_IOC_DIR(hal::kPhnIocSetForces), static_cast<unsigned>(_IOC_WRITE));
}

TEST(PhantomFactory, BackendIsChosenByTheDeviceFile) {
  const auto dir = makeTempDir("factory");
  writeScript(dir / "script.csv");
  std::ofstream(dir / "sim.json") << R"({"schema": "aramis.phantom-device/1", "name": "phantom-right",
      "model": "premium15", "backend": "simulated", "simulated": {"script": "script.csv", "record_capacity": 100}})";
  auto sim = hal::makePhantomDevice(dir / "sim.json");
  EXPECT_EQ(sim->name(), "phantom-right");
  sim->open();
  for (int i = 0; i < 20; ++i) sim->servoFrame(kinematics::Vector3::Zero());
  EXPECT_TRUE(sim->servoFrame(kinematics::Vector3::Zero()).button) << "the script's row at 0.0105 s";
  sim->close();

  std::ofstream(dir / "kernel.json") << R"({"schema": "aramis.phantom-device/1", "name": "phantom-left",
      "backend": "kernel", "kernel": {"device": "/dev/aramis-no-phantom1", "counts_per_rad": [1, 1, 1, 1, 1, 1],
      "zero_counts": [0, 0, 0, 0, 0, 0], "dac_per_sigma": [100, 100, 100]}})";
  auto kernel = hal::makePhantomDevice(dir / "kernel.json");
  EXPECT_EQ(kernel->peakForceN(), 8.5);
  try {
    kernel->open();
    ADD_FAILURE();
  } catch (const hal::LinkError& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/aramis-no-phantom1"), std::string::npos) << e.what();
  }

  std::ofstream(dir / "oh.json") << R"({"schema": "aramis.phantom-device/1", "name": "phantom-left",
      "backend": "openhaptics-unavailable"})";
  auto oh = hal::makePhantomDevice(dir / "oh.json");
  EXPECT_THROW(oh->open(), hal::LinkError);

  const auto expectConfigError = [&](const std::string& json, const std::string& needle) {
    std::ofstream(dir / "bad.json") << json;
    try {
      hal::makePhantomDevice(dir / "bad.json");
      ADD_FAILURE() << json;
    } catch (const model::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expectConfigError(R"({"schema": "aramis.phantom-device/1", "name": "phantom-right", "backend": "usb"})", "backend");
  expectConfigError(R"({"schema": "aramis.phantom-device/1", "name": "phantom-right", "backend": "kernel",
      "kernel": {"device": "/dev/x", "counts_per_rad": [1, 1, 1], "zero_counts": [0, 0, 0, 0, 0, 0],
      "dac_per_sigma": [1, 1, 1]}})",
                    "counts_per_rad");
  expectConfigError(R"({"schema": "aramis.phantom-device/1", "name": "phantom-right", "backend": "simulated",
      "simulated": {"script": "missing.csv"}})",
                    "script");
  std::filesystem::remove_all(dir);
}

TEST(PhantomFactory, ShippedDeviceFilesOpen) {
  for (const char* name : {"phantom-right", "phantom-left"}) {
    auto device = hal::makePhantomDevice(model::resolveModel("devices", name));
    EXPECT_EQ(device->name(), name);
    device->open();
    const hal::StylusState s = device->servoFrame(kinematics::Vector3::Zero());
    EXPECT_TRUE(s.pose.translation().allFinite());
    device->close();
  }
}

}  // namespace
}  // namespace aramis::test
