// "Applying a learned skill with its preview" (SkillApplyPanel, fig. 3.27) in a real main window under Xvfb:
// a knot skill learnt from a synthesized demonstration (tests/support/apply_support.hpp) applied in the
// demonstration's scene through the panel's button, checked against the criteria of docs/skill.md "What a correct
// instantiation shows" computed independently of the instantiation code (expectCorrect); the overlay holds the
// instantiated paths, the preview moves the robots of the 3D view so that their tips (forward kinematics of the shown
// joints) lie on the paths; a scene with an obstacle on a learned goal is refused with the instantiator's reason;
// cancel stops the instantiation between its virtual-obstacle maps; the scene from the set-up takes the tips of the
// view and the scene objects as obstacles; a scene browser's cube put on a learned goal with the pose editor refuses
// the skill. Screenshots: gui_skill_apply*.png in the build folder.
#include <gtest/gtest.h>

#include <Inventor/Qt/SoQt.h>
#include <Inventor/SoPath.h>
#include <Inventor/actions/SoSearchAction.h>
#include <Inventor/nodes/SoCube.h>
#include <Inventor/nodes/SoSeparator.h>
#include <Inventor/nodes/SoTransform.h>

#include <QApplication>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QPushButton>
#include <QTableWidget>
#include <QTest>

#include "apply_support.hpp"
#include "aramis/control/control_unit.hpp"
#include "aramis/view/so_robot_view.hpp"
#include "aramis/view/so_setup_view.hpp"
#include "main_window.hpp"
#include "panel_docking.hpp"
#include "panels/skill_apply_panel.hpp"
#include "room_setup_model.hpp"
#include "scene_browser.hpp"
#include "test_support.hpp"
#include "transform_editor.hpp"

namespace aramis::gui {
namespace {

namespace at = aramis::skill::apply_test;
const std::filesystem::path kArtifacts = ARAMIS_GUI_ARTIFACTS;

class SkillApplyPanelTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::filesystem::path(at::tempDir("gui"));
    learned_ = new at::LearnedSkill(at::learnKnot(*dir_, 1));
  }
  static void TearDownTestSuite() {
    std::filesystem::remove_all(*dir_);
    delete learned_;
    delete dir_;
  }

  void SetUp() override {
    store_ = storage::openStore(learned_->db_url);
    window_ = std::make_unique<MainWindow>(
        std::make_unique<OfflineSetUpModel>(aramis::model::SetUp::loadNamed("default"), loadConsole()));
    window_->resize(1400, 900);
    window_->show();
    ASSERT_TRUE(QTest::qWaitForWindowExposed(window_.get()));
    PanelContext context = panelContext(*window_, *store_);
    const auto show = context.show_joints;
    context.show_joints = [this, show](int track, const kinematics::ArmJoints& joints) {
      show(track, joints);
      ++show_calls_;
    };
    panel_ = new SkillApplyPanel(context);
    QDockWidget* dock = window_->addPanel("Apply skill", panel_, Qt::RightDockWidgetArea);
    dock->show();
    QApplication::processEvents();
  }
  void TearDown() override {
    window_.reset();
    store_.reset();
  }

  std::string sceneFile(const at::SceneSpec& spec, const std::string& name) const {
    return at::writeScene(*dir_ / (name + ".json"), spec);
  }
  // Clicks Apply and waits for the worker; the GUI thread stays live meanwhile.
  void applyThroughTheButton() {
    QPushButton* button = panel_->findChild<QPushButton*>("apply_skill");
    ASSERT_NE(button, nullptr);
    QTest::mouseClick(button, Qt::LeftButton);
    ASSERT_TRUE(panel_->applying()) << panel_->message().toStdString();
    EXPECT_FALSE(button->isEnabled());
    EXPECT_TRUE(QTest::qWaitFor([&] { return !panel_->applying(); }, 120000));
  }
  void keepScreenshot(const std::string& name) {
    window_->updateGUI();
    QApplication::processEvents();
    const QImage picture = window_->screenshot();
    ASSERT_FALSE(picture.isNull());
    std::filesystem::create_directories(kArtifacts);
    EXPECT_TRUE(picture.save(QString::fromStdString((kArtifacts / (name + ".png")).string()), "PNG"));
  }

