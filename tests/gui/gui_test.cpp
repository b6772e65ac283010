// QTest-driven tests of the application's windows under a real X server (Xvfb; label "gui"): the main
// window over the live simulated set-up and over the offline model, the device widgets, the scene browser,
// selection sync, collision boxes, stereo and the background worker. Screenshots of the windows are kept
// in the build folder (ARAMIS_GUI_ARTIFACTS) as test artifacts.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <utility>

#include <Inventor/Qt/SoQt.h>
#include <Inventor/Qt/viewers/SoQtExaminerViewer.h>
#include <Inventor/SbViewVolume.h>
#include <Inventor/SoPath.h>
#include <Inventor/SoPickedPoint.h>
#include <Inventor/actions/SoRayPickAction.h>
#include <Inventor/actions/SoSearchAction.h>
#include <Inventor/nodes/SoCamera.h>
#include <Inventor/nodes/SoCube.h>
#include <Inventor/nodes/SoSelection.h>
#include <Inventor/nodes/SoSeparator.h>
#include <Inventor/nodes/SoTransform.h>
#include <QAbstractSlider>
#include <QApplication>
#include <QCheckBox>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QMenu>
#include <QMenuBar>
#include <QProgressDialog>
#include <QPushButton>
#include <QSlider>
#include <QTest>
#include <QThread>
#include <QTimer>
#include <QToolBar>
#include <QTreeWidget>

#include "aramis/control/control_unit.hpp"
#include "aramis/model/config_error.hpp"
#include "aramis/model/phantom_description.hpp"
#include "aramis/view/so_robot_view.hpp"
#include "aramis/view/so_setup_view.hpp"
#include "background_task.hpp"
#include "device_widgets.hpp"
#include "main_window.hpp"
#include "robot_widget.hpp"
#include "room_setup_model.hpp"
#include "scene_browser.hpp"
#include "so_console_views.hpp"
#include "test_support.hpp"

namespace aramis::gui {
namespace {

const std::filesystem::path kArtifacts = ARAMIS_GUI_ARTIFACTS;

model::SetUp defaultSetup() { return model::SetUp::loadNamed("default"); }

std::unique_ptr<MainWindow> offlineWindow() {
  auto w = std::make_unique<MainWindow>(std::make_unique<OfflineSetUpModel>(defaultSetup(), loadConsole()));
  w->show();
  EXPECT_TRUE(QTest::qWaitForWindowExposed(w.get()));
  return w;
}

void keepScreenshot(MainWindow& w, const std::string& name) {
  w.updateGUI();
  QApplication::processEvents();
  const QImage picture = w.screenshot();
  ASSERT_FALSE(picture.isNull());
  std::filesystem::create_directories(kArtifacts);
  EXPECT_TRUE(picture.save(QString::fromStdString((kArtifacts / (name + ".png")).string()), "PNG"));
}

double maxAbsDeg(const kinematics::Joints& a, const kinematics::Joints& b) {
  return kinematics::rad2deg((a - b).cwiseAbs().maxCoeff());
}

// The rotation a robot view's link-1 transform holds, as a matrix, for comparing before and after.
SbMatrix linkMatrix(const view::SoRobotView& robot, int link) {
  SbMatrix m;
  SoTransform* t = robot.linkTransform(link);
  m.setTransform(t->translation.getValue(), t->rotation.getValue(), t->scaleFactor.getValue());
  return m;
}

// ---- the live simulated set-up ----------------------------------------------------------------------------

TEST(LiveSetup, JointSliderMovesTheSimulatedRobotAndItsView) {
  auto model = std::make_unique<RoomSetUpModel>(defaultSetup(), loadConsole());
  RoomSetUpModel& live = *model;
  MainWindow w(std::move(model));
  w.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&w));
  ASSERT_TRUE(live.servosOn());
  const int track = 1;
  QRobotWidget* robot = w.openRobotWidget(track);
  int asked = 0;
  robot->setConfirm([&](const QString&) { return ++asked > 1; });  // the first move is refused, then allowed
  EXPECT_FALSE(robot->realtimeBox()->isChecked()) << "real-time slider motion is off by default";

  const kinematics::Joints before = live.track(track).measured;
  // Joint 6 (the flange roll): it turns the instrument about its own axis, far from the other arms.
  constexpr int kJoint = 5;
  const SbMatrix view_before = linkMatrix(w.setupView().robot(track), kJoint + 1);
  QSlider* s = robot->slider(kJoint);
  s->setFocus();
  const auto key = s->maximum() - s->value() > 300 ? Qt::Key_PageUp : Qt::Key_PageDown;
  for (int i = 0; i < 2; ++i) QTest::keyClick(s, key);  // 2 x 10 deg
  const double target_rad = kinematics::deg2rad(static_cast<double>(s->value()) / QRobotWidget::kSliderStepsPerDeg);
  ASSERT_GT(std::abs(target_rad - before[kJoint]), kinematics::deg2rad(15.0));

  // Offline move: nothing happens until "Move" is confirmed.
  QTest::qWait(300);
  EXPECT_LT(maxAbsDeg(live.track(track).measured, before), 0.05);
  auto* move = robot->findChild<QPushButton*>("move");
  ASSERT_NE(move, nullptr);
  QTest::mouseClick(move, Qt::LeftButton);
  EXPECT_EQ(asked, 1);
  QTest::qWait(300);
  EXPECT_LT(maxAbsDeg(live.track(track).measured, before), 0.05) << "a refused move must not move the robot";
  QTest::mouseClick(move, Qt::LeftButton);
  EXPECT_EQ(asked, 2);
  EXPECT_TRUE(QTest::qWaitFor(
      [&] { return std::abs(live.track(track).measured[kJoint] - target_rad) < kinematics::deg2rad(0.05); }, 8000))
      << "joint 6 at " << kinematics::rad2deg(live.track(track).measured[kJoint]) << " deg, target "
      << kinematics::rad2deg(target_rad) << "; " << live.status();
  for (int j = 0; j < kJoint; ++j) EXPECT_NEAR(live.track(track).measured[j], before[j], kinematics::deg2rad(0.05));
  w.updateGUI();
  // The view follows the model: its joints are the measured ones and link 6's transform turned.
  EXPECT_LT(maxAbsDeg(w.setupView().robot(track).joints(), live.track(track).measured), 1e-9);
  EXPECT_FALSE(linkMatrix(w.setupView().robot(track), kJoint + 1).equals(view_before, 1e-4f));
  keepScreenshot(w, "gui_live_joint_moved");

