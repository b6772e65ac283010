// Headless tests of the Coin3D views (no window, no GL context: SoDB::init only).
// The views must draw the kinematic model: the SoTransform of a robot's last link
// frame is the flange pose of forward kinematics in the basis frame.
#include <Inventor/SbViewportRegion.h>
#include <Inventor/SoDB.h>
#include <Inventor/actions/SoGetMatrixAction.h>
#include <Inventor/actions/SoSearchAction.h>
#include <Inventor/nodes/SoCube.h>
#include <Inventor/nodes/SoSeparator.h>
#include <Inventor/nodes/SoSphere.h>
#include <Inventor/nodes/SoTransform.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "aramis/kinematics/arm_kinematics.hpp"
#include "aramis/model/setup.hpp"
#include "aramis/view/coin_conversions.hpp"
#include "aramis/view/so_setup_view.hpp"

namespace aramis::view {
namespace {

// Position tolerance in float precision at gantry distances (about 2.5 m from the basis origin).
constexpr double kToleranceMm = 1e-3;
constexpr double kToleranceRad = 1e-5;

class ViewTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { SoDB::init(); }
};

// The matrix a path's nodes accumulate, as Coin's actions see it (basis_T_node).
kinematics::Transform accumulated(SoNode* root, const std::string& name) {
  SoSearchAction search;
  search.setName(SbName(name.c_str()));
  search.setInterest(SoSearchAction::FIRST);
  search.apply(root);
  SoPath* path = search.getPath();
  if (path == nullptr) throw std::runtime_error("no node named " + name);
  SoGetMatrixAction get_matrix(SbViewportRegion(640, 480));
  get_matrix.apply(path);
  return toTransform(get_matrix.getMatrix());
}

kinematics::Transform nodeTransform(const SoTransform& node) {
  SbMatrix m;
  m.setTransform(node.translation.getValue(), node.rotation.getValue(), node.scaleFactor.getValue(),
                 node.scaleOrientation.getValue(), node.center.getValue());
  return toTransform(m);
}

void expectPoseNear(const kinematics::Transform& actual, const kinematics::Transform& expected,
                    const std::string& what) {
  const kinematics::PoseError e = kinematics::poseError(actual, expected);
  EXPECT_LT(e.position_mm, kToleranceMm) << what;
  EXPECT_LT(e.orientation_rad, kToleranceRad) << what;
}

TEST_F(ViewTest, SbMatrixIsTheTransposeOfTheEigenMatrix) {
  const kinematics::Transform t = kinematics::makeTransform(kinematics::rotZ(0.3) * kinematics::rotX(-1.1),
                                                            kinematics::Vector3(120.0, -40.0, 2100.0));
  const SbMatrix m = toSbMatrix(t);
  EXPECT_FLOAT_EQ(m[3][0], 120.0f);  // translation in row 3 (row-vector convention)
  EXPECT_FLOAT_EQ(m[3][2], 2100.0f);
  EXPECT_FLOAT_EQ(m[0][3], 0.0f);
  const kinematics::Vector3 p(10.0, 20.0, -30.0);
  SbVec3f coin;
  m.multVecMatrix(toSbVec3f(p), coin);
  EXPECT_LT((toVector3(coin) - t * p).norm(), 1e-3);
  expectPoseNear(toTransform(m), t, "round trip");
}

TEST_F(ViewTest, ParsesSetupColours) {
  const SbColor c = parseColor("#8090a0");
  EXPECT_FLOAT_EQ(c[0], 128.0f / 255.0f);
  EXPECT_FLOAT_EQ(c[2], 160.0f / 255.0f);
  EXPECT_THROW(parseColor("8090a0"), std::invalid_argument);
  EXPECT_THROW(parseColor("#80g0a0"), std::invalid_argument);
}

TEST_F(ViewTest, LastLinkTransformFollowsTheFlangeOfForwardKinematics) {
  const aramis::model::SetUp setup = aramis::model::SetUp::loadNamed("default");
  ASSERT_FALSE(setup.tracks.empty());
  SoSetupView view(setup);
  for (const model::Track& track : setup.tracks) {
    const std::string flange = "track" + std::to_string(track.id) + "_link6";
    const kinematics::Transform basis_T_robot = track.mounting.basisTRobot();
    SoTransform* last_link = view.robot(track.id).linkTransform(kinematics::kRobotDof);

    // Built at home.
    const kinematics::Transform home_flange = basis_T_robot * track.robot.chain.forward(track.home);
    expectPoseNear(nodeTransform(*last_link), home_flange, flange + " at home");

    // Moved: the node follows, both as a field value and as Coin's accumulated matrix.
    kinematics::Joints q = track.home;
    q += kinematics::Joints(0.2, -0.15, 0.1, 0.4, -0.3, 0.7);
    ASSERT_TRUE(track.robot.chain.withinLimits(q));
    view.setJoints(track.id, q);
    const kinematics::Transform moved_flange = basis_T_robot * track.robot.chain.forward(q);
    ASSERT_GT(kinematics::poseError(moved_flange, home_flange).position_mm, 10.0);
    expectPoseNear(nodeTransform(*last_link), moved_flange, flange + " moved");
    expectPoseNear(accumulated(view.root(), flange), moved_flange, flange + " in the scene graph");
    expectPoseNear(toTransform(toSbMatrix(moved_flange)), moved_flange, "conversion");

    // Every link frame, not only the last.
    const auto links = track.robot.chain.linkFrames(q);
    for (int i = 0; i <= kinematics::kRobotDof; ++i) {
      expectPoseNear(nodeTransform(*view.robot(track.id).linkTransform(i)),
                     basis_T_robot * links[static_cast<std::size_t>(i)], flange + " link " + std::to_string(i));
    }
  }
}

TEST_F(ViewTest, SceneHasTheSetupBoxesAndOnePortPerTrack) {
  const aramis::model::SetUp setup = aramis::model::SetUp::loadNamed("default");
  SoSetupView view(setup);
  SoSearchAction search;
  search.setName(SbName("ports"));
  search.apply(view.root());
  ASSERT_NE(search.getPath(), nullptr);
  auto* ports = dynamic_cast<SoSeparator*>(search.getPath()->getTail());
  ASSERT_NE(ports, nullptr);
  SoSearchAction spheres;
  spheres.setType(SoSphere::getClassTypeId());
  spheres.setInterest(SoSearchAction::ALL);
  spheres.apply(ports);
  EXPECT_EQ(spheres.getPaths().getLength(), static_cast<int>(setup.tracks.size()));

  SoSearchAction cubes;
  cubes.setType(SoCube::getClassTypeId());
  cubes.setInterest(SoSearchAction::ALL);
  SoSearchAction scene;
  scene.setName(SbName("scene"));
  scene.apply(view.root());
  ASSERT_NE(scene.getPath(), nullptr);
  cubes.apply(scene.getPath()->getTail());
  EXPECT_EQ(cubes.getPaths().getLength(), static_cast<int>(setup.scene.size()) + 1);  // + the floor
  EXPECT_THROW(view.robot(99), std::out_of_range);
}

// The drawn instrument is the instrument model: with the joints of a solution of
// the arm kinematics for a tip at the situs, the shaft drawn from the flange ends
// in the wrist point L of the trocar solution and passes through the port.
TEST_F(ViewTest, DrawnShaftPassesThroughThePortAndEndsInTheWrist) {
  const aramis::model::SetUp setup = aramis::model::SetUp::loadNamed("default");
  SoSetupView view(setup);
  for (const model::Track& track : setup.tracks) {
    const kinematics::Vector3 tip = setup.situs_center_mm;
    const kinematics::Vector3 x = (tip - track.port_mm).normalized();  // jaws along the port-to-tip line
    const kinematics::Vector3 y = x.unitOrthogonal();
    kinematics::Matrix3 basis_R_tip;
    basis_R_tip << x, y, x.cross(y);
    kinematics::ArmJoints current;
    current.robot = track.home;
    const kinematics::ArmSolution solution =
        track.kinematics().solve(kinematics::makeTransform(basis_R_tip, tip), current);
    ASSERT_TRUE(solution.ok) << track.name << ": " << solution.message;
    view.setJoints(track.id, solution.joints.robot);

    SoSearchAction search;
    search.setName(SbName("wrist"));
    search.apply(view.robot(track.id).root());
    ASSERT_NE(search.getPath(), nullptr);
    SoPath* to_wrist = search.getPath()->copy();
    to_wrist->ref();
    to_wrist->append(0);  // the wrist sphere's SoTransform
    SoGetMatrixAction get_matrix(SbViewportRegion(640, 480));
    get_matrix.apply(to_wrist);
    to_wrist->unref();
    const kinematics::Vector3 drawn_wrist = toTransform(get_matrix.getMatrix()).translation();
    EXPECT_LT((drawn_wrist - solution.trocar.wrist_point_mm).norm(), kToleranceMm) << track.name;

    const kinematics::Vector3 flange = solution.basis_T_flange.translation();
    const kinematics::Vector3 shaft = (drawn_wrist - flange).normalized();
    const kinematics::Vector3 to_port = track.port_mm - flange;
    EXPECT_LT((to_port - to_port.dot(shaft) * shaft).norm(), kToleranceMm) << track.name << ": port off the shaft";
  }
}

// The world frame of a named separator's first child (its placing transform) under the track's robot view.
kinematics::Transform placedFrame(SoNode* root, const char* name) {
  SoSearchAction search;
  search.setName(SbName(name));
  search.apply(root);
  if (search.getPath() == nullptr) throw std::runtime_error(std::string("no node named ") + name);
  SoPath* path = search.getPath()->copy();
  path->ref();
  path->append(0);
  SoGetMatrixAction get_matrix(SbViewportRegion(640, 480));
  get_matrix.apply(path);
  path->unref();
  return toTransform(get_matrix.getMatrix());
}

TEST_F(ViewTest, DrawnInstrumentFollowsItsJointsAsTheKinematicsHasThem) {
  // Random robot and instrument joints: the drawn wrist joint L and jaw frame V are the frames of the arm's
  // kinematics (tipPose / instrumentFrames) for the same joints, the wrist link's length apart.
  const aramis::model::SetUp setup = aramis::model::SetUp::loadNamed("default");
  SoSetupView view(setup);
  std::srand(20261224);
  const auto uniform = [](double lo, double hi) {
    return lo + (hi - lo) * std::rand() / static_cast<double>(RAND_MAX);
  };
  for (int trial = 0; trial < 40; ++trial) {
    const model::Track& track = setup.tracks[static_cast<std::size_t>(trial) % setup.tracks.size()];
    kinematics::ArmJoints q;
    q.robot = track.home;
    for (int j = 0; j < kinematics::kRobotDof; ++j) q.robot[j] += kinematics::deg2rad(uniform(-20.0, 20.0));
    q.instrument.roll_rad = kinematics::deg2rad(uniform(-170.0, 170.0));
    q.instrument.pitch_rad = kinematics::deg2rad(uniform(-60.0, 60.0));
    q.instrument.yaw_rad = kinematics::deg2rad(uniform(-60.0, 60.0));
    const double opening = kinematics::deg2rad(uniform(0.0, 50.0));
    view.setJoints(track.id, q.robot);
    view.setInstrumentJoints(track.id, q.instrument, opening);
    const kinematics::ArmKinematics arm = track.kinematics();
    SoNode* root = view.robot(track.id).root();
    if (!track.instrument.has_wrist) {  // the endoscope: its tip is the shaft's end
      EXPECT_LT((placedFrame(root, "wrist").translation() - arm.tipPose(q).translation()).norm(), kToleranceMm);
      continue;
    }
    expectPoseNear(placedFrame(root, "jaws"), arm.tipPose(q), track.name + " jaw frame V");
    const kinematics::Vector3 drawn_l = placedFrame(root, "wrist").translation();
    const kinematics::Vector3 tip = arm.tipPose(q).translation();
    EXPECT_NEAR((tip - drawn_l).norm(), track.instrument.geometry.wrist_length_mm, kToleranceMm) << track.name;
    const kinematics::InstrumentJoints& shown = view.instrument(track.id).joints();
    EXPECT_EQ(shown.yaw_rad, q.instrument.yaw_rad);
  }
}

}  // namespace
}  // namespace aramis::view