  static std::filesystem::path* dir_;
  static at::LearnedSkill* learned_;
  std::unique_ptr<storage::Store> store_;
  std::unique_ptr<MainWindow> window_;
  SkillApplyPanel* panel_ = nullptr;
  std::size_t show_calls_ = 0;
};
std::filesystem::path* SkillApplyPanelTest::dir_ = nullptr;
at::LearnedSkill* SkillApplyPanelTest::learned_ = nullptr;

SbMatrix linkMatrix(const view::SoRobotView& robot, int link) {
  SbMatrix m;
  SoTransform* t = robot.linkTransform(link);
  m.setTransform(t->translation.getValue(), t->rotation.getValue(), t->scaleFactor.getValue());
  return m;
}

double nearestOnPath(const std::vector<io::TrajectorySample>& path, const kinematics::Vector3& p) {
  double best = 1e300;
  for (const io::TrajectorySample& s : path) best = std::min(best, (s.position - p).norm());
  return best;
}

TEST_F(SkillApplyPanelTest, AppliesTheLearnedSkillShowsItsPathsAndPreviewsItInTheModel) {
  EXPECT_EQ(panel_->demonstrations(), 1);
  const at::SceneSpec spec = at::demoScene(learned_->first_demo);
  panel_->loadScene(sceneFile(spec, "demo"));
  ASSERT_TRUE(panel_->scene().has_value());
  applyThroughTheButton();
  ASSERT_TRUE(panel_->result().has_value()) << panel_->message().toStdString();
  const skill::SkillResult& r = *panel_->result();
  ASSERT_TRUE(r.ok) << r.reason;
  // The skill itself meets the criteria of docs/skill.md "What a correct instantiation shows" (computed by
  // apply_support, not by the instantiator).
  at::expectCorrect(r.recording, r.primitives, spec, learned_->knowledge, "gui demonstration scene");
  EXPECT_TRUE(panel_->message().startsWith("ok")) << panel_->message().toStdString();
  EXPECT_EQ(static_cast<std::size_t>(panel_->primitiveTable()->rowCount()), r.primitives.size());

  // The overlay holds one line per track along its instantiated tip path (plus the fluid paths), from its
  // first to its last sample, every vertex on the path.
  const std::vector<OverlayLine>& lines = panel_->overlay().lines();
  ASSERT_GE(lines.size(), r.recording.tracks.size());
  std::size_t line = 0;
  for (const auto& [track, samples] : r.recording.tracks) {
    const std::vector<kinematics::Vector3>& pts = lines[line++].points;
    ASSERT_GT(pts.size(), 100U) << "track " << track;
    EXPECT_LT((pts.front() - samples.front().position).norm(), 1e-9);
    EXPECT_LT((pts.back() - samples.back().position).norm(), 1e-9);
    for (std::size_t v = 0; v < pts.size(); v += 13) EXPECT_LT(nearestOnPath(samples, pts[v]), 1e-9);
  }
  EXPECT_EQ(lines.size(), r.recording.tracks.size() + r.fluids.size());
  keepScreenshot("gui_skill_apply_paths");

  // The preview moves the robots of the 3D view; their tips follow the instantiated paths.
  window_->updateGUI();
  const SbMatrix home = linkMatrix(window_->setupView().robot(1), 1);
  QPushButton* preview = panel_->findChild<QPushButton*>("apply_preview");
  ASSERT_NE(preview, nullptr);
  QTest::mouseClick(preview, Qt::LeftButton);
  ASSERT_TRUE(panel_->playing());
  EXPECT_TRUE(QTest::qWaitFor([&] { return panel_->playTime() > 0.4 * r.duration; }, 30000));
  window_->updateGUI();
  const SbMatrix moved = linkMatrix(window_->setupView().robot(1), 1);
  EXPECT_FALSE(moved.equals(home, 1e-4f)) << "robot 1 did not move in the view";
  EXPECT_GT(show_calls_, 10U);
  const aramis::model::SetUp setup = aramis::model::SetUp::loadNamed("default");
  for (const auto& [track, joints] : panel_->shownJoints()) {
    if (!r.recording.tracks.count(track)) continue;
    const kinematics::Vector3 tip = setup.track(track).kinematics().tipPose(joints).translation();
    EXPECT_LT(nearestOnPath(r.recording.tracks.at(track), tip), 0.5) << "track " << track;
  }
  keepScreenshot("gui_skill_apply_preview");
  panel_->stopPlay();

  // Save skill: format 1, read back by the io reader with every row.
  const auto file = *dir_ / "skill.csv";
  ASSERT_TRUE(panel_->saveSkill(file)) << panel_->message().toStdString();
  EXPECT_EQ(io::readTrajectoryCsv(file).rowCount(), r.recording.rowCount());
}

