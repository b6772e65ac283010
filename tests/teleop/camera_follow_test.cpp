// Camera follow (program two-arms-camera-follow): over seeded random scripted stylus motions that move both
// instrument tips through the workspace, both tips stay inside the endoscope's view cone at every cycle. The
// check is independent of the follow rule: the camera pose is the forward kinematics of the camera track's
// commanded joints, the tips the forward kinematics of the instrument tracks' joints, and the field of view
// is read from the endoscope's instrument file itself.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "aramis/model/config_error.hpp"
#include "aramis/model/instrument_description.hpp"
#include "aramis/teleop/camera_follow.hpp"
#include "aramis/teleop/teleop_session.hpp"
#include "teleop_test_support.hpp"
#include "test_support.hpp"

using namespace aramis;
using namespace aramis::teleop;
using kinematics::Vector3;

namespace {

using test::defaultSetup;
using test::kRate;

double fieldOfViewFromFile() {
  std::ifstream in(model::resolveModel("instruments", "endoscope"));
  return nlohmann::json::parse(in).at("field_of_view").get<double>();
}

// Angle of p from the x axis of frame `camera`, from its origin.
double offAxis(const kinematics::Transform& camera, const Vector3& p) {
  const Vector3 to = (p - camera.translation()).normalized();
  return std::acos(std::clamp(to.dot(camera.linear().col(0)), -1.0, 1.0));
}

// One stylus path: a slow sweep (the operator moving the work site) plus two sines per axis, in frame P (mm).
struct StylusPath {
  Vector3 sweep, amp1, amp2, f1, f2, phase;
  double sweep_hz;
  static StylusPath random(test::Random& rng, const Vector3& common) {
    StylusPath p;
    p.sweep = common;
    p.sweep_hz = rng.uniform(0.08, 0.15);
    for (int i = 0; i < 3; ++i) {
      p.amp1[i] = rng.uniform(4.0, 16.0);
      p.amp2[i] = rng.uniform(1.0, 6.0);
      p.f1[i] = rng.uniform(0.15, 0.5);
      p.f2[i] = rng.uniform(0.5, 1.2);
      p.phase[i] = rng.uniform(0.0, 2.0 * kinematics::kPi);
    }
    return p;
  }
  Vector3 at(double u) const {
    Vector3 v = sweep * std::sin(2.0 * kinematics::kPi * sweep_hz * u);
    for (int i = 0; i < 3; ++i)
      v[i] += amp1[i] * (std::sin(2.0 * kinematics::kPi * f1[i] * u + phase[i]) - std::sin(phase[i])) +
              amp2[i] * std::sin(2.0 * kinematics::kPi * f2[i] * u);
    return v;
  }
};

struct FollowRun {
  double worst_rad = 0.0;        // largest angle of a tip from the view axis over the run
  double camera_moved_mm = 0.0;  // path length of the camera tip
  std::size_t blocked = 0, cycles = 0;
};

FollowRun runCase(std::uint64_t salt, double seconds) {
  test::Random rng(salt);
  const Program program = Program::loadNamed("two-arms-camera-follow");
  TeleopSession s(defaultSetup(), program, kRate);
  const int cam = program.camera.track;
  const kinematics::ArmKinematics cam_kin = defaultSetup().track(cam).kinematics();
  const kinematics::ArmKinematics right_kin = defaultSetup().track(1).kinematics();
  const kinematics::ArmKinematics left_kin = defaultSetup().track(2).kinematics();
  const Vector3 common = rng.unitVector() * rng.uniform(25.0, 50.0);
  const StylusPath right = StylusPath::random(rng, common), left = StylusPath::random(rng, common);
  double t = 0.0;
  s.start(t);
  const double connect = program.move_in_s + 0.01;
  FollowRun run;
  Vector3 last_cam = Vector3::Zero();
  bool first = true;
  for (; t < connect + seconds; t += 1.0 / kRate) {
    ConsoleInput in;
    in.t_s = t;
    const double u = std::max(0.0, t - connect);
    in.masters[0].present = in.masters[1].present = true;
    in.masters[0].phantom_T_stylus = kinematics::translation(right.at(u));
    in.masters[1].phantom_T_stylus = kinematics::translation(left.at(u));
    in.pedals[kStartStop] = t >= connect && t < connect + 0.002;
    const TeleopOutput& out = s.step(in);
    if (out.phase != SessionPhase::Operating) continue;
    ++run.cycles;
    if (out.flags.collision_blocked) ++run.blocked;
    const kinematics::Transform camera = cam_kin.tipPose(out.tracks[static_cast<std::size_t>(cam - 1)].joints);
    const Vector3 r = right_kin.tipPose(out.tracks[0].joints).translation();
    const Vector3 l = left_kin.tipPose(out.tracks[1].joints).translation();
    run.worst_rad = std::max({run.worst_rad, offAxis(camera, r), offAxis(camera, l)});
    if (!first) run.camera_moved_mm += (camera.translation() - last_cam).norm();
    last_cam = camera.translation();
    first = false;
  }
  return run;
}

}  // namespace

