// The user's scene objects as collision obstacles, through the real main window under Xvfb (docs/gui.md
// "Scene browser"): the browser's pose editor moves and turns the inserted object's SoTransform and follows
// changes made elsewhere; each object becomes the oriented box around it (the corners computed here from the
// transform, independently of the tracker), groups compose their transforms; the collision-box view shows one
// box more per object as they are inserted, deleted and loaded; the key-frame checker refuses a segment through
// an inserted cube and accepts it once the editor moved the cube away.
#include <gtest/gtest.h>

#include <array>
#include <filesystem>
#include <limits>

#include <Inventor/Qt/SoQt.h>
#include <Inventor/SoDB.h>
#include <Inventor/SoPath.h>
#include <Inventor/actions/SoSearchAction.h>
#include <Inventor/nodes/SoCube.h>
#include <Inventor/nodes/SoSeparator.h>
#include <Inventor/nodes/SoTransform.h>
#include <Inventor/sensors/SoSensorManager.h>
#include <unistd.h>
#include <QApplication>
#include <QDoubleSpinBox>
#include <QTest>
#include <QTreeWidget>

#include "aramis/storage/store.hpp"
#include "main_window.hpp"
#include "panel_docking.hpp"
#include "panels/keyframe_editor.hpp"
#include "room_setup_model.hpp"
#include "scene_browser.hpp"
#include "so_console_views.hpp"
#include "test_support.hpp"
#include "transform_editor.hpp"