  // Real-time mode: a slider change is commanded at once, without asking.
  robot->realtimeBox()->setChecked(true);
  QTest::keyClick(s, key == Qt::Key_PageUp ? Qt::Key_PageDown : Qt::Key_PageUp);
  const double rt_target = kinematics::deg2rad(static_cast<double>(s->value()) / QRobotWidget::kSliderStepsPerDeg);
  EXPECT_NE(rt_target, target_rad);
  EXPECT_TRUE(QTest::qWaitFor(
      [&] { return std::abs(live.track(track).measured[kJoint] - rt_target) < kinematics::deg2rad(0.05); }, 8000));
  EXPECT_EQ(asked, 2);
}

TEST(LiveSetup, ServosOffAndOnRestartsTheLinksWhereTheRobotsWere) {
  auto model = std::make_unique<RoomSetUpModel>(defaultSetup(), loadConsole());
  RoomSetUpModel& live = *model;
  MainWindow w(std::move(model));
  QRobotWidget* robot = w.openRobotWidget(2);
  robot->setConfirm([](const QString&) { return true; });
  robot->realtimeBox()->setChecked(true);
  QSlider* roll = robot->slider(5);  // joint 6: clear of the other arms
  roll->setValue(roll->value() + (roll->maximum() - roll->value() > 100 ? 80 : -80));
  const kinematics::Joints target = robot->sliderJoints();
  ASSERT_TRUE(QTest::qWaitFor([&] { return maxAbsDeg(live.track(2).measured, target) < 0.05; }, 8000));
  robot->servosBox()->setChecked(false);
  EXPECT_FALSE(live.servosOn());
  EXPECT_LT(maxAbsDeg(live.track(2).measured, target), 0.05);
  robot->servosBox()->setChecked(true);
  EXPECT_TRUE(live.servosOn());
  EXPECT_LT(maxAbsDeg(live.track(2).measured, target), 0.05) << "the restarted simulator starts where the robot was";
}

// Joint-1 postures of the right and left arms, turned towards each other from home, at which the set-up's
// collision model first reports a collision (the independent search the tests drive towards).
std::optional<std::pair<kinematics::Joints, kinematics::Joints>> meetingPostures(const model::SetUp& setup) {
  collision::SetUpCollisionModel model(setup);
  for (const double sign : {+1.0, -1.0}) {
    for (int k = 1; k <= 180; ++k) {
      collision::TrackJoints joints = model.homeJoints();
      joints[0].robot[0] += sign * kinematics::deg2rad(k);
      joints[1].robot[0] -= sign * kinematics::deg2rad(k);
      if (!setup.track(1).robot.chain.limits(0).contains(joints[0].robot[0]) ||
          !setup.track(2).robot.chain.limits(0).contains(joints[1].robot[0]))
        break;
      if (model.collides(joints)) return std::make_pair(joints[0].robot, joints[1].robot);
    }
  }
  return std::nullopt;
}

TEST(LiveSetup, TheToolbarEmergencyStopHaltsEveryRobotAtOnce) {
  auto model = std::make_unique<RoomSetUpModel>(defaultSetup(), loadConsole());
  RoomSetUpModel& live = *model;
  MainWindow w(std::move(model));
  w.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&w));
  ASSERT_NE(w.emergencyStopAction(), nullptr);
  auto* bar = w.findChild<QToolBar*>("estop-toolbar");
  ASSERT_NE(bar, nullptr);
  EXPECT_TRUE(bar->isVisible()) << "always at hand";
  ASSERT_TRUE(live.servosOn());
  kinematics::Joints q = live.setup().track(1).home;
  q[0] += 1.0;  // a long way (57 deg) at the joint's speed limit
  live.command(1, q);
  EXPECT_EQ(w.emergencyStopAction()->shortcut(), QKeySequence(QStringLiteral("Ctrl+Space")));
  QWidget* button = bar->widgetForAction(w.emergencyStopAction());
  ASSERT_NE(button, nullptr);
  QTest::mouseClick(button, Qt::LeftButton);  // the red button, as a user clicks it
  ASSERT_TRUE(live.controlUnit()->emergencyStopped());
  EXPECT_EQ(live.controlUnit()->stopReason(), "emergency stop (toolbar)");
  QTest::qWait(50);  // well past one robot-thread period
  const kinematics::Joints halted = live.track(1).measured;
  QTest::qWait(200);
  EXPECT_LT(maxAbsDeg(halted, live.track(1).measured), 1e-9) << "nothing moves after the stop";
  EXPECT_GT(maxAbsDeg(q, halted), 1.0) << "stopped short of the target";
  EXPECT_FALSE(live.servosOn());
}

TEST(LiveSetup, TheCollisionGateStopsTheRobotsAndServosOnRestartsThem) {
  auto model = std::make_unique<RoomSetUpModel>(defaultSetup(), loadConsole());
  RoomSetUpModel& live = *model;
  MainWindow w(std::move(model));
  QRobotWidget* robot = w.openRobotWidget(1);
  const auto meet = meetingPostures(live.setup());
  ASSERT_TRUE(meet.has_value()) << "the right and left arms never meet turning joint 1";
  live.command(1, meet->first);
  live.command(2, meet->second);
  EXPECT_TRUE(QTest::qWaitFor([&] { return !live.servosOn(); }, 10000)) << live.status();
  EXPECT_EQ(live.status().rfind("stopped: ", 0), 0u) << live.status();
  w.updateGUI();
  EXPECT_FALSE(robot->servosBox()->isChecked());
  // The robots stopped short of the collision: their measured joints are collision free.
  collision::SetUpCollisionModel reference(live.setup());
  collision::TrackJoints joints = reference.homeJoints();
  for (const int id : {1, 2, 3, 4}) joints[static_cast<std::size_t>(id - 1)].robot = live.track(id).measured;
  EXPECT_FALSE(reference.collides(joints));
  robot->servosBox()->setChecked(true);  // servos on: a new unit on the same controllers, which held
  EXPECT_TRUE(live.servosOn());
  EXPECT_EQ(live.status().rfind("streaming", 0), 0u) << live.status();
  // The controllers hold where they stopped, and there the arms are collision free too: the last command sent,
  // at most two controller cycles at full joint speed beyond the halted unit's last reading (the encoders report
  // a command one cycle later, and under load a reply comes a cycle late, after the halted unit stopped reading:
  // 1.7 cycles seen under ASan in CI), and nothing moves once the servos are on again.
  std::map<int, kinematics::Joints> held;
  collision::TrackJoints held_joints = joints;
  for (const int id : {1, 2}) {
    const model::Track& t = live.setup().track(id);
    held[id] = live.track(id).measured;
    held_joints[static_cast<std::size_t>(id - 1)].robot = held[id];
    for (int j = 0; j < kinematics::kRobotDof; ++j) {
      const double two_cycles = 2.0 * t.robot.chain.limits(j).max_speed_rad_s * t.robot.controller_cycle_s;
      EXPECT_LE(std::abs(held[id][j] - joints[static_cast<std::size_t>(id - 1)].robot[j]), two_cycles + 1e-9)
          << "track " << id << " joint " << j + 1;
    }
  }
  EXPECT_FALSE(reference.collides(held_joints)) << "where the controllers hold";
  QTest::qWait(200);
  for (const int id : {1, 2}) EXPECT_LT(maxAbsDeg(live.track(id).measured, held[id]), 1e-6) << "nothing jumps";
}