TEST(CameraFollow, BothTipsStayInViewOverRandomScriptedMotions) {
  const double half_fov = kinematics::deg2rad(0.5 * fieldOfViewFromFile());
  double moved = 0.0;
  for (std::uint64_t c = 0; c < 6; ++c) {
    const FollowRun run = runCase(c, 8.0);
    ASSERT_GT(run.cycles, 7000U) << "case " << c;
    EXPECT_LT(run.worst_rad, half_fov) << "case " << c << ": a tip left the view (deg "
                                       << kinematics::rad2deg(run.worst_rad) << ")";
    // The collision gate may hold the session where the random motion drives an arm into another (the camera
    // holds first, docs/teleop.md); most of the run must move, or the check would be trivially true.
    EXPECT_LT(run.blocked, run.cycles / 2) << "case " << c;
    moved += run.camera_moved_mm;
  }
  EXPECT_GT(moved, 20.0) << "the sweeps must make the camera follow, or the test proves nothing";
}

// The dead band: tips that only tremble well inside the view do not move the camera.
TEST(CameraFollow, TremorInsideTheViewDoesNotMoveTheCamera) {
  const Program program = Program::loadNamed("two-arms-camera-follow");
  const model::Track& cam = defaultSetup().track(program.camera.track);
  CameraFollow follow(program.camera, cam.port_mm, cameraFieldOfViewDeg(cam.instrument.name).value(),
                      cam.instrument.geometry.min_insertion_mm);
  test::Random rng(77);
  for (int c = 0; c < 200; ++c) {
    // A camera 80 mm deep along a random direction into the situs (-z), two tips inside half the stop cone.
    const Vector3 d = (Vector3(0, 0, -1) + 0.3 * rng.unitVector()).normalized();
    kinematics::Transform camera = kinematics::Transform::Identity();
    camera.linear() = kinematics::Quaternion::FromTwoVectors(Vector3::UnitX(), d).toRotationMatrix();
    camera.translation() = cam.port_mm + 80.0 * d;
    const double inside = 0.5 * (follow.halfFieldOfViewRad() - kinematics::deg2rad(program.camera.follow_margin_deg));
    std::vector<Vector3> tips;
    for (int k = 0; k < 2; ++k) {
      const Vector3 across = d.cross(rng.unitVector()).normalized();
      const double dist = rng.uniform(40.0, 90.0);
      tips.push_back(camera.translation() + dist * d + dist * std::tan(rng.uniform(0.0, inside)) * across);
    }
    for (int k = 0; k < 500; ++k) {
      std::vector<Vector3> trembling = tips;
      for (Vector3& p : trembling) p += 0.3 * std::sin(2.0 * kinematics::kPi * 10.0 * k / kRate) * Vector3::UnitY();
      const kinematics::Transform next = follow.step(camera, trembling, 1.0 / kRate);
      ASSERT_TRUE(next.matrix() == camera.matrix()) << "case " << c << " cycle " << k;
    }
  }
}

// The field of view is checked on load: only a camera (no wrist) has one, and it lies in (0, 180) deg.
TEST(CameraFollow, FieldOfViewIsCheckedOnLoad) {
  std::ifstream in(model::resolveModel("instruments", "endoscope"));
  const nlohmann::json endoscope = nlohmann::json::parse(in);
  const auto file = std::filesystem::temp_directory_path() / ("aramis_fov_" + std::to_string(::getpid()) + ".json");
  for (const double bad : {0.0, -10.0, 180.0, 200.0}) {
    nlohmann::json j = endoscope;
    j["field_of_view"] = bad;
    std::ofstream(file) << j.dump();
    try {
      (void)model::InstrumentDescription::load(file);
      ADD_FAILURE() << bad << " deg was accepted";
    } catch (const model::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("field_of_view"), std::string::npos) << e.what();
    }
  }
  std::ifstream win(model::resolveModel("instruments", "endowrist"));
  nlohmann::json wristed = nlohmann::json::parse(win);
  wristed["field_of_view"] = 70;
  std::ofstream(file) << wristed.dump();
  EXPECT_THROW((void)model::InstrumentDescription::load(file), model::ConfigError);
  EXPECT_THROW((void)cameraFieldOfViewDeg(file.string()), model::ConfigError);
  EXPECT_FALSE(cameraFieldOfViewDeg("endowrist").has_value());
  EXPECT_DOUBLE_EQ(cameraFieldOfViewDeg("endoscope").value(), endoscope.at("field_of_view").get<double>());
  std::filesystem::remove(file);
}

// Bad settings are refused: a margin and dead band that leave no room inside the view.
TEST(CameraFollow, RefusesAMarginWiderThanTheView) {
  CameraSettings s;
  s.follow_margin_deg = 20.0;
  s.follow_deadband_deg = 20.0;
  EXPECT_THROW(CameraFollow(s, Vector3::Zero(), 70.0, 5.0), std::invalid_argument);
}