namespace aramis::gui {
namespace {

constexpr double kFloatTolMm = 1e-2;  // SoTransform and SoCube hold floats

std::unique_ptr<MainWindow> offlineWindow() {
  auto w = std::make_unique<MainWindow>(
      std::make_unique<OfflineSetUpModel>(aramis::model::SetUp::loadNamed("default"), loadConsole()));
  w->show();
  EXPECT_TRUE(QTest::qWaitForWindowExposed(w.get()));
  return w;
}

// Coin's sensors (the tracker's, the editor's) run from the delay queue: let them.
void runSensors() {
  QApplication::processEvents();
  SoDB::getSensorManager()->processDelayQueue(TRUE);
  QApplication::processEvents();
}

SoCube* cubeOf(SoNode* object) {
  SoSearchAction find;
  find.setType(SoCube::getClassTypeId());
  find.apply(object);
  return find.getPath() == nullptr ? nullptr : static_cast<SoCube*>(find.getPath()->getTail());
}

// R = Rz(yaw) Ry(pitch) Rx(roll), written here without the editor's code.
kinematics::Matrix3 rpy(double roll_deg, double pitch_deg, double yaw_deg) {
  const double d = kinematics::kPi / 180.0;
  return (Eigen::AngleAxisd(yaw_deg * d, kinematics::Vector3::UnitZ()) *
          Eigen::AngleAxisd(pitch_deg * d, kinematics::Vector3::UnitY()) *
          Eigen::AngleAxisd(roll_deg * d, kinematics::Vector3::UnitX()))
      .toRotationMatrix();
}

// The 8 corners of the box +-half placed by (r, t).
std::array<kinematics::Vector3, 8> corners(const kinematics::Matrix3& r, const kinematics::Vector3& t,
                                           const kinematics::Vector3& half) {
  std::array<kinematics::Vector3, 8> out;
  for (int k = 0; k < 8; ++k) {
    const kinematics::Vector3 s((k & 1) ? 1.0 : -1.0, (k & 2) ? 1.0 : -1.0, (k & 4) ? 1.0 : -1.0);
    out[static_cast<std::size_t>(k)] = t + r * s.cwiseProduct(half);
  }
  return out;
}

double farthestCorner(const collision::Obb& box, const std::array<kinematics::Vector3, 8>& reference) {
  double worst = 0.0;
  for (const kinematics::Vector3& c : box.corners()) {
    double best = std::numeric_limits<double>::infinity();
    for (const kinematics::Vector3& r : reference) best = std::min(best, (r - c).norm());
    worst = std::max(worst, best);
  }
  return worst;
}

const collision::SceneObject* objectNamed(const collision::SceneObjects& objects, SoNode* node) {
  for (const collision::SceneObject& o : objects.objects())
    if (o.name == node->getName().getString()) return &o;
  return nullptr;
}

void typeInto(QDoubleSpinBox* box, double value) {
  box->setFocus();
  box->setValue(value);  // what typing and Enter end in (keyboard tracking is off)
}

TEST(SceneObjects, TheEditorMovesAndTurnsTheCubeAndItsBoxFollows) {
  auto w = offlineWindow();
  SceneBrowser& browser = w->sceneBrowser();
  browser.selectNode(browser.editableRoot());
  auto* cube = static_cast<SoSeparator*>(browser.insertShape(SceneBrowser::Shape::Cube));
  TransformEditor& editor = *browser.transformEditor();
  ASSERT_EQ(editor.target(), cube->getChild(0)) << "the cube's own transform";
  test::Random rnd(41);
  for (int i = 0; i < 20; ++i) {
    const kinematics::Vector3 p(rnd.uniform(-800, 800), rnd.uniform(500, 1800), rnd.uniform(-800, 800));
    const kinematics::Vector3 a(rnd.uniform(-179, 179), rnd.uniform(-89, 89), rnd.uniform(-179, 179));
    for (int k = 0; k < 3; ++k) {
      typeInto(editor.field(static_cast<TransformEditor::Field>(TransformEditor::X + k)), p[k]);
      typeInto(editor.field(static_cast<TransformEditor::Field>(TransformEditor::Roll + k)), a[k]);
    }
    auto* transform = static_cast<SoTransform*>(cube->getChild(0));
    const SbVec3f t = transform->translation.getValue();
    EXPECT_LT((kinematics::Vector3(t[0], t[1], t[2]) - p).norm(), kFloatTolMm);
    const collision::SceneObject* object = objectNamed(w->sceneObjects(), cube);
    ASSERT_NE(object, nullptr);
    const double half = 0.5 * static_cast<double>(cubeOf(cube)->width.getValue());
    EXPECT_LT(farthestCorner(object->box, corners(rpy(a.x(), a.y(), a.z()), p, kinematics::Vector3::Constant(half))),
              kFloatTolMm)
        << "pose " << i;
  }
  // Changed elsewhere: the fields follow the transform.
  static_cast<SoTransform*>(cube->getChild(0))->translation.setValue(12.0f, 1234.0f, -56.0f);
  runSensors();
  EXPECT_NEAR(editor.field(TransformEditor::X)->value(), 12.0, 1e-3);
  EXPECT_NEAR(editor.field(TransformEditor::Y)->value(), 1234.0, 1e-3);
  EXPECT_NEAR(editor.field(TransformEditor::Z)->value(), -56.0, 1e-3);
  browser.selectNode(browser.editableRoot());
  EXPECT_EQ(editor.target(), nullptr);
  EXPECT_FALSE(editor.field(TransformEditor::X)->isEnabled());
}

TEST(SceneObjects, AGroupsTransformMovesEveryObjectInIt) {
  auto w = offlineWindow();
  SceneBrowser& browser = w->sceneBrowser();
  browser.selectNode(browser.editableRoot());
  SoNode* cube = browser.insertShape(SceneBrowser::Shape::Cube);
  browser.selectNode(browser.editableRoot());
  SoNode* sphere = browser.insertShape(SceneBrowser::Shape::Sphere);
  browser.selectNode(cube);
  browser.tree()->setCurrentItem(browser.itemOf(cube));
  browser.itemOf(sphere)->setSelected(true);
  SoNode* group = browser.groupSelected();
  ASSERT_NE(group, nullptr) << browser.message().toStdString();
  browser.selectNode(group);
  TransformEditor& editor = *browser.transformEditor();
  EXPECT_EQ(editor.target(), nullptr) << "a group gets its transform with its first pose edit";
  EXPECT_TRUE(editor.field(TransformEditor::X)->isEnabled());
  const kinematics::Vector3 gp(100, -200, 300), ga(30, -20, 75);
  editor.setPose(gp, ga);
  ASSERT_NE(editor.target(), nullptr);
  EXPECT_EQ(static_cast<SoGroup*>(group)->getChild(0), editor.target()) << "the group's first child";
  const collision::SceneObjects& objects = w->sceneObjects();
  ASSERT_EQ(objects.objects().size(), 2U) << "a group of objects is its objects";
  const kinematics::Matrix3 gr = rpy(ga.x(), ga.y(), ga.z());
  for (SoNode* node : {cube, sphere}) {
    auto* own = static_cast<SoTransform*>(static_cast<SoSeparator*>(node)->getChild(0));
    const SbVec3f t = own->translation.getValue();
    const kinematics::Vector3 centre =
        gp + gr * kinematics::Vector3(t[0], t[1], t[2]);  // its own transform only translates
    const collision::SceneObject* object = objectNamed(objects, node);
    ASSERT_NE(object, nullptr);
    // The cube's box is the cube, the sphere's the cube around it: both 100 mm wide.
    EXPECT_LT(farthestCorner(object->box, corners(gr, centre, kinematics::Vector3::Constant(50.0))), kFloatTolMm)
        << node->getName().getString();
  }
}

TEST(SceneObjects, TheCollisionBoxViewShowsEachObject) {
  auto w = offlineWindow();
  w->setCollisionBoxesVisible(true);
  w->updateGUI();
  const std::size_t before = w->collisionBoxes().boxCount();
  ASSERT_GT(before, 0U);
  SceneBrowser& browser = w->sceneBrowser();
  browser.selectNode(browser.editableRoot());
  SoNode* cube = browser.insertShape(SceneBrowser::Shape::Cube);
  // Through the tracker's node sensor: no explicit refresh.
  EXPECT_TRUE(QTest::qWaitFor([&] { return w->collisionBoxes().boxCount() == before + 1; }, 2000));
  browser.transformEditor()->setPose(kinematics::Vector3(0, 1500, 0), kinematics::Vector3(0, 0, 45));
  runSensors();
  w->updateGUI();
  EXPECT_EQ(w->collisionBoxes().boxCount(), before + 1);
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() / ("aramis_scene_objects_" + std::to_string(::getpid()) + ".iv");
  ASSERT_TRUE(browser.saveScene(QString::fromStdString(file.string())));
  browser.selectNode(cube);
  EXPECT_EQ(browser.deleteSelected(), 1);
  EXPECT_TRUE(QTest::qWaitFor([&] { return w->collisionBoxes().boxCount() == before; }, 2000)) << "deleted";
  ASSERT_TRUE(browser.loadScene(QString::fromStdString(file.string())));
  EXPECT_TRUE(QTest::qWaitFor([&] { return w->collisionBoxes().boxCount() == before + 1; }, 2000)) << "loaded";
  std::filesystem::remove(file);
  const collision::SceneObjects& objects = w->sceneObjects();
  ASSERT_EQ(objects.objects().size(), 1U);
  EXPECT_LT(farthestCorner(objects.objects().front().box, corners(rpy(0, 0, 45), kinematics::Vector3(0, 1500, 0),
                                                                  kinematics::Vector3::Constant(50.0))),
            kFloatTolMm)
      << "the loaded cube is where it was saved";
}

// Where the browser puts new objects nothing of the set-up at home is: inserting one never stops the robots.
TEST(SceneObjects, NewObjectsAppearClearOfTheArmsAtHome) {
  auto w = offlineWindow();
  SceneBrowser& browser = w->sceneBrowser();
  for (int i = 0; i < 5; ++i) {
    for (const SceneBrowser::Shape shape : {SceneBrowser::Shape::Cube, SceneBrowser::Shape::Sphere}) {
      browser.selectNode(browser.editableRoot());
      browser.insertShape(shape);
    }
  }
  ASSERT_EQ(w->sceneObjects().objects().size(), 10U);
  w->setCollisionBoxesVisible(true);
  w->updateGUI();
  EXPECT_FALSE(w->collisionReport().collision()) << w->collisionReport().pairs.size() << " colliding pairs";
}

TEST(SceneObjects, TheKeyFrameCheckerRefusesASegmentThroughACubeUntilItIsMovedAway) {
  auto w = offlineWindow();
  const std::filesystem::path db =
      std::filesystem::temp_directory_path() / ("aramis_scene_objects_" + std::to_string(::getpid()) + ".sqlite");
  std::filesystem::remove(db);
  const auto store = storage::openStore("sqlite:" + db.string());
  const PanelContext context = panelContext(*w, *store);
  KeyFrameEditor editor(context);
  const kinematics::Pose start = context.tipOf(1);
  editor.addKeyFrame(1, trajectory::KeyFrame{0.0, start, 0.0, {}});
  for (const model::Track& t : w->model().setup().tracks) editor.setIncluded(t.id, t.id == 1);
  // A 30 mm move of the tip that passes without the cube (the other arms rest at home: some directions meet them).
  kinematics::Pose end = start;
  bool passes = false;
  for (const kinematics::Vector3& d :
       {kinematics::Vector3(-30, 0, 0), kinematics::Vector3(0, 0, 30), kinematics::Vector3(0, 0, -30),
        kinematics::Vector3(0, -30, 0), kinematics::Vector3(30, 0, 0), kinematics::Vector3(0, 30, 0)}) {
    end.position_mm = start.position_mm + d;
    editor.addKeyFrame(1, trajectory::KeyFrame{4.0, end, 0.0, {}});  // replaces the one at 4 s
    if ((passes = editor.preview())) break;
  }
  ASSERT_TRUE(passes) << "no free 30 mm move without the cube: " << editor.message().toStdString();
  ASSERT_EQ(editor.plans().at(1).keyframes.size(), 2U);

  // An 8 mm cube half way along the tip's path (its instrument meets it), placed with the pose editor.
  SceneBrowser& browser = w->sceneBrowser();
  browser.selectNode(browser.editableRoot());
  SoNode* cube = browser.insertShape(SceneBrowser::Shape::Cube);
  SoCube* shape = cubeOf(cube);
  shape->width = shape->height = shape->depth = 8.0f;
  const kinematics::Vector3 middle = 0.5 * (start.position_mm + end.position_mm);
  browser.transformEditor()->setPose(middle, kinematics::Vector3::Zero());
  EXPECT_FALSE(editor.preview());
  ASSERT_TRUE(editor.lastCheck().has_value());
  bool through_cube = false;
  for (const trajectory::SegmentVerdict& v : editor.lastCheck()->segments)
    through_cube |= !v.collision_free && v.colliding_parts.find(cube->getName().getString()) != std::string::npos;
  EXPECT_TRUE(through_cube) << editor.message().toStdString();

  typeInto(browser.transformEditor()->field(TransformEditor::Y), middle.y() - 3000.0);  // below the floor
  EXPECT_TRUE(editor.preview()) << "moved away: " << editor.message().toStdString();
  std::filesystem::remove(db);
}

}  // namespace
}  // namespace aramis::gui

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  if (::testing::GTEST_FLAG(list_tests)) return RUN_ALL_TESTS();  // test discovery needs no display
  SoQt::init(argc, argv, "aramis_gui_scene_objects_tests", "AramisTest");
  const int rc = RUN_ALL_TESTS();
  SoQt::done();
  return rc;
}