TEST(LiveSetup, PhantomWidgetShowsTheStylusAndSetsTheForce) {
  auto model = std::make_unique<RoomSetUpModel>(defaultSetup(), loadConsole());
  RoomSetUpModel& live = *model;
  MainWindow w(std::move(model));
  ASSERT_EQ(live.phantomCount(), 2u);
  QPhantomWidget* p = w.openPhantomWidget(0);
  ASSERT_TRUE(QTest::qWaitFor([&] { return live.phantom(0).stylus.frame > 10; }, 3000)) << "the PHANToM thread runs";
  p->refresh();
  const kinematics::Vector3 at = live.phantom(0).stylus.pose.translation();
  EXPECT_TRUE(p->poseText().contains(QString::number(at.x(), 'f', 1))) << p->poseText().toStdString();
  // The test force is bounded by the device's peak force (models/phantoms/premium15.json).
  const double peak = model::loadPhantomGeometry(model::resolveModel("phantoms", "premium15")).max_force_n;
  EXPECT_DOUBLE_EQ(p->findChild<QDoubleSpinBox*>("fx")->maximum(), peak);
  EXPECT_DOUBLE_EQ(live.phantom(0).peak_force_n, peak);
  p->findChild<QDoubleSpinBox*>("fx")->setValue(1.5);
  QTest::mouseClick(p->findChild<QPushButton*>("apply_force"), Qt::LeftButton);
  EXPECT_DOUBLE_EQ(live.phantom(0).force_N.x(), 1.5);
  // The stylus view follows the model: its transform holds the stylus pose in P, under the device's place.
  w.updateGUI();
  const SbVec3f drawn = w.phantomView(0).stylusTransform()->translation.getValue();
  const kinematics::Vector3 now = live.phantom(0).stylus.pose.translation();
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(static_cast<double>(drawn[k]), now[k], 1e-3);
}

// ---- widgets over the offline model -----------------------------------------------------------------------

TEST(RobotWidget, SlidersSpanTheJointLimitsOfTheRobotDescription) {
  OfflineSetUpModel model(defaultSetup(), loadConsole());
  test::Random random(10);
  for (const model::Track& t : model.setup().tracks) {
    QRobotWidget w(model, t.id);
    w.realtimeBox()->setChecked(true);
    for (int j = 0; j < kinematics::kRobotDof; ++j) {
      const kinematics::JointLimits& l = t.robot.chain.limits(j);
      EXPECT_NEAR(w.slider(j)->minimum() / QRobotWidget::kSliderStepsPerDeg, kinematics::rad2deg(l.min_rad), 0.1);
      EXPECT_NEAR(w.slider(j)->maximum() / QRobotWidget::kSliderStepsPerDeg, kinematics::rad2deg(l.max_rad), 0.1);
    }
    for (int k = 0; k < 20; ++k) {  // anything asked beyond the range stays within the limits
      const int j = static_cast<int>(random.uniform(0.0, kinematics::kRobotDof - 1e-9));
      w.slider(j)->setValue(static_cast<int>(random.uniform(-4000.0, 4000.0)));
      const kinematics::Joints q = model.track(t.id).measured;
      EXPECT_TRUE(t.robot.chain.limits(j).contains(q[j], 1e-9)) << "track " << t.id << " joint " << j + 1;
      EXPECT_NEAR(q[j], w.sliderJoints()[j], 1e-12);
    }
  }
}

TEST(RobotWidget, TipMovesInBasisAndToolFrameGoThroughTheArmIk) {
  OfflineSetUpModel model(defaultSetup(), loadConsole());
  test::Random random(11);
  for (const int track : {1, 2}) {
    const model::Track& t = model.setup().track(track);
    const kinematics::ArmKinematics arm = t.kinematics();
    // Into the situs first: the tip 60 mm beyond the port on the line to the situs centre.
    const kinematics::Vector3 dir = (model.setup().situs_center_mm - t.port_mm).normalized();
    const kinematics::Vector3 y = kinematics::Vector3::UnitY().cross(dir).normalized();
    kinematics::Matrix3 r;
    r << dir, y, dir.cross(y);
    const kinematics::ArmSolution in = arm.solve(kinematics::makeTransform(r, t.port_mm + 60.0 * dir), {t.home, {}});
    ASSERT_TRUE(in.ok) << in.message;
    model.command(track, in.joints.robot);
    hal::InstrumentServos servo{in.joints.instrument.roll_rad, in.joints.instrument.pitch_rad,
                                in.joints.instrument.yaw_rad, in.joints.instrument.yaw_rad};
    model.commandInstrument(track, servo);
    QRobotWidget w(model, track);
    int asked = 0;
    w.setConfirm([&](const QString&) { return ++asked > 0; });
    for (int k = 0; k < 6; ++k) {
      const bool tool = k % 2 == 1;
      const kinematics::Transform before =
          arm.tipPose({model.track(track).measured, armInstrumentJoints(model.track(track).instrument)});
      const kinematics::Vector3 d = 4.0 * random.unitVector();
      const kinematics::Transform delta = kinematics::translation(d);
      ASSERT_TRUE(w.moveTip(delta, tool)) << w.lastMessage().toStdString();
      const kinematics::Transform after =
          arm.tipPose({model.track(track).measured, armInstrumentJoints(model.track(track).instrument)});
      const kinematics::Vector3 expected =
          tool ? kinematics::Vector3(before * d) : kinematics::Vector3(before.translation() + d);
      EXPECT_LT((after.translation() - expected).norm(), 1e-3) << "track " << track << " move " << k;
      EXPECT_LT(kinematics::rotationAngle(after.linear(), before.linear()), 1e-6);
    }
    EXPECT_EQ(asked, 6) << "every Cartesian move is confirmed first";
  }
}