// The applied knot on four simulated controllers from the GUI (docs/gui-panels.md "Running on the robots"): the
// bar moves the arms to the skill's start, then plays the checked skill through the window's running ControlUnit;
// while it runs every track's measured joints lie between the plan's set-points of the last three controller
// cycles (0.01 deg slack), and the arms end on the last set-points.
TEST_F(SkillApplyPanelTest, TheAppliedKnotRunsOnTheRobotsAndTheMeasuredJointsFollowThePlan) {
  auto live = std::make_unique<RoomSetUpModel>(aramis::model::SetUp::loadNamed("default"), loadConsole());
  RoomSetUpModel& model = *live;
  MainWindow window(std::move(live));
  PanelContext context = panelContext(window, *store_);
  std::string run_state;  // what the endoscope's overlay would show (not drawn here)
  context.show_run_state = [&run_state](const std::string& state) { run_state = state; };
  auto* panel = new SkillApplyPanel(context);
  window.addPanel("Apply skill", panel, Qt::RightDockWidgetArea)->show();
  const at::SceneSpec spec = at::demoScene(learned_->first_demo);
  panel->loadScene(sceneFile(spec, "robots"));
  ASSERT_NE(panel->apply(), nullptr);
  ASSERT_TRUE(QTest::qWaitFor([&] { return !panel->applying(); }, 120000));
  ASSERT_TRUE(panel->result() && panel->result()->ok) << panel->message().toStdString();
  RobotExecutionBar& bar = *panel->robotBar();
  QStringList asked;
  bar.setConfirm([&](const QString& q) {
    asked << q;
    return true;
  });
  ASSERT_TRUE(bar.moveToStart()) << bar.message().toStdString();
  ASSERT_TRUE(QTest::qWaitFor([&] { return !bar.running(); }, 60000));
  ASSERT_TRUE(bar.message().contains("done")) << bar.message().toStdString();
  std::string why;
  const std::optional<trajectory::PlanCheck> plan = panel->executionPlan(why);
  ASSERT_TRUE(plan.has_value()) << why;
  QTest::mouseClick(bar.runButton(), Qt::LeftButton);
  ASSERT_EQ(asked.size(), 1);
  ASSERT_TRUE(bar.running()) << bar.message().toStdString();
  control::ControlUnit& unit = *model.controlUnit();
  double worst_rad = 0.0;
  std::size_t compared = 0;
  bool progress_shown = false;
  while (bar.running()) {
    progress_shown = progress_shown || run_state.find(" %") != std::string::npos;
    for (const trajectory::TrackSamples& s : plan->tracks) {
      if (!s.planned) continue;
      const control::RobotSample r = unit.robot(s.track);
      // The encoders report the command of the previous controller cycle, and a reply may come a cycle late: the
      // measured joints lie between the plan's set-points of the last three cycles.
      if (r.playback == 0 || r.playback_cycle < 3 || r.playback_cycle >= s.joints.size()) continue;
      for (int j = 0; j < kinematics::kRobotDof; ++j) {
        double lo = 1e300, hi = -1e300;
        for (std::size_t k = r.playback_cycle - 3; k <= r.playback_cycle; ++k) {
          lo = std::min(lo, s.joints[k].robot[j]);
          hi = std::max(hi, s.joints[k].robot[j]);
        }
        const double m = r.measured[static_cast<std::size_t>(j)];
        worst_rad = std::max({worst_rad, lo - m, m - hi});
      }
      ++compared;
    }
    QTest::qWait(7);
  }
  EXPECT_GT(compared, 100U);
  EXPECT_LT(kinematics::rad2deg(worst_rad), 0.01) << "measured within the plan's set-points of the last three cycles";
  EXPECT_TRUE(bar.message().contains("done")) << bar.message().toStdString();
  EXPECT_NEAR(bar.progress(), 1.0, 1e-9);
  EXPECT_TRUE(progress_shown) << "the endoscope's overlay showed the run's progress";
  EXPECT_EQ(run_state, bar.message().toStdString()) << "and then its result";
  // The end of the run restores the full collision gate, which restarts the room's ControlUnit: the unit of the
  // run is gone (ASan found this test reading it), the new one reads the same robots.
  control::ControlUnit* const after = model.controlUnit();
  ASSERT_NE(after, nullptr);
  for (const trajectory::TrackSamples& s : plan->tracks) {
    if (!s.planned) continue;
    const control::RobotSample r = after->robot(s.track);
    for (int j = 0; j < kinematics::kRobotDof; ++j)
      EXPECT_LT(kinematics::rad2deg(std::abs(r.measured[static_cast<std::size_t>(j)] - s.joints.back().robot[j])), 0.05)
          << "track " << s.track << " joint " << j + 1;
  }
}

TEST_F(SkillApplyPanelTest, AnObstacleOnALearnedGoalIsRefusedWithTheReason) {
  at::SceneSpec spec = at::demoScene(learned_->first_demo);
  const Eigen::Isometry3d frame = at::frameOf(spec.poses.at(1).translation(), spec.poses.at(2).translation());
  const at::Vec goal = at::learnedPath(learned_->knowledge.at("tasklets").at("1.3"), frame).back();
  spec.obstacles.push_back({{"type", "box"},
                            {"center", {goal.x(), goal.y(), goal.z()}},
                            {"half", {4.0, 4.0, 4.0}},
                            {"q", {1.0, 0.0, 0.0, 0.0}}});
  panel_->loadScene(sceneFile(spec, "goal"));
  applyThroughTheButton();
  ASSERT_TRUE(panel_->result().has_value());
  EXPECT_FALSE(panel_->result()->ok);
  const std::string shown = panel_->message().toStdString();
  EXPECT_NE(shown.find("refused"), std::string::npos) << shown;
  EXPECT_NE(shown.find(panel_->result()->reason), std::string::npos) << shown;
  EXPECT_NE(shown.find("1.3"), std::string::npos) << shown;
  EXPECT_NE(shown.find("obstacle"), std::string::npos) << shown;
  EXPECT_EQ(panel_->overlay().vertexCount(), 0U) << "no paths for a refused skill";
  EXPECT_EQ(panel_->overlay().markerCount(), spec.poses.size() + 1) << "the start tips and the obstacle";
  EXPECT_EQ(panel_->primitiveTable()->rowCount(), 0);
  EXPECT_FALSE(panel_->saveSkill(*dir_ / "refused.csv"));
  EXPECT_FALSE(std::filesystem::exists(*dir_ / "refused.csv"));
  keepScreenshot("gui_skill_apply_refused");
}