TEST(InstrumentWidget, SlidersCommandTheInstrumentWithinItsRanges) {
  OfflineSetUpModel model(defaultSetup(), loadConsole());
  QInstrumentWidget w(model, 1);
  const model::InstrumentDescription& d = model.setup().track(1).instrument;
  w.slider(QInstrumentWidget::kWrist)->setValue(w.slider(QInstrumentWidget::kWrist)->maximum() + 500);
  w.slider(QInstrumentWidget::kFinger1)->setValue(200);
  w.slider(QInstrumentWidget::kFinger2)->setValue(-150);
  w.slider(QInstrumentWidget::kShaftRoll)->setValue(300);
  const hal::InstrumentServos q = model.track(1).instrument;
  EXPECT_NEAR(q.wrist_rad, d.geometry.pitch.max_rad, kinematics::deg2rad(0.1));
  EXPECT_NEAR(q.finger1_rad, kinematics::deg2rad(20.0), 1e-9);
  EXPECT_NEAR(q.finger2_rad, kinematics::deg2rad(-15.0), 1e-9);
  EXPECT_NEAR(q.shaft_roll_rad, kinematics::deg2rad(30.0), 1e-9);
}

// ---- scene browser ----------------------------------------------------------------------------------------

// The structure below a node as text, from Coin's graph itself: type and name of every node, nested.
std::string signature(SoNode* node) {
  std::string s = std::string(node->getTypeId().getName().getString()) + ":" + node->getName().getString();
  if (node->isOfType(SoGroup::getClassTypeId())) {
    auto* g = static_cast<SoGroup*>(node);
    s += "(";
    for (int i = 0; i < g->getNumChildren(); ++i) s += (i ? "," : "") + signature(g->getChild(i));
    s += ")";
  }
  return s;
}

int countNodes(SoNode* node) {
  int n = 1;
  if (node->isOfType(SoGroup::getClassTypeId())) {
    auto* g = static_cast<SoGroup*>(node);
    for (int i = 0; i < g->getNumChildren(); ++i) n += countNodes(g->getChild(i));
  }
  return n;
}

int countItems(QTreeWidgetItem* item) {
  int n = 1;
  for (int i = 0; i < item->childCount(); ++i) n += countItems(item->child(i));
  return n;
}

TEST(SceneBrowser, InsertGroupMoveCopyPasteDeleteSaveLoadRoundTrip) {
  auto w = offlineWindow();
  SceneBrowser& b = w->sceneBrowser();
  SoSeparator* root = b.editableRoot();
  ASSERT_EQ(root->getNumChildren(), 0);
  b.selectNode(root);
  SoNode* cube = b.insertShape(SceneBrowser::Shape::Cube);
  b.selectNode(root);
  SoNode* sphere = b.insertShape(SceneBrowser::Shape::Sphere);
  b.selectNode(root);
  SoNode* cylinder = b.insertShape(SceneBrowser::Shape::Cylinder);
  b.selectNode(root);
  SoNode* cone = b.insertShape(SceneBrowser::Shape::Cone);
  ASSERT_EQ(root->getNumChildren(), 4);
  EXPECT_EQ(root->getChild(0), cube);
  EXPECT_EQ(root->getChild(3), cone);

  // Group the sphere and the cylinder (multi-selection in the tree).
  b.tree()->clearSelection();
  b.itemOf(sphere)->setSelected(true);
  b.itemOf(cylinder)->setSelected(true);
  SoNode* group = b.groupSelected();
  ASSERT_NE(group, nullptr);
  ASSERT_EQ(root->getNumChildren(), 3);
  EXPECT_EQ(root->getChild(1), group);
  ASSERT_TRUE(group->isOfType(SoGroup::getClassTypeId()));
  EXPECT_EQ(static_cast<SoGroup*>(group)->getNumChildren(), 2);

  // Move: the cone up before the group, then into the cube's place... and in and out of the group.
  b.selectNode(cone);
  EXPECT_EQ(b.moveSelected(-1), cone);
  EXPECT_EQ(root->findChild(cone), 1);
  EXPECT_EQ(b.moveSelected(-5), nullptr) << "no move past the start";
  b.selectNode(cone);
  EXPECT_EQ(b.moveSelected(+1), cone);
  EXPECT_EQ(b.indentSelected(), cone);  // into the group above it
  EXPECT_EQ(static_cast<SoGroup*>(group)->findChild(cone), 2);
  EXPECT_EQ(b.outdentSelected(), cone);
  EXPECT_EQ(root->findChild(cone), 2);
  EXPECT_EQ(b.indentSelected(), cone);

  // What a drag and drop does: the cone to the front of the group and back out; never into itself.
  auto* g = static_cast<SoGroup*>(group);
  EXPECT_EQ(b.moveNode(cone, g, 0), cone);
  EXPECT_EQ(g->getChild(0), cone);
  EXPECT_EQ(b.moveNode(group, g, 1), nullptr);
  EXPECT_EQ(b.moveNode(root->getChild(0), root, 0), root->getChild(0)) << "a move to its own place is a no-op";
  EXPECT_EQ(b.moveNode(cone, g, g->getNumChildren()), cone);
  EXPECT_EQ(g->findChild(cone), g->getNumChildren() - 1);
  EXPECT_EQ(b.moveNode(w->setupView().robot(1).root(), root, 0), nullptr) << "the set-up view is not editable";

  // Copy the group, paste it at the top level: a deep copy.
  b.selectNode(group);
  ASSERT_TRUE(b.copySelected());
  b.selectNode(root);
  SoNode* pasted = b.paste();
  ASSERT_NE(pasted, nullptr);
  EXPECT_NE(pasted, group);
  EXPECT_EQ(root->getNumChildren(), 3);
  EXPECT_EQ(countNodes(pasted), countNodes(group));

  // Delete the cube.
  b.selectNode(cube);
  EXPECT_EQ(b.deleteSelected(), 1);
  EXPECT_EQ(root->findChild(cube), -1);
  ASSERT_EQ(root->getNumChildren(), 2);

  // The tree mirrors the graph.
  EXPECT_EQ(countItems(b.itemOf(root)), countNodes(root));
  keepScreenshot(*w, "gui_scene_browser");

  // Save, clear, load: the same structure comes back.
  const std::string before = signature(root);
  const QString file = QString::fromStdString((kArtifacts / "gui_scene_roundtrip.iv").string());
  std::filesystem::create_directories(kArtifacts);
  ASSERT_TRUE(b.saveScene(file)) << b.message().toStdString();
  b.selectNode(root);
  b.tree()->selectAll();
  while (root->getNumChildren() > 0) root->removeChild(0);
  b.rebuild();
  ASSERT_TRUE(b.loadScene(file)) << b.message().toStdString();
  EXPECT_EQ(signature(root), before);
  EXPECT_EQ(countItems(b.itemOf(root)), countNodes(root));
  EXPECT_FALSE(b.loadScene(QString::fromStdString((kArtifacts / "no-such-scene.iv").string())));
}