// A cube of the scene browser, shrunk and put on a learned goal with the browser's pose editor, refuses the skill
// like a scene file's obstacle; moved away with the editor it no longer does.
TEST_F(SkillApplyPanelTest, ASceneObjectOnALearnedGoalIsRefusedAndMovedAwayItIsNot) {
  const at::SceneSpec spec = at::demoScene(learned_->first_demo);
  const Eigen::Isometry3d frame = at::frameOf(spec.poses.at(1).translation(), spec.poses.at(2).translation());
  const at::Vec goal = at::learnedPath(learned_->knowledge.at("tasklets").at("1.3"), frame).back();
  panel_->loadScene(sceneFile(spec, "object_on_goal"));
  SceneBrowser& browser = window_->sceneBrowser();
  browser.selectNode(browser.editableRoot());
  auto* cube = static_cast<SoSeparator*>(browser.insertShape(SceneBrowser::Shape::Cube));
  SoSearchAction find;
  find.setType(SoCube::getClassTypeId());
  find.apply(cube);
  ASSERT_NE(find.getPath(), nullptr);
  auto* shape = static_cast<SoCube*>(find.getPath()->getTail());
  shape->width = shape->height = shape->depth = 8.0f;
  TransformEditor& editor = *browser.transformEditor();
  ASSERT_NE(editor.target(), nullptr) << "the inserted cube is selected and its pose edited";
  editor.setPose(goal, kinematics::Vector3(10.0, 20.0, 30.0));
  applyThroughTheButton();
  ASSERT_TRUE(panel_->result().has_value());
  EXPECT_FALSE(panel_->result()->ok);
  const std::string shown = panel_->message().toStdString();
  EXPECT_NE(shown.find("refused"), std::string::npos) << shown;
  EXPECT_NE(shown.find("obstacle"), std::string::npos) << shown;
  EXPECT_EQ(panel_->overlay().markerCount(), spec.poses.size() + 1) << "the start tips and the cube";

  editor.field(TransformEditor::Y)->setValue(goal.y() - 3000.0);  // below the floor: away from everything
  applyThroughTheButton();
  ASSERT_TRUE(panel_->result().has_value());
  EXPECT_TRUE(panel_->result()->ok) << panel_->result()->reason;
}

TEST_F(SkillApplyPanelTest, CancelStopsTheInstantiationBetweenItsMaps) {
  panel_->loadScene(sceneFile(at::demoScene(learned_->first_demo), "cancel"));
  QPushButton* button = panel_->findChild<QPushButton*>("apply_skill");
  QTest::mouseClick(button, Qt::LeftButton);
  ASSERT_TRUE(panel_->applying());
  QTest::mouseClick(panel_->findChild<QPushButton*>("apply_cancel"), Qt::LeftButton);
  EXPECT_TRUE(QTest::qWaitFor([&] { return !panel_->applying(); }, 60000));
  EXPECT_FALSE(panel_->result().has_value());
  EXPECT_EQ(panel_->message(), "cancelled");
  EXPECT_TRUE(button->isEnabled());
}

// Nothing learned, or no scene: said in the panel, no worker started.
TEST_F(SkillApplyPanelTest, NothingLearnedOrNoSceneIsSaidAndNothingRuns) {
  const auto empty_db = *dir_ / "empty.sqlite";
  std::filesystem::remove(empty_db);
  const auto empty = storage::openStore("sqlite:" + empty_db.string());
  SkillApplyPanel nothing_learned(panelContext(*window_, *empty));
  EXPECT_EQ(nothing_learned.demonstrations(), 0);
  nothing_learned.loadScene(sceneFile(at::demoScene(learned_->first_demo), "empty"));
  EXPECT_EQ(nothing_learned.apply(), nullptr);
  EXPECT_FALSE(nothing_learned.applying());
  EXPECT_TRUE(nothing_learned.message().contains("no demonstrations of task 'knot-tying'"))
      << nothing_learned.message().toStdString();
  EXPECT_EQ(panel_->apply(), nullptr) << "no scene yet";
  EXPECT_TRUE(panel_->message().startsWith("no scene")) << panel_->message().toStdString();
  EXPECT_FALSE(panel_->saveSkill(*dir_ / "none.csv"));
  EXPECT_FALSE(std::filesystem::exists(*dir_ / "none.csv"));
}