TEST(SceneBrowser, ImportsOpenInventorAndVrmlFiles) {
  auto w = offlineWindow();
  SceneBrowser& b = w->sceneBrowser();
  std::filesystem::create_directories(kArtifacts);
  const auto iv = kArtifacts / "gui_import_box.iv";
  std::ofstream(iv) << "#Inventor V2.1 ascii\n\nSeparator { Translation { translation 0 1300 300 } Cube { width 42 "
                       "height 10 depth 10 } }\n";
  const auto wrl = kArtifacts / "gui_import_ball.wrl";
  std::ofstream(wrl)
      << "#VRML V2.0 utf8\nTransform { translation 200 1300 0 children [ Shape { geometry Sphere { radius 33 } } ] }\n";
  SoNode* a = b.importFile(QString::fromStdString(iv.string()));
  ASSERT_NE(a, nullptr) << b.message().toStdString();
  b.selectNode(b.editableRoot());  // else the file goes into the group just imported
  SoNode* c = b.importFile(QString::fromStdString(wrl.string()));
  ASSERT_NE(c, nullptr) << b.message().toStdString();
  SoSearchAction search;
  search.setType(SoCube::getClassTypeId());
  search.apply(a);
  ASSERT_NE(search.getPath(), nullptr);
  EXPECT_FLOAT_EQ(static_cast<SoCube*>(search.getPath()->getTail())->width.getValue(), 42.0f);
  EXPECT_EQ(b.editableRoot()->getNumChildren(), 2);
  const auto bad = kArtifacts / "gui_import_bad.iv";
  std::ofstream(bad) << "this is not a scene {";
  EXPECT_EQ(b.importFile(QString::fromStdString(bad.string())), nullptr);
  EXPECT_EQ(b.editableRoot()->getNumChildren(), 2);
}

TEST(SceneBrowser, SelectionInTheTreeAndInTheViewStayInSync) {
  auto w = offlineWindow();
  SceneBrowser& b = w->sceneBrowser();
  b.selectNode(b.editableRoot());
  SoNode* cube = b.insertShape(SceneBrowser::Shape::Cube);
  // Tree -> 3D view.
  b.selectNode(cube);
  SoSelection* sel = w->sceneRoot();
  ASSERT_EQ(sel->getNumSelected(), 1);
  EXPECT_EQ(sel->getPath(0)->getTail(), cube);
  b.tree()->clearSelection();
  EXPECT_EQ(sel->getNumSelected(), 0);

  // 3D view -> tree: a click on the cube in the viewer's pick mode. The cube goes between the camera and
  // the set-up first, so that nothing hides it.
  SoQtExaminerViewer& viewer = w->viewer();
  viewer.setViewing(FALSE);
  QWidget* gl = viewer.getGLWidget();
  SoCamera* camera = viewer.getCamera();
  SbVec3f ahead;
  camera->orientation.getValue().multVec(SbVec3f(0.0f, 0.0f, -1.0f), ahead);
  auto* place = static_cast<SoTransform*>(static_cast<SoSeparator*>(cube)->getChild(0));
  place->translation = camera->position.getValue() + ahead * (0.4f * camera->focalDistance.getValue());
  QApplication::processEvents();
  const SbVec2s size = viewer.getViewportRegion().getViewportSizePixels();
  const SbViewVolume volume = camera->getViewVolume(static_cast<float>(size[0]) / static_cast<float>(size[1]));
  SoSearchAction find;
  find.setNode(cube);
  find.apply(sel);
  ASSERT_NE(find.getPath(), nullptr);
  const SbVec3f centre = place->translation.getValue();
  SbVec3f screen;
  volume.projectToScreen(centre, screen);
  const QPoint at(static_cast<int>(screen[0] * static_cast<float>(gl->width())),
                  static_cast<int>((1.0f - screen[1]) * static_cast<float>(gl->height())));
  QTest::mouseClick(gl, Qt::LeftButton, Qt::NoModifier, at);
  EXPECT_TRUE(QTest::qWaitFor([&] { return !b.selectedNodes().empty() && b.selectedNodes().front() == cube; }, 2000))
      << "clicked at " << at.x() << "," << at.y() << " of " << gl->width() << "x" << gl->height();
  // A robot link picked in the tree selects it in the view.
  // A robot part picked in the tree is selected in the view, and its context menu offers its widgets.
  SoNode* link = w->setupView().robot(1).linkTransform(2);
  b.selectNode(link);
  ASSERT_EQ(sel->getNumSelected(), 1);
  EXPECT_EQ(sel->getPath(0)->getTail(), link);
  QMenu menu;
  b.fillContextMenu(menu);
  QStringList entries;
  for (QAction* a : menu.actions()) entries << a->text();
  EXPECT_TRUE(entries.contains("Robot 1...")) << entries.join(", ").toStdString();
  EXPECT_TRUE(entries.contains("Instrument 1...")) << entries.join(", ").toStdString();
  EXPECT_FALSE(entries.contains("Robot 2..."));
  keepScreenshot(*w, "gui_selection");
}

// The entries of the context menu that `open` pops up (QMenu::exec, which blocks): read from the active popup
// by a timer inside the menu's own event loop, then the menu is closed.
QStringList poppedUpMenu(const std::function<void()>& open) {
  QStringList entries;
  QTimer poll;
  poll.setInterval(20);
  QObject::connect(&poll, &QTimer::timeout, [&] {
    auto* menu = qobject_cast<QMenu*>(QApplication::activePopupWidget());
    if (menu == nullptr) return;
    for (QAction* a : menu->actions())
      if (!a->isSeparator()) entries << a->text();
    menu->close();
  });
  poll.start();
  open();
  poll.stop();
  return entries;
}

// A cube of the scene objects placed between the camera and the set-up, and where it is on the GL widget.
QPoint cubeInFrontOfTheCamera(MainWindow& w, SoNode* cube) {
  SoQtExaminerViewer& viewer = w.viewer();
  QWidget* gl = viewer.getGLWidget();
  SoCamera* camera = viewer.getCamera();
  SbVec3f ahead;
  camera->orientation.getValue().multVec(SbVec3f(0.0f, 0.0f, -1.0f), ahead);
  auto* place = static_cast<SoTransform*>(static_cast<SoSeparator*>(cube)->getChild(0));
  place->translation = camera->position.getValue() + ahead * (0.4f * camera->focalDistance.getValue());
  QApplication::processEvents();
  const SbVec2s size = viewer.getViewportRegion().getViewportSizePixels();
  const SbViewVolume volume = camera->getViewVolume(static_cast<float>(size[0]) / static_cast<float>(size[1]));
  SbVec3f screen;
  volume.projectToScreen(place->translation.getValue(), screen);
  return {static_cast<int>(screen[0] * static_cast<float>(gl->width())),
          static_cast<int>((1.0f - screen[1]) * static_cast<float>(gl->height()))};
}