TEST_F(SkillApplyPanelTest, TheSceneFromTheSetUpTakesEveryTrackTipNow) {
  // A cube of the scene objects, moved to a random place and size: the scene's one obstacle is its box.
  SceneBrowser& browser = window_->sceneBrowser();
  browser.selectNode(browser.editableRoot());
  auto* cube = static_cast<SoSeparator*>(browser.insertShape(SceneBrowser::Shape::Cube));
  test::Random rnd(31);
  const kinematics::Vector3 where = rnd.unitVector() * rnd.uniform(0.0, 300.0) + kinematics::Vector3(0, 1200, 0);
  const kinematics::Vector3 size(rnd.uniform(5.0, 60.0), rnd.uniform(5.0, 60.0), rnd.uniform(5.0, 60.0));
  static_cast<SoTransform*>(cube->getChild(0))
      ->translation.setValue(static_cast<float>(where.x()), static_cast<float>(where.y()),
                             static_cast<float>(where.z()));
  SoSearchAction find;
  find.setType(SoCube::getClassTypeId());
  find.apply(cube);
  ASSERT_NE(find.getPath(), nullptr);
  auto* shape = static_cast<SoCube*>(find.getPath()->getTail());
  shape->width = static_cast<float>(size.x());
  shape->height = static_cast<float>(size.y());
  shape->depth = static_cast<float>(size.z());
  panel_->sceneFromSetup();
  ASSERT_TRUE(panel_->scene().has_value());
  EXPECT_TRUE(panel_->scene()->obstacles.empty()) << "the scene objects join when applied, where they are then";
  const std::optional<model::Scene> applied = panel_->appliedScene();
  ASSERT_TRUE(applied.has_value());
  const model::Scene& scene = *applied;
  ASSERT_EQ(scene.obstacles.size(), 1U);
  EXPECT_TRUE(scene.obstacles[0].type == model::SceneObstacle::Type::Box);
  EXPECT_LT((scene.obstacles[0].center_mm - where).norm(), 1e-3);
  EXPECT_LT((scene.obstacles[0].half_mm - 0.5 * size).norm(), 1e-3);
  EXPECT_TRUE(scene.obstacles[0].contains(where));
  EXPECT_EQ(panel_->overlay().markerCount(), scene.tracks.size() + 1) << "start tips and the obstacle";
  EXPECT_EQ(scene.tracks.size(), panel_->task().tracks.size());
  for (const auto& [id, state] : scene.tracks) {
    const model::Track& t = window_->model().setup().track(id);
    const kinematics::Transform tip =
        t.kinematics().tipPose(kinematics::ArmJoints{window_->model().track(id).measured, {}});
    EXPECT_LT((tip.translation() - state.basis_T_tip.translation()).norm(), 1e-9) << "track " << id;
  }
  // Whatever the instantiator makes of the home postures, the panel shows it: a skill or a refusal with reason.
  applyThroughTheButton();
  ASSERT_TRUE(panel_->result().has_value());
  if (!panel_->result()->ok) {
    EXPECT_NE(panel_->message().toStdString().find(panel_->result()->reason), std::string::npos);
  }
}

}  // namespace
}  // namespace aramis::gui

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  if (::testing::GTEST_FLAG(list_tests)) return RUN_ALL_TESTS();  // test discovery needs no display
  SoQt::init(argc, argv, "aramis_gui_skill_apply_tests", "AramisTest");
  const int rc = RUN_ALL_TESTS();
  SoQt::done();
  return rc;
}