// A pixel of the GL widget where a ray pick of the 3D view hits something below `part` (searched on a grid).
std::optional<QPoint> pixelShowing(MainWindow& w, SoNode* part) {
  SoQtExaminerViewer& viewer = w.viewer();
  QWidget* gl = viewer.getGLWidget();
  for (int y = gl->height() / 20; y < gl->height(); y += gl->height() / 20)
    for (int x = gl->width() / 20; x < gl->width(); x += gl->width() / 20) {
      SoRayPickAction pick(viewer.getViewportRegion());
      pick.setPoint(SbVec2s(static_cast<short>(x), static_cast<short>(gl->height() - 1 - y)));
      pick.apply(w.sceneRoot());
      const SoPickedPoint* hit = pick.getPickedPoint();
      if (hit != nullptr && hit->getPath()->containsNode(part)) return QPoint(x, y);
    }
  return std::nullopt;
}

// Picked in the 3D view (a real click in pick mode), the item's context menu (right button on the GL widget)
// is the one the tree shows for it.
TEST(SceneBrowser, ThePickedItemsContextMenuInTheViewIsTheTreesMenu) {
  auto w = offlineWindow();
  SceneBrowser& b = w->sceneBrowser();
  b.selectNode(b.editableRoot());
  SoNode* cube = b.insertShape(SceneBrowser::Shape::Cube);
  b.selectNode(b.editableRoot());
  b.insertShape(SceneBrowser::Shape::Sphere);  // selected now: the pick has to change the selection
  w->viewer().setViewing(FALSE);
  QWidget* gl = w->viewer().getGLWidget();
  const QPoint at = cubeInFrontOfTheCamera(*w, cube);
  QTest::mouseClick(gl, Qt::LeftButton, Qt::NoModifier, at);
  ASSERT_TRUE(QTest::qWaitFor([&] { return !b.selectedNodes().empty() && b.selectedNodes().front() == cube; }, 2000));
  // The right button on the view: the widget's context-menu event, as the window system sends it.
  const QStringList in_view = poppedUpMenu([&] {
    QContextMenuEvent event(QContextMenuEvent::Mouse, at, gl->mapToGlobal(at));
    QApplication::sendEvent(gl, &event);
  });
  const QRect rect = b.tree()->visualItemRect(b.itemOf(cube));
  const QStringList in_tree = poppedUpMenu([&] {
    QContextMenuEvent event(QContextMenuEvent::Mouse, rect.center(), b.tree()->viewport()->mapToGlobal(rect.center()));
    QApplication::sendEvent(b.tree()->viewport(), &event);
  });
  EXPECT_FALSE(in_view.isEmpty()) << "no context menu popped up over the view";
  EXPECT_EQ(in_view, in_tree) << in_view.join(", ").toStdString() << " | " << in_tree.join(", ").toStdString();
  EXPECT_TRUE(in_view.contains("Delete")) << in_view.join(", ").toStdString();
  EXPECT_EQ(b.selectedNodes().front(), cube) << "the menu did not change the selection";

  // A robot part picked by a click where the view shows robot 1: its menu in the view offers robot 1's
  // widgets, as the tree's does.
  SoNode* robot = w->setupView().robot(1).root();
  const std::optional<QPoint> on_robot = pixelShowing(*w, robot);
  ASSERT_TRUE(on_robot.has_value()) << "robot 1 is nowhere in the view";
  QTest::mouseClick(gl, Qt::LeftButton, Qt::NoModifier, *on_robot);
  ASSERT_TRUE(QTest::qWaitFor([&] { return !b.selectedNodes().empty() && b.selectedNodes().front() != cube; }, 2000));
  SoNode* part = b.selectedNodes().front();
  const QStringList robot_in_view = poppedUpMenu([&] {
    QContextMenuEvent event(QContextMenuEvent::Mouse, *on_robot, gl->mapToGlobal(*on_robot));
    QApplication::sendEvent(gl, &event);
  });
  const QRect part_rect = b.tree()->visualItemRect(b.itemOf(part));
  const QStringList robot_in_tree = poppedUpMenu([&] {
    QContextMenuEvent event(QContextMenuEvent::Mouse, part_rect.center(),
                            b.tree()->viewport()->mapToGlobal(part_rect.center()));
    QApplication::sendEvent(b.tree()->viewport(), &event);
  });
  EXPECT_EQ(robot_in_view, robot_in_tree) << robot_in_view.join(", ").toStdString();
  EXPECT_TRUE(robot_in_view.contains("Robot 1...")) << robot_in_view.join(", ").toStdString();
  EXPECT_FALSE(robot_in_view.contains("Robot 2..."));
  keepScreenshot(*w, "gui_view_context_menu");
}

// A real drag in the tree: press on the cube's item, move (Qt's drag starts, QDrag::exec), and inside Qt's drag
// loop (QBasicDrag filters the application's mouse events) move onto the group's item and release: the cube is
// reparented into the group in the Coin graph, and the tree is rebuilt to match. The mouse events are QTest's
// synthesized ones (sent through QApplication::notify, so the drag loop's filter sees them); the drop target is
// found by the xcb drag code on the real X windows of Xvfb.
TEST(SceneBrowser, ARealMouseDragInTheTreeReparentsTheItem) {
  auto w = offlineWindow();
  SceneBrowser& b = w->sceneBrowser();
  SoSeparator* root = b.editableRoot();
  b.selectNode(root);
  SoNode* cube = b.insertShape(SceneBrowser::Shape::Cube);
  b.selectNode(root);
  SoNode* sphere = b.insertShape(SceneBrowser::Shape::Sphere);
  b.selectNode(root);
  SoNode* cone = b.insertShape(SceneBrowser::Shape::Cone);
  b.tree()->clearSelection();
  b.itemOf(sphere)->setSelected(true);
  b.itemOf(cone)->setSelected(true);
  auto* group = static_cast<SoGroup*>(b.groupSelected());
  ASSERT_NE(group, nullptr);
  ASSERT_EQ(root->getNumChildren(), 2);
  b.tree()->collapseItem(b.itemOf(group));
  b.tree()->scrollToItem(b.itemOf(group));
  b.tree()->scrollToItem(b.itemOf(cube));
  QApplication::processEvents();
  QWidget* viewport = b.tree()->viewport();
  const QPoint from = b.tree()->visualItemRect(b.itemOf(cube)).center();
  const QPoint onto = b.tree()->visualItemRect(b.itemOf(group)).center();
  ASSERT_NE(from, onto);
  const auto send = [&](QEvent::Type type, const QPoint& pos, Qt::MouseButtons buttons) {
    QMouseEvent event(type, pos, viewport->mapToGlobal(pos), Qt::LeftButton, buttons, Qt::NoModifier);
    QApplication::instance()->notify(viewport, &event);
  };
  send(QEvent::MouseButtonPress, from, Qt::LeftButton);
  ASSERT_EQ(b.selectedNodes().front(), cube);
  bool in_drag_loop = false, drag_returned = false;
  QTimer::singleShot(100, [&] {  // runs inside QDrag::exec's loop: the move below has not returned yet
    in_drag_loop = !drag_returned;
    const QPoint step = (from + onto) / 2;
    send(QEvent::MouseMove, step, Qt::LeftButton);
    send(QEvent::MouseMove, onto, Qt::LeftButton);
    QTest::qWait(50);
    send(QEvent::MouseButtonRelease, onto, Qt::NoButton);
  });
  // Beyond the start distance: the first move puts the view into its dragging state, the next starts the drag
  // (QDrag::exec) and returns when it ended.
  const QPoint away = from + QPoint(0, 2 * QApplication::startDragDistance());
  send(QEvent::MouseMove, away, Qt::LeftButton);
  send(QEvent::MouseMove, away + QPoint(0, 2), Qt::LeftButton);
  drag_returned = true;
  QTest::qWait(200);
  EXPECT_TRUE(in_drag_loop) << "the drop was not made inside Qt's drag loop";
  ASSERT_EQ(root->getNumChildren(), 1) << b.message().toStdString();
  EXPECT_EQ(root->getChild(0), group);
  EXPECT_EQ(group->findChild(cube), group->getNumChildren() - 1) << "dropped onto the group: its last child";
  EXPECT_EQ(b.itemOf(cube)->parent(), b.itemOf(group)) << "the tree follows the graph";
  EXPECT_EQ(countItems(b.itemOf(root)), countNodes(root));
  keepScreenshot(*w, "gui_tree_drag");
}

// ---- collision boxes --------------------------------------------------------------------------------------

TEST(CollisionBoxes, HighlightWhenTwoArmsAreDrivenTogether) {
  auto w = offlineWindow();
  SetUpModel& model = w->model();
  w->setCollisionBoxesVisible(true);
  w->updateGUI();
  const SoCollisionBoxesView& view = w->collisionBoxes();
  ASSERT_GT(view.boxCount(), 0u);
  for (std::size_t i = 0; i < view.boxCount(); ++i) EXPECT_FALSE(view.highlighted(i)) << "nothing collides at home";

  // Drive the right and left arms towards each other with joint 1 (real-time sliders) until their boxes
  // meet, as an independent collision model of the set-up says.
  QRobotWidget* right = w->openRobotWidget(1);
  QRobotWidget* left = w->openRobotWidget(2);
  right->realtimeBox()->setChecked(true);
  left->realtimeBox()->setChecked(true);
  collision::SetUpCollisionModel reference(model.setup());
  bool met = false;
  for (int step = 0; step < 180 && !met; ++step) {
    for (QRobotWidget* r : {right, left}) {
      QSlider* s = r->slider(0);
      const int dir = r == right ? +1 : -1;
      s->setValue(s->value() + dir * 10);
      collision::TrackJoints joints = reference.homeJoints();
      for (const int id : {1, 2, 3, 4}) joints[static_cast<std::size_t>(id - 1)].robot = model.track(id).measured;
      if (reference.check(joints).collision()) {
        met = true;
        break;
      }
    }
  }
  if (!met) {  // the other way round
    for (QRobotWidget* r : {right, left})
      r->slider(0)->setValue(
          static_cast<int>(std::lround(kinematics::rad2deg(model.setup().track(r->trackId()).home[0]) * 10)));
    for (int step = 0; step < 180 && !met; ++step) {
      for (QRobotWidget* r : {right, left}) {
        QSlider* s = r->slider(0);
        s->setValue(s->value() + (r == right ? -10 : +10));
        collision::TrackJoints joints = reference.homeJoints();
        for (const int id : {1, 2, 3, 4}) joints[static_cast<std::size_t>(id - 1)].robot = model.track(id).measured;
        met = met || reference.check(joints).collision();
      }
    }
  }
  ASSERT_TRUE(met) << "the arms never met";
  w->updateGUI();
  collision::TrackJoints joints = reference.homeJoints();
  for (const int id : {1, 2, 3, 4}) joints[static_cast<std::size_t>(id - 1)].robot = model.track(id).measured;
  const collision::CollisionReport expected = reference.check(joints);
  ASSERT_TRUE(w->collisionReport().collision());
  std::set<int> highlighted_tracks;
  std::size_t highlighted = 0;
  const auto& boxes = reference.worldBoxes();
  ASSERT_EQ(view.boxCount(), boxes.size());
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    EXPECT_EQ(view.highlighted(i), boxes[i].colliding) << reference.partName(boxes[i].part);
    if (view.highlighted(i)) {
      ++highlighted;
      highlighted_tracks.insert(boxes[i].part.track);
    }
  }
  EXPECT_GT(highlighted, 0u);
  for (const collision::PartPair& p : expected.pairs) {
    EXPECT_TRUE(highlighted_tracks.count(p.a.track));
    EXPECT_TRUE(highlighted_tracks.count(p.b.track));
  }
  keepScreenshot(*w, "gui_collision_boxes");
  w->setCollisionBoxesVisible(false);
  EXPECT_FALSE(view.visible());
}

// ---- stereo -----------------------------------------------------------------------------------------------

TEST(Stereo, ModesAreSetOnTheViewer) {
  auto w = offlineWindow();
  EXPECT_EQ(w->stereo(), StereoMode::Off);
  ASSERT_TRUE(w->setStereo(StereoMode::Anaglyph));
  EXPECT_EQ(w->viewer().getStereoType(), SoQtViewer::STEREO_ANAGLYPH);
  EXPECT_EQ(w->stereo(), StereoMode::Anaglyph);
  keepScreenshot(*w, "gui_stereo_anaglyph");
  for (const StereoMode m : {StereoMode::InterleavedRows, StereoMode::InterleavedColumns, StereoMode::QuadBuffer}) {
    const bool ok = w->setStereo(m);
    // Quad-buffer needs a stereo visual (none under Xvfb): then stereo is off, never half set.
    EXPECT_EQ(w->stereo(), ok ? m : StereoMode::Off);
    if (!ok) {
      EXPECT_EQ(w->viewer().getStereoType(), SoQtViewer::STEREO_NONE);
    }
  }
  EXPECT_TRUE(w->setStereo(StereoMode::Off));
  EXPECT_EQ(w->viewer().getStereoType(), SoQtViewer::STEREO_NONE);
  EXPECT_THROW(parseStereoMode("3d"), UsageError);
  for (const StereoMode m : {StereoMode::Off, StereoMode::Anaglyph, StereoMode::QuadBuffer, StereoMode::InterleavedRows,
                             StereoMode::InterleavedColumns})
    EXPECT_EQ(parseStereoMode(toString(m)), m);
}

// ---- panels API -------------------------------------------------------------------------------------------

TEST(MainWindowApi, PanelsDockAndReachTheOverlayAndTheJointState) {
  auto w = offlineWindow();
  auto* panel = new QLabel("a panel");
  QDockWidget* dock = w->addPanel("Test panel", panel, Qt::BottomDockWidgetArea);
  ASSERT_NE(dock, nullptr);
  EXPECT_EQ(dock->widget(), panel);
  EXPECT_EQ(w->dockWidgetArea(dock), Qt::BottomDockWidgetArea);
  SoSearchAction search;
  search.setNode(w->overlayRoot());
  search.apply(w->sceneRoot());
  EXPECT_NE(search.getPath(), nullptr) << "the overlay is part of the 3D scene";
  for (const model::Track& t : w->model().setup().tracks) EXPECT_LT(maxAbsDeg(w->trackJoints(t.id), t.home), 1e-12);
  EXPECT_THROW(w->trackJoints(9), std::exception);
  keepScreenshot(*w, "gui_offline_home");
}

// ---- background work --------------------------------------------------------------------------------------

TEST(BackgroundTask, RunsOffTheGuiThreadWithProgressCancelAndErrors) {
  QWidget parent;
  const auto gui_thread = std::this_thread::get_id();
  std::atomic<bool> off_gui{false};
  QString error;
  auto outcome = BackgroundTask::run(
      &parent, "work",
      [&](TaskProgress& p) {
        off_gui.store(std::this_thread::get_id() != gui_thread);
        for (int i = 1; i <= 20; ++i) {
          std::this_thread::sleep_for(std::chrono::milliseconds(5));
          p.setFraction(i / 20.0);
        }
      },
      &error);
  EXPECT_EQ(outcome, BackgroundTask::Outcome::Finished);
  EXPECT_TRUE(off_gui.load());

  BackgroundTask task(&parent, "cancel me", [](TaskProgress& p) {
    while (!p.cancelled()) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  });
  bool done = false;
  QObject::connect(&task, &BackgroundTask::finished, [&](BackgroundTask::Outcome) { done = true; });
  task.start();
  EXPECT_TRUE(task.running());
  ASSERT_NE(task.dialog(), nullptr);
  auto* cancel = task.dialog()->findChild<QPushButton*>();
  ASSERT_NE(cancel, nullptr);
  QTimer::singleShot(100, cancel, [cancel] { QTest::mouseClick(cancel, Qt::LeftButton); });  // the dialog's Cancel
  EXPECT_TRUE(QTest::qWaitFor([&] { return done; }, 5000));
  EXPECT_EQ(task.outcome(), BackgroundTask::Outcome::Cancelled);
  EXPECT_FALSE(task.running());

  outcome = BackgroundTask::run(
      &parent, "fails", [](TaskProgress&) { throw std::runtime_error("no data"); }, &error);
  EXPECT_EQ(outcome, BackgroundTask::Outcome::Failed);
  EXPECT_EQ(error, "no data");

  TaskProgress p;
  test::Random random(12);
  for (int i = 0; i < 50; ++i) {
    const double f = random.uniform(-1.0, 2.0);
    p.setFraction(f);
    EXPECT_NEAR(p.fraction(), std::clamp(f, 0.0, 1.0), 1.0 / TaskProgress::kSteps);
  }
}

// Cancel really stops the worker (its counter stands still once finished() came), and progress reaches the
// GUI thread through progressed(), emitted there.
TEST(BackgroundTask, CancelStopsTheWorkerAndProgressArrivesOnTheGuiThread) {
  QWidget parent;
  std::atomic<long> steps{0};
  BackgroundTask task(&parent, "endless", [&steps](TaskProgress& p) {
    for (long i = 1; !p.cancelled(); ++i) {
      steps.store(i, std::memory_order_relaxed);
      p.setFraction(static_cast<double>(i % 1000) / 1000.0);
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  });
  task.setDialogShown(false);
  std::vector<bool> on_gui_thread;
  std::vector<double> fractions;
  QObject::connect(&task, &BackgroundTask::progressed, [&](double f) {
    on_gui_thread.push_back(QThread::currentThread() == QApplication::instance()->thread());
    fractions.push_back(f);
  });
  bool done = false;
  long steps_at_finish = -1;
  QObject::connect(&task, &BackgroundTask::finished, [&](BackgroundTask::Outcome) {
    done = true;
    steps_at_finish = steps.load(std::memory_order_relaxed);
  });
  task.start();
  EXPECT_EQ(task.dialog(), nullptr);
  ASSERT_TRUE(QTest::qWaitFor([&] { return on_gui_thread.size() >= 3; }, 10000));
  EXPECT_FALSE(done);
  task.cancel();
  ASSERT_TRUE(QTest::qWaitFor([&] { return done; }, 10000));
  EXPECT_EQ(task.outcome(), BackgroundTask::Outcome::Cancelled);
  EXPECT_FALSE(task.running());
  QTest::qWait(100);
  EXPECT_EQ(steps.load(), steps_at_finish) << "the worker went on after finished()";
  EXPECT_GT(steps_at_finish, 0);
  for (bool b : on_gui_thread) EXPECT_TRUE(b);
  for (double f : fractions) EXPECT_TRUE(f >= 0.0 && f <= 1.0);
}

}  // namespace
}  // namespace aramis::gui

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  if (::testing::GTEST_FLAG(list_tests)) return RUN_ALL_TESTS();  // test discovery needs no display
  SoQt::init(argc, argv, "aramis_gui_tests", "AramisTest");
  const int rc = RUN_ALL_TESTS();
  SoQt::done();
  return rc;
}
